#!/usr/bin/env bash
# ddmr report: a short run gives every figure, none of them empty, and summary.md.
# Usage: report_test.sh DDMR SOURCE_DIR
set -uo pipefail
ddmr=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cfg=$src/tests/data/short-run.yaml

"$ddmr" sim --config "$cfg" --rate-hz 100 --quiet --report "$work/sim" || fail "ddmr sim --report"
"$ddmr" run --config "$cfg" --quiet --no-dds --report "$work/run" >"$work/run.log" 2>&1 ||
  fail "ddmr run --report: $(tail -3 "$work/run.log")"
grep -q "report                $work/run/summary.md" "$work/run.log" || fail "run did not say where the report is"
"$ddmr" report "$work/sim/run.csv" --out "$work/again" || fail "ddmr report"
# A log from before the covariance columns (the first 28) is still read.
cut -d, -f1-28 "$work/sim/run.csv" >"$work/old.csv"
"$ddmr" report "$work/old.csv" --out "$work/old" || fail "ddmr report on a log without the covariance"
grep -q "3-sigma" "$work/old/summary.md" && fail "a log without the covariance has a 3-sigma"
grep -q "| estimate's 3-sigma at the end | [0-9.]* mm x [0-9.]* mm, heading [0-9.]* deg |" \
  "$work/again/summary.md" || fail "no 3-sigma in summary.md: $(cat "$work/again/summary.md")"
"$ddmr" report /nonexistent.csv --out "$work/x" 2>/dev/null && fail "a missing log was accepted"

figures="trajectory curvature_radius desired_velocities gains errors velocities wheel_speeds"
/usr/bin/python3 - "$work" $figures <<'PY' || fail "figure check"
import os, sys
import matplotlib.image as mpimg
work, names = sys.argv[1], sys.argv[2:]
for d, extra in (("sim", []), ("run", ["latency"]), ("again", [])):
    for n in names + extra:
        p = os.path.join(work, d, n + ".png")
        assert os.path.getsize(p) > 10_000, (p, os.path.getsize(p))
        img = mpimg.imread(p)
        # Not blank: the image has many distinct colours (lines, labels), not one fill.
        assert img.std() > 0.02, (p, float(img.std()))
    text = open(os.path.join(work, d, "summary.md")).read()
    assert "| max position error |" in text and "## Errors at the numbered points" in text, d
    assert "| 0 | 0.00 |" in text, d
print("figures ok")
PY
echo "1 passed, 0 failed"
