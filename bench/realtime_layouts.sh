#!/usr/bin/env bash
# Real time at 1 kHz per layout against the platform's own limit measured in the same run: for
# each layout, cyclictest (Debian rt-tests) at the loop's period and priority (1 ms, SCHED_FIFO
# 50, 10 s) and then the loop (10 s of the paper's C-class random road, Controller II, recorded by
# `aftc-supervisor run`) with `--rt-priority 50`: late commands against cyclictest's share of
# wake-ups later than the command budget (800 us), and the CPU the vehicle's processes used per
# second of run. Then the single layout with normal scheduling for 60 s: late commands and entries
# into the safe state; and the single layout at 5 kHz (SCHED_FIFO 50, 10 s). Writes the section "Real time per layout and the platform's limit" of
# bench/RESULTS.md (marker realtime-layouts). Needs root (SCHED_FIFO) and cyclictest.
# Usage: bench/realtime_layouts.sh [build-dir]   (about 3 minutes)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
bin="$build/components"
work="$(mktemp -d)"
domain=86
pids=()
declare -A vehicle_pids
cleanup() { for p in "${pids[@]:-}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
command -v cyclictest > /dev/null || { echo "realtime_layouts.sh: needs cyclictest (Debian package rt-tests)" >&2; exit 2; }
source "$here/bench/bench_lib.sh"
"$bin/design/aftc-design" --out "$work/gains.yaml" > /dev/null
hz="$(getconf CLK_TCK)"

# cyclictest_late OUT [PERIOD_US]: cyclictest for 10 s at the period (default 1000 us), FIFO 50;
# prints "late_share_percent p99_us max_us", late: later than the command budget (0.8 periods)
cyclictest_late() {
  local period="${2:-1000}"
  /usr/bin/time -f "%U %S" -o "$1.cpu" cyclictest -q -m -p 50 -i "$period" -l $((10000000 / period)) -t 1 -h 4000 > "$1" 2>&1
  /usr/bin/python3 - "$1" "$period" <<'PY'
import re, sys
user, system = (float(x) for x in open(sys.argv[1] + ".cpu").read().split()[:2])
total = late = 0; p99 = None; hist = []; budget = 0.8 * int(sys.argv[2])
for line in open(sys.argv[1]):
    m = re.match(r"^(\d{6})\s+(\d+)", line)
    if m:
        us, n = int(m.group(1)), int(m.group(2)); hist.append((us, n)); total += n
        if us >= budget: late += n
    m = re.match(r"# Histogram Overflows:\s+(\d+)", line)
    if m: late += int(m.group(1)); total += int(m.group(1))
    m = re.match(r"# Max Latencies:\s+(\d+)", line)
    if m: mx = int(m.group(1))
acc = 0
for us, n in hist:
    acc += n
    if p99 is None and acc >= 0.99 * total: p99 = us
print(f"{100 * late / max(total, 1):.3f} {p99} {mx} {(user + system) / 10:.3f}")
PY
}

# loop_run LAYOUT PRIORITY DURATION_S NAME [RATE_HZ]: one real-time run; prints
# "late_percent cpu_cores safe_state_entries samples"
loop_run() {
  local layout="$1" prio="$2" dur="$3" name="$4" rate="${5:-1000}"
  random_road_scenario "$work/$name.yaml" "$name" "$rate" "$dur"
  start_vehicle "$layout" 1 "$work/$name.yaml" "$rate" --rt-priority "$prio"
  local t0 c0
  "$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --log-level warn --wait 60 \
    status > /dev/null 2>&1 || true
  c0="$(cpu_ticks "${pids[@]}")"; t0="$(date +%s.%N)"
  "$bin/supervisor/aftc-supervisor" --domain "$domain" --gains "$work/gains.yaml" --log-level warn --wait 60 \
    run "$work/$name.yaml" --timing realtime --out "$work/$name" > "$work/$name.log" 2>&1 \
    || { echo "run $name failed:" >&2; cat "$work/$name.log" >&2; exit 1; }
  local c1 t1; c1="$(cpu_ticks "${pids[@]}")"; t1="$(date +%s.%N)"
  local entries; entries="$(cat "$work"/plant1.log "$work"/node1.log 2>/dev/null | grep -c "actuators to the safe state" || true)"
  stop_all
  /usr/bin/python3 - "$work/$name/report.json" "$c0" "$c1" "$t0" "$t1" "$hz" "$entries" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["transport"]["cases"][0]
# per second of the case itself, not of the supervisor's start-up before it
cpu = (int(sys.argv[3]) - int(sys.argv[2])) / int(sys.argv[6]) / c["wall_s"]
print(f"{100 * c['late_commands'] / c['samples']:.3f} {cpu:.3f} {sys.argv[7]} {c['samples']}")
PY
}

rows=()
for layout in separate ecu single; do
  read -r ct_late ct_p99 ct_max ct_cpu < <(cyclictest_late "$work/cyclic_$layout.txt")
  read -r late cpu entries samples < <(loop_run "$layout" 50 10 "rt_$layout")
  rows+=("$layout|$ct_late|$ct_p99|$ct_max|$late|$cpu|$entries|$samples|$ct_cpu")
done
read -r ct_late ct_p99 ct_max ct_cpu < <(cyclictest_late "$work/cyclic_normal.txt")
read -r late cpu entries samples < <(loop_run single 0 60 normal_single)
normal_row="$ct_late|$late|$cpu|$entries|$samples"
read -r ct_late ct_p99 ct_max ct_cpu < <(cyclictest_late "$work/cyclic_5k.txt" 200)
read -r late cpu entries samples < <(loop_run single 50 10 fast_single 5000)
fast_row="$ct_late|$late|$cpu|$entries|$samples"

section="$(/usr/bin/python3 - "$(machine)" "$normal_row" "$fast_row" "${rows[@]}" <<'PY'
import datetime, sys
goal_cpu = {"separate": 0.25, "ecu": 0.25, "single": 0.08}
print("<!-- realtime-layouts:begin (bench/realtime_layouts.sh) -->")
print("## Real time per layout and the platform's limit (bench/realtime_layouts.sh)")
print()
print(f"Measured {datetime.date.today()} on {sys.argv[1]}. 1 kHz, 10 s of the C-class random road, Controller II,")
print("loop threads at SCHED_FIFO 50 (Fast DDS's threads at normal scheduling). Before each layout's run, cyclictest")
print("at the loop's period and priority for 10 s: its share of wake-ups later than the command budget (800 us) is")
print("the platform's limit. Late commands: not at the plant at the end of their budget. CPU: user + system time of the")
print("vehicle's processes (all threads) per second of the case. cyclictest CPU: its own, a thread that only wakes once a")
print("period: what one wake-up a period costs on this platform. Goals: late <= max(1.5 x cyclictest's share, 0.02 %);")
print("CPU <= 0.08 cores (single), <= 0.25 (separate).")
print()
print("| layout | cyclictest > 800 us | cyclictest p99 / max | cyclictest CPU | late commands | late goal | CPU (cores) | CPU goal | safe-state entries |")
print("|---|---|---|---|---|---|---|---|---|")
for row in sys.argv[4:]:
    layout, ct, p99, mx, late, cpu, entries, samples, ct_cpu = row.split("|")
    bound = max(1.5 * float(ct), 0.02)
    cg = goal_cpu[layout]
    print(f"| {layout} | {float(ct):.3f} % | {p99} / {mx} us | {float(ct_cpu):.3f} | {float(late):.3f} % of {samples} | <= {bound:.3f} %: "
          f"{'met' if float(late) <= bound else 'missed'} | {float(cpu):.3f} | <= {cg}: {'met' if float(cpu) <= cg else 'missed'} | {entries} |")
ct, late, cpu, entries, samples = sys.argv[2].split("|")
print()
print(f"Normal scheduling, single layout, 60 s: late commands {float(late):.3f} % of {samples} (goal <= 0.5 %: "
      f"{'met' if float(late) <= 0.5 else 'missed'}), safe-state entries {entries} (goal 0: {'met' if entries == '0' else 'missed'}), "
      f"CPU {float(cpu):.3f} cores; cyclictest (FIFO 50) before it: {float(ct):.3f} % of wake-ups later than 800 us.")
ct, late, cpu, entries, samples = sys.argv[3].split("|")
print()
print(f"5 kHz, single layout, SCHED_FIFO 50, 10 s: late commands {float(late):.3f} % of {samples} (goal <= 1 %: "
      f"{'met' if float(late) <= 1 else 'missed'}), safe-state entries {entries}, CPU {float(cpu):.3f} cores; cyclictest at 200 us "
      f"before it: {float(ct):.3f} % of wake-ups later than the 160 us budget.")
print("<!-- realtime-layouts:end -->")
PY
)"
write_results_section realtime-layouts "$section"
echo "$section"
