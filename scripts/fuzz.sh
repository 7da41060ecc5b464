#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, build-fuzz/) and runs them for SECONDS of wall-clock time
# (default 600), as many at a time as there are cores (STILLSLAM_JOBS), each for its share. Prints per target the executions and whether anything was found; exits 1 when a
# target found a crash, a hang, a leak or a sanitizer report (the inputs land in
# build-fuzz/findings/<target>/), 2 for a usage or build problem.
#
# Seeds: the hand-made files in fuzz/corpus/<target>/ and, when ../shared exists, the real
# settings files, TUM lists and ground truth of its datasets (copied into build-fuzz/seeds/, never
# into the repository). Without ../shared only the hand-made seeds are used. What the fuzzers find
# interesting is kept in build-fuzz/corpus/<target>/, so later runs start from where this one
# stopped.
#
# clang, libFuzzer and the sanitizer runtimes come from Debian (clang, libfuzzer-14-dev,
# libclang-rt-14-dev); they are installed here (root or sudo) rather than by
# install_dependencies.sh, so the normal build never needs clang.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "usage: scripts/fuzz.sh [SECONDS]   (wall-clock fuzzing time, shared by the targets)" >&2
  exit 2
fi
jobs="${STILLSLAM_JOBS:-$(nproc)}"
build="$root/build-fuzz"
shared="$root/../shared"
targets=(settings overrides tum_list rgbd_dataset trajectory euroc_camera euroc_csv vocabulary
  ground_truth_masks bench_files map_file)

# clang prints the bare name back when it has no such file. The sanitizer runtimes are in
# libclang-rt-14-dev, which clang only recommends: installing without recommends (as a minimal
# Debian 12 machine does below) leaves them out, and the link fails.
have_runtime() {
  clang++ -print-file-name="$1" 2>/dev/null | grep -q /
}
have_libfuzzer() {
  command -v clang++ >/dev/null 2>&1 && have_runtime libclang_rt.fuzzer-x86_64.a &&
    have_runtime libclang_rt.asan-x86_64.a && have_runtime libclang_rt.ubsan_standalone-x86_64.a
}
if ! have_libfuzzer; then
  sudo=()
  ((EUID == 0)) || sudo=(sudo)
  echo "fuzz.sh: installing clang, libFuzzer and the sanitizer runtimes" \
    "(Debian packages clang, libfuzzer-14-dev, libclang-rt-14-dev)"
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
    clang libfuzzer-14-dev libclang-rt-14-dev
fi

generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
# -O1: the sanitizers' usual level; fast enough and keeps the stack traces readable.
CXX=clang++ cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTILLSLAM_FUZZ=ON -DSTILLSLAM_BUILD_TESTS=OFF \
  -DSTILLSLAM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs" || exit 2

# Real files as seeds. Lists and trajectories are cut to their first 40 lines: the fuzzer learns
# the format from a few lines, and short inputs run many times faster.
seeds="$build/seeds"
rm -rf "$seeds"
for target in "${targets[@]}"; do mkdir -p "$seeds/$target"; done
cp "$root"/settings/*.yaml "$seeds/settings/"
for list in "$root"/bench/*.json; do { printf '\x00'; cat "$list"; } >"$seeds/bench_files/$(basename "$list")"; done
if [[ -d "$shared/data" ]]; then
  n=0
  while IFS= read -r -d '' dataset; do
    n=$((n + 1))
    [[ -f "$dataset/orbslam_settings.yaml" ]] && cp "$dataset/orbslam_settings.yaml" "$seeds/settings/$n.yaml"
    for list in rgb depth; do
      [[ -f "$dataset/$list.txt" ]] && { printf '\x01'; head -n 40 "$dataset/$list.txt"; } >"$seeds/tum_list/$n-$list.txt"
    done
    if [[ -f "$dataset/associations.txt" ]]; then
      { printf '\x03'; head -n 40 "$dataset/associations.txt"; } >"$seeds/tum_list/$n-associations.txt"
      { printf '\x00'; head -n 40 "$dataset/associations.txt"; } >"$seeds/rgbd_dataset/$n-associations.txt"
    fi
    [[ -f "$dataset/rgb.txt" ]] && { printf '\x01'; head -n 40 "$dataset/rgb.txt"; } >"$seeds/rgbd_dataset/$n-rgb.txt"
    [[ -f "$dataset/groundtruth.txt" ]] && head -n 40 "$dataset/groundtruth.txt" >"$seeds/trajectory/$n-groundtruth.txt"
    [[ -f "$dataset/masks.txt" ]] && head -n 40 "$dataset/masks.txt" >"$seeds/ground_truth_masks/$n-masks.txt"
  done < <(find "$shared/data" -mindepth 1 -maxdepth 2 -type d -print0 | sort -z)
  echo "fuzz.sh: seeds from $shared/data and fuzz/corpus/"
else
  echo "fuzz.sh: no ../shared; hand-made seeds from fuzz/corpus/ only"
fi

# The targets run $jobs at a time, one core each, so SECONDS is the wall-clock time of the pass
# and each target gets SECONDS x jobs / targets of it.
share=$((seconds * jobs / ${#targets[@]}))
((share >= 1)) || share=1
logs="$build/logs"
mkdir -p "$logs"
rm -f "$logs"/*.summary

# TARGET: fuzzes it for its share and writes its summary line to $logs/TARGET.summary; returns 1
# when it found something.
fuzz_target() {
  local target="$1"
  local corpus="$build/corpus/$target" findings="$build/findings/$target" log="$logs/$target.log"
  rm -rf "$findings"
  mkdir -p "$corpus" "$findings"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: one that needs 2 GB is a bug.
  # The YAML targets get a dictionary of the parser's markers and tags (fuzz/yaml.dict).
  local dictionary=()
  [[ "$target" == settings || "$target" == euroc_camera ]] && dictionary=(-dict="$root/fuzz/yaml.dict")
  local status=0
  "$build/${target}_fuzzer" "$corpus" "$seeds/$target" "$root/fuzz/corpus/$target" "${dictionary[@]}" \
    -max_total_time="$share" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$findings/" >"$log" 2>&1 || status=$?
  local executions artifacts
  executions="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  artifacts="$(find "$findings" -type f | wc -l)"
  if ((status != 0 || artifacts > 0)); then
    printf '%-20s %10s executions  FOUND (exit %d, %d inputs in %s; log %s)\n' \
      "$target" "${executions:-?}" "$status" "$artifacts" "$findings" "$log" >"$logs/$target.summary"
    return 1
  fi
  printf '%-20s %10s executions  nothing found\n' "$target" "${executions:-?}" >"$logs/$target.summary"
}

running=0
for target in "${targets[@]}"; do
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz_target "$target" &
  running=$((running + 1))
done
wait || true
found=0
echo "fuzz.sh: ${#targets[@]} targets, ${share} s each, ${jobs} at a time"
for target in "${targets[@]}"; do
  if [[ ! -f "$logs/$target.summary" ]]; then
    printf '%-20s ended without a summary (log %s)\n' "$target" "$logs/$target.log"
    found=1
    continue
  fi
  cat "$logs/$target.summary"
  grep -q "FOUND" "$logs/$target.summary" && found=1
done
exit "$found"
