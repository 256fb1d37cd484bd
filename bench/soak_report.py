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


def segment_dir(work, segment):
    return os.path.join(work, "run" if segment == 1 else f"run-{segment}")


def kill_line(e, rows, next_rows):
    """The table line of a plant killed (its run ends with it), its detection [ms] and the time
    from the restart to the new run's first sample [s]."""
    last = rows[-1] if rows else None
    after_ms = (int(last["stamp_ns"]) - e["stamp_kill_ns"]) * 1e-6 if last else float("nan")
    noticed = e.get("noticed_ms")
    seen = (f"{noticed:.0f} ms of silence (declared plant lost by {e['noticed_by']})" if noticed is not None
            else "nothing outside the killed loop acts on it")
    rec = ((int(next_rows[0]["stamp_ns"]) - e["stamp_restart_ns"]) * 1e-9 if next_rows else float("nan"))
    t = float(last["t"]) if last else 0.0
    line = (f"| {t:.1f} | {e['signal']} {e['component']} | {seen} | the loop stops acting; the run's recording ends "
            f"with the last truth the plant sent, {after_ms:+.0f} ms from the kill's stamp (taken just before it) | +1 s | "
            f"{rec:.2f} (the next run's first sample) |")
    return line, (noticed if noticed is not None else float("nan")), rec


def merge(totals, t):
    for k in ("samples", "expected", "lost", "gaps", "late_commands", "late_outside_outages"):
        totals[k] = totals.get(k, 0) + t[k]
    for c, s in t["summary"].items():
        add_summary(totals, c, s["events"], s["noticed_max_ms"], s["recovered_max_s"])


def add_summary(totals, c, events, noticed, recovered):
    worst = lambda a, b: b if a != a else (a if b != b else max(a, b))  # NaN: not measured
    s = totals.setdefault("summary", {}).setdefault(c, {"events": 0, "noticed_max_ms": float("nan"),
                                                        "recovered_max_s": float("nan")})
    s["events"] += events
    s["noticed_max_ms"] = worst(s["noticed_max_ms"], noticed)
    s["recovered_max_s"] = worst(s["recovered_max_s"], recovered)


def segments_report(work, events):
    """Every recorded run of the soak (one per plant lifetime): the event lines and the totals.
    A run ended by its plant's kill is complete when it has every sample to its end."""
    n = max([e.get("segment", 1) for e in events] + [1])
    rows = {}
    for seg in range(1, n + 1):
        rows[seg] = outages.load(os.path.join(segment_dir(work, seg), "II_soak.csv"))
    lines, totals = [], {"summary": {}}
    for seg in range(1, n + 1):
        seg_events = [e for e in events if e.get("segment", 1) == seg and not e.get("ends_segment")]
        end = next((e for e in events if e.get("segment", 1) == seg and e.get("ends_segment")), None)
        if end is None:  # the last run: its scenario's length
            expected = int(round(scenario_duration(work, seg) * 1000))
        else:
            expected = 0  # up to the kill: every sample to the last one recorded
        seg_lines, t = outages.report(rows[seg], seg_events, 1000.0, expected)
        lines += seg_lines[2:] if lines else seg_lines
        merge(totals, t)
        if end is not None:
            line, noticed, rec = kill_line(end, rows[seg], rows.get(seg + 1))
            lines.append(line)
            add_summary(totals, f"{end['component']} killed (a new run)", 1, noticed, rec)
    return lines, totals, n


def scenario_duration(work, seg):
    """The length [s] of the scenario of segment seg (soak.yaml, then soak-N.yaml: the rest)."""
    scen = open(os.path.join(work, "soak.yaml" if seg == 1 else f"soak-{seg}.yaml")).read()
    return float(re.search(r"duration_s: ([0-9.]+)", scen)[1])


def main():
    work, layout, duration, period, plan = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    events = json.load(open(os.path.join(work, "events.json")))
    attach_plant_detection(events, plant_lost_lines(work))
    print(f"## Layout {layout}: {duration} s real time at 1 kHz, a process killed or frozen every {period} s\n")
    print(f"Measured {datetime.date.today().isoformat()} by `bench/soak.sh` on {os.cpu_count()} cores "
          f"({platform.system()} {platform.release()}), loopback UDP, the loop at SCHED_FIFO 50.")
    print("Class-C random road at 20 km/h, Controller II compensating a 300 N offset fault on both actuators.")
    turns = ", ".join(f"{c} SIG{sig}" for c, sig in (x.split(":") for x in plan.split()))
    print(f"Events in turn: {turns}; a killed process restarted, a frozen one continued (SIGCONT) 1 s later. "
          f"A killed plant ends the recorded run; the rest of the soak is a new run with the new plant "
          f"(t: simulated time of the run the event fell in).\n")
    try:
        lines, totals, runs = segments_report(work, events)
    except (OSError, StopIteration, KeyError, ValueError, IndexError) as e:
        print(f"**The recording could not be read:** {work}: {e}")
        return 0
    print("\n".join(lines))
    print()
    if totals["lost"] == 0 and totals["samples"] == totals["expected"]:
        print(f"- Recording complete: {totals['samples']} samples in {runs} run(s), no gap (checked sample by sample).")
    else:
        print(f"- Recording NOT complete: {totals['samples']} of {totals['expected']} samples in {runs} run(s), "
              f"{totals['lost']} lost in {totals['gaps']} gaps.")
    print(f"- Late or missing commands: {totals['late_commands']} in all, {totals['late_outside_outages']} outside the "
          f"command outages ({100.0 * totals['late_outside_outages'] / max(1, totals['samples']):.2f} %).")
    for c, s in totals["summary"].items():
        noticed = ("not noticed inside the loop (all of it is in the stopped process)" if s["noticed_max_ms"] != s["noticed_max_ms"]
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
