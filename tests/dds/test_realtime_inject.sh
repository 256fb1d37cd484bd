#!/usr/bin/env bash
# Real-time run at 1 kHz over DDS: it completes, reports deadline and latency statistics, and a
# fault injected with `aftc-supervisor inject` during the run shows up in the truth, is
# estimated, and compensation switches on.
source "$(dirname "$0")/lib.sh"
cat > "$WORK/realtime.yaml" <<YAML
name: realtime-inject
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 8
rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
cases:
  - {name: II_live, controller: II, fault: false}
YAML
for c in observer controller plant; do start "$c" --scenario "$WORK/realtime.yaml" --gains "$WORK/gains.yaml"; done
supervisor_bg "$WORK/supervisor.log" --gains "$WORK/gains.yaml" --wait 30 run "$WORK/realtime.yaml" --timing realtime --out "$WORK/run"
RUN_PID=$SUP_PID
# Wait until the plant is running the case, then inject a 300 N offset on both actuators.
for _ in $(seq 300); do
  supervisor status --json --wait 1 > "$WORK/status.json" 2>/dev/null || true
  [ "$(json "$WORK/status.json" "j.get('components',{}).get('plant',{}).get('state','')")" = running ] && break
  sleep 0.1
done
sleep 0.5
supervisor --timeout 5 inject --actuator both --kind offset --value 300 --id live-offset > "$WORK/inject.log" 2>&1 \
  || { cat "$WORK/inject.log"; fail "inject was not acknowledged"; }
grep -q "accepted" "$WORK/inject.log" || fail "inject not accepted: $(cat "$WORK/inject.log")"
wait $RUN_PID || { cat "$WORK/supervisor.log"; fail "the real-time run failed"; }
R="$WORK/run/report.json"
[ "$(json "$R" "j['cases'][0]['samples']")" -ge 7990 ] || fail "run incomplete"
# The fault is in the truth (6 units = 300 N for the rest of the run), estimated, compensated.
/usr/bin/python3 - "$R" <<'PY' || exit 1
import json, sys
r = json.load(open(sys.argv[1])); c = r["cases"][0]; t = r["transport"]["cases"][0]
fe = c["fault_estimation"]["front"]
assert fe["rms_true"] > 2.0, f"fault not in the truth: {fe}"
assert abs(fe["rms_estimate"] / fe["rms_true"] - 1) < 0.05, f"fault not estimated: {fe}"
assert c["compensation_on_fraction"] > 0.2, f"compensation did not switch on: {c['compensation_on_fraction']}"
# Under a loaded CI machine estimates can arrive late enough for the controller to declare the
# observer lost and wait 0.5 s for it to settle again before it trusts (and detects) anything.
assert 0 < c["detection_delay_s"] < 2.0, f"detection delay {c['detection_delay_s']}"
assert t["sensor_to_command_us"]["p50"] > 0 and t["sensor_to_command_us"]["p99"] >= t["sensor_to_command_us"]["p50"]
assert "deadline_missed" in t and "late_commands" in t
print(f"realtime: fault rms {fe['rms_true']:.3f} est {fe['rms_estimate']:.3f}, compensation {c['compensation_on_fraction']:.2f}, "
      f"latency p50 {t['sensor_to_command_us']['p50']:.0f} us p99 {t['sensor_to_command_us']['p99']:.0f} us, late {t['late_commands']}")
PY
