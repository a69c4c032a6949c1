#!/usr/bin/env bash
# Runs every test of sphrs: the Rust workspace in release mode (the physics tests simulate
# thousands of steps), then the Python package: it builds `sphrs` (crates/sph-py) into a
# virtualenv (target/pyvenv) and runs its pytest suite.
# Installs what is missing first; safe to run again. SPHRS_SKIP_PYTHON=1 skips the Python part;
# PYTHON=/path/to/python3 picks the interpreter for the virtualenv (≥ 3.10).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
  if [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
  else
    echo "scripts/test.sh: cargo not found; install Rust with https://rustup.rs (rustc ≥ 1.88)" >&2
    exit 1
  fi
fi

# Mesa prints an error on every device it opens when XDG_RUNTIME_DIR is unset (containers, CI).
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  export XDG_RUNTIME_DIR="$PWD/target/xdg-runtime"
  mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
fi

# --nocapture shows the figures each physics test measures. The GPU tests (crates/sph-gpu) use
# any adapter there is and say "skipped" without one (on Linux without a GPU: apt-get install
# mesa-vulkan-drivers); SPHRS_REQUIRE_GPU=1 makes that a failure.
cargo test --release --workspace -- --nocapture

if [ "${SPHRS_SKIP_PYTHON:-0}" = "1" ]; then
  echo "scripts/test.sh: SPHRS_SKIP_PYTHON=1: the Python package was not tested" >&2
  exit 0
fi

python="${PYTHON:-python3}"
venv="target/pyvenv"
if ! command -v "$python" >/dev/null 2>&1; then
  echo "scripts/test.sh: $python not found; the Python package needs Python ≥ 3.10 (Debian: apt-get install python3 python3-venv), or set SPHRS_SKIP_PYTHON=1" >&2
  exit 1
fi
if [ ! -x "$venv/bin/python" ]; then
  if ! "$python" -m venv "$venv"; then
    rm -rf "$venv"
    echo "scripts/test.sh: '$python -m venv' failed; on Debian/Ubuntu install python3-venv (apt-get install python3-venv)" >&2
    exit 1
  fi
fi
# As if activated: maturin's build hook runs `maturin` from PATH.
export VIRTUAL_ENV="$PWD/$venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
# meshio, plyfile and vtk are the third-party readers test_roundtrip.py checks the exported
# frames with (vtk's wheel is self-contained: its XML reader imports without a GPU or X server).
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "maturin>=1.9.4,<2" "numpy>=1.21" pytest \
  "meshio>=5.3.5,<6" "plyfile>=1.1.5,<2" "vtk>=9.7.1,<10"
# The package as a user installs it (pip builds the wheel with maturin and cargo, in release
# mode, into the workspace's target/); no build isolation, so the maturin above is used.
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps ./crates/sph-py
# -s shows the figures the GIL and physics tests measure, as --nocapture does for Rust.
"$venv/bin/python" -m pytest crates/sph-py/tests -q -s -p no:cacheprovider
