"""Per-drop figures of a run of scenes/wetting.toml, read from its PLY frames (docs/validation.md).

    python scripts/wetting_frames.py OUT_DIR            # a table per frame, the cap angles last
    python scripts/wetting_frames.py --lone-drop FILE   # write the scene cut to its first strip and drop

For every drop (the fluid within 4 mm of x = 0, 8, 16, 24, 32 mm, the strips' centres): its
particle count, top and lowest particle height y (mm, plate surface at y = 0) and fastest
particle (m/s) in each frame; for the last frame the cap angle 2·atan(height/base radius), with
height and base radius taken half a spacing out from the outermost particle centres.
Needs numpy (the project's test virtualenv has it).
"""

import argparse
import re
import sys
from pathlib import Path

import numpy as np

SCENE = Path(__file__).resolve().parent.parent / "scenes" / "wetting.toml"
DX = 0.00025
PITCH = 0.008
VERTEX = np.dtype(
    [("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("vx", "<f4"), ("vy", "<f4"), ("vz", "<f4"),
     ("density", "<f4"), ("pressure", "<f4"), ("id", "<u4"), ("phase", "<u4"), ("kind", "u1"),
     ("surface", "u1"), ("film", "<f4")]
)


def fluid(path: Path) -> np.ndarray:
    data = path.read_bytes()
    header_end = data.index(b"end_header\n") + len(b"end_header\n")
    if b"property float film" not in data[:header_end]:
        sys.exit(f"{path}: not a sphrs PLY frame")
    particles = np.frombuffer(data[header_end:], dtype=VERTEX)
    return particles[particles["kind"] == 0]


def drops(particles: np.ndarray) -> list[np.ndarray]:
    """The particles over each strip that holds any."""
    out = [particles[np.abs(particles["x"] - k * PITCH) < 0.5 * PITCH] for k in range(5)]
    return [d for d in out if len(d)]


def cap_angle(drop: np.ndarray) -> float:
    r = np.hypot(drop["x"] - drop["x"].mean(), drop["z"] - drop["z"].mean())
    bottom = drop["y"] < drop["y"].min() + DX
    base = np.sort(r[bottom])[-5:].mean() + 0.5 * DX
    height = drop["y"].max() + 0.5 * DX
    return float(np.degrees(2.0 * np.arctan(height / base)))


def lone_drop(out: Path) -> None:
    """The shipped scene with only its first [[solid]] and [[fluid]] (the 60° strip and drop)."""
    blocks = re.split(r"\n(?=\[\[|\[output\])", SCENE.read_text())
    seen = {"[[solid]]": 0, "[[fluid]]": 0}
    kept = []
    for block in blocks:
        kind = block.split("\n", 1)[0].strip()
        if kind in seen:
            seen[kind] += 1
            if seen[kind] > 1:
                continue
        kept.append(block)
    out.write_text("\n".join(kept))
    print(f"wrote {out}: {SCENE.name} with its first strip and drop only")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", nargs="?", type=Path, help="output directory of `sphrs run`")
    parser.add_argument("--lone-drop", type=Path, metavar="FILE", help="write the one-drop scene and stop")
    args = parser.parse_args()
    if args.lone_drop:
        lone_drop(args.lone_drop)
        return
    if args.run is None:
        parser.error("give a run directory or --lone-drop FILE")
    frames = sorted((args.run / "frames").glob("frame_*.ply"))
    if not frames:
        sys.exit(f"{args.run}: no frames/frame_*.ply")
    for path in frames:
        cells = []
        for d in drops(fluid(path)):
            speed = np.sqrt(d["vx"] ** 2 + d["vy"] ** 2 + d["vz"] ** 2).max()
            cells.append(f"{len(d)} top {d['y'].max() * 1e3:.2f} low {d['y'].min() * 1e3:.2f} v {speed:.2f}")
        print(path.stem, " | ".join(cells))
    angles = [f"{cap_angle(d):.1f}°" for d in drops(fluid(frames[-1]))]
    print(f"cap angles, {frames[-1].stem}: {' / '.join(angles)}")


if __name__ == "__main__":
    main()
