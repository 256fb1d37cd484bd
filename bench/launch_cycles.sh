#!/usr/bin/env bash
# Start and stop a live system CYCLES times per layout (default 200 in total, spread over the three
# layouts): `aftc-supervisor launch --autostart` (the plant runs a live real-time run), once every
# component's health is there SIGTERM to launch, which SIGTERMs its components and SIGKILLs any
# still running 5 s later. Counts the cycles in which every process ended within 2 s of SIGTERM
# without SIGKILL, and the slowest stop. Writes the section "Start and stop cycles" of
# bench/RESULTS.md (marker launch-cycles).
# Usage: bench/launch_cycles.sh [build-dir] [cycles]   (about 1 s a cycle)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
cycles="${2:-200}"
bin="$build/components"
work="$(mktemp -d)"
domain=85
launched=""
cleanup() { [ -n "$launched" ] && kill -TERM "$launched" 2>/dev/null; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
source "$here/bench/bench_lib.sh"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
scenario="$here/deploy/scenarios/paper-random.yaml"
sup=("$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --scenario "$scenario")
layouts=(separate ecu single)
declare -A ok slowest killed
for l in "${layouts[@]}"; do ok[$l]=0; slowest[$l]=0; killed[$l]=0; done
for i in $(seq 1 "$cycles"); do
  layout="${layouts[$(( (i - 1) % 3 ))]}"
  "${sup[@]}" --log-level info launch --layout "$layout" --autostart --no-restart > "$work/launch.log" 2>&1 &
  launched=$!
  # up: every component of the layout reports health
  for _ in $(seq 1 100); do
    n="$({ "${sup[@]}" --log-level warn --wait 0.2 status --json 2>/dev/null || true; } | /usr/bin/python3 -c 'import json,sys
try: print(sum(1 for c in json.load(sys.stdin)["components"].values() if c.get("alive")))
except Exception: print(0)')"
    [ "$n" -ge 3 ] && break
    sleep 0.1
  done
  sleep 0.5  # the live run going
  kill -TERM "$launched"; wait "$launched" || true; launched=""
  if grep -q "did not stop in time" "$work/launch.log"; then
    killed[$layout]=$((killed[$layout] + 1)); cp "$work/launch.log" "$work/killed_$i.log"
  fi
  worst="$({ grep -o 'stopped [0-9]* ms after SIGTERM' "$work/launch.log" || true; } | awk '{ if ($2 > m) m = $2 } END { print m + 0 }')"
  count="$(grep -c 'stopped [0-9]* ms after SIGTERM' "$work/launch.log" || true)"
  procs=3; [ "$layout" = ecu ] && procs=2; [ "$layout" = single ] && procs=1
  if [ "$count" -eq "$procs" ] && [ "$worst" -le 2000 ] && ! grep -q "did not stop in time" "$work/launch.log"; then ok[$layout]=$((ok[$layout] + 1)); fi
  [ "$worst" -gt "${slowest[$layout]}" ] && slowest[$layout]="$worst"
done
section="<!-- launch-cycles:begin (bench/launch_cycles.sh) -->
## Start and stop cycles (bench/launch_cycles.sh)

Measured $(date -u +%Y-%m-%d) on $(machine): $cycles cycles of \`aftc-supervisor launch --autostart\` (a live real-time
run of the paper's random road), stopped with SIGTERM once every component's health was there, the layouts in turn.
A cycle is clean when every process ended within 2 s of SIGTERM without SIGKILL.

| layout | cycles | clean | SIGKILLed | slowest stop |
|---|---|---|---|---|"
for l in "${layouts[@]}"; do
  n=$(( (cycles + 2 - $(printf '%s\n' "${layouts[@]}" | grep -n "^$l$" | cut -d: -f1) + 1) / 3 ))
  section+="
| $l | $n | ${ok[$l]} | ${killed[$l]} | ${slowest[$l]} ms |"
done
section+="
<!-- launch-cycles:end -->"
write_results_section launch-cycles "$section"
echo "$section"
