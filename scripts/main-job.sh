#!/usr/bin/env bash
# The main job of the README's first command, given the built xanim binary.
set -euo pipefail
xanim="$1"
"$xanim" demo
