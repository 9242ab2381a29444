#!/usr/bin/env bash
# Every way of stopping `ddmr run` mid-run is a safe stop (app/run_command.cpp): SIGHUP,
# SIGQUIT, SIGTERM, SIGINT and a closed stdout each end the run through the control thread's
# zero command, with the CSV flushed to its last complete row, the summary printed (on
# stderr when stdout is gone), a line on stderr saying why, and exit 128 + the signal
# (141, SIGPIPE's, for the closed stdout).
# Usage: safe_stop_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$2
source "$src/tests/support/shell_test.sh"

# tests/data/short-run.yaml slowed to about 20 s (v_max 0.05 m/s), so that every stop lands
# mid-run, with a status line every 50 ms (the smallest period) so that a closed stdout is
# seen at once.
cfg=$work/slow-run.yaml
sed -e 's/^  kind: limited$/  kind: limited\n  v_max_m_s: 0.05/' \
  -e 's/^  status_period_s: .*$/  status_period_s: 0.05/' \
  "$src/tests/data/short-run.yaml" >"$cfg"
grep -q '^  v_max_m_s: 0.05$' "$cfg" && grep -q '^  status_period_s: 0.05$' "$cfg" ||
  fail "could not derive the slow config from tests/data/short-run.yaml"
# The trajectory's duration, to tell a stop mid-run from a completed run.
"$ddmr" path --config "$cfg" --csv "$work/path.csv" >/dev/null 2>"$work/path.err" ||
  fail "ddmr path failed: $(cat "$work/path.err")"
duration=$(tail -1 "$work/path.csv" | cut -d, -f1)
within 10 "$duration" || fail "the slowed trajectory lasts only $duration s"

rows_of() { if [ -f "$1" ]; then echo $(($(wc -l <"$1") - 1)); else echo 0; fi; }

# check_csv FILE MIN_ROWS: a header, at least MIN_ROWS rows, every row (the last one
# included) with the header's number of fields and ended by a newline, and the last row
# before the end of the trajectory.
check_csv() {
  local csv=$1 min=$2 rows last_t
  [ -s "$csv" ] || fail "$csv: missing or empty"
  head -1 "$csv" | grep -q '^t,.*,wheel_left_cmd,wheel_right_cmd,' || fail "$csv: no header"
  rows=$(rows_of "$csv")
  [ "$rows" -ge "$min" ] || fail "$csv: $rows rows, expected at least $min"
  [ -z "$(tail -c 1 "$csv")" ] || fail "$csv: the last row is not ended by a newline (not flushed)"
  awk -F, 'NR == 1 { n = NF; next } NF != n { print NR ": " NF " fields, header " n; bad = 1; exit }
           END { exit bad }' "$csv" >"$work/fields" ||
    fail "$csv: a truncated row, line $(cat "$work/fields")"
  last_t=$(tail -1 "$csv" | cut -d, -f1)
  awk -v t="$last_t" -v d="$duration" 'BEGIN { exit !(t > 0 && t < d - 1) }' ||
    fail "$csv: last row at t = $last_t s of $duration s: not a stop mid-run"
  echo "$rows rows, the last at t = $last_t s"
}

# 1. Each signal, once the run is mid-way: 100 rows in the CSV (1 s of tracking).
for sig in HUP QUIT TERM INT; do
  csv=$work/$sig.csv
  "$ddmr" run --config "$cfg" --csv "$csv" >"$work/$sig.log" 2>"$work/$sig.err" &
  pid=$!
  bg_pids+=($pid)
  for _ in $(seq 1200); do  # up to 60 s
    [ "$(rows_of "$csv")" -ge 100 ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.05
  done
  kill -0 $pid 2>/dev/null || fail "SIG$sig: the run ended before it was signalled"
  [ "$(rows_of "$csv")" -ge 100 ] || fail "SIG$sig: the CSV did not reach 100 rows in 60 s"
  kill -s "$sig" $pid
  wait $pid
  rc=$?
  expected=$((128 + $(kill -l "$sig")))
  [ $rc -eq $expected ] || fail "SIG$sig: exit $rc, expected $expected"
  grep -q "stopped by SIG$sig before the end of the trajectory" "$work/$sig.err" ||
    fail "SIG$sig: stderr does not say why the run stopped"
  grep -q "max position error" "$work/$sig.log" || fail "SIG$sig: no summary on stdout"
  grep -q "wake-up latency" "$work/$sig.log" || fail "SIG$sig: no loop statistics on stdout"
  grep -q "%\] e " "$work/$sig.log" || fail "SIG$sig: no status line on stdout"
  grep -q "result                completed" "$work/$sig.log" && fail "SIG$sig: reported as completed"
  what=$(check_csv "$csv" 100) || { echo "$what"; exit 1; }
  echo "ok: SIG$sig -> exit $rc, $(grep -o 'stopped by SIG[A-Z]*' "$work/$sig.err"), $what"
done

# 2. A closed stdout: `| head -3` takes three status lines and exits; the next status line
#    is an EPIPE (SIGPIPE is ignored), which stops the run safely.
csv=$work/pipe.csv
"$ddmr" run --config "$cfg" --csv "$csv" 2>"$work/pipe.err" | head -3 >"$work/pipe.head"
rc=${PIPESTATUS[0]}
[ $rc -eq 141 ] || fail "closed stdout: exit $rc, expected 141"
[ "$(grep -c '%\] e ' "$work/pipe.head")" -eq 3 ] || fail "head did not get 3 status lines"
grep -q "stdout was closed (EPIPE): stopped safely before the end of the trajectory" \
  "$work/pipe.err" || fail "closed stdout: stderr does not say why the run stopped"
grep -q "max position error" "$work/pipe.err" || fail "closed stdout: no summary on stderr"
grep -q "wake-up latency" "$work/pipe.err" || fail "closed stdout: no loop statistics on stderr"
grep -q "result                completed" "$work/pipe.err" && fail "closed stdout: reported as completed"
what=$(check_csv "$csv" 3) || { echo "$what"; exit 1; }
echo "ok: closed stdout -> exit $rc, summary on stderr, $what"
echo "5 passed, 0 failed"
