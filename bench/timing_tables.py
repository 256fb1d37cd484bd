#!/usr/bin/env python3
"""Tables of bench/timing_benchmarks.sh from the runs' report.json (transport section).

  step REPORT                          mean lockstep step [us] over all cases
  stages REPORT LAYOUT MACHINE         the stages section (markdown)
  roundtrip-row REPORT RATE SCHED      one row of the round-trip table (a JSON line)
  rt-figures REPORT                    "p50 p99" of the round trip [us]
  roundtrip ROWS LAYOUT MACHINE        the round-trip section from the rows
  stall REPORT LOG LAYOUT MACHINE LOAD the stall-check section
"""
import os
import datetime
import json
import re
import sys

STAGES = [
    ("sample_to_controller", "sample k: plant publishes -> controller's runner takes it"),
    ("estimate_wait", "controller waits for estimate k (it travels in parallel)"),
    ("controller_compute", "controller computes and publishes command k"),
    ("command_to_plant", "command k: controller publishes -> plant's runner takes it"),
    ("plant_wakeup", "plant's runner takes it -> integration begins"),
    ("plant_integrate", "plant integrates step k (CVODE)"),
    ("plant_publish", "integration done -> sample k+1 stamped (truth k follows)"),
]
PARALLEL = [
    ("observer_compute", "observer: inputs k-1 there -> estimate k published"),
    ("estimate_to_controller", "estimate k: observer publishes -> controller's runner takes it"),
]


def today():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")


def cases(report):
    return json.load(open(report))["transport"]["cases"]


def pooled(cs, name):
    """Mean over all steps (weighted by count); p50/p99/max: the median case's, the largest max."""
    ss = [c["stages_us"][name] for c in cs if name in c.get("stages_us", {})]
    if not ss:
        return None
    n = sum(s["count"] for s in ss)
    mean = sum(s["mean"] * s["count"] for s in ss) / max(1, n)
    med = sorted(ss, key=lambda s: s["p50"])[len(ss) // 2]
    return {"count": n, "mean": mean, "p50": med["p50"], "p99": med["p99"], "max": max(s["max"] for s in ss)}


def cmd_step(report):
    s = pooled(cases(report), "step")
    print(f"{s['mean']:.1f}" if s else "0")


def cmd_stages(report, layout, machine):
    cs = cases(report)
    step = pooled(cs, "step")
    steps = sum(c["samples"] for c in cs)
    wall = sum(c["wall_s"] for c in cs)
    print(f"## Where a lockstep step's time goes ({layout} layout)")
    print()
    print(f"Measured {today()} by `bench/timing_benchmarks.sh --layout {layout}` on: {machine} (when it started).")
    print(f"The paper bump study in lockstep, {len(cs)} cases, {steps} steps in {wall:.2f} s "
          f"({steps / max(wall, 1e-9):.0f} steps/s). From the stage stamps of every step (docs/timing.md);")
    print("mean over all steps, p50 / p99 of the median case, max over all. The critical path's stages add")
    print("up to the step; the observer's stages run in parallel with the plant's integration.")
    print()
    print("| stage | what | mean | p50 | p99 | max | share of the step |")
    print("|---|---|---|---|---|---|---|")
    total = 0.0
    for name, what in STAGES:
        s = pooled(cs, name)
        if not s:
            continue
        total += s["mean"]
        share = f"{100 * s['mean'] / step['mean']:.0f} %" if step else ""
        print(f"| {name} | {what} | {s['mean']:.1f} us | {s['p50']:.1f} us | {s['p99']:.1f} us | {s['max']:.0f} us | {share} |")
    if step:
        print(f"| **step** | sample k published -> sample k+1 published | **{step['mean']:.1f} us** | {step['p50']:.1f} us | "
              f"{step['p99']:.1f} us | {step['max']:.0f} us | (stages sum {total:.1f} us) |")
    for name, what in PARALLEL:
        s = pooled(cs, name)
        if s:
            print(f"| ({name}) | {what} | {s['mean']:.1f} us | {s['p50']:.1f} us | {s['p99']:.1f} us | {s['max']:.0f} us | parallel |")


def cmd_roundtrip_row(report, rate, sched):
    try:
        t = cases(report)[0]
    except (OSError, KeyError, IndexError, ValueError):
        print(json.dumps({"rate": int(rate), "sched": sched, "failed": True}))
        return
    st = t["stages_us"]
    n = max(1, t["samples"])
    pl = t["deadline_missed"].get("plant", {}) if isinstance(t["deadline_missed"], dict) else {}
    print(json.dumps({"rate": int(rate), "sched": sched, "samples": t["samples"], "rt_factor": t["steps_per_s"] / int(rate),
                      "late": t["late_commands"], "late_pct": 100 * t["late_commands"] / n,
                      "over": t["round_trips_over_budget"], "over_pct": 100 * t["round_trips_over_budget"] / n,
                      "never": t["commands_never_arrived"], "plant_late_applied": t.get("applied_after_budget", 0),
                      "rt": st.get("round_trip", {}), "applied": st.get("round_trip_applied", {}),
                      "s2c": t["sensor_to_command_us"], "back": st.get("command_to_plant", {}),
                      "misses": pl.get("reader", "-"), "longest": pl.get("longest_gap_ms", 0),
                      "plant_late": t["plant_late_samples"]}))


def cmd_rt_figures(report):
    rt = cases(report)[0]["stages_us"]["round_trip"]
    print(f"{rt['p50']:.1f} {rt['p99']:.1f}")


def cmd_roundtrip(rows_file, layout, machine):
    rows = [json.loads(l) for l in open(rows_file) if l.strip()]
    print(f"## The loop's round trip in real time ({layout} layout)")
    print()
    print(f"Measured {today()} by `bench/timing_benchmarks.sh --layout {layout}` on: {machine} (when it started).")
    print("10 s of the paper's random road, Controller II. Round trip: the plant publishes sample k -> command k")
    print("reaches the plant's runner (every command that came, late ones too); applied: -> the plant begins the")
    print("step with it. Sensor-to-command: the controller's side only (sample published -> command published);")
    print("way back: command published -> at the plant. Late: the plant held the previous command; over budget:")
    print("round trips longer than the budget (80 % of a period) or commands that never came. Deadline misses:")
    print("the plant's command arrival gaps longer than its deadline (counted from the arrival stamps).")
    print()
    print("| rate | scheduling | samples | real-time factor | round trip p50 | p99 | p99.9 | max | applied p99 | "
          "sensor-to-command p50 / p99 / p99.9 | way back p50 / p99 | late commands | over budget (never came; applied, plant late) | "
          "plant late samples | deadline misses (longest gap) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        sched = "normal" if r["sched"] == "normal" else "SCHED_FIFO 50"
        if r.get("failed"):
            print(f"| {r['rate'] / 1000:g} kHz | {sched} | run failed | | | | | | | | | | | | |")
            continue
        rt, ap, s2c, back = r["rt"], r["applied"], r["s2c"], r["back"]
        g = lambda d, k: f"{d.get(k, 0):.0f}"
        print(f"| {r['rate'] / 1000:g} kHz | {sched} | {r['samples']} | {r['rt_factor']:.2f} | {g(rt, 'p50')} us | {g(rt, 'p99')} us | "
              f"{g(rt, 'p999')} us | {g(rt, 'max')} us | {g(ap, 'p99')} us | {g(s2c, 'p50')} / {g(s2c, 'p99')} / {g(s2c, 'p999')} us | "
              f"{g(back, 'p50')} / {g(back, 'p99')} us | {r['late']} ({r['late_pct']:.2f} %) | {r['over']} ({r['over_pct']:.2f} %) ({r['never']}; {r['plant_late_applied']}) | "
              f"{r['plant_late']} | {r['misses']} ({r['longest']:.1f} ms) |")
    print()
    print("Reading the table: a command is late when it is not at the plant when the plant looks at the end of its")
    print("budget. The round trips over the budget are the late commands plus those that came after the budget")
    print("while the plant itself was late to look (applied: the plant's miss); a command never seen counts in both. The")
    print("controller's sensor-to-command figure is only the way there: the way back (the controller's write,")
    print("the transport and the plant's runner) costs about as much again, so a sensor-to-command p99.9 within")
    print("the budget still leaves the round trip's tail above it — the late fraction is the share of round trips")
    print("beyond the budget, not of sensor-to-command figures. The plant's own wait (its runner takes the")
    print("command -> its step begins) comes on top in \"applied\" but does not make a command late (the stamp decides).")


def cmd_stall(report, log, layout, machine, load):
    try:
        j = json.load(open(report))
        cs = j["transport"]["cases"]
        retries = j["transport"].get("lockstep_retries", 0)
    except (OSError, KeyError, ValueError):
        cs, retries = [], "?"
    text = open(log).read() if log else ""
    stalls = re.findall(r"run \d+ stalled: (.*)", text)
    steps = sum(c["samples"] for c in cs)
    wall = sum(c["wall_s"] for c in cs)
    step = pooled(cs, "step")
    print(f"## Lockstep stall check ({layout} layout)")
    print()
    print(f"Measured {today()} by `bench/timing_benchmarks.sh --layout {layout}` on: {machine}; load average")
    print(f"{load} when it started, plus {os.environ.get('STALL_LOAD', 'one busy loop (nice 19)')} during the run.")
    print(f"{len(cs)} lockstep cases of 1 s (1000 steps each, random road, Controller II), {steps} steps in {wall:.1f} s")
    if step:
        print(f"(step p50 {step['p50']:.0f} us, p99 {step['p99']:.0f} us, longest step {step['max'] / 1000:.1f} ms).")
    print(f"Cases that stalled (no progress for 10 s, run again): {retries}.")
    for s in stalls[:10]:
        print(f"- stalled: {s}")


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    {"step": cmd_step, "stages": cmd_stages, "roundtrip-row": cmd_roundtrip_row, "rt-figures": cmd_rt_figures,
     "roundtrip": cmd_roundtrip, "stall": cmd_stall}[cmd](*args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
