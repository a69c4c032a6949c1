//! What a solid slab contributes to a fluid particle at signed distance d from its surface:
//! the continuum limit of the sums over its boundary particles, as functions of d alone.
//!
//! A solid `t` thick (its boundary particles' `layers`·Δx) fills, near its surface, the slab
//! between the surface and t behind it, at the fluid's rest number density n0. Each sum a
//! fluid particle x makes over boundary particles b, Σ_b V_b F(x − x_b) with V_b = 1/n0, is
//! then the integral ∫_slab F(x − y) dy. For a radial F the integral over the plane at normal
//! offset z below x is 2π ∫_{|z|}^{ρ} F(r) r dr (the plane's points at distance r from x
//! form a ring of radius √(r² − z²)), and its vector and tensor parts are the same integral
//! weighted by the direction cosines: r̂·n = z/r along the normal, (1 − z²/r²)/2 along each
//! tangent. The slab is the integral of the planes over z ∈ [d, d + t]. The terms (with the
//! kernels of the run, their gradients W'(r), the adhesion shape S(r) and ε = 0.01h²):
//!
//! - `number`: ∫ W dy, the wall's share of the number density (× n0);
//! - `gradient`: n·∫ ∇W dy = ∫ W'(r) z/r dy, the pressure term's kernel gradient (negative:
//!   ∇W points into the wall);
//! - `adhesion`: n·∫ S(r) (x − y)/r dy, the pairwise force's sum (its sign: S's);
//! - `friction_normal`, `friction_tangential`: ∫ W'(r) r/(r² + ε) r̂r̂ᵀ dy, the viscosity
//!   sum's tensor, along n and along each tangent;
//! - `hydrostatic_normal`, `hydrostatic_tangential`: −∫ W'(r) r r̂r̂ᵀ dy, the tensor that
//!   carries the hydrostatic extrapolation of pressure into the wall (Adami et al. 2012).
//!
//! Why the continuum and not the particle layers averaged along the wall only (planes at
//! depths (l + ½)Δx, which keep the layering across the wall): both were measured. The layered
//! wall holds its first fluid layer in a deeper adhesion well, and drops on it pinned as on
//! particles (a flatter and a taller start 12.6° apart at c_σβ/c_ββ = 0.85, against 0.7° on
//! the continuum); the hydrostatic tank's pressure slope read 1.022·ρ0g against 1.002
//! (docs/validation.md, "Smooth walls").
//!
//! A flat surface is exact; a curved one is treated as flat at the particle's distance, an
//! error of order h/(radius of curvature). Tabulated at [`INTERVALS`] steps of d over [−t −
//! reach, reach] and read with linear interpolation; beyond either end every term is 0. The
//! range covers a particle inside the slab and one beyond its far side, which sees the slab
//! from behind (z < 0: the normal parts change sign), so a thin shell acts on the fluid on
//! both of its sides.

use crate::interaction::{InteractionShape, PairShape};
use crate::kernels::Kernel;
use glam::Vec3;

/// Intervals of the table over d ∈ [−t − reach, reach].
pub const INTERVALS: usize = 1024;

/// Planes per interval of the table in the z quadrature.
const PLANES_PER_INTERVAL: usize = 4;

/// Simpson intervals of the radial quadrature.
const RADIAL_INTERVALS: usize = 256;

/// The terms at one distance (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallTerms {
    /// ∫ W dy.
    pub number: f32,
    /// n·∫ ∇W dy.
    pub gradient: f32,
    /// n·∫ S(r) (x − y)/r dy.
    pub adhesion: f32,
    /// ∫ W' r/(r² + ε) (r̂·n)² dy.
    pub friction_normal: f32,
    /// ∫ W' r/(r² + ε) (r̂·t)² dy.
    pub friction_tangential: f32,
    /// −∫ W' r (r̂·n)² dy.
    pub hydrostatic_normal: f32,
    /// −∫ W' r (r̂·t)² dy.
    pub hydrostatic_tangential: f32,
}

const TERMS: usize = 7;

impl WallTerms {
    fn from_array(a: [f64; TERMS]) -> Self {
        Self {
            number: a[0] as f32,
            gradient: a[1] as f32,
            adhesion: a[2] as f32,
            friction_normal: a[3] as f32,
            friction_tangential: a[4] as f32,
            hydrostatic_normal: a[5] as f32,
            hydrostatic_tangential: a[6] as f32,
        }
    }

    fn lerp(&self, other: &Self, s: f32) -> Self {
        let l = |a: f32, b: f32| a + (b - a) * s;
        Self {
            number: l(self.number, other.number),
            gradient: l(self.gradient, other.gradient),
            adhesion: l(self.adhesion, other.adhesion),
            friction_normal: l(self.friction_normal, other.friction_normal),
            friction_tangential: l(self.friction_tangential, other.friction_tangential),
            hydrostatic_normal: l(self.hydrostatic_normal, other.hydrostatic_normal),
            hydrostatic_tangential: l(self.hydrostatic_tangential, other.hydrostatic_tangential),
        }
    }

    /// Every term times `s`.
    pub fn scaled(&self, s: f32) -> Self {
        Self::default().lerp(self, s)
    }

    /// The viscosity sum's friction for a velocity `v` relative to the wall, whose outward
    /// normal is `n`: the tensor applied to v.
    #[inline]
    pub fn friction(&self, n: Vec3, v: Vec3) -> Vec3 {
        let vn = n * v.dot(n);
        vn * self.friction_normal + (v - vn) * self.friction_tangential
    }

    /// The hydrostatic tensor applied to gravity `g`.
    #[inline]
    pub fn hydrostatic(&self, n: Vec3, g: Vec3) -> Vec3 {
        let gn = n * g.dot(n);
        gn * self.hydrostatic_normal + (g - gn) * self.hydrostatic_tangential
    }
}

/// The terms of a slab `thickness` thick, tabulated in d.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabProfile {
    thickness: f32,
    reach: f32,
    steps_per_metre: f32,
    samples: Vec<WallTerms>,
}

impl SlabProfile {
    /// The profile of a slab `thickness` thick for the density kernel `density`, the
    /// gradient kernel `gradient` and the adhesion shape `adhesion` (None: no pairwise force).
    pub fn new<D: Kernel, G: Kernel>(
        thickness: f32,
        density: &D,
        gradient: &G,
        adhesion: Option<&InteractionShape>,
    ) -> Self {
        let h = density.support().max(gradient.support());
        let reach = adhesion.map_or(h, |s| s.radius().max(h));
        let eps = 0.01 * gradient.support() * gradient.support();
        let derivative = move |r: f64| gradient.gradient(Vec3::X * r as f32, r as f32).x as f64;
        // Per term: its function of r, the direction cosine that weights it, its support.
        let (rd, rg, ra) = (density.support() as f64, gradient.support() as f64, reach as f64);
        let radial: [RadialTerm<'_>; TERMS] = [
            RadialTerm::new(move |r| density.value(r as f32) as f64, Weight::One, rd),
            RadialTerm::new(derivative, Weight::Normal, rg),
            RadialTerm::new(move |r| adhesion.map_or(0.0, |s| s.value(r as f32) as f64), Weight::Normal, ra),
            RadialTerm::new(move |r| derivative(r) * r / (r * r + eps as f64), Weight::NormalNormal, rg),
            RadialTerm::new(move |r| derivative(r) * r / (r * r + eps as f64), Weight::Tangential, rg),
            RadialTerm::new(move |r| -derivative(r) * r, Weight::NormalNormal, rg),
            RadialTerm::new(move |r| -derivative(r) * r, Weight::Tangential, rg),
        ];
        // Planes at offsets z over [−t − reach, reach + t], integrated cumulatively in z.
        let (t, reach64) = (thickness as f64, reach as f64);
        let start = -t - reach64;
        let span = t + 2.0 * reach64;
        let dz = span / (INTERVALS * PLANES_PER_INTERVAL) as f64;
        let planes = ((span + t) / dz).ceil() as usize + 1;
        let z_of = |k: usize| start + k as f64 * dz;
        let plane = |z: f64| -> [f64; TERMS] { std::array::from_fn(|k| radial[k].over_plane(z)) };
        let mut cumulative = vec![[0.0f64; TERMS]; planes];
        let mut previous = plane(z_of(0));
        for k in 1..planes {
            let next = plane(z_of(k));
            cumulative[k] = std::array::from_fn(|q| cumulative[k - 1][q] + 0.5 * dz * (previous[q] + next[q]));
            previous = next;
        }
        let at = |z: f64| -> [f64; TERMS] {
            let s = ((z - start) / dz).clamp(0.0, (planes - 1) as f64);
            let k = (s as usize).min(planes - 2);
            let f = s - k as f64;
            std::array::from_fn(|q| cumulative[k][q] + f * (cumulative[k + 1][q] - cumulative[k][q]))
        };
        let step = span / INTERVALS as f64;
        let samples = (0..=INTERVALS + 1)
            .map(|k| {
                if k > INTERVALS {
                    return WallTerms::default();
                }
                let d = start + k as f64 * step;
                let (near, far) = (at(d), at(d + t));
                WallTerms::from_array(std::array::from_fn(|q| far[q] - near[q]))
            })
            .collect();
        Self { thickness, reach, steps_per_metre: (1.0 / step) as f32, samples }
    }

    /// The terms at signed distance `d` from the surface (positive on the fluid side).
    #[inline]
    pub fn at(&self, d: f32) -> WallTerms {
        match self.interval(d) {
            Some((k, f)) => self.samples[k].lerp(&self.samples[k + 1], f),
            None => WallTerms::default(),
        }
    }

    /// One term, `term` of the samples, at `d`: what the pressure loop reads per iteration.
    #[inline]
    pub fn term_at(&self, d: f32, term: impl Fn(&WallTerms) -> f32) -> f32 {
        match self.interval(d) {
            Some((k, f)) => {
                let (a, b) = (term(&self.samples[k]), term(&self.samples[k + 1]));
                a + (b - a) * f
            }
            None => 0.0,
        }
    }

    /// The sample interval holding `d` and the fraction into it; None outside the table.
    #[inline]
    fn interval(&self, d: f32) -> Option<(usize, f32)> {
        let s = (d + self.thickness + self.reach) * self.steps_per_metre;
        (0.0..INTERVALS as f32).contains(&s).then(|| {
            let k = (s as usize).min(INTERVALS - 1);
            (k, s - k as f32)
        })
    }

    /// The samples at d = −t − reach + k/steps_per_metre, k = 0 … [`INTERVALS`], and a
    /// trailing zero.
    pub fn samples(&self) -> &[WallTerms] {
        &self.samples
    }

    /// Samples per metre of d.
    pub fn steps_per_metre(&self) -> f32 {
        self.steps_per_metre
    }

    /// Beyond this distance every term is 0.
    pub fn reach(&self) -> f32 {
        self.reach
    }

    /// The slab's thickness.
    pub fn thickness(&self) -> f32 {
        self.thickness
    }
}

#[derive(Clone, Copy)]
enum Weight {
    One,
    Normal,
    NormalNormal,
    Tangential,
}

/// One radial function of the profile with its weight and support.
struct RadialTerm<'a> {
    f: Box<dyn Fn(f64) -> f64 + 'a>,
    weight: Weight,
    support: f64,
}

impl<'a> RadialTerm<'a> {
    fn new(f: impl Fn(f64) -> f64 + 'a, weight: Weight, support: f64) -> Self {
        Self { f: Box::new(f), weight, support }
    }

    /// 2π ∫_{|z|}^{ρ} f(r) w(r, z) r dr over the plane at offset z (Simpson's rule).
    fn over_plane(&self, z: f64) -> f64 {
        let a = z.abs();
        if a >= self.support {
            return 0.0;
        }
        let step = (self.support - a) / RADIAL_INTERVALS as f64;
        let term = |r: f64| {
            let w = match self.weight {
                Weight::One => 1.0,
                Weight::Normal if r > 0.0 => z / r,
                Weight::NormalNormal if r > 0.0 => z * z / (r * r),
                Weight::Tangential if r > 0.0 => 0.5 * (1.0 - z * z / (r * r)),
                _ => 0.0,
            };
            (self.f)(r) * w * r
        };
        let mut sum = term(a) + term(self.support);
        for k in 1..RADIAL_INTERVALS {
            let r = a + k as f64 * step;
            sum += term(r) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        2.0 * std::f64::consts::PI * sum * step / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::cosine::Cosine;
    use crate::kernels::{CubicSpline, Poly6, Spiky};

    /// The sums over a lattice of points at spacing `spacing` filling the slab, each of volume
    /// spacing³, at a fluid point `d` above it (offset laterally by `lateral` in the lattice).
    fn lattice_sums<D: Kernel, G: Kernel>(
        d: f32,
        thickness: f32,
        spacing: f32,
        lateral: Vec3,
        density: &D,
        gradient: &G,
        adhesion: &InteractionShape,
    ) -> [f64; 3] {
        let reach = adhesion.radius().max(density.support()) + spacing;
        let x = Vec3::new(0.0, d, 0.0) + lateral;
        let n = (reach / spacing).ceil() as i32;
        let layers = (thickness / spacing).round() as i32;
        let volume = (spacing as f64).powi(3);
        let mut sums = [0.0f64; 3];
        for l in 0..layers {
            for a in -n..=n {
                for b in -n..=n {
                    let y = Vec3::new(a as f32 * spacing, -(l as f32 + 0.5) * spacing, b as f32 * spacing);
                    let rij = x - y;
                    let r = rij.length();
                    sums[0] += density.value(r) as f64 * volume;
                    sums[1] += gradient.gradient(rij, r).y as f64 * volume;
                    if r > 0.0 && r < adhesion.radius() {
                        sums[2] += (adhesion.value(r) * rij.y / r) as f64 * volume;
                    }
                }
            }
        }
        sums
    }

    #[test]
    fn the_profile_is_the_limit_of_ever_finer_boundary_lattices() {
        // Against a lattice at Δx/8 of a 3Δx plate, at distances across the reach: the
        // profile is what boundary particles tend to as they are refined.
        let dx = 0.01f32;
        let h = 2.0 * dx;
        let (density, gradient) = (Poly6::new(h), Spiky::new(h));
        let adhesion = InteractionShape::Cosine(Cosine::new(1.4 * h));
        let profile = SlabProfile::new(3.0 * dx, &density, &gradient, Some(&adhesion));
        for d in [0.25, 0.5, 1.0, 1.5, 2.0, 2.5] {
            let d = d * dx;
            let exact = lattice_sums(d, 3.0 * dx, dx / 8.0, Vec3::ZERO, &density, &gradient, &adhesion);
            let t = profile.at(d);
            let got = [t.number as f64, t.gradient as f64, t.adhesion as f64];
            // The number is a fraction; the gradient in units of 1/h, the adhesion of its value
            // at the surface.
            let units = [1.0, h as f64, 1.0 / profile.at(0.0).adhesion.abs() as f64];
            println!(
                "d = {:.2}Δx: number {:.5} vs {:.5}, gradient·h {:.5} vs {:.5}, adhesion {:.4e} vs {:.4e} m³",
                d / dx,
                got[0],
                exact[0],
                got[1] * h as f64,
                exact[1] * h as f64,
                got[2],
                exact[2]
            );
            for q in 0..3 {
                assert!(((got[q] - exact[q]) * units[q]).abs() < 3e-3, "term {q} at d = {d}");
            }
        }
    }

    #[test]
    fn a_thick_slab_halves_the_number_density_at_its_surface_and_fills_it_deep_inside() {
        // ∫ W over a half-space through the point is ½; a point a whole support deep in a
        // thick slab has the full 1.
        let h = 0.02f32;
        let kernel = CubicSpline::new(h);
        let profile = SlabProfile::new(4.0 * h, &kernel, &kernel, None);
        println!("number at the surface {:.5}, 2h deep {:.5}", profile.at(0.0).number, profile.at(-2.0 * h).number);
        assert!((profile.at(0.0).number - 0.5).abs() < 1e-3);
        assert!((profile.at(-2.0 * h).number - 1.0).abs() < 1e-3);
        assert_eq!(profile.at(h).number, 0.0);
        assert_eq!(profile.at(2.0 * h), WallTerms::default());
    }

    #[test]
    fn the_tensors_of_a_deep_point_are_isotropic() {
        // Deep inside (the slab surrounds the point on every side within h) the normal and
        // tangential parts of each tensor agree, and the normal gradient vanishes.
        let h = 0.02f32;
        let (density, gradient) = (Poly6::new(h), Spiky::new(h));
        let profile = SlabProfile::new(4.0 * h, &density, &gradient, None);
        let t = profile.at(-2.0 * h);
        println!("{t:?}");
        assert!(t.gradient.abs() < 1e-3 * profile.at(0.0).gradient.abs());
        assert!((t.friction_normal / t.friction_tangential - 1.0).abs() < 1e-3);
        assert!((t.hydrostatic_normal / t.hydrostatic_tangential - 1.0).abs() < 1e-3);
        // The hydrostatic tensor's trace is −∫ W' r dy = 3∫ W dy = 3 (integration by parts).
        let trace = t.hydrostatic_normal + 2.0 * t.hydrostatic_tangential;
        assert!((trace - 3.0).abs() < 5e-3, "trace {trace}");
    }
}
