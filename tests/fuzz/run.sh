#!/bin/bash
# Runs every fuzz target for SECONDS on its seed corpus (tests/fuzz/corpus/TARGET, left as it is)
# and what earlier runs found (BUILD/corpus/TARGET), and prints each one's executions, coverage
# and findings. A finding is written to BUILD/artifacts/TARGET/ and makes the exit code 1.
#   tests/fuzz/run.sh BUILD [SECONDS] [TARGET...]      (default 600 s, every target)
set -u
build=${1:?usage: run.sh BUILD [SECONDS] [TARGET...]}
seconds=${2:-600}
shift $(( $# >= 2 ? 2 : 1 ))
here=$(cd "$(dirname "$0")" && pwd)
targets=${*:-pcd ply threedtk pose poses_json robot_yaml command_body summary_json grid_yaml checkpoint journal_begin lms_telegram}
status=0
printf '%-12s %12s %10s %8s %8s  %s\n' target executions exec/s cov features findings
for t in $targets; do
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t"
  log="$build/artifacts/$t/run.log"
  "$build/fuzz_$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t/" "$build/corpus/$t" "$here/corpus/$t" > "$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
  found=$(ls "$build/artifacts/$t" | grep -v run.log | wc -l)
  printf '%-12s %12s %10s %8s %8s  %s\n' "$t" "${execs:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" "$found"
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then status=1; grep -m3 -E 'ERROR|SUMMARY|terminate' "$log"; fi
done
exit $status
