#!/usr/bin/env bash
# Lockstep speed per layout against the DDS floor of the same run: the paper bump study (6 cases x
# 10 000 steps) recorded by `aftc-supervisor run` in its own process, in the separate, ecu and single
# layouts, each ROUNDS times (default 3, the median kept), and aftc-bench-ping's round trip flat out
# (two processes, one process). Writes the section "Lockstep per layout and the floor" of
# bench/RESULTS.md (marker lockstep-layouts; bench/run_benchmarks.sh keeps it).
# Usage: bench/lockstep_layouts.sh [build-dir] [rounds]   (about 3 minutes with 3 rounds)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
rounds="${2:-3}"
bin="$build/components"
work="$(mktemp -d)"
domain=87
pids=()
declare -A vehicle_pids
cleanup() { for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
source "$here/bench/floor.sh"
source "$here/bench/bench_lib.sh"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
scenario="$here/deploy/scenarios/paper-bump.yaml"

load="$(cut -d' ' -f1 /proc/loadavg)"
floor_ping TWO_FLAT "$build/bench" "$domain" "$work" 1000 ping 0
floor_ping ONE_FLAT "$build/bench" "$domain" "$work" 1000 inprocess 0
"$bin/sim/aftc-sim" --scenario "$scenario" --gains "$work/gains.yaml" --out "$work/sim" > /dev/null
for round in $(seq 1 "$rounds"); do
  for layout in separate ecu single; do
    start_vehicle "$layout" 1 "$scenario" 1000
    "$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --log-level warn --wait 60 \
      run "$scenario" --out "$work/lock_${layout}_$round" > "$work/lock_${layout}_$round.log" 2>&1 \
      || { echo "lockstep run failed ($layout, round $round): see below" >&2; cat "$work/lock_${layout}_$round.log" >&2; exit 1; }
    cpu="$(cpu_ticks "${pids[@]}")"
    echo "$cpu" > "$work/cpu_${layout}_$round"
    stop_all
  done
done

section="$(/usr/bin/python3 - "$work" "$rounds" "$load" "$FLOOR_TWO_FLAT_P50" "$FLOOR_ONE_FLAT_P50" "$(machine)" <<'PY'
import json, os, statistics, sys, datetime
work, rounds, load = sys.argv[1], int(sys.argv[2]), sys.argv[3]
floor = {"separate": float(sys.argv[4]), "ecu": float(sys.argv[4]), "single": float(sys.argv[5])}
procs = {"separate": "plant, observer, controller", "ecu": "plant; observer + controller", "single": "plant + observer + controller"}
goal = {"separate": 5, "ecu": 8, "single": 30}
sim = json.load(open(os.path.join(work, "sim", "report.json")))
print("<!-- lockstep-layouts:begin (bench/lockstep_layouts.sh) -->")
print("## Lockstep per layout and the floor (bench/lockstep_layouts.sh)")
print()
print(f"Measured {datetime.date.today()} on {sys.argv[6]}; load average before the runs {load} (1 min).")
print(f"The paper bump study in lockstep (6 cases x 10 000 steps), recorded by `aftc-supervisor run`, {rounds} rounds per")
print("layout, the median round kept; each node process runs its nodes on one runner thread (docs/architecture.md).")
print(f"Floor, measured in the same run (aftc-bench-ping flat out, p50): two processes {floor['separate']:.0f} us, one process {floor['single']:.0f} us.")
print("Per step / floor: a step's wall time over that round trip (two processes for separate and ecu, one for single).")
print()
print("| layout | processes | steps/s (median, all rounds) | real time | per step | per step / floor | goal (real time) |")
print("|---|---|---|---|---|---|---|")
for layout in ("separate", "ecu", "single"):
    rates = []
    for r in range(1, rounds + 1):
        cases = json.load(open(os.path.join(work, f"lock_{layout}_{r}", "report.json")))["transport"]["cases"]
        rates.append(sum(c["samples"] for c in cases) / sum(c["wall_s"] for c in cases))
    m = statistics.median(rates)
    step_us = 1e6 / m
    print(f"| {layout} | {procs[layout]} | {m:.0f} ({', '.join(f'{x:.0f}' for x in rates)}) | {m / 1000:.1f}x | {step_us:.0f} us | "
          f"{step_us / floor[layout]:.1f}x | >= {goal[layout]}x: {'met' if m / 1000 >= goal[layout] else 'missed'} |")
print()
print(f"aftc-sim (the same cores in one process, two worker threads): {60000 / sim['elapsed_s']:.0f} steps/s.")
print("<!-- lockstep-layouts:end -->")
PY
)"
write_results_section lockstep-layouts "$section"
echo "$section"
