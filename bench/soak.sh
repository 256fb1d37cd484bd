#!/usr/bin/env bash
# Soak benchmark (not a test): a real-time run at 1 kHz over loopback DDS in one process layout,
# recorded by the supervisor, with one of the layout's processes killed (SIGKILL, restarted 1 s
# later) or frozen (SIGSTOP, SIGCONT 1 s later) every PERIOD seconds, in turn:
#   separate: observer KILL, controller KILL, plant KILL, observer STOP, controller STOP, plant STOP
#   ecu:      ECU process (observer + controller) KILL, plant KILL, ECU STOP, plant STOP
#   single:   the one process (plant, observer, controller) KILL, then STOP
# The loop runs with SCHED_FIFO 50 where permitted (as `launch` does). Writes the layout's section
# of bench/SOAK.md: for each event how fast it was noticed and what was done, the time to recover,
# the late commands, whether the recording is complete (every sample, no gap), and each process's
# resident memory (RSS) from 60 s after its start to its end.
# A killed plant ends the recorded run: the vehicle's state dies with it, and a new plant process
# starts from rest. The supervisor's run then ends (its samples stop), and once the new plant is
# up a new run is recorded for the rest of the soak: run/, run-2/, ... one directory per plant
# lifetime, each complete up to its end.
# Usage: bench/soak.sh [build-dir] [duration_s=600] [period_s=30] [layout=separate] [domain=89]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; duration="${2:-600}"; period="${3:-30}"; layout="${4:-separate}"; domain="${5:-89}"
case "$layout" in
  separate) procs=(observer controller plant); plan=(observer:KILL controller:KILL plant:KILL observer:STOP controller:STOP plant:STOP);;
  ecu) procs=(ecu plant); plan=(ecu:KILL plant:KILL ecu:STOP plant:STOP);;
  single) procs=(single); plan=(single:KILL single:STOP);;
  *) echo "soak.sh: layout '$layout' is not one of separate, ecu, single" >&2; exit 2;;
esac
bin="$build/components"
work="$build/bench/soak-$layout"; rm -rf "$work"; mkdir -p "$work"
common=(--domain "$domain" --topic-prefix "soak$$" --log-level warn)
rt=(--rt-priority 50)
pids=()
cleanup() {
  for p in "${pids[@]:-}"; do kill -CONT "$p" 2>/dev/null || true; kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT INT TERM
scenario() {  # $1: its duration [s]
cat <<YAML
name: soak
description: class-C random road at 20 km/h, a 300 N offset fault on both actuators from t = 1 s
vehicle: $here/deploy/config/vehicle.yaml
duration_s: $1
rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events: [{t: 1.0, actuator: both, kind: offset, value: 300}]
cases: [{name: II_soak, controller: II, fault: true}]
YAML
}
scenario "$duration" > "$work/soak.yaml"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
declare -A pid
start() {
  local exe=("$bin/$1/aftc-$1")
  case "$1" in
    ecu) exe=("$bin/node/aftc-node" --components observer,controller);;
    single) exe=("$bin/node/aftc-node" --components observer,controller,plant);;
  esac
  "${exe[@]}" "${common[@]}" "${rt[@]}" --scenario "$work/soak.yaml" --gains "$work/gains.yaml" >> "$work/$1.log" 2>&1 &
  pid[$1]=$!; pids+=($!)
}
for c in "${procs[@]}"; do start "$c"; done
segment=1
record() {  # the supervisor's run of segment $segment, $1 s long, into run/ (1) or run-N/
  local dir="$work/run"; [ "$segment" -gt 1 ] && dir="$work/run-$segment"
  "$bin/supervisor/aftc-supervisor" "${common[@]}" --gains "$work/gains.yaml" --wait 30 run "$2" \
    --timing realtime --out "$dir" >> "$work/supervisor.log" 2>&1 &
  run_pid=$!; pids+=($run_pid)
}
record "$duration" "$work/soak.yaml"
# Resident memory of every process every 10 s: seconds since the soak began, name, pid, VmRSS [kB].
( while [ ! -e "$work/done" ]; do
    for f in "$work"/*.pid; do
      [ -e "$f" ] || continue; p=$(cat "$f")
      r=$(awk '/^VmRSS/ {print $2}' "/proc/$p/status" 2>/dev/null) && [ -n "$r" ] && echo "$SECONDS $(basename "$f" .pid) $p $r"
    done
    sleep 10
  done ) > "$work/rss.txt" &
pids+=($!)
note_pids() { for c in "${procs[@]}"; do echo "${pid[$c]}" > "$work/$c.pid"; done; echo "$run_pid" > "$work/supervisor.pid"; }
note_pids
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
events="["; n=0
for ((t = period; t < duration - 5; t += period)); do
  at "$t"; kill -0 "$run_pid" 2>/dev/null || break
  comp=${plan[$((n % ${#plan[@]}))]%%:*}; sig=SIG${plan[$((n % ${#plan[@]}))]##*:}
  s_kill=$(mono_ns); w_kill=${EPOCHREALTIME}
  if [ "$sig" = SIGKILL ]; then kill -KILL "${pid[$comp]}"; wait "${pid[$comp]}" 2>/dev/null || true; else kill -STOP "${pid[$comp]}"; fi
  at "$((t + 1))"
  s_restart=$(mono_ns)  # just before: python's own start-up is not counted
  if [ "$sig" = SIGKILL ]; then start "$comp"; note_pids; else kill -CONT "${pid[$comp]}"; fi
  [ $n -gt 0 ] && events+=","
  events+="{\"component\": \"$comp\", \"signal\": \"$sig\", \"stamp_kill_ns\": $s_kill, \"stamp_restart_ns\": $s_restart, \"wall_kill_s\": $w_kill, \"segment\": $segment"
  if [ "$sig" = SIGKILL ] && { [ "$comp" = plant ] || [ "$comp" = single ]; }; then
    # The recorded run ended with its plant: the supervisor gives up on it once its samples have
    # stopped for 2 s; then the rest of the soak is a new run with the new plant.
    wait "$run_pid" 2>/dev/null || true
    segment=$((segment + 1)); rest=$((duration - t - 3))
    scenario "$rest" > "$work/soak-$segment.yaml"
    s_record=$(mono_ns)
    record "$rest" "$work/soak-$segment.yaml"; note_pids
    events+=", \"ends_segment\": true, \"stamp_next_run_ns\": $s_record"
  fi
  events+="}"
  n=$((n + 1))
  echo "$(date +%T) $sig $comp, back 1 s later"
done
events+="]"; echo "$events" > "$work/events.json"
wait "$run_pid" || echo "the supervisor's run failed (see $work/supervisor.log)"
touch "$work/done"
python3 "$here/bench/soak_report.py" "$work" "$layout" "$duration" "$period" "${plan[*]}" \
  | python3 "$here/bench/write_section.py" "$here/bench/SOAK.md" "soak-$layout" bench/soak.sh
sed -n "/soak-$layout:begin/,/soak-$layout:end/p" "$here/bench/SOAK.md"
