#!/usr/bin/env bash
# aftc-sim studies (--seeds, section sweep:) and the exact plant integrator from the command line:
#  - a study of 4 seeds (2 worker threads) gives each run's report.json and CSVs bit for bit as
#    the 4 single runs (--seed N) do, and summary.json's statistics are those of the 4 reports;
#  - progress on stderr as plain lines when it is not a terminal;
#  - the study as 3 shards under xargs on one host, merged: summary.json and summary.txt equal the
#    study's byte for byte; merge refuses a shard twice, a missing shard, a directory without a
#    partial summary and a shard of another sweep, naming them (exit 2), and a bad --shard;
#  - a bad study (empty range, unknown key, 10^7 runs, --seed with --seeds, --format mat) is refused, exit 2;
#  - plant.integrator exact is refused with saturation and in time mode continuous, exit 2, and
#    agrees with CVODE at tight tolerances within 1e-5 on every RMS.
#   test_aftc_sim_study.sh BUILD SRC
set -euo pipefail
BUILD="$1"; SRC="$2"
DESIGN="$BUILD/components/design/aftc-design"; SIM="$BUILD/components/sim/aftc-sim"
W="$BUILD/tests/cli_sim_study"; rm -rf "$W"; mkdir -p "$W"; cd "$W"
. "$SRC/tests/cli/cli_lib.sh"

"$DESIGN" --out gains.yaml > /dev/null
cat > short.yaml <<YAML
name: short-random
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: 2
road: {type: random, speed_kmh: 30, iso_class: D}
fault:
  unit: paper
  events: [{t: 0.5, actuator: both, kind: ramp, value: 4}, {t: 1.2, actuator: both, kind: offset, value: 0}]
cases: [{name: I_fault, controller: I, fault: true}, {name: II_fault, controller: II, fault: true}]
YAML

"$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-4 --jobs 2 --csv --out study > study.out 2> study.err \
  || fail "study: exit $?: $(cat study.err)"
grep -q "study of 4 run(s) x 2 case(s), 2 worker thread(s)" study.err || fail "no study line: $(cat study.err)"
grep -q "aftc-sim: 8/8 cases, 100 %" study.err || fail "no final progress line: $(cat study.err)"
grep -q "Group all: 4 run(s)" study.out || fail "no summary table: $(cat study.out)"
for k in 1 2 3 4; do
  "$SIM" --scenario short.yaml --gains gains.yaml --seed "$k" --out "single$k" > /dev/null 2>&1 || fail "single run $k"
  /usr/bin/python3 - "study/seed-$k/report.json" "single$k/report.json" <<'PY' || fail "seed $k: the study's report differs from the single run's"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for r in (a, b):
    r.pop("elapsed_s")
sys.exit(0 if a == b else 1)
PY
  for f in single$k/*.csv; do cmp -s "$f" "study/seed-$k/$(basename "$f")" || fail "seed $k: $(basename "$f") differs"; done
done
/usr/bin/python3 - study/summary.json study <<'PY' || fail "summary.json is not the statistics of the runs"
import json, math, statistics, sys
s = json.load(open(sys.argv[1]))
assert s["runs"] == 4 and s["complete_runs"] == 4, s["runs"]
assert s["sweep"]["seeds"] == [1, 2, 3, 4]
g = s["groups"][0]
assert g["name"] == "all" and g["runs"] == 4
seeds = [json.load(open(f"{sys.argv[2]}/seed-{k}/report.json")) for k in (1, 2, 3, 4)]
assert len({r["cases"][0]["rms"]["zs_ddot"] for r in seeds}) == 4, "the seeds gave equal runs"
for c in ("I_fault", "II_fault"):
    for metric in ("rms.zs_ddot", "rms.tire_load_r", "comfort.zs_ddot_wk_rms"):
        sec, key = metric.split(".")
        v = [next(x for x in r["cases"] if x["name"] == c)[sec][key] for r in seeds]
        st = g["cases"][c][metric]
        m, sd = statistics.mean(v), statistics.stdev(v)
        half = 3.18245 * sd / 2
        assert st["n"] == 4 and math.isclose(st["mean"], m, rel_tol=1e-12), (c, metric, st, m)
        assert math.isclose(st["sd"], sd, rel_tol=1e-9) and st["min"] == min(v) and st["max"] == max(v)
        assert math.isclose(st["ci95"][0], m - half, rel_tol=1e-4) and math.isclose(st["ci95"][1], m + half, rel_tol=1e-4)
PY

# Shards on one host (xargs), merged: the study's summary byte for byte.
seq 0 2 | xargs -P 2 -I{} "$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-4 --shard {}/3 --jobs 1 --out shard{} \
  > shards.out 2>&1 || fail "shards under xargs: $(cat shards.out)"
"$SIM" merge --out merged shard2 shard0 shard1 > merge.out 2> merge.err || fail "merge: exit $?: $(cat merge.err)"
for f in summary.json summary.txt; do cmp study/$f merged/$f || fail "merged $f differs from the study's"; done
[ -L merged/seed-4 ] && [ -f merged/seed-4/report.json ] || fail "merged/seed-4 is not a link to shard 0's run"
[ "$("$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-4 --shard 0/3 --list-runs | tr '\n' ' ')" = "seed-1 seed-4 " ] \
  || fail "shard 0/3 of 4 runs is not seed-1 and seed-4"
"$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-5 --shard 2/3 --jobs 1 --out other2 > /dev/null 2>&1 || fail "other shard"
refused "a shard twice" "shard 1/3 given twice: shard1 and shard1" -- "$SIM" merge --out bad shard0 shard1 shard1 shard2
refused "a missing shard" "missing shard(s) 2/3" -- "$SIM" merge --out bad shard0 shard1
refused "not a shard" "study: no partial-summary.json" -- "$SIM" merge --out bad shard0 shard1 shard2 study
refused "another sweep" "other2: a shard of another sweep" -- "$SIM" merge --out bad shard0 shard1 other2
refused "--shard 3/3" "--shard" "numbered 0 to 2" -- "$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-4 --shard 3/3 --out bad
refused "--shard without a study" "--shard" "a study's option" -- "$SIM" --scenario short.yaml --gains gains.yaml --shard 0/2 --out bad
refused "merge without shards" "shard_dirs" -- "$SIM" merge --out bad

# Refusals.
refused "empty range" "--seeds" "5-1" "empty" -- "$SIM" --scenario short.yaml --gains gains.yaml --seeds 5-1 --out bad
refused "10^7 runs" "1-10000000" "at most 10000" -- "$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-10000000 --out bad
refused "a study as MAT" "--format mat" "not MAT files" -- "$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-2 --format mat --out bad
refused "--seed with --seeds" "excludes" -- "$SIM" --scenario short.yaml --gains gains.yaml --seeds 1-2 --seed 3 --out bad
{ cat short.yaml; echo "sweep: {seeds: 1-3, speed: [10, 20]}"; } > unknown.yaml
refused "unknown key" "unknown.yaml" "sweep.speed" -- "$SIM" --scenario unknown.yaml --gains gains.yaml --out bad
{ cat short.yaml; echo "sweep: {seeds: 1-1000, speeds_kmh: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110]}"; } > huge.yaml
refused "too many runs" "huge.yaml" "sweep.seeds" "runs" -- "$SIM" --scenario huge.yaml --gains gains.yaml --out bad
[ ! -e bad ] || fail "a refused study left a run directory"

# The exact integrator: refused where the plant is nonlinear or the time mode continuous.
{ cat short.yaml; echo "plant: {integrator: exact, saturation: true}"; } > exact-sat.yaml
refused "exact with saturation" "exact-sat.yaml" "plant.integrator" "saturation" -- "$SIM" --scenario exact-sat.yaml --gains gains.yaml --out bad
{ cat short.yaml; echo "plant: {integrator: exact}"; } > exact.yaml
refused "exact continuous" "plant.integrator" "continuous" -- "$SIM" --scenario exact.yaml --gains gains.yaml --time-mode continuous --out bad
"$SIM" --scenario exact.yaml --gains gains.yaml --seed 2 --out exact2 > /dev/null 2>&1 || fail "exact run"
{ cat short.yaml; echo "plant: {rtol: 1e-10, atol: 1e-12}"; } > tight.yaml
"$SIM" --scenario tight.yaml --gains gains.yaml --seed 2 --out tight2 > /dev/null 2>&1 || fail "tight cvode run"
/usr/bin/python3 - exact2/report.json tight2/report.json <<'PY' || fail "exact and converged cvode runs differ by more than 1e-5 relative"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["plant_integrator"] == "exact" and b["plant_integrator"] == "cvode"
for x, y in zip(a["cases"], b["cases"]):
    for k, v in x["rms"].items():
        w = y["rms"][k]
        assert abs(v - w) <= 1e-5 * max(abs(v), abs(w)) + 1e-15, (x["name"], k, v, w)
PY
echo "PASS"
