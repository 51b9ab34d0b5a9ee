#!/usr/bin/env bash
# One-command set-up on Debian 12: installs the missing Debian packages, builds in Release, then
#   scripts/setup.sh run    a supervised exploration of the built-in building on the web station
#                           (prints the address and the operator token; out/session), evaluated
#   scripts/setup.sh test   runs the whole test suite with CTest (also installs node and the
#                           glTF validator for it: tests/js, from npm), then the readers' fuzz
#                           targets for 10 s each (clang, libFuzzer, ASan + UBSan: tests/fuzz)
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
  # ROS 1 (Debian's): the bridge in drivers/ros, station sim-robot --ros, roscore for its tests,
  # rosbag_storage for sessions as bags, urdfdom for a robot_description's body
  ros-core libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libstd-msgs-dev libvisualization-msgs-dev libtf2-msgs-dev libactionlib-msgs-dev librosbag-storage-dev libroslz4-dev
  libconsole-bridge-dev pluginlib-dev libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
  liburdfdom-dev
)
# Installs those of the given Debian packages that are not installed yet.
install_missing() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  echo "installing: ${missing[*]}"
  local sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}
install_missing "${packages[@]}"

if [ "$mode" = test ]; then
  # Chromium for the web station's browser test; node (Debian's, unless one is installed) and,
  # from npm, the JavaScript test tools pinned in tests/js/package-lock.json.
  install_missing chromium chromium-driver
  command -v npm >/dev/null 2>&1 || install_missing nodejs npm
  [ -d tests/js/node_modules/playwright-core ] || (cd tests/js && npm ci --no-audit --no-fund)
  # clang with libFuzzer for the readers' fuzz targets (tests/fuzz, a project of its own).
  install_missing clang libclang-rt-14-dev
fi

jobs="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"

if [ "$mode" = run ]; then
  mkdir -p out
  # The main job: a supervised exploration of the built-in building. The web station prints its
  # address and the operator token; open the page, approve or override each move. When the
  # mission ends (Finished, or the operator's stop) the session is written and measured against
  # the building. NBV_WEB=HOST:PORT serves elsewhere (default 127.0.0.1:8080).
  status=0
  ./build/station/station explore --force --out out/session --web "${NBV_WEB:-127.0.0.1:8080}" --exit-when-done || status=$?
  if [ -f out/session/summary.json ]; then ./build/station/station evaluate out/session; fi
  exit "$status"
else
  ctest --test-dir build --output-on-failure -j"$jobs"
  # The readers under libFuzzer with ASan and UBSan: each target for 10 s from its corpus
  # (tests/fuzz/corpus, with every input that once failed); a finding fails the run.
  CXX=clang++ cmake -S tests/fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo
  cmake --build build-fuzz -j"$jobs"
  tests/fuzz/run.sh build-fuzz 10
fi
