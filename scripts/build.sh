#!/usr/bin/env bash
# Configures and builds one flavour of stillslam: `release` (default, build/), `sanitize`
# (ASan + UBSan, build-sanitize/, unit tests only) or `tsan` (ThreadSanitizer, build-tsan/: the
# library and only the test executables that exercise threads, labelled `threads` in ctest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
flavour="${1:-release}"
jobs="${STILLSLAM_JOBS:-$(nproc)}"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
# ccache (when installed) keys on paths relative to the checkout, so a fresh clone of the same
# sources reuses earlier compilations.
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1

case "$flavour" in
  release)
    cmake -S "$root" -B "$root/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release
    cmake --build "$root/build" -j "$jobs"
    ;;
  sanitize)
    # -O1 -g1: fast enough to run the unit tests, enough debug information for the reports.
    cmake -S "$root" -B "$root/build-sanitize" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTILLSLAM_SANITIZE=ON -DSTILLSLAM_BUILD_BENCH=OFF
    cmake --build "$root/build-sanitize" -j "$jobs"
    ;;
  tsan)
    # gcc's TSan (libtsan2) works with Debian's uninstrumented OpenCV/TBB/Ceres libraries; their
    # known reports are in tests/tsan_suppressions.txt.
    cmake -S "$root" -B "$root/build-tsan" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTILLSLAM_SANITIZE_THREAD=ON \
      -DSTILLSLAM_BUILD_BENCH=OFF
    cmake --build "$root/build-tsan" -j "$jobs"
    ;;
  *)
    echo "build.sh: unknown flavour '$flavour' (release | sanitize | tsan)" >&2
    exit 2
    ;;
esac
