#!/usr/bin/env bash
# MAT recordings (--format csv|mat|both) load in Octave and hold what the CSVs hold: aftc-sim with
# --format both on the shortened paper bump (every column equal to its CSV, units, report.json's
# figures), csv by default (no MAT file), mat alone (no CSV); a case whose plant fails recorded up
# to the failure; an interrupted run's MAT file complete; `aftc-supervisor run --format mat`
# over DDS in lockstep equal to aftc-sim's CSVs; a bad --format refused by both (exit 2).
# Skipped (exit 77) when octave is not installed.
#   test_mat_recording.sh BUILD SRC DOMAIN
set -euo pipefail
command -v octave > /dev/null || { echo "octave not installed: skipped"; exit 77; }
source "$(dirname "$0")/../dds/lib.sh"
SIM="$BIN/sim/aftc-sim"

# check_mat DIR CSV_DIR DDS_RUN(true|false): DIR/run.mat against DIR/report.json and CSV_DIR/<case>.csv.
check_mat() {
  [ -f "$1/run.mat" ] || fail "no run.mat in $1"
  [ ! -e "$1/run.mat.tmp" ] || fail "$1/run.mat.tmp left behind"
  octave --no-gui --quiet --eval "addpath('$SRC/tests/cli'); check_mat_recording('$1/run.mat', '$1/report.json', '$2', $3)" \
    > "$WORK/octave.log" 2>&1 || { cat "$WORK/octave.log"; fail "Octave's check of $1/run.mat failed"; }
  grep "values equal the CSV" "$WORK/octave.log"
}

short_bump "$WORK/bump.yaml" 6
cat >> "$WORK/bump.yaml" <<'YAML'
cases:
  - {name: I_nofault, controller: I}
  - {name: I_fault, controller: I, fault: true}
  - {name: II_fault, controller: II, fault: true}
YAML
"$SIM" --scenario "$WORK/bump.yaml" --gains "$WORK/gains.yaml" --format both --out "$WORK/sim" > /dev/null
ls "$WORK"/sim/*.csv > /dev/null 2>&1 || fail "--format both wrote no CSV"
[ "$(json "$WORK/sim/report.json" "j['mat']")" = run.mat ] || fail "report.json does not name run.mat"
check_mat "$WORK/sim" "$WORK/sim" false

# The default is csv: no MAT file, the same CSVs.
"$SIM" --scenario "$WORK/bump.yaml" --gains "$WORK/gains.yaml" --out "$WORK/sim_csv" > /dev/null
[ ! -e "$WORK/sim_csv/run.mat" ] || fail "a MAT file without --format mat|both"
for f in "$WORK"/sim/*.csv; do cmp -s "$f" "$WORK/sim_csv/$(basename "$f")" || fail "$(basename "$f") differs with --format both"; done
# mat alone: no CSV, the same columns; report.json names no CSV.
"$SIM" --scenario "$WORK/bump.yaml" --gains "$WORK/gains.yaml" --format mat --out "$WORK/sim_mat" > /dev/null
! ls "$WORK"/sim_mat/*.csv > /dev/null 2>&1 || fail "--format mat wrote CSVs"
[ "$(json "$WORK/sim_mat/report.json" "sum('csv' in c for c in j['cases'])")" = 0 ] || fail "report.json names CSVs"
check_mat "$WORK/sim_mat" "$WORK/sim" false

# A bad format: a clear error naming the option and the value, exit 2.
rc=0; "$SIM" --scenario "$WORK/bump.yaml" --format xml --out "$WORK/bad" > /dev/null 2> "$WORK/bad.err" || rc=$?
[ "$rc" -eq 2 ] || fail "aftc-sim --format xml exited $rc (expected 2)"
grep -q -- "--format" "$WORK/bad.err" && grep -q "xml" "$WORK/bad.err" || { cat "$WORK/bad.err"; fail "aftc-sim: the error names neither --format nor xml"; }
rc=0; supervisor run "$WORK/bump.yaml" --format xml > /dev/null 2> "$WORK/bad_sup.err" || rc=$?
[ "$rc" -eq 2 ] || fail "supervisor run --format xml exited $rc (expected 2)"
grep -q -- "--format" "$WORK/bad_sup.err" && grep -q "xml" "$WORK/bad_sup.err" || { cat "$WORK/bad_sup.err"; fail "supervisor: the error names neither --format nor xml"; }

# A plant whose integration fails at the bump (t = 0.5 s): the case is in run.mat up to the failure.
rc=0; "$SIM" --scenario "$SRC/tests/dds/plant-failure.yaml" --gains "$WORK/gains.yaml" --format both --out "$WORK/failure" > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "aftc-sim exited $rc for a failing plant (expected 1)"
[ "$(json "$WORK/failure/report.json" "set(c['status'] + ' ' + str(c['samples']) for c in j['cases'])")" = "{'failed (-1) 500'}" ] \
  || fail "the failing cases are not reported with their 500 samples"
check_mat "$WORK/failure" "$WORK/failure" false

# SIGINT during a long case: exit 130 and a complete run.mat of what ran (cases interrupted).
cat > "$WORK/long.yaml" <<YAML
name: long
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 600
road: {type: random, speed_kmh: 72}
YAML
rc=0
/usr/bin/python3 "$SRC/tests/cli/signal_after.py" --text "aftc-sim: running" --signal INT --after 1 --start-timeout 120 \
  --bound 10 --log "$WORK/long" -- "$SIM" --scenario "$WORK/long.yaml" --gains "$WORK/gains.yaml" --format both \
  --out "$WORK/long" || rc=$?
[ "$rc" -eq 130 ] || { cat "$WORK/long.err"; fail "interrupted aftc-sim exited $rc (expected 130)"; }
[ "$(json "$WORK/long/report.json" "set(c['status'] for c in j['cases'])")" = "{'interrupted'}" ] || fail "cases not interrupted"
check_mat "$WORK/long" "$WORK/long" false

# Over DDS in lockstep, --format mat: no CSV, every column but stamp_ns equal to aftc-sim's CSVs.
for c in observer controller plant; do start "$c" --scenario "$WORK/bump.yaml" --gains "$WORK/gains.yaml"; done
supervisor --gains "$WORK/gains.yaml" --wait 30 run "$WORK/bump.yaml" --format mat --out "$WORK/dds" > "$WORK/supervisor.log" 2>&1 \
  || { cat "$WORK/supervisor.log"; fail "supervisor run --format mat failed"; }
! ls "$WORK"/dds/*.csv > /dev/null 2>&1 || fail "supervisor run --format mat wrote CSVs"
check_mat "$WORK/dds" "$WORK/sim" true
echo "MAT recordings equal the CSVs and report.json in Octave (aftc-sim and supervisor run)"
