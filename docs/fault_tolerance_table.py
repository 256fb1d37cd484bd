#!/usr/bin/env python3
"""Fault kind x controller table of aftc (docs/fault_tolerance_table.md).

Runs aftc-sim (sampled, 1 kHz, seeded) for three fault kinds on two roads -- the paper's bump at
45 km/h and class C at 20 km/h -- with four controllers: passive, Controller I, Controller II as
in the paper (every fault compensated as additive) and Controller II reconfigured on the isolated
fault kind, plus the fault-free Controller II as reference; for each variant of VARIANTS (the
paper's and the comfort design, the hydraulic actuator's lag declared, the plant saturating at the
actuator's force limit), each with gains designed by aftc-design for its vehicle file.

  docs/fault_tolerance_table.py --sim build/components/sim/aftc-sim \
      --design build/components/design/aftc-design [--out docs/fault_tolerance_table.md]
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
SIX = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
ROADS = {
    "bump 45 km/h": {"type": "bump", "speed_kmh": 45, "height_m": 0.1, "length_m": 5, "start_s": 1.5},
    "class C 20 km/h": {"type": "random", "speed_kmh": 20, "iso_class": "C"},
}
FAULTS = {  # fault kind -> (unit, events)
    "additive (paper triangle, both)": ("paper", [
        {"t": 0.3, "actuator": "both", "kind": "ramp", "value": 5},
        {"t": 3.0, "actuator": "both", "kind": "ramp", "value": -5},
        {"t": 5.7, "actuator": "both", "kind": "offset", "value": 0}]),
    "loss 0.5 front from 1 s": ("newton", [{"t": 1.0, "actuator": "front", "kind": "loss", "value": 0.5}]),
    "stuck rear 1.6-8 s": ("newton", [{"t": 1.6, "actuator": "rear", "kind": "stuck"},
                                      {"t": 8.0, "actuator": "rear", "kind": "clear"}]),
}
CONFIG = os.path.join(HERE, "..", "deploy", "config")
# (title, vehicle file, plant section of the scenario)
VARIANTS = [
    ("paper design, ideal actuator", "vehicle.yaml", None),
    ("comfort design (iso_h2), ideal actuator", "vehicle-comfort.yaml", None),
    ("paper design, hydraulic actuator (1/60 s lag declared: plant, observer and Controller I)", "vehicle-hydraulic.yaml", None),
    ("paper design, plant saturating at the 3000 N force limit", "vehicle.yaml", {"saturation": True}),
]
CASES = [
    {"name": "II_nofault", "controller": "II", "fault": False},
    {"name": "passive", "controller": "passive", "fault": True},
    {"name": "I", "controller": "I", "fault": True},
    {"name": "II_paper", "controller": "II", "fault": True, "reconfigure": False},
    {"name": "II_reconfigured", "controller": "II", "fault": True},
]


def run(sim, gains, variant, road, unit, events, work, isolation=None):
    _, vehicle, plant = variant
    scenario = {
        "name": "table", "vehicle": os.path.abspath(os.path.join(CONFIG, vehicle)),
        "duration_s": 10, "rate_hz": 1000, "seed": 17, "road": road,
        "fault": {"unit": unit, "events": events}, "cases": CASES,
    }
    if isolation:
        scenario["isolation"] = isolation
    if plant:
        scenario["plant"] = plant
    path = os.path.join(work, "table.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scenario, f, sort_keys=False)
    out = subprocess.run([sim, "--scenario", path, "--gains", gains, "--out", os.path.join(work, "run"), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return {c["name"]: c for c in json.loads(out)["cases"]}


def limited_text(case):
    """Commands clipped to the actuator's limits, front / rear."""
    return "%d / %d" % (case["limited_samples"]["front"], case["limited_samples"]["rear"])


def isolation_text(case):
    parts = []
    for side in ("front", "rear"):
        i = case["isolation"][side]
        if i["kind"] == "none":
            continue
        extra = ""
        if i["kind"] == "loss":
            extra = " %.2f" % i["effectiveness"]
        if i["kind"] == "stuck":
            extra = " %.0f N" % i["stuck_force_n"]
        delay = " after %.2f s" % i["delay_s"] if i["delay_s"] >= 0 else ""
        parts.append("%s %s%s%s" % (side, i["kind"], extra, delay))
    return ", ".join(parts) or "none"


# Per fault kind, the other response the isolation settings offer, run as one more row.
ALTERNATIVE = {"loss": ({"loss_response": "rescale"}, "II reconfigured, rescale 1/eff"),
               "stuck": ({"stuck_response": "takeover"}, "II reconfigured, single-actuator takeover")}


def table(sim, gains, variant):
    lines = ["\n## %s\n" % variant[0]]
    for road_name, road in ROADS.items():
        for fault_name, (unit, events) in FAULTS.items():
            kind = next((k for k in ALTERNATIVE if any(e["kind"] == k for e in events)), None)
            with tempfile.TemporaryDirectory() as work:
                cases = run(sim, gains, variant, road, unit, events, work)
                if kind:
                    cases["alternative"] = run(sim, gains, variant, road, unit, events, work,
                                               ALTERNATIVE[kind][0])["II_reconfigured"]
            ref = cases["II_nofault"]["rms"]
            lines.append("\n### %s, %s\n" % (road_name, fault_name))
            lines.append("| controller | " + " | ".join(SIX) +
                         " | u_r RMS / peak [N] | limited f / r [samples] | isolated (II reconfigured: acts on it) |")
            lines.append("|---" * (len(SIX) + 4) + "|")
            cells = ["%.4g" % ref[k] for k in SIX]
            lines.append("| II fault-free | " + " | ".join(cells) + " | %.0f / %.0f | %s | - |"
                         % (ref["u_r"], cases["II_nofault"]["peak"]["u_r"], limited_text(cases["II_nofault"])))
            rows = [("passive", "passive"), ("I", "I"), ("II_paper", "II (paper)"), ("II_reconfigured", "II reconfigured")]
            if kind:
                rows.append(("alternative", ALTERNATIVE[kind][1]))
            for name, label in rows:
                c = cases[name]
                cells = ["%.4g (%+.1f %%)" % (c["rms"][k], 100 * (c["rms"][k] / ref[k] - 1)) for k in SIX]
                lines.append("| %s | %s | %.0f / %.0f | %s | %s |" % (label, " | ".join(cells), c["rms"]["u_r"],
                                                                      c["peak"]["u_r"], limited_text(c), isolation_text(c)))
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sim", required=True)
    p.add_argument("--design", required=True, help="aftc-design: the gains of each variant's vehicle file")
    p.add_argument("--out", default=os.path.join(HERE, "fault_tolerance_table.md"))
    p.add_argument("--results", default=os.path.join(HERE, "results.md"),
                   help="also replaces the table between the fault-table markers of this file")
    a = p.parse_args()
    parts = []
    with tempfile.TemporaryDirectory() as work:
        for variant in VARIANTS:
            gains = os.path.join(work, variant[1] + ".gains.yaml")
            if not os.path.exists(gains):
                subprocess.run([a.design, "--config", os.path.join(CONFIG, variant[1]), "--out", gains],
                               check=True, capture_output=True)
            parts.append(table(a.sim, gains, variant))
    body = "\n".join(parts)
    head = ("# Fault kind x controller\n\n"
            "Written by `docs/fault_tolerance_table.py` on %s, %s machine (2-core x86_64 Debian 12); "
            "aftc-sim sampled at 1 kHz, seed 17, 10 s, one section per design and actuator (the vehicle "
            "files of deploy/config/); the bump (100 mm x 5 m) is taken at 1.5 s. RMS of the six "
            "indicators; in brackets the change against Controller II without fault. Isolation: the kind "
            "held longest per actuator, its estimate (median) and the delay from the fault's onset; the "
            "isolation runs in every case, only II reconfigured acts on it.\n"
            % (datetime.date.today().isoformat(), platform.machine()))
    with open(a.out, "w") as f:
        f.write(head + body + "\n")
    begin, end = "<!-- fault-table: begin -->", "<!-- fault-table: end -->"
    with open(a.results) as f:
        text = f.read()
    if begin in text and end in text:
        intro = head.split("\n", 2)[2].strip()
        text = text[:text.index(begin) + len(begin)] + "\n" + intro + "\n" + body + "\n" + text[text.index(end):]
        with open(a.results, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
