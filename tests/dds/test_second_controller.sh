#!/usr/bin/env bash
# A second controller for the same vehicle (misconfiguration) is detected and refused: the plant
# keeps following the first one, says so in its health, and never mixes the two command streams.
# Checked on a recorded real-time run (random road from t = 0, Controller II, no fault): the
# second controller (passive, compensation off: every command it sends is exactly zero) joins
# while the run is in progress, for at least 1000 of its samples; in the recording every command
# the plant applied from the first non-zero one on is non-zero, i.e. the first controller's.
source "$(dirname "$0")/lib.sh"
SCEN="$WORK/live.yaml"
start_random_road_run "$SCEN" second-controller
wait_status "comp('plant')['state'] == 'running' and comp('controller')['state'] == 'running'" 30 "$WORK/s.json" \
  || fail "the recorded run did not start: $(cat "$WORK/s.json")"
"$BIN/controller/aftc-controller" "${COMMON[@]}" --scenario "$SCEN" --gains "$WORK/gains.yaml" --controller passive \
  --compensation off > "$WORK/controller2.log" 2>&1 &
SECOND=$!; PIDS+=($SECOND)
wait_status "'second controller refused' in comp('plant')['detail']" 15 "$WORK/s.json" \
  || fail "second controller not detected (plant: '$(status_get "$WORK/s.json" "comp('plant')['detail']")')"
refused_at=$(status_get "$WORK/s.json" "comp('plant')['seq']")  # the plant's sample when it reported the refusal
[ "$(status_get "$WORK/s.json" "comp('plant')['rejected_inputs'] > 0")" = True ] || fail "refused commands not counted"
[ "$(status_get "$WORK/s.json" "comp('plant')['state']")" = running ] || fail "plant left its controller"
kill -0 "$RUN_PID" 2>/dev/null || fail "the run ended before the second controller was refused: nothing recorded to check"
wait "$RUN_PID" || { cat "$WORK/supervisor.log"; fail "the recorded run failed"; }
joined=$( (grep -o 'joined run [0-9]* at sample [0-9]*' "$WORK/controller2.log" || true) | head -n 1 | awk '{print $NF}')
# Up while the run control is still announced, it prepares the run instead of joining it (no
# sample logged): it publishes from the sample where the plant reported the refusal, at the latest.
if [ -z "$joined" ] && grep -q "run [0-9]* 'II_live' prepared" "$WORK/controller2.log"; then joined="$refused_at"; fi
[[ "$joined" =~ ^[0-9]+$ ]] || fail "the second controller never joined the run: $(tail -n 5 "$WORK/controller2.log")"
kill -TERM "$SECOND"; wait "$SECOND" 2>/dev/null || true
/usr/bin/python3 - "$WORK/run/II_live.csv" "$joined" <<'PY' || fail "the recording mixes the two command streams"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
joined = int(sys.argv[2])
# The commands the plant applied; where none came (command_missing: it held the last one, or
# after 5 periods went to the safe state, zero force) the sample says nothing about the streams.
u = [(float(r["u_f"]), float(r["u_r"])) if r["command_missing"] == "0" else None for r in rows]
first = next(k for k, c in enumerate(u) if c not in (None, (0.0, 0.0)))
checked = [k for k in range(max(first, joined), len(u)) if u[k] is not None]
assert len(checked) >= 1000, f"only {len(checked)} commands recorded while the second controller published"
zero = [k for k in range(first, len(u)) if u[k] == (0.0, 0.0)]
assert not zero, f"{len(zero)} recorded commands are the second controller's (exactly zero), first at sample {zero[0]}"
print(f"{len(rows)} samples recorded, {len(checked)} commands applied while the second controller published: "
      f"every command from sample {first} on is the first controller's")
PY
echo "second controller refused; plant state running; its commands never recorded"
