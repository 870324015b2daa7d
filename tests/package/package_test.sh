#!/usr/bin/env bash
# CTest `Package` (tests/package/CMakeLists.txt), on the build CI already made:
#   tests/package/package_test.sh SOURCE BUILD
# 1. scripts/package.sh makes the Debian package; its name, Version, Depends and Suggests are
#    checked and lintian reports no error (its warnings are printed).
# 2. The Dockerfile's one RUN line (scripts/install-package.sh) installs it, as written, into a
#    fresh chroot-like root (XANIM_INSTALL_ROOT): what the container image is made by.
# 3. With the checkout and the build folder hidden (a private mount namespace puts empty folders
#    over them), the installed xanim runs the README's uses: --version with the libraries' runtime
#    versions, bundled scenes by name, a preview movie, timeline and page, the CI check recipe, a
#    farm folder whose tasks and assembly run as Slurm would run them, the GNU parallel recipe,
#    and the README's GitHub Actions and GitLab CI jobs (their shell steps as written: a pass, a
#    regression and a missing reference). The bash completion offers every verb and flag --help
#    lists; the man page names every verb.
# 4. dpkg removes it and leaves nothing behind.
set -euo pipefail
source_dir="$(cd "$1" && pwd)"
build="$(cd "$2" && pwd)"
work="$(mktemp -d /tmp/xanim-package.XXXXXX)"
trap 'rm -rf "$work"' EXIT
fail() {
  echo "package test: FAILED: $*" >&2
  exit 1
}
step() { echo "== $* (at ${SECONDS} s)"; }

# --- 1. the package ---------------------------------------------------------------------------------
step "the package"
deb="$("$source_dir/scripts/package.sh" "$build")"
name="$(basename "$deb")"
version_line="$("$build/app/xanim" --version | head -n 1)"  # xanim 0.1.0 (git …)
version="$(awk '{print $2}' <<< "$version_line")"
[[ "$name" == "xanim_${version}_amd64.deb" ]] || fail "the package is $name, --version says $version"
field() { dpkg-deb --field "$deb" "$1"; }
[[ "$(field Version)" == "$version" ]] || fail "Version is $(field Version), --version $version"
depends="$(field Depends)"
for want in libembree3 libopenimageio libopenexr libtbb libgif zlib1g libstdc++6 ffmpeg; do
  [[ ", $depends" == *", $want"* ]] || fail "Depends lacks $want: $depends"
done
# Runtime libraries only: no development, test or farm package.
if grep -Eq -- "-dev|gtest|assimp|chromium|slurm|clang" <<< "$depends"; then
  fail "Depends names a build or test package: $depends"
fi
[[ "$(field Suggests)" == "slurm-client, chromium" ]] || fail "Suggests is $(field Suggests)"
echo "package: $name, $(stat -c %s "$deb") bytes, Installed-Size $(field Installed-Size) KiB"
echo "Depends: $depends"
if command -v lintian > /dev/null; then
  lintian --tag-display-limit 0 "$deb" > "$work/lintian.log" 2>&1 || true
  cat "$work/lintian.log"
  if grep -q "^E: " "$work/lintian.log"; then fail "lintian reports errors"; fi
  echo "lintian: $(grep -c "^W: " "$work/lintian.log" || true) warnings, no error"
else
  fail "lintian is not installed (scripts/bootstrap.sh installs it)"
fi

# --- 2. the Dockerfile's install, into a fresh root ----------------------------------------------
step "install with the Dockerfile's steps"
dockerfile="$source_dir/Dockerfile"
[[ "$(grep -E '^FROM ' "$dockerfile")" == "FROM debian:12-slim" ]] || fail "the Dockerfile is not FROM debian:12-slim"
other="$(grep -Ev '^(#|$|FROM |ARG |COPY |RUN |WORKDIR |ENTRYPOINT )' "$dockerfile" || true)"
[[ -z "$other" ]] || fail "the Dockerfile does more than copy and run the install script: $other"
[[ "$(grep -c '^RUN ' "$dockerfile")" == 1 && "$(grep -c '^COPY ' "$dockerfile")" == 1 ]] ||
  fail "the Dockerfile has more than one COPY or RUN"
# COPY: every source (${BUILD} is the build folder) into the destination, staged under $work.
read -ra copy <<< "$(sed -n 's/^COPY //p' "$dockerfile")"
destination="${copy[-1]%/}"
stage="$work/stage"
mkdir -p "$stage$destination"
for source in "${copy[@]:0:${#copy[@]}-1}"; do
  source="${source//\$\{BUILD\}/$build}"
  [[ "$source" == /* ]] || source="$source_dir/$source"
  # shellcheck disable=SC2086  # the source is a glob, as COPY reads it
  cp $source "$stage$destination/" || fail "COPY $source: no such file"
done
run_line="$(sed -n 's/^RUN //p' "$dockerfile")"
[[ "$run_line" == *install-package.sh* ]] || fail "the RUN line is not scripts/install-package.sh: $run_line"
root="$work/root"
mkdir "$root"
install_start=$SECONDS
(cd "$stage" && XANIM_INSTALL_ROOT="$root" bash -euo pipefail -c "${run_line//$destination/$stage$destination}")
install_s=$((SECONDS - install_start))
[[ ! -e "$stage$destination" ]] || fail "the RUN line left $destination behind"
for f in usr/bin/xanim usr/lib/xanim/modules/libxanim_oiio.so usr/share/xanim/scenes/spaceport/scene.json \
  usr/share/xanim/scenes/spaceport/spaceport.x usr/share/doc/xanim/README.md \
  usr/share/doc/xanim/copyright usr/share/doc/xanim/LICENSE usr/share/man/man1/xanim.1.gz \
  usr/share/bash-completion/completions/xanim; do
  [[ -f "$root/$f" ]] || fail "the package did not install /$f"
done
[[ ! -e "$root/usr/share/xanim/scenes/tiny" ]] || fail "tiny (the corpus's model) was installed"
if readelf -d "$root/usr/bin/xanim" | grep -Eq "RPATH|RUNPATH"; then fail "xanim has an RPATH"; fi

# --- 3. the uses, with the checkout and the build hidden ----------------------------------------
# What the uses need from the checkout, taken before it is hidden.
readme="$source_dir/README.md"
recipe() {  # the fenced block after <!-- recipe: NAME -->
  awk -v name="$1" '$0 == "<!-- recipe: " name " -->" {on = 1; next}
    on && /^```/ {if (inside) exit; inside = 1; next} on && inside {print}' "$readme"
}
for r in ci-check gnu-parallel github-actions gitlab-ci; do
  recipe "$r" > "$work/$r.recipe"
  [[ -s "$work/$r.recipe" ]] || fail "the README lost its $r recipe"
done
grep -q "ci/$name" "$work/github-actions.recipe" || fail "the GitHub job installs another package than $name"
grep -q "ci/$name" "$work/gitlab-ci.recipe" || fail "the GitLab job installs another package than $name"
cp "$deb" "$work/$name"
cp "$source_dir/tests/package/installed_uses.sh" "$work/"
hide=("$source_dir")
[[ "$build/" == "$source_dir/"* ]] || hide+=("$build")
step "the uses of the installed program (hidden: ${hide[*]})"
export XANIM_TEST_ROOT="$root" XANIM_TEST_WORK="$work" XANIM_TEST_VERSION="$version" \
  XANIM_TEST_VERSION_LINE="$version_line" XANIM_TEST_PACKAGE="$name"
unset XANIM_IMAGE_MODULE
cd "$work"
mounts=""
for h in "${hide[@]}"; do mounts+="mount -t tmpfs -o size=1m xanim-hidden '$h' && "; done
uses_start=$SECONDS
unshare --mount --propagation private bash -c "${mounts}cd '$work' && exec bash '$work/installed_uses.sh'" ||
  fail "the installed program's uses (above)"
uses_s=$((SECONDS - uses_start))
first_render_ms="$(cat "$work/first_render_ms")"

# --- 4. uninstall ----------------------------------------------------------------------------------
step "uninstall"
dpkg --root="$root" --purge xanim > "$work/purge.log" 2>&1 || { cat "$work/purge.log"; fail "dpkg --purge"; }
left="$(cd "$root" && find . -mindepth 1 -not -path './var' -not -path './var/*' | head)"
[[ -z "$left" ]] || fail "files left after removing the package: $left"
if ls "$root/var/lib/dpkg/info/xanim."* > /dev/null 2>&1; then fail "dpkg still lists xanim's files"; fi
echo "package test: install ${install_s} s, first render ${first_render_ms} ms after it, uses ${uses_s} s, all ${SECONDS} s"
