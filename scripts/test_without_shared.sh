#!/usr/bin/env bash
# Runs the test suite of a build (release by default) as a fresh clone sees it: no ../shared
# (data, models, reference answers) and no downloaded models. Every test must pass or skip with
# its message.
#
# As root (CI) ../shared and models/cache are hidden by bind-mounting empty folders over them in a
# private mount namespace, so the very paths a fresh clone lacks are the ones that are empty and
# nothing else changes. Without root, STILLSLAM_SHARED_DIR and STILLSLAM_MODELS_DIR point at an
# empty folder instead (the tests and the CLI then find nothing either).
#
#
# With STILLSLAM_SHARED_SKIPS_FILE set, the tests that skip for lack of ../shared are listed there
# (scripts/rerun_shared_skips.sh then runs just those with it; scripts/test.sh does both).
#
#   scripts/test_without_shared.sh [--build DIR] [CTEST_ARGS...]
#   (DIR: a build folder, default build/ after scripts/build.sh release)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
if [ "${1:-}" = "--build" ]; then
  build="$(cd "$2" && pwd)"
  shift 2
fi
if [ ! -f "$build/CTestTestfile.cmake" ]; then
  echo "test_without_shared: no build in $build (run scripts/build.sh)" >&2
  exit 2
fi

empty="$(mktemp -d)"
trap 'rmdir "$empty"' EXIT
hidden=()
for candidate in "$root/../shared" "$root/models/cache"; do
  [ -d "$candidate" ] && hidden+=("$(cd "$candidate" && pwd)")
done

run_tests() {
  ctest --test-dir "$build" --output-on-failure -j 2 "$@"
}

if [ ${#hidden[@]} -eq 0 ]; then
  echo "test_without_shared: nothing to hide (no ../shared, no models/cache)"
  run_tests "$@"
elif [ "$(id -u)" -eq 0 ] && unshare --mount true 2>/dev/null; then
  echo "test_without_shared: hiding ${hidden[*]} in a private mount namespace"
  export -f run_tests
  export build
  unshare --mount bash -c '
    set -euo pipefail
    empty="$1"; shift
    count="$1"; shift
    for ((i = 0; i < count; ++i)); do mount --bind "$empty" "$1"; shift; done
    run_tests "$@"' bash "$empty" "${#hidden[@]}" "${hidden[@]}" "$@"
else
  echo "test_without_shared: no private mount namespace here; pointing STILLSLAM_SHARED_DIR" \
    "and STILLSLAM_MODELS_DIR at an empty folder"
  STILLSLAM_SHARED_DIR="$empty" STILLSLAM_MODELS_DIR="$empty" run_tests "$@"
fi
