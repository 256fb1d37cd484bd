#!/usr/bin/env bash
# Several vehicles on one domain (vehicle ids 1..N, one loop each): the scaling table for
# N = 1, 2, 4, 8 in lockstep and real time — steps/s per vehicle, late commands, CPU per vehicle.
# Not a test (numbers, not pass/fail); writes the fleet section of bench/RESULTS.md.
# Layout node: one aftc-node runs the whole fleet (--vehicles 1-N: each vehicle's plant, observer
# and controller on one runner thread, the vehicles spread over --runner-threads, default
# aftc-node's: one per vehicle up to the cores, one fewer with --rt-priority); its CPU is shared
# out evenly among the vehicles.
# --rt-priority N: the components' loop threads at SCHED_FIFO N (default 0: normal scheduling).
# A lockstep case is 30 s of the road (--lockstep-s), long enough that a run's start-up does not
# weigh on its CPU per step; a real-time case 5 s.
# Usage: bench/fleet_benchmarks.sh [--layout separate|ecu|single|node] [--sizes "1 2 4 8"] [--rt-priority N]
#        [--runner-threads N] [--lockstep-s S] [build-dir]
# (about 4 minutes with the defaults)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
layout=separate; sizes="1 2 4 8"; build="$here/build"; rt_priority=0; runner_threads=0; lockstep_s=30
while [ $# -gt 0 ]; do
  case "$1" in
    --layout) layout="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --rt-priority) rt_priority="$2"; shift 2 ;;
    --runner-threads) runner_threads="$2"; shift 2 ;;
    --lockstep-s) lockstep_s="$2"; shift 2 ;;
    *) build="$1"; shift ;;
  esac
done
bin="$build/components"
work="$(mktemp -d)"
domain=193
pids=(); declare -A vehicle_pids=()
source "$here/bench/bench_lib.sh"
cleanup() { stop_all; rm -rf "$work"; }
trap cleanup EXIT
results="$here/bench/RESULTS.md"
suffix=""; [ "$layout" = separate ] || suffix="-$layout"
[ "$rt_priority" = 0 ] || suffix+="-fifo"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
random_road_scenario "$work/fleet-lockstep.yaml" bench-fleet 1000 "$lockstep_s"
random_road_scenario "$work/fleet-realtime.yaml" bench-fleet 1000 5
rows="$work/fleet.rows"; : > "$rows"
tck=$(getconf CLK_TCK)
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
for timing in lockstep realtime; do
  for n in $sizes; do
    vehicle_pids=()
    if [ "$layout" = node ]; then
      "$bin/node/aftc-node" --components plant,observer,controller --vehicles "1-$n" --domain "$domain" \
        --runner-threads "$runner_threads" --scenario "$work/fleet-$timing.yaml" --rate 1000 --gains "$work/gains.yaml" --rt-priority "$rt_priority" --log-level warn \
        > "$work/node$n.log" 2>&1 &
      pids+=($!); for v in $(seq "$n"); do vehicle_pids[$v]=$!; done
    else
      for v in $(seq "$n"); do start_vehicle "$layout" "$v" "$work/fleet-$timing.yaml" 1000 --rt-priority "$rt_priority"; done
    fi
    # every vehicle's components up before the clock starts
    for v in $(seq "$n"); do
      "$bin/supervisor/aftc-supervisor" --domain "$domain" --vehicle-id "$v" --log-level warn --wait 60 status > /dev/null 2>&1 || true
    done
    declare -A before=()
    for v in $(seq "$n"); do before[$v]=$(cpu_ticks ${vehicle_pids[$v]}); done
    t0=$(date +%s.%N)
    sups=()
    for v in $(seq "$n"); do
      "$bin/supervisor/aftc-supervisor" --domain "$domain" --vehicle-id "$v" --gains "$work/gains.yaml" --log-level warn \
        --wait 60 run "$work/fleet-$timing.yaml" --timing "$timing" --out "$work/$timing$n-$v" > "$work/sup-$timing$n-$v.log" 2>&1 &
      sups+=($!)
    done
    for p in "${sups[@]}"; do wait "$p" || true; done
    t1=$(date +%s.%N)
    cpu=""
    share=1; [ "$layout" = node ] && share="$n"  # one process for the fleet: its CPU shared out
    for v in $(seq "$n"); do cpu+="$(( ($(cpu_ticks ${vehicle_pids[$v]}) - ${before[$v]}) / share )) "; done
    stop_all
    reports=(); for v in $(seq "$n"); do reports+=("$work/$timing$n-$v/report.json"); done
    # why a vehicle's run did not complete: its supervisor's first error line
    for v in $(seq "$n"); do
      [ -f "$work/$timing$n-$v/report.json" ] || echo "$timing, $n vehicles, vehicle $v: $(grep -m1 -i 'error\|not found\|incomplete\|stalled\|did not' "$work/sup-$timing$n-$v.log" || echo 'no report')" >> "$work/failures"
    done
    /usr/bin/python3 "$here/bench/fleet_table.py" row "$timing" "$n" "$t0" "$t1" "$tck" "$cpu" "${reports[@]}" >> "$rows"
  done
done
FLEET_RT_PRIORITY="$rt_priority" FLEET_RUNNER_THREADS="$runner_threads" FLEET_LOCKSTEP_S="$lockstep_s" /usr/bin/python3 "$here/bench/fleet_table.py" table "$rows" "$layout" "$(machine)" "$load_before" "$(cut -d' ' -f1-3 /proc/loadavg)" \
  | /usr/bin/python3 "$here/bench/write_section.py" "$results" "fleet$suffix" bench/fleet_benchmarks.sh
{ echo "Runs of the fleet table above that did not complete:"; [ -f "$work/failures" ] && sed 's/^/- /' "$work/failures" || echo "- none"; } \
  | /usr/bin/python3 "$here/bench/write_section.py" "$results" "fleet$suffix-failures" bench/fleet_benchmarks.sh
sed -n "/<!-- fleet$suffix:begin/,/<!-- fleet$suffix:end -->/p" "$results"
