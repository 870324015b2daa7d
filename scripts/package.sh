#!/usr/bin/env bash
# The Debian package from a configured and built tree (cmake/package.cmake):
#   scripts/package.sh BUILD      → BUILD/package/xanim_<version>_amd64.deb (its path on stdout)
# The build must be complete (`cmake --build BUILD`: the program, its image module, the man page
# and the completion).
set -euo pipefail
build="${1:?usage: scripts/package.sh BUILD}"
rm -f "$build"/package/xanim_*_amd64.deb
cpack --config "$build/CPackConfig.cmake" -G DEB > "$build/package.log" 2>&1 || {
  cat "$build/package.log" >&2
  exit 1
}
ls "$build"/package/xanim_*_amd64.deb
