#!/usr/bin/env bash
# The README's two set-up commands, for a fresh Debian 12 machine (run as root):
#   scripts/bootstrap.sh run    install what is missing, build, run the main job
#   scripts/bootstrap.sh test   install what is missing, build, run every test
# Both are idempotent: installed packages are skipped and the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-}"
case "$mode" in
  run|test) ;;
  *) echo "usage: scripts/bootstrap.sh run|test" >&2; exit 2 ;;
esac

packages=(
  cmake ninja-build g++ pkg-config
  libglm-dev libtbb-dev zlib1g-dev libcli11-dev nlohmann-json3-dev
  libembree-dev libopenimageio-dev libopenexr-dev openimageio-tools fonts-dejavu-core
  libgif-dev                   # preview GIFs (render/gif_encoder)
  ffmpeg                       # preview MP4s (render/mp4_writer runs it; tests read with ffprobe)
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev  # the libFuzzer target of the .X loader (tests only)
  clang-tidy-14                # the naming check (.clang-tidy; tests only)
  libassimp-dev                # reads back every .X we write (tests/anim/xfile), the .X bench baseline
  chromium                     # headless, drives the behaviour page's browser tests (tests only)
  parallel                     # GNU parallel: the README's farm recipe is run by a test
  lintian                      # the package test: the Debian package has no lintian error (tests only)
  qemu-user                    # runs the renderer's tests on emulated CPUs (its per-ISA clones)
  # A private Slurm cluster for the farm tests (tests/scenes/farm/slurm_cluster.h): the daemons,
  # the client programs, and slurmdbd on MariaDB so that sacct answers (tests only).
  slurm-wlm slurm-client munge slurmdbd mariadb-server
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc)"

if [[ "$mode" == run ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DXANIM_BUILD_TESTS=OFF -DXANIM_BUILD_BENCH=OFF
  cmake --build build -j "$jobs" --target xanim
  exec scripts/main-job.sh build/app/xanim
fi

# test: the full suite with warnings as errors, then the anim tests again under ASan + UBSan.
cmake -S . -B build-test -G Ninja -DCMAKE_BUILD_TYPE=Release -DXANIM_WERROR=ON
cmake --build build-test -j "$jobs"
# Every skip is listed with its reason after the run, failed or not (scripts/test-skips.sh). The
# tests of the shared .X corpus skip only when the build was configured without it: while it is
# present they fail instead (tests/support/corpus.h).
ctest_status=0
ctest --test-dir build-test --output-on-failure -j "$jobs" || ctest_status=$?
scripts/test-skips.sh build-test
((ctest_status == 0)) || exit "$ctest_status"

# The naming style (.clang-tidy: readability-identifier-naming only, WarningsAsErrors), over the
# libraries', the CLI's, the benchmarks' and the test-support library's translation units (every
# header they include is checked too); third-party headers are outside the config's
# HeaderFilterRegex. The test suites' own .cpp files are left out here: on two cores they double
# the check to 8 minutes. `scripts/check-naming.sh` checks the whole tree.
tidy_start=$SECONDS
run-clang-tidy-14 -p build-test -j "$jobs" -quiet -clang-tidy-binary clang-tidy-14 \
  -checks='-*,readability-identifier-naming' \
  "^$PWD/(anim|app|base|bench|render|scenes|tests/support)/" > build-test/clang-tidy.log 2>&1 || {
  grep -E "(warning|error):" build-test/clang-tidy.log | sort -u >&2
  echo "bootstrap: the naming check failed (build-test/clang-tidy.log)" >&2
  exit 1
}
echo "bootstrap: naming check clean in $((SECONDS - tidy_start)) s"

# With the Makefile generator, so every CI run builds with both generators. Only the folders of
# the `anim` tests are built (each folder's Makefile `all`: the animation system, the .X loader and
# their tests, with what they depend on; the fuzz replays): the rest was built and tested above,
# and building it again under ASan cost minutes of CI. Every `anim` test of the full build must
# be here too, so a test folder missing from the list fails the run instead of vanishing.
cmake -S . -B build-asan -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=Debug -DXANIM_WERROR=ON -DXANIM_SANITIZE=ON \
  -DXANIM_BUILD_RENDER=OFF -DXANIM_BUILD_BENCH=OFF
for dir in tests/anim tests/anim/xfile; do
  make -C "build-asan/$dir" -j "$jobs"
done
# Of the fuzz folder only the g++ side: the replays and their seeds. Its clang side (the libFuzzer
# binaries, which compile anim/ and anim/xfile/ again with ASan of their own) is the full build's
# one to the byte, so xfile_fuzz_regressions_asan ran there and is left out below.
make -C build-asan/tests/anim/xfile/fuzz -j "$jobs" xanim_xfile_fuzz_replay \
  xanim_xfile_fuzz_seed_corpus xanim_compressed_fuzz_replay xanim_compressed_fuzz_seed_corpus
anim_tests() { ctest --test-dir "$1" -N -L anim | sed -n 's/^Total Tests: //p'; }
if [[ "$(anim_tests build-asan)" != "$(anim_tests build-test)" ]]; then
  echo "bootstrap: the ASan build has $(anim_tests build-asan) anim tests, the full build" \
    "$(anim_tests build-test): add the missing test folder to the ASan stage" >&2
  exit 1
fi
ctest_status=0
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure --no-tests=error -j "$jobs" -L anim \
    -E '^xfile_fuzz_regressions_asan$' ||
  ctest_status=$?
scripts/test-skips.sh build-asan
((ctest_status == 0)) || exit "$ctest_status"
