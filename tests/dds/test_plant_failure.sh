#!/usr/bin/env bash
# A plant whose integration fails reports it: the case ends with the solver's code (as in
# aftc-sim, samples up to the failure equal), `supervisor run` exits non-zero and runs the next
# case afresh, and `status` shows the plant failed with the reason and the time.
#   test_plant_failure.sh BUILD SRC DOMAIN
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/tests/dds/plant-failure.yaml"  # CVODE too limited for the bump at t = 0.5 s
for c in observer controller plant; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
rc=0
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$SCEN" --out "$WORK/dds" > "$WORK/supervisor.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { cat "$WORK/supervisor.log"; fail "supervisor run exited $rc for a failed plant (expected 1)"; }
grep -q "case I_nofault failed: plant integration failed at t = 0.5 s, zero force: CV_TOO_MUCH_WORK: over plant.max_steps$" "$WORK/supervisor.log" \
  || { cat "$WORK/supervisor.log"; fail "supervisor run did not name the plant's failure"; }
rc=0
"$BIN/sim/aftc-sim" --scenario "$SCEN" --gains "$WORK/gains.yaml" --out "$WORK/sim" > /dev/null 2> "$WORK/sim.log" || rc=$?
[ "$rc" -eq 1 ] || fail "aftc-sim exited $rc (expected 1: its cases fail too)"
for c in I_nofault II_nofault; do
  sim_status="$(json "$WORK/sim/report.json" "[x['status'] for x in j['cases'] if x['name'] == '$c'][0]")"
  dds_status="$(json "$WORK/dds/report.json" "[x['status'] for x in j['cases'] if x['name'] == '$c'][0]")"
  [ "$sim_status" = "failed (-1)" ] || fail "aftc-sim case $c: status '$sim_status'"
  [ "$dds_status" = "$sim_status" ] || fail "case $c over DDS: status '$dds_status', aftc-sim '$sim_status'"
  [ "$(wc -l < "$WORK/dds/$c.csv")" -eq 501 ] || fail "$c.csv: $(wc -l < "$WORK/dds/$c.csv") lines, expected 501 (500 samples before the failure)"
  same_csv_but_stamps "$WORK/dds/$c.csv" "$WORK/sim/$c.csv" || fail "$c.csv differs from aftc-sim's"
done
supervisor --wait 10 status --json > "$WORK/status.json" || fail "status failed"
[ "$(json "$WORK/status.json" "j['components']['plant']['state']")" = failed ] || { cat "$WORK/status.json"; fail "plant not shown failed"; }
[ "$(json "$WORK/status.json" "j['components']['plant']['failed_run']['code']")" = -1 ] || fail "failure code not shown"
[ "$(json "$WORK/status.json" "j['components']['plant']['failed_run']['t_s']")" = 0.5 ] || fail "failure time not shown"
json "$WORK/status.json" "j['components']['plant']['detail']" | grep -q "integration failed at t = 0.5 s, zero force: CV_TOO_MUCH_WORK: over plant.max_steps$" \
  || fail "plant detail lacks the reason: $(json "$WORK/status.json" "j['components']['plant']['detail']")"
supervisor --wait 10 status | grep -E "^plant .* failed .*integration failed" > /dev/null || fail "status table does not show the failure"
grep -q "plant integration failed at t = 0.5 s" "$WORK/plant.log" || fail "plant log lacks the failure"
echo "plant integration failure reported: cases failed (-1) as in aftc-sim, status failed with reason and time"
