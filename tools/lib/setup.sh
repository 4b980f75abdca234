# Shared by tools/demo and tools/test: install what is missing (Debian 12), then configure
# and build into $BUILD_DIR (default build/, Release). Sourced, not run.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
BUILD_TYPE="${BUILD_TYPE:-Release}"
CMAKE_EXTRA_ARGS="${CMAKE_EXTRA_ARGS:-}"

# What the renderer needs to build, on a minimal Debian 12 (apt and nothing else):
# tools/check-fresh proves the list complete there.
BUILD_PACKAGES=(
  ca-certificates cmake ninja-build g++ pkg-config
  libembree-dev libopenimageio-dev libopenexr-dev libopencolorio-dev libcgal-dev libtbb-dev
  nlohmann-json3-dev libcli11-dev
)
# What the tests and benchmarks add (tools/test only): GoogleTest, Google Benchmark, Python
# for the CLI tests, clang's libFuzzer for the short fuzzing runs, mount(8) for the output
# tests that fill a small tmpfs (a minimal Debian root lacks it), clang-format for the
# format check (tools/format --check), oiiotool (openimageio-tools, with Qt 5) as the deep
# output tests' independent reader and flattener.
TEST_PACKAGES=(
  libgtest-dev libbenchmark-dev python3 python3-pip python3-venv clang libclang-rt-14-dev mount
  clang-format openimageio-tools
)

say() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

# Installs those of the given Debian packages that are missing.
install_missing_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]} == 0)); then return 0; fi
  say "installing ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

install_python_test_packages() {
  # The CLI and schema tests run under pytest with jsonschema.
  if ! python3 -c "import pytest, jsonschema" 2>/dev/null; then
    say "installing pytest and jsonschema (pip)"
    python3 -m pip install -q pytest jsonschema 2>/dev/null ||
      python3 -m pip install -q --break-system-packages pytest jsonschema
  fi
}

# configure_and_build [TARGET...]: configures $BUILD_DIR and builds the targets (all if none).
configure_and_build() {
  say "configuring $BUILD_TYPE build in $BUILD_DIR"
  # shellcheck disable=SC2086
  cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" $CMAKE_EXTRA_ARGS >/dev/null
  say "building${1:+ $*}"
  local targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build "$BUILD_DIR" -j "$(nproc)" "${targets[@]}"
}
