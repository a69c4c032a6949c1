"""sphrs: SPH fluids with versatile interface interactions (Yang et al., SCA 2016).

Build or load a scene, step it, and read particle data as numpy arrays::

    import sphrs

    scene = sphrs.Scene.load("scenes/hydrostatic_tank.toml",
                             set={"simulation.particle_spacing": 0.05})
    sim = sphrs.Simulation(scene)            # backend="cpu"
    sim.advance_frames(10)                   # the GIL is released while it runs
    x = sim.positions                        # float32 (n, 3), ascending particle id
    print(sim.time, sim.stats()["max_density_error"])

Submodules: :mod:`sphrs.wetting` (contact angle <-> coefficients),
:mod:`sphrs.calibration` (surface tension <-> coefficient), :mod:`sphrs.surface`
(the surface detectors on any point set). Errors: :class:`SphError` and its subclasses
:class:`SceneError`, :class:`SimulationError`, :class:`BackendError`, :class:`CheckpointError`;
bad arguments raise
``ValueError``/``TypeError``. See docs/python.md.
"""

from . import calibration, surface, wetting
from ._sphrs import (
    BACKENDS,
    BackendError,
    CheckpointError,
    Scene,
    SceneError,
    Simulation,
    SimulationError,
    SphError,
    __version__,
)

__all__ = [
    "BACKENDS",
    "BackendError",
    "CheckpointError",
    "Scene",
    "SceneError",
    "Simulation",
    "SimulationError",
    "SphError",
    "__version__",
    "calibration",
    "surface",
    "wetting",
]
