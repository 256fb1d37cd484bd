#!/usr/bin/env bash
# The ECU process lost (SIGKILL) in a live real-time system of layout ecu (launch --layout ecu:
# the plant, and one aftc-node with observer and controller): observer and controller die
# together; the plant, its own process, goes to the safe state (zero force, after 5 periods
# without a command) and says so in its health; status shows both nodes lost, the plant alive.
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
launch_layout ecu "$WORK/launch.log" --scenario "$SCEN" --gains "$WORK/gains.yaml" -- --autostart
for c in plant controller; do await_state "$c" running "$WORK/running.json"; done
kill -KILL "$PID_OF_controller"
await_plant_safe_state "$WORK/lost.json" "the ECU process was killed"
# Both nodes of the ECU process are gone (no health, or stale), the plant's process is not.
wait_status "not any(j['components'].get(c, {}).get('alive', False) for c in ('observer', 'controller')) and comp('plant')['alive']" 8 "$WORK/gone.json" \
  || fail "status does not show observer and controller lost with the plant alive ($(cat "$WORK/gone.json"))"
kill -0 "$PID_OF_plant" || fail "the plant's process died with the ECU"
grep -q "aftc-node observer,controller (pid $PID_OF_controller) exited (signal 9)" "$WORK/launch.log" \
  || fail "launch did not see the ECU process die"
echo "ECU lost: observer and controller gone together, the plant in the safe state"
