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
out="$here/bench/RESULTS.md"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null

start_components() {  # scenario rate [extra options]
  pids=()
  local scenario="$1" rate="$2"; shift 2
  for c in observer controller plant; do
    "$bin/$c/aftc-$c" --domain "$domain" --scenario "$scenario" --rate "$rate" --gains "$work/gains.yaml" --log-level warn "$@" \
      > "$work/$c.log" 2>&1 &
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
    /usr/bin/python3 - "$work/study-$integrator/summary.json" "$integrator" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall = float(sys.argv[4]) - float(sys.argv[3])
cases = s["runs"] * len(s["groups"][0]["cases"])
print(f"paper-random, integrator {sys.argv[2]}: {s['complete_runs']} of {s['runs']} runs x {len(s['groups'][0]['cases'])} cases "
      f"(10 s each) on {s['worker_threads']} worker threads: {s['elapsed_s']:.1f} s ({wall:.1f} s with design load and start), "
      f"{cases * 10 / s['elapsed_s']:.0f}x real time in total")
PY
  done
  echo '```'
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
  echo "| rate | scheduling | samples | real-time factor | late commands | plant late samples / re-anchors | sensor-to-command p50 | p99 | p99.9 | max | deadline misses (plant reader) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
} > "$out.tmp"

for sched in normal fifo; do
for rate in 1000 2000 5000; do
  extra=(); [ "$sched" = fifo ] && extra=(--rt-priority 50)
  cat > "$work/rt$rate.yaml" <<YAML
name: bench-realtime-$rate
vehicle: $here/deploy/config/vehicle.yaml
duration_s: 10
rate_hz: $rate
record_rate_hz: $rate
road: {type: random, speed_kmh: 20, iso_class: C}
cases: [{name: II_rt, controller: II, fault: false}]
YAML
  start_components "$work/rt$rate.yaml" "$rate" "${extra[@]}"
  "$bin/supervisor/aftc-supervisor" --domain "$domain" --rate "$rate" --gains "$work/gains.yaml" --log-level warn --wait 60 \
    run "$work/rt$rate.yaml" --timing realtime --out "$work/rt$rate" > "$work/rt$rate.log" 2>&1 || true
  stop_components
  /usr/bin/python3 - "$work/rt$rate/report.json" "$rate" "$sched" >> "$out.tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["transport"]["cases"][0]; l = t["sensor_to_command_us"]
n = max(1, t["samples"])
sched = "normal" if sys.argv[3] == "normal" else "SCHED_FIFO 50"
print(f"| {int(sys.argv[2])/1000:g} kHz | {sched} | {t['samples']} | {t['steps_per_s'] / int(sys.argv[2]):.2f} | {t['late_commands']} ({100*t['late_commands']/n:.2f}%) | "
      f"{t['plant_late_samples']} ({100*t['plant_late_samples']/(10*int(sys.argv[2])):.2f}%) / {t['plant_schedule_overruns']} | "
      f"{l['p50']:.0f} us | {l['p99']:.0f} us | {l['p999']:.0f} us | {l['max']:.0f} us | {t['deadline_missed']['plant_reader']} |")
PY
  rm -rf "$work/rt$rate"
done
done

start_components "$here/deploy/scenarios/paper-bump.yaml" 1000
"$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --log-level warn --wait 60 \
  run "$here/deploy/scenarios/paper-bump.yaml" --out "$work/lock" > "$work/lock.log" 2>&1
stop_components
"$bin/sim/aftc-sim" --scenario "$here/deploy/scenarios/paper-bump.yaml" --gains "$work/gains.yaml" --out "$work/sim" > /dev/null
/usr/bin/python3 - "$work/lock/report.json" "$work/sim/report.json" >> "$out.tmp" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2]))
cases = d["transport"]["cases"]
steps = sum(c["samples"] for c in cases); wall = sum(c["wall_s"] for c in cases)
print()
print("## Over loopback DDS: lockstep, the paper bump study (6 cases x 10 000 steps)")
print()
print(f"- DDS lockstep: {steps} steps in {wall:.2f} s = {steps/wall:.0f} steps/s ({steps/wall/1000:.1f}x real time at 1 kHz)")
print(f"- aftc-sim (same cores, one process, two worker threads): {steps} steps in {s['elapsed_s']:.2f} s = {steps/s['elapsed_s']:.0f} steps/s")
lat = [c["sensor_to_command_us"]["p50"] for c in cases]
print(f"- sensor-to-command p50 per case: {', '.join(f'{x:.0f}' for x in lat)} us")
PY
cat >> "$out.tmp" <<'TXT'

## Reading the figures

- At 1 kHz p99 is below 500 us in every run. Late commands vary from run to run on the shared
  2-core machine: with `--rt-priority 50` (SCHED_FIFO for plant, observer and controller) 0-0.3 %
  (four runs on 2026-12-12: 0.28 %, 0.00 %, 0.02 %, 0.01 %), with normal scheduling 0.1-0.6 %
  (preemption on 2 shared cores). Late commands count only the controller's misses; the plant's
  own (a sample published more than the budget after its due time) are the next column: at 1 kHz
  0-0.2 %. 2 kHz keeps real time (late commands 0.03-0.4 %, plant late samples up to 2 % with
  normal scheduling). 5 kHz does not: one plant -> controller -> plant round trip (two DDS hops
  plus the CVODE step) takes about as long as the 200 us period, so the plant, which gives every
  command its budget from the sample's publication, is late on nearly every sample, re-anchors
  its schedule thousands of times and runs at about half of real time (and under SCHED_FIFO the
  normal-priority recorder falls behind: the run is cut).
- Lockstep runs at about 3.4x real time: each step needs two DDS hops on the critical path
  (command k -> plant, sample k+1 -> controller; the observer's estimate travels in parallel),
  about 140 us each way with four processes on two cores. The single-process reference run does
  the same work at about 90x real time.
- Deadline-miss counters of Fast DDS 2.9.1 are not reliable under load (occasional bursts of
  counted misses while data flows, seen in the live demo); aftc's liveness decisions use the age
  of the last health message instead.
TXT
# keep the section of bench/run_multihost_benchmarks.sh (it needs root and runs separately)
if [ -f "$out" ] && grep -q '<!-- multihost:begin' "$out"; then
  { echo; sed -n '/<!-- multihost:begin/,/<!-- multihost:end -->/p' "$out"; } >> "$out.tmp"
fi
mv "$out.tmp" "$out"
cat "$out"
