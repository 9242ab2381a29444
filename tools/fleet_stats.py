#!/usr/bin/env python3
"""Per-robot delivery statistics from `ddmr monitor`'s line output (docs/fleet.md).

Reads the `state ...`, `event ...` and `stats ...` lines of one monitor (stdin or a file),
optionally prefixed by "<seconds> " (the arrival time, as scripts/fleet-bench writes them),
and prints one JSON object: per robot, what arrived and what was lost.

How loss is counted, per robot:
- state (best effort): the robot writes every `every`-th control cycle's state (cycle 0,
  every, 2 every, ...; `every` = control rate / telemetry.state_rate_hz), and the final
  state once more whatever the decimation. Expected = the cycles between the first and the
  last seen, divided by `every`, plus one; lost = expected - distinct cycles received. A
  sample the robot itself dropped (its queue or DDS writer, `telemetry`/`dds` drops in its
  summary) counts as lost here too.
- events (reliable): numbered 1, 2, ... per robot and run; lost = the numbers missing
  below the highest received.
- stats (reliable, 1 Hz wall clock): their `cycles` must increase; a gap of two periods or
  more (>= 2 s of cycles at the control rate) between consecutive ones is counted as a lost
  sample; the last one must equal the robot's own cycle count (`--cycles ID=N`, from its
  summary) when given.
"""
import argparse
import json
import re
import sys

LINE = re.compile(r"^(?:(?P<t>[0-9.]+) )?(?P<kind>state|event|stats) robot=(?P<robot>\S+) (?P<rest>.*)$")
FIELD = re.compile(r'(\w+)=("[^"]*"|\S+)')
FINAL = {"done", "fault", "stopped"}


def analyse(lines, every, rate_hz, cycles_of=None):
    robots = {}
    for raw in lines:
        m = LINE.match(raw.rstrip("\n"))
        if not m:
            continue
        r = robots.setdefault(m["robot"], {"first_seen_s": None, "states": [], "events": [],
                                            "event_kinds": [], "stats": [], "final": None,
                                            "overruns": 0})
        t = float(m["t"]) if m["t"] else None
        f = dict(FIELD.findall(m["rest"]))
        if m["kind"] == "state":
            if r["first_seen_s"] is None:
                r["first_seen_s"] = t
            if f.get("state") in FINAL:
                r["final"] = f["state"]
            else:
                r["states"].append(int(f["cycle"]))
        elif m["kind"] == "event":
            r["events"].append(int(f["number"]))
            r["event_kinds"].append(f.get("kind", ""))
        else:
            r["stats"].append(int(f["cycles"]))
            r["overruns"] = max(r["overruns"], int(f["overruns"]))
    out = {}
    for rid, r in sorted(robots.items()):
        cyc = sorted(set(r["states"]))
        expected = (cyc[-1] - cyc[0]) // every + 1 if cyc else 0
        span_s = (cyc[-1] - cyc[0]) / rate_hz if cyc else 0.0
        ev = r["events"]
        ev_missing = sorted(set(range(1, max(ev) + 1)) - set(ev)) if ev else []
        st = r["stats"]
        stats_lost = 0
        stats_backwards = 0
        for a, b in zip(st, st[1:]):
            if b < a:
                stats_backwards += 1
            elif b - a >= 2 * rate_hz:
                stats_lost += int((b - a) // rate_hz) - 1
        last_cycles = st[-1] if st else None
        want = (cycles_of or {}).get(rid)
        out[rid] = {
            "first_seen_s": r["first_seen_s"],
            "state_received": len(cyc),
            "state_expected": expected,
            "state_lost": expected - len(cyc),
            "state_first_cycle": cyc[0] if cyc else None,
            "state_span_s": span_s,
            "state_lost_per_min": (expected - len(cyc)) / (span_s / 60.0) if span_s > 0 else 0.0,
            "final_state": r["final"],
            "events": len(ev),
            "events_missing": ev_missing,
            "events_duplicated": len(ev) - len(set(ev)),
            "event_kinds": r["event_kinds"],
            "stats": len(st),
            "stats_lost": stats_lost,
            "stats_backwards": stats_backwards,
            "stats_last_cycles": last_cycles,
            "stats_last_is_final": (last_cycles == want) if want is not None else None,
            "stats_overruns": r["overruns"],
        }
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", default="-")
    ap.add_argument("--every", type=int, required=True, help="control cycles per state sample")
    ap.add_argument("--rate-hz", type=float, required=True, help="control rate")
    ap.add_argument("--cycles", action="append", default=[], metavar="ID=N",
                    help="the robot's own cycle count (its summary), to check the last stats")
    a = ap.parse_args()
    cycles_of = {k: int(v) for k, v in (c.split("=", 1) for c in a.cycles)}
    with (sys.stdin if a.file == "-" else open(a.file)) as f:
        json.dump(analyse(f, a.every, a.rate_hz, cycles_of), sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
