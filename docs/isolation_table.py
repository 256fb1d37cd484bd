#!/usr/bin/env python3
"""How well aftc's fault isolation tells the fault kinds apart (docs/isolation_table.md).

aftc-sim (sampled, 1 kHz, seed 1) runs each true fault kind -- none, a 300 N step offset, the
paper's ramp, a loss of effectiveness to 30/50/70 % and a stuck actuator -- on the front, the rear
and both actuators, on class C at 20 km/h and the paper's bump at 45 km/h, under Controller I and
the reconfigured Controller II, for the paper's and the comfort design, with the ideal actuator
and with a 1/60 s lag declared in the vehicle file (gains from aftc-design for each).

For each faulty actuator the scored samples are those where the true fault is present in the
isolator's own sense (over the trailing 0.5 s window, |mean| or rms of the force it adds above
the 12.5 N active threshold: a loss with no command, or a stuck actuator that holds what is
commanded, is no fault to see) and has been for ALLOWANCE_S without a break (the isolation delay
allowed); a fault-free run scores all its samples. Each row gives the share of the scored samples isolated as each kind,
and for a loss the median |eff_hat - eff| over the samples isolated as a loss.

  docs/isolation_table.py --sim build/components/sim/aftc-sim \
      --design build/components/design/aftc-design [--out docs/isolation_table.md]
"""
import argparse
import collections
import csv
import datetime
import os
import platform
import statistics
import subprocess
import tempfile

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "deploy", "config")
ALLOWANCE_S = 1.0   # isolation delay allowed once the fault is present [s]
WINDOW_S = 0.5      # the isolator's window (isolation.window_s) [s]
ACTIVE_N = 12.5     # the isolator's active threshold (isolation.active_threshold_n) [N]
RATE_HZ = 1000
UNIT_N = 50.0       # one fault unit of the recording (design.fault_gain_n)
DURATION_S = 8.0
KINDS = ["none", "additive", "loss", "stuck"]  # the recording's iso_f/iso_r codes 0..3
ROADS = {  # name -> (road, fault onset [s]: on the bump, halfway over it)
    "class C 20 km/h": ({"type": "random", "speed_kmh": 20, "iso_class": "C"}, 1.0),
    "bump 45 km/h": ({"type": "bump", "speed_kmh": 45, "height_m": 0.1, "length_m": 5, "start_s": 2.0}, 2.2),
}
# true kind -> (label, events builder(onset, actuator), expected isolated kind, true effectiveness)
FAULTS = [
    ("none", lambda t, a: [], "none", None),
    ("offset 300 N", lambda t, a: [{"t": t, "actuator": a, "kind": "offset", "value": 300}], "additive", None),
    ("paper ramp (+5 units/s)", lambda t, a: [{"t": t, "actuator": a, "kind": "ramp", "value": 250}], "additive", None),
    ("loss to 30 %", lambda t, a: [{"t": t, "actuator": a, "kind": "loss", "value": 0.3}], "loss", 0.3),
    ("loss to 50 %", lambda t, a: [{"t": t, "actuator": a, "kind": "loss", "value": 0.5}], "loss", 0.5),
    ("loss to 70 %", lambda t, a: [{"t": t, "actuator": a, "kind": "loss", "value": 0.7}], "loss", 0.7),
    ("stuck", lambda t, a: [{"t": t, "actuator": a, "kind": "stuck"}], "stuck", None),
]
VARIANTS = {  # name -> (vehicle file, lag declared [s])
    "paper": ("vehicle.yaml", 0.0),
    "paper, 1/60 s lag": ("vehicle.yaml", 1.0 / 60),
    "comfort": ("vehicle-comfort.yaml", 0.0),
    "comfort, 1/60 s lag": ("vehicle-comfort.yaml", 1.0 / 60),
}
CASES = [{"name": "I", "controller": "I", "fault": True}, {"name": "II", "controller": "II", "fault": True}]


def prepare(design, variant, work):
    base, tau = VARIANTS[variant]
    with open(os.path.join(CONFIG, base)) as f:
        v = yaml.safe_load(f)
    v.setdefault("actuator", {})["time_constant_s"] = tau
    vehicle = os.path.join(work, "vehicle.yaml")
    with open(vehicle, "w") as f:
        yaml.safe_dump(v, f)
    gains = os.path.join(work, "gains.yaml")
    subprocess.run([design, "--config", vehicle, "--out", gains], capture_output=True, check=True)
    return vehicle, gains


ISOLATION = {}  # isolation section of every scenario (--isolation KEY=VALUE)


def run(sim, vehicle, gains, road, events, work):
    s = {"name": "isolation", "vehicle": vehicle, "duration_s": DURATION_S, "rate_hz": 1000, "time_mode": "sampled",
         "seed": 1, "road": road, "fault": {"unit": "newton", "events": events} if events else {"unit": "newton"},
         "cases": CASES}
    if not events:
        s.pop("fault")
    if ISOLATION:
        s["isolation"] = ISOLATION
    path = os.path.join(work, "scenario.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(s, f)
    out = os.path.join(work, "run")
    subprocess.run([sim, "--scenario", path, "--gains", gains, "--out", out], capture_output=True, check=True)
    return out


def active_flags(values_n, window):
    """Per sample: the true fault is present in the isolator's sense over the trailing window
    (|mean| or rms above the active threshold)."""
    out, s, ss = [], 0.0, 0.0
    for k, v in enumerate(values_n):
        s += v
        ss += v * v
        if k >= window:
            s -= values_n[k - window]
            ss -= values_n[k - window] ** 2
        n = min(k + 1, window)
        out.append(abs(s / n) > ACTIVE_N or (max(ss, 0.0) / n) ** 0.5 > ACTIVE_N)
    return out


def score(csv_path, sides, true_eff, unit_n):
    """Shares of the isolated kinds over the scored samples of the faulty sides (all samples of
    a fault-free run): where the true fault has been present for ALLOWANCE_S without a break."""
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    shares = collections.Counter()
    errors = []
    allowance = int(round(ALLOWANCE_S * RATE_HZ))
    for side, faulty in sides.items():
        active = active_flags([float(r["f_" + side]) * unit_n for r in rows], int(WINDOW_S * RATE_HZ))
        run = 0
        for r, on in zip(rows, active):
            run = run + 1 if on else 0
            if faulty and run < allowance:
                continue
            kind = KINDS[int(r["iso_" + side])]
            shares[kind] += 1
            if kind == "loss" and true_eff is not None:
                errors.append(abs(float(r["eff_hat_" + side]) - true_eff))
    return shares, (statistics.median(errors) if errors else None)


def table(sim, design):
    lines = []
    head = ["variant", "controller", "road", "true kind", "on", "scored"] + [f"as {k}" for k in KINDS] + \
           ["true kind's share", "median abs(eff_hat - eff)"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    with tempfile.TemporaryDirectory() as work:
        for variant in VARIANTS:
            vehicle, gains = prepare(design, variant, work)
            for road_name, (road, onset) in ROADS.items():
                for label, events_of, expected, eff in FAULTS:
                    for actuator in (["both"] if label == "none" else ["front", "rear", "both"]):
                        out = run(sim, vehicle, gains, road, events_of(onset, actuator), work)
                        if label == "none":
                            sides = {"f": False, "r": False}
                        else:
                            sides = {k: True for k, on in (("f", actuator != "rear"), ("r", actuator != "front")) if on}
                        for case in ("I", "II"):
                            shares, err = score(os.path.join(out, case + ".csv"), sides, eff, UNIT_N)
                            total = sum(shares.values())
                            cells = [variant, case, road_name, label, "-" if label == "none" else actuator, str(total)]
                            cells += [f"{100 * shares[k] / total:.1f} %" for k in KINDS]
                            cells += [f"{100 * shares[expected] / total:.1f} %", "-" if err is None else f"{err:.3f}"]
                            lines.append("| " + " | ".join(cells) + " |")
                            print(lines[-1], flush=True)
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--design", required=True)
    ap.add_argument("--out", help="markdown file to write (default: stdout only)")
    ap.add_argument("--isolation", action="append", default=[], metavar="KEY=VALUE",
                    help="an isolation setting for every run (scenario section isolation:), repeatable")
    ap.add_argument("--variants", help="comma-separated subset of: " + ", ".join(VARIANTS))
    a = ap.parse_args()
    for kv in a.isolation:
        key, value = kv.split("=", 1)
        ISOLATION[key] = yaml.safe_load(value)
    if a.variants:
        for v in list(VARIANTS):
            if v not in a.variants.split(","):
                del VARIANTS[v]
    lines = table(a.sim, a.design)
    text = (f"# Fault isolation: true kind against isolated kind\n\n"
            f"Generated by `docs/isolation_table.py` on {datetime.date.today()} (a {os.cpu_count()}-core "
            f"{platform.machine()} machine, {platform.system()}): aftc-sim sampled at 1 kHz, seed 1, faults from 1 s (class C) or halfway "
            f"over the bump (2.2 s), "
            f"{DURATION_S:g} s runs; scored where the true fault has been present for {ALLOWANCE_S:g} s "
            f"(fault-free: every sample). Shares of the scored samples per isolated kind.\n\n" + "\n".join(lines) + "\n")
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
