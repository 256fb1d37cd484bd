#!/usr/bin/env bash
# aftc-supervisor dashboard over HTTP: bad options exit 2 naming the option; on a live system
# (token required) the page and Debian's chart library, the event stream of decimated buckets and
# health to two clients at once, the controls' refusals (401, 400 with the reason, 413) and an
# inject acknowledged by the plant and seen in its truth; read-only mode (403); the replay of a
# run directory (report, cases, zoom, 404); a clean stop on SIGINT and SIGTERM.
source "$(dirname "$0")/lib.sh"
PY="$SRC/tests/dds/dashboard_http.py"
set +e
supervisor dashboard --listen 0.0.0.0:0 > "$WORK/open.txt" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "a non-loopback address without a token should exit 2 (got $rc)"
grep -q -- "--token-file" "$WORK/open.txt" || fail "the refusal does not name --token-file: $(cat "$WORK/open.txt")"
supervisor dashboard --listen 127.0.0.1:99999 > "$WORK/port.txt" 2>&1; [ $? -eq 2 ] || fail "port 99999 should exit 2"
grep -q -- "--listen" "$WORK/port.txt" || fail "the refusal does not name --listen"
echo short > "$WORK/short.token"
supervisor dashboard --token-file "$WORK/short.token" > "$WORK/short.txt" 2>&1; [ $? -eq 2 ] || fail "a short token should exit 2"
grep -q "short.token" "$WORK/short.txt" || fail "the refusal does not name the token file: $(cat "$WORK/short.txt")"
supervisor dashboard --run "$WORK/none" > "$WORK/norun.txt" 2>&1; [ $? -eq 2 ] || fail "a missing run directory should exit 2"
mkdir -p "$WORK/badrun"; echo '{"cases": []}' > "$WORK/badrun/report.json"
supervisor dashboard --run "$WORK/badrun" --listen 127.0.0.1:0 > "$WORK/badrun.txt" 2>&1; [ $? -eq 2 ] || fail "an empty report should exit 2"
grep -q "cases" "$WORK/badrun.txt" || fail "the refusal does not name the field: $(cat "$WORK/badrun.txt")"
set -e

start_live_system
head -c 24 /dev/urandom | base64 | tr -d '/+=' > "$WORK/token"
dashboard_bg dash --token-file "$WORK/token"
/usr/bin/python3 "$PY" live "$URL_dash" "$(cat "$WORK/token")" 4096 || fail "live checks"
supervisor status --json > "$WORK/after.json"
[ "$(json "$WORK/after.json" "j['components']['plant']['last_fault_command']['id']")" = "http-clear" ] \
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
