#!/usr/bin/env python3
"""docs/counters.md against what ddmr prints and writes.

Runs a short `ddmr sim` and a short `ddmr run` (the simulated backend, run.cycle: sensor, so
that every summary line is printed) and fails when:
  - a counter on the summary's lines has no row in the table, or a row's "Printed" cell is on
    no line;
  - a counter key of the summary JSON has no row, or a row's JSON key is not in the JSON;
  - a count of the IDL's LoopStats has no row, or a row's LoopStats field is not in the IDL;
  - a row's JSON key holds another number than its line prints;
  - a test a row names is not a test of the tree (its source, not this build's list).
A counter on a line is a whole number that is not followed by a unit (us, mm, deg, ...): the
line's label (its first 22 columns), then the fragment between separators, with N for the
number. A counter key of the JSON is a number whose key has no unit suffix (docs say units in
names: `_m`, `_s`, `_hz`, ...).

Usage: counters_doc_test.py DDMR SOURCE_DIR
"""

import fnmatch
import json
import os
import re
import subprocess
import sys
import tempfile

CONFIG = """robot:
  wheel_radius_m: 0.0475
  wheel_separation_m: 0.3
trajectory:
  degree: 2
  points: [[0, 0], [0.1, 0], [0.2, 0]]
profile:
  kind: limited
controller:
  kind: kanayama
control_rate_hz: 200
plant:
  kind: realistic
run:
  status_period_s: 0.5
  settle_s: 0.1
  cycle: sensor
  # A loaded machine must not lose the simulated link: a recovered loss adds a result line
  # ("completed after N link losses") whose count this test's table does not list.
  link_degraded_s: 1.0
  link_timeout_s: 5.0
"""
UNITS = r"(us|ms|s|mm|m|deg|rad|rad/s|Hz|%)"
UNIT_SUFFIX = re.compile(r"_(m|s|ns|us|ms|hz|rad|rad_s|rad_s2|m_s|deg)$")
LABEL_WIDTH = 22


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def printed_counters(text):
    """{'label: fragment': value} for every counter on the summary's lines."""
    out = {}
    for line in text.splitlines():
        if len(line) <= LABEL_WIDTH or line.startswith(" "):
            continue
        label, rest = line[:LABEL_WIDTH].strip(), line[LABEL_WIDTH:]
        for frag in re.split(r"[;,]\s*|\s*\(|\)", rest):
            norm = re.sub(r"\d+", "N", re.sub(r"\d+\.\d+", "X", frag.strip()))
            # A whole number not followed by a unit is a counter.
            if re.search(r"\bN\b(?!\s+" + UNITS + r"\b)", norm):
                out[label + ": " + norm] = int(re.search(r"\b\d+\b(?!\.\d)", frag).group(0))
    return out


def json_counters(path):
    """{key: value} of the JSON's counters."""
    with open(path) as f:
        data = json.load(f)
    return {k: v for k, v in data.items()
            if isinstance(v, (int, float)) and not isinstance(v, bool) and not UNIT_SUFFIX.search(k)}


def table(doc_path):
    """(printed, json keys, LoopStats fields, tests, {printed: json key}) of the rows."""
    printed, keys, fields, tests, pairs = set(), set(), set(), set(), {}
    with open(doc_path) as f:
        for line in f:
            if not (line.startswith("| `") or line.startswith("| —")):
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) != 6:
                fail("docs/counters.md: a row without 6 cells: " + line.strip())
            if cells[0] != "—":
                printed.add(cells[0].strip("`"))
            if cells[2] != "—":
                fields.add(cells[2].strip("`"))
            if cells[1] != "—" and cells[0] != "—":
                pairs[cells[0].strip("`")] = cells[1].strip("`")
            if cells[1] != "—":
                keys.add(cells[1].strip("`"))
            for name in re.findall(r"`([a-z_]+\.[A-Za-z_.*]+)`", cells[5]):
                tests.add(name)
    return printed, keys, fields, tests, pairs


# LoopStats fields that are not counts: a time stamp, and the board's own identifiers.
NOT_COUNTS = {"stamp_ns", "board_boot_id", "board_count_epoch", "board_reset_cause"}


def loop_stats_counts(src):
    """The integer fields of the IDL's LoopStats that are counts."""
    with open(os.path.join(src, "lib", "telemetry", "idl", "ddmr_telemetry.idl")) as f:
        body = re.search(r"struct LoopStats \{(.*?)\};", f.read(), re.S).group(1)
    body = re.sub(r"//[^\n]*", "", body)
    names = re.findall(r"\b(?:uint64|uint32|uint16|int64|int32)\s+(\w+)\s*;", body)
    return set(names) - NOT_COUNTS


def test_exists(src, name):
    """A ctest test of the tree: add_test(NAME name ...) in a CMakeLists.txt, or DIR.Suite.Case
    for TEST(Suite, Case) in tests/DIR/*.cpp (a * in the case matches any)."""
    for root, dirs, files in os.walk(src):
        dirs[:] = [d for d in dirs if d not in ("build", "out", ".git", "node_modules")]
        if "CMakeLists.txt" in files:
            with open(os.path.join(root, "CMakeLists.txt")) as f:
                if re.search(r"add_test\(NAME " + re.escape(name) + r"\s", f.read()):
                    return True
    parts = name.split(".")
    if len(parts) != 3:
        return False
    folder = os.path.join(src, "tests", parts[0])
    if not os.path.isdir(folder):
        return False
    pattern = re.compile(r"TEST(_F|_P)?\(\s*(\w+),\s*(\w+)\)")
    for f in os.listdir(folder):
        if f.endswith(".cpp"):
            with open(os.path.join(folder, f)) as fh:
                for m in pattern.finditer(fh.read()):
                    if m.group(2) == parts[1] and fnmatch.fnmatch(m.group(3), parts[2]):
                        return True
    return False


def main():
    ddmr, src = sys.argv[1:3]
    with tempfile.TemporaryDirectory() as work:
        cfg = os.path.join(work, "counters.yaml")
        with open(cfg, "w") as f:
            f.write(CONFIG)
        runs = {
            "sim": [ddmr, "sim", "--config", cfg, "--quiet"],
            "run": [ddmr, "run", "--config", cfg, "--quiet", "--no-dds", "--no-rt"],
        }
        seen_printed, seen_keys, mismatches = set(), set(), []
        for name, cmd in runs.items():
            js = os.path.join(work, name + ".json")
            p = subprocess.run(cmd + ["--summary-json", js], capture_output=True, text=True,
                               timeout=120)
            # 3: completed after a recovered link loss (a loaded machine); the lines are the same.
            if p.returncode not in (0, 3):
                fail("ddmr %s exited %d: %s" % (name, p.returncode, p.stderr))
            printed, keys = printed_counters(p.stdout), json_counters(js)
            seen_printed |= set(printed)
            seen_keys |= set(keys)
            runs[name] = (printed, keys)
    doc_printed, doc_keys, doc_fields, doc_tests, pairs = table(
        os.path.join(src, "docs", "counters.md"))
    idl_fields = loop_stats_counts(src)
    problems = []
    # A row's JSON key holds the number its line prints, in the same run.
    for name, (printed, keys) in runs.items():
        for frag, key in sorted(pairs.items()):
            if frag in printed and key in keys and printed[frag] != keys[key]:
                problems.append("ddmr %s prints `%s` as %d, its JSON `%s` is %s"
                                % (name, frag, printed[frag], key, keys[key]))
    problems += ["printed, not in docs/counters.md: `%s`" % c for c in sorted(seen_printed - doc_printed)]
    problems += ["in docs/counters.md, printed nowhere: `%s`" % c for c in sorted(doc_printed - seen_printed)]
    problems += ["JSON key not in docs/counters.md: `%s`" % k for k in sorted(seen_keys - doc_keys)]
    problems += ["in docs/counters.md, not a JSON key: `%s`" % k for k in sorted(doc_keys - seen_keys)]
    problems += ["LoopStats field not in docs/counters.md: `%s`" % k for k in sorted(idl_fields - doc_fields)]
    problems += ["in docs/counters.md, not a LoopStats field: `%s`" % k for k in sorted(doc_fields - idl_fields)]
    problems += ["in docs/counters.md, not a test: `%s`" % t for t in sorted(doc_tests)
                 if not test_exists(src, t)]
    if problems:
        fail("docs/counters.md is out of date:\n  " + "\n  ".join(problems))
    print("ok: %d printed counters, %d JSON counters, %d LoopStats counts, %d tests named, all in "
          "docs/counters.md" % (len(seen_printed), len(seen_keys), len(idl_fields), len(doc_tests)))


if __name__ == "__main__":
    main()
