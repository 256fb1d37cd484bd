#!/usr/bin/env bash
# The composed layouts at 20 kHz real time on 2 cores (a 50 us period). The ecu layout cannot keep
# it (a two-process round trip of about the period): late commands, or the plant's own late
# samples, at least 1 % of the samples (asserted, else the overload was not reached and the test
# fails; at 5 kHz it keeps 0.3 % late). The single layout, its loop in one thread, about keeps it
# (1.8 % late plant samples measured); at a rate it cannot keep (50 kHz) the recorder cannot take
# the truth either, so there the test asserts the rest only. In both, every node answers and
# stops cleanly on SIGTERM, and the run is complete, its report written. (Nodes that wrote while holding their own lock, or from inside a listener,
# deadlocked under this overload; the runner writes from its own thread, holding no lock.)
source "$(dirname "$0")/lib.sh"
DURATION=2
for layout in ecu single; do
  RATE=20000
  SCEN="$WORK/overload-$layout.yaml"
  cat > "$SCEN" <<YAML
name: overload
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: $DURATION
rate_hz: $RATE
record_rate_hz: $RATE
road: {type: random, speed_kmh: 20, iso_class: C}
cases: [{name: II_rt, controller: II, fault: false}]
YAML
  list="observer,controller"; [ "$layout" = single ] && list="plant,observer,controller"
  start node --components "$list" --scenario "$SCEN" --gains "$WORK/gains.yaml" --rate "$RATE"
  [ "$layout" = single ] || start plant --scenario "$SCEN" --rate "$RATE"
  supervisor --gains "$WORK/gains.yaml" --wait 30 --rate "$RATE" run "$SCEN" --timing realtime --out "$WORK/$layout" \
    > "$WORK/supervisor-$layout.log" 2>&1 || { cat "$WORK/supervisor-$layout.log"; fail "layout $layout: the run failed"; }
  samples=$(json "$WORK/$layout/report.json" "j['transport']['cases'][0]['samples']")
  late=$(json "$WORK/$layout/report.json" "j['transport']['cases'][0]['late_commands']")
  plant_late=$(json "$WORK/$layout/report.json" "j['transport']['cases'][0]['plant_late_samples']")
  [ "$samples" = $((DURATION * RATE)) ] || fail "layout $layout: $samples samples recorded, not $((DURATION * RATE))"
  [ "$layout" = single ] || [ $(((late + plant_late) * 100)) -ge "$samples" ] \
    || fail "layout $layout at $RATE Hz: $late late commands and $plant_late late plant samples of $samples, under 1 %: the overload this test is about was not reached"
  stop_cleanly node TERM
  [ "$layout" = single ] || stop_cleanly plant TERM
  echo "layout $layout at $RATE Hz: $samples samples, $late late commands, $plant_late late plant samples; every process stopped cleanly"
done
