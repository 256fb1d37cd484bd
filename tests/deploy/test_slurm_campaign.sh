#!/usr/bin/env bash
# deploy.slurm_campaign: a campaign on a private one-node Slurm cluster (deploy/slurm/):
#  - a 16-run sweep as 4 array tasks and the dependent merge job: the merged summary.json and
#    summary.txt equal the single-host study's byte for byte;
#  - a task cancelled mid-run (scancel, after its first run's report): the campaign reports that
#    shard failed with exactly its runs that have no report, the merge job refuses the incomplete
#    shard by name, and --resume resubmits only that shard; the result equals the single host's;
#  - sbatch refusing the array (unknown partition): exit 2, nothing queued, --resume submits all.
# The cluster (munged, slurmctld, slurmd: own key, socket, ports and state in the build tree) is
# stopped on any exit. Skipped (77), saying why, without root or without slurm-wlm and munge.
#   test_slurm_campaign.sh BUILD SRC
set -euo pipefail
BUILD="$1"; SRC="$2"
skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root: slurmd runs jobs as their users and munged its own key"
for t in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$t" > /dev/null || skip "$t not installed (Debian slurm-wlm and munge; deploy/setup.sh installs them)"
done
DESIGN="$BUILD/components/design/aftc-design"; SIM="$BUILD/components/sim/aftc-sim"
SUBMIT="$SRC/deploy/slurm/submit.sh"; CLUSTER="$SRC/deploy/slurm/one-node-cluster.sh"
W="$BUILD/tests/slurm_campaign"
[ ! -f "$W/cluster/slurmctld.bgpid" ] || "$CLUSTER" stop "$W/cluster"
rm -rf "$W"; mkdir -p "$W"; cd "$W"
. "$SRC/tests/cli/cli_lib.sh"
trap '"$CLUSTER" stop "$W/cluster"' EXIT
trap 'exit 143' TERM INT
export AFTC_POLL_S=0.5

"$DESIGN" --out gains.yaml > /dev/null
study() {  # study NAME DURATION_S: 16 runs, 2 cases each
  cat > "$1.yaml" << YAML
name: $1
vehicle: $SRC/deploy/config/vehicle.yaml
duration_s: $2
road: {type: random, speed_kmh: 30, iso_class: D}
fault:
  unit: paper
  events: [{t: 0.5, actuator: both, kind: ramp, value: 4}, {t: 1.2, actuator: both, kind: offset, value: 0}]
cases: [{name: I_fault, controller: I, fault: true}, {name: II_fault, controller: II, fault: true}]
sweep: {seeds: 1-8, speeds_kmh: [20, 40]}
YAML
  "$SIM" --scenario "$1.yaml" --gains gains.yaml --jobs 2 --out "single-$1" > /dev/null 2> "single-$1.err" \
    || fail "single-host study $1: $(cat "single-$1.err")"
}
same_summary() {  # same_summary CAMPAIGN STUDY
  for f in summary.json summary.txt; do
    cmp "$1/merged/$f" "single-$2/$f" || fail "$1: merged $f differs from the single host's"
  done
}
study short 2
study long 16
"$CLUSTER" start "$W/cluster" 2 > cluster.out 2>&1 || fail "the one-node cluster did not start: $(cat cluster.out)"
export SLURM_CONF="$W/cluster/slurm.conf"

# 1. The whole campaign: 4 array tasks, then the merge.
"$SUBMIT" --campaign c1 --scenario short.yaml --shards 4 --cpus-per-task 1 --gains gains.yaml --sim "$SIM" \
  > c1.out 2> c1.err || fail "campaign c1: exit $?: $(cat c1.out c1.err)"
grep -q "16 run(s) in 4 shard(s)" c1.out || fail "c1: no campaign line: $(cat c1.out)"
grep -q "4 of 4 shard(s) done, 0 running, 0 pending, 0 failed" c1.out || fail "c1: no final progress: $(cat c1.out)"
grep -q "merged: .*c1/merged/summary.json" c1.out || fail "c1: not merged: $(cat c1.out)"
for k in 0 1 2 3; do
  grep -q "shard $k/4 on" "c1/logs/shard-$k.out" || fail "c1: shard $k did not run as its own array task"
  [ "$(ls -d c1/shards/$k/*/ | wc -l)" = 4 ] || fail "c1: shard $k does not hold 4 runs"
done
same_summary c1 short

# 2. A task cancelled mid-run, reported with its runs, and --resume.
"$SUBMIT" --campaign c2 --scenario long.yaml --shards 4 --cpus-per-task 1 --gains gains.yaml --sim "$SIM" --no-wait \
  > c2.out 2>&1 || fail "campaign c2: $(cat c2.out)"
array="$(awk 'NR == 1 {print $1}' c2/jobs)"
for _ in $(seq 600); do
  [ -n "$(ls c2/shards/1/*/report.json 2> /dev/null)" ] && break
  sleep 0.1
done
[ -n "$(ls c2/shards/1/*/report.json 2> /dev/null)" ] || fail "c2: shard 1 wrote no report within 60 s"
scancel "${array}_1"
sleep 1
done_before="$(ls c2/shards/1/*/report.json | wc -l)"
[ "$done_before" -lt 4 ] || fail "c2: shard 1 ended before it was cancelled (make its runs longer)"
rc=0; "$SUBMIT" --campaign c2 --follow > follow.out 2> follow.err || rc=$?
[ "$rc" = 1 ] || fail "c2: --follow exit $rc, not 1: $(cat follow.out follow.err)"
want=()
while read -r run; do [ -f "c2/shards/1/$run/report.json" ] || want+=("$run"); done \
  < <("$SIM" --scenario long.yaml --gains gains.yaml --shard 1/4 --list-runs)
[ "${#want[@]}" -gt 0 ] || fail "c2: no run of shard 1 is missing"
grep -qF "shard 1/4 failed" follow.out || fail "c2: the failed shard is not named: $(cat follow.out)"
grep -qF "${#want[@]} run(s) not complete: ${want[*]}" follow.out || fail "c2: not the runs '${want[*]}': $(cat follow.out)"
grep -q "3 of 4 shard(s) done, 0 running, 0 pending, 1 failed" follow.out || fail "c2: progress: $(cat follow.out)"
grep -qF -- "--resume" follow.err || fail "c2: no hint to resume: $(cat follow.err)"
grep -qF "shard 1/4" c2/logs/merge-*.out || fail "c2: the merge did not name shard 1: $(cat c2/logs/merge-*.out)"
[ ! -e c2/merged/summary.json ] || fail "c2: merged without shard 1"
"$SUBMIT" --campaign c2 --resume > resume.out 2>&1 || fail "c2: --resume: $(cat resume.out)"
grep -q "shards 1 of 4" resume.out || fail "c2: --resume did not resubmit only shard 1: $(cat resume.out)"
[ "$(awk 'NR == 2 {print $3}' c2/jobs)" = 1 ] || fail "c2: the second array is not shard 1 alone: $(cat c2/jobs)"
grep -q "merged: " resume.out || fail "c2: not merged after --resume: $(cat resume.out)"
same_summary c2 long
"$SUBMIT" --campaign c2 --status > status.out 2>&1 || fail "c2: --status: $(cat status.out)"
grep -q "4 of 4 shard(s) done" status.out || fail "c2: --status: $(cat status.out)"

# sbatch refusing the array (an unknown partition): exit 2, nothing queued; --resume submits all shards.
refused "an unknown partition" "sbatch refused the array" -- "$SUBMIT" --campaign c5 --scenario short.yaml --shards 4 \
  --gains gains.yaml --sim "$SIM" -- --partition=no-such-partition
[ -z "$(squeue -h -o %i)" ] || fail "c5: jobs queued although sbatch refused: $(squeue)"
"$SUBMIT" --campaign c5 --resume > resume5.out 2>&1 || fail "c5: --resume: $(cat resume5.out)"
grep -q "shards 0,1,2,3 of 4" resume5.out || fail "c5: --resume did not submit every shard: $(cat resume5.out)"
same_summary c5 short

# Refusals before anything is queued.
refused "a campaign twice" "c1 is a campaign already" -- "$SUBMIT" --campaign c1 --scenario short.yaml --shards 4 --gains gains.yaml --sim "$SIM"
refused "0 shards" "--shards '0'" -- "$SUBMIT" --campaign c3 --scenario short.yaml --shards 0 --gains gains.yaml --sim "$SIM"
refused "a bad seed list" "--seeds" "5-1" -- "$SUBMIT" --campaign c4 --scenario short.yaml --seeds 5-1 --shards 2 --gains gains.yaml --sim "$SIM"
[ -z "$(squeue -h -o %i)" ] || fail "jobs left in the queue: $(squeue)"
echo "PASS"
