#!/usr/bin/env bash
# The merge of an aftc campaign's shards: aftc-sim merge --out CAMPAIGN/merged CAMPAIGN/shards/0..N-1.
# submit.sh runs it after the array (--dependency=afterany): it refuses, naming them, shards
# that are missing or incomplete, so its log says what to resubmit. Exit code to CAMPAIGN/status/merge.
#SBATCH --job-name=aftc-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -uo pipefail
campaign="${1:?usage: aftc-merge.sbatch CAMPAIGN}"
. "$campaign/campaign.env" || exit 2
dirs=()
for ((k = 0; k < AFTC_SHARDS; k++)); do dirs+=("$campaign/shards/$k"); done
mkdir -p "$campaign/status"
rm -f "$campaign/status/merge"
"$AFTC_SIM" merge --out "$campaign/merged" "${dirs[@]}"
rc=$?
echo "$rc" > "$campaign/status/merge"
exit "$rc"
