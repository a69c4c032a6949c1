//! The wall guard: a fluid particle whose centre has crossed a solid's surface is put back on
//! it and loses its velocity into the solid (direct forcing, as in Ihmsen et al. 2010,
//! "Boundary handling and adaptive time-stepping for PCISPH").
//!
//! Boundary particles stop a fluid by density and pressure, which works when the fluid near a
//! wall has a full neighbourhood. An isolated splash particle reads far below ρ0 until it is
//! deep in the wall's particle layer (measured in the 21k dam break: up to 0.52Δx past the
//! surface), so the pressure that should stop it comes late and then as a kick. The guard
//! bounds that case; each step counts its interventions so a scene that leans on it shows up
//! in the stats (`wall_corrections`).

use super::shape::{Shape, SolidSurface};
use glam::Vec3;

/// The fluid-side surface of one solid, as an analytic shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Collider {
    /// Half-space above a finite rectangle: centre, unit normal (fluid side), in-plane axes
    /// and half sizes. Outside the rectangle nothing is done.
    Plane { point: Vec3, normal: Vec3, t1: Vec3, t2: Vec3, half: [f32; 2] },
    /// Fluid inside [min, max].
    BoxContainer { min: Vec3, max: Vec3 },
    /// Fluid outside [min, max].
    BoxObstacle { min: Vec3, max: Vec3 },
    /// Fluid inside the sphere.
    SphereContainer { centre: Vec3, radius: f32 },
    /// Fluid outside the sphere.
    SphereObstacle { centre: Vec3, radius: f32 },
}

impl Collider {
    /// The collider of a static, uncut plane, box or sphere; None for the other shapes and for
    /// solids that move or have parts cut away (their particle layers alone hold the fluid).
    pub fn of(solid: &SolidSurface<'_>) -> Option<Self> {
        if !solid.keep.is_empty() || solid.moves {
            return None;
        }
        Some(match solid.shape {
            Shape::Plane { point, normal, size } => {
                let n = Vec3::from(*normal).normalize();
                let (t1, t2) = n.any_orthonormal_pair();
                Collider::Plane { point: Vec3::from(*point), normal: n, t1, t2, half: [size[0] * 0.5, size[1] * 0.5] }
            }
            Shape::Box { min, max } if solid.inside => {
                Collider::BoxContainer { min: (*min).into(), max: (*max).into() }
            }
            Shape::Box { min, max } => Collider::BoxObstacle { min: (*min).into(), max: (*max).into() },
            Shape::Sphere { centre, radius } if solid.inside => {
                Collider::SphereContainer { centre: (*centre).into(), radius: *radius }
            }
            Shape::Sphere { centre, radius } => Collider::SphereObstacle { centre: (*centre).into(), radius: *radius },
            Shape::Ellipsoid { .. } | Shape::Cylinder { .. } | Shape::Mesh { .. } => return None,
        })
    }

    /// True when `x` lies behind the surface, inside the solid.
    pub fn is_behind(&self, x: Vec3) -> bool {
        let (mut x, mut v) = (x, Vec3::ZERO);
        self.resolve(&mut x, &mut v)
    }

    /// Puts a particle that crossed the surface back on it and removes its velocity component
    /// into the solid. Returns whether it had crossed.
    #[inline]
    pub fn resolve(&self, x: &mut Vec3, v: &mut Vec3) -> bool {
        let push = |x: &mut Vec3, v: &mut Vec3, n: Vec3, depth: f32| {
            *x += n * depth;
            let vn = v.dot(n);
            if vn < 0.0 {
                *v -= n * vn;
            }
        };
        match *self {
            Collider::Plane { point, normal, t1, t2, half } => {
                let d = *x - point;
                let h = d.dot(normal);
                if h < 0.0 && d.dot(t1).abs() <= half[0] && d.dot(t2).abs() <= half[1] {
                    push(x, v, normal, -h);
                    return true;
                }
                false
            }
            Collider::BoxContainer { min, max } => {
                let mut crossed = false;
                for a in 0..3 {
                    if x[a] < min[a] {
                        x[a] = min[a];
                        v[a] = v[a].max(0.0);
                        crossed = true;
                    } else if x[a] > max[a] {
                        x[a] = max[a];
                        v[a] = v[a].min(0.0);
                        crossed = true;
                    }
                }
                crossed
            }
            Collider::BoxObstacle { min, max } => {
                if (0..3).any(|a| x[a] <= min[a] || x[a] >= max[a]) {
                    return false;
                }
                // Leave through the nearest face.
                let (mut best, mut normal) = (f32::MAX, Vec3::ZERO);
                for a in 0..3 {
                    for (depth, sign) in [(x[a] - min[a], -1.0), (max[a] - x[a], 1.0)] {
                        if depth < best {
                            best = depth;
                            normal = Vec3::ZERO;
                            normal[a] = sign;
                        }
                    }
                }
                push(x, v, normal, best);
                true
            }
            Collider::SphereContainer { centre, radius } => {
                let d = *x - centre;
                let r = d.length();
                if r > radius {
                    push(x, v, -d / r, r - radius);
                    return true;
                }
                false
            }
            Collider::SphereObstacle { centre, radius } => {
                let d = *x - centre;
                let r = d.length();
                if r < radius {
                    let n = if r > 0.0 { d / r } else { Vec3::Y };
                    push(x, v, n, radius - r);
                    return true;
                }
                false
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A static solid of `shape`, leaked so that its surface can borrow it for the test.
    fn solid(shape: Shape, inside: bool) -> SolidSurface<'static> {
        SolidSurface { shape: Box::leak(Box::new(shape)), inside, layers: 2, keep: &[], moves: false }
    }

    #[test]
    fn each_shape_puts_crossed_particles_back_and_leaves_others_alone() {
        let cases = [
            (
                solid(Shape::Box { min: [0.0; 3], max: [1.0; 3] }, true),
                Vec3::new(0.5, -0.1, 0.5),
                Vec3::new(0.5, 0.0, 0.5),
            ),
            (
                solid(Shape::Box { min: [0.0; 3], max: [1.0; 3] }, false),
                Vec3::new(0.5, 0.95, 0.5),
                Vec3::new(0.5, 1.0, 0.5),
            ),
            (solid(Shape::Sphere { centre: [0.0; 3], radius: 1.0 }, false), Vec3::new(0.0, 0.9, 0.0), Vec3::Y),
            (solid(Shape::Sphere { centre: [0.0; 3], radius: 1.0 }, true), Vec3::new(0.0, -1.2, 0.0), -Vec3::Y),
            (
                solid(Shape::Plane { point: [0.0; 3], normal: [0.0, 1.0, 0.0], size: [2.0, 2.0] }, false),
                Vec3::new(0.3, -0.05, 0.2),
                Vec3::new(0.3, 0.0, 0.2),
            ),
        ];
        for (s, start, expect) in cases {
            let c = Collider::of(&s).expect("a collider");
            let n = (expect - start).normalize();
            let (mut x, mut v) = (start, Vec3::new(0.2, 0.1, -0.3) - n);
            assert!(c.resolve(&mut x, &mut v), "{c:?}");
            assert!((x - expect).length() < 1e-6, "{c:?}: {x} vs {expect}");
            assert!(v.dot(n) >= -1e-6, "{c:?}: velocity still points into the solid: {v}");
            // A particle on the fluid side is untouched.
            let (mut y, mut w) = (expect + n * 0.01, Vec3::ONE);
            assert!(!c.resolve(&mut y, &mut w) && w == Vec3::ONE);
        }
        // Beside a finite plane, nothing happens.
        let c =
            Collider::of(&solid(Shape::Plane { point: [0.0; 3], normal: [0.0, 1.0, 0.0], size: [2.0, 2.0] }, false))
                .expect("a collider");
        let (mut x, mut v) = (Vec3::new(1.5, -0.1, 0.0), -Vec3::Y);
        assert!(!c.resolve(&mut x, &mut v));
    }
}
