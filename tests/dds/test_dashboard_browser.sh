#!/usr/bin/env bash
# The dashboard in headless chromium (selenium) on a live system: page, advancing plots, an
# inject from the page in the plant's truth and in status, a bad value's error, a killed
# controller's row dead, a screenshot (copied to $AFTC_DASHBOARD_SCREENSHOT when set, e.g.
# docs/dashboard.png); the replay of a run (report, case, zoom). Exit 77 (skipped) only when chromium, chromium-driver or selenium is absent.
source "$(dirname "$0")/lib.sh"
command -v chromium > /dev/null && [ -x /usr/bin/chromedriver ] && /usr/bin/python3 -c "import selenium" 2> /dev/null \
  || { echo "SKIP: chromium, chromium-driver or python3-selenium is not installed"; exit 77; }
start_live_system
dashboard_bg dashboard
status_cmd="$BIN/supervisor/aftc-supervisor --domain $DOMAIN --topic-prefix $PREFIX --log-level warn --wait 3 status --json"
# chromium keeps its profile in HOME: a throwaway one per run
# browser FILE ARGS...: the browser checks, their output also in $WORK/FILE.log; fails with their first FAIL line
browser() {
  local log="$WORK/$1.log"; shift
  HOME="$WORK/home" /usr/bin/python3 "$SRC/tests/dds/dashboard_browser.py" "$@" > "$log" 2>&1 && { cat "$log"; return 0; }
  local first; first="$(grep -m 1 '^FAIL: ' "$log" || true)"
  cat "$log"
  [ -n "$first" ] || fail "browser checks exited without a FAIL line"
  fail "${first#FAIL: }"
}
browser browser "$URL_dashboard" "$status_cmd" "$PID_controller" "$WORK/dashboard.png"
[ -z "${AFTC_DASHBOARD_SCREENSHOT:-}" ] || cp "$WORK/dashboard.png" "$AFTC_DASHBOARD_SCREENSHOT"
stop_cleanly dashboard INT
# The replay of an aftc-sim run (the bump study shortened to 6 s per case).
short_bump "$WORK/bump6.yaml" 6
"$BIN/sim/aftc-sim" --scenario "$WORK/bump6.yaml" --gains "$WORK/gains.yaml" --out "$WORK/run" > "$WORK/sim.log"
dashboard_bg replay --run "$WORK/run"
browser browser_replay --replay "$URL_replay" II_fault
stop_cleanly replay TERM
echo "dashboard browser checks passed"
