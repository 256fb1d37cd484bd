#!/usr/bin/env bash
# A second controller for the same vehicle (misconfiguration) is detected and refused: the plant
# keeps following the first one, says so in its health, and never mixes the two command streams.
source "$(dirname "$0")/lib.sh"
start_live_system
"$BIN/controller/aftc-controller" "${COMMON[@]}" --scenario "$SCEN" --gains "$WORK/gains.yaml" --controller passive \
  > "$WORK/controller2.log" 2>&1 &
SECOND=$!; PIDS+=($SECOND)
deadline=$((SECONDS + 15)); detail=""
while [ $SECONDS -lt $deadline ]; do
  supervisor status --json > "$WORK/s.json" 2>/dev/null || true
  detail=$(json "$WORK/s.json" "j['components']['plant']['detail']")
  case "$detail" in *"second controller refused"*) break;; esac
  sleep 0.2
done
case "$detail" in *"second controller refused"*) ;; *) fail "second controller not detected (plant: '$detail')";; esac
[ "$(json "$WORK/s.json" "j['components']['plant']['rejected_inputs'] > 0")" = True ] || fail "refused commands not counted"
[ "$(json "$WORK/s.json" "j['components']['plant']['state']")" = running ] || fail "plant left its controller"
kill -TERM "$SECOND"; wait "$SECOND" 2>/dev/null || true
echo "second controller refused; plant state running"
