#!/usr/bin/env bash
# Bad samples on the wire (NaN, a deflection beyond the physical travel, an old sequence number)
# are rejected by the controller and the observer, each by its own documented rule, counted in
# their health, and crash nothing: the live system keeps running. The rogue writer gives each bad
# sample one fault only (the first two new and in order, the third old but valid), and each
# component must log each sample's rejection with that sample's rule (the log names the first ten
# of each reason): a broken NaN or travel rule cannot hide behind the sequence check.
source "$(dirname "$0")/lib.sh"
start_live_system
"$BUILD/tests/aftc-test-rogue-sensor" "$DOMAIN" "$PREFIX" "$SRC/deploy/qos/aftc_qos.xml" > "$WORK/rogue.log" 2>&1 \
  || { cat "$WORK/rogue.log"; fail "rogue publisher failed"; }
read -r nan travel old < <(sed -nE 's/.*: nan ([0-9]+) travel ([0-9]+) old ([0-9]+)$/\1 \2 \3/p' "$WORK/rogue.log")
[ -n "${old:-}" ] || fail "the rogue did not name its samples: $(cat "$WORK/rogue.log")"
wait_status "all(comp(c)['rejected_inputs'] >= 3 for c in ('controller', 'observer'))" 10 "$WORK/after.json" \
  || fail "the bad samples were not all counted: $(status_get "$WORK/after.json" "[comp(c)['rejected_inputs'] for c in ('controller', 'observer')]")"
for c in controller observer; do
  [ "$(status_get "$WORK/after.json" "comp('$c')['alive']")" = True ] || fail "$c not alive after the bad samples"
  for rule in "$nan:not a finite number" "$travel:deflection beyond the physical travel" "$old:duplicated or out-of-order sequence number"; do
    grep -q "sample ${rule%%:*} rejected: ${rule#*:} " "$WORK/$c.log" \
      || fail "$c: sample ${rule%%:*} not rejected as '${rule#*:}': $(grep "sample ${rule%%:*} rejected" "$WORK/$c.log" || echo "no rejection logged for it")"
  done
done
wait_status "all(comp(c)['state'] == 'running' for c in ('plant', 'controller', 'observer'))" 10 "$WORK/running.json" \
  || fail "the system does not run on after the bad samples: $(cat "$WORK/running.json")"
echo "bad samples (nan $nan, travel $travel, old $old) rejected by their own rules in controller and observer; system running"
