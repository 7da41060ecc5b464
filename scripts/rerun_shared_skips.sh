#!/usr/bin/env bash
# Reruns, with ../shared present, exactly the tests that skipped for lack of it in a run with
# STILLSLAM_SHARED_SKIPS_FILE=FILE (see tests/support/shared_data.hpp): one process per test
# suite, whose --gtest_filter names only those tests (so a suite's SetUpTestSuite still runs
# once), two processes at a time, each from its executable's folder as ctest runs it. Prints a
# failing process's output; exits 1 when any failed.
#
#   scripts/rerun_shared_skips.sh FILE
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: scripts/rerun_shared_skips.sh FILE" >&2
  exit 2
fi
file="$1"
if [ ! -s "$file" ]; then
  echo "rerun_shared_skips: no test skipped for lack of ../shared ($file is empty or absent)"
  exit 0
fi
jobs="${STILLSLAM_JOBS:-2}"
logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT

# "EXECUTABLE<TAB>SUITE<TAB>TEST" lines -> one "EXECUTABLE<TAB>SUITE.TEST:SUITE.TEST..." per suite.
if ! awk -F'\t' 'NF != 3 { print "rerun_shared_skips: '"$file"' line " NR " is not" \
    " EXECUTABLE<TAB>SUITE<TAB>TEST: " $0 > "/dev/stderr"; bad = 1 } END { exit bad }' "$file"; then
  exit 2
fi
mapfile -t groups < <(sort -u "$file" | awk -F'\t' '
  { key = $1 "\t" $2; filter[key] = (count[key]++ ? filter[key] ":" : "") $2 "." $3 }
  END { for (key in filter) { split(key, part, "\t"); print part[1] "\t" filter[key] } }' | sort)
tests="$(sort -u "$file" | wc -l)"
echo "rerun_shared_skips: rerunning with ../shared the $tests tests that skipped without it" \
  "(${#groups[@]} suites, $jobs at a time)"

run_group() {
  local index="$1" executable="$2" filter="$3"
  local log="$logs/$index.log"
  if (cd "$(dirname "$executable")" && timeout 3000 "$executable" --gtest_filter="$filter") \
    >"$log" 2>&1; then
    echo "rerun_shared_skips: passed: $(basename "$executable") $filter"
    grep -E '^\[  SKIPPED \] .*\([0-9]+ ms\)' "$log" || true
  else
    echo "rerun_shared_skips: FAILED: $(basename "$executable") $filter"
    cat "$log"
    return 1
  fi
}

failed=0
running=0
for index in "${!groups[@]}"; do
  IFS=$'\t' read -r executable filter <<<"${groups[$index]}"
  run_group "$index" "$executable" "$filter" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while ((running > 0)); do
  wait -n || failed=1
  running=$((running - 1))
done
if ((failed)); then
  echo "rerun_shared_skips: some reruns FAILED (output above)" >&2
  exit 1
fi
echo "rerun_shared_skips: all $tests passed (any that skipped again, for another reason, are listed above)"
