# Shared helpers of the multi-process DDS tests (sourced). Every test uses its own domain id and
# topic prefix, starts components in the background, and kills them on exit (also on failure).
set -euo pipefail
BUILD="$1"; SRC="$2"; DOMAIN="$3"
VEHICLE="${4:-}"  # optional vehicle/design config for the gains (default: the paper's design)
SCENARIO_ARG="${5:-}"  # optional scenario, for the tests that take one
CONTROLLER_ARG="${6:-}"  # optional user's controller file (aftc-design --controller-file) for the gains
LAYOUT_ARG="${7:-}"  # optional process layout (separate, ecu, single), for the tests that take one
BIN="$BUILD/components"
WORK="$BUILD/tests/dds_work/$(basename "$0" .sh)${VEHICLE:+_$(basename "$VEHICLE" .yaml)}${SCENARIO_ARG:+_$(basename "$SCENARIO_ARG" .yaml)}${CONTROLLER_ARG:+_$(basename "$CONTROLLER_ARG" .yaml)}${LAYOUT_ARG:+_$LAYOUT_ARG}"
PREFIX="t$(basename "$0" .sh | tr -c 'a-z0-9\n' '_')_$$"
rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
COMMON=(--domain "$DOMAIN" --topic-prefix "$PREFIX" --log-level info)  # info: a failure shows its story

cleanup() {
  local rc=$?
  for pid in "${PIDS[@]:-}"; do [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]:-}"; do
    [ -n "$pid" ] || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      # A process stuck after SIGTERM: its threads' stacks (where it hangs) before it is killed.
      echo "---- still running 5 s after SIGTERM: pid $pid, $(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | cut -c1-200)"
      if command -v gdb > /dev/null; then
        timeout 30 gdb -p "$pid" -batch -ex "thread apply all bt" 2>/dev/null | grep -E '^Thread|^#' | head -n 300 || true
      fi
    fi
    kill -KILL "$pid" 2>/dev/null || true
  done
  # Safety net: any process of this test that escaped the list: its topic prefix is unique, and
  # every process gets it as an argument (components as --topic-prefix, the probes positionally).
  pkill -KILL -f -- " $PREFIX( |$)" 2>/dev/null || true
  # A test's own teardown (e.g. its network namespaces), after its processes are gone.
  [ "$(type -t extra_cleanup)" != function ] || extra_cleanup || true
  if [ $rc -ne 0 ]; then
    echo "---- logs of $(basename "$0") (exit $rc)"; for f in "$WORK"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }; done
    # once more after the logs: an excerpt of a long output that keeps only its end still names it
    echo "---- $(basename "$0") failed: ${FAILED_WITH:-exit $rc}"
  fi
  exit $rc
}
trap cleanup EXIT INT TERM

# start NAME ARGS...: runs $BIN/NAME/aftc-NAME in the background, log in $WORK/NAME.log
# (prefixed by the command in RUN_PREFIX, if any: e.g. one that enters a network namespace and
# execs, so that $! stays the component's pid)
RUN_PREFIX=()
start() {
  local name="$1"; shift
  "${RUN_PREFIX[@]}" "$BIN/$name/aftc-$name" "${COMMON[@]}" "$@" > "$WORK/$name.log" 2>&1 &
  PIDS+=($!)
  eval "PID_${name}=$!"
}

FAILED_WITH=""
fail() { FAILED_WITH="$*"; echo "FAIL: $*" >&2; exit 1; }

# stop_cleanly NAME SIGNAL: sends SIGNAL (INT or TERM) to the component started as NAME, which must
# exit 0 within 10 s and log "stopped cleanly".
stop_cleanly() {
  local name="$1" sig="$2" pid rc=0
  eval "pid=\$PID_$1"
  kill -"$sig" "$pid"
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && fail "$name still running 10 s after SIG$sig"
  wait "$pid" || rc=$?
  [ "$rc" -eq 0 ] || fail "$name exited $rc on SIG$sig: $(tail -n 3 "$WORK/$name.log")"
  grep -q "stopped cleanly" "$WORK/$name.log" || fail "$name did not log a clean stop on SIG$sig"
}

# json FILE EXPR: evaluates a python expression on the parsed JSON (as j)
json() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print($2)" "$1"; }

supervisor() { "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" "$@"; }
# supervisor_bg LOG ARGS...: the supervisor binary itself in the background (a backgrounded shell
# function would be a subshell, and $! not the process to kill); sets SUP_PID.
supervisor_bg() {
  local log="$1"; shift
  "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" "$@" > "$log" 2>&1 &
  SUP_PID=$!; PIDS+=($SUP_PID)
}

"$BIN/design/aftc-design" ${VEHICLE:+--config "$VEHICLE"} ${CONTROLLER_ARG:+--controller-file "$CONTROLLER_ARG"} \
  --out "$WORK/gains.yaml" > /dev/null

# short_bump FILE SECONDS: the paper bump study shortened to SECONDS per case (all fault events
# of the study happen before 6 s), for the slower secured runs.
short_bump() {
  sed -e "s/^duration_s: 10\$/duration_s: $2/" -e "s|^vehicle: \.\./config/|vehicle: $SRC/deploy/config/|" \
    "$SRC/deploy/scenarios/paper-bump.yaml" > "$1"
  grep -q "^duration_s: $2\$" "$1" || fail "could not shorten the bump scenario"
}

# start_live_system: observer, controller and a plant running the paper bump road live
# (realtime, --autostart), and waits until the supervisor sees all three. Sets SCEN.
start_live_system() {
  SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
  start observer --scenario "$SCEN" --gains "$WORK/gains.yaml"
  start controller --scenario "$SCEN" --gains "$WORK/gains.yaml"
  start plant --scenario "$SCEN" --autostart
  await_status "$WORK/up.json" --json || fail "components not up within 30 s"
}

# launch_layout LAYOUT LOG ARGS... [-- LAUNCH_ARGS...]: `supervisor ARGS launch --layout LAYOUT
# --no-restart LAUNCH_ARGS` in the background (ARGS: e.g. --scenario and --gains; LAUNCH_ARGS: e.g. --autostart),
# then waits until status sees all three components and checks that they run in the layout's
# processes (the pids of the status: observer and controller share one in ecu, all three in
# single). Sets LAUNCH_PID and PID_OF_plant, PID_OF_observer, PID_OF_controller.
launch_layout() {
  local layout="$1" log="$2" args=(); shift 2
  while [ $# -gt 0 ] && [ "$1" != -- ]; do args+=("$1"); shift; done
  [ $# -eq 0 ] || shift
  supervisor_bg "$log" "${args[@]}" launch --layout "$layout" --no-restart "$@"; LAUNCH_PID=$SUP_PID
  await_status "$WORK/layout.json" --json || fail "components of layout $layout not up within 30 s"
  for c in plant observer controller; do eval "PID_OF_$c=$(json "$WORK/layout.json" "j['components']['$c']['pid']")"; done
  local distinct; distinct=$(printf '%s\n' "$PID_OF_plant" "$PID_OF_observer" "$PID_OF_controller" | sort -u | wc -l)
  case "$layout" in
    separate) [ "$distinct" -eq 3 ] || fail "layout separate: not three processes" ;;
    ecu) [ "$PID_OF_observer" = "$PID_OF_controller" ] && [ "$PID_OF_plant" != "$PID_OF_observer" ] \
           || fail "layout ecu: observer and controller not in one process apart from the plant" ;;
    single) [ "$distinct" -eq 1 ] || fail "layout single: not one process" ;;
  esac
  for pid in "$PID_OF_plant" "$PID_OF_observer"; do
    [ "$(ps -o ppid= -p "$pid" | tr -d ' ')" = "$LAUNCH_PID" ] || fail "pid $pid is not a child of the launch"
  done
}

# await_plant_safe_state FILE WHAT: after WHAT (e.g. "the controller was killed") the plant must
# report the safe state (state degraded, detail "zero force"); the last status is left in FILE.
# Bound: 5 periods (5 ms) in the plant; the health that says so is published at 10 Hz, and the
# status query itself takes a discovery round (slow on a loaded machine): allow 8 s to observe it.
await_plant_safe_state() {
  local out="$1" what="$2" deadline=$((SECONDS + 8)) state=""
  while [ $SECONDS -lt $deadline ]; do
    supervisor status --json > "$out" 2>/dev/null || true
    state=$(json "$out" "j['components']['plant']['state']")
    [ "$state" = degraded ] && break
  done
  [ "$state" = degraded ] || fail "plant did not enter the safe state after $what (state '$state')"
  json "$out" "j['components']['plant']['detail']" | grep -q "zero force" || fail "safe state not explained"
}

# until_t T: waits until the recording $CSV of the run whose supervisor is $RUN_PID has reached
# simulated time T [s] (the CSV grows every 100 ms).
until_t() {
  local deadline=$((SECONDS + 60)) t
  while [ $SECONDS -lt $deadline ]; do
    t=$(tail -n 2 "$CSV" 2>/dev/null | head -n 1 | cut -d, -f1) || true
    [[ "$t" =~ ^[0-9.]+$ ]] && awk -v a="$t" -v b="$1" 'BEGIN{exit !(a >= b)}' && return 0
    kill -0 "$RUN_PID" 2>/dev/null || fail "the run ended before t = $1 s"
    sleep 0.05
  done
  fail "the recording did not reach t = $1 s"
}

# await_state COMPONENT STATE FILE: bounded wait (10 s) until status shows COMPONENT in STATE
# (e.g. a live run under way: the controller joins it at its first sample); status left in FILE.
await_state() {
  local comp="$1" want="$2" out="$3" state=""
  for _ in $(seq 20); do
    supervisor status --json > "$out" 2>/dev/null || true
    state=$(json "$out" "j['components']['$comp']['state']")
    [ "$state" = "$want" ] && return 0
    sleep 0.5
  done
  fail "$comp not $want within 10 s (state '$state')"
}

# await_status FILE [STATUS ARGS...]: `status` into FILE until it sees all three components,
# bounded 30 s (one status call waits at most 3 s; a loaded machine may take longer to start
# three processes). Returns status's last exit code.
await_status() {
  local out="$1" rc=0; shift
  for _ in $(seq 10); do
    rc=0; supervisor --wait 3 status "$@" > "$out" || rc=$?
    [ "$rc" -eq 0 ] && return 0
  done
  return "$rc"
}

# dashboard_bg NAME ARGS...: a dashboard in the background; sets URL_<NAME> from its first line.
dashboard_bg() {
  local name="$1" url=""; shift
  "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" dashboard --listen 127.0.0.1:0 "$@" > "$WORK/$name.log" 2>&1 &
  PIDS+=($!); eval "PID_${name}=$!"
  for _ in $(seq 100); do
    url="$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/$name.log" | head -n 1 || true)"
    [ -n "$url" ] && break; sleep 0.1
  done
  [ -n "$url" ] || fail "dashboard $name printed no address: $(tail -n 5 "$WORK/$name.log")"
  eval "URL_${name}=$url"
}
