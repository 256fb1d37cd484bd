#!/usr/bin/env python3
"""Cross-checks the plant's counted command deadline misses against the recorded arrival stamps.

Usage: deadline_gaps.py REPORT_JSON STAMPS_CSV MIN_MISSES

Each truth row of the stamps recording (stamps/<case>.csv, written by `aftc-supervisor run`)
carries the commands that reached the plant since the previous row: their number and the first
and last arrival. Gaps between rows are exact; inside a row holding several arrivals only their
span is known, which bounds the misses it can hide. The plant's count (report.json,
transport.cases[0].deadline_missed.plant.reader) must lie within those bounds: every counted
miss is a recorded arrival gap longer than the deadline (less the timer's 1 ms early firing),
and every gap longer than the deadline plus 2 ms (the timer thread late under load) is counted. Also
checks that the round trips over the budget are exactly the late commands plus the commands
applied after their budget because the plant itself was late, and that the run had at least
MIN_MISSES misses (the gaps the test made on purpose)."""
import csv
import json
import math
import sys


# Fast DDS's deadline timer is rounded down to whole milliseconds and fires up to ~1 ms early
# (NOTES.md), and its thread, like any, can run late under load: a gap within EARLY_NS below or
# LATE_NS above the deadline may be counted or not. Every longer gap must be, and no shorter one.
EARLY_NS = 1.0e6
LATE_NS = 2.0e6


def bounds(rows, deadline_ns):
    must, may = deadline_ns + LATE_NS, deadline_ns - EARLY_NS
    lo = hi = 0
    longest = 0
    last = None
    for r in rows:
        n = int(r["command_arrivals"])
        if n == 0:
            continue
        first, end = int(r["first_arrival_ns"]), int(r["last_arrival_ns"])
        if last is not None:
            gap = first - last
            longest = max(longest, gap)
            lo += gap > must
            hi += gap > may
        span = end - first
        if n >= 2 and span > may:
            # n - 1 unknown gaps summing to span: at least one is longer than a bound b if
            # span > (n - 1) * b; at most min(n - 1, ceil(span / b) - 1) are.
            if span > (n - 1) * must:
                lo += 1
            hi += min(n - 1, math.ceil(span / may) - 1)
            longest = max(longest, math.ceil(span / (n - 1)))
        last = end
    return lo, hi, longest


def main():
    report, stamps, min_misses = sys.argv[1], sys.argv[2], int(sys.argv[3])
    t = json.load(open(report))["transport"]["cases"][0]
    plant = t["deadline_missed"]["plant"]
    counted = plant["reader"]
    deadline_ns = plant["deadline_ms"] * 1e6
    rows = list(csv.DictReader(open(stamps)))
    lo, hi, longest = bounds(rows, deadline_ns)
    print(f"plant command deadline {plant['deadline_ms']} ms: counted {counted} misses, recorded gaps allow {lo}..{hi}; "
          f"longest gap counted {plant['longest_gap_ms']:.1f} ms, recorded >= {longest * 1e-6:.1f} ms")
    print(f"late commands {t['commands_late']}, applied after the budget (plant late) {t['applied_after_budget']}, "
          f"round trips over the budget {t['round_trips_over_budget']} (never arrived {t['commands_never_arrived']})")
    errors = []
    if not lo <= counted <= hi:
        errors.append(f"counted misses {counted} not within the recorded {lo}..{hi}")
    if counted < min_misses:
        errors.append(f"only {counted} misses counted, the run had {min_misses} gaps made on purpose")
    if t["commands_late"] + t["applied_after_budget"] != t["round_trips_over_budget"]:
        errors.append("late commands and those applied after the budget do not add up to the round trips over it")
    if t["commands_late"] != t["late_commands"]:
        errors.append("the stage check and the recording count late commands differently")
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
