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
# What the Python package needs besides (tools/demo and tools/test install it into .venv/):
# the venv module with pip, and Python's headers for its extension.
PYTHON_PACKAGES=(python3 python3-venv python3-dev)
# What the tests and benchmarks add (tools/test only): GoogleTest, Google Benchmark, Python
# for the CLI tests, clang's libFuzzer for the short fuzzing runs, mount(8) for the output
# tests that fill a small tmpfs (a minimal Debian root lacks it), clang-format for the
# format check (tools/format --check), oiiotool (openimageio-tools, with Qt 5) as the deep
# output tests' independent reader and flattener.
TEST_PACKAGES=(
  libgtest-dev libbenchmark-dev python3 python3-pip python3-venv python3-dev clang libclang-rt-14-dev mount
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

# The module a pip package is imported as (to see whether it is installed).
python_module_of() {
  case "$1" in
    pyyaml) echo yaml ;;
    "dask[distributed]") echo distributed ;;
    flip-evaluator) echo flip_evaluator ;;
    *) echo "${1%%[<>=\[]*}" ;;
  esac
}

# What tools/test installs into .venv/ beside the package: pytest, and what conetrace.sweep
# uses (YAML specs, progress bars, the Dask backend, export to CSV and Parquet, plots, FLIP
# against a reference: optional for users, installed here so that its test runs).
VENV_TEST_PACKAGES=(pytest pyyaml tqdm "dask[distributed]" pandas pyarrow matplotlib flip-evaluator)

# install_python_package [PIP_PACKAGE...]: the conetrace package (pyproject.toml,
# tools/python/) into the project's virtual environment .venv/, with the given packages
# beside it (tools/test: pytest). Its build tools come from PyPI into the venv once; the
# package builds without pip's build isolation, so that scikit-build-core's build directory
# (build/python/: the libraries and the extension only) stays valid between installs and a
# reinstall rebuilds what changed, through ccache where it is installed.
install_python_package() {
  local venv="$ROOT/.venv"
  if [ ! -x "$venv/bin/python" ]; then
    say "creating the virtual environment $venv"
    python3 -m venv "$venv"
  fi
  local wanted=("scikit-build-core>=0.10" "nanobind>=2.0" numpy "$@")
  local modules="scikit_build_core, nanobind, numpy" p
  for p in "$@"; do modules+=", $(python_module_of "$p")"; done
  if ! "$venv/bin/python" -c "import $modules" 2>/dev/null; then
    say "installing scikit-build-core, nanobind, numpy${1:+ and $*} into .venv (pip)"
    "$venv/bin/pip" install -q "${wanted[@]}"
  fi
  say "installing the conetrace package into .venv (build/python)"
  local launcher="${CMAKE_CXX_COMPILER_LAUNCHER:-}"
  if [ -z "$launcher" ] && command -v ccache >/dev/null; then launcher=ccache; fi
  CMAKE_CXX_COMPILER_LAUNCHER="$launcher" CMAKE_BUILD_PARALLEL_LEVEL="$(nproc)" \
    "$venv/bin/pip" install -q --no-build-isolation "$ROOT"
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
