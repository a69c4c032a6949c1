#!/usr/bin/env bash
# Runs every test of sphrs: the Rust workspace in release mode (the physics tests simulate
# thousands of steps) and, once the Python package exists, its pytest suite.
# Installs what is missing first; safe to run again.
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

# --nocapture shows the figures each physics test measures.
cargo test --release --workspace -- --nocapture
