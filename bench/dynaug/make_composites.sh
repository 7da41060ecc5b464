#!/usr/bin/env bash
# Regenerates the hard-people dev composites of issue 17 (and the shipped walking scenario on the
# same frames) with ../shared/tools/dynaug, into OUT (outside the repo; ~170 MB per sequence).
#   bench/dynaug/make_composites.sh OUT [FRAMES=300]
# Writes OUT/<scenario>_s<seed>/ in the TUM layout with masks/ and groundtruth.txt (score.sh
# runs the clean base on the same frames with --max-frames).
# After editing a plan, regenerate its scenario JSON with REPLAN=1.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
shared="$(cd "$here/../../.." && pwd)/shared"
[[ -d "$shared/tools/dynaug" ]] || { echo "make_composites.sh: $shared/tools/dynaug not found" >&2; exit 2; }
out="${1:?usage: make_composites.sh OUT [FRAMES]}"
frames="${2:-300}"
base="$shared/data/7scenes_redkitchen_f000-599"
camera=(--intrinsics 585 585 320 240 --depth-factor 1000 --first 0 --count "$frames")
py=/usr/bin/python3
mkdir -p "$out"
cd "$shared/tools/dynaug"
if [[ "${REPLAN:-0}" == 1 ]]; then
  for scenario in close border crossing; do
    "$py" plan_path.py --base "$base" "${camera[@]}" --plan "$here/$scenario.plan.json" \
      --out "$here/$scenario.json"
  done
fi
compose() {  # scenario-json name seed
  "$py" dynaug.py --base "$base" "${camera[@]}" --scenario "$1" --sprites "$shared/data/sprites" \
    --out "$out/$2_s$3" --seed "$3" --overwrite >"$out/$2_s$3.log" 2>&1
  echo "$out/$2_s$3"
}
for seed in 0 1; do
  for scenario in close border crossing; do
    compose "$here/$scenario.json" "$scenario" "$seed"
  done
done
compose scenarios/walking.json walking 0
