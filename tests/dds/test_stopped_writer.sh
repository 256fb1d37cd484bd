#!/usr/bin/env bash
# A writer stopped on purpose (SIGSTOP of the plant) produces counted deadline misses on the
# reader side (the controller's sensor reader), visible in `aftc-supervisor status`.
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
for c in observer controller; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
start plant --scenario "$SCEN" --autostart
await_status "$WORK/before.json" --json || { cat "$WORK/before.json"; fail "components not up"; }
sleep 1
wait_status "'deadline_missed_reader' in comp('controller')" 10 "$WORK/before.json" || fail "no status of the controller"
BEFORE=$(status_get "$WORK/before.json" "comp('controller')['deadline_missed_reader']")
kill -STOP "$PID_plant"
# While the plant is frozen the controller has nothing to act on and says so.
seen=0; wait_status "'no samples from the plant' in comp('controller')['detail']" 6 "$WORK/frozen.json" || seen=$?
kill -CONT "$PID_plant"
[ "$seen" -eq 0 ] || fail "controller did not report the silent plant (detail '$(status_get "$WORK/frozen.json" "comp('controller')['detail']")')"
wait_status "comp('controller')['deadline_missed_reader'] > $BEFORE and comp('plant')['alive']" 10 "$WORK/after.json" \
  || fail "stopping the plant produced no counted deadline miss, or the plant is not alive after SIGCONT: $(cat "$WORK/after.json")"
echo "controller sensor deadline misses: before $BEFORE, after $(status_get "$WORK/after.json" "comp('controller')['deadline_missed_reader']")"
