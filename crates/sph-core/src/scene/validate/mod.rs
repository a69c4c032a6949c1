//! Validation of a deserialized scene: everything a run relies on is checked before it starts,
//! and every problem names its key and what would be valid.
//!
//! One file per scene section; [`validate`] runs their checks in a fixed order, which is the
//! order the problems are reported in.

mod bounds;
mod bubbles;
pub mod budget;
mod calibration;
mod camera;
mod emitters;
mod fluids;
mod interactions;
mod phases;
mod shape;
mod simulation;
mod solids;

pub use bounds::{TimeStepBounds, scene_bounds, shape_bounds, solid_bounds, time_step_bounds};
pub use bubbles::MIN_BUBBLE_RADIUS_DX;
pub use budget::MAX_PARTICLES;
pub use camera::check_camera;

use super::path::{Segment, display_path};
use super::{FORMAT, Scene};
use crate::error::{Problem, SceneError};

/// A problem found by validation, before it is given a line.
#[derive(Clone, Debug, PartialEq)]
pub struct Issue {
    /// Key path of the offending value.
    pub path: Vec<Segment>,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// The error for validation issues, each given the line `locate` finds for its path.
pub fn issues_error(origin: &str, issues: Vec<Issue>, locate: &dyn Fn(&[Segment]) -> Option<usize>) -> SceneError {
    SceneError {
        origin: origin.to_owned(),
        problems: issues
            .into_iter()
            .map(|i| Problem { line: locate(&i.path), key: display_path(&i.path), message: i.message })
            .collect(),
    }
}

/// Something legal but probably unintended.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning(pub String);

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn key(k: &str) -> Segment {
    Segment::Key(k.to_owned())
}

fn positive(v: f32) -> bool {
    v.is_finite() && v > 0.0
}

/// Checks a scene. Returns its warnings, or every problem found.
pub fn validate(scene: &Scene) -> Result<Vec<Warning>, Vec<Issue>> {
    let mut issues = Vec::new();
    check_format(scene, &mut issues);
    check_name_and_output(scene, &mut issues);
    let sim = &scene.simulation;
    simulation::check_settings(sim, &mut issues);
    simulation::check_dpd(sim, &mut issues);
    simulation::check_solver(&sim.solver, &mut issues);
    let phases = phases::check_phases(scene, &mut issues);
    fluids::check_fluids(scene, &phases, &mut issues);
    solids::check_solids(scene, &phases, &mut issues);
    bubbles::check_bubble_phases(scene, &phases, &mut issues);
    interactions::check_interactions(scene, &phases.kinds, &mut issues);
    simulation::check_surface(&sim.surface, &mut issues);
    let bubble_names = bubbles::check_bubbles(scene, &mut issues);
    bubbles::check_pops(scene, &bubble_names, &mut issues);
    emitters::check_emitters(scene, &phases, &mut issues);
    budget::check_budget(scene, &mut issues);
    if let Some(camera) = &scene.camera {
        check_camera(camera, scene_bounds(scene), &mut issues);
    }

    // The warnings and the CFL bound read figures (calibration conditions, bounds, speeds)
    // that a scene with problems does not define.
    let mut warnings = Vec::new();
    if issues.is_empty() {
        interactions::warn_unset_pairs(scene, &mut warnings);
        calibration::warn_surface_tension(scene, &mut warnings);
        calibration::warn_wetting(scene, &mut warnings);
        simulation::check_time_step(scene, &mut issues);
        solids::warn_no_solids(scene, &mut warnings);
    }
    if issues.is_empty() { Ok(warnings) } else { Err(issues) }
}

/// `format` must be the one this version reads.
/// The scene's `name` names the default output directory `out/<name>`, so it must be one plain
/// file-name component; `[output] formats` must name at least one format.
fn check_name_and_output(scene: &Scene, issues: &mut Vec<Issue>) {
    if let Some(name) = &scene.name {
        let component = !name.is_empty()
            && name != "."
            && name != ".."
            && !name.contains(['/', '\\', '\0'])
            && !name.chars().any(char::is_control);
        if !component {
            issues.push(Issue {
                path: vec![key("name")],
                message: format!(
                    "{name:?} is not a plain name: the default output directory is out/<name>, so it may not be empty, \
                     \".\" or \"..\", or hold a path separator or control character; set [output] directory (or --out) \
                     to choose where frames go"
                ),
            });
        }
    }
    if scene.output.formats.is_empty() {
        issues.push(Issue {
            path: vec![key("output"), key("formats")],
            message: "is empty, so the run would write no frames: give at least one of \"ply\", \"vtk\"".into(),
        });
    }
}

fn check_format(scene: &Scene, issues: &mut Vec<Issue>) {
    if scene.format != FORMAT {
        issues.push(Issue {
            path: vec![key("format")],
            message: format!("unsupported format \"{}\": this version reads \"{FORMAT}\"", scene.format),
        });
    }
}
