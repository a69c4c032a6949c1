#!/usr/bin/env bash
# Side-by-side CPU benchmark: sphrs against SPlisHSPlasH 2.19's PCISPH (pip pysplishsplash)
# on the same dam break (geometry, particle count, Δt = 1 ms, ν = 0.01, 1 % density
# tolerance, ≥ 3 iterations), the same threads, one after the other in one run.
#
#   python3 -m venv ~/.peervenv && ~/.peervenv/bin/pip install pysplishsplash numpy   # once
#   SPLASH_PYTHON=~/.peervenv/bin/python bash scripts/bench_peer.sh [threads] [sizes...]
#
# sizes: 10k 50k 180k (default all). Prints one JSON line per engine and size.
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-2}
shift || true
sizes=${*:-10k 50k 180k}
peer=${PEER_HARNESS:-../shared/peer/splash_bench.py}
export SPLASH_PYTHON=${SPLASH_PYTHON:-$HOME/.peervenv/bin/python}
cargo build --release --quiet
for size in $sizes; do
  # The peer's generated scenes (its RESULTS.md): fluid column 1:2:1 at Δx = 0.05 m in a box
  # 4× its width and 1.25× its height, as deep as the column plus a spacing.
  case $size in
    10k)  n=10000;  steps=300; fluid_max="[0.85, 1.7, 0.875]";  box_max="[3.6, 2.19, 0.9]" ;;
    50k)  n=50000;  steps=150; fluid_max="[1.45, 2.9, 1.475]";  box_max="[6.0, 3.69, 1.5]" ;;
    180k) n=180000; steps=100; fluid_max="[2.25, 4.5, 2.275]";  box_max="[9.2, 5.69, 2.3]" ;;
    *) echo "unknown size $size (use 10k, 50k, 180k)" >&2; exit 1 ;;
  esac
  echo "== $size: sphrs" >&2
  ./target/release/sphrs bench scenes/dam_break.toml --steps "$steps" --warmup 10 --threads "$threads" --json \
    --set "fluid[0].shape.max=$fluid_max" --set "solid[0].shape.max=$box_max"
  echo "== $size: SPlisHSPlasH" >&2
  python3 "$peer" --particles "$n" --steps "$steps" --threads "$threads" --min-iterations 3 --max-error 1.0 --dt 0.001 \
    --viscosity 0.01 | tail -n 1
done
