#!/usr/bin/env bash
# One-command set-up on Debian 12: installs the missing Debian packages, builds in Release, then
#   scripts/setup.sh run    explores the built-in building (out/session) and evaluates the model
#   scripts/setup.sh test   runs the whole test suite with CTest (also installs node and the
#                           glTF validator for it: tests/js, from npm)
# Idempotent: packages already installed are not touched, an existing build is reused.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-run}"
case "$mode" in run|test) ;; *) echo "usage: $0 run|test" >&2; exit 2 ;; esac

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libpcl-dev libopencv-dev libassimp-dev libembree-dev libtbb-dev
  libceres-dev
  libegl-dev libgles-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgbm-dev
  libcpp-httplib-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libnanoflann-dev
  libgtest-dev libbenchmark-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Node (Debian's, unless one is installed) for the JavaScript test tools in tests/js.
if [ "$mode" = test ] && ! command -v npm >/dev/null 2>&1; then
  echo "installing: nodejs npm"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends nodejs npm
fi
if [ "$mode" = test ] && [ ! -d tests/js/node_modules ]; then
  (cd tests/js && npm ci --no-audit --no-fund)
fi

jobs="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"

if [ "$mode" = run ]; then
  mkdir -p out
  # The main job: explore the built-in building to Finished, then measure the model against it.
  ./build/station/station explore --force --out out/session
  ./build/station/station evaluate out/session
else
  ctest --test-dir build --output-on-failure -j"$jobs"
fi
