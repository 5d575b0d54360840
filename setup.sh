#!/usr/bin/env bash
# stepbench set-up: installs the Debian packages the project needs (only
# those missing), configures and builds, then runs what was asked for.
#
#   ./setup.sh          install dependencies and build
#   ./setup.sh main     ... then run the default suite and write its report (reports/default)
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
  python3-venv                         # the reports' virtual environment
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

# Reports: matplotlib in a virtual environment of Debian's python3 (the
# machine's default python3 may be another one).
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c "import matplotlib" 2>/dev/null; then
  echo "setup.sh: making the reports' virtual environment (.venv)" >&2
  /usr/bin/python3 -m venv .venv >&2
  .venv/bin/pip install -q --disable-pip-version-check "matplotlib==3.11.2" >&2
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$BUILD_DIR" -j 2 >&2

case "$MODE" in
  main)
    "$BUILD_DIR/bin/stepbench" run default --out "$BUILD_DIR/default.jsonl"
    "$BUILD_DIR/bin/stepbench" report "$BUILD_DIR/default.jsonl" -o reports/default ;;
  test)
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j 2 ;;
esac
