#!/usr/bin/env bash
# The naming check (.clang-tidy) over every translation unit of the tree, tests included, using the
# compile database of a configured build (default build-test, as scripts/bootstrap.sh test makes).
# CI checks the libraries, the CLI and the benchmarks; run this before sending test changes.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-test}"
if [[ ! -f "$build/compile_commands.json" ]]; then
  echo "check-naming: no $build/compile_commands.json (configure a build first)" >&2
  exit 2
fi
exec run-clang-tidy-14 -p "$build" -j "$(nproc)" -quiet -clang-tidy-binary clang-tidy-14 \
  -checks='-*,readability-identifier-naming' "^$PWD/(anim|app|base|bench|render|scenes|tests)/"
