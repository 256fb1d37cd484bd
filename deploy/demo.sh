#!/usr/bin/env bash
# The main job of README's quick start: installs what is missing, builds, then runs the
# distributed demo on loopback DDS:
#   1. aftc-design synthesizes Controller I and the observer for the paper's vehicle (out/gains.yaml);
#   2. for the paper's bump and random studies, plant, observer and controller run as separate
#      processes (started and supervised by `aftc-supervisor launch`) and `aftc-supervisor run`
#      drives the scenario in lockstep, prints the Table-2 comparison and writes out/<study>/;
#   3. PNG figures like the paper's Figures 4-9 are drawn from the recorded runs;
#   4. a live real-time system (1 kHz) gets a fault injected, its compensation switched, and
#      its status shown, as an operator would do it, with the live dashboard in the browser
#      (aftc-supervisor dashboard, its address printed). On a terminal the live system and the
#      dashboard keep running until Ctrl-C; without one the demo ends here.
# Environment: AFTC_DOMAIN (default 7) selects the DDS domain, AFTC_DASHBOARD (default
# 127.0.0.1:8080) the dashboard's address.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
"$here/deploy/setup.sh" "$build"
bin="$build/components"
out="$here/out"
domain="${AFTC_DOMAIN:-7}"
mkdir -p "$out"
sup=("$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$out/gains.yaml" --log-level warn)
launched=""
dashboard=""
stop_launch() { [ -n "$launched" ] && kill -INT "$launched" 2>/dev/null && wait "$launched" 2>/dev/null || true; launched=""; }
stop_dashboard() { [ -n "$dashboard" ] && kill -INT "$dashboard" 2>/dev/null && wait "$dashboard" 2>/dev/null || true; dashboard=""; }
stop_all() { stop_dashboard; stop_launch; }
trap stop_all EXIT
trap 'stop_all; exit 130' INT TERM

echo "== 1. Design (paper Table 1 vehicle)"
"$bin/design/aftc-design" --config "$here/deploy/config/vehicle.yaml" --out "$out/gains.yaml"

for study in paper-bump paper-random; do
  scenario="$here/deploy/scenarios/$study.yaml"
  echo; echo "== 2. $study over DDS: plant, observer, controller as separate processes (lockstep)"
  "${sup[@]}" --scenario "$scenario" launch > "$out/$study-launch.log" 2>&1 &
  launched=$!
  "${sup[@]}" --wait 60 run "$scenario" --out "$out/$study"
  stop_launch
  echo "== 3. figures"
  python3 "$here/docs/plot_study.py" "$out/$study" || echo "(figures skipped: python3-matplotlib missing)"
done

echo; echo "== 4. A live real-time system at 1 kHz (bump road every 10 s): inject, compensate, switch"
"${sup[@]}" --scenario "$here/deploy/scenarios/paper-bump.yaml" launch --autostart > "$out/live-launch.log" 2>&1 &
launched=$!
"${sup[@]}" --wait 60 status > /dev/null
"${sup[@]}" dashboard --listen "${AFTC_DASHBOARD:-127.0.0.1:8080}" > "$out/dashboard.log" 2>&1 &
dashboard=$!
for _ in $(seq 50); do grep -q "http://" "$out/dashboard.log" && break; kill -0 "$dashboard" 2>/dev/null || break; sleep 0.1; done
if grep -q "http://" "$out/dashboard.log"; then
  echo "Dashboard (open it in a browser): $(grep -o 'http://[^ ]*' "$out/dashboard.log" | head -n 1)"
else
  echo "(dashboard not started: $(tail -n 1 "$out/dashboard.log"))"; dashboard=""
fi
sleep 2
"${sup[@]}" inject --actuator both --kind offset --value 300 --id demo-offset
sleep 2
"${sup[@]}" status
"${sup[@]}" mode --compensation off
sleep 2
"${sup[@]}" status
"${sup[@]}" mode --compensation auto
"${sup[@]}" clear --actuator both
if [ -t 0 ] && [ -t 1 ] && [ -n "$dashboard" ]; then
  echo; echo "The live system and the dashboard keep running: inject and switch from the page. Ctrl-C stops both."
  trap 'stop_all' INT TERM  # Ctrl-C: stop both, then end as usual
  wait "$dashboard" || true
fi
stop_all
echo; echo "Done. Run directories and figures: $out/paper-bump, $out/paper-random (report.json, *.csv, *.png)"
