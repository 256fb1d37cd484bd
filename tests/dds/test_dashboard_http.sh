#!/usr/bin/env bash
# aftc-supervisor dashboard over HTTP: bad options exit 2 naming the option; on a live system
# (token required) the page and Debian's chart library, the event stream of decimated buckets and
# health to two clients at once, the controls' refusals (401, 400 with the reason, 413) and an
# inject acknowledged by the plant and seen in its truth; read-only mode (403); the replay of a
# run directory (report, cases, zoom, 404); a clean stop on SIGINT and SIGTERM.
source "$(dirname "$0")/lib.sh"
PY="$SRC/tests/dds/dashboard_http.py"
expect_refused open "--token-file" supervisor dashboard --listen 0.0.0.0:0
expect_refused port "--listen" supervisor dashboard --listen 127.0.0.1:99999
echo short > "$WORK/short.token"
expect_refused short_token "short.token" supervisor dashboard --token-file "$WORK/short.token"
expect_refused no_run "--run.*not a directory" supervisor dashboard --run "$WORK/none"
mkdir -p "$WORK/badrun"; echo '{"cases": []}' > "$WORK/badrun/report.json"
expect_refused bad_run "cases" supervisor dashboard --run "$WORK/badrun" --listen 127.0.0.1:0

start_live_system
head -c 24 /dev/urandom | base64 | tr -d '/+=' > "$WORK/token"
dashboard_bg dash --token-file "$WORK/token"
/usr/bin/python3 "$PY" live "$URL_dash" "$(cat "$WORK/token")" 4096 || fail "live checks"
wait_status "comp('plant')['last_fault_command']['id'] == 'http-clear'" 10 "$WORK/after.json" \
  || fail "status does not show the dashboard's last fault command"
dashboard_bg ro --read-only
/usr/bin/python3 "$PY" read-only "$URL_ro" || fail "read-only checks"
stop_cleanly dash INT
stop_cleanly ro TERM

# Replay of a recorded run (aftc-sim, the bump study shortened to 6 s per case).
short_bump "$WORK/bump6.yaml" 6
"$BIN/sim/aftc-sim" --scenario "$WORK/bump6.yaml" --gains "$WORK/gains.yaml" --out "$WORK/run" > "$WORK/sim.log"
dashboard_bg replay --run "$WORK/run"
/usr/bin/python3 "$PY" replay "$URL_replay" II_fault || fail "replay checks"
stop_cleanly replay INT
echo "dashboard HTTP checks passed"
