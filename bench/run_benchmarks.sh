#!/usr/bin/env bash
# Runs the benchmarks and writes bench/RESULTS.md (not a test: numbers, not pass/fail):
#   - design time (both observer methods)
#   - single-process reference run speed (paper bump study)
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

start_components() {  # scenario rate
  pids=()
  for c in observer controller plant; do
    "$bin/$c/aftc-$c" --domain "$domain" --scenario "$1" --rate "$2" --gains "$work/gains.yaml" --log-level warn \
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
  echo "A shared 2-core VM: maxima are scheduling noise; percentiles are the figures to read."
  echo
  echo "## Design (aftc-design, both syntheses and verification)"
  echo '```'
  "$build/bench/aftc-bench-design" 5
  echo '```'
  echo
  echo "## Single-process reference run (aftc-sim cores, sampled, CVODE rtol 1e-6)"
  echo '```'
  "$build/bench/aftc-bench-sim"
  "$build/bench/aftc-bench-sim" "$here/deploy/scenarios/paper-random.yaml"
  echo '```'
  echo
  echo "## Over loopback DDS: real time, 10 s of the paper's random road, Controller II"
  echo
  echo "| rate | samples | late commands | sensor-to-command p50 | p99 | p99.9 | max | deadline misses (plant reader) |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$out.tmp"

for rate in 1000 2000 5000; do
  cat > "$work/rt$rate.yaml" <<YAML
name: bench-realtime-$rate
vehicle: $here/deploy/config/vehicle.yaml
duration_s: 10
rate_hz: $rate
record_rate_hz: $rate
road: {type: random, speed_kmh: 20, iso_class: C}
cases: [{name: II_rt, controller: II, fault: false}]
YAML
  start_components "$work/rt$rate.yaml" "$rate"
  "$bin/supervisor/aftc-supervisor" --domain "$domain" --rate "$rate" --gains "$work/gains.yaml" --log-level warn --wait 60 \
    run "$work/rt$rate.yaml" --timing realtime --out "$work/rt$rate" > "$work/rt$rate.log" 2>&1 || true
  stop_components
  /usr/bin/python3 - "$work/rt$rate/report.json" "$rate" >> "$out.tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["transport"]["cases"][0]; l = t["sensor_to_command_us"]
n = max(1, t["samples"])
print(f"| {int(sys.argv[2])/1000:g} kHz | {t['samples']} | {t['late_commands']} ({100*t['late_commands']/n:.2f}%) | "
      f"{l['p50']:.0f} us | {l['p99']:.0f} us | {l['p999']:.0f} us | {l['max']:.0f} us | {t['deadline_missed']['plant_reader']} |")
PY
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
mv "$out.tmp" "$out"
cat "$out"
