#!/usr/bin/env bash
# Two vehicles on one domain at the same time, no crosstalk: vehicle 1 runs the paper bump study
# and vehicle 2 the random-road study with another seed (so that a sample, command or estimate
# of the other vehicle taken by mistake would show), each with its own plant, observer,
# controller and supervisor, both lockstep runs at once. Each report and recording equals its
# own aftc-sim run bit for bit; each vehicle's components saw only their own vehicle.
source "$(dirname "$0")/lib.sh"
short_bump "$WORK/v1.yaml" 6
short_scenario paper-random "$WORK/v2.yaml" 6 's/^seed: 1$/seed: 7/'
grep -q '^seed: 7$' "$WORK/v2.yaml" || fail "could not give vehicle 2 its own seed"
for v in 1 2; do
  for c in observer controller plant; do
    "$BIN/$c/aftc-$c" "${COMMON[@]}" --vehicle-id "$v" --scenario "$WORK/v$v.yaml" --gains "$WORK/gains.yaml" \
      > "$WORK/$c$v.log" 2>&1 &
    PIDS+=($!)
  done
done
record_vehicles 1 2
# Both ran at the same time: their first cases overlap in wall time.
/usr/bin/python3 - "$WORK/dds1/stamps" "$WORK/dds2/stamps" <<'PY' || fail "the two vehicles did not run at the same time"
import csv, glob, sys
def span(d):
    t = [int(r["sample_stamp_ns"]) for f in glob.glob(d + "/*.csv") for r in csv.DictReader(open(f))]
    return min(t), max(t)
(a0, a1), (b0, b1) = span(sys.argv[1]), span(sys.argv[2])
overlap = min(a1, b1) - max(a0, b0)
print(f"vehicles ran {overlap * 1e-9:.1f} s at the same time")
sys.exit(0 if overlap > 1e9 else 1)
PY
# Each equals its own aftc-sim run; no component took the other vehicle's input for its own:
# nothing rejected (a duplicated or out-of-order sample, a second controller).
for v in 1 2; do vehicle_equals_sim "$v"; done
# The two studies really differ (crosstalk would not go unnoticed).
for f in "$WORK"/sim1/*.csv; do
  cmp -s "$f" "$WORK/sim2/$(basename "$f")" && fail "the two vehicles' case $(basename "$f") is the same"
done
echo "two vehicles on one domain: each equals its own aftc-sim run bit for bit"
