#!/usr/bin/env bash
# Regenerates docs/gallery/*.png: runs every paper scene at its example's default (reduced)
# size with previews, then renders one frame of each at 320×240 into docs/gallery/.
#   bash scripts/gallery.sh [SCENE...]        (about 15 minutes on two cores for all)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --examples --bin sphrs
mkdir -p docs/gallery
# scene:frame shown (chosen where the scene's action is)
shots=(egg:45 water_crown:12 cherry_sauce:150 dripping_tap:72 blowing_bubbles:60 wetting:30 popping_bubbles:60)
for shot in "${shots[@]}"; do
  scene=${shot%%:*}; frame=${shot##*:}
  if [ $# -gt 0 ] && [[ " $* " != *" $scene "* ]]; then continue; fi
  out=out/$scene
  if [ -f "examples/$scene.rs" ]; then
    cargo run --release -q --example "$scene" -- --quiet --no-preview --out "$out"
  else
    ./target/release/sphrs run "scenes/$scene.toml" --quiet --overwrite --out "$out"
  fi
  ./target/release/sphrs render "$out" --width 320 --height 240 --quiet
  printf -v name 'frame_%05d.png' "$frame"
  cp "$out/preview/$name" "docs/gallery/$scene.png"
  echo "docs/gallery/$scene.png: frame $frame of $out"
done
