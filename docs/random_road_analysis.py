#!/usr/bin/env python3
"""The paper's random-road study over seeds, measured with aftc-sim.

Usage: python3 docs/random_road_analysis.py [--build BUILD_DIR] [--seeds N] [--out FILE.md]

The paper gives no table for its random-road study; this script measures Controller I's
deflection increase and Controller II's deviation under the fault over seeds, and why the
increase is what it is (docs/results.md, "The random-road study"). Controller I and the
half-car are linear (no saturation, no lift-off in the paper scenarios), so the response to
road + fault is the response to the road plus the response to the fault alone (checked here
sample by sample). Controller I's deflection increase under the fault is therefore fixed by two
measured signals: the deflection the road causes and the deflection the fault alone causes (on
a flat road). The script runs, with the shipped scenarios and one set of gains:
  - paper-random for seeds 1..N (cases I and II, with and without the fault),
  - the random study's fault and the bump study's fault on a flat road (Controller I),
  - paper-bump without the fault (Controller I),
and reports per seed: road-only and fault-only deflection RMS, the superposition error, the
measured increases, Controller II's largest deviation from fault-free, the road's ISO 8608
roughness measured on the profile it drove (against its class), and how the figures scale
with the fault size: the fault scale x (equivalently M) at which Controller I's increase on the
random road would reach +30 %, Controller II's deviation with a fault that large (a rerun), and
what that fault force does on the bump (where the paper's Table 2 gives +41 % / +45 %).
Standard library only. Exit codes: 0 ok, 2 bad input or a failed run.
"""

import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIX = ["zs_ddot", "phi_ddot", "defl_f", "defl_r", "tire_load_f", "tire_load_r"]
DEFL = ["defl_f", "defl_r"]
N0_PER_M = 0.1  # ISO 8608's reference spatial frequency n0


def fail(msg):
    print("random_road_analysis: " + msg, file=sys.stderr)
    sys.exit(2)


def load_csv(path, keys):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(path + ": empty time series")
    return {k: [float(r[k]) for r in rows] for k in keys}


def rms(x):
    return math.sqrt(sum(v * v for v in x) / len(x))


def roughness_gq(t, q, speed_m_s):
    """ISO 8608's roughness Gq(n0) [m^3] of a road profile q(t) driven at speed_m_s, from its
    increments over one sample: where Gd(n) = Gq (n0/n)^2, E[(q(x + dx) - q(x))^2] =
    2 pi^2 n0^2 Gq dx for dx far below the road's correlation length (1/(2 pi cutoff))."""
    dx = speed_m_s * (t[1] - t[0])
    mean_square = sum((b - a) ** 2 for a, b in zip(q, q[1:])) / (len(q) - 1)
    return mean_square / (2 * math.pi ** 2 * N0_PER_M ** 2 * dx)


def road_of(name):
    """The speed [m/s] and ISO 8608 class of a shipped random-road scenario."""
    path = os.path.join(ROOT, "deploy", "scenarios", name + ".yaml")
    text = open(path).read()
    speed = re.search(r"^  speed_kmh: ([0-9.]+)$", text, flags=re.M)
    iso = re.search(r"^  iso_class: ([A-H])$", text, flags=re.M)
    if not speed or not iso:
        fail(path + ": expected 'speed_kmh:' and 'iso_class:' in its road")
    return float(speed.group(1)) / 3.6, iso.group(1)


def scenario_text(name, seed=None, flat=False, cases=(), fault_scale=1.0):
    """A shipped scenario with its vehicle path made absolute, optionally another seed, a flat
    road, its ramp faults scaled, and its own list of cases. Each edit is checked to have happened."""
    path = os.path.join(ROOT, "deploy", "scenarios", name + ".yaml")
    text = open(path).read()
    text, n = re.subn(r"^vehicle: \.\./config/", "vehicle: " + os.path.join(ROOT, "deploy", "config") + "/",
                      text, flags=re.M)
    if n != 1:
        fail(path + ": expected one 'vehicle: ../config/...' line")
    text = text.split("\npaper_reference:")[0] + "\n"
    if seed is not None:
        text, n = re.subn(r"^seed: \d+$", "seed: %d" % seed, text, flags=re.M)
        if n != 1:
            fail(path + ": expected one 'seed:' line")
    if flat:
        text, n = re.subn(r"^road:\n(?:  .*\n)+", "road:\n  type: flat\n", text, flags=re.M)
        if n != 1:
            fail(path + ": expected one 'road:' block")
    if fault_scale != 1.0:
        text, n = re.subn(r"kind: ramp, value: (-?[0-9.]+)",
                          lambda m: "kind: ramp, value: %.6g" % (float(m.group(1)) * fault_scale), text)
        if n == 0:
            fail(path + ": expected ramp fault events to scale")
    if "\ncases:" in text:
        fail(path + ": has its own cases; this script sets them")
    text += "cases:\n" + "".join("  - {controller: %s, fault: %s}\n" % (c, f) for c, f in cases)
    return text


def run_sim(sim, gains, work, tag, text):
    scen = os.path.join(work, tag + ".yaml")
    out = os.path.join(work, tag)
    with open(scen, "w") as f:
        f.write(text)
    r = subprocess.run([sim, "--scenario", scen, "--gains", gains, "--out", out, "--json"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail("aftc-sim on %s failed (rc %d): %s" % (tag, r.returncode, r.stderr.strip()[-400:]))
    report = json.loads(r.stdout)
    return out, {c["name"]: c for c in report["cases"]}


def increase(road, fault, scale, key):
    return rms([a + scale * b for a, b in zip(road[key], fault[key])]) / rms(road[key]) - 1


def scale_for(road, fault, target):
    """Smallest fault scale (step 0.01) at which both deflections rise by the given fraction."""
    s = 0.0
    while min(increase(road, fault, s, k) for k in DEFL) < target:
        s += 0.01
        if s > 100:
            return float("inf")
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="CMake build directory")
    ap.add_argument("--seeds", type=int, default=12, help="random-road seeds 1..N (default 12)")
    ap.add_argument("--out", help="also write the report (Markdown) to this file")
    a = ap.parse_args()
    if a.seeds < 1:
        fail("--seeds: %d: must be >= 1" % a.seeds)
    sim = os.path.join(a.build, "components", "sim", "aftc-sim")
    design = os.path.join(a.build, "components", "design", "aftc-design")
    for p in (sim, design):
        if not os.access(p, os.X_OK):
            fail("--build: %s: not found or not executable (build first)" % p)

    lines = []
    with tempfile.TemporaryDirectory(prefix="aftc-random-analysis-") as work:
        gains = os.path.join(work, "gains.yaml")
        r = subprocess.run([design, "--config", os.path.join(ROOT, "deploy", "config", "vehicle.yaml"),
                            "--out", gains], capture_output=True, text=True)
        if r.returncode != 0:
            fail("aftc-design failed: " + r.stderr.strip()[-400:])
        keys = SIX
        one = [("I", "true")]
        d, _ = run_sim(sim, gains, work, "random_fault_flat", scenario_text("paper-random", flat=True, cases=one))
        random_fault = load_csv(os.path.join(d, "I_fault.csv"), keys)
        d, _ = run_sim(sim, gains, work, "bump_fault_flat", scenario_text("paper-bump", flat=True, cases=one))
        bump_fault = load_csv(os.path.join(d, "I_fault.csv"), keys)
        d, _ = run_sim(sim, gains, work, "bump", scenario_text("paper-bump", cases=[("I", "false"), ("I", "true")]))
        bump_road = load_csv(os.path.join(d, "I_nofault.csv"), keys)
        bump_both = load_csv(os.path.join(d, "I_fault.csv"), keys)

        lines.append("Fault alone on a flat road, Controller I: deflection RMS random-study fault "
                     "%.2f / %.2f mm, bump-study fault %.2f / %.2f mm (front / rear)."
                     % tuple(1e3 * rms(f[k]) for f in (random_fault, bump_fault) for k in DEFL))
        lines.append("")
        lines.append("| seed | road-only defl. [mm] | fault/road | superposition error | I: defl. increase "
                     "| II: largest deviation | fault x for +30 % | II deviation at that x | bump defl. increase at that x |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        worst_sup = 0.0
        speed_m_s, iso_class = road_of("paper-random")
        roughness = []
        for seed in range(1, a.seeds + 1):
            cases = [("I", "false"), ("I", "true"), ("II", "false"), ("II", "true")]
            d, rep = run_sim(sim, gains, work, "random_%d" % seed, scenario_text("paper-random", seed=seed, cases=cases))
            road = load_csv(os.path.join(d, "I_nofault.csv"), keys + ["t", "road_f"])
            roughness.append(roughness_gq(road["t"], road["road_f"], speed_m_s))
            both = load_csv(os.path.join(d, "I_fault.csv"), keys)
            sup = max(max(abs(x - (y + z)) for x, y, z in zip(both[k], road[k], random_fault[k])) / max(abs(x) for x in both[k])
                      for k in keys)
            worst_sup = max(worst_sup, sup)
            measured = [rep["I_fault"]["rms"][k] / rep["I_nofault"]["rms"][k] - 1 for k in DEFL]
            dev = max(abs(rep["II_fault"]["rms"][k] / rep["II_nofault"]["rms"][k] - 1) for k in SIX)
            x = scale_for(road, random_fault, 0.30)
            bump_at_x = [increase(bump_road, bump_fault, x, k) for k in DEFL]
            _, rep_x = run_sim(sim, gains, work, "random_%d_x" % seed,
                               scenario_text("paper-random", seed=seed, cases=cases[2:], fault_scale=x))
            dev_x = max(abs(rep_x["II_fault"]["rms"][k] / rep_x["II_nofault"]["rms"][k] - 1) for k in SIX)
            lines.append("| %d | %.2f / %.2f | %.2f / %.2f | %.0e | %+.1f %% / %+.1f %% | %.2f %% | %.2f | %.2f %% | %+.0f %% / %+.0f %% |" % (
                seed, 1e3 * rms(road["defl_f"]), 1e3 * rms(road["defl_r"]),
                rms(random_fault["defl_f"]) / rms(road["defl_f"]), rms(random_fault["defl_r"]) / rms(road["defl_r"]),
                sup, 100 * measured[0], 100 * measured[1], 100 * dev, x, 100 * dev_x, 100 * bump_at_x[0], 100 * bump_at_x[1]))
        bump_sup = max(max(abs(x - (y + z)) for x, y, z in zip(bump_both[k], bump_road[k], bump_fault[k])) / max(abs(x) for x in bump_both[k])
                       for k in keys)
        bump_inc = [increase(bump_road, bump_fault, 1.0, k) for k in DEFL]
        lines.append("")
        lines.append("Bump study at the paper's fault size (x = 1): deflection %+.1f %% / %+.1f %% (paper Table 2: "
                     "+41 %% / +45 %%); superposition error %.0e." % (100 * bump_inc[0], 100 * bump_inc[1], bump_sup))
        lines.append("Road roughness of the profiles driven (front), ISO 8608 Gq(n0) [1e-6 m^3] from their increments "
                     "over one sample, seeds 1..%d: %s (class %s: %d)." % (
                         a.seeds, ", ".join("%.1f" % (1e6 * g) for g in roughness), iso_class,
                         16 * 4 ** (ord(iso_class) - ord("A"))))
        lines.append("Superposition error: largest |both - (road only + fault only)| over the largest |both|, "
                     "on all six indicators (CVODE rtol 1e-6); worst on the random road %.0e." % worst_sup)
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
