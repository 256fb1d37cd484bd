#!/usr/bin/env bash
# The composed layouts at a rate they cannot keep (5 kHz real time on 2 cores): many commands
# come late (asserted: at least 1 % of them, else the overload was not reached and the test
# fails; 5.2 % measured for the ecu layout on an idle 2-core machine, 0.2 % at 100 Hz), but
# every node answers and stops cleanly on SIGTERM. (A node that wrote while
# holding its own lock deadlocked here, in the ecu layout within seconds: the participant's
# delivery thread waited in a listener for that lock while the write, its asynchronous history
# full, waited for the delivery thread.) The run must be complete, its report written.
source "$(dirname "$0")/lib.sh"
RATE=5000
SCEN="$WORK/overload.yaml"
cat > "$SCEN" <<YAML
name: overload
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 5
rate_hz: $RATE
record_rate_hz: $RATE
road: {type: random, speed_kmh: 20, iso_class: C}
cases: [{name: II_rt, controller: II, fault: false}]
YAML
for layout in ecu single; do
  list="observer,controller"; [ "$layout" = single ] && list="plant,observer,controller"
  start node --components "$list" --scenario "$SCEN" --gains "$WORK/gains.yaml" --rate "$RATE"
  [ "$layout" = single ] || start plant --scenario "$SCEN" --rate "$RATE"
  supervisor --gains "$WORK/gains.yaml" --wait 30 --rate "$RATE" run "$SCEN" --timing realtime --out "$WORK/$layout" \
    > "$WORK/supervisor-$layout.log" 2>&1 || { cat "$WORK/supervisor-$layout.log"; fail "layout $layout: the run failed"; }
  samples=$(json "$WORK/$layout/report.json" "j['transport']['cases'][0]['samples']")
  late=$(json "$WORK/$layout/report.json" "j['transport']['cases'][0]['late_commands']")
  [ "$samples" = $((5 * RATE)) ] || fail "layout $layout: $samples samples recorded, not $((5 * RATE))"
  [ $((late * 100)) -ge "$samples" ] \
    || fail "layout $layout at $RATE Hz: $late late commands of $samples, under 1 %: the overload this test is about was not reached"
  stop_cleanly node TERM
  [ "$layout" = single ] || stop_cleanly plant TERM
  echo "layout $layout at $RATE Hz: $samples samples, $late late commands; every process stopped cleanly"
done
