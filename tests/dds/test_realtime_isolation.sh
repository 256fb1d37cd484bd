#!/usr/bin/env bash
# Real time at 1 kHz over DDS with the rear actuator stuck (2-6 s): the controller isolates it,
# `status` shows the isolation while it lasts, Controller II does not wind up (the rear command
# stays near Controller I's instead of running to kilonewtons), and the report carries it.
source "$(dirname "$0")/lib.sh"
cat > "$WORK/stuck.yaml" <<YAML
name: realtime-stuck
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 8
rate_hz: 1000
seed: 17
road: {type: random, speed_kmh: 20, iso_class: C}
fault:
  unit: newton
  events:
    - {t: 2.0, actuator: rear, kind: stuck}
    - {t: 6.0, actuator: rear, kind: clear}
cases:
  - {name: II_stuck, controller: II, fault: true}
YAML
for c in observer controller plant; do start "$c" --scenario "$WORK/stuck.yaml" --gains "$WORK/gains.yaml"; done
# `watch` runs through the whole run on one participant (a table every second): polling with
# `status`, a new participant each time, can miss the isolation's 4 s on a loaded machine.
supervisor_bg "$WORK/watch.log" watch
WATCH_PID=$SUP_PID
supervisor_bg "$WORK/supervisor.log" --gains "$WORK/gains.yaml" --wait 30 run "$WORK/stuck.yaml" --timing realtime --out "$WORK/run"
RUN_PID=$SUP_PID
wait $RUN_PID || { cat "$WORK/supervisor.log"; fail "the real-time run failed"; }
# The release (the isolation is back to none from about 7.1 s): a line after the stuck one; a
# line before the fault would not show it. The controller reports its last isolation after the
# run, so watch (a table a second) shows it within a few seconds.
released() {
  sed -n '/isolation front none, rear stuck [-0-9]* N/,$p' "$WORK/watch.log" | grep -q "isolation front none, rear none"
}
for _ in $(seq 50); do released && break; sleep 0.1; done
kill -TERM "$WATCH_PID"; wait "$WATCH_PID" || fail "watch did not stop cleanly on SIGTERM"
grep -q "isolation front none, rear stuck [-0-9]* N" "$WORK/watch.log" \
  || fail "status never showed the rear actuator isolated as stuck: $(tail -n 20 "$WORK/watch.log")"
released || fail "status never showed the actuators without isolation after the stuck rear one: $(tail -n 20 "$WORK/watch.log")"
/usr/bin/python3 - "$WORK/run/report.json" "$WORK/run/II_stuck.csv" <<'PY' || fail "the isolation run's report does not show the stuck rear actuator handled"
import csv, json, sys
r = json.load(open(sys.argv[1])); c = r["cases"][0]
iso = c["isolation"]["rear"]
assert iso["kind"] == "stuck", f"rear isolation {iso}"
# The isolator weighs usable estimates only: the bound is 1.5 s of them. Time without one (the
# observer late on a loaded machine, estimate_valid = 0 in the recording) does not count.
rows = list(csv.DictReader(open(sys.argv[2])))
unusable_s = sum(1 for x in rows if 2.0 <= float(x["t"]) < 2.0 + iso["delay_s"] and x["estimate_valid"] == "0") / 1000
assert 0 < iso["delay_s"] - unusable_s < 1.5, f"isolation delay {iso['delay_s']} s, {unusable_s} s of it without a usable estimate"
assert c["reconfigure"] is True
# No wind-up: without isolation the rear command runs to ~1.5 kN RMS on this road.
assert c["rms"]["u_r"] < 150, f"rear command RMS {c['rms']['u_r']} N: wound up"
assert c["peak"]["u_r"] < 600, f"rear command peak {c['peak']['u_r']} N"
print(f"realtime stuck rear: isolated after {iso['delay_s']:.2f} s ({unusable_s:.3f} s without a usable estimate) at {iso['stuck_force_n']:.0f} N, "
      f"u_r RMS {c['rms']['u_r']:.1f} N peak {c['peak']['u_r']:.0f} N")
PY
