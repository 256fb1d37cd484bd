#!/usr/bin/env python3
"""The actuator lag declared in the vehicle file, and the lag in the plant only (a mismatch).

For the paper's and the comfort design, with a first-order actuator lag of each TAU declared in
the vehicle file (Controller I designed behind it, the observer running behind it, the plant
taking it), aftc-sim (sampled, 1 kHz, seeded) runs every shipped scenario whose road is of the
paper's kind (additive faults or none) and reports, per road:
  - the fault-free Controller II: share of the time with compensation on, isolated kinds;
  - with the paper's fault (paper-random, paper-bump): detection delay, and
    Controller II with the fault against Controller II without it, worst of the six indicators;
  - the mismatch: the ideal actuator in the design and the lag in the plant (scenario plant
    section): the same fault-free figures and the largest fault-free |f_hat| [fault units].

  bench/actuator_lag.py --sim build/components/sim/aftc-sim \
      --design build/components/design/aftc-design [--taus 0.01,0.02] [--out FILE.md]
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import tempfile

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = os.path.join(HERE, "..", "deploy", "scenarios")
CONFIG = os.path.join(HERE, "..", "deploy", "config")
SIX = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
ROADS = ["paper-random", "paper-bump", "iso-class-a", "iso-class-d", "rear-delay-random"]
DESIGNS = {"paper": "vehicle.yaml", "comfort (iso_h2)": "vehicle-comfort.yaml"}


def vehicle_with_lag(base, tau, path):
    with open(os.path.join(CONFIG, base)) as f:
        v = yaml.safe_load(f)
    v.setdefault("actuator", {})["time_constant_s"] = tau
    with open(path, "w") as f:
        yaml.safe_dump(v, f)
    return path


def run(sim, scenario, vehicle, gains, work, plant_tau=None):
    with open(os.path.join(SCENARIOS, scenario + ".yaml")) as f:
        s = yaml.safe_load(f)
    s["vehicle"] = vehicle
    s.pop("sweep", None)
    if plant_tau is not None:
        s.setdefault("plant", {}).update({"actuator_lag": True, "actuator_time_constant_s": plant_tau})
    path = os.path.join(work, scenario + ".yaml")
    with open(path, "w") as f:
        yaml.safe_dump(s, f)
    out = subprocess.run([sim, "--scenario", path, "--gains", gains, "--out", os.path.join(work, "run"), "--json"],
                         capture_output=True, text=True, check=True)
    return {c["name"]: c for c in json.loads(out.stdout)["cases"]}, s


def max_f_hat(work):
    import csv
    m = 0.0
    with open(os.path.join(work, "run", "II_nofault.csv")) as f:
        for row in csv.DictReader(f):
            m = max(m, abs(float(row["fhat_f"])), abs(float(row["fhat_r"])))
    return m


def free_figures(cases):
    c = cases["II_nofault"]
    kinds = "/".join(c["isolation"][s]["kind"] for s in ("front", "rear"))
    return c["compensation_on_fraction"], kinds


def row(sim, design, base, tau, scenario, work):
    declared = vehicle_with_lag(base, tau, os.path.join(work, "declared.yaml"))
    ideal = vehicle_with_lag(base, 0.0, os.path.join(work, "ideal.yaml"))
    cells = [design, f"{tau * 1000:g}", scenario]
    cases, s = run(sim, scenario, declared, os.path.join(work, "declared-gains.yaml"), work)
    on, kinds = free_figures(cases)
    cells += [f"{100 * on:.2f} %", kinds]
    if "II_fault" in cases and any(e.get("kind") in ("ramp", "offset") for e in s.get("fault", {}).get("events", [])):
        f, nf = cases["II_fault"], cases["II_nofault"]
        worst, name = max(((f["rms"][k] / nf["rms"][k] - 1) * 100, k) for k in SIX)
        cells += [f"{f['detection_delay_s']:.3f}", f"{worst:+.2f} % ({name})"]
    else:
        cells += ["-", "-"]
    if tau == 0:  # the ideal actuator: no mismatch to show
        return cells + ["-", "-", "-"]
    cases, _ = run(sim, scenario, ideal, os.path.join(work, "ideal-gains.yaml"), work, plant_tau=tau)
    on, kinds = free_figures(cases)
    cells += [f"{100 * on:.2f} %", kinds, f"{max_f_hat(work):.3f}"]
    return cells


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--design", required=True)
    ap.add_argument("--taus", default="0.01,0.02", help="lags to declare [s], comma-separated")
    ap.add_argument("--out", help="write the table as markdown here (default: stdout)")
    a = ap.parse_args()
    taus = [float(t) for t in a.taus.split(",")]
    head = ["design", "lag [ms]", "scenario", "II fault-free: compensation on", "isolated f/r",
            "paper fault: detection [s]", "II fault vs fault-free, worst", "mismatch: compensation on",
            "mismatch: isolated f/r", "mismatch: max fault-free abs(f_hat) [units]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    with tempfile.TemporaryDirectory() as work:
        for design, base in DESIGNS.items():
            for tau in taus:
                for name, t in (("declared", tau), ("ideal", 0.0)):
                    v = vehicle_with_lag(base, t, os.path.join(work, name + ".yaml"))
                    subprocess.run([a.design, "--config", v, "--out", os.path.join(work, name + "-gains.yaml")],
                                   capture_output=True, check=True)
                for scenario in ROADS:
                    lines.append("| " + " | ".join(row(a.sim, design, base, tau, scenario, work)) + " |")
                    print(lines[-1], flush=True)
    stamp = (f"Measured {datetime.date.today()} on a {os.cpu_count()}-core {platform.machine()} machine "
             f"({platform.system()}), aftc-sim sampled 1 kHz, seed of each scenario.")
    text = stamp + "\n\n" + "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        print(text)


if __name__ == "__main__":
    main()
