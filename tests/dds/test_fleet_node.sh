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
sups=()
for v in 1 2; do
  "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --vehicle-id "$v" --gains "$WORK/gains.yaml" --wait 30 \
    run "$WORK/v$v.yaml" --out "$WORK/dds$v" > "$WORK/supervisor$v.log" 2>&1 &
  sups+=($!); PIDS+=($!)
done
for v in 1 2; do wait "${sups[$((v - 1))]}" || { cat "$WORK/supervisor$v.log"; fail "vehicle $v: supervisor run failed"; }; done
for v in 1 2; do
  "$BIN/sim/aftc-sim" --scenario "$WORK/v$v.yaml" --gains "$WORK/gains.yaml" --out "$WORK/sim$v" > /dev/null
  /usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim$v/report.json" "$WORK/dds$v/report.json" 0 \
    || fail "vehicle $v: the report differs from its aftc-sim run"
  n=0
  for f in "$WORK/sim$v"/*.csv; do
    c="$(basename "$f")"; n=$((n + 1))
    same_csv_but_stamps "$WORK/dds$v/$c" "$f" || fail "vehicle $v: $c differs from aftc-sim's"
  done
  [ "$n" -eq 6 ] || fail "vehicle $v: $n cases instead of 6"
  supervisor --vehicle-id "$v" --wait 5 status --json > "$WORK/status$v.json" || fail "vehicle $v: status failed"
  /usr/bin/python3 - "$WORK/status$v.json" "$v" <<'PY' || fail "vehicle $v: a node saw foreign input or another pid"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["vehicle_id"] == int(sys.argv[2]), j["vehicle_id"]
pids = {j["components"][n]["pid"] for n in ("plant", "observer", "controller")}
assert len(pids) == 1, pids  # one process
for name in ("plant", "observer", "controller"):
    c = j["components"][name]
    assert c["rejected_inputs"] == 0, (name, c["rejected_inputs"], c["detail"])
PY
done
cmp -s "$WORK/sim1/II_fault.csv" "$WORK/sim2/II_fault.csv" && fail "the two vehicles' faulty case is the same"
stop_cleanly node TERM
echo "two vehicles in one aftc-node: each equals its own aftc-sim run bit for bit"
