#!/usr/bin/env bash
# The degraded modes' detection bounds, measured in a recorded real-time run at 1 kHz (the
# supervisor records every sample, with the estimate's age and the plant's command state), while
# this test freezes (SIGSTOP/SIGCONT) and kills (SIGKILL, restart) the observer and kills and
# restarts the controller. Bounds are in loop periods: the plant steps on absolute 1 ms deadlines,
# so they are wall-time bounds too, and they do not depend on how loaded the machine is.
#   observer lost  : no command ever uses an estimate older than 5 periods (Controller I only,
#                    estimate_valid = 0, uC = 0 from the first such sample on)
#   observer back  : compensation resumes only after 500 consecutive fresh estimates, with an
#                    estimate that has settled (|f_hat - f| < 10 % of the fault)
#   controller lost: after 5 periods without a command the actuators are at zero force
#   controller back: the plant follows it again
source "$(dirname "$0")/lib.sh"
cat > "$WORK/bounds.yaml" <<YAML
name: detection-bounds
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 16
rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events: [{t: 0.5, actuator: both, kind: offset, value: 300}]
cases: [{name: II_outages, controller: II, fault: true}]
YAML
for c in observer controller plant; do start "$c" --scenario "$WORK/bounds.yaml" --gains "$WORK/gains.yaml"; done
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$WORK/bounds.yaml" --timing realtime --out "$WORK/run" \
  > "$WORK/supervisor.log" 2>&1 &
RUN_PID=$!; PIDS+=($RUN_PID)
CSV="$WORK/run/II_outages.csv"
# until_t T: waits until the recording has reached simulated time T [s] (the CSV grows every 100 ms).
until_t() {
  local deadline=$((SECONDS + 60)) t
  while [ $SECONDS -lt $deadline ]; do
    t=$(tail -n 2 "$CSV" 2>/dev/null | head -n 1 | cut -d, -f1) || true
    [[ "$t" =~ ^[0-9.]+$ ]] && awk -v a="$t" -v b="$1" 'BEGIN{exit !(a >= b)}' && return 0
    kill -0 "$RUN_PID" 2>/dev/null || fail "the run ended before t = $1 s"
    sleep 0.05
  done
  fail "the recording did not reach t = $1 s"
}
until_t 2.0; kill -STOP "$PID_observer"
until_t 3.0; kill -CONT "$PID_observer"
until_t 6.0; kill -KILL "$PID_controller"
until_t 6.6; start controller --scenario "$WORK/bounds.yaml" --gains "$WORK/gains.yaml"
until_t 10.0; kill -KILL "$PID_observer"
until_t 10.5; start observer --scenario "$WORK/bounds.yaml" --gains "$WORK/gains.yaml"
wait "$RUN_PID" || fail "the real-time run failed: $(tail -n 5 "$WORK/supervisor.log")"
/usr/bin/python3 - "$CSV" <<'PY' || fail "a detection bound was not met"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 16000, f"{len(rows)} samples recorded"
I = lambda r, c: int(r[c]); F = lambda r, c: float(r[c])
STALE, SETTLE, SAFE = 5, 500, 5
# Observer lost: commands the controller sent (not held by the plant) never use an estimate older
# than 5 periods; from the first such sample on they are Controller I only.
fresh = [r for r in rows if not I(r, "command_late")]
stale = [r for r in fresh if I(r, "estimate_age") > STALE]
assert len(stale) > 500, f"only {len(stale)} commands saw a stale estimate: was the observer stopped?"
bad = [r["t"] for r in stale if I(r, "estimate_valid") or I(r, "compensation_on") or F(r, "uC_f") or F(r, "uC_r")]
assert not bad, f"compensation from a stale estimate at t = {bad[:5]}"
# Outages of the estimate (stale stretches) and what followed each: at least two (freeze, kill).
outages, i = [], 0
while i < len(rows):
    if not I(rows[i], "command_late") and I(rows[i], "estimate_age") > STALE:
        j = i
        while j < len(rows) and (I(rows[j], "estimate_age") > STALE or I(rows[j], "command_late")): j += 1
        outages.append((i, j)); i = j
    else:
        i += 1
lasting = [(a, b) for a, b in outages if b - a > 100]
assert len(lasting) >= 2, f"expected the freeze and the kill of the observer, found outages {outages[:10]}"
for a, b in lasting:
    # Compensation resumes only after SETTLE consecutive fresh estimates, with a settled estimate.
    back = next((k for k in range(b, len(rows)) if I(rows[k], "compensation_on")), None)
    assert back is not None, f"compensation never resumed after the outage at t = {rows[a]['t']}"
    assert back - b >= SETTLE, f"compensation resumed {back - b} samples after the estimates came back"
    err = max(abs(F(rows[back], "fhat_f") - F(rows[back], "f_f")), abs(F(rows[back], "fhat_r") - F(rows[back], "f_r")))
    assert err < 0.1 * abs(F(rows[back], "f_f")), f"resumed with an unsettled estimate (error {err:.3f} units)"
    print(f"observer outage t = {rows[a]['t']}..{rows[b-1]['t']} s: Controller I at the first sample with an "
          f"estimate older than {STALE} periods; compensation back {(back - b)} samples after fresh estimates "
          f"(estimate error {err:.3f} units)")
# Controller lost: a run of missing commands puts the actuators at zero force at its 5th period.
streaks, i = [], 0
while i < len(rows):
    if I(rows[i], "command_late"):
        j = i
        while j < len(rows) and I(rows[j], "command_late"): j += 1
        streaks.append((i, j)); i = j
    else:
        i += 1
for a, b in streaks:
    for k in range(a, b):
        want = (k - a + 1) >= SAFE
        assert I(rows[k], "command_missing") == want, f"t = {rows[k]['t']}: {k - a + 1} periods without a command, safe state {rows[k]['command_missing']}"
        if want:
            assert F(rows[k], "u_f") == 0 and F(rows[k], "u_r") == 0, f"t = {rows[k]['t']}: force in the safe state"
long = [(a, b) for a, b in streaks if b - a > 300]
assert long, "the controller outage was not seen"
a, b = max(long, key=lambda s: s[1] - s[0])
assert b < len(rows) - 1000, "the plant did not follow the restarted controller"
print(f"controller outage t = {rows[a]['t']}..{rows[b-1]['t']} s: zero force from the {SAFE}th period without a "
      f"command ({b - a} periods in all); the plant followed the restarted controller")
late = sum(1 for r in rows if I(r, "command_late"))
print(f"{late} late or missing commands in {len(rows)} periods")
PY
