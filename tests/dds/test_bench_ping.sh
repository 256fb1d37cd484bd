#!/usr/bin/env bash
# aftc-bench-ping (the floor of bench/RESULTS.md) measures: a ping against a pong process and
# within one process, paced and flat out, each prints its figures and loses no echo; a ping with
# no pong says so and exits non-zero; the pong stops on SIGTERM.
source "$(dirname "$0")/lib.sh"
PING="$BUILD/bench/aftc-bench-ping"
"$PING" pong "${COMMON[@]}" > "$WORK/pong.log" 2>&1 &
PIDS+=($!); pong=$!
check_line() {  # output
  echo "$1"
  [[ "$1" =~ ^floor\ .*:\ 500\ round\ trips,\ p50\ [0-9]+\ us,\ p99\ [0-9]+\ us,\ p99\.9\ [0-9]+\ us,\ max\ [0-9]+\ us,\ lost\ 0$ ]] \
    || fail "unexpected output: $1"
}
check_line "$("$PING" ping "${COMMON[@]}" --count 500)"
check_line "$("$PING" ping "${COMMON[@]}" --count 500 --pace 1000)"
check_line "$("$PING" inprocess --domain "$DOMAIN" --topic-prefix "${PREFIX}_in" --count 500)"
json="$("$PING" inprocess --domain "$DOMAIN" --topic-prefix "${PREFIX}_in2" --count 500 --pace 2000 --json)"
python3 -c 'import json,sys; j=json.loads(sys.argv[1]); assert j["round_trips"]==500 and j["lost"]==0 and 0 < j["p50_us"] <= j["p99_us"] <= j["max_us"], j' "$json" \
  || fail "unexpected --json output: $json"
# nobody echoes on this prefix: refused after its wait, non-zero
if timeout 60 "$PING" ping --domain "$DOMAIN" --topic-prefix "${PREFIX}_none" --count 10 --wait 3 > "$WORK/none.log" 2>&1; then
  fail "a ping without a pong succeeded"
fi
grep -q "no echo matched" "$WORK/none.log" || fail "a ping without a pong does not say so: $(tail -n 2 "$WORK/none.log")"
kill -TERM "$pong"; wait "$pong"; echo "pong stopped: $?"
echo "PASS"
