#!/usr/bin/env bash
# A fleet in one process: one aftc-node runs the plant, observer and controller of vehicles 1, 2
# and 3 (--vehicles 1-3) on two runner threads (vehicles 1 and 3 share the first, vehicle 2 has
# the second), each vehicle its own hand-over of sensor, command and estimate. The vehicles drive
# the short bump; vehicle 2's fault ramp is twice as steep as vehicle 1's and vehicle 3's three
# times, so a sample, command or estimate of one vehicle taken by another would show, on one
# thread or across two. The three supervisors record the lockstep studies at once; each report
# and recording equals its own aftc-sim run bit for bit, and no node rejected an input.
source "$(dirname "$0")/lib.sh"
short_bump "$WORK/v1.yaml" 6
sed -e 's/kind: ramp, value: 5}/kind: ramp, value: 10}/' -e 's/kind: ramp, value: -5}/kind: ramp, value: -10}/' \
  "$WORK/v1.yaml" > "$WORK/v2.yaml"
sed -e 's/kind: ramp, value: 5}/kind: ramp, value: 15}/' -e 's/kind: ramp, value: -5}/kind: ramp, value: -15}/' \
  "$WORK/v1.yaml" > "$WORK/v3.yaml"
grep -q 'value: 10}' "$WORK/v2.yaml" || fail "could not give vehicle 2 its own fault"
grep -q 'value: 15}' "$WORK/v3.yaml" || fail "could not give vehicle 3 its own fault"
start node --components plant,observer,controller --vehicles 1-3 --runner-threads 2 --scenario "$WORK/v1.yaml" \
  --gains "$WORK/gains.yaml"
record_vehicles 1 2 3
for v in 1 2 3; do vehicle_equals_sim "$v" 1; done
cmp -s "$WORK/sim1/II_fault.csv" "$WORK/sim2/II_fault.csv" && fail "vehicles 1 and 2 have the same faulty case"
cmp -s "$WORK/sim1/II_fault.csv" "$WORK/sim3/II_fault.csv" && fail "vehicles 1 and 3 have the same faulty case"
grep -q "on 2 runner threads" "$WORK/node.log" || fail "aftc-node did not say it runs the vehicles on 2 runner threads"
stop_cleanly node TERM
echo "three vehicles in one aftc-node on two runner threads: each equals its own aftc-sim run bit for bit"
