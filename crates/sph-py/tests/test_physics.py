"""A physics check through Python: the hydrostatic tank (tests/hydrostatic.rs at a coarser
spacing). After settling, the pressure grows with depth as ρ0·g·d and the density error stays
within the solver's threshold, measured here from the numpy arrays."""

from __future__ import annotations

import numpy as np
import sphrs
from conftest import TANK


def test_hydrostatic_tank_pressure_slope_and_density_error() -> None:
    # Δx = 0.5 m / 15 fits the 0.5 × 0.4 × 0.5 m column exactly: 15 × 12 × 15 = 2700 particles.
    dx = 0.5 / 15
    scene = sphrs.Scene.load(TANK, set={"simulation.particle_spacing": dx, "simulation.duration": 2.0})
    sim = sphrs.Simulation(scene)
    rho0, g = 1000.0, 9.81
    threshold = scene.to_dict()["simulation"]["solver"]["max_density_error"]
    frames, averaged = sim.frame_count, 25
    # One step's PCISPH pressure is noisy particle by particle; averaged over the last half
    # second (by id, which the arrays' order makes a plain sum) it is the hydrostatic field.
    mean_pressure = np.zeros(sim.n_particles)
    worst_mean_error = 0.0
    for frame in range(frames):
        stats = sim.advance_frames()[0]
        if frame >= frames - averaged:
            mean_pressure += sim.pressures / averaged
            worst_mean_error = max(worst_mean_error, stats["mean_density_error"])
    x = sim.positions
    h = sim.info()["support_radius"]
    surface = x[:, 1].max() + 0.5 * dx
    depth = surface - x[:, 1]

    def inner(c: np.ndarray) -> np.ndarray:
        """Away from the side walls by two support radii."""
        return (c > 2 * h) & (c < 0.5 - 2 * h)

    fit = inner(x[:, 0]) & inner(x[:, 2]) & (depth > h) & (depth < surface - h)
    slope, _ = np.polyfit(depth[fit], mean_pressure[fit], 1)
    ratio = slope / (rho0 * g)
    # The solver's figure is the compression (ρ − ρ0)/ρ0 > 0: at the free surface the density
    # is below ρ0 by the missing neighbours, which is no error of the pressure solve. Inside
    # (the fitted particles) both signs count.
    relative = sim.densities / rho0 - 1
    compression = float(np.maximum(relative, 0).mean())
    interior_error = float(np.abs(relative[fit]).mean())
    speed = float(np.linalg.norm(sim.velocities, axis=1).max())
    print(
        f"\nhydrostatic tank through Python: {sim.n_particles} particles, {fit.sum()} in the fit, "
        f"dp/dd = {ratio:.4f}·ρ0·g, worst mean density error of the last 0.5 s {worst_mean_error * 100:.3f} % "
        f"(threshold {threshold * 100:.1f} %); from the arrays now: mean compression {compression * 100:.3f} % "
        f"(engine {stats['mean_density_error'] * 100:.3f} %), interior mean |ρ/ρ0 − 1| {interior_error * 100:.3f} %, "
        f"largest speed {speed:.4f} m/s"
    )
    assert fit.sum() > 200
    assert abs(ratio - 1) < 0.05, f"pressure slope {ratio:.4f}·ρ0·g"
    assert worst_mean_error <= threshold
    assert compression <= threshold and interior_error <= threshold
    # The arrays hold what the engine measured: its mean over the same last-step densities.
    assert abs(compression - stats["mean_density_error"]) < 1e-4
    assert speed < 0.05, "the water is not at rest"
