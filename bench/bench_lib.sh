# Shared by the benchmark scripts (sourced): the random-road scenario they run, starting a
# vehicle's components in a layout, and measuring their CPU time.
#   separate  plant, observer and controller as three processes (aftc-plant, aftc-observer, aftc-controller)
#   ecu       the plant alone, observer and controller composed in one process (aftc-node)
#   single    all three composed in one process (aftc-node)
# Needs: bin (the build's components dir), domain, work; fills pids (and vehicle_pids[v]).

# random_road_scenario FILE NAME RATE DURATION_S [CASES]: the paper's C-class random road at
# 20 km/h, one Controller II case without fault unless CASES (a YAML flow list) says otherwise
random_road_scenario() {
  local cases='[{name: II_rt, controller: II, fault: false}]'
  [ $# -lt 5 ] || cases="$5"
  cat > "$1" <<YAML
name: $2
vehicle: $here/deploy/config/vehicle.yaml
duration_s: $4
rate_hz: $3
record_rate_hz: $3
road: {type: random, speed_kmh: 20, iso_class: C}
cases: $cases
YAML
}

# start_vehicle LAYOUT VEHICLE SCENARIO RATE [options for every component...]
start_vehicle() {
  local layout="$1" v="$2" scenario="$3" rate="$4"; shift 4
  local common=(--domain "$domain" --vehicle-id "$v" --scenario "$scenario" --rate "$rate" --log-level warn "$@")
  local started=()
  case "$layout" in
    separate)
      for c in observer controller plant; do
        "$bin/$c/aftc-$c" "${common[@]}" --gains "$work/gains.yaml" > "$work/$c$v.log" 2>&1 &
        started+=($!)
      done ;;
    ecu|single)
      [ -x "$bin/node/aftc-node" ] || { echo "layout $layout needs aftc-node (build/components/node)" >&2; return 2; }
      local list="observer,controller"; [ "$layout" = single ] && list="plant,observer,controller"
      "$bin/node/aftc-node" --components "$list" "${common[@]}" --gains "$work/gains.yaml" > "$work/node$v.log" 2>&1 &
      started+=($!)
      if [ "$layout" = ecu ]; then "$bin/plant/aftc-plant" "${common[@]}" > "$work/plant$v.log" 2>&1 & started+=($!); fi ;;
    *) echo "unknown layout '$layout' (separate, ecu or single)" >&2; return 2 ;;
  esac
  pids+=("${started[@]}")
  vehicle_pids[$v]="${started[*]}"
}

stop_all() { for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done; wait "${pids[@]:-}" 2>/dev/null || true; pids=(); }

# cpu_ticks PID...: user + system clock ticks used so far by these processes (all threads)
cpu_ticks() {
  local sum=0 p
  for p in "$@"; do
    [ -r "/proc/$p/stat" ] || continue
    sum=$((sum + $(awk '{ sub(/^.*\) /, ""); print $12 + $13 }' "/proc/$p/stat")))
  done
  echo "$sum"
}

# machine: one line naming the machine, for the dated figures
machine() {
  echo "$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(uname -sr), Fast DDS 2.9.1 (UDP loopback)"
}

# write_results_section MARKER TEXT: puts TEXT (which begins with "<!-- MARKER:begin" and ends with
# "<!-- MARKER:end -->") into bench/RESULTS.md in place of the section with that marker, or at its end
write_results_section() {
  /usr/bin/python3 - "$here/bench/RESULTS.md" "$1" "$2" <<'PY'
import re, sys
path, marker, section = sys.argv[1], sys.argv[2], sys.argv[3]
text = open(path).read()
pattern = re.compile(r"<!-- %s:begin.*?<!-- %s:end -->" % (re.escape(marker), re.escape(marker)), re.S)
text = pattern.sub(lambda _: section, text) if pattern.search(text) else text.rstrip("\n") + "\n\n" + section + "\n"
open(path, "w").write(text)
PY
}
