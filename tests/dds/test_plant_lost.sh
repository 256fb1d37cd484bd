#!/usr/bin/env bash
# Plant lost (SIGKILL) in a live real-time system: observer and controller stop acting (they act
# only on samples) and say so in their health within a bound (10 periods and >= 100 ms, seen
# through the 10 Hz health); when a plant comes back they join its run and the loop is whole
# again (the plant follows the controller's commands: not in the safe state).
source "$(dirname "$0")/lib.sh"
start_live_system
# wait_states EXPR TIMEOUT_S: polls `status --json` until the python expression (on j) holds.
wait_states() {
  local deadline=$((SECONDS + $2))
  while [ $SECONDS -lt $deadline ]; do
    supervisor --wait 1 status --json > "$WORK/s.json" 2>/dev/null || true
    [ "$(json "$WORK/s.json" "bool($1)" 2>/dev/null)" = True ] && return 0
    sleep 0.1
  done
  return 1
}
C="j['components']"
wait_states "$C['plant']['state'] == 'running' and $C['controller']['state'] == 'running' and $C['observer']['state'] == 'running'" 20 \
  || fail "the live system did not run: $(cat "$WORK/s.json")"
run_before=$(json "$WORK/s.json" "$C['plant']['run_id']")
kill -KILL "$PID_plant"
t_kill=$SECONDS
wait_states "all($C[n]['state'] == 'degraded' and 'no samples from the plant' in $C[n]['detail'] for n in ('observer', 'controller'))" 10 \
  || fail "observer and controller did not report the lost plant: $(cat "$WORK/s.json")"
echo "plant lost: reported by observer and controller within $((SECONDS - t_kill)) s of the kill (query included)"
seq_c=$(json "$WORK/s.json" "$C['controller']['seq']"); seq_o=$(json "$WORK/s.json" "$C['observer']['seq']")
sleep 1
supervisor --wait 1 status --json > "$WORK/s2.json" || true  # exit 3: the plant is missing
[ "$(json "$WORK/s2.json" "$C['controller']['seq']")" = "$seq_c" ] || fail "the controller kept acting without samples"
[ "$(json "$WORK/s2.json" "$C['observer']['seq']")" = "$seq_o" ] || fail "the observer kept acting without samples"
start plant --scenario "$SCEN" --autostart
wait_states "$C['plant']['run_id'] != $run_before and all($C[n]['state'] == 'running' and $C[n]['run_id'] == $C['plant']['run_id'] for n in ('plant', 'observer', 'controller'))" 30 \
  || fail "observer and controller did not rejoin the restarted plant: $(cat "$WORK/s.json")"
s1=$(json "$WORK/s.json" "$C['plant']['seq']")
sleep 1
supervisor --wait 1 status --json > "$WORK/s3.json"
[ "$(json "$WORK/s3.json" "$C['plant']['state']")" = running ] || fail "the restarted plant is not followed: $(json "$WORK/s3.json" "$C['plant']['detail']")"
[ "$(json "$WORK/s3.json" "$C['controller']['seq'] > $s1")" = True ] || fail "the controller does not answer the new plant"
echo "plant back: observer and controller joined its run"
