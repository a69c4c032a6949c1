"""Sweep the solid–fluid coefficient of a drop on a plate and measure its contact angle.

For each ratio c_σβ/c_ββ the script builds a scene as a dict (zero gravity, a water drop on a
3-layer plate, the cosine pair force at k = 1.4, the setup of `validate -- contact` in
docs/validation.md at a smaller drop), runs it, and measures the contact angle from the particle
positions in numpy, averaged over the last half second:

- cap: θ = 2·atan(height / base radius), the spherical cap through the drop's top and rim;
- sphere: a least-squares sphere through the surface particles (the engine's surface flags)
  above the first kh of the plate, θ = acos((plate − centre)/radius).

Both are compared with what `sphrs.wetting.contact_angle` predicts under the "vacuum" (Young)
and "paper" relations. Each drop starts as a cap 25° flatter than the vacuum prediction: a
contact line that has to advance over dry wall tends to pin on the boundary-particle lattice
(docs/validation.md), so from this side the drop's approach shows.

    python examples/python/droplet_sweep.py           # 3 ratios, small drop: about a minute on 2 cores
    python examples/python/droplet_sweep.py --full    # 6 ratios, larger drop, 4 s each: about 15 minutes

With matplotlib installed it also draws the measured angles against the predictions
(``--plot``, default out/droplet_sweep.png); without it, it prints the table only.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import sphrs
from sphrs import wetting

DX = 0.01  # m
C_FLUID = -1400.0  # c_ββ: water's cohesion at this Δx (validation.md)
WALL_Y = 0.0  # the plate's surface
FPS = 25  # frames per simulated second; the angles are measured once per frame


@dataclass
class Run:
    """One drop: the coefficient ratio, the predictions and what was measured."""

    ratio: float
    vacuum_deg: float
    paper_deg: float
    start_deg: float
    cap_deg: float
    sphere_deg: float
    particles: int
    seconds: float


def drop_scene(ratio: float, start_deg: float, drop_radius: float, duration: float) -> dict[str, Any]:
    """A drop of the volume of a hemisphere of ``drop_radius``, started as a spherical cap of
    angle ``start_deg`` on a plate with c_σβ = ratio·c_ββ."""
    volume = 2.0 / 3.0 * math.pi * drop_radius**3
    cos = math.cos(math.radians(start_deg))
    # A sphere of radius R with its centre R·cos θ below the plate is a cap of angle θ.
    sphere_radius = (volume / (math.pi / 3.0 * (2.0 + cos) * (1.0 - cos) ** 2)) ** (1.0 / 3.0)
    # Lattice layers at (j + ½)Δx above the plate, one spacing from its first particle layer.
    centre_y = (round(-sphere_radius * cos / DX - 0.5) + 0.5) * DX
    plate = 2.0 * (sphere_radius + 5.0 * DX)  # wider than the sphere: fluid behind it is removed
    return {
        "format": "sphrs-scene/1",
        "name": f"drop_{ratio:g}",
        "simulation": {
            "particle_spacing": DX,
            "gravity": [0.0, 0.0, 0.0],
            "fps": FPS,
            "substeps": 20,  # Δt = 2 ms
            "duration": duration,
            "interaction_ratio": 1.4,
            "interaction_model": "cosine",
            "kernel": "cubic",
        },
        "phase": [
            {"name": "water", "kind": "fluid", "viscosity": 2e-3},
            {"name": "plate", "kind": "solid"},
        ],
        "interaction": [
            {"phases": ["water", "water"], "c": C_FLUID},
            {"phases": ["water", "plate"], "c": ratio * C_FLUID},
        ],
        "solid": [
            {
                "phase": "plate",
                "shape": {"type": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 1.0, 0.0], "size": [plate, plate]},
                "layers": 3,
            }
        ],
        "fluid": [
            {"phase": "water", "shape": {"type": "sphere", "centre": [0.0, centre_y, 0.0], "radius": sphere_radius}}
        ],
    }


def cap_angle(x: np.ndarray) -> float:
    """2·atan(height/base radius): base from the first particle layer, both to the particles'
    outer edge (half a spacing beyond their centres)."""
    centre = x.mean(axis=0)
    base = x[x[:, 1] < WALL_Y + 1.5 * DX]
    if len(base) == 0:
        return math.nan
    a = np.hypot(base[:, 0] - centre[0], base[:, 2] - centre[2]).max() + 0.5 * DX
    h = x[:, 1].max() + 0.5 * DX - WALL_Y
    return math.degrees(2.0 * math.atan2(h, a))


def sphere_angle(x: np.ndarray, surface: np.ndarray, floor: float) -> float:
    """θ from a least-squares sphere through the surface particles above ``floor``:
    |p|² = 2c·p + (R² − |c|²) is linear in (c, R² − |c|²)."""
    shell = x[surface & (x[:, 1] > WALL_Y + floor)].astype(np.float64)
    if len(shell) < 10:
        return math.nan
    a = np.c_[2.0 * shell, np.ones(len(shell))]
    b = (shell**2).sum(axis=1)
    (cx, cy, cz, k), *_ = np.linalg.lstsq(a, b, rcond=None)
    radius = math.sqrt(k + cx * cx + cy * cy + cz * cz) + 0.5 * DX
    return math.degrees(math.acos(max(-1.0, min(1.0, (WALL_Y - cy) / radius))))


def run(ratio: float, drop_radius: float, duration: float) -> Run:
    """Runs one drop and averages the two angles over the last half second."""
    vacuum = wetting.contact_angle(ratio, 1.0, "vacuum").degrees
    paper = wetting.contact_angle(ratio, 1.0, "paper").degrees
    start = min(max(vacuum - 25.0, 20.0), 160.0)
    sim = sphrs.Simulation(sphrs.Scene.from_dict(drop_scene(ratio, start, drop_radius, duration)))
    kh = 1.4 * sim.info()["support_radius"]
    averaged = min(sim.frame_count, FPS // 2)  # the last half second
    caps, spheres = [], []
    t = time.perf_counter()
    for frame in range(sim.frame_count):
        sim.advance_frames()
        if frame >= sim.frame_count - averaged:
            x = sim.positions
            caps.append(cap_angle(x))
            spheres.append(sphere_angle(x, sim.surface, kh))
    seconds = time.perf_counter() - t
    return Run(ratio, vacuum, paper, start, float(np.mean(caps)), float(np.mean(spheres)), sim.n_particles, seconds)


def plot(runs: list[Run], path: Path) -> bool:
    """Draws measured and predicted angles against the ratio; False without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    r = np.linspace(0.0, 1.0, 201)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    for relation, style in (("vacuum", "-"), ("paper", "--")):
        ax.plot(
            r,
            [wetting.contact_angle(v, 1.0, relation).degrees for v in r],
            style,
            color="0.4",
            label=f"{relation} relation",
        )
    ratios = [x.ratio for x in runs]
    ax.plot(ratios, [x.cap_deg for x in runs], "o", label="measured: cap fit")
    ax.plot(ratios, [x.sphere_deg for x in runs], "s", mfc="none", label="measured: sphere fit")
    ax.plot(ratios, [x.start_deg for x in runs], "x", color="0.6", label="start")
    ax.set_xlabel("c_σβ / c_ββ")
    ax.set_ylabel("contact angle through the fluid (°)")
    ax.set_ylim(0, 180)
    ax.legend()
    ax.set_title("Drop on a plate: contact angle against the adhesion coefficient")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path)
    return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="6 ratios, a 12Δx drop, 4 s each (about 15 minutes)")
    parser.add_argument("--ratios", type=lambda s: [float(v) for v in s.split(",")], help="e.g. 0.25,0.5")
    parser.add_argument("--duration", type=float, help="simulated seconds per drop")
    parser.add_argument("--plot", type=Path, default=Path("out/droplet_sweep.png"), help="where to draw the plot")
    args = parser.parse_args()
    ratios = args.ratios or ([0.125, 0.25, 0.375, 0.5, 0.625, 0.75] if args.full else [0.25, 0.5, 0.75])
    drop_radius = (12.0 if args.full else 9.0) * DX
    duration = args.duration or (4.0 if args.full else 2.0)

    print(f"drop of a {drop_radius / DX:g}Δx hemisphere's volume, c_ββ = {C_FLUID}, {duration:g} s per ratio")
    print("| c_σβ/c_ββ | vacuum θ | paper θ | start | cap θ | sphere θ | particles | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    runs = []
    for ratio in ratios:
        try:
            r = run(ratio, drop_radius, duration)
        except sphrs.SimulationError as e:
            print(f"| {ratio:g} | – | – | – | stopped: {e} | | | |")
            continue
        runs.append(r)
        print(
            f"| {r.ratio:g} | {r.vacuum_deg:.1f}° | {r.paper_deg:.1f}° | {r.start_deg:.0f}° | {r.cap_deg:.1f}° "
            f"| {r.sphere_deg:.1f}° | {r.particles} | {r.seconds:.1f} |"
        )
    if runs and plot(runs, args.plot):
        print(f"plot: {args.plot}")
    elif runs:
        print("matplotlib is not installed: table only (pip install matplotlib for the plot)")


if __name__ == "__main__":
    main()
