#!/usr/bin/env bash
# Configures and builds one flavour of stillslam: `release` (default, build/: every test unless
# STILLSLAM_TEST_LABELS names fewer labels), `sanitize` (ASan + UBSan, build-sanitize/, unit tests
# only) or `tsan` (ThreadSanitizer, build-tsan/: the library and only the test executables that
# exercise threads, labelled `threads` in ctest).
#
#   scripts/build.sh [FLAVOUR [TARGET...]]   (TARGETs: only these, e.g. stillslam_cli for the demo)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
flavour="${1:-release}"
shift $(($# > 0 ? 1 : 0))
targets=()
(($# > 0)) && targets=(--target "$@")
jobs="${STILLSLAM_JOBS:-$(nproc)}"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
# ccache (when installed) keys on paths relative to the checkout, so a fresh clone of the same
# sources reuses earlier compilations.
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
# Unity builds (cmake/StillslamUnityBuild.cmake) halve a cold build; STILLSLAM_UNITY_BUILD=OFF
# compiles file by file, which rebuilds less after a change to one file.
common=(-DSTILLSLAM_UNITY_BUILD="${STILLSLAM_UNITY_BUILD:-ON}")

case "$flavour" in
  release)
    # STILLSLAM_TEST_LABELS=integration (the test command) leaves the unit tests out.
    cmake -S "$root" -B "$root/build" "${generator[@]}" "${common[@]}" -DCMAKE_BUILD_TYPE=Release \
      -DSTILLSLAM_TEST_LABELS="${STILLSLAM_TEST_LABELS:-unit;integration}"
    cmake --build "$root/build" -j "$jobs" "${targets[@]}"
    ;;
  sanitize)
    # -O1 -g1: fast enough to run the unit tests, enough debug information for the reports.
    cmake -S "$root" -B "$root/build-sanitize" "${generator[@]}" "${common[@]}" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTILLSLAM_SANITIZE=ON -DSTILLSLAM_BUILD_BENCH=OFF \
      -DSTILLSLAM_TEST_LABELS=unit
    cmake --build "$root/build-sanitize" -j "$jobs" "${targets[@]}"
    ;;
  tsan)
    # gcc's TSan (libtsan2) works with Debian's uninstrumented OpenCV/TBB/Ceres libraries; their
    # known reports are in tests/tsan_suppressions.txt.
    cmake -S "$root" -B "$root/build-tsan" "${generator[@]}" "${common[@]}" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTILLSLAM_SANITIZE_THREAD=ON \
      -DSTILLSLAM_BUILD_BENCH=OFF
    cmake --build "$root/build-tsan" -j "$jobs" "${targets[@]}"
    ;;
  *)
    echo "build.sh: unknown flavour '$flavour' (release | sanitize | tsan)" >&2
    exit 2
    ;;
esac
