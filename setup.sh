#!/usr/bin/env bash
# stepbench set-up: installs the Debian packages the project needs (only
# those missing), configures and builds, then runs what was asked for.
#
#   ./setup.sh          install dependencies and build
#   ./setup.sh main     ... then run the main job (the convergence tables)
#   ./setup.sh test     ... then run the tests (CTest)
#
# Idempotent: with everything present it installs nothing and the build is
# incremental. BUILD_DIR (default: build) chooses the build directory.
set -euo pipefail

cd "$(dirname "$0")"
BUILD_DIR=${BUILD_DIR:-build}
MODE=${1:-build}

case "$MODE" in
  build|main|test) ;;
  -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
  *) echo "setup.sh: unknown mode \"$MODE\" (expected build, main or test)" >&2; exit 2 ;;
esac

# Every package comes from Debian 12 (DESIGN.md §8).
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libjansson-dev                       # scene JSON
  libbullet-dev libode-dev libbox2d-dev # the engines
  libccd-dev libeigen3-dev             # mesh leaves, reference solvers
  libtinyobjloader-dev                 # OBJ meshes
  libbenchmark-dev libgtest-dev        # benchmarks, tests
)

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
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$BUILD_DIR" -j 2 >&2

case "$MODE" in
  main)
    "$BUILD_DIR/bin/stepbench" convergence benchmarks/scenes/spring_oscillator.json
    echo
    "$BUILD_DIR/bin/stepbench" convergence benchmarks/scenes/damped_oscillator.json ;;
  test)
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j 2 ;;
esac
