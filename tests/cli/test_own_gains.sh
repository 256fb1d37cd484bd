#!/usr/bin/env bash
# A user's own Controller I and observer gain through aftc-design and aftc-sim:
#  - the built-in design written out (--export-controller/--export-observer) and read back
#    (--controller-file/--observer-file) gives aftc-sim's report and recordings bit for bit;
#  - so does the built-in controller given in discrete time (its sampled matrices) at the loop
#    rate; at another rate (aftc-design, a scenario), or in continuous time mode, it is refused;
#  - an unstable controller, wrong sizes, NaN are refused (exit 2) naming file, field and value;
#  - a static skyhook controller (order 0) runs, better than passive in ride comfort.
#   test_own_gains.sh BUILD SRC
set -euo pipefail
BUILD="$1"; SRC="$2"
DESIGN="$BUILD/components/design/aftc-design"; SIM="$BUILD/components/sim/aftc-sim"
SCEN="$SRC/deploy/scenarios/paper-bump.yaml"
W="$BUILD/tests/cli_own_gains"; rm -rf "$W"; mkdir -p "$W"; cd "$W"
. "$SRC/tests/cli/cli_lib.sh"
same_run() {  # same_run DIR_A DIR_B: reports equal with tolerance 0, every recording identical
  /usr/bin/python3 "$SRC/tests/dds/compare_reports.py" "$1/report.json" "$2/report.json" 0 || fail "$2 differs from $1"
  for f in "$1"/*.csv; do cmp -s "$f" "$2/$(basename "$f")" || fail "$2/$(basename "$f") differs"; done
}

"$DESIGN" --out builtin.yaml --export-controller K.yaml --export-observer L.yaml > /dev/null
"$DESIGN" --controller-file K.yaml --observer-file L.yaml --out user.yaml > report.txt
grep -q "Beside the built-in design (paper_hinf)" report.txt || fail "no figures beside the built-in design"
grep -q "method: user" user.yaml || fail "the gains file does not record method user"
"$SIM" --scenario "$SCEN" --gains builtin.yaml --out sim_builtin > /dev/null 2>&1
"$SIM" --scenario "$SCEN" --gains user.yaml --out sim_user > /dev/null 2>&1
same_run sim_builtin sim_user

# The built-in controller in discrete time: the sampled matrices of its gains file.
/usr/bin/python3 - builtin.yaml Kd.yaml <<'PY'
import sys, yaml
g = yaml.safe_load(open(sys.argv[1]))
s = g["sampled"]["controller"]
k = {"time": "discrete", "rate_hz": g["sampled"]["rate_hz"], "Ac": s["Ad"], "Bc": s["Bd"], "Cc": s["Cd"], "Dc": s["Dd"]}
open(sys.argv[2], "w").write(yaml.safe_dump(k))
PY
"$DESIGN" --controller-file Kd.yaml --observer-file L.yaml --out discrete.json > /dev/null
"$SIM" --scenario "$SCEN" --gains discrete.json --out sim_discrete > /dev/null 2>&1
same_run sim_builtin sim_discrete
refused "discrete controller at another rate" "Kd.yaml" "'rate_hz' = 1000" -- "$DESIGN" --controller-file Kd.yaml --rate 500
refused "discrete controller in continuous time" "discrete.json" "'controller.time' = discrete" -- \
  "$SIM" --scenario "$SCEN" --gains discrete.json --time-mode continuous --out sim_x

sed -e 's/^rate_hz: .*/rate_hz: 500/' -e "s|^vehicle: \.\./config/|vehicle: $SRC/deploy/config/|" "$SCEN" > bump500.yaml
refused "discrete controller in a 500 Hz scenario" "bump500.yaml" "'rate_hz' = 500" "discrete at 1000 Hz" -- \
  "$SIM" --scenario bump500.yaml --gains discrete.json --out sim_x

# Refused files.
printf 'time: continuous\nAc: []\nBc: []\nCc: []\nDc: [[20000, 0, 0, 0], [20000, 0, 0, 0]]\n' > unstable.yaml
refused "unstable controller" "unstable.yaml" "'Ac, Bc, Cc, Dc' = max Re(eig) = " "spectral radius" -- \
  "$DESIGN" --controller-file unstable.yaml --out never.yaml
[ ! -e never.yaml ] || fail "a gains file was written for a refused controller"
printf 'time: continuous\nAc: [[-1]]\nBc: [[1, 0, 0]]\nCc: [[0], [0]]\nDc: [[0, 0, 0, 0], [0, 0, 0, 0]]\n' > wide.yaml
refused "wrong size" "wide.yaml" "'Bc[0]'" "row of 4 numbers" -- "$DESIGN" --controller-file wide.yaml
printf 'time: continuous\nAc: []\nBc: []\nCc: []\nDc: [[0, 0, 0, 0], [0, .nan, 0, 0]]\n' > nan.yaml
refused "NaN" "nan.yaml" "'Dc[1][1]' = .nan" "finite" -- "$DESIGN" --controller-file nan.yaml
grep -v "^#" L.yaml | head -n 3 > shortL.yaml  # L: and two rows
refused "observer gain of the wrong size" "shortL.yaml" "'L' = 2 rows" "10x4" -- \
  "$DESIGN" --controller-file K.yaml --observer-file shortL.yaml

# A static skyhook controller (order 0) with the built-in observer.
"$DESIGN" --controller-file "$SRC/tests/cli/skyhook.yaml" --out skyhook.yaml > /dev/null
"$SIM" --scenario "$SCEN" --gains skyhook.yaml --out sim_skyhook > /dev/null 2>&1
/usr/bin/python3 - sim_skyhook/report.json <<'PY' || fail "the skyhook controller is not better than passive in zs''"
import json, sys
cases = {c["name"]: c for c in json.load(open(sys.argv[1]))["cases"]}
sys.exit(0 if cases["I_nofault"]["rms"]["zs_ddot"] < 0.9 * cases["passive_nofault"]["rms"]["zs_ddot"] else 1)
PY
echo "own controller and observer gain: round trip bit for bit, discrete at the loop rate, refusals, skyhook"
