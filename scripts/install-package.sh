#!/usr/bin/env bash
# Installs the xanim Debian package with what it depends on. The Dockerfile runs exactly this,
# and so does the package test (tests/package/package_test.sh), on the Dockerfile's own RUN line:
#   scripts/install-package.sh xanim_0.1.0_amd64.deb
#       into this system (as root): the missing dependencies from apt, then dpkg -i
#   XANIM_INSTALL_ROOT=DIR scripts/install-package.sh xanim_0.1.0_amd64.deb
#       into DIR, a chroot-like root: its dpkg database starts as a copy of this system's, so this
#       system's libraries satisfy the dependencies and dpkg checks them as it would in a
#       container; `dpkg --root=DIR -r xanim` uninstalls it.
set -euo pipefail
if (($# != 1)) || [[ ! -f "$1" ]]; then
  echo "usage: [XANIM_INSTALL_ROOT=DIR] scripts/install-package.sh PACKAGE.deb" >&2
  exit 2
fi
deb="$1"
root="${XANIM_INSTALL_ROOT:-/}"

# The dependencies not installed yet (the first alternative of each), from apt.
missing=()
IFS=',' read -ra depends <<< "$(dpkg-deb --field "$deb" Depends)"
for dependency in "${depends[@]}"; do
  name="${dependency%%|*}"
  name="${name%%(*}"
  name="${name// /}"
  [[ -z "$name" ]] && continue
  if ! dpkg-query -W -f='${Status}' "$name" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$name")
  fi
done
if ((${#missing[@]})); then
  echo "install-package: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
  rm -rf /var/lib/apt/lists/*  # the container image keeps no package lists
fi

if [[ "$root" != / && ! -e "$root/var/lib/dpkg/status" ]]; then
  mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates"
  cp /var/lib/dpkg/status "$root/var/lib/dpkg/status"
  # Their file lists stay this system's (empty here: dpkg then knows they own nothing in DIR).
  for list in /var/lib/dpkg/info/*.list; do : > "$root/var/lib/dpkg/info/${list##*/}"; done
fi
dpkg --root="$root" --install "$deb"
