#!/usr/bin/env bash
# Supervisor lost (SIGKILL) while it watches a live real-time system with an injected fault and a
# mode it set: the loop keeps running unaffected (samples keep coming at the loop rate, the
# controller answers them, the fault and the mode stay as they were), and a restarted supervisor
# shows the current fault, mode and the components' health at once (transient-local health).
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
sleep 2
# A new supervisor: one status query, with a short wait (the health is transient-local).
supervisor --wait 5 status --json > "$WORK/b.json" || fail "a restarted supervisor does not see the components"
/usr/bin/python3 - "$WORK/a.json" "$WORK/b.json" <<'PY' || fail "the loop was affected by the supervisor's death"
import json, sys
a, b = (json.load(open(f))["components"] for f in sys.argv[1:])
# What the supervisor's death could break: liveness, the loop's progress, the fault and the mode.
# (Not the momentary state: on a loaded machine a component may be degraded for a moment, for
# reasons of its own that the other tests cover.)
for n in ("plant", "observer", "controller"):
    assert b[n]["alive"], f"{n} is not alive: {b[n]['state']} ({b[n]['detail']})"
steps = b["plant"]["seq"] - a["plant"]["seq"]
assert steps > 1000, f"the plant advanced only {steps} samples in 2 s"
assert b["controller"]["seq"] > a["controller"]["seq"] + 1000, "the controller stopped answering"
assert b["observer"]["seq"] > a["observer"]["seq"] + 1000, "the observer stopped estimating"
pl = b["plant"]
assert pl["last_fault_command"]["id"] == "keep-offset" and pl["last_fault_command"]["accepted"], pl["last_fault_command"]
assert abs(pl["fault_n"][0] - 300) < 1e-6 and abs(pl["fault_n"][1] - 300) < 1e-6, f"fault {pl['fault_n']}"
assert b["controller"]["compensation_mode"] == 2 and not b["controller"]["compensation_on"], "the mode was lost"
print(f"supervisor lost: the loop ran on ({steps} samples in 2 s), fault and mode picked up by a new supervisor")
PY
