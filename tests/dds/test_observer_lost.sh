#!/usr/bin/env bash
# Observer lost (SIGKILL) in a live real-time system with a compensated fault: the controller
# notices, falls back to Controller I (compensation off) and reports degraded; a restarted
# observer re-converges and compensation resumes only after its estimate has settled.
source "$(dirname "$0")/lib.sh"
start_live_system
supervisor inject --actuator both --kind offset --value 300 --id lost-offset > /dev/null || fail "inject failed"
wait_controller() {  # state compensation_on timeout_s
  local deadline=$((SECONDS + $3)) st="" comp=""
  while [ $SECONDS -lt $deadline ]; do
    supervisor status --json > "$WORK/s.json" 2>/dev/null || true
    st=$(json "$WORK/s.json" "j['components']['controller']['state']")
    comp=$(json "$WORK/s.json" "j['components']['controller']['compensation_on']")
    [ "$st" = "$1" ] && [ "$comp" = "$2" ] && return 0
    sleep 0.1
  done
  echo "controller: state '$st', compensation '$comp' (wanted $1, $2)"; return 1
}
wait_controller running True 10 || fail "compensation did not switch on for the injected fault"
kill -KILL "$PID_observer"
wait_controller degraded False 8 || fail "the controller did not fall back to Controller I when the observer was lost"
json "$WORK/s.json" "j['components']['controller']['detail']" | grep -q "observer lost" || fail "degraded mode not explained"
t_restart=$SECONDS
start observer --scenario "$SCEN" --gains "$WORK/gains.yaml"
wait_controller running True 20 || fail "compensation did not resume with the restarted observer"
echo "observer lost: fallback to Controller I, resumed $((SECONDS - t_restart)) s after the restart"
