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
deadline=$((SECONDS + 20)); state=""
while [ $SECONDS -lt $deadline ]; do
  supervisor status --json > "$WORK/back.json" 2>/dev/null || true
  state=$(json "$WORK/back.json" "j['components']['plant']['state']")
  [ "$state" = running ] && break
  sleep 0.2
done
[ "$state" = running ] || fail "plant did not follow the restarted controller (state '$state')"
echo "controller lost: safe state entered and left"
