//! The preview camera: a pinhole looking along +z of its own frame, built from a scene's
//! `[camera]` or framed automatically, and the exact screen bounds of a projected sphere.

use super::RenderError;
use sph_core::glam::Vec3;
use sph_core::scene::CameraSettings;

/// A resolved pinhole camera. Camera space has x right, y up and z forward (depth); image
/// rows go down, so pixel (i, j) has its centre at x = i + ½ − W/2, y = H/2 − (j + ½) in
/// focal-plane units.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    eye: Vec3,
    right: Vec3,
    up: Vec3,
    forward: Vec3,
    /// Focal length in pixels: (H/2) / tan(fov/2).
    focal: f32,
    width: u32,
    height: u32,
}

/// How much room the automatic framing leaves around the bounds (5 % of the distance).
const FRAMING_MARGIN: f32 = 1.05;

impl Camera {
    /// A camera at `eye` looking at `target` with `up` as the image's up, a vertical field of
    /// view of `fov_deg` and a `width`×`height` image.
    ///
    /// Fails naming `camera.position` when the eye is at the target, `camera.up` when up is
    /// along the view direction, and the size or field of view when out of range.
    pub fn look_at(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_deg: f32,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let bad = |key: &str, message: String| RenderError::Camera(format!("`camera.{key}`: {message}"));
        let sizes = CameraSettings::MIN_SIZE..=CameraSettings::MAX_SIZE;
        if !sizes.contains(&width) || !sizes.contains(&height) {
            return Err(bad(
                "width",
                format!(
                    "the image must be within {0}..={1} pixels a side, got {width}×{height}",
                    sizes.start(),
                    sizes.end()
                ),
            ));
        }
        if !(fov_deg.is_finite() && fov_deg > 1.0 && fov_deg < 170.0) {
            return Err(bad("fov_deg", format!("must be within (1°, 170°), got {fov_deg}")));
        }
        if !(eye.is_finite() && target.is_finite() && up.is_finite()) {
            return Err(bad("position", "position, look_at and up must be finite".into()));
        }
        let view = target - eye;
        if view.length() < 1e-6 {
            return Err(bad("position", format!("must differ from look_at ({:?})", target.to_array())));
        }
        let forward = view.normalize();
        let right = forward.cross(up.normalize_or_zero());
        if right.length() < 1e-3 {
            return Err(bad("up", format!("{:?} is parallel to the view direction", up.to_array())));
        }
        let right = right.normalize();
        let up = right.cross(forward);
        let focal = 0.5 * height as f32 / (0.5 * fov_deg.to_radians()).tan();
        Ok(Self { eye, right, up, forward, focal, width, height })
    }

    /// The camera a scene's `[camera]` describes, with `bounds` (the scene's or the
    /// particles') standing in for an omitted `look_at` (their centre) or `position` (the
    /// automatic framing along [`CameraSettings::AUTO_DIRECTION`]).
    pub fn from_settings(settings: &CameraSettings, bounds: (Vec3, Vec3)) -> Result<Self, RenderError> {
        let target = settings.look_at.map(Vec3::from).unwrap_or(0.5 * (bounds.0 + bounds.1));
        let up = Vec3::from(settings.up);
        let eye = match settings.position {
            Some(p) => Vec3::from(p),
            None => {
                let dir = Vec3::from(CameraSettings::AUTO_DIRECTION);
                let distance =
                    framing_distance(target, dir, up, bounds, settings.fov_deg, settings.width, settings.height);
                target + distance * dir
            }
        };
        Self::look_at(eye, target, up, settings.fov_deg, settings.width, settings.height)
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The eye position (m).
    pub fn eye(&self) -> Vec3 {
        self.eye
    }

    /// The unit view direction.
    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// Focal length in pixels.
    pub fn focal(&self) -> f32 {
        self.focal
    }

    /// `p` in camera space (x right, y up, z depth along the view direction).
    pub fn to_camera(&self, p: Vec3) -> Vec3 {
        let q = p - self.eye;
        Vec3::new(q.dot(self.right), q.dot(self.up), q.dot(self.forward))
    }

    /// The pixel rectangle `[i0, i1] × [j0, j1]` (inclusive, clipped to the image) that holds
    /// every pixel centre whose ray meets the sphere of radius `r` at camera-space centre `c`;
    /// `None` when the sphere is not wholly in front of the eye or lies outside the image.
    pub fn sphere_pixels(&self, c: Vec3, r: f32) -> Option<[u32; 4]> {
        // A sphere reaching behind the eye has no bounded projection; at preview scale such a
        // particle is one touching the lens and is better left out.
        if !c.is_finite() || c.z <= r * 1.001 {
            return None;
        }
        let (u0, u1) = tangent_extent(c.x, c.z, r);
        let (v0, v1) = tangent_extent(c.y, c.z, r);
        let (w2, h2) = (0.5 * self.width as f32, 0.5 * self.height as f32);
        // Focal-plane coordinates to pixel centres: i + ½ = W/2 + f·u, j + ½ = H/2 − f·v.
        let i0 = (w2 + self.focal * u0 - 0.5).floor();
        let i1 = (w2 + self.focal * u1 - 0.5).ceil();
        let j0 = (h2 - self.focal * v1 - 0.5).floor();
        let j1 = (h2 - self.focal * v0 - 0.5).ceil();
        let (wmax, hmax) = (self.width as f32 - 1.0, self.height as f32 - 1.0);
        if i1 < 0.0 || j1 < 0.0 || i0 > wmax || j0 > hmax {
            return None;
        }
        Some([i0.max(0.0) as u32, i1.min(wmax) as u32, j0.max(0.0) as u32, j1.min(hmax) as u32])
    }

    /// The camera-space ray direction through pixel (i, j)'s centre, with z = 1 so that a
    /// hit at parameter t lies at depth t.
    pub fn pixel_ray(&self, i: u32, j: u32) -> Vec3 {
        let x = (i as f32 + 0.5 - 0.5 * self.width as f32) / self.focal;
        let y = (0.5 * self.height as f32 - (j as f32 + 0.5)) / self.focal;
        Vec3::new(x, y, 1.0)
    }
}

/// The focal-plane interval (tan of the angles) between the two tangents from the eye to a
/// circle of radius r centred at (a, z) in one camera-space plane: the exact silhouette
/// of a sphere along one image axis (Mara & McGuire 2013, "2D polyhedral bounds of a clipped,
/// perspective-projected 3D sphere"). Needs z > r.
fn tangent_extent(a: f32, z: f32, r: f32) -> (f32, f32) {
    let d2 = a * a + z * z;
    let s = (d2 - r * r).max(0.0).sqrt();
    let den = z * z - r * r;
    // Slightly widened: the pixel test decides coverage, the rectangle only must not cut it.
    let lo = (a * z - r * s) / den;
    let hi = (a * z + r * s) / den;
    let pad = 1e-4 * (1.0 + lo.abs().max(hi.abs()));
    (lo - pad, hi + pad)
}

/// The smallest eye distance along `dir` from `target` at which all eight corners of
/// `bounds` fall inside the image, plus [`FRAMING_MARGIN`].
fn framing_distance(target: Vec3, dir: Vec3, up: Vec3, bounds: (Vec3, Vec3), fov_deg: f32, w: u32, h: u32) -> f32 {
    let (lo, hi) = bounds;
    let forward = -dir;
    // The same basis `look_at` builds; an unusable up (caught by validation) gets +y here so
    // that framing never divides by zero.
    let right = {
        let r = forward.cross(up.normalize_or_zero());
        if r.length() < 1e-3 { forward.cross(Vec3::Y).normalize_or(Vec3::X) } else { r.normalize() }
    };
    let cam_up = right.cross(forward);
    let tan_v = (0.5 * fov_deg.clamp(1.0, 170.0).to_radians()).tan();
    let tan_h = tan_v * w.max(1) as f32 / h.max(1) as f32;
    let extent = (hi - lo).length().max(1e-3);
    let mut distance: f32 = 0.0;
    for c in 0..8 {
        let corner = Vec3::new(
            if c & 1 == 0 { lo.x } else { hi.x },
            if c & 2 == 0 { lo.y } else { hi.y },
            if c & 4 == 0 { lo.z } else { hi.z },
        );
        let q = corner - target;
        // The corner sits at depth d − q·dir; it is inside when |x| ≤ tan·depth on both axes.
        let need = (q.dot(right).abs() / tan_h).max(q.dot(cam_up).abs() / tan_v) + q.dot(dir);
        distance = distance.max(need);
    }
    // Never inside the bounds' sphere, where corners could lie behind the eye.
    (distance * FRAMING_MARGIN).max(0.5 * extent * 1.01)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> CameraSettings {
        CameraSettings { width: 200, height: 100, ..Default::default() }
    }

    #[test]
    fn centre_projects_to_the_image_centre() {
        let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, 40.0, 200, 100).unwrap();
        let c = cam.to_camera(Vec3::ZERO);
        assert!((c - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-6, "{c}");
        let [i0, i1, j0, j1] = cam.sphere_pixels(c, 0.1).unwrap();
        // Symmetric about the centre between pixels 99|100 and 49|50.
        assert_eq!(i0 + i1, 199, "{i0} {i1}");
        assert_eq!(j0 + j1, 99, "{j0} {j1}");
        // A point to the right (+x world = +x camera here) lands right of centre, one above lands higher.
        let r = cam.to_camera(Vec3::new(1.0, 0.0, 0.0));
        assert!(r.x > 0.0 && r.y.abs() < 1e-6);
        let u = cam.to_camera(Vec3::new(0.0, 1.0, 0.0));
        assert!(u.y > 0.0 && u.x.abs() < 1e-6);
        println!("camera: focal {:.2} px for 40° over 100 px", cam.focal());
    }

    #[test]
    fn behind_and_outside_are_not_drawn() {
        let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, 40.0, 200, 100).unwrap();
        assert!(cam.sphere_pixels(cam.to_camera(Vec3::new(0.0, 0.0, 10.0)), 0.1).is_none(), "behind the eye");
        assert!(cam.sphere_pixels(cam.to_camera(Vec3::new(50.0, 0.0, 0.0)), 0.1).is_none(), "far to the side");
        assert!(cam.sphere_pixels(Vec3::new(0.0, 0.0, 0.05), 0.1).is_none(), "touching the lens");
    }

    #[test]
    fn automatic_framing_keeps_every_corner_in_view() {
        let bounds = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(6.0, 3.69, 1.5));
        let cam = Camera::from_settings(&settings(), bounds).unwrap();
        for c in 0..8 {
            let p = Vec3::new(
                if c & 1 == 0 { 0.0 } else { 6.0 },
                if c & 2 == 0 { 0.0 } else { 3.69 },
                if c & 4 == 0 { 0.0 } else { 1.5 },
            );
            let q = cam.to_camera(p);
            let (x, y) = (cam.focal() * q.x / q.z, cam.focal() * q.y / q.z);
            assert!(q.z > 0.0 && x.abs() <= 100.0 && y.abs() <= 50.0, "corner {p} at ({x:.1}, {y:.1})");
        }
        let dir = (cam.eye() - Vec3::new(3.0, 1.845, 0.75)).normalize();
        assert!((dir - Vec3::from(CameraSettings::AUTO_DIRECTION)).length() < 1e-5);
        assert!((Vec3::from(CameraSettings::AUTO_DIRECTION).length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_settings_name_the_key() {
        let at = Vec3::new(1.0, 2.0, 3.0);
        let e = Camera::look_at(at, at, Vec3::Y, 40.0, 64, 64).unwrap_err().to_string();
        assert!(e.contains("camera.position"), "{e}");
        let e = Camera::look_at(Vec3::ZERO, Vec3::new(0.0, -1.0, 0.0), Vec3::Y, 40.0, 64, 64).unwrap_err().to_string();
        assert!(e.contains("camera.up"), "{e}");
        let e = Camera::look_at(Vec3::ZERO, Vec3::X, Vec3::Y, 0.5, 64, 64).unwrap_err().to_string();
        assert!(e.contains("camera.fov_deg"), "{e}");
        let e = Camera::look_at(Vec3::ZERO, Vec3::X, Vec3::Y, 40.0, 8, 64).unwrap_err().to_string();
        assert!(e.contains("camera.width"), "{e}");
    }
}
