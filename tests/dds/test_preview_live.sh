#!/usr/bin/env bash
# The wheelbase preview over DDS, live: the controller (gains of vehicle-preview.yaml) previews the
# rear on the scenario's road, its status shows the state, the confidence and the speed it
# believes and has measured; a mode command changes the believed speed and switches it off and on.
#   test_preview_live.sh BUILD SRC DOMAIN VEHICLE
source "$(dirname "$0")/lib.sh"
SCEN="$WORK/preview.yaml"
# 20 km/h, the controller believing 22 km/h (the scenario's speed error of +10 %)
short_scenario preview-speed-error "$SCEN" 60
for c in observer controller; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
start plant --scenario "$SCEN" --autostart
await_status "$WORK/status.txt" || { cat "$WORK/status.txt"; fail "status should exit 0 with all components"; }
preview() { supervisor --wait 3 status --json > "$WORK/status.json" && json "$WORK/status.json" "j['components']['controller']['preview']$1"; }
# wait_preview EXPR SECONDS: until the status's preview satisfies the Python expression on p.
wait_preview() {
  for _ in $(seq "$2"); do
    preview "" > "$WORK/preview.txt" 2>/dev/null || true
    /usr/bin/python3 -c "import ast,sys; p=ast.literal_eval(open(sys.argv[1]).read()); sys.exit(0 if ($1) else 1)" \
      "$WORK/preview.txt" 2>/dev/null && return 0
    sleep 1
  done
  fail "the preview never showed $1: $(cat "$WORK/preview.txt")"
}
wait_preview "p['state'] == 'active' and abs(p['speed_believed_m_s'] - 22 / 3.6) < 1e-9" 20
# The delay measured from the road shows the vehicle's 20 km/h within 2 %.
wait_preview "abs(p['speed_measured_m_s'] - 20 / 3.6) < 0.02 * 20 / 3.6" 20
supervisor status > "$WORK/status_table.txt"
# (its state at that moment: active, or withheld if the loop is disturbed, e.g. a stale estimate)
grep -Eq "preview [a-z_]+, confidence [0-9.]+, 22.0 km/h \(measured (19|20)\.[0-9]\)" "$WORK/status_table.txt" \
  || fail "the status table does not show the preview: $(tail -n 1 "$WORK/status_table.txt")"
supervisor mode --controller II --speed-kmh 24 > "$WORK/mode.txt" || fail "mode --speed-kmh failed"
grep -q "the preview believes 24.0 km/h" "$WORK/mode.txt" || fail "speed not confirmed: $(cat "$WORK/mode.txt")"
wait_preview "abs(p['speed_believed_m_s'] - 24 / 3.6) < 1e-9 and abs(p['speed_measured_m_s'] - 20 / 3.6) < 0.02 * 20 / 3.6" 20
supervisor mode --controller II --preview off > "$WORK/mode_off.txt" || fail "mode --preview off failed"
wait_preview "p['state'] == 'off'" 10
supervisor mode --controller II --preview on > "$WORK/mode_on.txt" || fail "mode --preview on failed"
wait_preview "p['state'] == 'active'" 10
expect_refused speed_zero "--speed-kmh" supervisor mode --speed-kmh 0
echo "the wheelbase preview follows its mode commands over DDS and shows in the status"
