#!/usr/bin/env bash
# Deadline monitoring a user can trust. Lockstep: the counts are reported as not applicable (a
# step has no real-time deadline). Real time at 1 kHz with two deliberate gaps (the controller
# frozen by SIGSTOP for 0.3 s and 0.2 s): the plant's counted command deadline misses equal the
# arrival gaps longer than the deadline in the recorded stamps (tests/dds/deadline_gaps.py: a gap
# within 1 ms below or 2 ms above the deadline may go either way), at
# least the two made on purpose; its late commands are exactly the round trips over the budget.
source "$(dirname "$0")/lib.sh"
scenario() {  # FILE DURATION CASES
  cat > "$1" <<YAML
name: deadline-crosscheck
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: $2
rate_hz: 1000
record_rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
cases: [$3]
YAML
}
scenario "$WORK/lock.yaml" 1 "{name: I_lock, controller: I, fault: false}, {name: II_lock, controller: II, fault: false}"
for c in observer controller plant; do start "$c" --scenario "$WORK/lock.yaml" --gains "$WORK/gains.yaml"; done
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$WORK/lock.yaml" --out "$WORK/lock" > "$WORK/lock.log" 2>&1 \
  || { cat "$WORK/lock.log"; fail "lockstep run failed"; }
/usr/bin/python3 - "$WORK/lock/report.json" <<'PY' || fail "lockstep deadline counts are not reported as not applicable"
import json, sys
for c in json.load(open(sys.argv[1]))["transport"]["cases"]:
    d = c["deadline_missed"]
    assert isinstance(d, str) and d.startswith("not applicable"), d
    assert c["stages_us"]["step"]["count"] > 0 and c["stages_us"]["plant_integrate"]["count"] > 0, c["stages_us"].keys()
print("lockstep: deadline misses not applicable in", len(json.load(open(sys.argv[1]))["transport"]["cases"]), "cases")
PY
supervisor --wait 5 status > "$WORK/status_lock.txt" || fail "status failed"
grep -E '^plant +yes .* n/a ' "$WORK/status_lock.txt" > /dev/null || { cat "$WORK/status_lock.txt"; fail "status does not show n/a after a lockstep run"; }
for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait "${PIDS[@]}" 2>/dev/null || true; PIDS=()

scenario "$WORK/rt.yaml" 8 "{name: II_rt, controller: II, fault: false}"
for c in observer controller plant; do start "$c" --scenario "$WORK/rt.yaml" --gains "$WORK/gains.yaml"; done
supervisor_bg "$WORK/rt.log" --gains "$WORK/gains.yaml" --wait 30 run "$WORK/rt.yaml" --timing realtime --out "$WORK/rt"
# The gaps, once the run is under way (the plant's health shows it stepping).
wait_status "comp('plant')['seq'] > 1500" 60 "$WORK/s.json" || fail "the real-time run did not get under way: $(cat "$WORK/s.json")"
kill -STOP "$PID_controller"; sleep 0.3; kill -CONT "$PID_controller"
sleep 1.5
kill -STOP "$PID_controller"; sleep 0.2; kill -CONT "$PID_controller"
wait "$SUP_PID" || { cat "$WORK/rt.log"; fail "real-time run failed"; }
[ -f "$WORK/rt/stamps/II_rt.csv" ] || fail "no stamps recording"
/usr/bin/python3 "$SRC/tests/dds/deadline_gaps.py" "$WORK/rt/report.json" "$WORK/rt/stamps/II_rt.csv" 2 \
  || fail "counted deadline misses do not match the recorded arrival gaps"
