#!/usr/bin/env bash
# An aftc campaign on a Slurm cluster: a study's shards as one array job (one shard per task),
# then the merge of their partial summaries as a job that waits for the array. Follows the
# campaign until the merge ends: shards done of N, the runs of a shard that failed.
#
#   submit.sh --campaign DIR --scenario S [--seeds LIST] --shards N [--cpus-per-task C]
#             [--gains FILE | --vehicle FILE] [--sim PATH] [--design PATH] [--time-mode M]
#             [--no-wait] [-- SBATCH_OPTION...]       a new campaign
#   submit.sh --campaign DIR --resume [--no-wait] [-- SBATCH_OPTION...]
#                                                     again only the shards that did not complete
#   submit.sh --campaign DIR --status                 where the campaign is (no waiting)
#   submit.sh --campaign DIR --follow                 wait for the campaign's jobs and report
#
# DIR must be on a file system every node sees. Without --gains the gains are designed once
# here (aftc-design, with --vehicle's config) into DIR/gains.yaml and every shard reads them.
# SBATCH_OPTIONs (e.g. --partition=P --time=2:00:00) go to both sbatch calls.
# Exit codes: 0 merged (DIR/merged/summary.json), 1 a shard or the merge failed (named; resubmit
# with --resume), 2 bad usage or input, 130 interrupted while following (the jobs keep running).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

usage() { sed -n '2,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "submit.sh: error: $*" >&2; exit 2; }

campaign="" scenario="" seeds="" shards="" cpus=1 gains="" vehicle="" sim="" design="" time_mode=""
mode=new wait=1 sbatch_opts=()
while (($#)); do
  case "$1" in
    --campaign) campaign="${2:?--campaign needs a directory}"; shift 2 ;;
    --scenario) scenario="${2:?--scenario needs a file}"; shift 2 ;;
    --seeds) seeds="${2:?--seeds needs a list}"; shift 2 ;;
    --shards) shards="${2:?--shards needs a number}"; shift 2 ;;
    --cpus-per-task) cpus="${2:?--cpus-per-task needs a number}"; shift 2 ;;
    --gains) gains="${2:?--gains needs a file}"; shift 2 ;;
    --vehicle) vehicle="${2:?--vehicle needs a file}"; shift 2 ;;
    --sim) sim="${2:?--sim needs a path}"; shift 2 ;;
    --design) design="${2:?--design needs a path}"; shift 2 ;;
    --time-mode) time_mode="${2:?--time-mode needs sampled or continuous}"; shift 2 ;;
    --resume) mode=resume; shift ;;
    --status) mode=status; shift ;;
    --follow) mode=follow; shift ;;
    --no-wait) wait=0; shift ;;
    --help|-h) usage; exit 0 ;;
    --) shift; sbatch_opts=("$@"); break ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -n "$campaign" ] || die "--campaign DIR is required"
for tool in sbatch squeue; do command -v "$tool" > /dev/null || die "$tool not found: this is not a Slurm submit host"; done

env_file="$campaign/campaign.env"
jobs_file="$campaign/jobs"  # one line per submission: ARRAY_JOB_ID MERGE_JOB_ID SHARDS

# --- reading a campaign -------------------------------------------------------------------------
load() {
  [ -f "$env_file" ] || die "$campaign: no campaign.env (not a campaign directory; submit one first)"
  . "$env_file"
}

# Array tasks and merge jobs of this campaign still queued or running: "K STATE" / "merge STATE".
queued() {
  local array merge rest
  [ -f "$jobs_file" ] || return 0
  while read -r array merge rest; do
    squeue -h -r -j "$array" -o "%K %T" 2> /dev/null || true
    squeue -h -j "$merge" -o "merge %T" 2> /dev/null || true
  done < "$jobs_file"
}

shard_state() {  # done | failed (exit code or "no exit code") | running | pending
  local k="$1" q="$2" s
  if [ -f "$campaign/status/$k" ]; then
    s="$(cat "$campaign/status/$k")"
    # 0, or 1 (a case failed: reported in failed_cases, as on one host): the shard's runs are complete.
    if [ "$s" = 0 ] || [ "$s" = 1 ]; then echo done; return; fi
  fi
  case "$(awk -v k="$k" '$1 == k {print $2; exit}' <<< "$q")" in
    RUNNING|COMPLETING|CONFIGURING) echo running ;;
    "") echo "failed" ;;
    *) echo pending ;;
  esac
}

# The runs of shard K without a report.json.
missing_runs() {
  local k="$1" run out=()
  local seeds_opt=()
  [ -z "$AFTC_SEEDS" ] || seeds_opt=(--seeds "$AFTC_SEEDS")
  while read -r run; do
    [ -f "$campaign/shards/$k/$run/report.json" ] || out+=("$run")
  done < <("$AFTC_SIM" --scenario "$AFTC_SCENARIO" "${seeds_opt[@]}" --gains "$AFTC_GAINS" "${AFTC_SIM_OPTIONS[@]}" \
             --shard "$k/$AFTC_SHARDS" --list-runs)
  echo "${#out[@]} run(s) not complete: ${out[*]}"
}

# Prints where the campaign is; sets failed_shards, active (tasks or merge still queued).
failed_shards=() active=0 last_line=""
report() {
  local verbose="$1" q k state done=0 running=0 pending=0 line
  q="$(queued)"
  failed_shards=()
  for ((k = 0; k < AFTC_SHARDS; k++)); do
    state="$(shard_state "$k" "$q")"
    case "$state" in
      done) done=$((done + 1)) ;;
      running) running=$((running + 1)) ;;
      pending) pending=$((pending + 1)) ;;
      failed) failed_shards+=("$k") ;;
    esac
  done
  active=0
  [ -z "$q" ] || active=1
  line="aftc campaign $campaign: $done of $AFTC_SHARDS shard(s) done, $running running, $pending pending, ${#failed_shards[@]} failed"
  if grep -q "^merge" <<< "$q"; then line+="; merge $(awk '$1 == "merge" {print $2; exit}' <<< "$q")"; fi
  if [ "$verbose" = 1 ] || [ "$line" != "$last_line" ]; then echo "$line"; last_line="$line"; fi
  if [ "$verbose" = 1 ] || [ "$active" = 0 ]; then
    for k in "${failed_shards[@]}"; do
      local why="no exit code: killed or never started"
      [ -f "$campaign/status/$k" ] && why="exit $(cat "$campaign/status/$k")"
      echo "  shard $k/$AFTC_SHARDS failed ($why; log $campaign/logs/shard-$k.out): $(missing_runs "$k")"
    done
  fi
}

# The outcome once nothing is queued: 0 merged, 1 otherwise.
outcome() {
  if [ "${#failed_shards[@]}" = 0 ] && [ "$(cat "$campaign/status/merge" 2> /dev/null)" = 0 ]; then
    echo "aftc campaign $campaign: merged: $campaign/merged/summary.json, summary.txt"
    return 0
  fi
  if [ "${#failed_shards[@]}" -gt 0 ]; then
    echo "aftc campaign $campaign: ${#failed_shards[@]} shard(s) failed; run them again with: $0 --campaign $campaign --resume" >&2
  else
    echo "aftc campaign $campaign: the merge failed (log $campaign/logs/merge-*.out); its message:" >&2
    tail -n 20 "$(ls -t "$campaign"/logs/merge-*.out 2> /dev/null | head -n 1)" >&2 || true
  fi
  return 1
}

follow() {
  trap 'echo; echo "submit.sh: stopped following; the jobs keep running: $0 --campaign $campaign --follow" >&2; exit 130' INT TERM
  while :; do
    report 0
    [ "$active" = 1 ] || break
    sleep "${AFTC_POLL_S:-5}"
  done
  trap - INT TERM
  outcome
}

# Submits the array (the given shard indices) and the merge waiting for it.
submit() {
  local indices="$1" array merge
  mkdir -p "$campaign/logs" "$campaign/status" "$campaign/shards"
  array="$(sbatch --parsable --array="$indices" --cpus-per-task="$AFTC_CPUS_PER_TASK" \
             --output="$campaign/logs/shard-%a.out" "${sbatch_opts[@]}" "$here/aftc-shard.sbatch" "$campaign")" \
    || die "sbatch refused the array (above); nothing queued: fix the options, then $0 --campaign $campaign --resume"
  array="${array%%;*}"
  merge="$(sbatch --parsable --dependency="afterany:$array" --output="$campaign/logs/merge-%j.out" \
             "${sbatch_opts[@]}" "$here/aftc-merge.sbatch" "$campaign")" \
    || { scancel "$array"; die "sbatch refused the merge job (above); array $array cancelled: $0 --campaign $campaign --resume"; }
  merge="${merge%%;*}"
  echo "$array $merge $indices" >> "$jobs_file"
  echo "aftc campaign $campaign: array job $array (shards $indices of $AFTC_SHARDS, $AFTC_CPUS_PER_TASK core(s) each), merge job $merge"
}

case "$mode" in
  status) load; report 1; [ "$active" = 1 ] || outcome; exit $? ;;
  follow) load; follow; exit $? ;;
  resume)
    load
    report 1
    if [ "$active" = 1 ] && [ "$(queued | grep -vc '^merge')" -gt 0 ]; then
      die "shards of $campaign are still queued or running; wait for them (--follow) or scancel them first"
    fi
    if [ "${#failed_shards[@]}" = 0 ]; then
      [ "$(cat "$campaign/status/merge" 2> /dev/null)" = 0 ] && { echo "nothing to resume: the campaign is merged"; exit 0; }
      failed_shards=()  # every shard done: only the merge again
    fi
    indices="$(IFS=,; echo "${failed_shards[*]}")"
    for k in "${failed_shards[@]}"; do rm -f "$campaign/status/$k"; done
    rm -f "$campaign/status/merge"
    if [ -z "$indices" ]; then
      merge="$(sbatch --parsable --output="$campaign/logs/merge-%j.out" "${sbatch_opts[@]}" "$here/aftc-merge.sbatch" "$campaign")"
      echo "- ${merge%%;*} -" >> "$jobs_file"
      echo "aftc campaign $campaign: merge job ${merge%%;*}"
    else
      submit "$indices"
    fi
    [ "$wait" = 1 ] || exit 0
    follow; exit $? ;;
esac

# A new campaign.
[ -n "$scenario" ] || die "--scenario FILE is required"
[ -f "$scenario" ] || die "--scenario $scenario: no such file"
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards '$shards': must be a positive number of shards"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task '$cpus': must be a positive number of cores"
[ -z "$gains" ] || [ -f "$gains" ] || die "--gains $gains: no such file"
[ -z "$vehicle" ] || [ -f "$vehicle" ] || die "--vehicle $vehicle: no such file"
[ -z "$gains" ] || [ -z "$vehicle" ] || die "--gains and --vehicle: give one (the gains file holds its vehicle)"
[ ! -e "$env_file" ] || die "$campaign is a campaign already; --resume it, or choose another directory"
sim="${sim:-$(command -v aftc-sim || true)}"; design="${design:-$(command -v aftc-design || true)}"
[ -x "$sim" ] || die "aftc-sim not found: give --sim PATH"
mkdir -p "$campaign"
campaign="$(cd "$campaign" && pwd)"; env_file="$campaign/campaign.env"; jobs_file="$campaign/jobs"
scenario="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"
if [ -z "$gains" ]; then
  [ -x "$design" ] || die "aftc-design not found: give --design PATH or --gains FILE"
  config=()
  [ -z "$vehicle" ] || config=(--config "$vehicle")
  echo "aftc campaign $campaign: designing the gains once ($design)"
  "$design" "${config[@]}" --out "$campaign/gains.yaml" > "$campaign/design.txt" || die "aftc-design failed: $campaign/design.txt"
  gains="$campaign/gains.yaml"
fi
gains="$(cd "$(dirname "$gains")" && pwd)/$(basename "$gains")"
sim_options=()
[ -z "$time_mode" ] || sim_options=(--time-mode "$time_mode")
seeds_opt=()
[ -z "$seeds" ] || seeds_opt=(--seeds "$seeds")
# aftc-sim checks scenario, seeds, gains and the shard count now, before anything is queued.
"$sim" --scenario "$scenario" "${seeds_opt[@]}" --gains "$gains" "${sim_options[@]}" --shard "0/$shards" --list-runs > /dev/null \
  || die "aftc-sim refused the study (above)"
total="$("$sim" --scenario "$scenario" "${seeds_opt[@]}" --gains "$gains" "${sim_options[@]}" --shard 0/1 --list-runs | wc -l)"
{
  printf 'AFTC_SIM=%q\nAFTC_SCENARIO=%q\nAFTC_SEEDS=%q\nAFTC_GAINS=%q\n' "$sim" "$scenario" "$seeds" "$gains"
  printf 'AFTC_SHARDS=%q\nAFTC_CPUS_PER_TASK=%q\nAFTC_RUNS=%q\n' "$shards" "$cpus" "$total"
  echo "AFTC_SIM_OPTIONS=(${sim_options[*]:+$(printf '%q ' "${sim_options[@]}")})"
} > "$env_file"
load
echo "aftc campaign $campaign: $total run(s) in $shards shard(s)"
submit "0-$((shards - 1))"
[ "$wait" = 1 ] || exit 0
follow
