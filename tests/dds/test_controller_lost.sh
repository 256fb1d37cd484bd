#!/usr/bin/env bash
# Controller lost (SIGKILL) in a live real-time system: the plant notices within a bound, puts
# the actuators in the safe state (zero force) and says so in its health; when a controller comes
# back the plant follows it again.
source "$(dirname "$0")/lib.sh"
start_live_system
sleep 1
kill -KILL "$PID_controller"
await_plant_safe_state "$WORK/lost.json" "the controller was killed"
start controller --scenario "$SCEN" --gains "$WORK/gains.yaml"
wait_status "comp('plant')['state'] == 'running'" 20 "$WORK/back.json" \
  || fail "plant did not follow the restarted controller (state '$(status_get "$WORK/back.json" "comp('plant')['state']")')"
echo "controller lost: safe state entered and left"
