#!/usr/bin/env bash
# The built-in demo: install the packages, build, render a synthetic room with people walking
# past the camera, and run stillslam on it with dynamic rejection off (as ORB-SLAM2 would) and
# on, then print the two side by side.
#
#   scripts/demo.sh [OUT]        (OUT defaults to <repo>/out/demo)
#
# With the detector models (scripts/download_models.sh fetches them when the machine is online;
# the demo tries) the default run uses the COCO detector as well as the depth proposals; without
# them it rejects the movers with Semantics.model=depth_segments (no network: object-sized
# surfaces cut from the depth, judged by the region-state test of YPL-SLAM's eq. 4).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
# The CLI is all the demo needs; scripts/test.sh builds the tests (reusing these compilations).
"$root/scripts/build.sh" release stillslam_cli

out="${1:-$root/out/demo}"
mkdir -p "$out"
stillslam="$root/build/stillslam"

# The detector models, when they can be had: already present, or downloaded (with checksums).
have_models() {
  [ -n "${STILLSLAM_MODELS_DIR:-}" ] && [ -f "$STILLSLAM_MODELS_DIR/yolox_nano/yolox_nano.onnx" ] && return 0
  [ -z "${STILLSLAM_MODELS_DIR:-}" ] && [ -f "$root/models/cache/yolox_nano/yolox_nano.onnx" ] && return 0
  return 1
}
if ! have_models && [ -z "${STILLSLAM_DEMO_OFFLINE:-}" ]; then
  echo "demo: fetching the detector model (scripts/download_models.sh yolox_nano)"
  "$root/scripts/download_models.sh" yolox_nano >"$out/download_models.log" 2>&1 ||
    echo "demo: could not download the models (offline?), see $out/download_models.log"
fi

sequence="$out/sequence"
if [ ! -f "$sequence/synth.json" ] || ! grep -q '"crowd"' "$sequence/synth.json"; then
  "$stillslam" synth --out "$sequence" --scenario crowd --frames 450 --quiet
fi

# One job per configuration, run and tabulated by `stillslam bench` (deterministic mode).
jobs="$out/demo_jobs.json"
{
  echo '{"defaults": {"deterministic": true, "dataset": "'"$sequence"'"}, "jobs": ['
  echo '  {"name": "none", "strategy": "none"},'
  if have_models; then
    echo '  {"name": "combined-depth_segments", "strategy": "combined", "set": ["Semantics.model=depth_segments"]},'
    echo '  {"name": "combined-yolox_nano", "strategy": "combined"}'
  else
    echo "demo: no detector models: the default run proposes objects from depth instead" >&2
    echo '  {"name": "combined-depth_segments", "strategy": "combined", "set": ["Semantics.model=depth_segments"]}'
  fi
  echo ']}'
} >"$jobs"
rm -rf "$out/bench"
"$stillslam" bench --jobs "$jobs" --out "$out/bench"
if have_models; then last_run="$out/bench/combined-yolox_nano"; else last_run="$out/bench/combined-depth_segments"; fi
"$stillslam" report "$last_run" >/dev/null
echo
echo "demo: the table is $out/bench/bench.md; each run's trajectory, stats and report.html are in $out/bench/<job>/"
echo "demo: open $last_run/report.html for the trajectory and the rejection statistics, or browse the run:"
echo "  $stillslam view $last_run        (then open http://127.0.0.1:8765)"
echo "  $stillslam run --dataset $sequence --out $out/live --set Semantics.model=depth_segments --viewer   (live)"
