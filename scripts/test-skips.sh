#!/usr/bin/env bash
# How many tests the last ctest run of a build folder skipped, and why:
#   scripts/test-skips.sh BUILD_DIR
# Reads BUILD_DIR/Testing/Temporary/LastTest.log, where ctest keeps every test's whole output,
# and counts
#   - GoogleTest skips ("[  SKIPPED ] Suite.Test (N ms)", the reason being the message printed
#     after "file:line: Skipped"), also inside the suites that run as one ctest test (golden,
#     the browser suites), which ctest itself lists as passed;
#   - ctest-level skips whose output says "SKIPPED: <reason>" (a test that cannot be built
#     here) or "xanim farm tests skipped: <reason>" (no private Slurm cluster here).
# Prints one line per reason with its count and the tests; exits 1 only when there is no log.
set -euo pipefail

build="${1:?usage: scripts/test-skips.sh BUILD_DIR}"
log="$build/Testing/Temporary/LastTest.log"
if [[ ! -f "$log" ]]; then
  echo "test-skips: no $log (has ctest run in $build?)" >&2
  exit 1
fi

awk -v build="$build" '
  function flush_block() {
    if (block != "" && !block_had_gtest_skip && ctest_reason != "") record(block, ctest_reason)
    block = ""; ctest_reason = ""; reason = ""; block_had_gtest_skip = 0; collecting = 0
  }
  function record(test, reason) {
    gsub(/^[ \t]+|[ \t]+$/, "", reason)
    if (reason == "") reason = "(no reason given)"
    if (!(reason in count)) order[++reasons] = reason
    count[reason]++
    names[reason] = names[reason] (count[reason] > 1 ? ", " : "") test
    total++
  }
  /^[0-9]+\/[0-9]+ Testing: / { flush_block(); block = $0; sub(/^[0-9]+\/[0-9]+ Testing: /, "", block); next }
  block == "" { next }
  /^<end of output>$/ { collecting = 0; next }
  # A skip message runs from "file:line: Skipped" to the next GoogleTest status line; it stays
  # the reason for the tests skipped after it without one of their own (a whole suite skipped
  # in SetUpTestSuite prints it once).
  /: Skipped$/ { collecting = 1; reason = ""; next }
  /^\[  SKIPPED \] .* \([0-9]+ ms\)$/ {
    test = $0
    sub(/^\[  SKIPPED \] /, "", test)
    sub(/ \([0-9]+ ms\)$/, "", test)
    record(test, reason)
    block_had_gtest_skip = 1; collecting = 0
    next
  }
  /^\[ *[A-Z=-]+ *\]/ { collecting = 0; next }
  collecting { reason = reason " " $0; next }
  /^SKIPPED: / && ctest_reason == "" { ctest_reason = $0; sub(/^SKIPPED: /, "", ctest_reason); next }
  /^xanim farm tests skipped: / && ctest_reason == "" {
    ctest_reason = $0; sub(/^xanim farm tests skipped: /, "", ctest_reason); next
  }
  END {
    flush_block()
    if (total == 0) { printf "test-skips: no test skipped in %s\n", build; exit 0 }
    printf "test-skips: %d test%s skipped in %s:\n", total, (total == 1 ? "" : "s"), build
    for (i = 1; i <= reasons; i++) {
      r = order[i]
      printf "  %d x %s\n      %s\n", count[r], r, names[r]
    }
  }
' "$log"
