#!/usr/bin/env bash
# Real-time run at 1 kHz over DDS: it completes, reports deadline and latency statistics, and a
# fault injected with `aftc-supervisor inject` during the run shows up in the truth, is
# estimated, and compensation switches on.
source "$(dirname "$0")/lib.sh"
start_random_road_run "$WORK/realtime.yaml" realtime-inject
# Once the plant runs the case, a 300 N offset on both actuators, injected while at least 5 of the
# 8 s are left (the estimate, the detection and a compensated share of the run need them); a run
# that got further before the inject could be sent fails here, saying so.
wait_status "comp('plant')['state'] == 'running'" 60 "$WORK/status.json" \
  || fail "the plant did not run the case: $(cat "$WORK/status.json")"
at=$(status_get "$WORK/status.json" "int(comp('plant')['seq'] + 1000 * comp('plant')['age_s'])")
[ "$at" -le 3000 ] || fail "the run was at sample $at (of 8000) before the inject could be sent: fewer than 5 s left"
supervisor --timeout 5 inject --actuator both --kind offset --value 300 --id live-offset > "$WORK/inject.log" 2>&1 \
  || { cat "$WORK/inject.log"; fail "inject was not acknowledged"; }
grep -q "accepted" "$WORK/inject.log" || fail "inject not accepted: $(cat "$WORK/inject.log")"
wait $RUN_PID || { cat "$WORK/supervisor.log"; fail "the real-time run failed"; }
R="$WORK/run/report.json"
[ "$(json "$R" "j['cases'][0]['samples']")" -ge 7990 ] || fail "run incomplete"
# The fault is in the truth (6 units = 300 N for the rest of the run), estimated, compensated.
/usr/bin/python3 - "$R" "$WORK/run/II_live.csv" > "$WORK/check.txt" 2>&1 <<'PY' \
  || fail "the live fault was not in the truth, estimated and compensated: $(tail -n 1 "$WORK/check.txt")"
import csv, json, sys
r = json.load(open(sys.argv[1])); c = r["cases"][0]; t = r["transport"]["cases"][0]
landed = next((float(x["t"]) for x in csv.DictReader(open(sys.argv[2])) if float(x["f_f"]) != 0.0), None)
assert landed is not None, "the injected fault never reached the truth"
assert landed <= 4.0, f"the fault landed at t = {landed:.3f} s: fewer than 4 s of the 8 s run left to estimate and compensate it"
fe = c["fault_estimation"]["front"]
assert fe["rms_true"] > 2.0, f"fault not in the truth: {fe}"
assert abs(fe["rms_estimate"] / fe["rms_true"] - 1) < 0.05, f"fault not estimated: {fe}"
assert c["compensation_on_fraction"] > 0.2, f"compensation did not switch on: {c['compensation_on_fraction']}"
# Under a loaded CI machine estimates can arrive late enough for the controller to declare the
# observer lost and wait 0.5 s for it to settle again before it trusts (and detects) anything.
assert 0 < c["detection_delay_s"] < 2.0, f"detection delay {c['detection_delay_s']}"
assert t["sensor_to_command_us"]["p50"] > 0 and t["sensor_to_command_us"]["p99"] >= t["sensor_to_command_us"]["p50"]
assert "deadline_missed" in t and "late_commands" in t
print(f"realtime: fault from t = {landed:.3f} s, rms {fe['rms_true']:.3f} est {fe['rms_estimate']:.3f}, compensation {c['compensation_on_fraction']:.2f}, "
      f"latency p50 {t['sensor_to_command_us']['p50']:.0f} us p99 {t['sensor_to_command_us']['p99']:.0f} us, late {t['late_commands']}")
PY
cat "$WORK/check.txt"
