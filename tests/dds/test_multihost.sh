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

# deployment NAME SCENARIO DOMAIN_OFFSET SECURITY(yes|no) PROFILE-ARGS...
deployment() {
  local name="$1" SCEN="$2" offset="$3" secured="$4"; shift 4
  local qos="$WORK/$name.xml" extra=()
  "$MK_PROFILE" "$@" -o "$qos"
  [ "$secured" = yes ] && extra=(--security "$WORK/sec")
  COMMON=(--domain "$((DOMAIN + offset))" --topic-prefix "${PREFIX}_$name" --log-level info --qos "$qos" "${extra[@]}")
  on_host 2; start observer --scenario "$SCEN" --gains "$WORK/gains.yaml"
  on_host 2; start controller --scenario "$SCEN" --gains "$WORK/gains.yaml"
  on_host 1; start plant --scenario "$SCEN"
  local t0=$SECONDS
  # in the background and waited for: a signal to this script then tears down at once ($! is
  # the supervisor itself: the prefix execs)
  on_host 3; "${RUN_PREFIX[@]}" "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --gains "$WORK/gains.yaml" --wait 60 \
    run "$SCEN" --out "$WORK/$name" > "$WORK/supervisor-$name.log" 2>&1 &
  PIDS+=($!); RUN_PREFIX=()
  local rc=0; wait $! || rc=$?
  if [ "$rc" -ne 0 ] && [ "$secured" = yes ] && [ "${RETRIED:-no}" = no ]; then
    # Fast DDS 2.9.1 secure matching can fail under heavy load (test_security.sh): once more.
    echo "RETRY: $name failed (exit $rc, load $(cut -d' ' -f1 /proc/loadavg)): $(grep -m1 'aftc-supervisor:' "$WORK/supervisor-$name.log")"
    kill -TERM "$PID_observer" "$PID_controller" "$PID_plant"; wait "$PID_observer" "$PID_controller" "$PID_plant" || true
    RETRIED=yes; deployment "$name" "$SCEN" "$offset" "$secured" "$@"; return
  fi
  [ "$rc" -eq 0 ] || { tail -n 30 "$WORK/supervisor-$name.log"; fail "$name: the run across hosts failed"; }
  /usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim-$(basename "$SCEN" .yaml)/report.json" "$WORK/$name/report.json" 0 \
    || fail "$name: the report across hosts differs from the single-host one"
  run_on 3 "$BIN/supervisor/aftc-supervisor" "${COMMON[@]}" --wait 10 status --json \
    > "$WORK/status-$name.json" 2> /dev/null || true
  local c host pid
  for c in plant:1 observer:2 controller:2; do
    host="$(json "$WORK/status-$name.json" "j['components']['${c%%:*}']['host']")"
    pid="$(json "$WORK/status-$name.json" "j['components']['${c%%:*}']['pid']")"
    [ "$host" = "aftc-h${c##*:}" ] || fail "$name: status shows the ${c%%:*} on '$host', not aftc-h${c##*:}"
    eval "[ \"\$pid\" = \"\$PID_${c%%:*}\" ]" || fail "$name: status shows the ${c%%:*} with pid $pid"
  done
  echo "$name: lockstep across 3 hosts equals the single-host report ($((SECONDS - t0)) s); status: plant on aftc-h1, observer and controller on aftc-h2"
  kill -TERM "$PID_observer" "$PID_controller" "$PID_plant"
  wait "$PID_observer" "$PID_controller" "$PID_plant" || fail "$name: a component did not stop cleanly"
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
