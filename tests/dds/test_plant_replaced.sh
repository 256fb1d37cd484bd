#!/usr/bin/env bash
# A plant killed in the middle of a recorded real-time run and started again: the vehicle's
# state died with the old process, so the new one must not re-run the run from its beginning
# under the same id (it receives the last Start as a late joiner). It refuses the run and waits at
# rest; the supervisor ends the case as incomplete once the plant has refused it, and keeps the
# recording of the old plant up to its kill: one plant lifetime, every sample from 0, no sample
# repeated, no splice of a second run. A new run then goes with the new plant.
source "$(dirname "$0")/lib.sh"
start_random_road_run "$WORK/live.yaml" plant-replaced  # 8 s, case II_live
CSV="$WORK/run/II_live.csv"
until_t 2.0
kill -KILL "$PID_plant"; wait "$PID_plant" 2>/dev/null || true
start plant --scenario "$WORK/live.yaml" --gains "$WORK/gains.yaml"
t_restart=$SECONDS
if wait "$RUN_PID"; then fail "the run of a killed plant was reported complete: $(cat "$WORK/supervisor.log")"; fi
[ $((SECONDS - t_restart)) -le 20 ] || fail "the supervisor took $((SECONDS - t_restart)) s to end the case"
grep -q "case II_live incomplete" "$WORK/supervisor.log" || fail "the case was not reported incomplete: $(cat "$WORK/supervisor.log")"
grep -q "was started with another plant process" "$WORK/plant.log" \
  || fail "the new plant did not refuse the run in progress: $(cat "$WORK/plant.log")"
grep -q "run [0-9]* started" "$WORK/plant.log" && fail "the new plant started the old run: $(cat "$WORK/plant.log")"
/usr/bin/python3 - "$CSV" "$WORK/run/report.json" <<'PY' || fail "the recording is not the old plant's run up to its kill"
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1]))]
t = [float(r["t"]) for r in rows]
assert len(t) > 1500, f"{len(t)} samples recorded before the kill at t >= 2 s"
steps = {round((b - a) * 1000) for a, b in zip(t, t[1:])}
assert steps == {1}, f"the recording is not one run sample by sample (steps of {sorted(steps)} periods)"
assert t[0] == 0 and t[-1] < 6.0, f"recorded t = {t[0]}..{t[-1]}: beyond the old plant's life"
case = json.load(open(sys.argv[2]))["cases"][0]
assert case["status"] != "ok", f"report status {case['status']}: the incomplete case reported complete"
print(f"recording: {len(t)} samples, t 0..{t[-1]:.3f} s, one plant lifetime; case status {case['status']}")
PY
# The new plant runs a new run.
sed 's/^duration_s: 8$/duration_s: 2/' "$WORK/live.yaml" > "$WORK/short.yaml"
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$WORK/short.yaml" --timing realtime --out "$WORK/run2" > "$WORK/run2.log" 2>&1 \
  || fail "a new run with the new plant failed: $(cat "$WORK/run2.log")"
echo "plant replaced mid-run: the old run ended with its plant, the new plant refused it and ran a new one"
