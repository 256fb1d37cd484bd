#!/usr/bin/env bash
# Multi-process lockstep run of a scenario (default: the paper bump) over loopback DDS equals
# aftc-sim's report and recordings bit for bit (same cores, same gains; only the transport differs).
#   test_lockstep_equals_sim.sh BUILD SRC DOMAIN [VEHICLE|""] [SCENARIO|""] [CONTROLLER_FILE|""] [LAYOUT]
# (CONTROLLER_FILE: the gains are made with a user's own Controller I, aftc-design --controller-file;
# LAYOUT: the components started by `aftc-supervisor launch --layout LAYOUT`, else as three processes)
source "$(dirname "$0")/lib.sh"
SCEN="${SCENARIO_ARG:-$SRC/deploy/scenarios/paper-bump.yaml}"
# A variant of the gains or of the layout: the bump study at 6 s per case (every fault event in
# it); the full 10 s study stays with the plain run.
if [ -z "$SCENARIO_ARG" ] && [ -n "$VEHICLE$CONTROLLER_ARG$LAYOUT_ARG" ]; then short_bump "$WORK/bump6.yaml" 6; SCEN="$WORK/bump6.yaml"; fi
# A fault scenario beyond the paper's: its three fault cases (passive, I, II), unless it names its
# own. The fault-free cases of its road add nothing here that the paper bump's run does not check.
# It runs around its fault events: up to 2.5 s after the last one (the isolation, the
# reconfiguration and a release all happen in that time).
if [ -n "$SCENARIO_ARG" ]; then
  SCEN="$WORK/$(basename "$SCENARIO_ARG")"
  sed -e "s|^vehicle: \.\./config/|vehicle: $SRC/deploy/config/|" "$SCENARIO_ARG" > "$SCEN"
  grep -q '^cases:' "$SCEN" \
    || printf 'cases: [{controller: passive, fault: true}, {controller: I, fault: true}, {controller: II, fault: true}]\n' >> "$SCEN"
  grep -q "^vehicle: $SRC/" "$SCEN" || fail "could not write the fault cases of $(basename "$SCENARIO_ARG")"
  around_fault_events "$SCEN" 2.5
fi
[ -z "$CONTROLLER_ARG" ] || grep -q "method: user" "$WORK/gains.yaml" || fail "the gains do not record method user"
if [ -n "$LAYOUT_ARG" ]; then
  launch_layout "$LAYOUT_ARG" "$WORK/launch.log" --scenario "$SCEN" --gains "$WORK/gains.yaml"
else
  for c in observer controller plant; do start "$c" --scenario "$SCEN" --gains "$WORK/gains.yaml"; done
fi
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$SCEN" --out "$WORK/dds" > "$WORK/supervisor.log" 2>&1 \
  || { cat "$WORK/supervisor.log"; fail "supervisor run failed"; }
"$BIN/sim/aftc-sim" --scenario "$SCEN" --gains "$WORK/gains.yaml" --out "$WORK/sim" > /dev/null
/usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$WORK/sim/report.json" "$WORK/dds/report.json" 0 \
  || fail "the DDS lockstep report differs from aftc-sim's"
# The run directory has what aftc-sim writes, plus transport statistics.
cases=0
for f in "$WORK"/sim/*.csv; do
  c="$(basename "$f" .csv)"; cases=$((cases + 1))
  [ -f "$WORK/dds/$c.csv" ] || fail "$c.csv missing from the DDS run"
  [ "$(wc -l < "$WORK/dds/$c.csv")" -eq "$(wc -l < "$f")" ] || fail "$c.csv incomplete"
  same_csv_but_stamps "$WORK/dds/$c.csv" "$WORK/sim/$c.csv" || fail "$c.csv differs from aftc-sim's"
  awk -F, 'NR > 1 && $NF <= 0 { exit 1 }' "$WORK/dds/$c.csv" || fail "$c.csv: a sample without its wall stamp"
done
[ "$cases" -gt 0 ] || fail "aftc-sim wrote no case"
first="$(ls "$WORK"/sim/*.csv | head -n 1)"
[ "$(json "$WORK/dds/report.json" "j['transport']['cases'][0]['samples']")" = "$(( $(wc -l < "$first") - 1 ))" ] || fail "transport statistics missing"
echo "lockstep over DDS equals aftc-sim bit for bit ($(basename "$SCEN"), $cases cases${LAYOUT_ARG:+, layout $LAYOUT_ARG})"
