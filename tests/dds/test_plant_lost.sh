#!/usr/bin/env bash
# Plant lost (SIGKILL) in a live real-time system: observer and controller stop acting (they act
# only on samples) and say so in their health the moment the bound passes: no sample for 5
# periods (5 ms at 1 kHz). Measured from their logs: the silence each reports when it declares the
# plant lost is at least 5 ms (never earlier), and its log stamp is at most 305 ms after the kill
# (5 ms of silence + 300 ms for scheduling on a loaded 2-core machine; the 10 Hz health is not
# waited for). When a plant comes back they join its run and the
# loop is whole again (the plant follows the controller's commands: not in the safe state).
source "$(dirname "$0")/lib.sh"
start_live_system
wait_status "all(comp(n)['state'] == 'running' for n in ('plant', 'controller', 'observer'))" 20 "$WORK/s.json" \
  || fail "the live system did not run: $(cat "$WORK/s.json")"
run_before=$(status_get "$WORK/s.json" "comp('plant')['run_id']")
lines_o=$(wc -l < "$WORK/observer.log"); lines_c=$(wc -l < "$WORK/controller.log")
t_kill=$(date +%s.%N)  # stamped before the kill: a log stamp can then never precede it
kill -KILL "$PID_plant"
wait_status "all(comp(n)['state'] == 'degraded' and 'no samples from the plant' in comp(n)['detail'] for n in ('observer', 'controller'))" 10 "$WORK/s.json" \
  || fail "observer and controller did not report the lost plant: $(cat "$WORK/s.json")"
# The detection bound, from each log's first "no samples from the plant for S s" stamped at or after
# the kill (a stall of the loaded host can make a live plant's samples late for 5 periods before it).
for n in observer controller; do
  eval "skip=\$lines_${n:0:1}"
  /usr/bin/python3 - "$WORK/$n.log" "$skip" "$t_kill" "$n" <<'PY' || fail "$n: the lost plant was not detected within its bound"
import re, sys, time
path, skip, t_kill, name = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
lt = time.localtime(t_kill)  # the log stamps: local time of day, to the millisecond
kill_of_day = lt.tm_hour * 3600 + lt.tm_min * 60 + lt.tm_sec + t_kill % 1
found, open_loss = None, None  # open_loss: a loss declared before the kill and not over at it
with open(path) as log:
    for line in list(log)[skip:]:
        if "samples from the plant are back" in line:
            open_loss = None
        m = re.match(r"\[(\d+):(\d+):(\d+\.\d+)\].*no samples from the plant for ([0-9.]+) s", line)
        if not m:
            continue
        hh, mm, ss, silent = int(m[1]), int(m[2]), float(m[3]), float(m[4])
        delay = (hh * 3600 + mm * 60 + ss - kill_of_day + 43200) % 86400 - 43200  # across midnight too
        if delay >= -0.001:  # log stamps: truncated to 1 ms
            found = (line.strip(), silent, delay)
            break
        print(f"{name}: before the kill ({-delay * 1e3:.0f} ms): {line.strip()}")
        open_loss = (line.strip(), silent, 0.0)
found = found or open_loss  # the plant was already counted lost when it was killed
assert found, f"{name} logged no lost plant after the kill"
line, silent, delay = found
print(f"{name}: plant lost declared after {silent:.3f} s of silence, logged {delay * 1e3:.0f} ms after the kill")
assert silent >= 0.005, f"declared after {silent} s of silence: earlier than 5 periods: {line}"
assert delay <= 0.305, f"logged {delay:.3f} s after the kill: later than 305 ms: {line}"
PY
done
seq_c=$(status_get "$WORK/s.json" "comp('controller')['seq']"); seq_o=$(status_get "$WORK/s.json" "comp('observer')['seq']")
sleep 1
wait_status "'seq' in comp('controller') and 'seq' in comp('observer')" 10 "$WORK/s2.json" \
  || fail "no status of observer and controller: $(cat "$WORK/s2.json")"
[ "$(status_get "$WORK/s2.json" "comp('controller')['seq']")" = "$seq_c" ] || fail "the controller kept acting without samples"
[ "$(status_get "$WORK/s2.json" "comp('observer')['seq']")" = "$seq_o" ] || fail "the observer kept acting without samples"
start plant --scenario "$SCEN" --autostart
wait_status "comp('plant')['run_id'] != $run_before and all(comp(n)['state'] == 'running' and comp(n)['run_id'] == comp('plant')['run_id'] for n in ('plant', 'observer', 'controller'))" 30 "$WORK/s.json" \
  || fail "observer and controller did not rejoin the restarted plant: $(cat "$WORK/s.json")"
s1=$(status_get "$WORK/s.json" "comp('plant')['seq']")
sleep 1
wait_status "comp('controller')['seq'] > $s1 and 'state' in comp('plant')" 10 "$WORK/s3.json" \
  || fail "the controller does not answer the new plant: $(cat "$WORK/s3.json")"
[ "$(status_get "$WORK/s3.json" "comp('plant')['state']")" = running ] \
  || fail "the restarted plant is not followed: $(status_get "$WORK/s3.json" "comp('plant')['detail']")"
echo "plant back: observer and controller joined its run"
