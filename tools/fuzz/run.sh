#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan, UBSan) in build-fuzz/ and runs each for a set time.
#   tools/fuzz/run.sh [seconds per target, default 600] [target ...]
#   (targets: scenario validate dashboard ros2_bridge; default all of them)
# Each run starts from tests/fuzz/corpus/<target> and grows a working corpus in build-fuzz/corpus/;
# a crash is written to build-fuzz/crashes/<target>/ and the script exits 1: copy the input into
# tests/fuzz/regressions/<target>/, where every build's ctest replays it ("fuzz replay: <target>").
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario validate dashboard ros2_bridge)
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (apt-get install clang)"; exit 2; }

# SMX_FUZZ_NO_BUILD=1: use the targets as built (two runs side by side, one per core).
# SMX_FUZZ_PARALLEL=1: run the targets at the same time, one libFuzzer process each (one per core:
# only as many targets as the machine has idle cores).
if [ -z "${SMX_FUZZ_NO_BUILD:-}" ]; then
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DSMX_FUZZ=ON -DSMX_BUILD_TESTS=OFF > build-fuzz.log 2>&1 || { tail -30 build-fuzz.log; exit 1; }
cmake --build build-fuzz -j2 --target "${targets[@]/#/smx_fuzz_}" >> build-fuzz.log 2>&1 || { tail -40 build-fuzz.log; exit 1; }
fi

# One target's run; its summary in build-fuzz/fuzz_<target>.summary, exit 1 on a crash.
run_one() {
  local t=$1 log="build-fuzz/fuzz_$1.log" summary="build-fuzz/fuzz_$1.summary" rc
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
  echo "fuzz: $t for ${seconds} s (log $log)"
  set +e
  ASAN_OPTIONS=detect_leaks=0 "build-fuzz/bin/smx_fuzz_$t" "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" \
    -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=4096 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/crashes/$t/" > "$log" 2>&1
  rc=$?
  set -e
  {
    # The figures: executions, speed, coverage (edges) and features, the corpus.
    grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb|stat::new_units_added" "$log" | sed "s/^/  $t: /" || true
    grep -E "^#[0-9]+.*(DONE|pulse|REDUCE|NEW)" "$log" | tail -1 | sed "s/^/  $t: last: /" || true
    if [ $rc -ne 0 ]; then
      echo "fuzz: $t FAILED (exit $rc); crash inputs in build-fuzz/crashes/$t/:"
      ls "build-fuzz/crashes/$t/"
      grep -m5 -E "ERROR|SUMMARY|runtime error|answered" "$log" || true
    else
      echo "fuzz: $t ran ${seconds} s without a crash"
    fi
  } > "$summary"
  return $rc
}

status=0
if [ -n "${SMX_FUZZ_PARALLEL:-}" ]; then
  pids=()
  for t in "${targets[@]}"; do run_one "$t" & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p" || status=1; done
else
  for t in "${targets[@]}"; do run_one "$t" || status=1; done
fi
for t in "${targets[@]}"; do cat "build-fuzz/fuzz_$t.summary"; done
exit $status
