#!/usr/bin/env bash
# Run control that the components cannot follow is refused, said so, and survived; the loop rate
# comes from the scenario and travels with every run:
#   - a foreign participant asks for a run of infinite duration, then for a run at 1 kHz of
#     components that run at 500 Hz: plant, observer and controller stay up, and each reports
#     the refusal (health refused_run, with the reason) instead of crashing or running it;
#   - a scenario at 500 Hz: components started with it and no --rate run at 500 Hz, and the
#     supervisor (no --rate either) records 6 s x 500 samples in lockstep;
#   - a controller started with --rate 1000 for that scenario: `supervisor run` exits 2 at once,
#     naming the component and the reason.
source "$(dirname "$0")/lib.sh"
ROGUE="$BUILD/tests/aftc-test-rogue"
QOS="$SRC/deploy/qos/aftc_qos.xml"
SCEN="$WORK/bump500.yaml"
short_scenario paper-bump "$SCEN" 6 's/^rate_hz: 1000$/rate_hz: 500/'
printf 'cases: [{controller: II, fault: true}]\n' >> "$SCEN"
grep -q '^rate_hz: 500$' "$SCEN" || fail "could not write the 500 Hz scenario"
for c in observer controller plant; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
await_status "$WORK/up.json" --json || fail "components not up"
for c in plant observer controller; do
  [ "$(json "$WORK/up.json" "j['components']['$c']['state']")" = ready ] || fail "$c not ready: $(cat "$WORK/up.json")"
done

# refused_by COMPONENT TEXT: waits (bounded) until the component's health reports run 99 refused
# with TEXT in the reason.
refused_by() {
  wait_status "comp('$1')['refused_run']['run_id'] == 99 and '$2' in comp('$1')['refused_run']['reason']" 30 "$WORK/refused.json" \
    || fail "$1 did not report run 99 refused with '$2': $(cat "$WORK/refused.json")"
}

"$ROGUE" run-control=inf,500 "$DOMAIN" "$PREFIX" "$QOS" 10 > "$WORK/rogue_inf.out" 2>&1 || fail "rogue: $(cat "$WORK/rogue_inf.out")"
for c in plant observer controller; do refused_by "$c" "duration_s"; done
"$ROGUE" run-control=2,1000 "$DOMAIN" "$PREFIX" "$QOS" 10 > "$WORK/rogue_rate.out" 2>&1 || fail "rogue: $(cat "$WORK/rogue_rate.out")"
for c in plant observer controller; do refused_by "$c" "needs 1000"; done
for c in plant observer controller; do
  eval "pid=\$PID_$c"; kill -0 "$pid" 2>/dev/null || fail "$c died on a refused run control"
done

# The scenario's rate everywhere: 6 s at 500 Hz = 3000 samples.
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$SCEN" --timing lockstep --out "$WORK/run" > "$WORK/run.out" 2>&1 \
  || fail "the 500 Hz run failed: $(grep -h "stalled" "$WORK/run.out") $(tail -n 5 "$WORK/run.out")"
[ "$(json "$WORK/run/report.json" "j['transport']['cases'][0]['samples']")" = 3000 ] \
  || fail "expected 3000 samples at 500 Hz: $(json "$WORK/run/report.json" "j['transport']['cases'][0]")"
grep -q "500 Hz" "$WORK/controller.log" || fail "the controller did not start at the scenario's 500 Hz"
# An accepted run clears the refusal in the health.
wait_status "comp('plant')['refused_run']['run_id'] == 0" 10 "$WORK/after.json" || fail "the refusal outlived an accepted run"
# --rate overrides a scenario's rate_hz (here the shipped 1 kHz, no record_rate_hz written).
short_bump "$WORK/bump1k.yaml" 6
printf 'cases: [{controller: II, fault: true}]\n' >> "$WORK/bump1k.yaml"
supervisor --gains "$WORK/gains.yaml" --rate 500 --wait 30 run "$WORK/bump1k.yaml" --timing lockstep --out "$WORK/run_rate" \
  > "$WORK/run_rate.out" 2>&1 || fail "supervisor run --rate 500 failed: $(tail -n 5 "$WORK/run_rate.out")"
[ "$(json "$WORK/run_rate/report.json" "j['transport']['cases'][0]['samples']")" = 3000 ] || fail "--rate 500: expected 3000 samples"

# A controller at another rate than the scenario's: refused at prepare, supervisor exits 2.
kill -TERM "$PID_controller"; wait "$PID_controller" 2>/dev/null || true
start controller --scenario "$SCEN" --gains "$WORK/gains.yaml" --rate 1000
expect_refused mismatch "controller refused case II_fault: the run needs 500 Hz, this component runs at 1000 Hz \(--rate, rate_hz\)" \
  supervisor --gains "$WORK/gains.yaml" --wait 30 run "$SCEN" --timing lockstep --out "$WORK/run_mismatch"
# The supervisor's Stop is acknowledged before it exits; the plant's loop logs it: bounded wait (5 s).
undone=0
for _ in $(seq 50); do grep -q "run .* stopped at sample 0" "$WORK/plant.log" && { undone=1; break; }; sleep 0.1; done
[ $undone -eq 1 ] || fail "the supervisor did not undo the prepared case after the refusal (within 5 s)"
echo "run control checks passed"
