#!/usr/bin/env bash
# Runs the benchmarks and writes bench/RESULTS.md (not a test: numbers, not pass/fail):
#   - design time (both observer methods)
#   - single-process reference run speed (paper bump and random studies, both integrators, CSV
#     on) and the 100-seed random-road study on every core
#   - over loopback DDS: real-time sensor-to-command latency (p50, p99, p99.9, max) and late
#     commands at 1, 2 and 5 kHz; lockstep steps per second against aftc-sim's.
# Usage: bench/run_benchmarks.sh [build-dir]   (about 2 minutes)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
bin="$build/components"
work="$(mktemp -d)"
domain=88
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
# shellcheck source=bench/floor.sh
source "$here/bench/floor.sh"
out="$here/bench/RESULTS.md"
source "$here/bench/bench_lib.sh"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null

# start_components LAYOUT SCENARIO RATE [extra options]: the components in the processes of a
# layout (as `aftc-supervisor launch --layout`): separate (three executables), ecu (the plant and
# aftc-node with observer and controller) or single (one aftc-node).
start_components() {
  pids=()
  local layout="$1" scenario="$2" rate="$3"; shift 3
  local procs=()
  case "$layout" in
    separate) procs=(observer controller plant) ;;
    ecu) procs=(node:observer,controller plant) ;;
    single) procs=(node:observer,controller,plant) ;;
  esac
  for p in "${procs[@]}"; do
    local exe="${p%%:*}" args=()
    [ "$exe" = node ] && args=(--components "${p#*:}")
    "$bin/$exe/aftc-$exe" "${args[@]}" --domain "$domain" --scenario "$scenario" --rate "$rate" --gains "$work/gains.yaml" \
      --log-level warn "$@" > "$work/$exe.log" 2>&1 &
    pids+=($!)
  done
}
stop_components() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait "${pids[@]}" 2>/dev/null || true; pids=(); }

{
  echo "# aftc benchmark results"
  echo
  echo "Measured $(date -u +%Y-%m-%d) by \`bench/run_benchmarks.sh\` on: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs),"
  echo "$(free -g | awk '/Mem:/{print $2}') GiB, $(uname -sr), Fast DDS 2.9.1 (UDP loopback, no shared memory)."
  echo "A shared $(nproc)-core machine: maxima are scheduling noise; percentiles are the figures to read."
  echo "Other scripts write the sections named after them below; \`bench/stress_multiprocess.sh\` runs the"
  echo "multi-process test tier (\`ctest -L multiprocess\`) ROUNDS times, default 10, beside \`stress-ng --cpu 1\`"
  echo "and reports the rounds passed (pass/fail, not figures)."
  echo
  echo "## Design (aftc-design, both syntheses and verification)"
  echo '```'
  "$build/bench/aftc-bench-design" 5
  echo '```'
  echo
  echo "## Single-process reference run (aftc-sim cores, sampled; CVODE rtol 1e-6 or the exact integrator)"
  echo
  echo "One worker thread, gains read from a gains file, each case's CSV written; the best of 3."
  echo "CPU time beside wall time: on a shared machine the wall time includes waiting for a core."
  echo '```'
  for integrator in cvode exact; do
    "$build/bench/aftc-bench-sim" --integrator "$integrator" --gains "$work/gains.yaml"
    "$build/bench/aftc-bench-sim" "$here/deploy/scenarios/paper-random.yaml" --integrator "$integrator" --gains "$work/gains.yaml"
  done
  echo '```'
  echo
  echo "## Study: the paper's random road over 100 seeds (aftc-sim --seeds 1-100, every core, reports only)"
  echo '```'
  for integrator in cvode exact; do
    sed "s/^time_mode: sampled/time_mode: sampled\nplant: {integrator: $integrator}/" "$here/deploy/scenarios/paper-random.yaml" \
      | sed "s|^vehicle: ../config/vehicle.yaml|vehicle: $here/deploy/config/vehicle.yaml|" > "$work/study-$integrator.yaml"
    start=$(date +%s.%N)
    "$bin/sim/aftc-sim" --scenario "$work/study-$integrator.yaml" --gains "$work/gains.yaml" --seeds 1-100 \
      --out "$work/study-$integrator" > /dev/null 2>&1
    end=$(date +%s.%N)
    /usr/bin/python3 - "$work/study-$integrator" "$integrator" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
s.update(json.load(open(sys.argv[1] + "/timing.json")))  # worker_threads, elapsed_s
wall = float(sys.argv[4]) - float(sys.argv[3])
cases = s["runs"] * len(s["groups"][0]["cases"])
print(f"paper-random, integrator {sys.argv[2]}: {s['complete_runs']} of {s['runs']} runs x {len(s['groups'][0]['cases'])} cases "
      f"(10 s each) on {s['worker_threads']} worker threads: {s['elapsed_s']:.1f} s ({wall:.1f} s with design load and start), "
      f"{cases * 10 / s['elapsed_s']:.0f}x real time in total")
PY
  done
  echo '```'
  echo
  echo "## The floor: DDS round trip of a sample-sized message (aftc-bench-ping)"
  echo
  echo "A SensorSample out and echoed back with aftc's participant profile, transport and the loop"
  echo "topics' QoS (periodic writer/reader, deadlines derived from 1 kHz), measured in this run. The loop's"
  echo "figures below are also given as a multiple of it: a lockstep step or a real-time round trip needs"
  echo "one such round trip (sample to the controller, command back) plus the computation."
  echo
  floor_measure "$build/bench" "$domain" "$work" 1000
  floor_table
  echo
  echo "## Over loopback DDS: real time, 10 s of the paper's random road, Controller II"
  echo
  echo "Sensor-to-command: from the plant publishing sample k to the controller publishing command k"
  echo "(CLOCK_MONOTONIC, same host). Late: the command missed its budget (80 % of a period) and the"
  echo "plant held the previous one. Plant late samples: the plant itself published a sample more than the"
  echo "budget after its due time (its own real-time miss, not counted against the controller; % of the run's"
  echo "10 s of samples, also when the recording was cut); re-anchors:"
  echo "it was more than 20 periods behind and moved its schedule. Real-time factor: simulated over wall"
  echo "time of the run (1.00: the plant kept its schedule)."
  echo
  echo "Layouts: separate (plant, observer, controller: three processes), ecu (the plant; observer and"
  echo "controller in one aftc-node), single (one aftc-node); the supervisor recording is a process of its own."
  echo
  echo "Floor ratios: sensor-to-command p50 and p99 over the floor's round trip paced at 1 kHz (the"
  echo "same percentile; two processes for separate and ecu, one process for single)."
  echo
  echo "| rate | layout | scheduling | samples | real-time factor | late commands | plant late samples / re-anchors | sensor-to-command p50 | p99 | p99.9 | max | p50 / floor | p99 / floor | deadline misses (plant reader) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
} > "$out.tmp"

for sched in normal fifo; do
for rate in 1000 2000 5000; do
for layout in separate ecu single; do
  extra=(); [ "$sched" = fifo ] && extra=(--rt-priority 50)
  random_road_scenario "$work/rt$rate.yaml" "bench-realtime-$rate" "$rate" 10
  start_components "$layout" "$work/rt$rate.yaml" "$rate" "${extra[@]}"
  "$bin/supervisor/aftc-supervisor" --domain "$domain" --rate "$rate" --gains "$work/gains.yaml" --log-level warn --wait 60 \
    run "$work/rt$rate.yaml" --timing realtime --out "$work/rt$rate" > "$work/rt$rate.log" 2>&1 || true
  stop_components
  floor_kind=TWO_PACED; [ "$layout" = single ] && floor_kind=ONE_PACED
  floor_p50="FLOOR_${floor_kind}_P50"; floor_p99="FLOOR_${floor_kind}_P99"
  /usr/bin/python3 - "$work/rt$rate/report.json" "$rate" "$sched" "$layout" "${!floor_p50}" "${!floor_p99}" >> "$out.tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["transport"]["cases"][0]; l = t["sensor_to_command_us"]
f50, f99 = float(sys.argv[5]), float(sys.argv[6])
n = max(1, t["samples"])
sched = "normal" if sys.argv[3] == "normal" else "SCHED_FIFO 50"
print(f"| {int(sys.argv[2])/1000:g} kHz | {sys.argv[4]} | {sched} | {t['samples']} | {t['steps_per_s'] / int(sys.argv[2]):.2f} | {t['late_commands']} ({100*t['late_commands']/n:.2f}%) | "
      f"{t['plant_late_samples']} ({100*t['plant_late_samples']/(10*int(sys.argv[2])):.2f}%) / {t['plant_schedule_overruns']} | "
      f"{l['p50']:.0f} us | {l['p99']:.0f} us | {l['p999']:.0f} us | {l['max']:.0f} us | "
      f"{l['p50'] / f50:.1f}x | {l['p99'] / f99:.1f}x | {t['deadline_missed']['plant']['reader']} |")
PY
  rm -rf "$work/rt$rate"
done
done
done

# Lockstep, the paper bump study, in each layout. Per layout the figures go to bash variables for
# the ratio to the DDS floor of the same run: lockstep_steps_per_s[LAYOUT] and lockstep_step_us[LAYOUT]
# (wall time per step: one plant -> controller -> plant round trip plus the plant's CVODE step).
declare -A lockstep_steps_per_s lockstep_step_us
lockstep_load="$(cut -d' ' -f1 /proc/loadavg)"  # before the runs: how quiet the machine was
"$bin/sim/aftc-sim" --scenario "$here/deploy/scenarios/paper-bump.yaml" --gains "$work/gains.yaml" --out "$work/sim" > /dev/null
for layout in separate ecu single; do
  start_components "$layout" "$here/deploy/scenarios/paper-bump.yaml" 1000
  "$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --log-level warn --wait 60 \
    run "$here/deploy/scenarios/paper-bump.yaml" --out "$work/lock_$layout" > "$work/lock_$layout.log" 2>&1
  stop_components
  read -r lockstep_steps_per_s[$layout] lockstep_step_us[$layout] < <(/usr/bin/python3 - "$work/lock_$layout/report.json" <<'PY'
import json, sys
cases = json.load(open(sys.argv[1]))["transport"]["cases"]
steps = sum(c["samples"] for c in cases); wall = sum(c["wall_s"] for c in cases)
print(f"{steps / wall:.0f} {1e6 * wall / steps:.1f}")
PY
)
done
/usr/bin/python3 - "$work/sim/report.json" "$work" "$lockstep_load" "$FLOOR_TWO_FLAT_P50" "$FLOOR_ONE_FLAT_P50" >> "$out.tmp" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
floor = {"separate": float(sys.argv[4]), "ecu": float(sys.argv[4]), "single": float(sys.argv[5])}
print()
print("## Over loopback DDS: lockstep, the paper bump study (6 cases x 10 000 steps)")
print()
print(f"Load average before the lockstep runs: {sys.argv[3]} (1 min). Per step: wall time of one")
print("plant -> controller -> plant round trip with the plant's CVODE step (the observer's estimate travels in parallel).")
print()
print("Per step / floor: the step's wall time over the floor's round trip flat out (p50; two processes")
print("for separate and ecu, one process for single).")
print()
print("| layout | processes | steps | wall | steps/s | real time | per step | per step / floor | sensor-to-command p50 per case |")
print("|---|---|---|---|---|---|---|---|---|")
procs = {"separate": "plant, observer, controller", "ecu": "plant; observer + controller", "single": "plant + observer + controller"}
for layout in ("separate", "ecu", "single"):
    cases = json.load(open(os.path.join(sys.argv[2], f"lock_{layout}", "report.json")))["transport"]["cases"]
    steps = sum(c["samples"] for c in cases); wall = sum(c["wall_s"] for c in cases)
    lat = ", ".join(f"{c['sensor_to_command_us']['p50']:.0f}" for c in cases)
    print(f"| {layout} | {procs[layout]} | {steps} | {wall:.2f} s | {steps / wall:.0f} | {steps / wall / 1000:.1f}x | "
          f"{1e6 * wall / steps:.0f} us | {1e6 * wall / steps / floor[layout]:.1f}x | {lat} us |")
steps = 60000
print()
print(f"aftc-sim (same cores, one process, two worker threads): {steps} steps in {s['elapsed_s']:.2f} s = {steps / s['elapsed_s']:.0f} steps/s "
      f"({steps / s['elapsed_s'] / 1000:.0f}x real time)")
PY
cat >> "$out.tmp" <<'TXT'

## Reading the figures

- The floor is what any loop over Fast DDS pays per step on this machine: the lockstep step is
  one floor round trip (sample to the controller, command back; the observer's estimate travels
  in parallel and the controller waits for it) plus the computation (the stage table of
  bench/timing_benchmarks.sh splits it). Paced at the loop rate the round trip is slower than
  flat out: between two samples the threads sleep and wake up again.
- Real time: "late commands" count the commands not at the plant when it looks at the end of
  their budget (80 % of a period); the plant's own misses (a sample published after its due time)
  are the next column. Where a rate is more than the loop's round trip allows (5 kHz: a 200 us
  period for a round trip of about the floor plus the computation), the plant is late on nearly
  every sample and re-anchors its schedule; the real-time factor then falls below 1.
- Layouts: each process runs its nodes on one runner thread; in ecu and single the nodes of one
  process hand their messages over in that thread (docs/architecture.md, the execution model).
- Deadline misses are counted from the arrival stamps (gaps between commands at the plant longer
  than the deadline, docs/timing.md), not by Fast DDS 2.9.1's counter, which is not reliable
  under load; in lockstep they are not applicable. The round trip (sample published -> command at
  the plant) and where a lockstep step's time goes: the sections of bench/timing_benchmarks.sh.
TXT
# keep the sections of the scripts that run separately: bench/run_multihost_benchmarks.sh (it
# needs root), bench/timing_benchmarks.sh and bench/fleet_benchmarks.sh (any layout),
# bench/run_dashboard_benchmark.sh, and the hand-written account of what was tried for lockstep speed
if [ -f "$out" ]; then
  for name in $(grep -o '<!-- [a-z-]*:begin' "$out" | sed 's/<!-- \(.*\):begin/\1/'); do
    { echo; sed -n "/<!-- $name:begin/,/<!-- $name:end -->/p" "$out"; } >> "$out.tmp"
  done
fi
mv "$out.tmp" "$out"
cat "$out"
