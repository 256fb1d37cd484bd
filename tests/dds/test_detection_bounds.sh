#!/usr/bin/env bash
# The degraded modes' detection bounds, measured in a recorded real-time run at 1 kHz (the
# supervisor records every sample, with the estimate's age and the plant's command state), while
# this test freezes (SIGSTOP/SIGCONT) and kills (SIGKILL, restart) the observer and kills and
# restarts, then freezes the controller. Bounds are in loop periods (samples): they do not depend on
# how loaded the machine is (in wall time they stretch only when the plant itself falls behind).
#   observer lost  : no command ever uses an estimate older than `estimate_stale_samples` periods (Controller I only,
#                    estimate_valid = 0, uC = 0 from the first such sample on); frozen for 2.5 s
#                    (far beyond its reader's history), it re-aligns on the samples there and re-converges
#   (the rules are checked on every sample by outages.py)
#   observer back  : compensation resumes only after `settle_samples` consecutive fresh estimates, with an
#                    estimate that has settled (|f_hat - f| < 10 % of the fault)
#   controller lost: after `safe_state_periods` periods without a command the actuators are at zero force
#   controller back: the plant follows it again
#   plant frozen   : (0.5 s, at t = 17.5 s) is not mistaken for a controller loss: no sample from
#                    there on has the actuators in the safe state for 100 samples in a row (the
#                    plant re-anchors its schedule and gives each command its budget from the
#                    sample's publication)
#   The run uses component settings other than the defaults (stale 4, settle 400, safe state
#   after 4 periods; deploy/config/components.yaml has 5, 500, 5) and checks the rules with them:
#   components that ignored --settings would fail the check.
source "$(dirname "$0")/lib.sh"
cat > "$WORK/settings.yaml" <<YAML
plant: {safe_state_periods: 4}
controller: {estimate_stale_samples: 4, settle_samples: 400}
YAML
cat > "$WORK/bounds.yaml" <<YAML
name: detection-bounds
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 19
rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events: [{t: 0.5, actuator: both, kind: offset, value: 300}]
cases: [{name: II_outages, controller: II, fault: true}]
YAML
for c in observer controller plant; do start "$c" --scenario "$WORK/bounds.yaml" --gains "$WORK/gains.yaml" --settings "$WORK/settings.yaml"; done
supervisor_bg "$WORK/supervisor.log" --gains "$WORK/gains.yaml" --wait 30 run "$WORK/bounds.yaml" --timing realtime --out "$WORK/run"
RUN_PID=$SUP_PID
CSV="$WORK/run/II_outages.csv"
until_t 2.0; kill -STOP "$PID_observer"
sleep 2.5; kill -CONT "$PID_observer"  # wall time: the frozen observer does not advance the run
# Frozen for longer than the reader histories hold (16 samples; shorter than the 5 s participant
# lease, so the participants stay matched): the same process
# carries on (the samples it missed are lost; it restarts its estimate from the first one there).
until_t 5.0; grep -q "estimates restart from zero" "$WORK/observer.log" || fail "the resumed observer did not re-align"
until_t 7.0; kill -KILL "$PID_controller"
until_t 7.6; start controller --scenario "$WORK/bounds.yaml" --gains "$WORK/gains.yaml" --settings "$WORK/settings.yaml"
until_t 11.0; kill -KILL "$PID_observer"
until_t 11.5; start observer --scenario "$WORK/bounds.yaml" --gains "$WORK/gains.yaml" --settings "$WORK/settings.yaml"
until_t 15.0; kill -STOP "$PID_controller"
sleep 1; kill -CONT "$PID_controller"
until_t 17.5; kill -STOP "$PID_plant"
sleep 0.5; kill -CONT "$PID_plant"
wait "$RUN_PID" || fail "the real-time run failed: $(tail -n 5 "$WORK/supervisor.log")"
/usr/bin/python3 "$SRC/tests/dds/outages.py" check "$CSV" --samples 19000 --min-estimate-outages 2 \
  --min-command-outages 2 --stale 4 --settle 400 --safe 4 || fail "a detection bound was not met"
# After the plant's freeze (recorded up to 17.5 s when it was stopped, so it froze after that):
# counted against the controller, a 0.5 s freeze would put >= 480 consecutive samples in the
# safe state; a loaded machine may starve the controller for a few periods, not for 100.
longest=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "command_missing") c = i; next }
                   $1 >= 17.5 { run = ($c == 1) ? run + 1 : 0; if (run > m) m = run } END { print m + 0 }' "$CSV")
[ "$longest" -lt 100 ] || fail "the frozen plant put the actuators in the safe state for $longest samples in a row"
grep -q "behind its schedule" "$WORK/plant.log" || fail "the plant did not report falling behind its schedule"
