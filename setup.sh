#!/usr/bin/env bash
# stepbench set-up: installs the Debian packages the project needs (only
# those missing), configures and builds, then runs what was asked for.
#
#   ./setup.sh           install dependencies and build
#   ./setup.sh main      ... then run the default suite and write its report (reports/default)
#   ./setup.sh test      ... then run the tests (CTest, the valgrind memcheck label included)
#   ./setup.sh sanitize  build with ASan + UBSan in build-sanitize and run CTest there
#   ./setup.sh fuzz      build the loader fuzzers with clang in build-fuzz and fuzz each
#                        for FUZZ_SECONDS (default 60); a crash fails with its input's path
#
# Idempotent: with everything present it installs nothing and the build is
# incremental. BUILD_DIR (default: build) chooses the build directory of
# build, main and test; STEPBENCH_REQUIRE_ENGINES=ON (what .ci/run sets)
# makes a missing engine, Rust toolchain or test tool a configure error
# instead of a "left out" line. Each step prints how long it took.
set -euo pipefail

cd "$(dirname "$0")"
BUILD_DIR=${BUILD_DIR:-build}
MODE=${1:-build}
REQUIRE=${STEPBENCH_REQUIRE_ENGINES:-OFF}

# took WHAT START: one line on stderr, "setup.sh: WHAT took 2 min 05 s".
took() {
  local s=$((SECONDS - $2))
  printf 'setup.sh: %s took %d min %02d s\n' "$1" $((s / 60)) $((s % 60)) >&2
}

case "$MODE" in
  build|main|test|sanitize|fuzz) ;;
  -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
  *) echo "setup.sh: unknown mode \"$MODE\" (expected build, main, test, sanitize or fuzz)" >&2; exit 2 ;;
esac

# Every package comes from Debian 12 (DESIGN.md §8).
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libjansson-dev                       # scene JSON
  libbullet-dev libode-dev libbox2d-dev # the engines
  libchipmunk-dev libmujoco-dev libqhull-dev libsimbody-dev libfcl-dev
  libccd-dev libeigen3-dev             # mesh leaves, reference solvers
  libtinyobjloader-dev                 # OBJ meshes
  libbenchmark-dev libgtest-dev        # benchmarks, tests
  python3-venv                         # the reports' virtual environment
  valgrind                             # the memcheck tests
  slurmctld slurmd slurm-client munge  # the Slurm test: a one-node cluster on loopback
  clang libclang-rt-14-dev             # libFuzzer (setup.sh fuzz); libclang for joltc-sys's bindgen
)

start=$SECONDS
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup.sh: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
  took "installing ${#missing[@]} Debian packages" "$start"
fi

# Reports: matplotlib in a virtual environment of Debian's python3 (the
# machine's default python3 may be another one).
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import matplotlib" 2>/dev/null; then
  echo "setup.sh: making the reports' virtual environment (.venv)" >&2
  start=$SECONDS
  /usr/bin/python3 -m venv .venv >&2
  .venv/bin/pip install -q --disable-pip-version-check "matplotlib==3.11.2" >&2
  took "the virtual environment" "$start"
fi

case "$MODE" in
  sanitize)
    # Plugins stay loaded in this build so leak reports can name their
    # frames; handle_segv=0 lets the crash tests see their plugin's SIGSEGV.
    # The Rust plugins stay out: their code is not instrumented, and the
    # plain build's tests already run them.
    start=$SECONDS
    cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTEPBENCH_SANITIZE=ON \
          -DSTEPBENCH_BENCHMARKS=OFF -DSTEPBENCH_RUST_PLUGINS=OFF -DSTEPBENCH_REQUIRE_ENGINES="$REQUIRE" >&2
    cmake --build build-sanitize -j 2 >&2
    took "the sanitizer build" "$start"
    start=$SECONDS
    # The Slurm test runs once, in the plain build: it checks scripts, not memory.
    ASAN_OPTIONS=handle_segv=0:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir build-sanitize --output-on-failure -j 2 -LE slurm
    took "the sanitizer build's tests" "$start"
    exit 0 ;;
  fuzz)
    CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DSTEPBENCH_FUZZ=ON -DSTEPBENCH_BENCHMARKS=OFF -DSTEPBENCH_REQUIRE_ENGINES="$REQUIRE" >&2
    cmake --build build-fuzz -j 2 --target fuzz_scene_loader fuzz_suite_loader >&2
    seconds=${FUZZ_SECONDS:-60}
    mkdir -p build-fuzz/artifacts
    for target in scene suite; do
      if [ "$target" = scene ]; then seeds=(benchmarks/scenes tests/scenes tests/fuzz/regressions/scene)
      else seeds=(benchmarks/suites tests/fuzz/regressions/suite); fi
      corpus=$(mktemp -d)  # new inputs go here, not into the source tree
      echo "setup.sh: fuzzing the $target loader for $seconds s" >&2
      # Scenes are held to 256 MiB so a huge generator is refused, not an out-of-memory "crash".
      if ! STEPBENCH_MEMORY_LIMIT=268435456 "build-fuzz/bin/fuzz_${target}_loader" "$corpus" "${seeds[@]}" \
             -dict=tests/fuzz/scene.dict -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 \
             -malloc_limit_mb=1024 -artifact_prefix="build-fuzz/artifacts/$target-" -print_final_stats=1 \
             > "build-fuzz/fuzz_$target.log" 2>&1; then
        tail -40 "build-fuzz/fuzz_$target.log" >&2
        echo "setup.sh: the $target loader fuzzer found a crash: $(ls -t build-fuzz/artifacts/$target-* | head -1);" \
             "copy it into tests/fuzz/regressions/$target/ and fix it" >&2
        rm -rf "$corpus"
        exit 1
      fi
      grep -E "stat::number_of_executed_units|stat::new_units_added" "build-fuzz/fuzz_$target.log" >&2 || true
      rm -rf "$corpus"
    done
    exit 0 ;;
esac

start=$SECONDS
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTEPBENCH_REQUIRE_ENGINES="$REQUIRE" >&2
cmake --build "$BUILD_DIR" -j 2 >&2
took "configuring and building $BUILD_DIR (C, C++ and cargo)" "$start"

start=$SECONDS
case "$MODE" in
  main)
    "$BUILD_DIR/bin/stepbench" run default --out "$BUILD_DIR/default.jsonl"
    "$BUILD_DIR/bin/stepbench" report "$BUILD_DIR/default.jsonl" -o reports/default
    took "the default suite and its report" "$start" ;;
  test)
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j 2
    took "the tests" "$start" ;;
esac
