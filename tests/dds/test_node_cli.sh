#!/usr/bin/env bash
# aftc-node: bad --components lists and options for nodes it does not run are refused (exit 2,
# naming the option and value) before any DDS entity exists; `launch --layout` refuses an unknown
# layout; a single-layout process runs a live system and stops cleanly on SIGINT and SIGTERM
# (exit 0, every node stopped).
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
NODE="$BIN/node/aftc-node"
expect2() {  # expect2 MESSAGE ARGS...: aftc-node ARGS exits 2 and says MESSAGE
  local msg="$1" rc=0; shift
  "$NODE" "${COMMON[@]}" "$@" > "$WORK/bad.log" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || fail "aftc-node $* exited $rc, not 2: $(tail -n 2 "$WORK/bad.log")"
  grep -qF -- "$msg" "$WORK/bad.log" || fail "aftc-node $*: no '$msg' in: $(tail -n 2 "$WORK/bad.log")"
}
expect2 "'gearbox' is not one of plant, observer, controller" --components observer,gearbox
expect2 "'observer' is named twice" --components observer,controller,observer
expect2 "--autostart" --components observer,controller --autostart
expect2 "applies to the controller" --components plant,observer --scenario "$SCEN" --compensation off
expect2 "--components is required" --scenario "$SCEN"
expect2 "the plant needs a scenario" --components plant,observer,controller --gains "$WORK/gains.yaml"
rc=0; supervisor --scenario "$SCEN" launch --layout pairs > "$WORK/badlayout.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "launch --layout pairs exited $rc, not 2"
grep -q "pairs" "$WORK/badlayout.log" || fail "launch --layout pairs: the value is not named"

# A live system in one process: all three report from the same pid, the loop runs at 1 kHz.
for sig in INT TERM; do
  start node --components plant,observer,controller --scenario "$SCEN" --gains "$WORK/gains.yaml" --autostart
  await_status "$WORK/up.json" --json || fail "the nodes of one process not seen within 30 s"
  for c in plant observer controller; do
    [ "$(json "$WORK/up.json" "j['components']['$c']['pid']")" = "$PID_node" ] || fail "$c does not run in aftc-node (pid $PID_node)"
  done
  for c in plant controller; do await_state "$c" running "$WORK/run.json"; done
  stop_cleanly node "$sig"
  [ "$(grep -c "stopped cleanly" "$WORK/node.log")" -eq 3 ] || fail "not every node stopped cleanly on SIG$sig"
  mv "$WORK/node.log" "$WORK/node_$sig.log"
done
echo "aftc-node: bad input refused, one process runs the live system and stops cleanly"
