#!/usr/bin/env bash
# Multi-process lockstep run of the paper bump scenario over loopback DDS equals aftc-sim's
# report bit for bit (same cores, same gains; only the transport differs).
source "$(dirname "$0")/lib.sh"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
for c in observer controller plant; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$SCEN" --out "$WORK/dds" > "$WORK/supervisor.log" 2>&1 \
  || { cat "$WORK/supervisor.log"; fail "supervisor run failed"; }
"$BIN/sim/aftc-sim" --scenario "$SCEN" --gains "$WORK/gains.yaml" --out "$WORK/sim" > /dev/null
/usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim/report.json" "$WORK/dds/report.json" 0 \
  || fail "the DDS lockstep report differs from aftc-sim's"
# The run directory has what aftc-sim writes, plus transport statistics.
for c in passive_nofault passive_fault I_nofault I_fault II_nofault II_fault; do
  [ "$(wc -l < "$WORK/dds/$c.csv")" -eq 10001 ] || fail "$c.csv incomplete"
  # Every column but the last (stamp_ns: the wall time of the DDS run's samples, 0 in aftc-sim).
  [ "$(head -n 1 "$WORK/dds/$c.csv" | rev | cut -d, -f1 | rev)" = stamp_ns ] || fail "$c.csv: stamp_ns is not the last column"
  cmp -s <(sed 's/,[^,]*$//' "$WORK/dds/$c.csv") <(sed 's/,[^,]*$//' "$WORK/sim/$c.csv") || fail "$c.csv differs from aftc-sim's"
  awk -F, 'NR > 1 && $NF <= 0 { exit 1 }' "$WORK/dds/$c.csv" || fail "$c.csv: a sample without its wall stamp"
done
[ "$(json "$WORK/dds/report.json" "j['transport']['cases'][0]['samples']")" = 10000 ] || fail "transport statistics missing"
echo "lockstep over DDS equals aftc-sim bit for bit"
