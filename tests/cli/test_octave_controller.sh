#!/usr/bin/env bash
# docs/own_gains_example.m (Octave, package control) writes K.yaml and Kd.yaml from an ss object;
# aftc-design accepts both (order 2; the discrete one at 1000 Hz) and aftc-sim runs the gains.
# Skipped (exit 77) when octave or its control package is not installed.
#   test_octave_controller.sh BUILD SRC
set -euo pipefail
BUILD="$1"; SRC="$2"
command -v octave > /dev/null || { echo "octave not installed: skipped"; exit 77; }
octave --no-gui --quiet --eval "pkg load control" > /dev/null 2>&1 || { echo "octave-control not installed: skipped"; exit 77; }
W="$BUILD/tests/cli_octave_controller"; rm -rf "$W"; mkdir -p "$W"; cd "$W"
. "$SRC/tests/cli/cli_lib.sh"  # fail
octave --no-gui --quiet --eval "addpath('$SRC/docs'); own_gains_example" > octave.log 2>&1 || { cat octave.log; fail "the example script failed"; }
grep -q "^time: continuous" K.yaml || fail "K.yaml is not continuous"
grep -q "^rate_hz: 1000$" Kd.yaml || fail "Kd.yaml does not say rate_hz: 1000"
DESIGN="$BUILD/components/design/aftc-design"
"$DESIGN" --controller-file K.yaml --out gains.yaml --json > k.json || fail "K.yaml refused"
"$DESIGN" --controller-file Kd.yaml --out gains-discrete.yaml --json > kd.json || fail "Kd.yaml refused"
[ "$(/usr/bin/python3 -c "import json; print(json.load(open('k.json'))['controller_order'])")" = 2 ] || fail "order is not 2"
grep -q "time: discrete" gains-discrete.yaml || fail "the gains do not keep the discrete controller"
# The discrete controller's continuous equivalent is the continuous one (c2d zoh, inverse ZOH).
/usr/bin/python3 - k.json kd.json <<'PY' || fail "continuous and discrete figures differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
rel = abs(a["hinf_norm_verified"] - b["hinf_norm_verified"]) / a["hinf_norm_verified"]
sys.exit(0 if rel < 1e-6 else 1)
PY
"$BUILD/components/sim/aftc-sim" --scenario "$SRC/deploy/scenarios/paper-bump.yaml" --gains gains-discrete.yaml \
  --out sim > /dev/null 2>&1 || fail "aftc-sim did not run the gains"
echo "Octave controller files accepted and run"
