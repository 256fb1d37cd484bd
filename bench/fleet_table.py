#!/usr/bin/env python3
"""The fleet table of bench/fleet_benchmarks.sh.

  row TIMING N T0 T1 CLK_TCK "CPU_TICKS_PER_VEHICLE" REPORT...   one JSON line
  table ROWS LAYOUT MACHINE LOAD_BEFORE LOAD_AFTER               the markdown section
"""
import datetime
import json
import statistics
import sys


def row(timing, n, t0, t1, tck, cpu, *reports):
    wall = float(t1) - float(t0)
    ticks = [int(x) for x in cpu.split()]
    per, late, samples, done = [], 0, 0, 0
    for r in reports:
        try:
            t = json.load(open(r))["transport"]["cases"][0]
        except (OSError, KeyError, IndexError, ValueError):
            continue
        done += 1
        per.append(t["steps_per_s"])
        late += t["late_commands"]
        samples += t["samples"]
    cores = [x / int(tck) / wall for x in ticks]
    print(json.dumps({"timing": timing, "n": int(n), "done": done, "wall": wall, "steps_per_s": per,
                      "late": late, "samples": samples, "cores": cores}))


def table(rows_file, layout, machine, load_before, load_after):
    rows = [json.loads(l) for l in open(rows_file) if l.strip()]
    day = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    print(f"## Several vehicles on one domain ({layout} layout)")
    print()
    print(f"Measured {day} by `bench/fleet_benchmarks.sh --layout {layout}` on: {machine}.")
    print(f"Load average {load_before} before, {load_after} after (other work shares the cores). N vehicles")
    print("(ids 1..N), each with its own plant, observer, controller and supervisor, all started together;")
    print("one case of 5 s of the random road at 1 kHz, Controller II. Steps/s per vehicle: median (slowest);")
    print("in real time 1000 is the schedule kept. CPU per vehicle: the cores its components used during")
    print("the run (user + system time over the wall time of the whole fleet's run).")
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


def main():
    cmd = sys.argv[1]
    {"row": row, "table": table}[cmd](*sys.argv[2:])
    return 0


if __name__ == "__main__":
    sys.exit(main())
