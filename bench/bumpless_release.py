#!/usr/bin/env python3
"""A stuck actuator and its release: no command beyond the limit, no wind-up, a bumpless return.

For the paper's and the comfort design, an actuator (front or rear) stuck on class C at 20 km/h
(2-8 s) and in the middle of the paper's bump (bump at 1 s, stuck at 1.2 s, freed at 6 s), with
the ideal actuator and with a plant saturating at the force limit behind the hydraulic lag
(1/60 s, declared in the vehicle file so that the design uses it), aftc-sim (sampled, 1 kHz,
seeded) runs Controller I, the paper's Controller II (reconfigure false) and the reconfigured
Controller II, and reports per case:
  - the largest |command| [N] against the force limit;
  - the release step: the largest one-sample step of the stuck actuator's applied force in the
    second after its release, in % of that actuator's fault-free force range (max - min, the
    same controller without the fault);
  - the reconfigured Controller II against Controller I with the same fault: the worst of the
    six indicators (RMS over the run) in %.

  bench/bumpless_release.py --sim build/components/sim/aftc-sim \
      --design build/components/design/aftc-design [--results docs/results.md]
With --results the table replaces the section bumpless-release of that file .
"""
import csv
import datetime
import os
import subprocess
import tempfile

import yaml

from sim_cases import bench_arguments, machine as measured_on, publish, run_cases

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "deploy", "config")
SIX = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
LAG_S = 1.0 / 60
DESIGNS = {"paper": "vehicle.yaml", "comfort": "vehicle-comfort.yaml"}
ROADS = {  # name -> (road, stuck at, freed at)
    "class C 20 km/h": ({"type": "random", "speed_kmh": 20, "iso_class": "C"}, 2.0, 8.0),
    "mid-bump 45 km/h": ({"type": "bump", "speed_kmh": 45, "height_m": 0.1, "length_m": 5, "start_s": 1.0}, 1.2, 6.0),
}
CASES = [
    {"name": "I_nofault", "controller": "I", "fault": False},
    {"name": "II_nofault", "controller": "II", "fault": False},
    {"name": "I", "controller": "I", "fault": True},
    {"name": "II_paper", "controller": "II", "fault": True, "reconfigure": False},
    {"name": "II_reconfigured", "controller": "II", "fault": True},
]
REFERENCE = {"I": "I_nofault", "II_paper": "II_nofault", "II_reconfigured": "II_nofault"}


def vehicle_file(base, lag, work):
    with open(os.path.join(CONFIG, base)) as f:
        v = yaml.safe_load(f)
    if lag:
        v.setdefault("actuator", {})["time_constant_s"] = LAG_S
    path = os.path.join(work, ("lag-" if lag else "") + base)
    with open(path, "w") as f:
        yaml.safe_dump(v, f)
    return path


def column(path, name):
    with open(path) as f:
        rows = csv.DictReader(f)
        return [(float(r["t"]), float(r[name])) for r in rows]


def release_step(path, side, t_free):
    force = column(path, "force_" + side)
    steps = [abs(b[1] - a[1]) for a, b in zip(force, force[1:]) if t_free <= b[0] < t_free + 1.0]
    return max(steps)


def force_range(path, side):
    force = [v for _, v in column(path, "force_" + side)]
    return max(force) - min(force)


def peak_command(path):
    return max(max(abs(float(r["u_f"])), abs(float(r["u_r"]))) for r in csv.DictReader(open(path)))


def run(sim, gains, vehicle, road, side, t_stuck, t_free, saturating, work):
    scenario = {
        "name": "release", "vehicle": vehicle, "duration_s": 10, "rate_hz": 1000, "seed": 17, "road": road,
        "fault": {"unit": "newton", "events": [{"t": t_stuck, "actuator": side, "kind": "stuck"},
                                               {"t": t_free, "actuator": side, "kind": "clear"}]},
        "cases": CASES,
    }
    if saturating:
        scenario["plant"] = {"saturation": True}
    return run_cases(sim, scenario, gains, work)


def rows_for(sim, gains, vehicle, variant, work):
    lines = []
    for road_name, (road, t_stuck, t_free) in ROADS.items():
        for side in ("front", "rear"):
            cases, out_dir = run(sim, gains, vehicle, road, side, t_stuck, t_free, variant[1], work)
            s = side[0]
            cells = []
            for name in ("I", "II_paper", "II_reconfigured"):
                csv_path = os.path.join(out_dir, name + ".csv")
                ref = os.path.join(out_dir, REFERENCE[name] + ".csv")
                step = 100 * release_step(csv_path, s, t_free) / force_range(ref, s)
                cells.append("%.0f / %.1f %%" % (peak_command(csv_path), step))
            worst = max((cases["II_reconfigured"]["rms"][k] / cases["I"]["rms"][k] - 1, k) for k in SIX)
            lines.append("| %s | %s | %s stuck | %s | %+.2f %% (%s) |" % (
                variant[0], road_name, side, " | ".join(cells), 100 * worst[0], worst[1]))
    return lines


def main():
    a = bench_arguments(__doc__, "bumpless-release",
                        lambda p: p.add_argument("--designs", default=",".join(DESIGNS), help="which of " + ",".join(DESIGNS)))
    machine = measured_on()
    lines = ["Measured %s on %s with aftc-sim (sampled, 1 kHz, seed 17; force limit 3000 N). Per controller:"
             " largest |command| [N] / release step [%% of the fault-free force range]; last column: reconfigured"
             " II against I, worst of the six indicators (RMS over the run)." % (datetime.date.today().isoformat(), machine), "",
             "| design, plant | road | fault | I | II (paper) | II reconfigured | II reconfigured vs I |",
             "|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for design in a.designs.split(","):
            for lag in (False, True):
                vehicle = vehicle_file(DESIGNS[design], lag, work)
                gains = os.path.join(work, "gains.yaml")
                subprocess.run([a.design, "--config", vehicle, "--out", gains], check=True, capture_output=True)
                variant = (design + (", 1/60 s lag, saturating" if lag else ", ideal"), lag)
                lines += rows_for(a.sim, gains, vehicle, variant, work)
    publish("\n".join(lines) + "\n", a.results, "bumpless-release", "bench/bumpless_release.py")


if __name__ == "__main__":
    main()
