# The DDS floor under the loop, for bench/run_benchmarks.sh (sourced, not run): the round trip of
# a sample-sized message with aftc's QoS profiles and transport (bench/bench_ping.cpp), between two
# processes and within one, paced at the loop rate and flat out, measured in the same run as the
# loop's figures so that those can be given as a multiple of it.
#
#   floor_measure BIN_DIR DOMAIN WORK RATE_HZ   runs the four pings, sets FLOOR_<KIND>_<STAT>
#                                               (KIND: TWO_FLAT TWO_PACED ONE_FLAT ONE_PACED,
#                                               STAT: P50 P99 P999 MAX, microseconds)
#   floor_table                                 the markdown table of the four
#   floor_ratio VALUE_US KIND [STAT]            "2.3x" : VALUE_US over FLOOR_<KIND>_<STAT> (P50)

floor_ping() {  # kind bin domain work rate mode [pace]
  local kind="$1" bin="$2" domain="$3" work="$4" rate="$5" mode="$6" pace="${7:-0}"
  local prefix="floor_${kind}_$$" json
  local pong_pid=""
  if [ "$mode" = ping ]; then
    "$bin/aftc-bench-ping" pong --domain "$domain" --rate "$rate" --topic-prefix "$prefix" --log-level warn \
      > "$work/pong_$kind.log" 2>&1 &
    pong_pid=$!
  fi
  json="$("$bin/aftc-bench-ping" "$mode" --domain "$domain" --rate "$rate" --topic-prefix "$prefix" \
    --count 10000 --pace "$pace" --json --log-level warn 2> "$work/ping_$kind.log")" || json=""
  if [ -n "$pong_pid" ]; then kill -TERM "$pong_pid" 2>/dev/null || true; wait "$pong_pid" 2>/dev/null || true; fi
  [ -n "$json" ] || { echo "floor: aftc-bench-ping $mode failed (see $work/ping_$kind.log)" >&2; json='{}'; }
  eval "$(/usr/bin/python3 -c '
import json, sys
j = json.loads(sys.argv[1]); k = sys.argv[2]
for key, name in (("p50_us", "P50"), ("p99_us", "P99"), ("p999_us", "P999"), ("max_us", "MAX")):
    print(f"FLOOR_{k}_{name}={j.get(key, 0):.1f}")
print("FLOOR_%s_LOST=%d" % (k, j.get("lost", 0)))
' "$json" "$kind")"
}

floor_measure() {  # bin_dir domain work rate_hz
  local bin="$1" domain="$2" work="$3" rate="$4"
  floor_ping TWO_FLAT "$bin" "$domain" "$work" "$rate" ping 0
  floor_ping TWO_PACED "$bin" "$domain" "$work" "$rate" ping "$rate"
  floor_ping ONE_FLAT "$bin" "$domain" "$work" "$rate" inprocess 0
  floor_ping ONE_PACED "$bin" "$domain" "$work" "$rate" inprocess "$rate"
}

floor_table() {
  echo "| round trip (10 000 after 200 of warm-up) | p50 | p99 | p99.9 | max | lost |"
  echo "|---|---|---|---|---|---|"
  local kind label
  for kind in TWO_FLAT TWO_PACED ONE_FLAT ONE_PACED; do
    case "$kind" in
      TWO_FLAT) label="two processes, flat out" ;;
      TWO_PACED) label="two processes, paced at the loop rate" ;;
      ONE_FLAT) label="one process (one participant), flat out" ;;
      ONE_PACED) label="one process (one participant), paced at the loop rate" ;;
    esac
    local p50="FLOOR_${kind}_P50" p99="FLOOR_${kind}_P99" p999="FLOOR_${kind}_P999" max="FLOOR_${kind}_MAX" lost="FLOOR_${kind}_LOST"
    printf '| %s | %.0f us | %.0f us | %.0f us | %.0f us | %s |\n' "$label" "${!p50}" "${!p99}" "${!p999}" "${!max}" "${!lost}"
  done
}

floor_ratio() {  # value_us kind [stat]
  local var="FLOOR_${2}_${3:-P50}"
  /usr/bin/python3 -c 'import sys; v, f = float(sys.argv[1]), float(sys.argv[2]); print(f"{v / f:.1f}x" if f > 0 else "n/a")' \
    "$1" "${!var:-0}"
}
