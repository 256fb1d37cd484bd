#!/usr/bin/env bash
# A writer stopped on purpose (SIGSTOP of the plant) produces counted deadline misses on the
# reader side (the controller's sensor reader), visible in `aftc-supervisor status`.
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
for c in observer controller; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
start plant --scenario "$SCEN" --autostart
await_status "$WORK/before.json" --json || { cat "$WORK/before.json"; fail "components not up"; }
sleep 1
supervisor status --json > "$WORK/before.json"
BEFORE=$(json "$WORK/before.json" "j['components']['controller']['deadline_missed_reader']")
kill -STOP "$PID_plant"
# While the plant is frozen the controller has nothing to act on and says so.
deadline=$((SECONDS + 6)); seen=""
while [ $SECONDS -lt $deadline ]; do
  supervisor status --json > "$WORK/frozen.json" 2>/dev/null || true
  seen=$(json "$WORK/frozen.json" "j['components']['controller']['detail']")
  case "$seen" in *"no samples from the plant"*) break;; esac
done
kill -CONT "$PID_plant"
case "$seen" in *"no samples from the plant"*) ;; *) fail "controller did not report the silent plant (detail '$seen')";; esac
sleep 1.5
supervisor status --json > "$WORK/after.json" || fail "status after SIGCONT failed"
AFTER=$(json "$WORK/after.json" "j['components']['controller']['deadline_missed_reader']")
echo "controller sensor deadline misses: before $BEFORE, after $AFTER"
[ "$AFTER" -gt "$BEFORE" ] || fail "stopping the plant produced no counted deadline miss"
[ "$(json "$WORK/after.json" "j['components']['plant']['alive']")" = True ] || fail "plant not alive after SIGCONT"
