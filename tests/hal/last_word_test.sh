#!/usr/bin/env bash
# The last word to the board (rt::LastWord): `ddmr run` over the serial HAL against the
# emulated Arduino, killed by a fatal signal while the wheels are commanded. Its handler
# writes the pre-encoded zero WHEEL_COMMAND (the session's next sequence number) to the port
# before the process dies of the signal. Asserted at the board, from the emulator's command
# log: a zero command arrives after the last non-zero one, as the next frame of the host's
# count, while the board's own 200 ms command watchdog had not yet zeroed the motors (that
# watchdog sends no frame at all, so without the handler the log ends on a non-zero
# command); and ddmr's exit status is the signal's (128 + N).
# Usage: last_word_test.sh DDMR EMULATOR SOURCE_DIR
set -uo pipefail
ddmr=$1
emulator=$2
src=$3
source "$src/tests/support/shell_test.sh"
dev=$work/ttyACM0
sed "s|DEVICE|$dev|" "$src/tests/data/pty-short.yaml" >"$work/short.yaml"
ulimit -c 0 # the kills below would leave core files

# trajectory_past S LOG: the run's last status line says t >= S ("[   1.0 s / 5.2 s ...").
trajectory_past() {
  sed -nE 's/^\[ *([0-9.]+) s \/.*/\1/p' "$2" | tail -1 | awk -v s="$1" '{ ok = $1 >= s } END { exit !ok }'
}

# kill_while_driving NAME SIGNAL EXIT: one case.
kill_while_driving() {
  local name=$1 sig=$2 expected=$3
  local commands=$work/commands_$name.csv emu_log=$work/emulator_$name.log
  "$emulator" --link "$dev" --command-log "$commands" >"$emu_log" 2>&1 &
  local emu=$!
  bg_pids+=($emu)
  wait_until 10 test -L "$dev" || fail "$name: the emulator did not create $dev"
  "$ddmr" run --config "$work/short.yaml" --no-dds >"$work/run_$name.log" \
    2>"$work/run_$name.err" &
  local pid=$!
  bg_pids+=($pid)
  # The board takes ~1 s to boot after the port opens; then the S-bend starts at once. The
  # kill comes 1 s into the trajectory (its status line, every 0.5 s), at speed.
  wait_until 30 grep -q "first non-zero command" "$emu_log" ||
    fail "$name: the wheels were never commanded"
  wait_until 30 trajectory_past 1.0 "$work/run_$name.log" ||
    fail "$name: the trajectory never got 1 s in"
  kill -"$sig" "$pid"
  wait "$pid"
  local rc=$?
  wait_until 10 grep -q "host closed the port" "$emu_log" ||
    fail "$name: the port stayed open after the kill"
  kill "$emu" 2>/dev/null
  wait "$emu" 2>/dev/null
  [ "$rc" -eq "$expected" ] || fail "$name: exit $rc, expected $expected (the signal's)"
  # The last non-zero command, and the first command after it.
  local verdict
  verdict=$(awk -F, '
    NR > 1 { n++; seq[n] = $2; moving[n] = ($3 != 0 || $4 != 0); since[n] = $5; late[n] = $6 }
    END {
      k = 0
      for (i = 1; i <= n; i++) if (moving[i]) k = i
      if (k == 0) { print "no non-zero command in the log"; exit 1 }
      if (k == n) { print "the log ends on a non-zero command (seq " seq[k] "): no last word"; exit 1 }
      z = k + 1
      step = (seq[z] - seq[k] + 65536) % 65536
      # The next frame of the count: +1, or +2 when the signal fell between a command being
      # numbered and written.
      if (step < 1 || step > 2) { print "zero command seq " seq[z] " after " seq[k]; exit 1 }
      if (late[z] != 0 || since[z] >= 200) {
        print "the zero came " since[z] " ms after the last command: the board had timed out"
        exit 1
      }
      printf "ok: zero command (seq %d) %.1f ms after the last non-zero one (seq %d), %d after it in all\n",
        seq[z], since[z], seq[k], n - k
    }' "$commands")
  local awk_rc=$?
  [ $awk_rc -eq 0 ] || fail "$name: $verdict"
  echo "$name: $verdict; exit $rc"
}

kill_while_driving segv SEGV 139
kill_while_driving abrt ABRT 134
echo "1 passed, 0 failed"
