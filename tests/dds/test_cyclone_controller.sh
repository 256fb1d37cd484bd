#!/usr/bin/env bash
# aftc-cyclone-controller (examples/cyclone-controller: C over Cyclone DDS, from idl/aftc.idl and
# the gains file's sampled controller alone) in aftc-controller's place: the paper bump in
# lockstep with the Fast DDS plant and observer gives aftc-sim's report within 1e-9 relative on
# every figure, the supervisor's status shows it as the controller (its pid), a mode command
# reaches it, a run at another rate is refused with the reason, and it stops cleanly on SIGINT.
#   test_cyclone_controller.sh BUILD SRC DOMAIN ["" "" CONTROLLER_FILE]
# (CONTROLLER_FILE: the gains are made with a user's own Controller I of any order)
source "$(dirname "$0")/lib.sh"
CYC="$BUILD/examples/cyclone-controller/aftc-cyclone-controller"
[ -x "$CYC" ] || fail "$CYC not built"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
G="$WORK/gains.json"
"$BIN/design/aftc-design" ${CONTROLLER_ARG:+--controller-file "$CONTROLLER_ARG"} --out "$G" > /dev/null
# A gains file without its sampled section is refused naming file, field and value.
/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); del j['sampled']['controller']['Bd']; json.dump(j, open(sys.argv[2], 'w'))" "$G" "$WORK/no_bd.json"
expect_refused no_bd "no_bd.json: field 'sampled.controller.Bd': missing matrix" "$CYC" --gains "$WORK/no_bd.json"

"$CYC" --domain "$DOMAIN" --topic-prefix "$PREFIX" --gains "$G" > "$WORK/cyclone.log" 2>&1 &
PID_cyclone=$!; PIDS+=($PID_cyclone)
for c in observer plant; do start "$c" --scenario "$SCEN" --gains "$G"; done
await_status "$WORK/up.json" --json || { cat "$WORK/up.json"; fail "components not up"; }
[ "$(json "$WORK/up.json" "j['components']['controller']['pid']")" = "$PID_cyclone" ] \
  || fail "status does not show the Cyclone controller (pid $PID_cyclone): $(cat "$WORK/up.json")"
supervisor status > "$WORK/status.txt"
grep -E "^controller +yes .* $PID_cyclone " "$WORK/status.txt" > /dev/null || fail "status table lacks the Cyclone controller: $(cat "$WORK/status.txt")"

supervisor --gains "$G" --wait 30 run "$SCEN" --out "$WORK/dds" > "$WORK/supervisor.log" 2>&1 \
  || { cat "$WORK/supervisor.log"; fail "supervisor run with the Cyclone controller failed"; }
"$BIN/sim/aftc-sim" --scenario "$SCEN" --gains "$G" --out "$WORK/sim" > /dev/null
/usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim/report.json" "$WORK/dds/report.json" 1e-9 --skip isolation \
  || fail "the run with the Cyclone controller differs from aftc-sim's"
# It does not isolate faults (the fields are optional on the wire): the report shows none.
[ "$(json "$WORK/dds/report.json" "j['cases'][5]['isolation']['front']['kind']")" = none ] || fail "isolation not shown as none"
[ "$(json "$WORK/dds/report.json" "len(j['cases'])")" = 6 ] || fail "not the six cases of the paper bump"

# Mode commands reach it and its health says so.
supervisor mode --controller I --compensation off > "$WORK/mode.txt" || fail "mode failed: $(cat "$WORK/mode.txt")"
grep -q "controller now: I, compensation off" "$WORK/mode.txt" || fail "mode not confirmed: $(cat "$WORK/mode.txt")"
# A run at another rate than its gains': refused, with the reason in its health.
expect_refused run500 "the run needs 500 Hz, this component runs at 1000 Hz" \
  supervisor --gains "$G" --rate 500 --wait 10 run "$SCEN" --out "$WORK/dds500"
wait_status "'the run needs 500 Hz, this component runs at 1000 Hz' in comp('controller')['refused_run']['reason']" 10 "$WORK/refused.json" \
  || fail "the controller's health does not give the reason: $(cat "$WORK/refused.json")"
stop_cleanly cyclone INT
echo "the Cyclone DDS controller gives aftc-sim's report within 1e-9 and shows in the supervisor's status"
