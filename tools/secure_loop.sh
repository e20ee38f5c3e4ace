#!/usr/bin/env bash
# The two secure integration tests N times in a row with both cores taken by smx_cpu_hog (issue 26,
# item 4): "secure ticker_relay ..." and "secure main scenario ...", each one run of smx run --secure,
# no retry in the tests. Counts the runs in which smx run started a host again because it had not
# matched the hosts before it (its line "starting it again").
#   tools/secure_loop.sh [N, default 20]    (build/ built; openssl installed)
# Prints a line per run and a summary; exit 0 when every run passed. Logs: /tmp/smx_secure_loop/.
set -uo pipefail
cd "$(dirname "$0")/.."
n=${1:-20}
bin=build/bin/smx_integration_tests
[ -x "$bin" ] && [ -x build/bin/smx_cpu_hog ] || { echo "secure_loop: build/ not built (tools/setup.sh)"; exit 2; }
logs=/tmp/smx_secure_loop
rm -rf "$logs"; mkdir -p "$logs"
build/bin/smx_cpu_hog > "$logs/hog.log" 2>&1 &
hog=$!
trap 'kill $hog 2>/dev/null' EXIT
declare -A passed rejoined
tests=("ticker_relay:secure ticker_relay*" "main:secure main scenario*")
for i in $(seq 1 "$n"); do
  line="run $i:"
  for t in "${tests[@]}"; do
    name=${t%%:*}; pattern=${t#*:}
    start=$(date +%s)
    "$bin" "$pattern" -r compact > "$logs/${name}_$i.log" 2>&1
    rc=$?
    secs=$(( $(date +%s) - start ))
    runlog=/tmp/smx_it_security_run.log; [ "$name" = main ] && runlog=/tmp/smx_it_security_main.log
    again=$(grep -c "starting it again" "$runlog" 2>/dev/null)
    [ "${again:-0}" -gt 0 ] && rejoined[$name]=$(( ${rejoined[$name]:-0} + 1 ))
    if [ $rc -eq 0 ]; then passed[$name]=$(( ${passed[$name]:-0} + 1 )); r=pass; else r=FAIL; cp "$runlog" "$logs/${name}_${i}_run.log"; fi
    line="$line $name $r (${secs} s, hosts started again: ${again:-0})"
  done
  echo "$line"
done
ok=0
for t in "${tests[@]}"; do
  name=${t%%:*}
  echo "secure_loop: $name ${passed[$name]:-0} of $n passed at the first attempt, ${rejoined[$name]:-0} runs with a host started again by smx run"
  [ "${passed[$name]:-0}" -eq "$n" ] || ok=1
done
exit $ok
