#!/usr/bin/env bash
# aftc-supervisor's exit codes and messages: 3 when components are not found in time, 2 for bad
# usage and invalid faults, 0 with the plant's acknowledgement; mode switching; status table.
source "$(dirname "$0")/lib.sh"
expect_refused --exit 3 status_none "never heard" supervisor --wait 1 status
expect_refused --exit 3 inject_none "components not found within 1.0 s: plant" supervisor --wait 1 --timeout 1 inject --kind offset --value 10
expect_refused unknown_option "--no-such-option" supervisor --no-such-option status
expect_refused unknown_kind "kind 'melt' must be" supervisor inject --kind melt
expect_refused loss "[Ee]ffectiveness" supervisor inject --kind loss --value 1.5
expect_refused unknown_controller "III not in" supervisor mode --controller III
expect_refused missing_scenario "/nonexistent.yaml" supervisor run /nonexistent.yaml
# launch validates everything before it starts anything.
printf 'road: {type: bump, speed_kmh: -45}\n' > "$WORK/bad_launch.yaml"
expect_refused launch_bad "road.speed_kmh" supervisor --scenario "$WORK/bad_launch.yaml" launch
# a heavier vehicle (sprung mass 750 kg) than the gains were designed for
sed 's/^  ms: 600.0 /  ms: 750.0 /' "$SRC/deploy/config/vehicle.yaml" > "$WORK/heavy_vehicle.yaml"
printf 'vehicle: %s\nroad: {type: bump, speed_kmh: 45}\n' "$WORK/heavy_vehicle.yaml" > "$WORK/heavy.yaml"
expect_refused launch_heavy "field 'vehicle.ms' = 600: gains were designed for a different vehicle \(configuration has 750\)" \
  supervisor --scenario "$WORK/heavy.yaml" --gains "$WORK/gains.yaml" launch
printf 'plant: {safe_state_periods: 0}\n' > "$WORK/bad_settings.yaml"
expect_refused launch_settings "plant.safe_state_periods" \
  supervisor --scenario "$SRC/deploy/scenarios/paper-bump.yaml" --settings "$WORK/bad_settings.yaml" launch
expect_refused plant_settings "bad_settings.yaml: field 'plant.safe_state_periods' = 0" \
  "$BIN/plant/aftc-plant" "${COMMON[@]}" --scenario "$SRC/deploy/scenarios/paper-bump.yaml" --settings "$WORK/bad_settings.yaml"
pgrep -f -- "--topic-prefix $PREFIX" > /dev/null && fail "a component was started by a launch that failed validation"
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
