#!/usr/bin/env bash
# The built-in demo: install the packages, build, render the synthetic room and run stillslam on it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
"$root/scripts/build.sh" release

out="${1:-$root/out/demo}"
mkdir -p "$out"
"$root/build/stillslam" synth --out "$out/sequence" --scenario static --frames 450
"$root/build/stillslam" run --dataset "$out/sequence" --out "$out/run" --deterministic
"$root/build/stillslam" report "$out/run"
echo "demo: trajectory, stats, metrics and report.html are in $out/run"
