#!/usr/bin/env bash
# Runs the libFuzzer harnesses built in BUILD (make fuzz): each for SECONDS, JOBS at a time, each
# on a working copy of its committed corpus fuzz/corpus/NAME (new inputs stay in BUILD/corpus/NAME;
# copy the interesting ones into fuzz/corpus/NAME to keep them). A crash, leak or hang (60 s per
# input) leaves its input in BUILD/artifacts/NAME/ and makes the script exit 1. One summary line per
# harness: executions, executions per second, coverage (edges), features, corpus size. 60 s, not
# libFuzzer's usual 10: a valid study of 10^5 axis points checks 10^5 vehicles, seconds under ASan
# on a loaded machine (fuzzing found one taking 14 s), which is work, not a hang.
#   usage: scripts/fuzz.sh BUILD SECONDS JOBS NAME...
set -uo pipefail
build=$1 seconds=$2 jobs=$3
shift 3
root=$(cd "$(dirname "$0")/.." && pwd)
# The reference data's driving cycles seed the cycle harness where ../shared/data is present (read
# from there, never copied into the corpus; libFuzzer writes new inputs to the first directory only).
shared=${HHV_SHARED_DATA:-$root/../shared/data}

run_one() {
  local name=$1 work=$build/corpus/$1 artifacts=$build/artifacts/$1/
  mkdir -p "$work" "$artifacts"
  cp -n "$root/fuzz/corpus/$name"/* "$work"/ 2>/dev/null
  local seeds=()
  [ "$name" = cycle_csv ] && [ -d "$shared/drive_cycles" ] && seeds=("$shared/drive_cycles")
  "$build/${name}_fuzzer" "$work" "${seeds[@]}" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 -max_len=70000 \
    -print_final_stats=1 -artifact_prefix="$artifacts" >"$build/$name.log" 2>&1
  local rc=$?
  local stats
  stats=$(awk '/stat::number_of_executed_units/{n=$2} /stat::average_exec_per_sec/{r=$2}
               /^#[0-9]+.*(DONE|pulse|NEW|REDUCE)/{for(i=1;i<=NF;i++){if($i=="cov:")c=$(i+1); if($i=="ft:")f=$(i+1); if($i=="corp:")k=$(i+1)}}
               END{printf "%s executions, %s/s, cov %s, ft %s, corpus %s", n, r, c, f, k}' "$build/$name.log")
  if [ $rc -eq 0 ]; then echo "fuzz $name: ${seconds} s: $stats"; else echo "fuzz $name: FAILED (exit $rc, see $build/$name.log, input in $artifacts): $stats"; fi
  return $rc
}
export -f run_one
export build seconds root shared
printf '%s\n' "$@" | xargs -P "$jobs" -I{} bash -c 'run_one {}'
