#!/usr/bin/env bash
# Supervisor lost (SIGKILL) while it watches a live real-time system with an injected fault and a
# mode it set: the loop keeps running (plant, observer and controller advance by 1000 samples
# after its death, polled within a bound), the fault and the mode stay as they were, and a
# restarted supervisor shows the current fault, mode and health at once (transient-local health).
# Then each component, in the middle of the live run, stops cleanly on SIGINT or SIGTERM.
source "$(dirname "$0")/lib.sh"
start_live_system
supervisor_bg "$WORK/watch.log" watch
WATCH=$SUP_PID
for _ in $(seq 100); do grep -q "controller" "$WORK/watch.log" 2>/dev/null && break; sleep 0.1; done
supervisor --timeout 5 inject --actuator both --kind offset --value 300 --id keep-offset > /dev/null || fail "inject failed"
supervisor --timeout 5 mode --compensation off > /dev/null || fail "mode failed"
sleep 1
kill -KILL "$WATCH"; wait "$WATCH" 2>/dev/null || true
kill -0 "$WATCH" 2>/dev/null && fail "the watching supervisor survived SIGKILL?"
pgrep -f -- "--topic-prefix $PREFIX .*watch" > /dev/null && fail "a watching supervisor is still running"
supervisor --wait 5 status --json > "$WORK/a.json" || fail "no status after the supervisor died"
# A new supervisor: one status query, with a short wait (the health is transient-local). It shows
# the fault and the mode at once.
supervisor --wait 5 status --json > "$WORK/b.json" || fail "a restarted supervisor does not see the components"
/usr/bin/python3 - "$WORK/b.json" <<'PY' || fail "the fault or the mode was lost with the supervisor"
import json, sys
b = json.load(open(sys.argv[1]))["components"]
for n in ("plant", "observer", "controller"):
    assert b[n]["alive"], f"{n} is not alive: {b[n]['state']} ({b[n]['detail']})"
pl = b["plant"]
assert pl["last_fault_command"]["id"] == "keep-offset" and pl["last_fault_command"]["accepted"], pl["last_fault_command"]
assert abs(pl["fault_n"][0] - 300) < 1e-6 and abs(pl["fault_n"][1] - 300) < 1e-6, f"fault {pl['fault_n']}"
assert b["controller"]["compensation_mode"] == 2 and not b["controller"]["compensation_on"], "the mode was lost"
PY
# The loop runs on without any supervisor: plant, controller and observer each advance by 1000
# samples after it died (polled, within 30 s: a loaded machine is slower, a stopped loop never).
progressed() {
  supervisor --wait 5 status --json > "$WORK/c.json" 2>/dev/null || return 1
  /usr/bin/python3 - "$WORK/a.json" "$WORK/c.json" <<'PY'
import json, sys
a, c = (json.load(open(f))["components"] for f in sys.argv[1:])
steps = {n: c[n]["seq"] - a[n]["seq"] for n in ("plant", "observer", "controller")}
if min(steps.values()) < 1000:
    print(f"advanced so far: {steps}")
    sys.exit(1)
print(f"supervisor lost: the loop ran on ({steps}), fault and mode picked up by a new supervisor")
PY
}
deadline=$((SECONDS + 30))
until progressed > "$WORK/progress.txt"; do
  [ $SECONDS -lt $deadline ] || fail "the loop did not advance 1000 samples after the supervisor died: $(cat "$WORK/progress.txt")"
  sleep 0.5
done
cat "$WORK/progress.txt"
# And the components themselves stop cleanly on SIGINT/SIGTERM in the middle of a live run.
stop_cleanly plant INT
stop_cleanly observer TERM
stop_cleanly controller TERM
echo "components stopped cleanly on SIGINT/SIGTERM while running"
