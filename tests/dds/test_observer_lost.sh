#!/usr/bin/env bash
# Observer lost (SIGKILL) in a live real-time system with a compensated fault: the controller
# notices, falls back to Controller I (compensation off) and reports degraded; a restarted
# observer re-converges and compensation resumes only after its estimate has settled: the
# controller logs "settled at sample K" after settle_samples (500) fresh estimates, and its first
# "compensation on at sample J" after the restart has J >= K.
# Before that, an observer frozen for 6 ms (late, every sample kept: no restart from zero) is lost
# for a few samples and trusted again at once when its estimates come back unbroken, without the
# 500-sample settling a restarted observer needs.
source "$(dirname "$0")/lib.sh"
start_live_system
supervisor inject --actuator both --kind offset --value 300 --id lost-offset > /dev/null || fail "inject failed"
C="comp('controller')"
wait_status "$C['state'] == 'running' and $C['compensation_on']" 10 "$WORK/s.json" \
  || fail "compensation did not switch on for the injected fault: $(status_get "$WORK/s.json" "$C['detail']")"
freeze_observer() {
  /usr/bin/python3 -c 'import os, signal, sys, time
pid = int(sys.argv[1]); os.kill(pid, signal.SIGSTOP); time.sleep(0.006); os.kill(pid, signal.SIGCONT)' "$PID_observer"
}
back=""
for attempt in 1 2 3; do  # a freeze that lost samples in transport (a loaded host) restarts the estimates: again
  lines=$(wc -l < "$WORK/controller.log"); lines_o=$(wc -l < "$WORK/observer.log")
  freeze_observer
  for _ in $(seq 50); do
    back=$(awk -v skip="$lines" 'NR > skip && /observer estimates back at sample/ { print; exit }' "$WORK/controller.log")
    [ -n "$back" ] && break
    sleep 0.1
  done
  [ -n "$back" ] && break
  tail -n +"$((lines_o + 1))" "$WORK/observer.log" | grep -q "lost (observer frozen or starved)" \
    || fail "the controller did not trust the late observer's unbroken estimates again: $(tail -n +"$((lines + 1))" "$WORK/controller.log")"
done
[ -n "$back" ] || fail "every freeze of the observer lost samples"
lost_line=$(awk -v skip="$lines" 'NR > skip && /no fresh fault estimate at sample/ { print; exit }' "$WORK/controller.log")
[ -n "$lost_line" ] || fail "the frozen observer was not noticed: $back"
k_lost=$(echo "$lost_line" | sed -E 's/.*at sample ([0-9]+).*/\1/'); k_back=$(echo "$back" | sed -E 's/.*back at sample ([0-9]+),.*/\1/')
since=$(echo "$back" | sed -E 's/.*unbroken since sample ([0-9]+).*/\1/')
[ "$since" -lt "$k_lost" ] || fail "estimates unbroken since sample $since, after the loss at sample $k_lost"
[ $((k_back - k_lost)) -lt 500 ] || fail "trusted again $((k_back - k_lost)) samples after the loss: as slow as settling"
# Up to the line that trusts them again: a later loss (a stalled host dropping samples in transport)
# rightly makes the estimates settle, and is not this freeze.
awk -v skip="$lines" 'NR > skip { print } NR > skip && /observer estimates back at sample/ { exit }' "$WORK/controller.log" \
  | grep -q "observer estimates settled" && fail "the late observer's estimates were made to settle"
echo "observer frozen 6 ms: lost at sample $k_lost, trusted again at sample $k_back (unbroken since $since)"
kill -KILL "$PID_observer"
wait_status "$C['state'] == 'degraded' and not $C['compensation_on'] and 'observer lost' in $C['detail']" 8 "$WORK/s.json" \
  || fail "the controller did not fall back to Controller I, saying the observer is lost: $(status_get "$WORK/s.json" "$C['detail']")"
t_restart=$SECONDS; lines=$(wc -l < "$WORK/controller.log")
start observer --scenario "$SCEN" --gains "$WORK/gains.yaml"
wait_status "$C['state'] == 'running' and $C['compensation_on']" 20 "$WORK/s.json" \
  || fail "compensation did not resume with the restarted observer: $(status_get "$WORK/s.json" "$C['detail']")"
settled=$(awk -v skip="$lines" 'NR > skip && /observer estimates settled at sample/ { print; exit }' "$WORK/controller.log")
[ -n "$settled" ] || fail "the controller did not log the restarted observer's estimates as settled"
resumed=$(awk -v skip="$lines" 'NR > skip && /compensation on at sample/ { print; exit }' "$WORK/controller.log")
[ -n "$resumed" ] || fail "the controller did not log compensation switching on again"
fresh=$(echo "$settled" | sed -E 's/.*settled at sample [0-9]+ \(([0-9]+) fresh samples\).*/\1/')
k_settled=$(echo "$settled" | sed -E 's/.*settled at sample ([0-9]+) .*/\1/')
k_on=$(echo "$resumed" | sed -E 's/.*compensation on at sample ([0-9]+).*/\1/')
[ "$fresh" -ge 500 ] || fail "the estimates counted as settled after $fresh fresh ones, not the 500 of settle_samples"
[ "$k_on" -ge "$k_settled" ] || fail "compensation on at sample $k_on, before the estimates settled at sample $k_settled"
echo "estimates settled at sample $k_settled ($fresh fresh), compensation on again at sample $k_on"
echo "observer lost: fallback to Controller I, resumed $((SECONDS - t_restart)) s after the restart"
