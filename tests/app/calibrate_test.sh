#!/usr/bin/env bash
# `ddmr calibrate --out` end to end: the paper's path with the tuned variable PID on a robot
# whose left wheel is 3 % bigger than the config says (the issue's 872 mm); calibrate it, load
# the written config with `ddmr sim`, and the tracking error is back within 10 mm. The written
# config is the same simulated robot (calibrating it again gives the same answer), and a
# config for the real board is refused.
# Usage: calibrate_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$2
. "$src/tests/support/shell_test.sh"

max_error() { awk '/max position error/ {print $4}' "$1"; }

# The robot: the tuned config with plant.wheel_radius_scale_left: 1.03.
awk '{ print } /^plant:/ { print "  wheel_radius_scale_left: 1.03" }' \
  "$src/config/tuned/variable_pid.yaml" >"$work/left3.yaml"
grep -q "^  wheel_radius_scale_left: 1.03" "$work/left3.yaml" || fail "no plant section to edit"

"$ddmr" sim --config "$work/left3.yaml" >"$work/before.log" 2>&1 || fail "ddmr sim (before)"
before=$(max_error "$work/before.log")
within 500 "$before" || fail "uncalibrated max error $before mm: the wheel error did not bite"

"$ddmr" calibrate --config "$work/left3.yaml" --out "$work/calibrated.yaml" >"$work/calibrate.log" 2>&1 ||
  fail "ddmr calibrate exited $?"
for row in "| r_L (mm) |" "| r_R (mm) |" "| b (mm) |" "| r_R / r_L |" "truth (simulated)"; do
  grep -qF "$row" "$work/calibrate.log" || fail "the table lacks '$row'"
done
head -1 "$work/calibrated.yaml" | grep -q "^# Written by: ddmr calibrate --config $work/left3.yaml" ||
  fail "the written config does not name the command: $(head -1 "$work/calibrated.yaml")"
grep -qF "# | r_L (mm) |" "$work/calibrated.yaml" || fail "the written config lacks the result"
for key in wheel_radius_left_m wheel_radius_right_m wheel_separation_m; do
  grep -q "^    $key: 0\.[0-9]" "$work/calibrated.yaml" || fail "robot.calibrated.$key not written"
done

"$ddmr" sim --config "$work/calibrated.yaml" >"$work/after.log" 2>&1 || fail "ddmr sim (after)"
after=$(max_error "$work/after.log")
within "$after" 10 || fail "calibrated max error $after mm (uncalibrated $before mm)"

# Calibrating the calibrated config: the plant is still the 3 % robot (the same truth), and
# the new estimate agrees with the first within three of their sigmas. (It is not the same
# number: the robot now drives with the calibrated geometry, so its legs differ.)
"$ddmr" calibrate --config "$work/calibrated.yaml" --out "$work/again.yaml" >"$work/again.log" 2>&1 ||
  fail "ddmr calibrate (again) exited $?"
column() { awk -F'|' -v row="$2" -v col="$3" 'index($0, "| " row " |") == 1 {print $col + 0}' "$1"; }
for row in "r_L (mm)" "r_R (mm)" "b (mm)"; do
  [ "$(column "$work/calibrate.log" "$row" 6)" = "$(column "$work/again.log" "$row" 6)" ] ||
    fail "$row: the simulated truth changed when the calibrated config was loaded"
  awk -v a="$(column "$work/calibrate.log" "$row" 4)" -v sa="$(column "$work/calibrate.log" "$row" 5)" \
      -v b="$(column "$work/again.log" "$row" 4)" -v sb="$(column "$work/again.log" "$row" 5)" \
      'BEGIN { d = a - b; exit !(d * d < 9 * (sa * sa + sb * sb)) }' ||
    fail "$row: $(column "$work/calibrate.log" "$row" 4), then $(column "$work/again.log" "$row" 4)"
done
left_once=$(column "$work/calibrate.log" "r_L (mm)" 4)
"$ddmr" sim --config "$work/again.yaml" >"$work/again_sim.log" 2>&1 || fail "ddmr sim (again)"
within "$(max_error "$work/again_sim.log")" 10 || fail "recalibrated max error $(max_error "$work/again_sim.log") mm"

# The real board: not driven by ddmr calibrate yet; refused as a configuration error.
"$ddmr" calibrate --config "$src/config/pi.yaml" >"$work/pi.log" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "config/pi.yaml (serial): exit $rc, expected 2"
grep -q "hal.backend is serial" "$work/pi.log" || fail "the refusal does not say why: $(cat "$work/pi.log")"

echo "ok: max error $before mm uncalibrated, $after mm calibrated (r_L $left_once mm)"
