#!/usr/bin/env bash
# MCAP recordings read by the official readers (@mcap/core, @mcap/nodejs; decoded with the
# parsers Foxglove uses): `ddmr sim --mcap` of the paper's path (config/sim.yaml, 66 s at
# 100 Hz) has one message per CSV row on every per-sample channel, each decoding to the row's
# values, in under 2 MB; a `ddmr run --mcap` killed by SIGKILL mid-run reads to its last
# complete chunk (the streaming reader: the indexed one needs the footer), one stopped by
# SIGTERM is closed whole, and `ddmr report` reads the cut file as it reads a CSV.
# Usage: mcap_readers_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$(cd "$2" && pwd)
source "$src/tests/support/shell_test.sh"
export DDMR_TEST_CLIENTS=$src/tests/clients
check=$src/tests/recording/mcap_reader_check.js
[ -d "$DDMR_TEST_CLIENTS/node_modules/@mcap/core" ] ||
  fail "tests/clients/node_modules is missing: run scripts/install-deps (npm ci)"
command -v zstd >/dev/null || fail "zstd is not installed: run scripts/install-deps"
cfg=$src/config/sim.yaml

# 1. ddmr sim: counts and values against the CSV, and the size.
"$ddmr" sim --config "$cfg" --csv "$work/sim.csv" --mcap "$work/sim.mcap" --quiet \
  2>"$work/sim.err" || fail "ddmr sim --mcap failed: $(cat "$work/sim.err")"
rows=$(($(wc -l <"$work/sim.csv") - 1))
bytes=$(stat -c %s "$work/sim.mcap")
duration=$(tail -1 "$work/sim.csv" | cut -d, -f1)
node "$check" sim "$work/sim.mcap" "$work/sim.csv" ddmr >"$work/sim_check.log" 2>&1 ||
  fail "the sim recording: $(tail -3 "$work/sim_check.log")"
cat "$work/sim_check.log"
within "$bytes" 2000000 || fail "the recording of the paper's path is $bytes bytes, over 2 MB"
echo "ok: ddmr sim: $rows rows over $duration s in $bytes bytes," \
  "$(awk -v b="$bytes" -v t="$duration" 'BEGIN { printf "%.0f", b * 60 / t }') bytes per minute"

# 2. ddmr run, killed by SIGKILL once at least three chunks (3 s of rows) are on disk: the
#    CSV, written by the same telemetry thread, has 400 rows when 4 s have been recorded.
"$ddmr" run --config "$cfg" --no-dds --no-rt --quiet --csv "$work/run.csv" \
  --mcap "$work/run.mcap" >"$work/run.log" 2>&1 &
pid=$!
bg_pids+=("$pid")
wait_until 90 rows_at_least "$work/run.csv" 400 || fail "ddmr run wrote no 400 rows in 90 s"
kill -KILL "$pid"
{ wait "$pid"; } 2>/dev/null
rc=$?
[ $rc -eq 137 ] || fail "ddmr run exited $rc, not by SIGKILL"
node "$check" cut "$work/run.mcap" ddmr 300 >"$work/cut_check.log" 2>&1 ||
  fail "the cut recording: $(tail -3 "$work/cut_check.log")"
grep -v '^rows ' "$work/cut_check.log"
cut_rows=$(awk '/^rows / {print $2}' "$work/cut_check.log")

# 3. ddmr run stopped by SIGTERM (a safe stop): the file is closed, with its footer and index,
#    and holds every row of the CSV the run flushed.
"$ddmr" run --config "$cfg" --no-dds --no-rt --quiet --csv "$work/term.csv" \
  --mcap "$work/term.mcap" >"$work/term.log" 2>&1 &
pid=$!
bg_pids+=("$pid")
wait_until 90 rows_at_least "$work/term.csv" 200 || fail "ddmr run wrote no 200 rows in 90 s"
kill -TERM "$pid"
wait "$pid"
rc=$?
[ $rc -eq 143 ] || fail "ddmr run exited $rc on SIGTERM, not 143"
node "$check" sim "$work/term.mcap" "$work/term.csv" ddmr >"$work/term_check.log" 2>&1 ||
  fail "the SIGTERM recording: $(tail -3 "$work/term_check.log")"
sed 's/^/SIGTERM: /' "$work/term_check.log"

# 4. ddmr report on the cut recording: its rows, and the warning that it was cut.
"$ddmr" report "$work/run.mcap" --out "$work/report" >"$work/report.log" 2>"$work/report.err" ||
  fail "ddmr report on the cut MCAP failed: $(tail -3 "$work/report.err")"
grep -q "no footer" "$work/report.err" || fail "no warning of the cut: $(cat "$work/report.err")"
report_rows=$(($(wc -l <"$work/report/run.csv") - 1))
[ "$report_rows" -eq "$cut_rows" ] ||
  fail "ddmr report read $report_rows rows, the streaming reader $cut_rows"
[ "$(head -1 "$work/report/run.csv")" = "$(head -1 "$work/sim.csv")" ] ||
  fail "the converted CSV's header is not the CSV's"
[ -s "$work/report/summary.md" ] || fail "no summary.md"
echo "ok: ddmr report read the cut recording's $report_rows rows"
