#!/usr/bin/env python3
"""The section of bench/SOAK.md for one soak (bench/soak.sh): the event table (tests/dds/outages.py),
whether the recording is complete, the late commands, and each process's resident memory.

Usage: soak_report.py WORK_DIR LAYOUT DURATION_S PERIOD_S PLAN
WORK_DIR holds run/ (the supervisor's run directory), events.json, rss.txt and one log per process.
"""
import datetime
import glob
import json
import os
import platform
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "dds"))
import outages  # noqa: E402

LOST = re.compile(r"\[(\d+):(\d+):(\d+\.\d+)\].*no samples from the plant for ([0-9.]+) s")
RSS_SETTLE_S = 60  # memory is compared from this long after a process's start (allocation at start-up)


def plant_lost_lines(work):
    """(time of day [s], silence declared [s], log name) of every 'plant lost' line of the loop's logs."""
    out = []
    for path in sorted(glob.glob(os.path.join(work, "*.log"))):
        name = os.path.basename(path)[:-4]
        if name == "supervisor":
            continue
        for line in open(path, errors="replace"):
            m = LOST.match(line)
            if m:
                out.append((int(m[1]) * 3600 + int(m[2]) * 60 + float(m[3]), float(m[4]), name))
    return out


def attach_plant_detection(events, lines):
    """A frozen plant's detection: the silence each consumer declared within 1.5 s after the freeze."""
    for e in events:
        if e["component"] != "plant":
            continue
        lt = datetime.datetime.fromtimestamp(e["wall_kill_s"])
        kill_of_day = lt.hour * 3600 + lt.minute * 60 + lt.second + lt.microsecond * 1e-6
        seen = [(silent, name) for day, silent, name in lines if 0 <= (day - kill_of_day) % 86400 <= 1.5]
        if seen:
            e["noticed_ms"] = max(s for s, _ in seen) * 1e3
            e["noticed_by"] = " and ".join(sorted({n for _, n in seen}))


def rss_table(work):
    """Per process instance that lived past RSS_SETTLE_S: its RSS then and at its last reading."""
    series = {}
    for line in open(os.path.join(work, "rss.txt")):
        t, name, pid, kb = line.split()
        series.setdefault((name, pid), []).append((int(t), int(kb)))
    rows = ["| process | pid | lived [s] | RSS at 60 s [MB] | RSS at its end [MB] | drift [MB] |", "|---|---|---|---|---|---|"]
    worst = 0.0
    for (name, pid), s in sorted(series.items(), key=lambda kv: (kv[0][0], kv[1][0][0])):
        born = s[0][0]
        settled = [kb for t, kb in s if t - born >= RSS_SETTLE_S]
        if len(settled) < 2:
            continue
        drift = (settled[-1] - settled[0]) / 1024.0
        worst = max(worst, drift)
        label = f"{name} (recorder)" if name == "supervisor" else name
        rows.append(f"| {label} | {pid} | {s[-1][0] - born} | {settled[0] / 1024.0:.1f} | {settled[-1] / 1024.0:.1f} | {drift:+.2f} |")
    return rows, worst


def main():
    work, layout, duration, period, plan = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    events = json.load(open(os.path.join(work, "events.json")))
    attach_plant_detection(events, plant_lost_lines(work))
    print(f"## Layout {layout}: {duration} s real time at 1 kHz, a process killed or frozen every {period} s\n")
    print(f"Measured {datetime.date.today().isoformat()} by `bench/soak.sh` on {os.cpu_count()} cores "
          f"({platform.system()} {platform.release()}), loopback UDP, the loop at SCHED_FIFO 50.")
    print("Class-C random road at 20 km/h, Controller II compensating a 300 N offset fault on both actuators.")
    turns = ", ".join(f"{c} SIG{sig}" for c, sig in (x.split(":") for x in plan.split()))
    print(f"Events in turn: {turns}; a killed process restarted, a frozen one continued (SIGCONT) 1 s later.\n")
    csv = os.path.join(work, "run", "II_soak.csv")
    try:
        rows = outages.load(csv)
        lines, totals = outages.report(rows, events, 1000.0, duration * 1000)
    except (OSError, StopIteration, KeyError, ValueError) as e:
        print(f"**The recording could not be read:** {csv}: {e}")
        return 0
    print("\n".join(lines))
    print()
    if totals["lost"] == 0 and totals["samples"] == totals["expected"]:
        print(f"- Recording complete: {totals['samples']} samples, no gap (checked sample by sample).")
    else:
        print(f"- Recording NOT complete: {totals['samples']} of {totals['expected']} samples, {totals['lost']} lost in "
              f"{totals['gaps']} gaps.")
    print(f"- Late or missing commands: {totals['late_commands']} in all, {totals['late_outside_outages']} outside the "
          f"command outages ({100.0 * totals['late_outside_outages'] / max(1, totals['samples']):.2f} %).")
    for c, s in totals["summary"].items():
        noticed = ("not noticed inside the loop (all of it is in the frozen process)" if s["noticed_max_ms"] != s["noticed_max_ms"]
                   else f"noticed within {s['noticed_max_ms']:.0f} ms at worst")
        print(f"- {c}: {s['events']} events, {noticed}, recovered within "
              f"{s['recovered_max_s']:.2f} s of the restart at worst.")
    rss, worst = rss_table(work)
    print(f"\nResident memory (every 10 s; a restarted process is a new instance). Largest drift of any "
          f"process, the recorder included: {worst:+.2f} MB.\n")
    print("\n".join(rss))
    return 0


if __name__ == "__main__":
    sys.exit(main())
