#!/usr/bin/env bash
# The serial HAL against the emulated Arduino on a pty: the real termios, framing and link
# code, closed loop. Usage: serial_link_pty_test.sh DDMR EMULATOR SOURCE_DIR
set -uo pipefail
ddmr=$1
emulator=$2
src=$3
source "$src/tests/support/shell_test.sh"
emu_pid=""
dev=$work/ttyACM0
short() { sed "s|DEVICE|$dev|" "$src/tests/data/pty-short.yaml" >"$work/short.yaml"; }
paper() { sed "s|/tmp/ddmr-pty-demo/ttyACM0|$dev|" "$src/config/pty-demo.yaml" >"$work/paper.yaml"; }
start_emulator() {
  "$emulator" --link "$dev" "$@" >"$work/emulator.log" 2>&1 &
  emu_pid=$!
  bg_pids+=($emu_pid)
  wait_until 30 test -L "$dev" && return  # 30 s: a loaded machine is slow to start it
  fail "the emulator did not create $dev"
}
stop_emulator() { kill "$emu_pid" 2>/dev/null; wait "$emu_pid" 2>/dev/null; emu_pid=""; }
short
paper

# 1. The paper's trajectory over the pty, with light line noise (0.2 % corruption).
start_emulator --corrupt 0.002 --command-log "$work/commands1.csv"
"$ddmr" run --config "$work/paper.yaml" --quiet >"$work/run1.log" 2>"$work/run1.err"
rc=$?
stop_emulator
[ $rc -eq 0 ] || fail "paper trajectory over the pty: exit $rc"
grep -q "result                completed" "$work/run1.log" || fail "not completed"
grep -q "errors measured from   the estimate" "$work/run1.log" || fail "no ground-truth note"
link=$(grep "^link " "$work/run1.log")
ok=$(echo "$link" | sed -E 's/.*frames ok ([0-9]+).*/\1/')
crc=$(echo "$link" | sed -E 's/.*crc errors ([0-9]+).*/\1/')
[ "$ok" -gt 2500 ] || fail "only $ok frames: $link"
[ "$crc" -gt 0 ] || fail "the injected corruption was not counted: $link"
grep -q "board reset" "$work/emulator.log" || fail "the open did not reset the board"
echo "ok: paper trajectory over the pty; $link"

# 2. A 1 s stall of sensor frames: zero command within 250 ms, a counted fault, recovery.
start_emulator --stall-at 2.0 --stall-for-s 1.0 --command-log "$work/commands2.csv"
"$ddmr" run --config "$work/short.yaml" --quiet >"$work/run2.log" 2>"$work/run2.err"
rc=$?
stop_emulator
[ $rc -eq 3 ] || fail "stall: exit $rc, expected 3 (completed after a recovered fault)"
grep -q "1 losses" "$work/run2.log" || fail "the fault was not counted: $(grep '^link' "$work/run2.log")"
stall_at=$(grep -oE '[0-9.]+ s: stalling' "$work/emulator.log" | cut -d' ' -f1)
awk -F, -v s="$stall_at" 'NR > 1 && $1 > s && $3 == 0 && $4 == 0 { print $1 - s; exit }' \
  "$work/commands2.csv" >"$work/zero_after"
zero_after=$(cat "$work/zero_after")
[ -n "$zero_after" ] || fail "no zero command after the stall"
within "$zero_after" 0.25 || fail "zero command $zero_after s after the stall"
awk -F, -v s="$stall_at" 'NR > 1 && $1 > s + 1.0 && ($3 != 0 || $4 != 0) { found = 1 } END { exit !found }' \
  "$work/commands2.csv" || fail "no motion commanded after the stall: no recovery"
echo "ok: stall -> zero command after $zero_after s, fault counted, recovered"

# 2b. The same stall with the sensor-released cycle (run.cycle: sensor): the watchdog runs the
# cycle while no report comes, so the link-health rule and the ramp-down still act in time.
sed 's/^run:$/run:\n  cycle: sensor/' "$work/short.yaml" >"$work/short_sensor.yaml"
start_emulator --stall-at 2.0 --stall-for-s 1.0 --command-log "$work/commands2b.csv"
"$ddmr" run --config "$work/short_sensor.yaml" --quiet >"$work/run2b.log" 2>"$work/run2b.err"
rc=$?
stop_emulator
[ $rc -eq 3 ] || fail "stall, sensor cycle: exit $rc, expected 3 (completed after a recovered fault)"
grep -q "1 losses" "$work/run2b.log" || fail "sensor cycle: the fault was not counted"
by_report=$(sed -nE 's/^cycle +sensor: ([0-9]+) released by a report, ([0-9]+) by the watchdog/\1/p' "$work/run2b.log")
by_watchdog=$(sed -nE 's/^cycle +sensor: ([0-9]+) released by a report, ([0-9]+) by the watchdog/\2/p' "$work/run2b.log")
# About 400 reports in the run; a 1 s stall at 100 Hz leaves about 100 periods to the watchdog.
[ "${by_report:-0}" -ge 200 ] || fail "sensor cycle: ${by_report:-no} cycles released by a report"
[ "${by_watchdog:-0}" -ge 50 ] || fail "sensor cycle: ${by_watchdog:-no} watchdog cycles in a 1 s stall"
stall_at=$(grep -oE '[0-9.]+ s: stalling' "$work/emulator.log" | cut -d' ' -f1)
zero_after=$(awk -F, -v s="$stall_at" 'NR > 1 && $1 > s && $3 == 0 && $4 == 0 { print $1 - s; exit }' \
  "$work/commands2b.csv")
[ -n "$zero_after" ] || fail "sensor cycle: no zero command after the stall"
within "$zero_after" 0.25 || fail "sensor cycle: zero command $zero_after s after the stall"
awk -F, -v s="$stall_at" 'NR > 1 && $1 > s + 1.0 && ($3 != 0 || $4 != 0) { found = 1 } END { exit !found }' \
  "$work/commands2b.csv" || fail "sensor cycle: no motion commanded after the stall: no recovery"
echo "ok: sensor cycle, stall -> zero command after $zero_after s; $by_report cycles released by a report, $by_watchdog by the watchdog"

# 3. Twenty unplug/replug cycles: no crash, every reconnect counted, no leaked descriptor.
start_emulator --disconnect-cycles 20 --disconnect-period-s 0.6 --disconnect-for-s 0.3 --boot-s 0.2
sed 's/^run:$/run:\n  max_outage_s: 60/' "$work/paper.yaml" >"$work/cycles.yaml"
"$ddmr" run --config "$work/cycles.yaml" --quiet >"$work/run3.log" 2>"$work/run3.err" &
pid=$!
# Wait until the host is connected (the emulator saw the port opened), then count.
wait_until 30 grep -q "host opened the port" "$work/emulator.log" || fail "the host never opened the port"
# Descriptors other than the port itself (which is open or not depending on where in its
# cycle the emulator is), and never more than one port descriptor.
other_fds() { ls -l /proc/$pid/fd 2>/dev/null | grep -c -v /dev/pts; }
port_fds() { ls -l /proc/$pid/fd 2>/dev/null | grep -c /dev/pts; }
fds_before=$(other_fds)
for _ in $(seq 400); do
  [ "$(grep -c replugged "$work/emulator.log")" -ge 20 ] && break
  sleep 0.1
done
# The last reconnect: the port opened after the 20th replug (21 opens in all).
opened() { [ "$(grep -c "host opened the port" "$work/emulator.log")" -ge 21 ]; }
wait_until 60 opened || fail "the host did not reopen the port after the last replug"
fds_after=$(other_fds)
ports_after=$(port_fds)
kill -INT $pid
wait $pid
rc=$?
stop_emulator
[ "$(grep -c replugged "$work/emulator.log")" -ge 20 ] || fail "the emulator did not finish its 20 cycles"
[ $rc -eq 130 ] || fail "cycles: exit $rc (a crash?)"
reconnects=$(sed -nE 's/^link .*reconnects ([0-9]+).*/\1/p' "$work/run3.log")
[ "${reconnects:-0}" -ge 20 ] || fail "reconnects counted: ${reconnects:-none}"
[ "$fds_before" -eq "$fds_after" ] || fail "file descriptors: $fds_before before, $fds_after after"
[ "$ports_after" -le 1 ] || fail "$ports_after port descriptors open at once"
echo "ok: 20 unplug/replug cycles, $reconnects reconnects, $fds_after descriptors before and after"

# 4. A firmware that speaks another protocol version is refused with a clear error.
start_emulator --protocol-version 1
"$ddmr" run --config "$work/short.yaml" --quiet >"$work/run4.log" 2>"$work/run4.err"
rc=$?
stop_emulator
[ $rc -ne 0 ] || fail "a protocol mismatch was accepted"
grep -q "firmware speaks protocol 1, this host speaks 2" "$work/run4.err" || fail "unclear: $(cat "$work/run4.err")"
echo "ok: $(cat "$work/run4.err")"
echo "1 passed, 0 failed"
