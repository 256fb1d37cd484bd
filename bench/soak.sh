#!/usr/bin/env bash
# Soak benchmark (not a test): a real-time run at 1 kHz over loopback DDS, recorded by the
# supervisor, with a component killed (or frozen) and restarted every PERIOD seconds, in turn:
# observer SIGKILL, controller SIGKILL, observer SIGSTOP/SIGCONT. Writes bench/SOAK.md: for each
# event how fast it was noticed and what was done, the time to recover after the restart, the
# late commands, and whether the recording is complete (every sample, no gap).
# The plant is not killed: it is the simulated vehicle and the recorder's source (its loss is
# covered by tests/dds/test_plant_lost.sh).
# Usage: bench/soak.sh [build-dir] [duration_s=600] [period_s=30]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; duration="${2:-600}"; period="${3:-30}"
bin="$build/components"
work="$build/bench/soak"; rm -rf "$work"; mkdir -p "$work"
domain=89
common=(--domain "$domain" --topic-prefix "soak$$" --log-level warn)
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do kill -CONT "$p" 2>/dev/null || true; kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT INT TERM
cat > "$work/soak.yaml" <<YAML
name: soak
description: class-C random road at 20 km/h, a 300 N offset fault on both actuators from t = 1 s
vehicle: $here/deploy/config/vehicle.yaml
duration_s: $duration
rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events: [{t: 1.0, actuator: both, kind: offset, value: 300}]
cases: [{name: II_soak, controller: II, fault: true}]
YAML
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
declare -A pid
start() { "$bin/$1/aftc-$1" "${common[@]}" --scenario "$work/soak.yaml" --gains "$work/gains.yaml" >> "$work/$1.log" 2>&1 &
          pid[$1]=$!; pids+=($!); }
for c in observer controller plant; do start "$c"; done
"$bin/supervisor/aftc-supervisor" "${common[@]}" --gains "$work/gains.yaml" --wait 30 run "$work/soak.yaml" \
  --timing realtime --out "$work/run" > "$work/supervisor.log" 2>&1 &
run_pid=$!; pids+=($run_pid)
csv="$work/run/II_soak.csv"
sim_t() { local t; t=$(tail -n 2 "$csv" 2>/dev/null | head -n 1 | cut -d, -f1) || true; [[ "$t" =~ ^[0-9.]+$ ]] && echo "$t" || echo 0; }
# The plant runs on absolute deadlines, so simulated time follows the wall clock: once the
# recording has started, events are scheduled by the clock (sleep), not by polling the CSV, which
# would fork processes at a high rate and disturb the loop being measured.
for _ in $(seq 600); do awk -v a="$(sim_t)" 'BEGIN{exit !(a > 0.5)}' && break; sleep 0.1; done
t0=$(awk -v w="${EPOCHREALTIME}" -v s="$(sim_t)" 'BEGIN{printf "%.3f", w - s - 0.1}')  # CSV lags ~0.1 s
at() { local d; d=$(awk -v t0="$t0" -v t="$1" -v w="${EPOCHREALTIME}" 'BEGIN{d = t0 + t - w; if (d < 0) d = 0; printf "%.3f", d}'); sleep "$d"; }
# CLOCK_MONOTONIC [ns], the clock of the recording's stamp_ns: events are placed in simulated
# time by it (the plant's simulated time lags the wall clock after it re-anchored its schedule).
mono_ns() { /usr/bin/python3 -c 'import time; print(time.monotonic_ns())'; }
sim_now() { awk -v t0="$t0" -v w="${EPOCHREALTIME}" 'BEGIN{printf "%.3f", w - t0}'; }
events="["; n=0
for ((t = period; t < duration - 5; t += period)); do
  at "$t"; kill -0 "$run_pid" 2>/dev/null || break
  case $((n % 3)) in
    0) comp=observer; sig=SIGKILL;;
    1) comp=controller; sig=SIGKILL;;
    2) comp=observer; sig=SIGSTOP;;
  esac
  t_kill=$(sim_now); s_kill=$(mono_ns)
  if [ "$sig" = SIGKILL ]; then kill -KILL "${pid[$comp]}"; wait "${pid[$comp]}" 2>/dev/null || true; else kill -STOP "${pid[$comp]}"; fi
  at "$((t + 1))"
  t_restart=$(sim_now); s_restart=$(mono_ns)  # just before: python's own start-up is not counted
  if [ "$sig" = SIGKILL ]; then start "$comp"; else kill -CONT "${pid[$comp]}"; fi
  [ $n -gt 0 ] && events+=","
  events+="{\"component\": \"$comp\", \"signal\": \"$sig\", \"stamp_kill_ns\": $s_kill, \"stamp_restart_ns\": $s_restart}"
  n=$((n + 1))
  echo "$(date +%T) t ~ $t_kill s (wall clock since start): $sig $comp, back at ~ $t_restart s"
done
events+="]"; echo "$events" > "$work/events.json"
wait "$run_pid" || echo "the supervisor's run failed (see $work/supervisor.log)"
{
  echo "# Soak: $duration s real time at 1 kHz, a component killed or frozen every $period s"
  echo
  echo "Measured $(date -u +%Y-%m-%d) by \`bench/soak.sh\` on $(nproc) cores ($(uname -sr)), loopback UDP."
  echo "Class-C random road at 20 km/h, Controller II compensating a 300 N offset fault on both actuators."
  echo "Events in turn: observer SIGKILL, controller SIGKILL, observer SIGSTOP; restarted (SIGCONT) 1 s later."
  echo "\"noticed after\" counts loop periods from the component's last output to the first sample handled"
  echo "in the degraded mode. Event times are simulated times: of the first sample the plant published after"
  echo "the event (CLOCK_MONOTONIC stamps of the recording); they fall behind the wall clock whenever the plant"
  echo "fell behind its schedule and re-anchored it. Recovery times are wall-clock seconds from the restart."
  echo
  python3 "$here/tests/dds/outages.py" report "$csv" --events "$work/events.json" --samples $((duration * 1000)) \
    > "$work/report.txt" 2>&1 && rc=0 || rc=$?
  head -n -2 "$work/report.txt"
  echo
  if [ $rc -eq 0 ]; then
    python3 - "$work/report.txt" "$work/run/report.json" <<'PY'
import json, sys
totals = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
rep = json.load(open(sys.argv[2]))
tr = rep["transport"]["cases"][0] if rep.get("transport", {}).get("cases") else {"sensor_to_command_us": {"p50": float("nan"), "p99": float("nan"), "max": float("nan")}}
if totals["lost"] == 0 and totals["samples"] == totals["expected"]:
    print(f"Recording complete: {totals['samples']} samples, no gap (checked sample by sample).")
else:
    print(f"Recording NOT complete: {totals['samples']} of {totals['expected']} samples, {totals['lost']} lost in "
          f"{totals['gaps']} gaps (truth samples the recorder never received; the CSV shows the gaps).")
print(f"Late or missing commands: {totals['late_commands']} in all, {totals['late_outside_outages']} outside the "
      f"controller outages ({100.0 * totals['late_outside_outages'] / totals['samples']:.2f} %).")
print(f"Sensor-to-command latency: p50 {tr['sensor_to_command_us']['p50']:.0f} us, p99 {tr['sensor_to_command_us']['p99']:.0f} us, "
      f"max {tr['sensor_to_command_us']['max']:.0f} us.")
for c, s in totals["summary"].items():
    print(f"{c}: {s['events']} events, noticed within {s['noticed_max_ms']:.0f} ms at worst, "
          f"recovered within {s['recovered_max_s']:.2f} s of the restart at worst.")
PY
  else
    echo "**The recording check failed:** $(tail -n 1 "$work/report.txt")"
  fi
} > "$here/bench/SOAK.md"
cat "$here/bench/SOAK.md"
