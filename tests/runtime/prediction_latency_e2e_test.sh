#!/usr/bin/env bash
# `ddmr run` measures the command latency and the prediction follows it (docs/control.md,
# "Latency compensation"): on the simulated board with a 30 ms link (3 periods at 100 Hz),
# `latency_s: auto` takes the measured latency, within a period of the link's 30 ms (the
# simulated board applies a command as it lands); a fixed latency of one period is one
# warning naming the measured latency.
# Usage: prediction_latency_e2e_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$2
. "$src/tests/support/shell_test.sh"

config() {  # config PREDICTION_LATENCY_LINE: the short S-bend, the link 30 ms each way
  sed -e "s|^  kind: kanayama|  kind: kanayama\n  prediction:\n    $1\n    motor_time_constant_s: 0.05|" \
    "$src/tests/data/short-run.yaml"
  cat <<'YAML'
hal:
  backend: simulated
  simulated:
    link_latency_s: 0.03
YAML
}
config "latency_s: auto" >"$work/auto.yaml"
config "latency_periods: 1" >"$work/fixed.yaml"
# The frames are 30 ms old at least: later thresholds than the default 50 ms, so that the
# command is not ramped down (a real 30 ms link would need the same).
for f in auto fixed; do
  sed -i "s|^  settle_s: 0.2|  settle_s: 0.2\n  link_degraded_s: 0.2\n  link_timeout_s: 0.5|" "$work/$f.yaml"
done

for f in auto fixed; do
  timeout 90 "$ddmr" run --config "$work/$f.yaml" --no-dds --no-rt --quiet \
    --summary-json "$work/$f.json" >"$work/$f.log" 2>"$work/$f.err" &
  bg_pids+=($!)
done
for i in 0 1; do
  wait "${bg_pids[$i]}" || fail "ddmr run ($i) exited $?"
done

used=$(sed -n 's/.*"prediction_latency_us": \([0-9]*\).*/\1/p' "$work/auto.json")
measured=$(sed -n 's/.*"command_latency_median_us": \([0-9]*\).*/\1/p' "$work/auto.json")
[ -n "$used" ] && [ -n "$measured" ] || fail "no prediction latency in the summary JSON"
grep -q "^prediction latency    used .* ms (auto), measured .* ms (median of [0-9]* commands" \
  "$work/auto.log" || fail "no prediction latency line in the summary"
grep -q "auto: the prediction takes the measured command latency" "$work/auto.err" ||
  fail "auto did not take the measured latency: $(cat "$work/auto.err")"
within 20000 "$used" && within "$used" 40000 || fail "auto uses $used us, not 30 ms within a period"
grep -q "warning" "$work/auto.err" && fail "auto warned: $(cat "$work/auto.err")"

[ "$(grep -c 'is not the measured command latency' "$work/fixed.err")" -eq 1 ] ||
  fail "a fixed 10 ms against a 30 ms link: expected one warning: $(cat "$work/fixed.err")"
grep -q "prediction latency    used 10.0 ms, measured" "$work/fixed.log" ||
  fail "the fixed run's summary does not say it used 10 ms"
echo "ok: auto took ${used} us (measured ${measured} us) of a 30 ms link; 10 ms fixed warned once"
