#!/usr/bin/env bash
# Real-time latency across network namespaces and with DDS Security (needs root); replaces the
# section between the "multihost" markers of bench/RESULTS.md (bench/run_benchmarks.sh keeps it).
#   bench/run_multihost_benchmarks.sh [build-dir]     (about 2 minutes)
# Runs 10 s of the paper's random road at 1 kHz, Controller II, normal scheduling:
#   one host over loopback, unsecured and secured;
#   three "hosts" (plant | observer + controller | supervisor; namespaces joined by a bridge)
#   with multicast discovery unsecured, and with unicast peers secured;
# and the paper bump study in lockstep, secured, on one host (steps per second).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
bin="$build/components"
work="$(mktemp -d)"
domain=110
pids=()
fail() { echo "run_multihost_benchmarks.sh: $*" >&2; exit 1; }
source "$here/tests/dds/netns.sh"
NET_ID=7
netns_require
cleanup() { for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; netns_teardown; rm -rf "$work"; }
trap cleanup EXIT INT TERM
netns_setup 3
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
"$here/deploy/security/make_security.sh" --topic-prefix '*' --domains "$domain-$((domain + 10))" "$work/sec" > /dev/null
"$here/deploy/qos/make_profile.py" multicast -o "$work/multicast.xml"
"$here/deploy/qos/make_profile.py" unicast-peers --peers "$(host_addr 1),$(host_addr 2),$(host_addr 3)" -o "$work/peers.xml"
source "$here/bench/bench_lib.sh"
random_road_scenario "$work/rt.yaml" bench-realtime-1000 1000 10

# measure LABEL TIMING SCENARIO SPREAD(yes|no) OPTIONS...: one run, one table row
measure() {
  local label="$1" timing="$2" scen="$3" spread="$4"; shift 4
  local opts=(--domain "$domain" --gains "$work/gains.yaml" --log-level warn "$@") pre=()
  domain=$((domain + 1))
  pids=()
  for c in observer controller plant; do
    pre=(); [ "$spread" = yes ] && { [ "$c" = plant ] && on_host 1 || on_host 2; pre=("${RUN_PREFIX[@]}"); }
    "${pre[@]}" "$bin/$c/aftc-$c" "${opts[@]}" --scenario "$scen" > "$work/$c.log" 2>&1 &
    pids+=($!)
  done
  pre=(); [ "$spread" = yes ] && { on_host 3; pre=("${RUN_PREFIX[@]}"); }
  "${pre[@]}" "$bin/supervisor/aftc-supervisor" "${opts[@]}" --wait 60 run "$scen" --timing "$timing" --out "$work/run" \
    > "$work/run.log" 2>&1 || echo "($label: the run reported a failure; figures as recorded)" >&2
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait "${pids[@]}" 2>/dev/null || true; pids=()
  /usr/bin/python3 - "$work/run/report.json" "$label" "$timing" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); cases = r["transport"]["cases"]
label, timing = sys.argv[2], sys.argv[3]
if timing == "realtime":
    t = cases[0]; l = t["sensor_to_command_us"]; n = max(1, t["samples"])
    print(f"| {label} | {t['samples']} | {t['late_commands']} ({100*t['late_commands']/n:.2f}%) | "
          f"{l['p50']:.0f} us | {l['p99']:.0f} us | {l['p999']:.0f} us | {l['max']:.0f} us |")
else:
    steps = sum(c["samples"] for c in cases); wall = sum(c["wall_s"] for c in cases)
    p50 = sorted(c["sensor_to_command_us"]["p50"] for c in cases)[len(cases) // 2]
    print(f"- {label}: {steps} steps in {wall:.1f} s = {steps/wall:.0f} steps/s; sensor-to-command p50 (median case) {p50:.0f} us")
PY
  rm -rf "$work/run"
}

section="$work/section.md"
{
  echo "## Several hosts (network namespaces) and DDS Security: real time, 1 kHz, 10 s random road, Controller II"
  echo
  echo "Measured $(date -u +%Y-%m-%d) by \`bench/run_multihost_benchmarks.sh\`, normal scheduling. \"3 hosts\": plant,"
  echo "observer + controller and supervisor in three network namespaces joined by veth pairs and a bridge"
  echo "(one kernel: the stamps of both ends share CLOCK_MONOTONIC; between real hosts this figure needs"
  echo "synchronised clocks). Secured: builtin PKI-DH, Access-Permissions, AES-GCM-GMAC with the"
  echo "governance of deploy/security (discovery, liveliness, metadata and data encrypted)."
  echo "Load average when it started: $(cut -d' ' -f1-3 /proc/loadavg) (other work shared the 2 cores: compare"
  echo "rows of this table with each other, not with the quiet figures above)."
  echo "Sensor-to-command percentiles are over every recorded step; a late step records the held"
  echo "command's figure again, so with many late commands the upper percentiles repeat one value."
  echo
  echo "| deployment | samples | late commands | sensor-to-command p50 | p99 | p99.9 | max |"
  echo "|---|---|---|---|---|---|---|"
  measure "1 host, loopback" realtime "$work/rt.yaml" no
  measure "1 host, loopback, secured" realtime "$work/rt.yaml" no --security "$work/sec"
  measure "3 hosts, multicast discovery" realtime "$work/rt.yaml" yes --qos "$work/multicast.xml"
  measure "3 hosts, unicast peers, secured" realtime "$work/rt.yaml" yes --qos "$work/peers.xml" --security "$work/sec"
  echo
  echo "Lockstep, the paper bump study (6 cases x 10 000 steps):"
  echo
  measure "1 host, unsecured" lockstep "$here/deploy/scenarios/paper-bump.yaml" no
  measure "1 host, secured" lockstep "$here/deploy/scenarios/paper-bump.yaml" no --security "$work/sec"
  measure "3 hosts, multicast discovery, unsecured" lockstep "$here/deploy/scenarios/paper-bump.yaml" yes --qos "$work/multicast.xml"
  echo
  echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)."
} > "$section"
out="$here/bench/RESULTS.md"
/usr/bin/python3 "$here/bench/write_section.py" "$out" multihost bench/run_multihost_benchmarks.sh < "$section"
cat "$section"
