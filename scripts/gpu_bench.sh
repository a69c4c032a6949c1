#!/usr/bin/env bash
# Measures the GPU backend on whatever adapter wgpu finds and prints one JSON object per case
# (the fields of `sphrs bench --json`: ms_per_step, ns_per_particle_step,
# m_particle_updates_per_s, engine_bytes_per_fluid_particle, adapter, ...), each beside the CPU
# backend's figure for the same case where SPHRS_GPU_BENCH_CPU=1.
#
#   scripts/gpu_bench.sh                 # dam break at 50k, 180k, 1M on boundary particles and on
#                                        # smooth walls; the cube with the k = 1.4 interaction
#                                        # force at 50k, 180k
#   SPHRS_GPU_BENCH_SIZES=50k scripts/gpu_bench.sh   # only the 50k cases
#
# On a software adapter (Mesa's lavapipe, device type Cpu) the default is the 50k cases with
# few steps: lavapipe emulates a GPU on the CPU, and its figures say nothing about GPU speed.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  export XDG_RUNTIME_DIR="$PWD/target/xdg-runtime"
  mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
fi
cargo build --release --quiet --bin sphrs
sphrs=target/release/sphrs

if ! device=$("$sphrs" info scenes/dam_break.toml --backend gpu --set simulation.particle_spacing=0.2 | grep '^device'); then
  echo "scripts/gpu_bench.sh: no GPU adapter (see the error above)" >&2
  exit 1
fi
echo "# $device" >&2
software=0
case "$device" in *"Cpu via"*) software=1 ;; esac
if [ "$software" = 1 ]; then
  sizes="${SPHRS_GPU_BENCH_SIZES:-50k}"
  steps="${SPHRS_GPU_BENCH_STEPS:-5}"
  echo "# a software adapter: its figures are a CPU emulation's, not a GPU's" >&2
else
  sizes="${SPHRS_GPU_BENCH_SIZES:-50k 180k 1M}"
  steps="${SPHRS_GPU_BENCH_STEPS:-50}"
fi

# Dam break (scenes/dam_break.toml, 1.45 × 2.9 × 1.45 m of water): Δx for about N particles.
dam_spacing() { case "$1" in 50k) echo 0.0496 ;; 180k) echo 0.0324 ;; 1M) echo 0.01825 ;; esac; }
# Cube → sphere (scenes/cube_to_sphere.toml, Δx = 1 cm, k = 1.4): the cube's half side.
cube_half() { case "$1" in 50k) echo 0.185 ;; 180k) echo 0.2823 ;; esac; }

run() {
  local label=$1 backend=$2
  shift 2
  "$sphrs" bench "$@" --backend "$backend" --steps "$steps" --warmup 5 --json | sed "s/^{/{\"case\":\"$label\",/"
}

for size in $sizes; do
  dx=$(dam_spacing "$size")
  if [ -n "$dx" ]; then
    for boundary in particles smooth; do
      label="dam_break_$size"
      [ "$boundary" = smooth ] && label="dam_break_smooth_$size"
      dam=(scenes/dam_break.toml --set "simulation.particle_spacing=$dx" --set "simulation.boundary=$boundary")
      run "$label" gpu "${dam[@]}"
      if [ "${SPHRS_GPU_BENCH_CPU:-0}" = 1 ]; then
        run "$label" cpu "${dam[@]}"
      fi
    done
  fi
  half=$(cube_half "$size")
  if [ -n "$half" ]; then
    cube=(scenes/cube_to_sphere.toml --set "fluid[0].shape.min=[-$half,-$half,-$half]" --set "fluid[0].shape.max=[$half,$half,$half]")
    run "cube_interaction_$size" gpu "${cube[@]}"
    if [ "${SPHRS_GPU_BENCH_CPU:-0}" = 1 ]; then
      run "cube_interaction_$size" cpu "${cube[@]}"
    fi
  fi
done
