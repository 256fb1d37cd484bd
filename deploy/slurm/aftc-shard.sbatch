#!/usr/bin/env bash
# One shard of an aftc campaign: aftc-sim --shard K/N of the study in CAMPAIGN/campaign.env,
# written by submit.sh (scenario, seeds, the gains file designed once, N, aftc-sim's path).
#
#   sbatch --array=0-N-1 --cpus-per-task=C aftc-shard.sbatch CAMPAIGN   (what submit.sh does)
#   aftc-shard.sbatch CAMPAIGN K                                        (any engine, or by hand)
#
# K is the argument, else $SLURM_ARRAY_TASK_ID (Slurm) or $JOB_COMPLETION_INDEX (Kubernetes
# Indexed Jobs); HTCondor passes $(Process) as the argument. The shard's runs go to
# CAMPAIGN/shards/K/<run>/report.json with CAMPAIGN/shards/K/partial-summary.json; its exit code
# to CAMPAIGN/status/K. SIGTERM/SIGINT (scancel, a time limit) stop aftc-sim at its next step.
#SBATCH --job-name=aftc-shard
#SBATCH --ntasks=1
set -uo pipefail
campaign="${1:?usage: aftc-shard.sbatch CAMPAIGN [K]}"
k="${2:-${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-}}}"
[ -n "$k" ] || { echo "aftc-shard: no shard index (argument, SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX)" >&2; exit 2; }
. "$campaign/campaign.env" || exit 2
seeds=()
[ -z "$AFTC_SEEDS" ] || seeds=(--seeds "$AFTC_SEEDS")
jobs="${SLURM_CPUS_PER_TASK:-$AFTC_CPUS_PER_TASK}"
mkdir -p "$campaign/status"
rm -f "$campaign/status/$k" "$campaign/shards/$k/partial-summary.json"  # nothing stale from an earlier attempt
echo "aftc-shard: shard $k/$AFTC_SHARDS on $(hostname), $jobs worker thread(s)"
"$AFTC_SIM" --scenario "$AFTC_SCENARIO" "${seeds[@]}" --gains "$AFTC_GAINS" "${AFTC_SIM_OPTIONS[@]}" \
  --shard "$k/$AFTC_SHARDS" --jobs "$jobs" --out "$campaign/shards/$k" &
sim=$!
trap 'kill -TERM "$sim" 2>/dev/null' TERM INT
wait "$sim"; rc=$?
while kill -0 "$sim" 2>/dev/null; do wait "$sim"; rc=$?; done  # a trapped signal ends the first wait early
echo "$rc" > "$campaign/status/$k"
exit "$rc"
