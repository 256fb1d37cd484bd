#!/usr/bin/env bash
# Bad samples on the wire (NaN, a deflection beyond the physical travel, an old sequence number)
# are rejected by the controller and the observer by their documented rule, counted in their
# health, and crash nothing: the live system keeps running.
source "$(dirname "$0")/lib.sh"
start_live_system
"$BUILD/tests/aftc-test-rogue-sensor" "$DOMAIN" "$PREFIX" "$SRC/deploy/qos/aftc_qos.xml" > "$WORK/rogue.log" 2>&1 \
  || { cat "$WORK/rogue.log"; fail "rogue publisher failed"; }
sleep 0.5
supervisor status --json > "$WORK/after.json" || fail "a component died after bad samples"
for c in controller observer; do
  n=$(json "$WORK/after.json" "j['components']['$c']['rejected_inputs']")
  [ "$n" -ge 2 ] || fail "$c rejected $n bad samples (expected at least 2 of 3)"
  [ "$(json "$WORK/after.json" "j['components']['$c']['alive']")" = True ] || fail "$c not alive"
done
grep -q "rejected" "$WORK/controller.log" || fail "no message names the rejected sample"
echo "bad samples rejected and counted; system running"
