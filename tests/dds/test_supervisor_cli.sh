#!/usr/bin/env bash
# aftc-supervisor's exit codes and messages: 3 when components are not found in time, 2 for bad
# usage and invalid faults, 0 with the plant's acknowledgement; mode switching; status table.
source "$(dirname "$0")/lib.sh"
set +e
supervisor --wait 1 status > "$WORK/none.txt" 2>&1; [ $? -eq 3 ] || fail "status without components should exit 3"
supervisor --wait 1 --timeout 1 inject --kind offset --value 10 > /dev/null 2>&1; [ $? -eq 3 ] || fail "inject without a plant should exit 3"
supervisor --no-such-option status > /dev/null 2>&1; [ $? -eq 2 ] || fail "unknown option should exit 2"
supervisor inject --kind melt > /dev/null 2>&1; [ $? -eq 2 ] || fail "unknown fault kind should exit 2"
supervisor inject --kind loss --value 1.5 > "$WORK/loss.txt" 2>&1; [ $? -eq 2 ] || fail "effectiveness 1.5 should exit 2"
grep -qi "effectiveness" "$WORK/loss.txt" || fail "no reason given for effectiveness 1.5: $(cat "$WORK/loss.txt")"
supervisor mode --controller III > /dev/null 2>&1; [ $? -eq 2 ] || fail "unknown controller should exit 2"
supervisor run /nonexistent.yaml > /dev/null 2>&1; [ $? -eq 2 ] || fail "missing scenario should exit 2"
# launch validates everything before it starts anything.
printf 'road: {type: bump, speed_kmh: -45}\n' > "$WORK/bad_launch.yaml"
supervisor --scenario "$WORK/bad_launch.yaml" launch > "$WORK/launch_bad.txt" 2>&1; [ $? -eq 2 ] || fail "launch with a bad scenario should exit 2"
grep -q "road.speed_kmh" "$WORK/launch_bad.txt" || fail "launch error does not name the field: $(cat "$WORK/launch_bad.txt")"
printf 'vehicle: {ms: 750}\nroad: {type: bump, speed_kmh: 45}\n' > "$WORK/heavy.yaml"
supervisor --scenario "$WORK/heavy.yaml" --gains "$WORK/gains.yaml" launch > "$WORK/launch_heavy.txt" 2>&1; [ $? -eq 2 ] || fail "launch with mismatched gains should exit 2"
printf 'plant: {safe_state_periods: 0}\n' > "$WORK/bad_settings.yaml"
supervisor --scenario "$SRC/deploy/scenarios/paper-bump.yaml" --settings "$WORK/bad_settings.yaml" launch > "$WORK/launch_settings.txt" 2>&1
[ $? -eq 2 ] || fail "launch with bad component settings should exit 2"
grep -q "plant.safe_state_periods" "$WORK/launch_settings.txt" || fail "launch error does not name the setting: $(cat "$WORK/launch_settings.txt")"
"$BIN/plant/aftc-plant" "${COMMON[@]}" --scenario "$SRC/deploy/scenarios/paper-bump.yaml" --settings "$WORK/bad_settings.yaml" > "$WORK/plant_settings.txt" 2>&1
[ $? -eq 2 ] || fail "a plant with bad settings should exit 2"
grep -q "bad_settings.yaml: field 'plant.safe_state_periods' = 0" "$WORK/plant_settings.txt" || fail "the plant's error does not name file, field and value: $(cat "$WORK/plant_settings.txt")"
pgrep -f -- "--topic-prefix $PREFIX" > /dev/null && fail "a component was started by a launch that failed validation"
set -e
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
for c in observer controller; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
start plant --scenario "$SCEN" --autostart
await_status "$WORK/status.txt" || { cat "$WORK/status.txt"; fail "status should exit 0 with all components"; }
for w in plant observer controller "compensation auto"; do grep -q "$w" "$WORK/status.txt" || fail "status lacks '$w'"; done
supervisor inject --actuator rear --kind ramp --value 50 --id cli-ramp > "$WORK/inject.txt" || fail "inject failed"
grep -q "cli-ramp' accepted" "$WORK/inject.txt" || fail "no acknowledgement: $(cat "$WORK/inject.txt")"
supervisor clear --actuator rear > "$WORK/clear.txt" || fail "clear failed"
supervisor mode --controller I --compensation off > "$WORK/mode.txt" || fail "mode failed"
grep -q "controller now: I, compensation off" "$WORK/mode.txt" || fail "mode not confirmed: $(cat "$WORK/mode.txt")"
supervisor status > "$WORK/status2.txt"
grep -q "controller I, compensation off" "$WORK/status2.txt" || fail "status does not show the new mode"
supervisor watch --count 1 > "$WORK/watch.txt" || fail "watch failed"
grep -q "plant" "$WORK/watch.txt" || fail "watch printed no table"
echo "supervisor CLI checks passed"
