#!/usr/bin/env python3
"""The section vehicle-filter of bench/RESULTS.md from the JSON lines of bench/vehicle_filter.sh.

Usage: vehicle_filter_table.py WORK_DIR SECONDS "SIZES"
"""
import datetime
import json
import os
import platform
import sys

MODES = ("filter", "partition", "none")


def load(work, mode, n):
    try:
        return json.load(open(f"{work}/drive_{mode}_{n}.json")), json.load(open(f"{work}/echo_{mode}_{n}.json"))
    except (OSError, ValueError):
        return None


def kept_up(d):
    return d["without_echo"] <= 0.001 * d["sent"]


def main():
    work, seconds, sizes = sys.argv[1], sys.argv[2], sys.argv[3].split()
    print("## A fleet's vehicles kept apart: content filter, partitions or none\n")
    print(f"Measured {datetime.date.today().isoformat()} by `bench/vehicle_filter.sh` on {os.cpu_count()} cores "
          f"({platform.system()} {platform.release()}), loopback UDP, aftc's periodic QoS profiles.")
    print(f"N vehicles' SensorSample streams at 1 kHz each ({seconds} s) from one process to N readers in another, "
          "one per vehicle, each echoing its own vehicle's samples back (aftc-bench-vehicle-filter). filter: a "
          "content filter on vehicle_id (writer-side, aftc's VehicleFilterFactory); partition: one publisher and subscriber "
          "per vehicle in the "
          "partition vehicle_<id> (what aftc uses); none: every reader hears every vehicle and drops the others' samples. CPU in cores "
          "over the span; foreign: samples received for other vehicles and dropped.\n")
    print("| vehicles | mode | CPU sender | CPU readers | round trip p50 / p99 / max [us] | foreign samples | without echo |")
    print("|---|---|---|---|---|---|---|")
    rows = {}
    for n in sizes:
        for mode in MODES:
            got = load(work, mode, n)
            if got is None:
                print(f"| {n} | {mode} | failed | | | | |")
                continue
            d, e = rows[(n, mode)] = got
            rt = d["round_trip_us"]
            print(f"| {n} | {mode} | {d['cpu_cores']:.3f} | {e['cpu_cores']:.3f} | {rt['p50']:.0f} / {rt['p99']:.0f} / "
                  f"{rt['max']:.0f} | {e['foreign_samples'] + d['foreign_echoes']} | {d['without_echo']} of {d['sent']} |")
    print()
    for n in sizes:
        f, p = rows.get((n, "filter")), rows.get((n, "partition"))
        if not f or not p:
            continue
        cpu = lambda r: r[0]["cpu_cores"] + r[1]["cpu_cores"]
        state = lambda r: "kept up" if kept_up(r[0]) else f"lost {100.0 * r[0]['without_echo'] / r[0]['sent']:.1f} % of the echoes"
        print(f"- {n} vehicles: partitions {100.0 * (cpu(p) / cpu(f) - 1):+.0f} % CPU (both processes) against the "
              f"filter; filter {state(f)}, partitions {state(p)}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
