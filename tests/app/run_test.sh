#!/usr/bin/env bash
# `ddmr run` end to end on the simulated backend: completion, the log's columns, the
# real-time permission paths (warn and run; --require-rt fails), and SIGINT.
# Usage: run_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$2
cfg=$src/tests/data/short-run.yaml
work=$(mktemp -d)
chmod 777 "$work"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 1. A completed run: exit 0, the summary, and the same CSV columns as `ddmr sim`.
"$ddmr" run --config "$cfg" --csv "$work/run.csv" >"$work/out" 2>"$work/err"
rc=$?
[ $rc -eq 0 ] || fail "ddmr run exited $rc: $(cat "$work/err")"
grep -q "result                completed" "$work/out" || fail "no completion line"
grep -q "max position error" "$work/out" || fail "no summary"
grep -q "wake-up latency" "$work/out" || fail "no loop statistics"
grep -q "%\] e " "$work/out" || fail "no status line"
"$ddmr" sim --config "$cfg" --rate-hz 100 --csv "$work/sim.csv" --quiet || fail "ddmr sim failed"
[ "$(head -1 "$work/run.csv")" = "$(head -1 "$work/sim.csv")" ] || fail "run and sim CSV headers differ"
rows=$(($(wc -l <"$work/run.csv") - 1))
[ $rows -ge 400 ] || fail "only $rows rows in the run log"
e_max=$(awk '/max position error/ {print $4}' "$work/out")
awk -v e="$e_max" 'BEGIN { exit !(e < 50) }' || fail "tracking error $e_max mm"
echo "ok: completed run, $rows rows, e_max $e_max mm"

# 2. Without real-time permission (no CAP_SYS_NICE, RLIMIT_RTPRIO 0): one warning, and it runs.
unpriv=(prlimit --rtprio=0 --memlock=65536 --)
if [ "$(id -u)" -eq 0 ]; then
  unpriv+=(setpriv --reuid=65534 --regid=65534 --clear-groups --inh-caps=-all --bounding-set=-all)
fi
"${unpriv[@]}" "$ddmr" run --config "$cfg" --quiet >"$work/out2" 2>"$work/err2"
rc=$?
[ $rc -eq 0 ] || fail "unprivileged run exited $rc: $(cat "$work/err2")"
[ "$(grep -c 'warning' "$work/err2")" -eq 1 ] || fail "expected one warning line: $(cat "$work/err2")"
grep -q "SCHED_FIFO priority 80 refused" "$work/err2" || fail "warning lacks the reason: $(cat "$work/err2")"
grep -q "scheduling            normal" "$work/out2" || fail "summary does not say normal priority"
echo "ok: $(cat "$work/err2")"

# 3. The same with --require-rt: a clear error and exit != 0, before the robot moves.
"${unpriv[@]}" "$ddmr" run --config "$cfg" --quiet --require-rt >"$work/out3" 2>"$work/err3"
rc=$?
[ $rc -ne 0 ] || fail "--require-rt without permission exited 0"
grep -q "real-time set-up required (--require-rt) but refused" "$work/err3" ||
  fail "unclear --require-rt error: $(cat "$work/err3")"
[ "$(wc -l <"$work/err3")" -eq 1 ] || fail "expected one error line: $(cat "$work/err3")"
grep -q "max position error" "$work/out3" && fail "--require-rt failure still ran the robot"
echo "ok: exit $rc, $(cat "$work/err3")"

# 3b. Memory locking off, only SCHED_FIFO refused (RLIMIT_RTPRIO 0): the error names it.
sed 's/^run:$/run:\n  lock_memory: false/' "$cfg" >"$work/nolock.yaml"
chmod 644 "$work/nolock.yaml"
"${unpriv[@]}" "$ddmr" run --config "$work/nolock.yaml" --quiet --require-rt \
  >"$work/out3b" 2>"$work/err3b"
rc=$?
[ $rc -ne 0 ] || fail "--require-rt with RLIMIT_RTPRIO 0 exited 0"
grep -q "SCHED_FIFO priority 80 refused" "$work/err3b" || fail "unclear error: $(cat "$work/err3b")"
echo "ok: exit $rc, $(cat "$work/err3b")"

# 4. SIGINT mid-run (once 100 periods are logged): a safe stop, exit 130.
"$ddmr" run --config "$cfg" --quiet --csv "$work/run4.csv" >"$work/out4" 2>"$work/err4" &
pid=$!
for _ in $(seq 600); do
  [ -f "$work/run4.csv" ] && [ "$(wc -l <"$work/run4.csv")" -gt 100 ] && break
  sleep 0.05
done
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || fail "SIGINT: exit $rc, expected 130: $(cat "$work/err4")"
grep -q "stopped by SIGINT" "$work/err4" || fail "no stop message: $(cat "$work/err4")"
echo "ok: SIGINT gives exit $rc"
echo "1 passed, 0 failed"
