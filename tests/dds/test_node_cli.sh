#!/usr/bin/env bash
# aftc-node: bad --components lists and options for nodes it does not run are refused (exit 2,
# naming the option and value) before any DDS entity exists; `launch --layout` refuses an unknown
# layout; a single-layout process runs a live system and stops cleanly on SIGINT and SIGTERM
# (exit 0, every node stopped).
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
NODE="$BIN/node/aftc-node"
expect2() { local msg="$1"; shift; expect_refused node_args "$msg" "$NODE" "${COMMON[@]}" "$@"; }  # MESSAGE ARGS...
expect2 "'gearbox' is not one of plant, observer, controller" --components observer,gearbox
expect2 "'observer' is named twice" --components observer,controller,observer
expect2 "--autostart" --components observer,controller --autostart
expect2 "applies to the controller" --components plant,observer --scenario "$SCEN" --compensation off
expect2 "--components is required" --scenario "$SCEN"
expect2 "the plant needs a scenario" --components plant,observer,controller --gains "$WORK/gains.yaml"
expect2 "'--runner-threads' = 65: at most 64 runner threads" --components plant,observer,controller --vehicles 1-3 \
  --runner-threads 65 --scenario "$SCEN" --gains "$WORK/gains.yaml"
expect_refused badlayout "pairs" supervisor --scenario "$SCEN" launch --layout pairs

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
