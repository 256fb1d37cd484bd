#!/usr/bin/env bash
# Where a step's time goes, and the loop's round trip (not a test: numbers, not pass/fail).
# Writes three sections of bench/RESULTS.md (the rest of the file stays):
#   stages     lockstep, the paper bump study: each stage of a step from the stage stamps
#   roundtrip  real time, 10 s random road: sample published -> command at the plant, p50/p99/
#              p99.9/max, normal scheduling and SCHED_FIFO, late commands against the round trips
#              over the budget, counted deadline misses
#   stall      many short lockstep cases under load: does a case stall, and where
# Usage: bench/timing_benchmarks.sh [--layout separate|ecu|single] [--stall-cases N] [--rates "1000 5000"]
#                                   [--parts "stages roundtrip stall"] [build-dir]
# (about 6 minutes with the defaults). Layouts other than separate name their sections
# stages-LAYOUT, roundtrip-LAYOUT, stall-LAYOUT.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
layout=separate; stall_cases=200; rates="1000 5000"; parts="stages roundtrip stall"; build="$here/build"
while [ $# -gt 0 ]; do
  case "$1" in
    --layout) layout="$2"; shift 2 ;;
    --stall-cases) stall_cases="$2"; shift 2 ;;
    --rates) rates="$2"; shift 2 ;;
    --parts) parts="$2"; shift 2 ;;
    *) build="$1"; shift ;;
  esac
done
bin="$build/components"
work="$(mktemp -d)"
domain=192
pids=(); declare -A vehicle_pids=(); load_pids=()
source "$here/bench/bench_lib.sh"
# shellcheck source=bench/floor.sh
source "$here/bench/floor.sh"
cleanup() { stop_all; for p in "${load_pids[@]:-}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
results="$here/bench/RESULTS.md"
suffix=""; [ "$layout" = separate ] || suffix="-$layout"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
supervisor() { "$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --log-level warn --wait 60 "$@"; }

part() { case " $parts " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
lockstep_step_us=0; rt_round_trip_p50_us=0; rt_round_trip_p99_us=0
# The DDS floor in this run (bench/floor.sh): the figures below are also given as multiples of it,
# two processes' round trip for separate and ecu, one process's for single.
floor_measure "$build/bench" "$domain" "$work" 1000
floor_two_or_one=TWO; floor_where="two processes"
[ "$layout" = single ] && { floor_two_or_one=ONE; floor_where="one process"; }
floor_note() {  # what value_us per_what flat|paced stat
  local kind="${floor_two_or_one}_$(echo "$4" | tr a-z A-Z)" var
  var="FLOOR_${kind}_$5"
  echo
  echo "Against the DDS floor of this run (aftc-bench-ping, $floor_where, $4, $5 ${!var} us): $1 $2 us = $(floor_ratio "$2" "$kind" "$5") $3."
}

# --- stages: lockstep, the paper bump study
if part stages; then
load="$(cut -d' ' -f1-3 /proc/loadavg)"
bump="$here/deploy/scenarios/paper-bump.yaml"
start_vehicle "$layout" 1 "$bump" 1000
supervisor run "$bump" --out "$work/lock" > "$work/lock.log" 2>&1
stop_all
# lockstep_step_us: the mean lockstep step [us] (for a ratio to the DDS floor of the ping benchmark)
lockstep_step_us=$(/usr/bin/python3 "$here/bench/timing_tables.py" step "$work/lock/report.json")
{ /usr/bin/python3 "$here/bench/timing_tables.py" stages "$work/lock/report.json" "$layout" "$(machine); load average $load"
  floor_note "the mean lockstep step" "$lockstep_step_us" "the floor's round trip" flat P50; } \
  | /usr/bin/python3 "$here/bench/write_section.py" "$results" "stages$suffix" bench/timing_benchmarks.sh
fi

# --- round trip: real time, normal and SCHED_FIFO
if part roundtrip; then
rows="$work/roundtrip.rows"; : > "$rows"
load="$(cut -d' ' -f1-3 /proc/loadavg)"
for sched in normal fifo; do
  for rate in $rates; do
    extra=(); [ "$sched" = fifo ] && extra=(--rt-priority 50)
    random_road_scenario "$work/rt$rate.yaml" "bench-roundtrip-$rate" "$rate" 10
    start_vehicle "$layout" 1 "$work/rt$rate.yaml" "$rate" "${extra[@]}"
    supervisor --rate "$rate" run "$work/rt$rate.yaml" --timing realtime --out "$work/rt$rate$sched" > "$work/rt.log" 2>&1 || true
    stop_all
    /usr/bin/python3 "$here/bench/timing_tables.py" roundtrip-row "$work/rt$rate$sched/report.json" "$rate" "$sched" >> "$rows"
  done
done
# rt_round_trip_p50_us / rt_round_trip_p99_us: 1 kHz, normal scheduling (for a ratio to the DDS floor)
read -r rt_round_trip_p50_us rt_round_trip_p99_us < <(/usr/bin/python3 "$here/bench/timing_tables.py" rt-figures "$work/rt1000normal/report.json" 2>/dev/null || echo "0 0")
{ /usr/bin/python3 "$here/bench/timing_tables.py" roundtrip "$rows" "$layout" "$(machine); load average $load"
  floor_note "the 1 kHz round trip (normal scheduling) p50" "$rt_round_trip_p50_us" "the floor's" paced P50
  floor_note "its p99" "$rt_round_trip_p99_us" "the floor's" paced P99; } \
  | /usr/bin/python3 "$here/bench/write_section.py" "$results" "roundtrip$suffix" bench/timing_benchmarks.sh
fi

# --- stall check: many short lockstep cases while the machine is loaded
if part stall; then
{
  echo "name: bench-stall"
  echo "vehicle: $here/deploy/config/vehicle.yaml"
  echo "duration_s: 1"
  echo "rate_hz: 1000"
  echo "road: {type: random, speed_kmh: 20, iso_class: C}"
  echo "cases:"
  for i in $(seq "$stall_cases"); do printf '  - {name: c%04d, controller: II, fault: false}\n' "$i"; done
} > "$work/stall.yaml"
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
if command -v stress-ng > /dev/null; then  # one loaded core on top of whatever else runs
  stress-ng --cpu 1 --quiet > /dev/null 2>&1 & load_pids+=($!); stall_load="stress-ng --cpu 1"
else
  nice -n 19 bash -c 'while :; do :; done' & load_pids+=($!); stall_load="one busy loop (nice 19)"
fi
start_vehicle "$layout" 1 "$work/stall.yaml" 1000
supervisor run "$work/stall.yaml" --out "$work/stall" > "$work/stall.log" 2>&1 || true
stop_all
for p in "${load_pids[@]}"; do kill "$p" 2>/dev/null || true; done; load_pids=()
STALL_LOAD="$stall_load" /usr/bin/python3 "$here/bench/timing_tables.py" stall "$work/stall/report.json" "$work/stall.log" "$layout" "$(machine)" "$load_before" \
  | /usr/bin/python3 "$here/bench/write_section.py" "$results" "stall$suffix" bench/timing_benchmarks.sh
fi
echo "lockstep step ${lockstep_step_us} us; real-time round trip p50 ${rt_round_trip_p50_us} us, p99 ${rt_round_trip_p99_us} us"
for p in $parts; do sed -n "/<!-- $p$suffix:begin/,/<!-- $p$suffix:end -->/p" "$results"; done
