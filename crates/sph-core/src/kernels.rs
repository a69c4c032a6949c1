//! SPH smoothing kernels (3D) and the lattice sums that calibrate them.
//!
//! All kernels take the support radius `h` (W(r) = 0 for r ≥ h), the convention of Müller et
//! al. 2003 and of the paper. Density uses Poly6 and the pressure gradient uses Spiky (the
//! default pair, docs/solver.md#kernels; Poly6 is the paper's, §3.2); the cubic spline is
//! available for both.
//!
//! Gradients are ∇_i W(x_i − x_j), i.e. they point from i towards j scaled by a negative
//! factor, so that Σ_j (p_i + p_j) ∇W_ij pushes i away from a compressed neighbourhood.

use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

/// Kernel pair used by the solver.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// Poly6 density, Spiky gradient (the paper, Müller 2003).
    #[default]
    Poly6Spiky,
    /// Cubic spline for both (SPlisHSPlasH's default).
    Cubic,
}

impl KernelChoice {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            KernelChoice::Poly6Spiky => "poly6_spiky",
            KernelChoice::Cubic => "cubic",
        }
    }
}

/// A radially symmetric smoothing kernel with compact support.
pub trait Kernel: Copy + Send + Sync {
    /// Support radius h.
    fn support(&self) -> f32;
    /// W(r) for a distance r ≥ 0.
    fn value(&self, r: f32) -> f32;
    /// ∇_i W(x_i − x_j) given `rij = x_i − x_j` and `r = |rij|` (r may be 0: returns 0).
    fn gradient(&self, rij: Vec3, r: f32) -> Vec3;
}

/// The kernels a scene selects, resolved to concrete types so that hot loops are monomorphic:
/// the density kernel and the pressure-gradient kernel.
#[derive(Clone, Copy, Debug)]
pub enum KernelPair {
    /// Poly6 for density, Spiky for the pressure gradient (the paper's pair).
    Poly6Spiky {
        /// Density kernel.
        density: Poly6,
        /// Pressure-gradient kernel.
        gradient: Spiky,
    },
    /// The cubic spline for both.
    Cubic(CubicSpline),
}

impl KernelPair {
    /// The pair `choice` names, with support `h`.
    pub fn new(choice: KernelChoice, h: f32) -> Self {
        match choice {
            KernelChoice::Poly6Spiky => Self::Poly6Spiky { density: Poly6::new(h), gradient: Spiky::new(h) },
            KernelChoice::Cubic => Self::Cubic(CubicSpline::new(h)),
        }
    }

    /// n0 = Σ_j W_ij of the prototype lattice of spacing `dx`, with the density kernel.
    pub fn rest_number_density(&self, dx: f32) -> f32 {
        match self {
            Self::Poly6Spiky { density, .. } => lattice_number_density(density, dx),
            Self::Cubic(k) => lattice_number_density(k, dx),
        }
    }

    /// PCISPH's δ·Δt² for unit density and mass 1/n0 (it does not depend on the phase, since
    /// m/ρ0 = 1/n0), and the lattice normalisation C of the pressure gradient.
    pub fn delta_dt2_and_normalisation(&self, dx: f32, n0: f32) -> (f32, f32) {
        match self {
            Self::Poly6Spiky { gradient, .. } => {
                (pcisph_delta(gradient, dx, 1.0, 1.0 / n0, 1.0), lattice_gradient_normalisation(gradient, dx, n0))
            }
            Self::Cubic(k) => (pcisph_delta(k, dx, 1.0, 1.0 / n0, 1.0), lattice_gradient_normalisation(k, dx, n0)),
        }
    }
}

/// Poly6 kernel, W = 315/(64π h⁹)(h² − r²)³ (Müller et al. 2003). Used for density.
#[derive(Clone, Copy, Debug)]
pub struct Poly6 {
    h: f32,
    h2: f32,
    norm: f32,
    grad_norm: f32,
}

impl Poly6 {
    /// The factor of W = norm·(h² − r²)³ (what a GPU shader evaluates the same W with).
    pub fn norm(&self) -> f32 {
        self.norm
    }

    /// Poly6 with support radius `h`.
    pub fn new(h: f32) -> Self {
        Self { h, h2: h * h, norm: 315.0 / (64.0 * PI * h.powi(9)), grad_norm: -945.0 / (32.0 * PI * h.powi(9)) }
    }

    /// W from the squared distance, which saves the square root in density loops.
    #[inline]
    pub fn value_r2(&self, r2: f32) -> f32 {
        if r2 >= self.h2 {
            0.0
        } else {
            let d = self.h2 - r2;
            self.norm * d * d * d
        }
    }
}

impl Kernel for Poly6 {
    fn support(&self) -> f32 {
        self.h
    }
    #[inline]
    fn value(&self, r: f32) -> f32 {
        self.value_r2(r * r)
    }
    #[inline]
    fn gradient(&self, rij: Vec3, r: f32) -> Vec3 {
        if r >= self.h {
            return Vec3::ZERO;
        }
        let d = self.h2 - r * r;
        rij * (self.grad_norm * d * d)
    }
}

/// Spiky kernel, W = 15/(π h⁶)(h − r)³ (Desbrun & Gascuel 1996, Müller 2003). Used for the
/// pressure gradient: its gradient does not vanish at r → 0, which keeps particles apart.
#[derive(Clone, Copy, Debug)]
pub struct Spiky {
    h: f32,
    norm: f32,
    grad_norm: f32,
}

impl Spiky {
    /// Spiky with support radius `h`.
    pub fn new(h: f32) -> Self {
        Self { h, norm: 15.0 / (PI * h.powi(6)), grad_norm: -45.0 / (PI * h.powi(6)) }
    }

    /// The factor of ∇W = grad_norm·(h − r)²·r̂ (what a GPU shader evaluates the same ∇W with).
    pub fn grad_norm(&self) -> f32 {
        self.grad_norm
    }
}

impl Kernel for Spiky {
    fn support(&self) -> f32 {
        self.h
    }
    #[inline]
    fn value(&self, r: f32) -> f32 {
        if r >= self.h {
            0.0
        } else {
            let d = self.h - r;
            self.norm * d * d * d
        }
    }
    #[inline]
    fn gradient(&self, rij: Vec3, r: f32) -> Vec3 {
        if r >= self.h || r <= 1e-12 * self.h {
            return Vec3::ZERO;
        }
        let d = self.h - r;
        rij * (self.grad_norm * d * d / r)
    }
}

/// Cubic spline, 8/(π h³)·{6q³ − 6q² + 1 for q ≤ ½; 2(1 − q)³ for ½ < q ≤ 1}, q = r/h
/// (the Monaghan kernel written with support h, as in SPlisHSPlasH).
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    h: f32,
    inv_h: f32,
    norm: f32,
    grad_norm: f32,
}

impl CubicSpline {
    /// The factor of W = norm·f(r/h) (what a GPU shader evaluates the same W with).
    pub fn norm(&self) -> f32 {
        self.norm
    }

    /// Cubic spline with support radius `h`.
    pub fn new(h: f32) -> Self {
        Self { h, inv_h: 1.0 / h, norm: 8.0 / (PI * h.powi(3)), grad_norm: 48.0 / (PI * h.powi(3)) }
    }

    /// The factor of the gradient's polynomial in q = r/h (what a GPU shader evaluates the
    /// same ∇W with).
    pub fn grad_norm(&self) -> f32 {
        self.grad_norm
    }
}

impl Kernel for CubicSpline {
    fn support(&self) -> f32 {
        self.h
    }
    #[inline]
    fn value(&self, r: f32) -> f32 {
        let q = r * self.inv_h;
        if q >= 1.0 {
            0.0
        } else if q <= 0.5 {
            self.norm * (6.0 * q * q * q - 6.0 * q * q + 1.0)
        } else {
            let d = 1.0 - q;
            self.norm * 2.0 * d * d * d
        }
    }
    #[inline]
    fn gradient(&self, rij: Vec3, r: f32) -> Vec3 {
        let q = r * self.inv_h;
        if q >= 1.0 || r <= 1e-12 * self.h {
            return Vec3::ZERO;
        }
        let unit = rij / r;
        let factor = if q <= 0.5 {
            self.grad_norm * q * (3.0 * q - 2.0)
        } else {
            let d = 1.0 - q;
            -self.grad_norm * d * d
        };
        unit * (factor * self.inv_h)
    }
}

/// Offsets of a simple-cubic lattice of spacing `dx` around a prototype particle that fall
/// inside the support `h` (r < h), the prototype itself excluded.
pub fn lattice_neighbourhood(dx: f32, h: f32) -> Vec<Vec3> {
    let reach = (h / dx).ceil() as i32;
    let mut offsets = Vec::new();
    for i in -reach..=reach {
        for j in -reach..=reach {
            for k in -reach..=reach {
                if i == 0 && j == 0 && k == 0 {
                    continue;
                }
                let x = Vec3::new(i as f32, j as f32, k as f32) * dx;
                if x.length() < h {
                    offsets.push(x);
                }
            }
        }
    }
    offsets
}

/// Σ_j W(x_i − x_j) over the prototype's full neighbourhood, self included: the number density
/// a lattice at rest reads. The particle mass m = ρ0 / this sum makes that lattice read ρ0.
pub fn lattice_number_density<K: Kernel>(kernel: &K, dx: f32) -> f32 {
    let sum: f64 = lattice_neighbourhood(dx, kernel.support()).iter().map(|x| kernel.value(x.length()) as f64).sum();
    (sum + kernel.value(0.0) as f64) as f32
}

/// The PCISPH stiffness δ of Solenthaler & Pajarola 2009 from a prototype particle:
/// δ = −1 / (β (−Σ∇W·Σ∇W − Σ∇W·∇W)), β = 2 Δt² m² / ρ0², for a particle of mass `mass`
/// and rest density `rest_density` on a lattice of spacing `dx`.
pub fn pcisph_delta<K: Kernel>(kernel: &K, dx: f32, dt: f32, mass: f32, rest_density: f32) -> f32 {
    let mut sum_grad = glam::DVec3::ZERO;
    let mut sum_grad2 = 0.0f64;
    for x in lattice_neighbourhood(dx, kernel.support()) {
        // x = x_j − x_i, so x_i − x_j = −x.
        let g = kernel.gradient(-x, x.length()).as_dvec3();
        sum_grad += g;
        sum_grad2 += g.length_squared();
    }
    let beta = 2.0 * (dt as f64).powi(2) * (mass as f64).powi(2) / (rest_density as f64).powi(2);
    (-1.0 / (beta * (-sum_grad.length_squared() - sum_grad2))) as f32
}

/// C = −(1/n0) Σ_j (x_ij)_x ∂W/∂x_i over the prototype lattice: the factor by which the SPH
/// gradient Σ_j V0 (f_j − f_i) ∇W_ij of a linear field f misreads its slope on the lattice
/// (1 in the continuum). At h = 2Δx it is 0.947 for Spiky with Poly6's n0 and 1.020 for the
/// cubic spline, so an uncorrected pressure gradient needs a 5.6 % steeper hydrostatic
/// pressure to hold water up.
pub fn lattice_gradient_normalisation<K: Kernel>(kernel: &K, dx: f32, rest_number_density: f32) -> f32 {
    let sum: f64 = lattice_neighbourhood(dx, kernel.support())
        .iter()
        .map(|&x| {
            // x = x_j − x_i; x_ij = −x.
            let g = kernel.gradient(-x, x.length());
            (x.x * g.x) as f64
        })
        .sum();
    (sum / rest_number_density as f64) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f32 = 0.1;

    type Value = Box<dyn Fn(f32) -> f32>;
    type Gradient = Box<dyn Fn(Vec3) -> Vec3>;

    fn all_kernels() -> Vec<(&'static str, Value, Gradient)> {
        fn boxed<K: Kernel + 'static>(k: K) -> (Value, Gradient) {
            (Box::new(move |r| k.value(r)), Box::new(move |x: Vec3| k.gradient(x, x.length())))
        }
        let (p, pg) = boxed(Poly6::new(H));
        let (s, sg) = boxed(Spiky::new(H));
        let (c, cg) = boxed(CubicSpline::new(H));
        vec![("poly6", p, pg), ("spiky", s, sg), ("cubic", c, cg)]
    }

    /// Σ W ΔV and |Σ ∇W ΔV| on a 50³ grid over [−h, h]³ (the SPlisHSPlasH kernel test).
    fn grid_integrals(w: &dyn Fn(f32) -> f32, grad: &dyn Fn(Vec3) -> Vec3) -> (f64, f64) {
        let n = 50;
        let step = 2.0 * H / (n - 1) as f32;
        let dv = (step as f64).powi(3);
        let (mut sum_w, mut sum_g) = (0.0f64, glam::DVec3::ZERO);
        for i in 0..n {
            for j in 0..n {
                for l in 0..n {
                    let x = Vec3::new(i as f32, j as f32, l as f32) * step - Vec3::splat(H);
                    sum_w += w(x.length()) as f64 * dv;
                    sum_g += grad(x).as_dvec3() * dv;
                }
            }
        }
        (sum_w, sum_g.length())
    }

    #[test]
    fn kernels_integrate_to_one_and_gradients_to_zero() {
        for (name, w, grad) in all_kernels() {
            let (integral, grad_integral) = grid_integrals(&*w, &*grad);
            // The radial quadrature resolves the peaked kernels far better than the grid.
            let m = 400_000;
            let dr = H as f64 / m as f64;
            let radial: f64 = (0..m)
                .map(|i| {
                    let r = (i as f64 + 0.5) * dr;
                    w(r as f32) as f64 * 4.0 * std::f64::consts::PI * r * r * dr
                })
                .sum();
            println!("{name}: 50³-grid ∫W = {integral:.6}, radial ∫W = {radial:.7}, |∫∇W| = {grad_integral:.2e}");
            assert!((radial - 1.0).abs() < 1e-4, "{name}: radial ∫W = {radial}");
            assert!((integral - 1.0).abs() < 2e-2, "{name}: grid ∫W = {integral}");
            assert!(grad_integral < 1e-4, "{name}: |∫∇W| = {grad_integral}");
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let x = Vec3::new(0.021, -0.013, 0.034);
        let eps = 1e-4;
        for (name, w, grad) in all_kernels() {
            let g = grad(x);
            for axis in 0..3 {
                let mut e = Vec3::ZERO;
                e[axis] = eps;
                let fd = (w((x + e).length()) - w((x - e).length())) / (2.0 * eps);
                println!("{name} axis {axis}: analytic {:.4} finite-difference {fd:.4}", g[axis]);
                assert!((fd - g[axis]).abs() < 1e-2 * g.length(), "{name} axis {axis}");
            }
        }
    }

    #[test]
    fn pcisph_delta_on_the_simple_cubic_prototype() {
        let dx = 0.05f32;
        let h = 2.0 * dx;
        let dt = 1e-3f32;
        let rho0 = 1000.0;
        let mass = rho0 * dx.powi(3);
        let spiky = pcisph_delta(&Spiky::new(h), dx, dt, mass, rho0) * dt * dt / (dx * dx);
        let cubic = pcisph_delta(&CubicSpline::new(h), dx, dt, mass, rho0) * dt * dt / (dx * dx);
        println!("δ·Δt²/Δx² (h = 2Δx): spiky {spiky:.4} (expect 1.339), cubic {cubic:.4} (expect 1.177)");
        assert!((spiky - 1.339).abs() < 1e-3);
        assert!((cubic - 1.177).abs() < 1e-3);
    }

    #[test]
    fn gradient_normalisation_on_the_lattice() {
        let dx = 0.05;
        let h = 2.0 * dx;
        let n_poly6 = lattice_number_density(&Poly6::new(h), dx);
        let n_cubic = lattice_number_density(&CubicSpline::new(h), dx);
        let spiky = lattice_gradient_normalisation(&Spiky::new(h), dx, n_poly6);
        let cubic = lattice_gradient_normalisation(&CubicSpline::new(h), dx, n_cubic);
        println!("gradient normalisation C (h = 2Δx): spiky/poly6 {spiky:.4}, cubic {cubic:.4}");
        assert!((spiky - 0.9470).abs() < 1e-3 && (cubic - 1.0201).abs() < 1e-3);
    }

    #[test]
    fn lattice_mass_makes_the_lattice_read_rest_density() {
        let dx = 0.05;
        let poly6 = Poly6::new(2.0 * dx);
        let n = lattice_number_density(&poly6, dx);
        println!("Δx³ Σ W_poly6 = {:.4} (expect 1.0098)", n * dx * dx * dx);
        assert!((n * dx * dx * dx - 1.0098).abs() < 1e-3);
        assert_eq!(lattice_neighbourhood(dx, 2.0 * dx).len(), 26);
    }
}
