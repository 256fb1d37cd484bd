#!/usr/bin/env python3
"""The wheelbase preview against passive and the comfort controller without it.

Gains by aftc-design from deploy/config/vehicle-preview.yaml (the comfort design with the
preview; the comfort controller without it is the same Controller I with the preview off). aftc-sim
(sampled, 1 kHz, seed 7, 60 s, rear delayed) on ISO class C at 20 and 72 km/h and class D at
40 km/h: passive, comfort, preview with the believed speed right and 10 % off either way (the
delay measured from the road, the default), and 10 % off with the delay not measured
(track_delay false: only the averaging over the speed's uncertainty); and the paper's bump
(100 mm x 5 m, 45 km/h, 6 s) with the rear delayed and at the same time as the front. Reports the
Wk-weighted zs'' RMS, its change against passive and against comfort, and the six indicators
against passive.

  bench/preview.py --sim build/components/sim/aftc-sim \\
      --design build/components/design/aftc-design [--results docs/results.md]
With --results the table replaces the section preview of that file.
"""
import datetime
import os
import subprocess
import tempfile

from sim_cases import bench_arguments, machine as measured_on, publish, run_cases

HERE = os.path.dirname(os.path.abspath(__file__))
VEHICLE = os.path.abspath(os.path.join(HERE, "..", "deploy", "config", "vehicle-preview.yaml"))
SIX = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
ROADS = [("C", 20), ("C", 72), ("D", 40)]
VARIANTS = [("preview", {}), ("preview, speed +10 %", {"speed_error": 0.1}),
            ("preview, speed -10 %", {"speed_error": -0.1}),
            ("preview, speed +10 %, delay not measured", {"speed_error": 0.1, "track_delay": False}),
            ("preview, speed -10 %, delay not measured", {"speed_error": -0.1, "track_delay": False})]


def scenario(name, road, duration, preview):
    return {"name": name, "vehicle": VEHICLE, "duration_s": duration, "rate_hz": 1000, "seed": 7, "road": road,
            "preview": preview,
            "cases": [{"name": "passive", "controller": "passive"},
                      {"name": "comfort", "controller": "I", "preview": False},
                      {"name": "preview", "controller": "I"}]}


def wk(case):
    return case["comfort"]["zs_ddot_wk_rms"]


def row(label, case, passive, comfort):
    cells = ["%.4f" % wk(case), "%+.1f %%" % (100 * (wk(case) / wk(passive) - 1)),
             "%+.1f %%" % (100 * (wk(case) / wk(comfort) - 1))]
    cells += ["%+.1f %%" % (100 * (case["rms"][k] / passive["rms"][k] - 1)) for k in SIX]
    return "| %s | %s |" % (label, " | ".join(cells))


def road_rows(sim, gains, work, title, road, duration, variants):
    lines = []
    for label, preview in variants:
        cases = run_cases(sim, scenario("preview", road, duration, preview), gains, work)[0]
        if not lines:
            lines.append(row("%s: passive" % title, cases["passive"], cases["passive"], cases["comfort"]))
            lines.append(row("%s: comfort" % title, cases["comfort"], cases["passive"], cases["comfort"]))
        lines.append(row("%s: %s" % (title, label), cases["preview"], cases["passive"], cases["comfort"]))
    return lines


def main():
    a = bench_arguments(__doc__, "preview")
    machine = measured_on()
    lines = ["Measured %s on %s with aftc-sim (sampled, 1 kHz, seed 7; random roads 60 s, rear delayed)."
             " Wk zs'' RMS [m/s^2], its change against passive and against the comfort controller without"
             " preview, and the six indicators against passive." % (datetime.date.today().isoformat(), machine), "",
             "| road: case | Wk zs'' | vs passive | vs comfort | " + " | ".join(SIX) + " |",
             "|---" * (4 + len(SIX)) + "|"]
    with tempfile.TemporaryDirectory() as work:
        gains = os.path.join(work, "gains.yaml")
        subprocess.run([a.design, "--config", VEHICLE, "--out", gains], check=True, capture_output=True)
        for iso_class, kmh in ROADS:
            road = {"type": "random", "speed_kmh": kmh, "iso_class": iso_class, "rear": "delayed"}
            lines += road_rows(a.sim, gains, work, "class %s %d km/h" % (iso_class, kmh), road, 60, VARIANTS)
        for rear in ("delayed", "identical"):
            road = {"type": "bump", "speed_kmh": 45, "height_m": 0.1, "length_m": 5, "start_s": 1.0, "rear": rear}
            lines += road_rows(a.sim, gains, work, "paper bump, rear %s" % rear, road, 6, VARIANTS[:1])
    publish("\n".join(lines) + "\n", a.results, "preview", "bench/preview.py")


if __name__ == "__main__":
    main()
