#!/usr/bin/env bash
# The people's share of the dense map on the composites make_composites.sh wrote (issue 13,
# item 4): per sequence one deterministic `run --dense-map` with the default dynamic rejection
# and one with Dynamics.strategy=none, then dense_people_bench on each, as one table.
#   [JOBS=N] [SET="Key=value ..."] bench/dynaug/dense_score.sh BUILD SEQUENCES OUT [NAME...]
# BUILD is the build folder (stillslam, dense_people_bench); SEQUENCES holds the <name>/
# folders; runs go to OUT/<name>-<strategy>/. A run whose dense_map.json exists is not run again.
# SET: settings every run gets as --set (e.g. SET=Dense.freeSpaceCheck=0 for the masks alone).
set -euo pipefail
usage="usage: dense_score.sh BUILD SEQUENCES OUT [NAME...]"
build="${1:?$usage}" sequences="${2:?$usage}" out="${3:?$usage}"
shift 3
# Every sequence folder when no names are given.
[[ $# -gt 0 ]] || set -- $(cd "$sequences" && ls -d */ | tr -d /)
mkdir -p "$out"
extra=()
for setting in ${SET:-}; do extra+=(--set "$setting"); done
run() {  # folder dataset [options]
  [[ -f "$out/$1/dense_map.json" ]] && return 0
  "$build/stillslam" run --dataset "$2" --out "$out/$1" --deterministic --dense-map "${@:3}" \
    ${extra[@]+"${extra[@]}"} \
    >"$out/$1.log" 2>&1 || { echo "dense_score.sh: run $1 failed, see $out/$1.log" >&2; return 1; }
}
jobs="${JOBS:-1}"
for name in "$@"; do
  for strategy in default none; do
    while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
    if [[ $strategy == none ]]; then
      run "$name-none" "$sequences/$name" --set Dynamics.strategy=none &
    else
      run "$name-default" "$sequences/$name" &
    fi
  done
done
wait
echo "| sequence | strategy | keyframes | people's points | in occupied OctoMap leaf | on TSDF surface | surface points | still points on the surface | keyframes with transient readings | dense step (s) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for name in "$@"; do
  for strategy in default none; do
    "$build/dense_people_bench" --run "$out/$name-$strategy" > "$out/$name-$strategy/people.json"
    /usr/bin/python3 - "$out/$name-$strategy" "$name" "$strategy" <<'PY'
import json, sys
r = json.load(open(sys.argv[1] + "/people.json"))
d = json.load(open(sys.argv[1] + "/dense_map.json"))
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['keyframes_with_masks']} | {r['people_points']} | "
      f"{100 * r['octomap_share']:.2f} % | {100 * r['tsdf_share']:.2f} % | "
      f"{d['surface_points']} | {100 * r['static_tsdf_share']:.2f} % | "
      f"{d.get('transient_keyframes', 0)} | {d['total_seconds']:.1f} |")
PY
  done
done
