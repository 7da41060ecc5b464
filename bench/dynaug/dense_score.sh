#!/usr/bin/env bash
# The people's share of the dense map on the composites make_composites.sh wrote (issue 13,
# item 4): per sequence one deterministic `run --dense-map` with the default dynamic rejection
# and one with Dynamics.strategy=none, then dense_people_bench on each, as one table.
#   [JOBS=N] [SET="Key=value ..."] bench/dynaug/dense_score.sh BUILD SEQUENCES OUT [NAME...]
# BUILD is the build folder (stillslam, dense_people_bench); SEQUENCES holds the <name>/
# folders; runs go to OUT/<name>-<strategy>/. A run whose dense_map.json exists is not run again.
# SET: settings every run gets as --set (e.g. SET=Dense.freeSpaceCheck=0 for the masks alone).
# Every run writes its fusion masks (Dense.writeMasks=1), so the second table says where the
# people's points that stayed came from (dense_people_bench's origins, as shares of all the
# people's points): a keyframe whose mask missed the person, the mask's rim (<= 8 px), a part
# the mask left uncovered, or pixels their keyframe left out that other keyframes put there.
# "with ground-truth masks" is the same run's keyframes fused again (dense_people_bench
# --rebuild --ground-truth-masks, into OUT/<name>-<strategy>-gt/) with every keyframe's
# ground-truth moving pixels removed too: the people's points still in that map lie within a
# leaf / a voxel of the still scene (feet on the floor, a person close to a counter), the floor
# of the measure that no mask can go below.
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
    --set Dense.writeMasks=1 ${extra[@]+"${extra[@]}"} \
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
echo "| sequence | strategy | keyframes | people's points | in occupied OctoMap leaf | on TSDF surface | with ground-truth masks: OctoMap / TSDF | surface points | still points on the surface | keyframes with transient readings | dense step (s) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for name in "$@"; do
  for strategy in default none; do
    bench="$build/dense_people_bench --run $out/$name-$strategy"
    $bench > "$out/$name-$strategy/people.json"
    $bench --rebuild "$out/$name-$strategy-gt" --ground-truth-masks 2>/dev/null | grep '^{' \
      > "$out/$name-$strategy/people_gt.json"
    /usr/bin/python3 - "$out/$name-$strategy" "$name" "$strategy" <<'PY'
import json, sys
r = json.load(open(sys.argv[1] + "/people.json"))
g = json.load(open(sys.argv[1] + "/people_gt.json"))
d = json.load(open(sys.argv[1] + "/dense_map.json"))
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['keyframes_with_masks']} | {r['people_points']} | "
      f"{100 * r['octomap_share']:.2f} % | {100 * r['tsdf_share']:.2f} % | "
      f"{100 * g['octomap_share']:.2f} / {100 * g['tsdf_share']:.2f} % | "
      f"{d['surface_points']} | {100 * r['static_tsdf_share']:.2f} % | "
      f"{d.get('transient_keyframes', 0)} | {d['total_seconds']:.1f} |")
PY
  done
done
echo
echo "| sequence | strategy | OctoMap: missed / rim / uncovered / left out by its keyframe | TSDF: missed / rim / uncovered / left out |"
echo "|---|---|---|---|"
for name in "$@"; do
  for strategy in default none; do
    /usr/bin/python3 - "$out/$name-$strategy" "$name" "$strategy" <<'PY'
import json, sys
r = json.load(open(sys.argv[1] + "/people.json"))
def parts(origins):
    n = r["people_points"] or 1
    return " / ".join(f"{100 * origins[k] / n:.2f}" for k in ("missed", "rim", "uncovered", "left_out"))
if r["keyframes_with_fusion_masks"] == 0:
    print(f"| {sys.argv[2]} | {sys.argv[3]} | (no fusion masks) | |")
else:
    print(f"| {sys.argv[2]} | {sys.argv[3]} | {parts(r['octomap_origins'])} % | {parts(r['tsdf_origins'])} % |")
PY
  done
done
