#!/usr/bin/env bash
# A campaign through a one-node Slurm cluster against the same study with --seeds on the same
# host: the paper's random road (CVODE), RUNS seeds, the cluster's array of SHARDS tasks (one core
# each) and the merge, wall time from submission to the merged summary, against aftc-sim
# --seeds on every core. Both use the same gains file; the two summaries are compared byte for byte.
#   bench/slurm_campaign.sh [BUILD] [RUNS] [SHARDS]      (root; default build, 2000, 20)
# Prints one line per arm, Slurm's overhead in % of the --seeds wall time, and the cluster's own
# schedule from its log (bench/slurm_schedule.py: cores idle between tasks, the merge's wait),
# which a loaded machine changes far less than the wall times.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; runs="${2:-2000}"; shards="${3:-20}"
sim="$build/components/sim/aftc-sim"; design="$build/components/design/aftc-design"
work="$build/bench/slurm_campaign"
cluster="$here/deploy/slurm/one-node-cluster.sh"
[ ! -f "$work/cluster/slurmctld.bgpid" ] || "$cluster" stop "$work/cluster"
rm -rf "$work"; mkdir -p "$work"
trap '"$cluster" stop "$work/cluster" > /dev/null' EXIT
trap 'exit 130' INT TERM
cores="$(nproc)"
now() { date +%s.%N; }

"$design" --out "$work/gains.yaml" > /dev/null
sed "s|^time_mode: sampled|time_mode: sampled\nplant: {integrator: cvode}|; s|^vehicle: ../config/vehicle.yaml|vehicle: $here/deploy/config/vehicle.yaml|" \
  "$here/deploy/scenarios/paper-random.yaml" > "$work/campaign.yaml"

t0="$(now)"
"$sim" --scenario "$work/campaign.yaml" --gains "$work/gains.yaml" --seeds "1-$runs" --out "$work/seeds" > /dev/null 2> "$work/seeds.err"
t_seeds="$(echo "$(now) - $t0" | bc -l)"

"$cluster" start "$work/cluster" "$cores" > "$work/cluster.out"
export SLURM_CONF="$work/cluster/slurm.conf"
t0="$(now)"
"$here/deploy/slurm/submit.sh" --campaign "$work/campaign" --scenario "$work/campaign.yaml" --seeds "1-$runs" \
  --shards "$shards" --cpus-per-task 1 --gains "$work/gains.yaml" --sim "$sim" --no-wait > "$work/submit.out"
until [ -f "$work/campaign/status/merge" ]; do sleep 0.1; done
t_slurm="$(echo "$(now) - $t0" | bc -l)"
[ "$(cat "$work/campaign/status/merge")" = 0 ] || { echo "the merge failed: $(cat "$work"/campaign/logs/merge-*.out)" >&2; exit 1; }
same=yes
for f in summary.json summary.txt; do cmp -s "$work/seeds/$f" "$work/campaign/merged/$f" || same=NO; done

printf 'paper-random, integrator cvode, %d runs x 6 cases (10 s each), %d cores:\n' "$runs" "$cores"
printf '  aftc-sim --seeds 1-%d (%d worker threads):            %8.1f s\n' "$runs" "$cores" "$t_seeds"
printf '  one-node Slurm, %d array tasks x 1 core + merge job:  %8.1f s  (submission to merged summary)\n' "$shards" "$t_slurm"
printf '  Slurm overhead: %+.1f %% of the --seeds wall time; merged summary equal byte for byte: %s\n' \
  "$(echo "100 * ($t_slurm - $t_seeds) / $t_seeds" | bc -l)" "$same"
printf '  the cluster'"'"'s schedule: %s\n' "$(python3 "$here/bench/slurm_schedule.py" "$work/cluster/log/slurmctld.log" "$cores")"
printf '  load average at the end: %s\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
[ "$same" = yes ]
