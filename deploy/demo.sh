#!/usr/bin/env bash
# The main job of README's quick start: installs what is missing, builds, and runs the design of
# the paper's vehicle (Controller I + fault observer), writing out/gains.yaml.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
"$here/deploy/setup.sh" "$build"
mkdir -p "$here/out"
"$build/components/design/aftc-design" --config "$here/deploy/config/vehicle.yaml" --out "$here/out/gains.yaml"
