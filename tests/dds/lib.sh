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

# short_scenario NAME FILE SECONDS [SED_EXPR...]: the shipped scenario deploy/scenarios/NAME.yaml
# shortened to SECONDS per case (its vehicle path made absolute, and each SED_EXPR applied, e.g.
# 's/^seed: 1$/seed: 7/') into FILE; fails unless the duration was changed.
short_scenario() {
  local name="$1" out="$2" secs="$3" exprs=(); shift 3
  for e in "$@"; do exprs+=(-e "$e"); done
  sed -e "s/^duration_s: [0-9.]*\$/duration_s: $secs/" -e "s|^vehicle: \.\./config/|vehicle: $SRC/deploy/config/|" \
    "${exprs[@]}" "$SRC/deploy/scenarios/$name.yaml" > "$out"
  grep -q "^duration_s: $secs\$" "$out" || fail "could not shorten the scenario $name to $secs s"
}
# short_bump FILE SECONDS: the paper bump study shortened to SECONDS per case (all fault events
# of the study happen before 6 s), for the slower secured runs.
short_bump() { short_scenario paper-bump "$1" "$2"; }

# around_fault_events FILE AFTER_S: the scenario FILE ends AFTER_S seconds after its last fault
# event (or stays as it is, when that is later than its end).
around_fault_events() {
  /usr/bin/python3 - "$1" "$2" <<'PY' || fail "could not shorten $1 to its fault events"
import re, sys, yaml
path, after = sys.argv[1], float(sys.argv[2])
text = open(path).read()
s = yaml.safe_load(text)
events = (s.get("fault") or {}).get("events") or []
assert events, "it has no fault events"
end = min(float(s["duration_s"]), max(float(e["t"]) for e in events) + after)
text, n = re.subn(r"(?m)^duration_s: [0-9.]+$", f"duration_s: {end:g}", text)
assert n == 1, "no top-level duration_s"
open(path, "w").write(text)
print(f"{path}: {s['duration_s']} s -> {end:g} s")
PY
}

# same_csv_but_stamps A B: the recordings A and B are equal in every column but the last one
# (stamp_ns: the wall time of a DDS run's samples, 0 in aftc-sim), which must be stamp_ns in A.
same_csv_but_stamps() {
  [ "$(head -n 1 "$1" | rev | cut -d, -f1 | rev)" = stamp_ns ] || fail "$1: stamp_ns is not the last column"
  cmp -s <(sed 's/,[^,]*$//' "$1") <(sed 's/,[^,]*$//' "$2")
}

# expect_refused [--exit N] NAME PATTERN CMD...: CMD exits N (default 2: bad input) and its output
# (stdout and stderr, left in $WORK/NAME.log) matches PATTERN (grep -E): a refusal that says why.
expect_refused() {
  local want=2 rc=0
  [ "$1" != --exit ] || { want="$2"; shift 2; }
  local name="$1" pattern="$2"; shift 2
  "$@" > "$WORK/$name.log" 2>&1 || rc=$?
  [ "$rc" -eq "$want" ] || fail "$name: exit $rc, expected $want: $(tail -n 3 "$WORK/$name.log")"
  grep -Eq -- "$pattern" "$WORK/$name.log" || fail "$name: no '$pattern' in: $(tail -n 3 "$WORK/$name.log")"
  echo "refused as expected ($name): $(grep -Em1 -- "$pattern" "$WORK/$name.log")"
}

# stop_loop: SIGTERM to the observer, controller and plant started here, and waits for them
# (returns non-zero if one did not exit 0).
stop_loop() {
  kill -TERM "$PID_observer" "$PID_controller" "$PID_plant" 2>/dev/null || true
  wait "$PID_observer" "$PID_controller" "$PID_plant"
}

# with_secured_retry WHAT LOG FN ARGS...: a secured run. FN ARGS starts the components and runs
# (ATTEMPT is 1, then 2: e.g. for longer waits) and returns the run's exit code. Fast DDS 2.9.1:
# under heavy CPU load a secure match sometimes never completes (seen with load average ~11 on 2
# cores: a component never heard, or one data path dead), so a failed run is run once more from
# fresh processes (stop_loop), and says so in a RETRY line. Every secured run is recorded in
# $BUILD/tests/secured_runs.log (one line: date, script, WHAT, retries); the test fails when more
# than 1 of the last 10 recorded runs of this script needed a retry (a retry must stay rare), or
# when the second attempt fails too. Returns FN's last exit code.
with_secured_retry() {
  local what="$1" log="$2" rc=0 ledger="$BUILD/tests/secured_runs.log" me; shift 2
  me="$(basename "$0" .sh)"
  ATTEMPT=1; "$@" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "RETRY: $what failed (exit $rc, load $(cut -d' ' -f1 /proc/loadavg)): $(grep -m1 'aftc-supervisor:' "$log" || true)"
    stop_loop || true
    ATTEMPT=2; rc=0; "$@" || rc=$?
  fi
  echo "$(date -u +%FT%TZ) $me $what retries=$((ATTEMPT - 1))" >> "$ledger"
  local runs retried window
  runs=$(grep -c " $me " "$ledger" || true); window=$((runs < 10 ? runs : 10))
  retried=$(grep " $me " "$ledger" | tail -n 10 | grep -c 'retries=1' || true)
  echo "secured runs of $me: $runs recorded in $ledger, $retried of the last $window needed a retry"
  [ "$rc" -eq 0 ] || return "$rc"
  [ "$retried" -le 1 ] || fail "$what: $retried of the last $window secured runs needed a retry (at most 1 in 10 is rare)"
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

# start_random_road_run FILE NAME: a recorded real-time run, 8 s at 1 kHz of the C-class random
# road at 20 km/h (road input from t = 0), one case II_live (Controller II, no fault), written into
# FILE; starts observer, controller and plant with it and the supervisor recording it into
# $WORK/run in the background (RUN_PID, log $WORK/supervisor.log).
start_random_road_run() {
  cat > "$1" <<YAML
name: $2
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 8
rate_hz: 1000
road: {type: random, speed_kmh: 20, iso_class: C}
cases:
  - {name: II_live, controller: II, fault: false}
YAML
  for c in observer controller plant; do start "$c" --scenario "$1" --gains "$WORK/gains.yaml"; done
  supervisor_bg "$WORK/supervisor.log" --gains "$WORK/gains.yaml" --wait 30 run "$1" --timing realtime --out "$WORK/run"
  RUN_PID=$SUP_PID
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
  wait_status "comp('plant')['state'] == 'degraded'" 8 "$1" \
    || fail "plant did not enter the safe state after $2 (state '$(status_get "$1" "comp('plant')['state']")')"
  status_get "$1" "comp('plant')['detail']" | grep -q "zero force" || fail "safe state not explained"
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
  wait_status "comp('$1')['state'] == '$2'" 10 "$3" || fail "$1 not $2 within 10 s (state '$(status_get "$3" "comp('$1')['state']")')"
}

# wait_status EXPR TIMEOUT [FILE]: polls `status --json` (status_query: a script may redefine it,
# e.g. to add --security DIR or to query from another host) into FILE (default
# $WORK/status.json) until the python expression EXPR holds on it (j: the status; comp(NAME):
# j['components'][NAME]), for at most TIMEOUT s. A status that missed a component (each query
# waits at most 2 s) counts as "not yet", never as an error. Returns 1 on timeout, with the last
# status in FILE. The one poll loop of the scripts: use it for every wait on the health.
status_query() { supervisor --wait 2 status --json; }
wait_status() {
  local expr="$1" deadline=$((SECONDS + $2)) out="${3:-$WORK/status.json}"
  while :; do
    status_query > "$out" 2>/dev/null || true
    [ "$(status_get "$out" "bool($expr)")" = True ] && return 0
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.1
  done
}
# status_get FILE EXPR: EXPR (as in wait_status) on the status in FILE; "<missing>" when the file
# or a component or field in EXPR is missing.
status_get() {
  /usr/bin/python3 -c '
import json, sys
try:
    j = json.load(open(sys.argv[1]))
    comp = lambda name: j["components"][name]
    print(eval(sys.argv[2]))
except (OSError, ValueError, KeyError, IndexError, TypeError):
    print("<missing>")' "$1" "$2"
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

# vehicle_equals_sim V [ONE_PROCESS]: vehicle V of a fleet test ($WORK/vV.yaml run into $WORK/ddsV)
# equals its own aftc-sim run bit for bit (report and all 6 CSVs), and none of its components took
# another vehicle's input (nothing rejected); ONE_PROCESS=1: all three report the same pid.
vehicle_equals_sim() {
  local v="$1" one="${2:-0}" n=0 f c
  "$BIN/sim/aftc-sim" --scenario "$WORK/v$v.yaml" --gains "$WORK/gains.yaml" --out "$WORK/sim$v" > /dev/null
  /usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim$v/report.json" "$WORK/dds$v/report.json" 0 \
    || fail "vehicle $v: the report differs from its aftc-sim run"
  for f in "$WORK/sim$v"/*.csv; do
    c="$(basename "$f")"; n=$((n + 1))
    same_csv_but_stamps "$WORK/dds$v/$c" "$f" || fail "vehicle $v: $c differs from aftc-sim's"
  done
  [ "$n" -eq 6 ] || fail "vehicle $v: $n cases instead of 6"
  supervisor --vehicle-id "$v" --wait 5 status --json > "$WORK/status$v.json" || fail "vehicle $v: status failed"
  /usr/bin/python3 - "$WORK/status$v.json" "$v" "$one" <<'PY' || fail "vehicle $v: a component saw foreign input (or not one process)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["vehicle_id"] == int(sys.argv[2]), j["vehicle_id"]
if sys.argv[3] == "1":
    pids = {j["components"][n]["pid"] for n in ("plant", "observer", "controller")}
    assert len(pids) == 1, pids
for name in ("plant", "observer", "controller"):
    c = j["components"][name]
    assert c["rejected_inputs"] == 0, (name, c["rejected_inputs"], c["detail"])
PY
}

# record_vehicles V...: one supervisor per vehicle V records $WORK/vV.yaml into $WORK/ddsV, all at
# once; fails naming the vehicle whose run failed.
record_vehicles() {
  local v sups=()
  for v in "$@"; do
    "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --vehicle-id "$v" --gains "$WORK/gains.yaml" --wait 30 \
      run "$WORK/v$v.yaml" --out "$WORK/dds$v" > "$WORK/supervisor$v.log" 2>&1 &
    sups+=($!); PIDS+=($!)
  done
  local i=0
  for v in "$@"; do
    wait "${sups[$i]}" || { cat "$WORK/supervisor$v.log"; fail "vehicle $v: supervisor run failed"; }
    i=$((i + 1))
  done
}

