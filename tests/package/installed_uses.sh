#!/usr/bin/env bash
# Run by package_test.sh in a private mount namespace where the checkout and the build folder
# are empty: the README's uses with the installed xanim alone (XANIM_TEST_ROOT/usr/bin/xanim).
set -euo pipefail
root="$XANIM_TEST_ROOT"
work="$XANIM_TEST_WORK"
export PATH="$root/usr/bin:$PATH"
scenes="$root/usr/share/xanim/scenes"
vs="${XANIM_TEST_VERSION_LINE#xanim }"  # the version string every output records
fail() {
  echo "installed uses: FAILED: $*" >&2
  exit 1
}
step() { echo "-- $*"; }
quiet() {
  local status=0
  "$@" > "$work/log" 2>&1 || status=$?
  ((status == 0)) || { cat "$work/log" >&2; fail "$* exited $status"; }
}
cd "$work"
[[ "$(command -v xanim)" == "$root/usr/bin/xanim" ]] || fail "xanim is $(command -v xanim)"

step "--version: the version and the libraries it runs with"
version_text="$(xanim --version)"
echo "$version_text"
[[ "$(head -n 1 <<< "$version_text")" == "$XANIM_TEST_VERSION_LINE" ]] || fail "--version: $version_text"
for library in "Embree 3." "OpenEXR 3." "OpenImageIO 2." "TBB 20"; do
  grep -q "^$library" <<< "$version_text" || fail "--version names no $library: $version_text"
done

step "the first render: a bundled scene by name, a PNG (the image module) and an MP4 (ffmpeg)"
start_ns="$(date +%s%N)"
quiet xanim render spaceport --size 32x18 --spp 1 --frames 0-1 --quiet --out first/s.####.exr \
  --png --preview first/s.mp4
echo "$(( ($(date +%s%N) - start_ns) / 1000000 ))" > "$work/first_render_ms"
for f in first/s.0000.exr first/s.0001.exr first/s.0001.png first/s.mp4 first/timeline.json; do
  [[ -s "$f" ]] || fail "render spaceport wrote no $f"
done
[[ "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
  -of default=nw=1:nk=1 first/s.mp4)" == 2 ]] || fail "the MP4 does not hold 2 frames"
iinfo -v first/s.0000.exr | grep -Fq "software: \"xanim $vs\"" ||
  fail "the EXR's software is not xanim $vs: $(iinfo -v first/s.0000.exr | grep software)"
grep -Fq "\"xanim\": \"$vs\"" first/timeline.json || fail "timeline.json records no version"

step "a preview movie of an export (README: render --set --turntable --preview)"
quiet xanim render "$scenes/priority/priority.x" --set Low --turntable 360 --size 32x18 \
  --spp 1 --duration 0.2 --out walk/walk.####.exr --preview walk/walk.mp4
[[ -s walk/walk.mp4 && -s walk/walk.0005.exr ]] || fail "the preview use wrote no movie"

step "documenting an animation: timeline --plot, a contact sheet, a behaviour page"
quiet xanim timeline sequencer --plot sequencer.svg
grep -q "<svg" sequencer.svg || fail "timeline --plot wrote no SVG"
xanim timeline sequencer --json --frames 0-1 | grep -Fq "\"xanim\": \"$vs\"" ||
  fail "timeline --json records no version"
quiet xanim render callbacks --size 32x18 --spp 1 --frames 0-3 --quiet --out cb/c.####.exr \
  --contact-sheet callbacks.png
[[ -s callbacks.png ]] || fail "no contact sheet"
quiet xanim page pingpong -o page --size 32x18 --spp 1 --frames 0-3 --quiet
grep -Fq "xanim $vs" page/index.html || fail "the page does not say which xanim wrote it"

step "the README's CI check recipe"
mkdir recipe && cp "$scenes/pingpong/scene.json" "$scenes/pingpong/pingpong.x" recipe/
sed -e 's/--size 160x90 --spp 4/--size 32x18 --spp 1 --frames 0-3/' "$work/ci-check.recipe" > recipe/recipe.sh
(cd recipe && quiet bash -euo pipefail recipe.sh)
[[ -s recipe/ci/refs/recipe.0003.exr && -s recipe/check.xml ]] || fail "the CI recipe wrote no references or JUnit"
grep -Fq "\"xanim\": \"$vs\"" recipe/ci/refs/check.json || fail "check.json records no version"
# References of another version: a note, not a failure.
sed -i "s/\"xanim\": \"[^\"]*\"/\"xanim\": \"0.0.1 (git 000000000000)\"/" recipe/ci/refs/check.json
(cd recipe && xanim check scene.json --refs ci/refs > ../log 2>&1) || { cat log; fail "check failed on another version's references"; }
grep -Fq "were made by xanim 0.0.1 (git 000000000000), this is xanim $vs" log || { cat log; fail "no note of the other version"; }

step "a farm folder: the tasks and the assembly as Slurm runs them"
quiet xanim farm slurm pingpong --chunk 4 --frames 0-7 --size 32x18 --spp 1 \
  --out "$work/farm/f.####.exr" --write-only "$work/farm/job"
grep -Fq "exec $root/usr/bin/xanim render" farm/job/render.sbatch || grep -Fq "exec '$root/usr/bin/xanim' render" farm/job/render.sbatch ||
  fail "the farm's tasks do not run the installed xanim: $(grep exec farm/job/render.sbatch)"
for task in 0 1; do SLURM_ARRAY_TASK_ID=$task quiet bash farm/job/render.sbatch; done
quiet bash farm/job/assemble.sbatch
quiet xanim render pingpong --frames 0-7 --size 32x18 --spp 1 --quiet --out "$work/single/f.####.exr"
cmp farm/f.0006.exr single/f.0006.exr || fail "a farm frame differs from a single run's"
cmp farm/timeline.json single/timeline.json || fail "the farm's timeline.json differs from a single run's"

if command -v parallel > /dev/null; then
  step "the README's GNU parallel recipe, on this machine"
  mkdir par
  sed -e 's/--sshlogin :,2\/render1,2\/render2/--sshlogin :/' \
    -e 's/scene.json/pingpong --size 32x18 --spp 1/g' "$work/gnu-parallel.recipe" > par/recipe.sh
  (cd par && quiet bash -euo pipefail recipe.sh)
  [[ -s par/shot/frame.0063.exr && -s par/shot/shot.mp4 ]] || fail "the parallel recipe's frames or movie are missing"
fi

# --- the README's CI jobs: their shell steps as written -------------------------------------------
# The block of each `run: |` (GitHub) in order, indentation removed.
github_blocks() {
  awk -v want="$1" '
    on { match($0, /^ */); if ($0 !~ /^ *$/ && RLENGTH <= indent) on = 0; else { if (n == want) print substr($0, indent + 3) } }
    /^ *run: \|$/ { match($0, /^ */); indent = RLENGTH; on = 1; n++ }' "$work/github-actions.recipe"
}
# The items of GitLab's `script:` in order ("- cmd" or a "- |" block), indentation removed.
gitlab_item() {
  awk -v want="$1" '
    /^  script:$/ { on = 1; next }
    on && /^  [a-z_]+:/ { on = 0 }
    on && /^    - / { n++; block = ($0 == "    - |"); if (!block && n == want) print substr($0, 7); next }
    on && block && n == want { print substr($0, 7) }' "$work/gitlab-ci.recipe"
}
job_dir() {  # a repository with references, the package beside them
  rm -rf "$work/$1" && mkdir -p "$work/$1/ci"
  cp "$scenes/pingpong/scene.json" "$scenes/pingpong/pingpong.x" "$work/$1/"
  cp "$work/$XANIM_TEST_PACKAGE" "$work/$1/ci/"
  (cd "$work/$1" && quiet xanim check scene.json --refs ci/refs --size 32x18 --spp 1 --frames 0-3 --update)
}
# The install step: `apt-get update` needs the network and the real install changes this system,
# so the install line runs as written but with --simulate (apt resolves the package and its
# dependencies from this system); the files are those the Dockerfile's steps installed.
install_step() {
  local dir="$1" text="$2"
  [[ "$(sed -n 1p <<< "$text")" == "apt-get update" ]] || fail "$dir: the install step's first line is not apt-get update: $text"
  local line
  line="$(sed -n 2p <<< "$text")"
  [[ "$line" == "apt-get install -y --no-install-recommends ./ci/$XANIM_TEST_PACKAGE" ]] || fail "$dir: the install line is $line"
  (cd "$work/$dir" && quiet sh -e -c "${line/apt-get install/apt-get install --simulate}")
  grep -q "^Inst xanim" "$work/log" || { cat "$work/log"; fail "$dir: apt would not install the package"; }
}
# Runs the check step in three states: references that pass, a regression, a missing reference.
check_step() {
  local dir="$1" text="$2" regression="$3" not_compared="$4" status
  printf '%s\n' "$text" > "$work/$dir.step.sh"
  status=0 && (cd "$work/$dir" && sh -e "$work/$dir.step.sh" > "$work/$dir.log" 2>&1) || status=$?
  [[ $status == 0 ]] || { cat "$work/$dir.log"; fail "$dir: the check step exited $status on passing references"; }
  if grep -q "::error\|exit 3" "$work/$dir.log"; then fail "$dir: a passing check was annotated"; fi
  sed -i 's/"from": \[0, 30, -170\]/"from": [0, 34, -170]/' "$work/$dir/scene.json"
  status=0 && (cd "$work/$dir" && sh -e "$work/$dir.step.sh" > "$work/$dir.log" 2>&1) || status=$?
  [[ $status == 1 ]] || { cat "$work/$dir.log"; fail "$dir: the check step exited $status on a regression"; }
  [[ -z "$regression" ]] || grep -Fq "$regression" "$work/$dir.log" || fail "$dir: no regression annotation"
  for artifact in check/report.html check/png check.xml; do
    [[ -e "$work/$dir/$artifact" ]] || fail "$dir: the artifact $artifact is missing after a regression"
  done
  sed -i 's/"from": \[0, 34, -170\]/"from": [0, 30, -170]/' "$work/$dir/scene.json"
  rm "$work/$dir"/ci/refs/*.0002.exr
  status=0 && (cd "$work/$dir" && sh -e "$work/$dir.step.sh" > "$work/$dir.log" 2>&1) || status=$?
  [[ $status == 3 ]] || { cat "$work/$dir.log"; fail "$dir: the check step exited $status on a missing reference"; }
  grep -Fq "$not_compared" "$work/$dir.log" || { cat "$work/$dir.log"; fail "$dir: exit 3 is not surfaced"; }
  [[ -s "$work/$dir/check/report.html" && -s "$work/$dir/check.xml" ]] || fail "$dir: no report or JUnit after exit 3"
}

step "the README's GitHub Actions job"
job_dir github
[[ "$(grep -c '^ *run: |$' "$work/github-actions.recipe")" == 2 ]] || fail "the GitHub job has not two run steps"
grep -q "if: always()" "$work/github-actions.recipe" || fail "the GitHub job does not always keep the report"
install_step github "$(github_blocks 1)"
check_step github "$(github_blocks 2)" "::error title=xanim check: regression::" \
  "::error title=xanim check: not compared (exit 3)::"

step "the README's GitLab CI job"
job_dir gitlab
grep -q "exit_codes: \[3\]" "$work/gitlab-ci.recipe" || fail "the GitLab job does not mark exit 3 apart"
grep -q "junit: check.xml" "$work/gitlab-ci.recipe" || fail "the GitLab job does not report the JUnit file"
grep -q "when: always" "$work/gitlab-ci.recipe" || fail "the GitLab job does not always keep the report"
install_step gitlab "$(gitlab_item 1; gitlab_item 2)"
check_step gitlab "$(gitlab_item 3)" "" "xanim check: exit 3"

# --- bash completion and the man page against --help --------------------------------------------
step "the bash completion offers every verb and flag --help lists"
# shellcheck disable=SC1091
source "$root/usr/share/bash-completion/completions/xanim"
complete_words() {  # the completions of the command line "$@" (the last word being typed)
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _xanim
  printf '%s\n' "${COMPREPLY[@]}"
}
help_commands() { xanim "$@" --help | awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1}'; }
help_flags() {
  xanim "$@" --help | awk '/^Options:/ {on = 1; next} /^[A-Z][a-z]*:/ {on = 0}
    on && /^  -/ {split($1, names, ","); for (i in names) print names[i]}'
}
checked=0
check_command() {  # the command path "$@" (may be empty)
  local flag sub offered
  for flag in $(help_flags "$@"); do
    offered="$(complete_words xanim "$@" "${flag:0:3}")"
    grep -qxF -- "$flag" <<< "$offered" || fail "completion of 'xanim $* ${flag:0:3}' lacks $flag"
    checked=$((checked + 1))
  done
  for sub in $(help_commands "$@"); do
    offered="$(complete_words xanim "$@" "")"
    grep -qxF -- "$sub" <<< "$offered" || fail "completion of 'xanim $* ' lacks the command $sub"
    check_command "$@" "$sub"
  done
}
check_command
((checked > 100)) || fail "only $checked flags checked: --help was not read"
[[ -z "$(complete_words xanim render --out "")" ]] || fail "a flag's value is not left to file completion"
[[ "$(complete_words xanim render --size 10 --spp 2 --pn)" == "--png" ]] || fail "flag values are taken for commands"
[[ "$(complete_words xanim farm st)" == "status" ]] || fail "farm's commands are not completed"
echo "completion: $checked flags and every command"

step "the man page"
man_page="$root/usr/share/man/man1/xanim.1.gz"
zcat "$man_page" > "$work/xanim.1"
for sub in $(help_commands); do
  grep -q "^\.SS \"xanim $sub" "$work/xanim.1" || fail "the man page has no section for $sub"
done
if command -v man > /dev/null; then
  MANWIDTH=80 man --warnings -l "$man_page" > "$work/man.txt" 2> "$work/man.err" || fail "man cannot read the page"
  [[ ! -s "$work/man.err" ]] || { cat "$work/man.err"; fail "man warns about the page"; }
  grep -q -- "--contact-sheet" "$work/man.txt" || fail "the man page lacks render's flags"
fi
echo "installed uses: all passed"
