#!/usr/bin/env python3
"""The velocity-dependent part of the adhesion of a flat plate under Algorithm 1.

The solver reads the pair force's magnitude at the predicted distance |x*_i - x_b|, with
x* ~ x + dt*v, and its direction at x(t). To first order in dt that adds, per wall pair,
-c*m_b*S'(r)*dt*(v.r)r to the acceleration of fluid particle i: a friction rate tensor
lambda = dt*c*sum_b m_b*S'(r_b)*r_b r_b^T (m_b = rho0*psi_b, the Akinci pseudo-mass). A
negative lateral component is a negative friction: a particle sliding along the wall speeds up.

This sums it over the 3-layer plate of `validate -- contact` (layers 0.5, 1.5, 2.5 dx below the
plane, cosine shape, k = 1.4, h = 2 dx, dt = 2 ms) for a particle 0.8-1.5 dx above the top
layer, above a plate particle, between two, and between four. Needs numpy.

    python3 scripts/wall_friction_sum.py [--c -1283]     (c_sigma_beta; 0.9165 x -1400 = 40 deg
                                                          under the sweep of 2026-12-17)
"""
import argparse

import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--c", type=float, default=-1283.0, help="fluid-plate coefficient c_sigma_beta")
args = parser.parse_args()

dx, rho0, dt = 0.01, 1000.0, 2e-3
h = 2 * dx
radius = 1.4 * h


def poly6(r):
    return 315 / (64 * np.pi * h**9) * np.clip(h * h - r * r, 0, None) ** 3


def shape_slope(r):
    """dS/dr of the cosine shape S(r) = cos(3 pi r / (2R))."""
    return -(3 * np.pi / (2 * radius)) * np.sin(3 * np.pi * r / (2 * radius))


grid = np.arange(-12, 13) * dx
gx, gz = np.meshgrid(grid, grid)
layers = [-0.5 * dx, -1.5 * dx, -2.5 * dx]
plate = np.concatenate([np.stack([gx.ravel(), np.full(gx.size, y), gz.ravel()], 1) for y in layers])
# psi_b = 1 / sum_k W_bk over the plate's own particles, taken at the centre of each layer.
psi = [1 / poly6(np.linalg.norm(plate - [0, y, 0], axis=1)).sum() for y in layers]
pseudo_mass = np.concatenate([np.full(gx.size, rho0 * p) for p in psi])
print("pseudo-mass / fluid mass per layer:", ", ".join(f"{rho0 * p / (rho0 * dx**3):.3f}" for p in psi))
print(f"c = {args.c}: friction rate (1/s, negative = anti-friction), lateral and normal")
print("| height above top layer (dx) | above a plate particle | between two | between four |")
print("|---|---|---|---|")
for height in [0.8, 0.9, 1.0, 1.1, 1.2, 1.5]:
    cells = []
    for off_x, off_z in [(0.0, 0.0), (0.5, 0.0), (0.5, 0.5)]:
        xi = np.array([off_x * dx, layers[0] + height * dx, off_z * dx])
        d = plate - xi
        r = np.linalg.norm(d, axis=1)
        near = r < radius
        weight = args.c * dt * pseudo_mass[near] * shape_slope(r[near])
        lateral = (weight * (d[near, 0] / r[near]) ** 2).sum()
        normal = (weight * (d[near, 1] / r[near]) ** 2).sum()
        cells.append(f"{lateral:+.2f} / {normal:+.2f}")
    print(f"| {height} | " + " | ".join(cells) + " |")
