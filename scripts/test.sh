#!/usr/bin/env bash
# The whole test suite: unit tests under ASan + UBSan, a 45-second pass of the parsers' fuzzers,
# the integration tests on the release build (whole-system runs are too slow under the
# sanitizers), and the tests that exercise threads (real-time mapping, the detection thread,
# background global BA, the prefetcher, termination signals) under ThreadSanitizer with 0 reports
# allowed outside tests/tsan_suppressions.txt.
#
# Every test runs once, and as a fresh clone sees it first: the unit and the integration tests
# run with ../shared and the downloaded models hidden (scripts/test_without_shared.sh: a test that
# needs them must skip with a message, and nothing else may depend on them); then exactly the
# tests that skipped for lack of ../shared run again with it (scripts/rerun_shared_skips.sh).
#
# The ThreadSanitizer step comes last and needs a build of its own (about 4 min from a cold
# compiler cache on 2 cores). A CI run must end within 90 minutes, so when the steps before it
# have already taken STILLSLAM_TSAN_LATEST_START_S seconds (55 min by default: a cold cache for
# every build) it is skipped with a message saying so; with a warm cache it always runs.
#
# Each step's end is logged with the seconds since the start ("test.sh: [412 s] ..."), so a slow
# run shows where its time went.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
done_step() { echo "test.sh: [${SECONDS} s] $*"; }

# BUILD_DIR CTEST_ARGS...: the tests without ../shared, then the ones that skipped, with it.
fresh_then_shared() {
  local build="$1"
  shift
  local skips="$build/shared_skips.txt"
  rm -f "$skips"
  STILLSLAM_SHARED_SKIPS_FILE="$skips" "$root/scripts/test_without_shared.sh" --build "$build" "$@"
  "$root/scripts/rerun_shared_skips.sh" "$skips"
}

"$root/scripts/build.sh" sanitize
done_step "ASan + UBSan build"
(
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
  fresh_then_shared "$root/build-sanitize" -L unit
)
done_step "unit tests under ASan + UBSan passed"

# A short pass of every parser's fuzzer (scripts/fuzz.sh SECONDS runs a longer one).
"$root/scripts/fuzz.sh" 45
done_step "fuzzers found nothing"

STILLSLAM_TEST_LABELS=integration "$root/scripts/build.sh" release
done_step "release build"
fresh_then_shared "$root/build" -L integration
done_step "integration tests passed"

# ThreadSanitizer: only the library and the `threads`-labelled tests are built (build-tsan/); the
# first report fails the test that made it.
latest_start="${STILLSLAM_TSAN_LATEST_START_S:-3300}"
if ((SECONDS > latest_start)); then
  echo "test.sh: ThreadSanitizer step SKIPPED: the steps before it took ${SECONDS} s (> ${latest_start} s," \
    "a cold compiler cache), and its own build would push the run past 90 minutes. Run it with:" \
    "./scripts/build.sh tsan && ctest --test-dir build-tsan -L threads" >&2
  exit 0
fi
"$root/scripts/build.sh" tsan
done_step "ThreadSanitizer build"
TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/tsan_suppressions.txt" \
  ctest --test-dir "$root/build-tsan" -L threads --output-on-failure -j 2
done_step "tests under ThreadSanitizer passed"
