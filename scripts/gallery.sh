#!/usr/bin/env bash
# Regenerates docs/gallery/: runs every paper scene at its example's default size (src/paper.rs
# says which, and why), renders each frame of it from its reconstructed liquid surfaces at
# 640×480 (`sphrs render --mesh`), and writes a strip of four frames, docs/gallery/NAME.jpg,
# and the whole run as docs/gallery/NAME.mp4. Needs ffmpeg on PATH for both.
#   bash scripts/gallery.sh [SCENE...]        (about 25 minutes on two cores for all)
#   bash scripts/gallery.sh --full SCENE...   (Table 1's particle count: `--full` examples,
#                                              docs/gallery/NAME_full.jpg and .mp4)
set -euo pipefail
size=() suffix=""
if [ "${1:-}" = "--full" ]; then size=(--full); suffix=_full; shift; fi
cd "$(dirname "$0")/.."
command -v ffmpeg >/dev/null || { echo "scripts/gallery.sh: ffmpeg is needed for the strips and the MP4s (apt-get install ffmpeg)" >&2; exit 1; }
cargo build --release --examples --bin sphrs
mkdir -p docs/gallery
# scene:the four frames of its strip (chosen where the scene's action is)
shots=(
  egg:9,24,45,90
  water_crown:3,6,9,15
  cherry_sauce:10,25,100,250
  wetting:1,3,8,20
  dripping_tap:76,83,85,86
  blowing_bubbles:17,25,42,70
  popping_bubbles:45,50,55,100
)
for shot in "${shots[@]}"; do
  scene=${shot%%:*}; frames=${shot##*:}
  if [ $# -gt 0 ] && [[ " $* " != *" $scene "* ]]; then continue; fi
  out=out/gallery$suffix/$scene
  start=$SECONDS
  cargo run --release -q --example "$scene" -- "${size[@]}" --quiet --no-preview --out "$out"
  ./target/release/sphrs render "$out" --mesh --width 640 --height 480 --quiet
  inputs=()
  for f in ${frames//,/ }; do
    printf -v name 'frame_%05d.png' "$f"
    inputs+=(-i "$out/preview/$name")
  done
  ffmpeg -loglevel error -y "${inputs[@]}" -filter_complex hstack=inputs=4 -q:v 3 "docs/gallery/$scene$suffix.jpg"
  cp "$out/preview.mp4" "docs/gallery/$scene$suffix.mp4"
  echo "docs/gallery/$scene$suffix.jpg (frames $frames) and $scene$suffix.mp4 from $out: $((SECONDS - start)) s"
done
