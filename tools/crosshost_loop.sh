#!/usr/bin/env bash
# The two-host main scenario N times in a row (issue 26): each run is the integration test
# "main scenario on two hosts, loaded and lossy: ..." (one-host
# reference, then the same scene and seed over two namespaces with both cores busy, 5 ms delay and
# 1 % loss; every push's coverage and false positives within 0.02 of the one-host run).
#   tools/crosshost_loop.sh [N, default 20] [--smx PATH]    (needs root; build/ built)
# --smx runs another build's smx (its plugins beside it), e.g. one from before a fix, under the
# same test. Prints a line per run and a summary; exit 0 when every run passed. Logs: /tmp/smx_crosshost_loop/.
set -uo pipefail
cd "$(dirname "$0")/.."
n=20
smx=""
while [ $# -gt 0 ]; do
  case "$1" in
    --smx) smx="$2"; shift 2 ;;
    [0-9]*) n="$1"; shift ;;
    *) echo "crosshost_loop: unknown argument '$1'"; exit 2 ;;
  esac
done
bin=build/bin/smx_integration_tests
[ -x "$bin" ] || { echo "crosshost_loop: $bin not built (tools/setup.sh)"; exit 2; }
logs=/tmp/smx_crosshost_loop
rm -rf "$logs"; mkdir -p "$logs"
test="main scenario on two hosts*"
passed=0
for i in $(seq 1 "$n"); do
  start=$(date +%s)
  SMX_IT_KEEP=1 SMX_IT_SMX="$smx" "$bin" "$test" -r compact > "$logs/run_$i.log" 2>&1
  rc=$?
  kept=$(sed -n 's/^logs in //p' "$logs/run_$i.log" | head -1)
  if [ -n "$kept" ] && [ -d "$kept" ]; then
    if [ $rc -eq 0 ]; then rm -rf "$kept"; else mv "$kept" "$logs/run_${i}_logs"; fi
  fi
  secs=$(( $(date +%s) - start ))
  two=$(grep -m1 "^two hosts" "$logs/run_$i.log" | sed 's/^two hosts, loaded, 5 ms and 1 % loss: *//')
  if [ $rc -eq 0 ]; then
    passed=$((passed + 1)); echo "run $i: pass (${secs} s):${two}"
  else
    why=$(grep -m1 -E "failed|FAILED" "$logs/run_$i.log" | cut -c1-200)
    echo "run $i: FAIL (${secs} s):${two:- not finished} ${why}"
  fi
done
echo "one host: $(grep -h "^one host" "$logs"/run_*.log | head -1 | sed 's/^one host: *//')"
echo "crosshost_loop: ${passed} of ${n} passed${smx:+ (smx: $smx)}"
[ "$passed" -eq "$n" ]
