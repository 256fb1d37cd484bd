#!/usr/bin/env bash
# The supervisor's recorder: CPU per recorded sample (aftc-bench-recorder), written to the section
# "The recorder's cost" of bench/RESULTS.md (marker recorder).
# Usage: bench/recorder.sh [build-dir] [samples=200000]   (a few seconds)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; samples="${2:-200000}"
source "$here/bench/bench_lib.sh"
out="$("$build/bench/aftc-bench-recorder" "$samples")"
{
  echo "## The recorder's cost (aftc-bench-recorder)"
  echo
  echo "Measured $(date +%F) on $(machine)."
  echo "$samples truth samples of one case through the supervisor's recorder (CaseRecorder): each one"
  echo "turned into its record, written to the case's CSV and the stamps' CSV, added to the metrics and"
  echo "the stage histograms. CPU per sample, one thread:"
  echo
  echo '```'
  echo "$out"
  echo '```'
} | python3 "$here/bench/write_section.py" "$here/bench/RESULTS.md" recorder bench/recorder.sh
sed -n '/recorder:begin/,/recorder:end/p' "$here/bench/RESULTS.md"
