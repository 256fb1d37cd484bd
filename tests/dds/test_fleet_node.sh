#!/usr/bin/env bash
# A fleet in one process: one aftc-node runs the plant, observer and controller of vehicles 1 and
# 2 (--vehicles 1-2) on its one runner thread, each vehicle its own hand-over of sensor, command
# and estimate. Both vehicles drive the short bump; vehicle 2's fault ramp is twice as steep, so a
# sample, command or estimate of one vehicle taken by the other would show. The two supervisors
# record both lockstep studies at once; each report and recording equals its own aftc-sim run bit
# for bit, and no node rejected an input.
source "$(dirname "$0")/lib.sh"
short_bump "$WORK/v1.yaml" 6
sed -e 's/kind: ramp, value: 5}/kind: ramp, value: 10}/' -e 's/kind: ramp, value: -5}/kind: ramp, value: -10}/' \
  "$WORK/v1.yaml" > "$WORK/v2.yaml"
grep -q 'value: 10}' "$WORK/v2.yaml" || fail "could not give vehicle 2 its own fault"
start node --components plant,observer,controller --vehicles 1-2 --scenario "$WORK/v1.yaml" --gains "$WORK/gains.yaml"
record_vehicles 1 2
for v in 1 2; do vehicle_equals_sim "$v" 1; done
cmp -s "$WORK/sim1/II_fault.csv" "$WORK/sim2/II_fault.csv" && fail "the two vehicles' faulty case is the same"
stop_cleanly node TERM
echo "two vehicles in one aftc-node: each equals its own aftc-sim run bit for bit"
