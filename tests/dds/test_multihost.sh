#!/usr/bin/env bash
# Three "hosts" (network namespaces joined by a bridge, 10.200.6.x): the plant on host 1, the
# observer and controller on host 2, the supervisor on host 3. The paper bump study runs in
# lockstep across them (shortened to 6 s per case: every fault event in it) with each several-host
# profile of deploy/qos/make_profile.py:
#   - discovery-server: fast-discovery-server on host 3, every process its client;
#   - multicast: SIMPLE discovery over multicast across the bridge;
#   - unicast-peers, secured (DDS Security; the Discovery Server cannot be secured in 2.9.1).
# Each report must equal aftc-sim's bit for bit (= the single-host run's, dds.lockstep_equals_sim),
# and `aftc-supervisor status` must show each component on its own host with its process id.
# The secured run is run once more from fresh processes if it fails (Fast DDS 2.9.1 secure
# matching under heavy load), with a RETRY line; the test fails when more than 1 of this script's
# last 10 runs recorded in BUILD/tests/secured_runs.log needed a retry (with_secured_retry, lib.sh).
# Needs root; exits 77 (skipped) otherwise. Namespaces and processes go away on any exit.
source "$(dirname "$0")/netns.sh"
netns_require  # before lib.sh: a skip leaves nothing behind
source "$(dirname "$0")/lib.sh"
netns_setup 3
short_bump "$WORK/bump6.yaml" 6
for s in "$WORK/bump6.yaml"; do
  "$BIN/sim/aftc-sim" --scenario "$s" --gains "$WORK/gains.yaml" --out "$WORK/sim-$(basename "$s" .yaml)" > /dev/null
done
MK_PROFILE="$SRC/deploy/qos/make_profile.py"
"$SRC/deploy/security/make_security.sh" --topic-prefix "${PREFIX}_*" --domains "$DOMAIN-$((DOMAIN + 2))" "$WORK/sec" > /dev/null

# status from the supervisor's host (wait_status in lib.sh)
status_query() { run_on 3 "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --wait 2 status --json; }

# deploy_run NAME SCENARIO: the components on their hosts and a lockstep run of SCENARIO from
# host 3 (COMMON set by deployment); returns the run's exit code.
deploy_run() {
  local name="$1" scen="$2"
  on_host 2; start observer --scenario "$scen" --gains "$WORK/gains.yaml"
  on_host 2; start controller --scenario "$scen" --gains "$WORK/gains.yaml"
  on_host 1; start plant --scenario "$scen"
  # in the background and waited for: a signal to this script then tears down at once ($! is
  # the supervisor itself: the prefix execs)
  on_host 3; "${RUN_PREFIX[@]}" "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --gains "$WORK/gains.yaml" --wait 60 \
    run "$scen" --out "$WORK/$name" > "$WORK/supervisor-$name.log" 2>&1 &
  PIDS+=($!); RUN_PREFIX=()
  wait $!
}

# deployment NAME SCENARIO DOMAIN_OFFSET SECURITY(yes|no) PROFILE-ARGS...
deployment() {
  local name="$1" SCEN="$2" offset="$3" secured="$4"; shift 4
  local qos="$WORK/$name.xml" extra=()
  "$MK_PROFILE" "$@" -o "$qos"
  [ "$secured" = yes ] && extra=(--security "$WORK/sec")
  COMMON=(--domain "$((DOMAIN + offset))" --topic-prefix "${PREFIX}_$name" --log-level info --qos "$qos" "${extra[@]}")
  local t0=$SECONDS rc=0
  if [ "$secured" = yes ]; then
    with_secured_retry "$name" "$WORK/supervisor-$name.log" deploy_run "$name" "$SCEN" || rc=$?
  else
    deploy_run "$name" "$SCEN" || rc=$?
  fi
  [ "$rc" -eq 0 ] || { tail -n 30 "$WORK/supervisor-$name.log"; fail "$name: the run across hosts failed"; }
  /usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim-$(basename "$SCEN" .yaml)/report.json" "$WORK/$name/report.json" 0 \
    || fail "$name: the report across hosts differs from the single-host one"
  wait_status "all(comp(n)['host'] for n in ('plant', 'observer', 'controller'))" 30 "$WORK/status-$name.json" \
    || fail "$name: status from host 3 did not see all three components: $(cat "$WORK/status-$name.json")"
  local c host pid
  for c in plant:1 observer:2 controller:2; do
    host="$(json "$WORK/status-$name.json" "j['components']['${c%%:*}']['host']")"
    pid="$(json "$WORK/status-$name.json" "j['components']['${c%%:*}']['pid']")"
    [ "$host" = "aftc-h${c##*:}" ] || fail "$name: status shows the ${c%%:*} on '$host', not aftc-h${c##*:}"
    eval "[ \"\$pid\" = \"\$PID_${c%%:*}\" ]" || fail "$name: status shows the ${c%%:*} with pid $pid"
  done
  echo "$name: lockstep across 3 hosts equals the single-host report ($((SECONDS - t0)) s); status: plant on aftc-h1, observer and controller on aftc-h2"
  stop_loop || fail "$name: a component did not stop cleanly"
}

# 1. Discovery Server on host 3 (its pid is the real server: NOTES.md).
ip netns exec "$NS_PREFIX-h3" fast-discovery-server -i 0 -l "$(host_addr 3)" -p 11811 > "$WORK/server.log" 2>&1 &
PIDS+=($!); SERVER=$!
BUMP="$WORK/bump6.yaml"  # the study at 6 s per case: every fault event in it
deployment discovery_server "$BUMP" 0 no discovery-server --server "$(host_addr 3):11811"
kill -INT "$SERVER"
# 2. Multicast discovery across the bridge.
deployment multicast "$BUMP" 1 no multicast
# 3. Unicast initial peers, secured.
deployment unicast_secured "$WORK/bump6.yaml" 2 yes unicast-peers --peers "$(host_addr 1),$(host_addr 2),$(host_addr 3)"
echo "lockstep across network namespaces equals the single-host run (discovery server, multicast, unicast peers + security)"
