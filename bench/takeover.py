#!/usr/bin/env python3
"""The healthy actuator while the other is stuck: Controller I's part or the single-actuator controller.

For the paper's and the comfort design (gains by aftc-design from deploy/config), an actuator
(front or rear) stuck from 0.5 s to the end of a 20 s run on class C at 20 and 72 km/h, aftc-sim
(sampled, 1 kHz, seed 17) runs Controller I and the reconfigured Controller II with
stuck_response controller_i and takeover, and reports the change of each against Controller I
with the same fault: Wk-weighted zs'' RMS and the six indicators (RMS over the run).

  bench/takeover.py --sim build/components/sim/aftc-sim \\
      --design build/components/design/aftc-design [--results docs/results.md]
With --results the table replaces the section takeover of that file.
"""
import datetime
import os
import subprocess
import tempfile

from sim_cases import bench_arguments, machine as measured_on, publish, run_cases

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "deploy", "config")
SIX = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
DESIGNS = {"paper": "vehicle.yaml", "comfort": "vehicle-comfort.yaml"}


def run(sim, gains, vehicle, speed, side, response, work):
    scenario = {
        "name": "takeover", "vehicle": vehicle, "duration_s": 20, "rate_hz": 1000, "seed": 17,
        "road": {"type": "random", "speed_kmh": speed, "iso_class": "C"},
        "fault": {"unit": "newton", "events": [{"t": 0.5, "actuator": side, "kind": "stuck"}]},
        "isolation": {"stuck_response": response},
        "cases": [{"name": "I", "controller": "I", "fault": True}, {"name": "II", "controller": "II", "fault": True}],
    }
    return run_cases(sim, scenario, gains, work)[0]


def change(case, ref):
    cells = ["%+.1f %%" % (100 * (case["comfort"]["zs_ddot_wk_rms"] / ref["comfort"]["zs_ddot_wk_rms"] - 1))]
    cells += ["%+.1f %%" % (100 * (case["rms"][k] / ref["rms"][k] - 1)) for k in SIX]
    return cells


def main():
    a = bench_arguments(__doc__, "takeover")
    machine = measured_on()
    lines = ["Measured %s on %s with aftc-sim (sampled, 1 kHz, seed 17; 20 s, stuck from 0.5 s). Change of the"
             " reconfigured Controller II against Controller I with the same fault." % (
                 datetime.date.today().isoformat(), machine), "",
             "| design | stuck | class C | healthy actuator | Wk zs'' | " + " | ".join(SIX) + " |",
             "|---" * (5 + len(SIX)) + "|"]
    with tempfile.TemporaryDirectory() as work:
        for design, vehicle_file in DESIGNS.items():
            vehicle = os.path.abspath(os.path.join(CONFIG, vehicle_file))
            gains = os.path.join(work, "gains.yaml")
            subprocess.run([a.design, "--config", vehicle, "--out", gains], check=True, capture_output=True)
            for side in ("rear", "front"):
                for speed in (20, 72):
                    for response in ("controller_i", "takeover"):
                        cases = run(a.sim, gains, vehicle, speed, side, response, work)
                        lines.append("| %s | %s | %d km/h | %s | %s |" % (
                            design, side, speed, response, " | ".join(change(cases["II"], cases["I"]))))
    publish("\n".join(lines) + "\n", a.results, "takeover", "bench/takeover.py")


if __name__ == "__main__":
    main()
