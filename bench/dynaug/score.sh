#!/usr/bin/env bash
# Scores a stillslam binary on the composites make_composites.sh wrote: one deterministic run per
# sequence (default settings), then one table row each with the dynamic-keypoint recall and
# precision against dynaug's ground-truth masks, ATE (RMSE, m), its ratio to the clean base's on
# the same frames, and lost frames; then where the rejection's errors lie (a second table).
#   [JOBS=N] [SET="Key=value ..."] bench/dynaug/score.sh BINARY SEQUENCES OUT [NAME...]
# SET: settings every run (the clean base too) gets as --set.
# SEQUENCES holds the <scenario>_s<seed>/ folders; runs go to OUT/<name>/; the clean base is
# the 7-Scenes base itself on as many frames (OUT/clean/). A run whose OUT/<name>/metrics.json
# exists is not run again: delete OUT (or the folder) to score a new binary.
set -euo pipefail
binary="${1:?usage: score.sh BINARY SEQUENCES OUT [NAME...]}"
sequences="${2:?}"
out="${3:?}"
shift 3
names=("$@")
if [[ ${#names[@]} -eq 0 ]]; then
  mapfile -t names < <(cd "$sequences" && ls -d */ | tr -d /)
fi
base="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)/shared/data/7scenes_redkitchen_f000-599"
frames=$(grep -vc "^#" "$sequences/${names[0]}/rgb.txt")
mkdir -p "$out"
extra=()
for setting in ${SET:-}; do extra+=(--set "$setting"); done
run() {  # name dataset [options]
  [[ -f "$out/$1/metrics.json" ]] && return 0
  "$binary" run --dataset "$2" --out "$out/$1" --deterministic "${@:3}" ${extra[@]+"${extra[@]}"} \
    >"$out/$1.log" 2>&1 || { echo "score.sh: run on $1 failed, see $out/$1.log" >&2; return 1; }
}
# JOBS runs at a time (default 1: timings in stats.json are then comparable).
jobs="${JOBS:-1}"
run clean "$base" --max-frames "$frames" &
for name in "${names[@]}"; do
  while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n; done
  run "$name" "$sequences/$name" &
done
wait
/usr/bin/python3 - "$out" clean "${names[@]}" <<'PY'
import json, sys
out, clean, names = sys.argv[1], sys.argv[2], sys.argv[3:]
def load(name):
    stats = json.load(open(f"{out}/{name}/stats.json"))["summary"]
    ate = json.load(open(f"{out}/{name}/metrics.json"))["ate"]["rmse"]
    return stats, ate
_, clean_ate = load(clean)
print(f"clean base ATE {clean_ate:.4f} m")
print("| sequence | recall | precision | ATE (m) | ATE / clean | lost |")
print("|---|---|---|---|---|---|")
for name in names:
    stats, ate = load(name)
    truth = (stats.get("dynamics") or {}).get("ground_truth") or {}
    recall, precision = truth.get("recall"), truth.get("precision")
    fmt = lambda v: "-" if v is None else f"{v:.3f}"
    print(f"| {name} | {fmt(recall)} | {fmt(precision)} | {ate:.4f} | {ate / clean_ate:.2f} | {stats['lost']} |")
# Where the errors lie (eval/keypoint_errors.hpp): false positives by place, misses by the step
# that let them through, as counts (and shares of the row's false positives / misses).
fp_kinds = ["at_feet", "rim_3px", "rim_10px", "rim_30px", "farther"]
fn_kinds = ["undetected", "outside_box", "outside_mask", "judged_static", "inside_mask"]
print()
print("| sequence | false pos. | " + " | ".join(fp_kinds) + " | misses | " + " | ".join(fn_kinds) + " |")
print("|---|" + "---:|" * (len(fp_kinds) + len(fn_kinds) + 2))
for name in names:
    truth = (load(name)[0].get("dynamics") or {}).get("ground_truth") or {}
    errors = truth.get("errors")
    if errors is None:
        print(f"| {name} | (no breakdown: an older binary) |")
        continue
    cells = []
    for side, kinds, total in (("false_positive", fp_kinds, truth["false_positive"]),
                               ("false_negative", fn_kinds, truth["false_negative"])):
        cells.append(str(total))
        for kind in kinds:
            count = errors[side][kind]
            cells.append(f"{count} ({100 * count / total:.0f} %)" if total else str(count))
    print(f"| {name} | " + " | ".join(cells) + " |")
PY
