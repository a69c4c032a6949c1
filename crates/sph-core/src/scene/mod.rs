//! The scene model (docs/scene-format.md): one serde model read from TOML or JSON.
//!
//! [`load`] turns text into a [`Scene`] (with `--set` style overrides and errors that name the
//! file, line and key); [`validate`] checks everything a run depends on before it starts;
//! [`path`] holds the key paths both of them report problems at.

pub mod load;
pub mod path;
pub mod validate;

use serde::{Deserialize, Serialize};

pub use load::{Override, SceneSource};
pub use validate::Warning;

// The value types the engine defines, re-exported where scene files name them.
use crate::calibration::wetting::WettingRelation;
pub use crate::geometry::shape::{HalfSpace, Shape};
pub use crate::interaction::InteractionModel;
pub use crate::interaction::dpd::DpdSettings;
pub use crate::io::output::FrameFormat;
pub use crate::kernels::KernelChoice;
pub use crate::kinematics::Keyframe as KeyframeSpec;
pub use crate::phase::PhaseKind;

/// The only format string this version reads.
pub const FORMAT: &str = "sphrs-scene/1";

/// A whole scene file.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Must be [`FORMAT`].
    pub format: String,
    /// A name for the scene (default: the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Resolution, time stepping and solver settings.
    pub simulation: SimulationSettings,
    /// Materials; particles refer to them by name.
    #[serde(default, rename = "phase")]
    pub phases: Vec<PhaseSpec>,
    /// Fluid volumes filled with particles at the start.
    #[serde(default, rename = "fluid")]
    pub fluids: Vec<FluidSpec>,
    /// Solids sampled into boundary particles.
    #[serde(default, rename = "solid")]
    pub solids: Vec<SolidSpec>,
    /// Pairwise interaction coefficients between phases (the paper's §3–4.1,
    /// docs/interaction.md); missing pairs are 0.
    #[serde(default, rename = "interaction")]
    pub interactions: Vec<InteractionSpec>,
    /// Bubbles in air, simulated as droplets of gas with a two-phase film (§4.2 of the paper,
    /// docs/surface.md).
    #[serde(default, rename = "bubble")]
    pub bubbles: Vec<BubbleSpec>,
    /// Scheduled bubble pops.
    #[serde(default, rename = "pop")]
    pub pops: Vec<PopSpec>,
    /// Circular nozzles that add fluid during the run.
    #[serde(default, rename = "emitter")]
    pub emitters: Vec<EmitterSpec>,
    /// What a run writes.
    #[serde(default)]
    pub output: OutputSettings,
    /// The preview renderer's view (`sphrs render`, `sphrs run --preview`); absent = an
    /// automatic camera framing the scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraSettings>,
}

impl Scene {
    /// Makes relative mesh paths relative to `dir` (the scene file's directory).
    pub fn resolve_paths(&mut self, dir: &std::path::Path) {
        let shapes = self.fluids.iter_mut().map(|f| &mut f.shape).chain(self.solids.iter_mut().map(|s| &mut s.shape));
        for shape in shapes {
            if let Shape::Mesh { path, .. } = shape
                && std::path::Path::new(path.as_str()).is_relative()
            {
                *path = dir.join(path.as_str()).to_string_lossy().into_owned();
            }
        }
    }
}

/// `[simulation]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationSettings {
    /// Rest particle spacing Δx in m.
    pub particle_spacing: f32,
    /// Support radius over spacing, h/Δx.
    #[serde(default = "default_support_ratio")]
    pub support_ratio: f32,
    /// Kernels for density and pressure gradient.
    #[serde(default)]
    pub kernel: KernelChoice,
    /// Gravity in m/s².
    #[serde(default = "default_gravity")]
    pub gravity: [f32; 3],
    /// Frames per simulated second.
    #[serde(default = "default_fps")]
    pub fps: f32,
    /// Steps per frame (fixed step), or the minimum steps per frame (adaptive step).
    #[serde(default = "default_substeps")]
    pub substeps: u32,
    /// Fixed Δt = 1/(fps·substeps), or adaptive by the CFL condition.
    #[serde(default)]
    pub time_step: TimeStepMode,
    /// λ in Δt ≤ λ·Δx/v_max: the bound checked at load and used by the adaptive step.
    #[serde(default = "default_cfl")]
    pub cfl_number: f32,
    /// Simulated time of a run in s.
    #[serde(default = "default_duration")]
    pub duration: f32,
    /// A particle faster than this (m/s) stops the run with an error. Default: h/Δt,
    /// i.e. a particle crossing a whole support radius in one step.
    #[serde(default)]
    pub max_speed: Option<f32>,
    /// XSPH velocity smoothing ε (0 = off).
    #[serde(default)]
    pub xsph: f32,
    /// Put fluid particles that crossed a solid's surface back on it (see `collide`).
    #[serde(default = "default_true")]
    pub wall_guard: bool,
    /// How solids act on the fluid: layers of boundary particles, or smooth walls from their
    /// signed distance ([`crate::wall`]).
    #[serde(default)]
    pub boundary: crate::wall::BoundaryMethod,
    /// Seed for jittered placements.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// k in R = k·h, the radius of the pairwise interaction force (the paper's Eq. 3: 1.4).
    #[serde(default = "default_interaction_ratio")]
    pub interaction_ratio: f32,
    /// Shape of the pairwise interaction force.
    #[serde(default)]
    pub interaction_model: InteractionModel,
    /// The particle spacing (m) at which the scene's `c` entries were chosen. At any other
    /// spacing every given c is multiplied by (this/Δx)⁵, which keeps the surface energies they
    /// mean (γ ∝ c·(kh)⁵, docs/interaction.md) and so the behaviour, when a scene is run
    /// coarser or finer. Absent: c is used as given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficient_spacing: Option<f32>,
    /// Which contact-angle relation `contact_angle_deg` entries are converted with.
    #[serde(default)]
    pub wetting_relation: WettingRelation,
    /// Parameters of the `dpd` interaction model.
    #[serde(default)]
    pub dpd: DpdSettings,
    /// The surface particle detector (the paper's §4.3, docs/surface.md).
    #[serde(default)]
    pub surface: SurfaceSettings,
    /// The most fluid particles the run may hold (the fixed capacity); default: the initial
    /// fluid plus every emitter's whole stream. Emitters stop when it is reached.
    #[serde(default)]
    pub max_fluid_particles: Option<u64>,
    /// Fluid particles that leave this box are removed (drops that fall off a plate or out of
    /// the view); absent = none are.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<Domain>,
    /// PCISPH settings.
    #[serde(default)]
    pub solver: SolverSettings,
}

impl SimulationSettings {
    /// The fluid–fluid shape of the interaction force these settings select, for support `h`.
    pub fn interaction_shape(&self, h: f32) -> crate::interaction::InteractionShape {
        crate::interaction::InteractionShape::new(self.interaction_model, self.interaction_ratio, &self.dpd, h)
    }

    /// The settings the calibrations depend on.
    pub fn interaction_setup(&self) -> crate::calibration::InteractionSetup {
        crate::calibration::InteractionSetup {
            kernel: self.kernel,
            interaction_model: self.interaction_model,
            interaction_ratio: self.interaction_ratio,
            support_ratio: self.support_ratio,
            dpd: self.dpd.clone(),
            boundary: self.boundary,
        }
    }

    /// The measured curve `wetting_relation = "measured"` names for this scene's boundary, with
    /// the conditions it was measured under.
    pub fn measured_relation(&self) -> (WettingRelation, crate::calibration::contact_angle::CalibrationConditions) {
        use crate::calibration::contact_angle::{CONDITIONS, CONDITIONS_SMOOTH};
        match (self.wetting_relation, self.boundary) {
            (WettingRelation::MeasuredSmooth, _) | (_, crate::wall::BoundaryMethod::Smooth) => {
                (WettingRelation::MeasuredSmooth, CONDITIONS_SMOOTH)
            }
            _ => (WettingRelation::Measured, CONDITIONS),
        }
    }

    /// The relation `contact_angle_deg` entries are converted with: `wetting_relation`, the
    /// measured one being the curve of the scene's boundary, except that a measured curve gives
    /// way to the vacuum relation where the interaction set-up is not its calibration's
    /// (validation warns about that).
    pub fn effective_wetting_relation(&self) -> WettingRelation {
        match self.wetting_relation {
            WettingRelation::Measured | WettingRelation::MeasuredSmooth => {
                let (relation, conditions) = self.measured_relation();
                if conditions.check(&self.interaction_setup()).is_ok() { relation } else { WettingRelation::Vacuum }
            }
            relation => relation,
        }
    }

    /// The fluid–solid shape these settings select, for support `h`.
    pub fn solid_interaction_shape(&self, h: f32) -> crate::interaction::InteractionShape {
        crate::interaction::InteractionShape::for_solids(self.interaction_model, self.interaction_ratio, &self.dpd, h)
    }
}

/// `simulation.domain`: an axis-aligned box.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower corner (m).
    pub min: [f32; 3],
    /// Upper corner (m).
    pub max: [f32; 3],
}

/// `[simulation.solver]`: the PCISPH loop of the paper's Algorithm 1 (docs/solver.md).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSettings {
    /// Stop iterating when the largest compression (ρ* − ρ0)/ρ0 over fluid particles is below this.
    #[serde(default = "default_max_density_error")]
    pub max_density_error: f32,
    /// Iterations always done.
    #[serde(default = "default_min_iterations")]
    pub min_iterations: u32,
    /// Iterations never exceeded.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: u32,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            max_density_error: default_max_density_error(),
            min_iterations: default_min_iterations(),
            max_iterations: default_max_iterations(),
        }
    }
}

/// `[[interaction]]`: the coefficient of one pair of phases, given in exactly one way.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// The two phase names (the same name twice for a phase with itself).
    pub phases: Vec<String>,
    /// The paper's coefficient c_ab directly (negative = cohesive).
    #[serde(default)]
    pub c: Option<f32>,
    /// For a fluid–solid pair: the contact angle in degrees, through the fluid.
    #[serde(default)]
    pub contact_angle_deg: Option<f32>,
    /// For a fluid with itself: the surface tension γ in N/m (docs/interaction.md).
    #[serde(default)]
    pub surface_tension: Option<f32>,
}

impl InteractionSpec {
    /// True when the entry is for the pair a–b (in either order).
    pub fn names(&self, a: &str, b: &str) -> bool {
        matches!(self.phases.as_slice(), [x, y] if (x == a && y == b) || (x == b && y == a))
    }
}

/// `[simulation.surface]`: the surface particle detector, run once per step before the
/// pressure loop (Algorithm 1, line 8) when the scene has bubbles or `every_step` is set, and
/// for each exported frame otherwise.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSettings {
    /// `cover_vector` (the paper's §4.3, default), or the baselines `colour_gradient` and
    /// `neighbour_count`.
    #[serde(default)]
    pub detector: crate::surface::DetectorChoice,
    /// R1 over h: the cover vector's radius (Eq. 12).
    #[serde(default = "default_r1")]
    pub r1: f32,
    /// R2 over h: the scan cone's radius (Eq. 13).
    #[serde(default = "default_r2")]
    pub r2: f32,
    /// φ, the scan cone's full opening angle, in degrees.
    #[serde(default = "default_cone_angle")]
    pub cone_angle_deg: f32,
    /// Only neighbours of the same body count (each `[[fluid]]` and `[[bubble]]` is a body),
    /// so that touching bubbles keep a film each.
    #[serde(default = "default_true")]
    pub per_body: bool,
    /// Detect in every step even without bubbles (the surface flag is then current in every
    /// step, not only in exported frames).
    #[serde(default)]
    pub every_step: bool,
}

impl Default for SurfaceSettings {
    fn default() -> Self {
        Self {
            detector: Default::default(),
            r1: default_r1(),
            r2: default_r2(),
            cone_angle_deg: default_cone_angle(),
            per_body: true,
            every_step: false,
        }
    }
}

fn default_r1() -> f32 {
    0.95
}
fn default_r2() -> f32 {
    1.1
}
fn default_cone_angle() -> f32 {
    90.0
}

/// `[[bubble]]`: a soap bubble in air, a droplet of `gas_phase` particles whose surface
/// particles carry a film of `film_phase` (§4.2 of the paper, docs/surface.md). Give exactly
/// one of `film_volume` and `film_thickness`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BubbleSpec {
    /// Name that `[[pop]]` entries refer to (default `bubble<index>`).
    #[serde(default)]
    pub name: Option<String>,
    /// Centre (m).
    pub centre: [f32; 3],
    /// Radius (m).
    pub radius: f32,
    /// The film's fluid phase (α of Eq. 11).
    pub film_phase: String,
    /// The gas phase inside (β of Eq. 11): the phase of the bubble's particles.
    pub gas_phase: String,
    /// Film volume (m³), conserved while the surface changes.
    #[serde(default)]
    pub film_volume: Option<f32>,
    /// Film thickness (m): the film volume is thickness × 4πR².
    #[serde(default)]
    pub film_thickness: Option<f32>,
    /// Random displacement of each lattice point, as a fraction of Δx.
    #[serde(default)]
    pub jitter: f32,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f32; 3],
}

impl BubbleSpec {
    /// The name of the bubble at `index`.
    pub fn name_at(&self, index: usize) -> String {
        self.name.clone().unwrap_or_else(|| format!("bubble{index}"))
    }

    /// The film volume (m³) the entry asks for.
    pub fn film_volume(&self) -> f64 {
        match (self.film_volume, self.film_thickness) {
            (Some(v), _) => v as f64,
            (None, Some(t)) => t as f64 * 4.0 * std::f64::consts::PI * (self.radius as f64).powi(2),
            (None, None) => 0.0,
        }
    }

    /// The fluid volume the bubble fills, as a `[[fluid]]` entry of its gas.
    pub fn as_fluid(&self) -> FluidSpec {
        FluidSpec {
            phase: self.gas_phase.clone(),
            shape: Shape::Sphere { centre: self.centre, radius: self.radius },
            jitter: self.jitter,
            velocity: self.velocity,
        }
    }
}

/// `[[emitter]]`: a circular nozzle that emits fluid along `direction` at `speed` from
/// `start` to `end` (crate::emitter).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EmitterSpec {
    /// Phase of the emitted particles (a fluid phase).
    pub phase: String,
    /// Centre of the nozzle's disc (m).
    pub centre: [f32; 3],
    /// Direction of the stream (normalised by the simulator).
    pub direction: [f32; 3],
    /// Nozzle radius (m).
    pub radius: f32,
    /// Stream speed (m/s).
    pub speed: f32,
    /// When it opens (s).
    #[serde(default)]
    pub start: f32,
    /// When it closes (s; default: the end of the run).
    #[serde(default)]
    pub end: Option<f32>,
    /// Blowing bubbles (Fig. 9): the stream is a gas whose surface particles carry a film of
    /// this fluid phase at the constant fraction `film_fraction` (the paper's "constant
    /// fraction", §5), so the stream pinches into bubbles as a jet pinches into drops.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub film_phase: Option<String>,
    /// The film fraction a of the stream's surface particles, in (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub film_fraction: Option<f32>,
}

impl EmitterSpec {
    /// Its nozzle, closing at `end` or at the scene's `duration`.
    pub fn nozzle(&self, duration: f32) -> crate::emitter::Nozzle {
        crate::emitter::Nozzle {
            centre: self.centre.into(),
            direction: self.direction.into(),
            radius: self.radius,
            speed: self.speed,
            start: self.start,
            end: self.end.unwrap_or(duration),
        }
    }
}

/// `[[pop]]`: removes a bubble's particles at a time, so that a cluster rearranges (Fig. 10).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PopSpec {
    /// The bubble's name.
    pub bubble: String,
    /// When (s): the first step that starts at or after this time removes it.
    pub time: f32,
}

/// How Δt is chosen.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TimeStepMode {
    /// Δt = 1/(fps·substeps).
    #[default]
    Fixed,
    /// Δt = min(frame/substeps, cfl_number·Δx/v_max), landing exactly on frame times.
    Adaptive,
}

/// `[[phase]]`: a material.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Name that fluids and solids refer to.
    pub name: String,
    /// Fluid or solid.
    pub kind: PhaseKind,
    /// ρ0 in kg/m³.
    #[serde(default = "default_rest_density")]
    pub rest_density: f32,
    /// Kinematic viscosity ν in m²/s; for a solid, the friction its wall exerts on fluid.
    #[serde(default)]
    pub viscosity: f32,
    /// Preview colour, linear RGB in [0, 1].
    #[serde(default = "default_color")]
    pub color: [f32; 3],
}

/// `[[fluid]]`: a volume of one fluid phase.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// Phase name (a fluid phase).
    pub phase: String,
    /// Box or sphere.
    pub shape: Shape,
    /// Random displacement of each lattice point, as a fraction of Δx (0 = perfect lattice).
    #[serde(default)]
    pub jitter: f32,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f32; 3],
}

/// `[[solid]]`: a static solid sampled into boundary particles.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolidSpec {
    /// Phase name (a solid phase).
    pub phase: String,
    /// Plane, box or sphere.
    pub shape: Shape,
    /// For boxes and spheres: true = a container (fluid inside), false = an obstacle.
    #[serde(default)]
    pub inside: bool,
    /// Number of particle layers, growing away from the fluid side. Two by default: through
    /// one layer, fluid under pressure squeezes between the particles.
    #[serde(default = "default_layers")]
    pub layers: u32,
    /// Half-spaces that cut the sampled solid: only particles on the side each normal points
    /// to are kept (an egg shell's crack, a bottle's opening).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub keep: Vec<HalfSpace>,
    /// Kinematic motion (crate::kinematics): poses at times, strictly increasing; none = static.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub keyframes: Vec<KeyframeSpec>,
    /// The centre of the keyframes' rotations (default: the centre of the shape's bounds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pivot: Option<[f32; 3]>,
}

impl SolidSpec {
    /// A static solid of one shape, nothing cut away.
    pub fn new(phase: &str, shape: Shape, inside: bool, layers: u32) -> Self {
        Self { phase: phase.into(), shape, inside, layers, keep: Vec::new(), keyframes: Vec::new(), pivot: None }
    }

    /// True when a point of the sampled solid survives the `keep` cuts.
    pub fn keeps(&self, p: glam::Vec3) -> bool {
        self.surface().keeps(p)
    }

    /// Its surface, as sampling and the wall guard take it.
    pub fn surface(&self) -> crate::geometry::SolidSurface<'_> {
        crate::geometry::SolidSurface {
            shape: &self.shape,
            inside: self.inside,
            layers: self.layers,
            keep: &self.keep,
            moves: !self.keyframes.is_empty(),
        }
    }
}

/// `[output]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSettings {
    /// Output directory (default `out/<scene name>`); `sphrs run --out` overrides it.
    #[serde(default)]
    pub directory: Option<String>,
    /// Frame formats written: "ply" and/or "vtk".
    #[serde(default = "default_formats")]
    pub formats: Vec<FrameFormat>,
    /// Write boundary particles into the frames too (kind = 1).
    #[serde(default = "default_true")]
    pub include_boundary: bool,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self { directory: None, formats: default_formats(), include_boundary: true }
    }
}

/// `[camera]`: the preview renderer's pinhole camera and what it colours by.
///
/// `position` and `look_at` are each optional: without `look_at` the camera looks at the
/// centre of the scene's bounds; without `position` it stands on the automatic camera's
/// oblique line through `look_at`, at the distance that frames the scene.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CameraSettings {
    /// Eye position (m).
    #[serde(default)]
    pub position: Option<[f32; 3]>,
    /// The point the camera looks at (m).
    #[serde(default)]
    pub look_at: Option<[f32; 3]>,
    /// The direction that is up in the image (default +y).
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    #[serde(default = "default_fov")]
    pub fov_deg: f32,
    /// Image width in pixels.
    #[serde(default = "default_width")]
    pub width: u32,
    /// Image height in pixels.
    #[serde(default = "default_height")]
    pub height: u32,
    /// What the particles are coloured by.
    #[serde(default)]
    pub colour_by: ColourBy,
    /// A fixed `[low, high]` range for an attribute colouring (default: the frame's range).
    #[serde(default)]
    pub colour_range: Option<[f32; 2]>,
    /// Draw boundary (solid) particles.
    #[serde(default = "default_true")]
    pub show_boundary: bool,
}

impl CameraSettings {
    /// Unit vector from the look-at point towards the automatic camera: 30° round +y from
    /// +z and 25° up, an oblique view that shows three faces of a box-shaped scene.
    pub const AUTO_DIRECTION: [f32; 3] = [0.453_153_9, 0.422_618_26, 0.784_885_6];

    /// The smallest image side in pixels.
    pub const MIN_SIZE: u32 = 16;
    /// The largest image side in pixels.
    pub const MAX_SIZE: u32 = 8192;
}

impl Default for CameraSettings {
    fn default() -> Self {
        Self {
            position: None,
            look_at: None,
            up: default_up(),
            fov_deg: default_fov(),
            width: default_width(),
            height: default_height(),
            colour_by: ColourBy::default(),
            colour_range: None,
            show_boundary: true,
        }
    }
}

/// What the preview renderer colours particles by.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ColourBy {
    /// The phase's `color`.
    #[default]
    Phase,
    /// Density (kg/m³).
    Density,
    /// Pressure (Pa).
    Pressure,
    /// Speed |v| (m/s).
    Speed,
    /// The surface detector's 0/1 flag.
    Surface,
    /// A bubble film particle's film fraction in [0, 1].
    Film,
}

impl ColourBy {
    /// Every choice, in documentation order.
    pub const ALL: [ColourBy; 6] =
        [ColourBy::Phase, ColourBy::Density, ColourBy::Pressure, ColourBy::Speed, ColourBy::Surface, ColourBy::Film];

    /// The name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ColourBy::Phase => "phase",
            ColourBy::Density => "density",
            ColourBy::Pressure => "pressure",
            ColourBy::Speed => "speed",
            ColourBy::Surface => "surface",
            ColourBy::Film => "film",
        }
    }
}

impl std::str::FromStr for ColourBy {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL.into_iter().find(|c| c.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|c| c.name()).collect();
            format!("unknown colouring \"{s}\"; expected one of {}", names.join(", "))
        })
    }
}

fn default_support_ratio() -> f32 {
    2.0
}
fn default_gravity() -> [f32; 3] {
    [0.0, -9.81, 0.0]
}
fn default_fps() -> f32 {
    50.0
}
fn default_substeps() -> u32 {
    10
}
fn default_cfl() -> f32 {
    0.4
}
fn default_duration() -> f32 {
    2.0
}
fn default_seed() -> u64 {
    1
}
fn default_interaction_ratio() -> f32 {
    1.4
}
fn default_max_density_error() -> f32 {
    0.01
}
fn default_min_iterations() -> u32 {
    3
}
fn default_max_iterations() -> u32 {
    50
}
fn default_rest_density() -> f32 {
    1000.0
}
fn default_color() -> [f32; 3] {
    [0.3, 0.5, 0.9]
}
fn default_layers() -> u32 {
    2
}
fn default_formats() -> Vec<FrameFormat> {
    vec![FrameFormat::Ply, FrameFormat::Vtk]
}
fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f32 {
    40.0
}
fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}
fn default_true() -> bool {
    true
}
