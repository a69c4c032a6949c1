//! Smooth walls on the device (`simulation.boundary = "smooth"`): the `Walls` uniform of
//! `shaders/walls.wgsl`, built from sph-core's [`SmoothWalls`] — each wall's geometry, its
//! cuts, and the slab profile and edge correction the CPU tabulates, copied sample for sample
//! so that both backends interpolate the same tables. What it cannot hold (mesh walls, moving
//! walls, walls of several thicknesses, more than [`MAX_WALLS`] walls or [`MAX_CUTS`] cuts) is
//! named by [`unsupported`] before a run starts.

use sph_core::glam::Vec3;
use sph_core::wall::surface::WallGeometry;
use sph_core::wall::{SmoothWalls, WallSolid, edge, profile};

/// The most smooth walls and cuts a GPU scene has (`MAX_WALLS`, `MAX_CUTS` of the shader).
pub const MAX_WALLS: usize = 16;
pub const MAX_CUTS: usize = 32;

const PROFILE_SAMPLES: usize = profile::INTERVALS + 2;
const EDGE_NODES: usize = edge::STEPS + 1;
const WALL_WORDS: usize = 6 * 4;
const HEADER_WORDS: usize = 3 * 4;
const CUT_WORDS: usize = MAX_CUTS * 2 * 4;
const PROFILE_WORDS: usize = PROFILE_SAMPLES * 2 * 4;
const EDGE_WORDS: usize = EDGE_NODES * EDGE_NODES * 2 + 2;
/// Words of the uniform (its struct's size over 4).
const WORDS: usize = HEADER_WORDS + MAX_WALLS * WALL_WORDS + CUT_WORDS + PROFILE_WORDS + EDGE_WORDS;

// The shader's table sizes and MAX_CONTACTS are literals: keep them with the CPU's.
const _: () = assert!(PROFILE_SAMPLES == 1026 && EDGE_NODES == 49 && sph_core::wall::MAX_TOUCHES == 4);

/// What of the smooth walls `list` this backend does not have, if anything.
pub fn unsupported(list: &[WallSolid]) -> Option<String> {
    let meshes = list.iter().filter(|w| matches!(w.geometry, WallGeometry::Mesh { .. })).count();
    let cuts: usize = list.iter().map(|w| w.keep.len()).sum();
    // One profile per thickness, as `SmoothWalls` builds them.
    let thick = list.iter().filter(|w| w.thickness != list[0].thickness).count();
    if meshes > 0 {
        Some(format!("smooth walls on mesh solids ({meshes} in the scene)"))
    } else if thick > 0 {
        Some(format!("smooth walls of different thicknesses (layers; {thick} solids differ from the first)"))
    } else if list.len() > MAX_WALLS {
        Some(format!("more than {MAX_WALLS} smooth walls (the scene has {})", list.len()))
    } else if cuts > MAX_CUTS {
        Some(format!("more than {MAX_CUTS} cuts of smooth walls (the scene has {cuts})"))
    } else {
        None
    }
}

/// The `Walls` uniform of `walls` (a placeholder vec4 without walls); `guard`: whether the wall
/// guard runs. [`unsupported`] must have passed on its walls.
pub fn uniform_words(walls: &SmoothWalls, guard: bool) -> Vec<u32> {
    let list = walls.walls();
    if list.is_empty() {
        // No pass reads it then: one vec4 rather than 54 KB.
        return vec![0; 4];
    }
    let mut words = vec![0u32; WORDS];
    let f = |v: f32| v.to_bits();
    let v4 = |v: Vec3, w: f32| [f(v.x), f(v.y), f(v.z), f(w)];
    let profile = &walls.profiles()[0];
    let (behind, reach) = walls.window();
    let edge = walls.edge(0);
    let (start, steps, edge_reach) = edge.map_or((0.0, 0.0, 0.0), edge::EdgeProfile::grid);
    words[..4].copy_from_slice(&[f(profile.thickness()), f(reach), f(profile.steps_per_metre()), f(behind)]);
    words[4..8].copy_from_slice(&[f(start), f(steps), f(edge_reach), f(edge.is_some() as u32 as f32)]);
    words[8..12].copy_from_slice(&[list.len() as u32, guard as u32, f(list[0].fade), 0]);
    let mut cut = 0usize;
    for (k, wall) in list.iter().enumerate() {
        let (kind, inside, a, b, c, d) = match wall.geometry {
            WallGeometry::Plane { point, normal, t1, t2, half } => {
                (0, false, v4(point, 0.0), v4(normal, 0.0), v4(t1, half[0]), v4(t2, half[1]))
            }
            WallGeometry::BoxContainer { min, max } => (1, true, v4(min, 0.0), v4(max, 0.0), [0; 4], [0; 4]),
            WallGeometry::BoxObstacle { min, max } => (2, false, v4(min, 0.0), v4(max, 0.0), [0; 4], [0; 4]),
            WallGeometry::Sphere { centre, radius, inside } => (3, inside, v4(centre, radius), [0; 4], [0; 4], [0; 4]),
            WallGeometry::Analytic { sdf: sph_core::geometry::sdf::Sdf::Ellipsoid { centre, radii }, inside } => {
                (4, inside, v4(centre, 0.0), v4(radii, 0.0), [0; 4], [0; 4])
            }
            WallGeometry::Analytic {
                sdf: sph_core::geometry::sdf::Sdf::Cylinder { base, axis, height, radius, capped },
                inside,
            } => (5, inside, v4(base, height), v4(axis, radius), [f(capped as u32 as f32), 0, 0, 0], [0; 4]),
            WallGeometry::Mesh { .. } => unreachable!("refused by `unsupported`"),
        };
        let cuts = wall.keep.len();
        let head = [kind, inside as u32, wall.phase as u32, (cut as u32) | ((cuts as u32) << 16)];
        let guarded = walls.guards(k) as u32 as f32;
        let slot = HEADER_WORDS + k * WALL_WORDS;
        words[slot..slot + WALL_WORDS]
            .copy_from_slice(&[head, a, b, c, d, [f(wall.thickness), f(wall.spacing), f(guarded), 0]].concat());
        for h in &wall.keep {
            let at = HEADER_WORDS + MAX_WALLS * WALL_WORDS + cut * 8;
            words[at..at + 8].copy_from_slice(&[v4(h.point.into(), 0.0), v4(h.normal.into(), 0.0)].concat());
            cut += 1;
        }
    }
    let at = HEADER_WORDS + MAX_WALLS * WALL_WORDS + CUT_WORDS;
    for (k, t) in profile.samples().iter().enumerate() {
        let terms = [
            t.number,
            t.gradient,
            t.adhesion,
            t.friction_normal,
            t.friction_tangential,
            t.hydrostatic_normal,
            t.hydrostatic_tangential,
            0.0,
        ];
        words[at + 8 * k..at + 8 * k + 8].copy_from_slice(&terms.map(f));
    }
    if let Some(edge) = edge {
        let at = at + PROFILE_WORDS;
        for (k, node) in edge.samples().iter().enumerate() {
            words[at + 2 * k] = f(node[0]);
            words[at + 2 * k + 1] = f(node[1]);
        }
    }
    words
}
