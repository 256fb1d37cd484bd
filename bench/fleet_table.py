#!/usr/bin/env python3
"""The fleet table of bench/fleet_benchmarks.sh.

  row TIMING N T0 T1 CLK_TCK "CPU_TICKS_PER_VEHICLE" REPORT...   one JSON line
  table ROWS LAYOUT MACHINE LOAD_BEFORE LOAD_AFTER               the markdown section
"""
import datetime
import glob
import json
import os
import statistics
import sys


def stamp_span(reports):
    """First and last sample stamp (CLOCK_MONOTONIC ns) over the cases' recordings, or None."""
    first, last = None, None
    for r in reports:
        for csv_path in glob.glob(os.path.join(os.path.dirname(r), "*.csv")):
            with open(csv_path, "rb") as f:
                header = f.readline().decode().strip().split(",")
                if "stamp_ns" not in header:
                    continue
                col = header.index("stamp_ns")
                row1 = f.readline().decode().strip().split(",")
                f.seek(0, os.SEEK_END)
                f.seek(max(0, f.tell() - 65536))
                row_n = f.read().decode(errors="replace").strip().splitlines()[-1].split(",")
            if len(row1) <= col or len(row_n) <= col:
                continue
            a, b = int(row1[col]), int(row_n[col])
            first = a if first is None else min(first, a)
            last = b if last is None else max(last, b)
    return (first, last) if first is not None and last > first else None


def row(timing, n, t0, t1, tck, cpu, *reports):
    wall = float(t1) - float(t0)
    ticks = [int(x) for x in cpu.split()]
    per, late, samples, done, case_wall = [], 0, 0, 0, 0.0
    for r in reports:
        try:
            t = json.load(open(r))["transport"]["cases"][0]
        except (OSError, KeyError, IndexError, ValueError):
            continue
        done += 1
        per.append(t["steps_per_s"])
        late += t["late_commands"]
        samples += t["samples"]
        case_wall = max(case_wall, t["wall_s"])
    # CPU over the span the cases ran (first sample of any to last sample of any, from the
    # recordings' stamps), not the supervisors' start-up before it
    stamps = stamp_span(reports)
    span = (stamps[1] - stamps[0]) * 1e-9 if stamps else (case_wall if case_wall > 0 else wall)
    cores = [x / int(tck) / span for x in ticks]
    print(json.dumps({"timing": timing, "n": int(n), "done": done, "wall": wall, "span": span, "steps_per_s": per,
                      "late": late, "samples": samples, "cores": cores}))


def table(rows_file, layout, machine, load_before, load_after):
    rows = [json.loads(l) for l in open(rows_file) if l.strip()]
    day = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    print(f"## Several vehicles on one domain ({layout} layout)")
    print()
    prio = os.environ.get("FLEET_RT_PRIORITY", "0")
    print(f"Measured {day} by `bench/fleet_benchmarks.sh --layout {layout}` on: {machine}; loop threads at "
          + ("normal scheduling." if prio == "0" else f"SCHED_FIFO {prio}."))
    print(f"Load average {load_before} before, {load_after} after (other work shares the cores). N vehicles")
    if layout == "node":
        threads = int(os.environ.get("FLEET_RUNNER_THREADS", "0"))
        spread = (f"--runner-threads {threads}" if threads > 0 else
                  f"aftc-node's default: one runner thread per vehicle up to the {os.cpu_count()} cores, one core fewer at SCHED_FIFO")
        print("(ids 1..N), all their plants, observers and controllers in one aftc-node (--vehicles 1-N; each vehicle's")
        print(f"nodes on one runner thread, {spread}), each vehicle its own supervisor, all started together;")
    else:
        print("(ids 1..N), each with its own plant, observer, controller and supervisor, all started together;")
    lockstep_s = os.environ.get("FLEET_LOCKSTEP_S", "30")
    print(f"one case of the random road at 1 kHz, Controller II: {lockstep_s} s in lockstep, 5 s in real time.")
    print("Steps/s per vehicle: median (slowest); in real time 1000 is the schedule kept. CPU per vehicle: the")
    print("cores its components used (user + system time from the supervisors' start to the last case's end,")
    print("over the time from the first recorded sample of any vehicle to the last).")
    print()
    print("| vehicles | timing | cases completed | steps/s per vehicle | late commands | CPU per vehicle | CPU, all vehicles |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        per = r["steps_per_s"]
        sps = f"{statistics.median(per):.0f} ({min(per):.0f})" if per else "-"
        late = f"{r['late']} ({100 * r['late'] / max(1, r['samples']):.2f} %)" if r["timing"] == "realtime" else "-"
        cores = r["cores"]
        print(f"| {r['n']} | {r['timing']} | {r['done']} of {r['n']} | {sps} | {late} | "
              f"{statistics.mean(cores):.2f} cores | {sum(cores):.2f} cores |")
    lock = {r["n"]: r for r in rows if r["timing"] == "lockstep" and r["steps_per_s"]}
    if 1 in lock and len(lock) > 1:
        one = lock[1]
        one_sps, one_cores = statistics.median(one["steps_per_s"]), max(1e-9, sum(one["cores"]))
        # the fleet of 8 (the size the goal names) and the largest measured
        for n in sorted({k for k in (8, max(lock)) if k in lock and k > 1}):
            fleet = lock[n]
            usable = min(float(n), (os.cpu_count() or 1) / one_cores)  # vehicles' worth of cores the fleet can use
            total = sum(fleet["steps_per_s"])
            print()
            print(f"Lockstep throughput of {n} vehicles: {total:.0f} steps/s in total, {100 * total / (one_sps * usable):.0f} % of one "
                  f"vehicle's {one_sps:.0f} steps/s times the {usable:.2f} vehicles' worth of cores the fleet can use "
                  f"({os.cpu_count()} cores over one vehicle's {one_cores:.2f}).")


def main():
    cmd = sys.argv[1]
    {"row": row, "table": table}[cmd](*sys.argv[2:])
    return 0


if __name__ == "__main__":
    sys.exit(main())
