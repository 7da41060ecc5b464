#!/usr/bin/env bash
# The built-in demo: install the packages, build, render the synthetic room and run stillslam on it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
"$root/scripts/build.sh" release

out="${1:-$root/out/demo}"
mkdir -p "$out"
"$root/build/stillslam" synth --out "$out/sequence" --scenario static --frames 450
# Dynamic-feature rejection needs the detector models (where stillslam looks for them by
# default); without them the demo runs the SLAM core alone rather than failing.
overrides=()
if [ -z "${STILLSLAM_MODELS_DIR:-}" ] && [ ! -d "$root/models/cache" ] && [ ! -d "$root/../shared/models" ]; then
  echo "demo: no detector models (scripts/download_models.sh fetches them): running with Dynamics.strategy=none"
  overrides=(--set Dynamics.strategy=none)
fi
"$root/build/stillslam" run --dataset "$out/sequence" --out "$out/run" --deterministic "${overrides[@]}"
"$root/build/stillslam" report "$out/run"
echo "demo: trajectory, stats, metrics and report.html are in $out/run"
