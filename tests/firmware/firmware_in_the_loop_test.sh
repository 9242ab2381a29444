#!/usr/bin/env bash
# Firmware in the loop: `ddmr run`, through the serial HAL, against the production firmware
# ELF running in simavr (firmware/sim, ddmr-simavr-harness), whose motors, encoders and IMU
# are emulated. Usage:
#   firmware_in_the_loop_test.sh DDMR HARNESS FIRMWARE_ELF PROTOCOL1_ELF SOURCE_DIR
# (PROTOCOL1_ELF: the same firmware built with PROTOCOL=1, which this host must refuse.)
# The firmware's resets without a host: firmware_reset_test.sh.
set -uo pipefail
ddmr=$1
harness=$2
elf=$3
elf_other=$4
src=$5
source "$src/tests/support/shell_test.sh"
harness_pid=""
dev=$work/ttyACM0
sed "s|DEVICE|$dev|" "$src/tests/data/fil-short.yaml" >"$work/short.yaml"
# The MCU runs in wall-clock time: give it a real-time priority where that is permitted.
start_harness() {  # NAME ELF
  "$harness" --firmware "$2" --link "$dev" --boot-s 0.2 --fifo-priority 50 \
    --summary "$work/$1.summary" --pwm-log "$work/$1-pwm.csv" >"$work/$1-harness.log" 2>&1 &
  harness_pid=$!
  bg_pids+=($harness_pid)
  wait_until 30 test -L "$dev" && return  # 30 s: a loaded machine is slow to start it
  fail "the harness did not create $dev"
}
stop_harness() {
  kill -TERM "$harness_pid" 2>/dev/null
  wait "$harness_pid"
  local rc=$?
  harness_pid=""
  [ $rc -eq 0 ] || fail "the harness exited with $rc"
}
value() { sed -n "s/^$2=//p" "$work/$1.summary"; }  # SUMMARY KEY
abs() { awk -v a="$1" 'BEGIN { print (a < 0 ? -a : a) }'; }

# 1. The shortened paper trajectory (Table I, A1-A5), handshake, counts and final pose.
start_harness traj "$elf"
"$ddmr" run --config "$work/short.yaml" --quiet --csv "$work/run.csv" >"$work/run1.log" 2>"$work/run1.err"
rc=$?
sleep 0.3  # the experiment: the firmware's last reports go out before the harness stops
stop_harness
[ $rc -eq 0 ] || fail "the trajectory against the firmware: exit $rc"
grep -q "result                completed" "$work/run1.log" || fail "not completed"
[ "$(value traj hellos)" -ge 1 ] || fail "the firmware sent no HELLO"
[ "$(value traj hello_protocol)" -eq 2 ] || fail "HELLO protocol $(value traj hello_protocol)"
# Opening the port reset the board (DTR) at rest: its HELLO says the counts continue.
[ "$(value traj boot2_kind)" = "external (port opened)" ] || fail "no reset at the port's opening"
[ "$(value traj boot2_flags)" = 1 ] || fail "HELLO flags $(value traj boot2_flags) after DTR"
[ "$(value traj boot2_count_epoch)" = "$(value traj boot1_count_epoch)" ] ||
  fail "DTR reset at rest changed the count_epoch"
for k in sequence_gaps boot_tag_mismatches bad_reports hello_nonzero_sequence; do
  [ "$(value traj $k)" = 0 ] || fail "$k: $(value traj $k)"
done
[ "$(value traj watchdog_resets)" -eq 0 ] || fail "the AVR watchdog reset the firmware"
checks=$(value traj count_checks)
[ "$checks" -ge 800 ] || fail "only $checks sensor reports checked"
for wheel in left right; do
  d=$(value traj "count_max_diff_$wheel")
  [ "$d" -le 2 ] || fail "$wheel encoder: the firmware's count was $d off the motor model's"
  m=$(value traj "model_counts_$wheel")
  f=$(value traj "firmware_counts_$wheel")
  [ "$m" -gt 150000 ] || fail "$wheel wheel barely moved: $m counts"
  [ "$(abs $((m - f)))" -le 2 ] || fail "$wheel at rest: firmware $f, model $m"
done
imu=$(value traj imu_max_error_rad)
within "$imu" 0.03 || fail "the firmware's IMU yaw was $imu rad off the truth"
# The host's final estimate (odometry + IMU) against the harness's ground truth, at rest.
# Tolerance 3 mm and 0.2 deg: what the count quantisation, the IMU fusion and the last
# 10 ms before the zero command can account for (measured: about 1 mm and 0.03 deg).
tail -1 "$work/run.csv" | awk -F, -v x="$(value traj truth_x_m)" -v y="$(value traj truth_y_m)" \
  -v th="$(value traj truth_theta_rad)" '{
    dp = sqrt(($9 - x)^2 + ($10 - y)^2) * 1000; dth = ($11 - th) * 180 / 3.14159265358979
    if (dth < 0) dth = -dth
    printf "%.3f %.4f\n", dp, dth; exit !(dp <= 3 && dth <= 0.2) }' >"$work/pose_error" ||
  fail "final pose: estimate vs ground truth $(cat "$work/pose_error") (mm, deg)"
read -r pose_mm pose_deg <"$work/pose_error"
echo "ok: trajectory over the serial HAL to the firmware in simavr; $checks reports, counts within" \
  "$(value traj count_max_diff_left)/$(value traj count_max_diff_right) of the model; final pose" \
  "$pose_mm mm, $pose_deg deg from the ground truth; $(grep '^link ' "$work/run1.log")"

# 2. Killing `ddmr run` mid-trajectory: the firmware's command watchdog zeroes the PWM.
start_harness kill "$elf"
"$ddmr" run --config "$work/short.yaml" --quiet --csv "$work/run2.csv" >"$work/run2.log" 2>"$work/run2.err" &
run_pid=$!
# Kill it under way: once 2 s of tracking are logged (the robot is at speed by then).
wait_until 60 rows_at_least "$work/run2.csv" 200 || fail "the run did not get under way"
kill -KILL $run_pid
wait $run_pid 2>/dev/null
sleep 1.0  # the experiment: the simulated MCU runs on 1 s past the kill (its watchdog acts at 0.2 s)
stop_harness
last=$(value kill last_command_s)
zero=$(value kill pwm_zero_s)
speed=$(value kill wheel_speed_at_last_command_rad_s)
within 1.0 "$speed" || fail "the robot was not moving when killed (wheel $speed rad/s)"
within 0 "$zero" || fail "the PWM never returned to 0 after the kill"
delay=$(awk -v z="$zero" -v l="$last" 'BEGIN { printf "%.4f", z - l }')
within 0 "$delay" && within "$delay" 0.25 ||
  fail "PWM zero $delay s (simulated) after the last command; the watchdog allows 0.25 s"
echo "ok: ddmr run killed at $speed rad/s; OCR3A = OCR4A = 0 after $delay s of simulated time"

# 3. A firmware built for another protocol version is refused, with a clear error.
start_harness mismatch "$elf_other"
"$ddmr" run --config "$work/short.yaml" --quiet >"$work/run3.log" 2>"$work/run3.err"
rc=$?
stop_harness
[ $rc -ne 0 ] || fail "a protocol-1 firmware was accepted"
grep -q "firmware speaks protocol 1, this host speaks 2" "$work/run3.err" ||
  fail "unclear error: $(cat "$work/run3.err")"
[ "$(value mismatch hello_protocol)" -eq 1 ] || fail "the protocol-1 image did not say so"
echo "ok: $(cat "$work/run3.err")"
echo "1 passed, 0 failed"
