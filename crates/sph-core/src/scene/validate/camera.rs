//! `[camera]`: the view a render of the scene uses, checked with the rest of the scene so that
//! a camera the renderer cannot use fails at load.

use super::{Issue, key};
use crate::scene::CameraSettings;

/// `[camera]`: finite vectors, a view direction (the eye away from the point it looks at), an
/// up vector not along it, a field of view and an image size the renderer can use. Where
/// `look_at` or `position` is omitted, the automatic choice stands in for it (the centre of
/// `bounds`, the oblique [`CameraSettings::AUTO_DIRECTION`]).
pub fn check_camera(camera: &CameraSettings, bounds: (glam::Vec3, glam::Vec3), issues: &mut Vec<Issue>) {
    let at = |k: &str| vec![key("camera"), key(k)];
    let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
    let finite = |v: &[f32; 3]| v.iter().all(|x| x.is_finite());
    let mut vectors_ok = true;
    for (name, v) in [("position", camera.position), ("look_at", camera.look_at), ("up", Some(camera.up))] {
        if let Some(v) = v
            && !finite(&v)
        {
            bad(name, format!("must be three finite numbers in m, got {v:?}"));
            vectors_ok = false;
        }
    }
    let up = glam::Vec3::from(camera.up);
    if vectors_ok && up.length() < 1e-6 {
        bad("up", "must be a non-zero vector (default [0, 1, 0])".into());
    } else if vectors_ok {
        let target = camera.look_at.map(glam::Vec3::from).unwrap_or(0.5 * (bounds.0 + bounds.1));
        let view = match camera.position {
            Some(p) => target - glam::Vec3::from(p),
            None => -glam::Vec3::from(CameraSettings::AUTO_DIRECTION),
        };
        if view.length() < 1e-6 {
            let what = if camera.look_at.is_some() { "look_at" } else { "the centre of the scene's bounds" };
            bad(
                "position",
                format!("must differ from {what} ({:?}): the camera needs a direction to look in", target.to_array()),
            );
        } else if view.normalize().cross(up.normalize()).length() < 1e-3 {
            bad(
                "up",
                format!(
                    "{:?} is parallel to the view direction {:?}; give an up vector across it (e.g. [0, 0, 1] for a camera looking down)",
                    camera.up,
                    view.normalize().to_array()
                ),
            );
        }
    }
    if !(camera.fov_deg.is_finite() && camera.fov_deg > 1.0 && camera.fov_deg < 170.0) {
        bad(
            "fov_deg",
            format!("the vertical field of view must be within (1°, 170°) (default 40), got {}", camera.fov_deg),
        );
    }
    let sizes = CameraSettings::MIN_SIZE..=CameraSettings::MAX_SIZE;
    for (name, v) in [("width", camera.width), ("height", camera.height)] {
        if !sizes.contains(&v) {
            bad(
                name,
                format!(
                    "must be within {}..={} pixels (default 640×480), got {v}",
                    CameraSettings::MIN_SIZE,
                    CameraSettings::MAX_SIZE
                ),
            );
        }
    }
    if let Some([lo, hi]) = camera.colour_range
        && !(lo.is_finite() && hi.is_finite() && lo < hi)
    {
        bad("colour_range", format!("must be [low, high] with finite low < high, got [{lo}, {hi}]"));
    }
}
