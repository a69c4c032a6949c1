//! The preview renderer: deterministic CPU splatting of a frame's particles as shaded
//! spheres, PNG per frame, a contact sheet of a run and an MP4 through ffmpeg when it is
//! installed (see docs/rendering.md).
//!
//! - [`camera`]: the pinhole camera from a scene's `[camera]`, or framed automatically.
//! - [`colour`]: sRGB, the viridis map, phase and attribute colours.
//! - [`splat`]: the tiled, ray-traced sphere rasteriser (identical output at any thread count).
//! - [`surface`]: liquid surfaces (meshes reconstructed per phase) instead of fluid spheres,
//!   bubble films translucent.
//! - [`sheet`] and [`font`]: the contact sheet and its 5×7 digit labels.
//! - [`video`]: the ffmpeg command.
//! - [`preview`]: a run directory's `preview/` folder, frame by frame (`sphrs render`,
//!   `sphrs run --preview`).
//!
//! ```no_run
//! use sphrs::render::{self, Camera, Style};
//! let scene = sphrs::scene::SceneSource::from_file("scenes/dam_break.toml")?.load(&[])?.0;
//! let sim = sphrs::Simulation::new(scene.clone())?;
//! let (camera, style) = render::setup(Some(&scene), &Default::default(), None)?;
//! let frame = render::render(&sim.snapshot(true), &camera, &style)?;
//! frame.image.save("frame.png")?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod camera;
pub mod colour;
pub mod font;
pub mod preview;
pub mod sheet;
pub mod splat;
pub mod surface;
pub mod video;

pub use camera::Camera;
pub use colour::Colouring;
pub use preview::Preview;

use image::RgbaImage;
use rayon::prelude::*;
use sph_core::Scene;
use sph_core::glam::Vec3;
use sph_core::io::{KIND_BOUNDARY, Snapshot};
use sph_core::scene::CameraSettings;

/// Why a frame could not be rendered or written.
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// A camera setting the renderer cannot use (the message names the key).
    Camera(String),
    /// No particle of the frame lands in the image.
    SeesNothing {
        /// Particles the renderer tried to draw (boundary ones only when shown).
        particles: usize,
        /// Image size.
        width: u32,
        /// Image size.
        height: u32,
        /// Eye position.
        eye: [f32; 3],
        /// View direction.
        forward: [f32; 3],
    },
    /// A file or directory problem, naming the path.
    Io {
        /// The file or directory.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// Something wrong with one frame, naming its file.
    Frame {
        /// The frame's file.
        path: String,
        /// What went wrong.
        error: Box<RenderError>,
    },
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Camera(m) => f.write_str(m),
            RenderError::SeesNothing { particles, width, height, eye, forward } => write!(
                f,
                "`camera`: the camera sees nothing: none of the frame's {particles} particles lands in its \
                 {width}×{height} image (eye at {eye:?}, looking along {forward:?}); aim camera.look_at at the \
                 particles, or remove [camera] for the automatic view"
            ),
            RenderError::Io { path, message } => write!(f, "{path}: {message}"),
            RenderError::Frame { path, error } => write!(f, "{path}: {error}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// How particles look: colours, which are drawn and their size.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Phase or attribute colours.
    pub colouring: Colouring,
    /// Draw boundary particles (as the cutaway backdrop, see [`splat`]).
    pub show_boundary: bool,
    /// Sphere radius in m: half the particle spacing, so that a lattice of spheres touches.
    pub radius: f32,
    /// Draw the fluid as its reconstructed surfaces instead of spheres.
    pub surfaces: Option<SurfaceStyle>,
}

/// How the fluid is drawn as surfaces.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceStyle {
    /// The reconstruction.
    pub settings: sph_mesh::MeshSettings,
    /// Phases drawn as translucent films: the gas of bubbles, whose surface is the film.
    pub film_phases: Vec<u32>,
}

impl SurfaceStyle {
    /// Surfaces at the scene's spacing with `settings`; the scene's bubble gases (and the
    /// gas of film-forming emitters) are films.
    pub fn of_scene(scene: &Scene, settings: sph_mesh::MeshSettings) -> Self {
        let index = |name: &str| scene.phases.iter().position(|p| p.name == name).map(|k| k as u32);
        let bubbles = scene.bubbles.iter().filter_map(|b| index(&b.gas_phase));
        let streams = scene.emitters.iter().filter(|e| e.film_phase.is_some()).filter_map(|e| index(&e.phase));
        let mut film_phases: Vec<u32> = bubbles.chain(streams).collect();
        film_phases.sort_unstable();
        film_phases.dedup();
        Self { settings, film_phases }
    }
}

/// One rendered frame.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// 8-bit sRGB, alpha 255 everywhere.
    pub image: RgbaImage,
    /// Pixels some particle covers.
    pub covered_pixels: usize,
    /// Particles drawn whose sphere's screen rectangle meets the image.
    pub particles_in_view: usize,
}

impl Rendered {
    /// Covered pixels over all pixels.
    pub fn coverage(&self) -> f64 {
        self.covered_pixels as f64 / (self.image.width() as f64 * self.image.height() as f64)
    }

    /// [`fnv1a64`] of the RGBA bytes: equal images, equal hashes.
    pub fn hash(&self) -> u64 {
        fnv1a64(self.image.as_raw())
    }
}

/// 64-bit FNV-1a, a dependency-free hash for comparing images in tests and logs.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// Renders `snap` through `camera` in `style`.
///
/// Fails with [`RenderError::SeesNothing`] when no drawn particle covers a pixel.
pub fn render(snap: &Snapshot, camera: &Camera, style: &Style) -> Result<Rendered, RenderError> {
    snap.checked_len().map_err(|e| RenderError::Camera(format!("malformed frame: {e}")))?;
    let colours = style.colouring.colours(snap);
    let spheres_for_fluid = style.surfaces.is_none();
    let drawn = |i: usize| {
        if snap.kind[i] == KIND_BOUNDARY { style.show_boundary } else { spheres_for_fluid }
    };
    let candidates = (0..snap.len()).filter(|&i| drawn(i)).count();
    // Projection is per particle and order-preserving (collect keeps indices in order).
    let splats: Vec<splat::Splat> = (0..snap.len())
        .into_par_iter()
        .filter_map(|i| {
            if !drawn(i) {
                return None;
            }
            let centre = camera.to_camera(Vec3::from(snap.position[i]));
            let rect = camera.sphere_pixels(centre, style.radius)?;
            Some(splat::Splat { centre, colour: colours[i], boundary: snap.kind[i] == KIND_BOUNDARY, rect })
        })
        .collect();
    let mut raster = splat::rasterise(camera, &splats, style.radius);
    let mut in_view = splats.len();
    if let Some(surfaces) = &style.surfaces {
        let meshes = sph_mesh::reconstruct(snap, &surfaces.settings).map_err(|e| RenderError::Camera(e.to_string()))?;
        let layers: Vec<surface::SurfaceLayer<'_>> = meshes
            .iter()
            .map(|s| surface::SurfaceLayer {
                mesh: &s.mesh,
                colour: style.colouring.phase_colour(s.phase, false),
                film: surfaces.film_phases.contains(&s.phase),
            })
            .collect();
        in_view += meshes.iter().map(|s| s.particles).sum::<usize>();
        let drawn = surface::rasterise_surfaces(camera, &layers);
        let background = colour::BACKGROUND_SRGB.map(|c| colour::srgb_to_linear(c as f32 / 255.0));
        for p in 0..raster.pixels.len() {
            let behind = raster.pixels[p].map(|c| (raster.depth[p], c));
            raster.pixels[p] = drawn.composite(p, behind, background);
        }
    }
    let covered = raster.covered();
    if covered == 0 {
        return Err(RenderError::SeesNothing {
            particles: candidates,
            width: camera.width(),
            height: camera.height(),
            eye: camera.eye().to_array(),
            forward: camera.forward().to_array(),
        });
    }
    let bg = colour::BACKGROUND_SRGB;
    let mut bytes = Vec::with_capacity(raster.pixels.len() * 4);
    for p in &raster.pixels {
        match p {
            Some(c) => bytes.extend([colour::to_srgb8(c[0]), colour::to_srgb8(c[1]), colour::to_srgb8(c[2]), 255]),
            None => bytes.extend([bg[0], bg[1], bg[2], 255]),
        }
    }
    let image = RgbaImage::from_raw(camera.width(), camera.height(), bytes).expect("one RGBA quad per pixel");
    Ok(Rendered { image, covered_pixels: covered, particles_in_view: in_view })
}

/// Axis-aligned bounds of the particles drawn (boundary ones when `with_boundary`), ignoring
/// non-finite positions; `None` when there are none.
pub fn particle_bounds(snap: &Snapshot, with_boundary: bool) -> Option<(Vec3, Vec3)> {
    let mut it = (0..snap.len())
        .filter(|&i| with_boundary || snap.kind[i] != KIND_BOUNDARY)
        .map(|i| Vec3::from(snap.position[i]))
        .filter(|p| p.is_finite());
    let first = it.next()?;
    Some(it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
}

/// The particle spacing of a frame when no scene says it: the median nearest-neighbour
/// distance of up to 256 particles picked at an even stride (brute force, O(256·n), a few
/// ms at 100k particles; deterministic).
pub fn estimate_spacing(snap: &Snapshot) -> Option<f32> {
    let pts: Vec<Vec3> = snap.position.iter().map(|&p| Vec3::from(p)).filter(|p| p.is_finite()).collect();
    if pts.len() < 2 {
        return None;
    }
    let stride = pts.len().div_ceil(256);
    let mut nearest: Vec<f32> = (0..pts.len())
        .step_by(stride)
        .collect::<Vec<_>>()
        .par_iter()
        .map(|&i| {
            pts.iter()
                .enumerate()
                .filter(|&(j, q)| j != i && *q != pts[i])
                .map(|(_, q)| q.distance_squared(pts[i]))
                .fold(f32::INFINITY, f32::min)
        })
        .filter(|d| d.is_finite())
        .map(f32::sqrt)
        .collect();
    if nearest.is_empty() {
        return None;
    }
    nearest.sort_by(f32::total_cmp);
    Some(nearest[nearest.len() / 2])
}

/// The camera and style for a run: from `settings` (a scene's `[camera]` with any
/// command-line changes), the scene's bounds (padded by its boundary layers), phase colours
/// and spacing when there is a scene, else the bounds and estimated spacing of `first_frame`.
pub fn setup(
    scene: Option<&Scene>,
    settings: &CameraSettings,
    first_frame: Option<&Snapshot>,
) -> Result<(Camera, Style), RenderError> {
    let from_frame = first_frame.and_then(|f| particle_bounds(f, settings.show_boundary));
    let bounds = match (scene, from_frame) {
        (Some(s), _) => {
            // The shapes' bounds, grown by the boundary layers sampled outside them and a
            // sphere radius, so that the automatic framing keeps the outer walls whole.
            let (lo, hi) = sph_core::scene::validate::scene_bounds(s);
            let layers = s.solids.iter().map(|d| d.layers).max().unwrap_or(0);
            let pad = (layers as f32 + 0.5) * s.simulation.particle_spacing;
            (lo - Vec3::splat(pad), hi + Vec3::splat(pad))
        }
        (None, Some(b)) => b,
        (None, None) => (Vec3::splat(-1.0), Vec3::splat(1.0)),
    };
    let spacing = match scene {
        Some(s) => Some(s.simulation.particle_spacing),
        None => first_frame.and_then(estimate_spacing),
    };
    // Without a scene or a second particle to measure, 1/100 of the view's extent.
    let spacing =
        spacing.filter(|d| d.is_finite() && *d > 0.0).unwrap_or(0.01 * (bounds.1 - bounds.0).length().max(1e-3));
    let camera = Camera::from_settings(settings, bounds)?;
    let colouring = Colouring::new(settings.colour_by, settings.colour_range, scene);
    Ok((camera, Style { colouring, show_boundary: settings.show_boundary, radius: 0.5 * spacing, surfaces: None }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::scene::ColourBy;

    fn lattice(n: usize, dx: f32) -> Snapshot {
        let mut s = Snapshot::default();
        for k in 0..n * n * n {
            let (x, y, z) = (k % n, (k / n) % n, k / (n * n));
            s.position.push([x as f32 * dx, y as f32 * dx, z as f32 * dx]);
            s.velocity.push([0.0, x as f32, 0.0]);
            s.density.push(1000.0);
            s.pressure.push(y as f32);
            s.id.push(k as u32);
            s.phase.push(0);
            s.kind.push(0);
            s.surface.push(0);
            s.film.push(0.0);
        }
        s
    }

    #[test]
    fn spacing_estimate_finds_the_lattice_step() {
        let snap = lattice(10, 0.05);
        let d = estimate_spacing(&snap).unwrap();
        assert!((d - 0.05).abs() < 1e-5, "{d}");
        assert_eq!(estimate_spacing(&Snapshot::default()), None);
    }

    #[test]
    fn auto_setup_frames_the_particles() {
        let snap = lattice(6, 0.1);
        let settings = CameraSettings { colour_by: ColourBy::Speed, ..Default::default() };
        let (camera, style) = setup(None, &settings, Some(&snap)).unwrap();
        assert!((style.radius - 0.05).abs() < 1e-5);
        let frame = render(&snap, &camera, &style).unwrap();
        assert_eq!(frame.particles_in_view, 216);
        let b = colour::BACKGROUND_SRGB;
        assert_eq!(frame.image.get_pixel(0, 0).0, [b[0], b[1], b[2], 255], "the corner is background");
        println!("auto camera over a 6³ lattice: coverage {:.3}, hash {:016x}", frame.coverage(), frame.hash());
        assert!(frame.coverage() > 0.05 && frame.coverage() < 0.9, "{}", frame.coverage());
    }

    #[test]
    fn fnv_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
