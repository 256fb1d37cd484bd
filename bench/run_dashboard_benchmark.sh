#!/usr/bin/env bash
# Does the dashboard slow the control loop? Late commands and sensor-to-command latency of a
# real-time run at 1 kHz (20 s of the paper's random road, Controller II, normal scheduling)
# without a dashboard, and with `aftc-supervisor dashboard` serving two streaming clients (two
# pages' event streams, read by curl). Alternates the two setups twice each; also the dashboard's
# own CPU time. Replaces the section between the "dashboard" markers of bench/RESULTS.md.
#   bench/run_dashboard_benchmark.sh [build-dir]     (about 3 minutes)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
bin="$build/components"
work="$(mktemp -d)"
domain=162
prefix="benchdash$$"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT INT TERM
command -v curl > /dev/null || { echo "run_dashboard_benchmark.sh: needs curl" >&2; exit 2; }
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
cat > "$work/rt.yaml" <<YAML
name: bench-dashboard-1000
vehicle: $here/deploy/config/vehicle.yaml
duration_s: 20
rate_hz: 1000
record_rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
cases: [{name: II_rt, controller: II, fault: false}]
YAML
opts=(--domain "$domain" --topic-prefix "$prefix" --gains "$work/gains.yaml" --log-level warn)

# cpu_s PID: user + system CPU seconds of a process so far
cpu_s() { awk -v hz="$(getconf CLK_TCK)" '{print ($14 + $15) / hz}' "/proc/$1/stat"; }

# measure LABEL CLIENTS: one real-time run, one table row
measure() {
  local label="$1" clients="$2" dash="" url="" cpu0=0 cpu1=0 events=0
  pids=()
  for c in observer controller plant; do
    "$bin/$c/aftc-$c" "${opts[@]}" --scenario "$work/rt.yaml" > "$work/$c.log" 2>&1 &
    pids+=($!)
  done
  if [ "$clients" -gt 0 ]; then
    "$bin/supervisor/aftc-supervisor" "${opts[@]}" dashboard --listen 127.0.0.1:0 > "$work/dash.log" 2>&1 &
    dash=$!; pids+=($dash)
    for _ in $(seq 100); do url="$(grep -o 'http://127.0.0.1:[0-9]*/' "$work/dash.log" | head -n 1 || true)"; [ -n "$url" ] && break; sleep 0.1; done
    [ -n "$url" ] || { echo "the dashboard did not start: $(cat "$work/dash.log")" >&2; exit 1; }
    for i in $(seq "$clients"); do curl -sN "${url}api/stream?window=10" > "$work/client$i.txt" & pids+=($!); done
    cpu0="$(cpu_s "$dash")"
  fi
  "$bin/supervisor/aftc-supervisor" "${opts[@]}" --wait 60 run "$work/rt.yaml" --timing realtime --out "$work/run" \
    > "$work/run.log" 2>&1 || echo "($label: the run reported a failure; figures as recorded)" >&2
  if [ -n "$dash" ]; then
    cpu1="$(cpu_s "$dash")"
    events="$(cat "$work"/client*.txt | grep -c '^event: buckets' || true)"
  fi
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait "${pids[@]}" 2>/dev/null || true; pids=()
  rm -f "$work"/client*.txt
  /usr/bin/python3 - "$work/run/report.json" "$label" "$cpu0" "$cpu1" "$events" "$clients" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["transport"]["cases"][0]
label, cpu0, cpu1, events, clients = sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
l = t["sensor_to_command_us"]; n = max(1, t["samples"]); wall = t.get("wall_s", 20.0)
dash = f"{100 * (cpu1 - cpu0) / wall:.1f}% of a core, {events / max(1, clients) / wall:.1f} events/s per client" if clients else "-"
print(f"| {label} | {t['samples']} | {t['late_commands']} ({100*t['late_commands']/n:.2f}%) | "
      f"{l['p50']:.0f} us | {l['p99']:.0f} us | {l['max']:.0f} us | {dash} |")
PY
  rm -rf "$work/run"
}

section="$work/section.md"
{
  echo "## The dashboard and the control loop: real time, 1 kHz, 20 s random road, Controller II"
  echo
  echo "Measured $(date -u +%Y-%m-%d) on $(nproc) cores ($(uname -m), $(. /etc/os-release && echo "$PRETTY_NAME")) by"
  echo "\`bench/run_dashboard_benchmark.sh\`, normal scheduling, one host over loopback. \"2 clients\": \`aftc-supervisor"
  echo "dashboard\` running with two event streams open (10 s window, 25 pushes/s each, read by curl); its"
  echo "truth reader is best effort (profile dashboard_truth_batch_reader). Its CPU share is measured over the run."
  echo "Load average when it started: $(cut -d' ' -f1-3 /proc/loadavg)."
  echo
  echo "| setup | samples | late commands | sensor-to-command p50 | p99 | max | dashboard |"
  echo "|---|---|---|---|---|---|---|"
  measure "no dashboard" 0
  measure "dashboard, 2 clients" 2
  measure "no dashboard" 0
  measure "dashboard, 2 clients" 2
  echo
  echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)."
} > "$section"
out="$here/bench/RESULTS.md"
/usr/bin/python3 "$here/bench/write_section.py" "$out" dashboard bench/run_dashboard_benchmark.sh < "$section"
cat "$section"
