"""Type stubs of the native module ``sphrs._sphrs`` (hand-written; see docs/python.md).

The public names are re-exported by ``sphrs``, ``sphrs.wetting``, ``sphrs.calibration`` and
``sphrs.surface``; the ``_wetting_*``, ``_calibration_*`` and ``_surface_*`` functions are the
positional cores of those modules' functions.
"""

import os
from collections.abc import Iterable, Mapping
from typing import Any, TypeAlias, final

import numpy as np
import numpy.typing as npt

__version__: str
BACKENDS: list[str]
WETTING_RELATIONS: list[str]
INTERACTION_MODELS: list[str]
COSINE_DISCRETE_RATIO: float
DETECTORS: list[str]
NOT_PEELED: int

_Overrides: TypeAlias = Mapping[str, Any] | Iterable[str] | None
_Path: TypeAlias = str | os.PathLike[str]

class SphError(Exception):
    """Base class of the errors the sphrs engine reports."""

class SceneError(SphError):
    """A scene that cannot be read or is not valid."""

    problems: list[dict[str, Any]]
    """One dict per problem: ``key`` (str), ``line`` (int or None), ``message`` (str)."""
    origin: str
    """The file, ``'<dict>'``, the text's origin or the override."""

class SimulationError(SphError):
    """A run that cannot go on (non-finite value or speed beyond the scene's bound)."""

class BackendError(SphError):
    """A backend this build of sphrs does not have."""

class CheckpointError(SphError):
    """A checkpoint that is not one, of another format, damaged, or whose scene no longer builds
    to the state it holds."""

@final
class Scene:
    """A validated scene (docs/scene-format.md). Immutable; overrides make a new one.

    ``set``: overrides like ``sphrs run --set``, a mapping ``{"key.path": value}`` (Python
    values) or a list of ``"key.path=value"`` strings (values read as TOML).
    """

    @staticmethod
    def load(path: _Path, set: _Overrides = None) -> Scene:
        """Reads a ``.toml`` or ``.json`` scene file and validates it (SceneError otherwise)."""
    @staticmethod
    def from_dict(d: Mapping[str, Any], set: _Overrides = None) -> Scene:
        """Builds a scene from a dict of the file schema (what ``to_dict()`` returns)."""
    @staticmethod
    def from_text(text: str, format: str = "toml", set: _Overrides = None, origin: str = "<text>") -> Scene:
        """Parses scene text, ``format`` "toml" or "json"."""
    def with_overrides(self, set: Mapping[str, Any] | Iterable[str]) -> Scene:
        """A new scene with more overrides on top of this one's."""
    def to_dict(self) -> dict[str, Any]:
        """The scene as a dict of the file schema, every default filled in."""
    def to_json(self, indent: int | None = 2) -> str:
        """The scene as JSON text (the ``.json`` file form)."""
    @property
    def name(self) -> str | None:
        """The scene's name (None for an unnamed dict or text)."""
    @property
    def origin(self) -> str:
        """The file path, ``'<dict>'`` or the text's origin."""
    @property
    def overrides(self) -> list[str]:
        """The overrides applied, as ``"key.path=value"`` strings."""
    @property
    def warnings(self) -> list[str]:
        """Validation warnings (legal but probably unintended settings)."""
    @property
    def particle_spacing(self) -> float:
        """Δx (m)."""
    @property
    def phase_names(self) -> list[str]:
        """Phase names in scene order."""
    def __eq__(self, other: object) -> bool: ...
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...

_Vec3Array: TypeAlias = npt.NDArray[np.float32]

@final
class Simulation:
    """A running simulation; per-particle arrays cover the fluid particles in ascending id order."""

    def __init__(self, scene: Scene | _Path | Mapping[str, Any], backend: str = "cpu") -> None:
        """Builds the particles of ``scene`` on ``backend``: "cpu", "gpu" (BackendError without
        an adapter or for a scene feature the GPU backend lacks) or "auto" (the GPU when it can,
        else the CPU with a RuntimeWarning saying why)."""
    @staticmethod
    def from_checkpoint(path: _Path, backend: str = "cpu") -> Simulation:
        """The run a checkpoint holds, continued on ``backend`` (bit for bit on the CPU);
        CheckpointError for a file that cannot resume."""
    def save_checkpoint(self, path: _Path) -> None:
        """Writes the complete state to ``path`` atomically (OSError when it cannot)."""
    def step(self, n: int = 1) -> dict[str, Any]:
        """Advances ``n`` steps with the GIL released; returns the last step's figures."""
    def advance_frames(self, n: int = 1) -> list[dict[str, Any]]:
        """Advances ``n`` frames with the GIL released; returns one dict of figures per frame."""
    def stats(self) -> dict[str, Any]:
        """The last step's figures plus ``bodies`` (per-body particle and surface counts)."""
    def info(self) -> dict[str, Any]:
        """Counts, scales, solver constants and the coefficient table (``sphrs info --json``)."""
    @property
    def time(self) -> float:
        """Simulated time (s)."""
    @property
    def frame(self) -> int:
        """Frames done."""
    @property
    def steps(self) -> int:
        """Steps done."""
    @property
    def frame_count(self) -> int:
        """Frames in the scene's duration."""
    @property
    def n_particles(self) -> int:
        """Fluid particles (rows of the per-particle arrays)."""
    @property
    def n_boundary(self) -> int:
        """Boundary particles."""
    @property
    def backend(self) -> str:
        """The backend in use."""
    @property
    def scene(self) -> Scene:
        """The scene this simulation runs (a copy)."""
    @property
    def phase_names(self) -> list[str]:
        """Phase names; ``phases`` indexes this list."""
    @property
    def positions(self) -> _Vec3Array:
        """Positions (m), float32 (n, 3). Assignable from any (n, 3) array-like."""
    @positions.setter
    def positions(self, value: npt.ArrayLike) -> None: ...
    @property
    def velocities(self) -> _Vec3Array:
        """Velocities (m/s), float32 (n, 3). Assignable from any (n, 3) array-like."""
    @velocities.setter
    def velocities(self, value: npt.ArrayLike) -> None: ...
    @property
    def ids(self) -> npt.NDArray[np.uint32]:
        """Stable particle ids, ascending."""
    @property
    def phases(self) -> npt.NDArray[np.uint32]:
        """Phase index per particle."""
    @property
    def kinds(self) -> npt.NDArray[np.uint8]:
        """Particle kind: 0 (fluid) for every particle of these arrays."""
    @property
    def densities(self) -> npt.NDArray[np.float32]:
        """Density (kg/m³) of the last PCISPH iteration."""
    @property
    def pressures(self) -> npt.NDArray[np.float32]:
        """Pressure (Pa) at the end of the last step."""
    @property
    def surface(self) -> npt.NDArray[np.bool_]:
        """Surface flag of the last detection."""
    @property
    def film(self) -> npt.NDArray[np.float32]:
        """Film fraction of bubble surface particles (0 elsewhere)."""
    @property
    def bodies(self) -> npt.NDArray[np.uint32]:
        """Body index per particle (``[[fluid]]`` entries, then ``[[bubble]]`` entries)."""
    def particles(self, include_boundary: bool = False) -> dict[str, Any]:
        """Every per-particle array at once (with ``kinds``), optionally with boundary particles."""
    @property
    def bubbles(self) -> list[dict[str, Any]]:
        """Per bubble: name, popped, surface particles, film fraction and volume."""
    def pop_bubble(self, name: str) -> int:
        """Pops a bubble now; returns how many particles were removed."""
    def surface_layers(self, max_layers: int = 8) -> npt.NDArray[np.uint32]:
        """Surface layer per particle (Fig. 6) with the scene's detector."""
    def export_ply(self, path: _Path, include_boundary: bool | None = None) -> None:
        """Writes the current state as binary PLY."""
    def export_vtk(self, path: _Path, include_boundary: bool | None = None) -> None:
        """Writes the current state as VTK XML PolyData (``.vtp``)."""
    def export_surface(self, path: _Path, phase: str | None = None) -> dict[str, Any]:
        """Reconstructs the liquid surface (one phase's, or all fluid's) and writes it as PLY or
        OBJ by the extension; returns vertex and triangle counts, volume and particle count."""

@final
class ContactAngle:
    """A contact angle through the fluid: ``degrees``, ``cosine`` (unclamped), ``clamp``."""

    @property
    def degrees(self) -> float: ...
    @property
    def cosine(self) -> float: ...
    @property
    def clamp(self) -> str:
        """ "none", "full_wetting" or "non_wetting"."""
    def __float__(self) -> float: ...
    def __eq__(self, other: object) -> bool: ...

@final
class InteractionShape:
    """The radial shape S(r) of a pair force, selected like a scene's ``[simulation]``."""

    def __init__(
        self,
        support_radius: float,
        model: str = "cosine",
        interaction_ratio: float = 1.4,
        dpd: Mapping[str, float] | None = None,
    ) -> None: ...
    @staticmethod
    def from_scene(scene: Scene, solid: bool = False) -> InteractionShape:
        """The fluid–fluid (or with ``solid=True`` the fluid–solid) shape of a scene."""
    @property
    def model(self) -> str: ...
    @property
    def interaction_ratio(self) -> float:
        """k in R = k·h."""
    @property
    def radius(self) -> float:
        """Support R (m)."""
    def values(self, r: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """S(r) for distances r (m), same shape."""
    def fourth_moment(self) -> float:
        """I_S = ∫₀^R r⁴ S(r) dr (m⁵)."""

def _wetting_weighted_coefficient(c: float, density_a: float, density_b: float) -> float: ...
def _wetting_contact_angle(relation_name: str, solid_fluid: float, fluid_fluid: float) -> ContactAngle: ...
def _wetting_solid_fluid_coefficient_for_angle(relation_name: str, theta_deg: float, fluid_fluid: float) -> float: ...
def _wetting_contact_angle_three_phase(
    relation_name: str, alpha_alpha: float, beta_beta: float, alpha_beta: float, solid_alpha: float, solid_beta: float
) -> ContactAngle: ...
def _wetting_solid_beta_coefficient_for_angle(
    relation_name: str, theta_deg: float, alpha_alpha: float, beta_beta: float, alpha_beta: float, solid_alpha: float
) -> float: ...
def _calibration_continuum_surface_tension(shape: InteractionShape, c: float, rest_density: float) -> float: ...
def _calibration_continuum_coefficient(shape: InteractionShape, gamma: float, rest_density: float) -> float: ...
def _calibration_coefficient_for_surface_tension(
    shape: InteractionShape, gamma: float, rest_density: float
) -> float: ...
def _calibration_surface_tension_for_coefficient(shape: InteractionShape, c: float, rest_density: float) -> float: ...
def _calibration_discrete_ratio(model_name: str, interaction_ratio: float) -> float: ...
def _calibration_measured_ratios(model_name: str) -> list[tuple[float, float]]: ...
def _surface_detect(
    positions: npt.ArrayLike,
    spacing: float,
    detector: str,
    support_ratio: float,
    r1: float | None,
    r2: float | None,
    cone_angle_deg: float | None,
    min_neighbours: int | None,
    b_tolerance: float | None,
    face_fraction: float | None,
    count_fraction: float | None,
    bodies: npt.ArrayLike | None,
) -> npt.NDArray[np.bool_]: ...
def _surface_layers(
    positions: npt.ArrayLike,
    spacing: float,
    max_layers: int,
    detector: str,
    support_ratio: float,
    r1: float | None,
    r2: float | None,
    cone_angle_deg: float | None,
    min_neighbours: int | None,
    b_tolerance: float | None,
    face_fraction: float | None,
    count_fraction: float | None,
    bodies: npt.ArrayLike | None,
) -> npt.NDArray[np.uint32]: ...
def _spin_holding_gil(seconds: float) -> None:
    """Test hook: spins for ``seconds`` holding the GIL."""
