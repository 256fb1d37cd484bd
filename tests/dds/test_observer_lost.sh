#!/usr/bin/env bash
# Observer lost (SIGKILL) in a live real-time system with a compensated fault: the controller
# notices, falls back to Controller I (compensation off) and reports degraded; a restarted
# observer re-converges and compensation resumes only after its estimate has settled: the
# controller logs "settled at sample K" after settle_samples (500) fresh estimates, and its first
# "compensation on at sample J" after the restart has J >= K.
source "$(dirname "$0")/lib.sh"
start_live_system
supervisor inject --actuator both --kind offset --value 300 --id lost-offset > /dev/null || fail "inject failed"
C="comp('controller')"
wait_status "$C['state'] == 'running' and $C['compensation_on']" 10 "$WORK/s.json" \
  || fail "compensation did not switch on for the injected fault: $(status_get "$WORK/s.json" "$C['detail']")"
kill -KILL "$PID_observer"
wait_status "$C['state'] == 'degraded' and not $C['compensation_on']" 8 "$WORK/s.json" \
  || fail "the controller did not fall back to Controller I when the observer was lost: $(status_get "$WORK/s.json" "$C['detail']")"
status_get "$WORK/s.json" "$C['detail']" | grep -q "observer lost" || fail "degraded mode not explained"
t_restart=$SECONDS; lines=$(wc -l < "$WORK/controller.log")
start observer --scenario "$SCEN" --gains "$WORK/gains.yaml"
wait_status "$C['state'] == 'running' and $C['compensation_on']" 20 "$WORK/s.json" \
  || fail "compensation did not resume with the restarted observer: $(status_get "$WORK/s.json" "$C['detail']")"
settled=$(awk -v skip="$lines" 'NR > skip && /observer estimates settled at sample/ { print; exit }' "$WORK/controller.log")
[ -n "$settled" ] || fail "the controller did not log the restarted observer's estimates as settled"
resumed=$(awk -v skip="$lines" 'NR > skip && /compensation on at sample/ { print; exit }' "$WORK/controller.log")
[ -n "$resumed" ] || fail "the controller did not log compensation switching on again"
fresh=$(echo "$settled" | sed -E 's/.*settled at sample [0-9]+ \(([0-9]+) fresh samples\).*/\1/')
k_settled=$(echo "$settled" | sed -E 's/.*settled at sample ([0-9]+) .*/\1/')
k_on=$(echo "$resumed" | sed -E 's/.*compensation on at sample ([0-9]+).*/\1/')
[ "$fresh" -ge 500 ] || fail "the estimates counted as settled after $fresh fresh ones, not the 500 of settle_samples"
[ "$k_on" -ge "$k_settled" ] || fail "compensation on at sample $k_on, before the estimates settled at sample $k_settled"
echo "estimates settled at sample $k_settled ($fresh fresh), compensation on again at sample $k_on"
echo "observer lost: fallback to Controller I, resumed $((SECONDS - t_restart)) s after the restart"
