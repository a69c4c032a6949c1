//! Measurements on particle sets, for the validation tests and the `validate` program (the
//! surface-tension and contact-angle validations of Yang et al. 2016's pairwise forces).
//!
//! Every function is pure: it takes particle positions as `&[Vec3]` (what the solver stores)
//! and computes in f64, because sums over tens of thousands of f32 coordinates, second moments
//! and least-squares normal equations lose too many digits in f32.
//!
//! - shape: [`centroid`], [`extent`] (roundness), [`deformation`] and [`axis_deformation`]
//!   (the l = 2 mode), [`fit_sphere`];
//! - clustering and break-up: [`nearest_neighbour_distances`], [`clustered_fraction`],
//!   [`isolated_count`], [`component_sizes`], [`outside_main_body`];
//! - wetting: [`contact_angle`] of a sessile drop, by a spherical-cap formula and a sphere fit,
//!   and [`wall_layer`], the order of the particles in a layer along the wall;
//! - time series: [`linear_fit`] ([`weighted_linear_fit`]) and [`fit_damped_oscillation`] (frequency and damping of an
//!   oscillating drop).
//!
//! Neighbour queries use a hashed uniform grid private to this module, so they cost O(n)
//! expected for sets of roughly uniform density such as fluid particles.

use glam::{DVec3, Vec3};
use rayon::prelude::*;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::hash::{BuildHasherDefault, Hasher};

/// Least-squares line y = slope·x + intercept with its coefficient of determination R².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearFit {
    /// dy/dx of the fitted line.
    pub slope: f64,
    /// The fitted line's value at x = 0.
    pub intercept: f64,
    /// 1 − (residual sum of squares)/(total sum of squares about the mean of y); 1 when y is
    /// constant and fitted exactly.
    pub r2: f64,
}

/// Ordinary least-squares line through the points (x_i, y_i).
///
/// Returns NaN fields for fewer than two points or when all x are equal (no unique line).
///
/// # Panics
/// If `x` and `y` differ in length.
pub fn linear_fit(x: &[f64], y: &[f64]) -> LinearFit {
    assert_eq!(x.len(), y.len(), "linear_fit: x and y differ in length");
    fit_line(x, y, |_| 1.0)
}

/// Least-squares line with weight w_i on point i (e.g. 1/σ_i²); R² is the weighted one.
///
/// # Panics
/// If `x`, `y` and `w` differ in length.
pub fn weighted_linear_fit(x: &[f64], y: &[f64], w: &[f64]) -> LinearFit {
    assert!(x.len() == y.len() && x.len() == w.len(), "weighted_linear_fit: x, y and w differ in length");
    fit_line(x, y, |i| w[i])
}

fn fit_line(x: &[f64], y: &[f64], weight: impl Fn(usize) -> f64) -> LinearFit {
    let nan = LinearFit { slope: f64::NAN, intercept: f64::NAN, r2: f64::NAN };
    if x.len() < 2 {
        return nan;
    }
    let sw: f64 = (0..x.len()).map(&weight).sum();
    let mx = x.iter().enumerate().map(|(i, &xi)| weight(i) * xi).sum::<f64>() / sw;
    let my = y.iter().enumerate().map(|(i, &yi)| weight(i) * yi).sum::<f64>() / sw;
    // Centred sums: the textbook Σx² − n·x̄² form cancels catastrophically for times far from 0.
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (i, (&xi, &yi)) in x.iter().zip(y).enumerate() {
        let (dx, dy, w) = (xi - mx, yi - my, weight(i));
        sxx += w * dx * dx;
        sxy += w * dx * dy;
        syy += w * dy * dy;
    }
    if sxx <= 0.0 || !sxx.is_finite() {
        return nan;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_res: f64 =
        x.iter().zip(y).enumerate().map(|(i, (&xi, &yi))| weight(i) * (yi - (slope * xi + intercept)).powi(2)).sum();
    let r2 = if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 };
    LinearFit { slope, intercept, r2 }
}

/// Mean position of the points (NaN for an empty set).
pub fn centroid(points: &[Vec3]) -> DVec3 {
    if points.is_empty() {
        return DVec3::NAN;
    }
    points.iter().fold(DVec3::ZERO, |s, p| s + p.as_dvec3()) / points.len() as f64
}

/// `n` unit directions spread evenly over the sphere (Fibonacci lattice): equal-area bands in
/// the y coordinate, each turned by the golden angle.
pub fn fibonacci_directions(n: usize) -> Vec<DVec3> {
    let golden_angle = PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            // Band midpoints, so neither pole is sampled twice and the set is symmetric in y.
            let y = 1.0 - (2 * i + 1) as f64 / n as f64;
            let r = (1.0 - y * y).max(0.0).sqrt();
            let phi = golden_angle * i as f64;
            DVec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect()
}

/// Directional extents of a particle set about its centroid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extent {
    /// max e / min e: 1 for a sphere, up to √3 for a cube (diagonal against face). A cube's
    /// extent rises linearly away from a face normal, so its ratio approaches √3 slowly with the
    /// number of directions (about 1.64 with 300, whose nearest to an axis is 4.7° off).
    pub ratio: f64,
    /// Mean of e(d) over the directions (≈ the radius for a round drop).
    pub mean: f64,
    /// Smallest e(d).
    pub min: f64,
    /// Largest e(d).
    pub max: f64,
}

/// Roundness of a particle set: for each of `directions` Fibonacci directions d, the extent
/// e(d) = maxᵢ (xᵢ − c)·d about the centroid c.
///
/// Extents are measured to particle centres, so a lattice sphere of radius R sampled at spacing
/// Δx reads a ratio up to about 1 + Δx/R. Returns NaN fields for an empty set or no directions.
pub fn extent(points: &[Vec3], directions: usize) -> Extent {
    if points.is_empty() || directions == 0 {
        return Extent { ratio: f64::NAN, mean: f64::NAN, min: f64::NAN, max: f64::NAN };
    }
    let c = centroid(points);
    let rel: Vec<DVec3> = points.iter().map(|p| p.as_dvec3() - c).collect();
    let e: Vec<f64> = fibonacci_directions(directions)
        .par_iter()
        .map(|d| rel.iter().fold(f64::NEG_INFINITY, |m, r| m.max(r.dot(*d))))
        .collect();
    let min = e.iter().copied().fold(f64::INFINITY, f64::min);
    let max = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    Extent { ratio: max / min, mean, min, max }
}

/// Distance from each point to its nearest other point (f64::INFINITY for a lone point; 0 for
/// a point with a duplicate).
pub fn nearest_neighbour_distances(points: &[Vec3]) -> Vec<f64> {
    let pts = to_dvec(points);
    let n = pts.len();
    if n < 2 {
        return vec![f64::INFINITY; n];
    }
    let Some(spacing) = typical_spacing(&pts) else {
        // Every sampled point coincides with another: no length scale to size cells by, and
        // most distances are 0, so a brute-force pass over the few others is the honest choice.
        return (0..n).into_par_iter().map(|i| brute_nearest(&pts, i)).collect();
    };
    let (lo, hi) = bounds(&pts);
    // One and a half spacings per cell: most points find their neighbour within the first ring,
    // and the cap keeps cell keys far from i64 overflow.
    let cell = (1.5 * spacing).max((hi - lo).max_element() / KEY_RANGE);
    let grid = HashGrid::new(&pts, lo, cell);
    (0..n)
        .into_par_iter()
        .map(|i| {
            let p = pts[i];
            let k = grid.key(p);
            let mut best2 = f64::INFINITY;
            for ring in 0..=MAX_RING {
                for_ring(ring, |o| {
                    for &j in grid.items_at((k.0 + o.0, k.1 + o.1, k.2 + o.2)) {
                        if j as usize != i {
                            best2 = best2.min(p.distance_squared(pts[j as usize]));
                        }
                    }
                });
                // Rings 0..=ring hold every point within ring·cell of p (p lies inside its own
                // cell), so nothing unscanned can beat a best that close.
                let covered = ring as f64 * cell;
                if best2 <= covered * covered {
                    return best2.sqrt();
                }
            }
            // Outliers far from everything: rare for fluid particles, so an O(n) scan each is cheaper
            // than growing rings through empty space.
            brute_nearest(&pts, i)
        })
        .collect()
}

/// The radial distribution function g(r) about the points within `inner_radius` of `centre`,
/// over `bins` equal bins of [0, `reach`): pair counts per reference point divided by those of
/// a uniform medium at the reference region's number density. The neighbour shells of a
/// particle packing are its peaks; a uniform medium reads 1. Empty without reference points.
pub fn radial_distribution(points: &[Vec3], centre: DVec3, inner_radius: f64, reach: f64, bins: usize) -> Vec<f64> {
    let pts = to_dvec(points);
    let reference: Vec<usize> = (0..pts.len()).filter(|&i| pts[i].distance(centre) < inner_radius).collect();
    if reference.is_empty() || bins == 0 {
        return Vec::new();
    }
    let width = reach / bins as f64;
    // Cells of `reach`: every pair closer than it lies in the 27 cells about a point.
    let (lo, hi) = bounds(&pts);
    let grid = HashGrid::new(&pts, lo, reach.max((hi - lo).max_element() / KEY_RANGE));
    let counts = reference
        .par_iter()
        .map(|&i| {
            let mut row = vec![0u64; bins];
            let k = grid.key(pts[i]);
            for ring in 0..=1 {
                for_ring(ring, |o| {
                    for &j in grid.items_at((k.0 + o.0, k.1 + o.1, k.2 + o.2)) {
                        let r = pts[i].distance(pts[j as usize]);
                        if j as usize != i && r < reach {
                            row[((r / width) as usize).min(bins - 1)] += 1;
                        }
                    }
                });
            }
            row
        })
        .reduce(|| vec![0u64; bins], |a, b| a.iter().zip(&b).map(|(x, y)| x + y).collect());
    let density = reference.len() as f64 / (4.0 / 3.0 * std::f64::consts::PI * inner_radius.powi(3));
    counts
        .iter()
        .enumerate()
        .map(|(k, &c)| c as f64 / (reference.len() as f64 * density * shell_volume(k, width)))
        .collect()
}

/// Volume of the k-th spherical shell of width `width` about a point.
fn shell_volume(k: usize, width: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * (((k + 1) as f64 * width).powi(3) - (k as f64 * width).powi(3))
}

/// Fraction of points whose nearest other point is closer than `distance` (strictly): the
/// "cobweb" clustering metric, used with 0.6Δx. 0 for an empty set.
pub fn clustered_fraction(points: &[Vec3], distance: f64) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let close = nearest_neighbour_distances(points).iter().filter(|&&d| d < distance).count();
    close as f64 / points.len() as f64
}

/// Number of isolated points: those with no other point closer than `distance` (strictly), so
/// `isolated_count` and [`clustered_fraction`] partition the set. A lone point is isolated.
pub fn isolated_count(points: &[Vec3], distance: f64) -> usize {
    points.len() - nearest_neighbour_distances(points).iter().filter(|&&d| d < distance).count()
}

/// Sizes of the connected components when two points are linked if closer than `link`
/// (strictly), largest first.
pub fn component_sizes(points: &[Vec3], link: f64) -> Vec<usize> {
    let labels = component_labels(points, link);
    let mut count = vec![0usize; points.len()];
    for &l in &labels {
        count[l as usize] += 1;
    }
    let mut sizes: Vec<usize> = count.into_iter().filter(|&c| c > 0).collect();
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    sizes
}

/// For each point, a label of its connected component (links as in [`component_sizes`]):
/// points share a label exactly when they are connected. Labels lie in 0..points.len().
pub fn component_labels(points: &[Vec3], link: f64) -> Vec<u32> {
    let n = points.len();
    if n == 0 {
        return Vec::new();
    }
    if link.is_nan() || link <= 0.0 {
        return (0..n as u32).collect();
    }
    if link == f64::INFINITY {
        return vec![0; n];
    }
    let pts = to_dvec(points);
    let (lo, hi) = bounds(&pts);
    // Cells of half the link have a diagonal (√3/2·link) shorter than the link, so a cell's
    // points are all linked without looking at pairs, and two neighbouring cells need only one
    // linked pair; dense blobs then cost O(cells), not O(pairs). Only an absurdly short link
    // against the set's size (beyond KEY_RANGE) loses that and falls back to pair tests.
    let cell = (0.5 * link).max((hi - lo).max_element() / KEY_RANGE);
    let cell_linked = cell * 3f64.sqrt() < link;
    let reach = (link / cell).ceil() as i64;
    let link2 = link * link;
    let grid = HashGrid::new(&pts, lo, cell);
    let mut sets = UnionFind::new(n);
    for (ci, &key) in grid.keys.iter().enumerate() {
        let items = grid.items(ci);
        if cell_linked {
            for &j in &items[1..] {
                sets.union(items[0], j);
            }
        } else {
            for (a, &i) in items.iter().enumerate() {
                for &j in &items[a + 1..] {
                    if pts[i as usize].distance_squared(pts[j as usize]) < link2 {
                        sets.union(i, j);
                    }
                }
            }
        }
        // Half of the neighbourhood (offsets lexicographically after zero) visits each cell pair once.
        for ox in 0..=reach {
            for oy in -reach..=reach {
                for oz in -reach..=reach {
                    if (ox, oy, oz) <= (0, 0, 0) {
                        continue;
                    }
                    let other = grid.items_at((key.0 + ox, key.1 + oy, key.2 + oz));
                    if other.is_empty() || (cell_linked && sets.find(items[0]) == sets.find(other[0])) {
                        continue;
                    }
                    'pairs: for &i in items {
                        for &j in other {
                            if pts[i as usize].distance_squared(pts[j as usize]) < link2 {
                                sets.union(i, j);
                                if cell_linked {
                                    break 'pairs;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    (0..n as u32).map(|i| sets.find(i)).collect()
}

/// For each of `points`, whether a point of `others` lies closer than `distance` (strictly):
/// which fluid particles touch another phase or a solid. All false when `others` is empty.
pub fn near(points: &[Vec3], others: &[Vec3], distance: f64) -> Vec<bool> {
    if others.is_empty() || distance.is_nan() || distance <= 0.0 {
        return vec![false; points.len()];
    }
    let pts = to_dvec(others);
    let (lo, hi) = bounds(&pts);
    let grid = HashGrid::new(&pts, lo, distance.max((hi - lo).max_element() / KEY_RANGE));
    let d2 = distance * distance;
    points
        .par_iter()
        .map(|p| {
            let p = p.as_dvec3();
            let k = grid.key(p);
            // Cells of `distance`: every closer point lies in the 27 cells about p.
            let mut found = false;
            for ring in 0..=1 {
                for_ring(ring, |o| {
                    found = found
                        || grid
                            .items_at((k.0 + o.0, k.1 + o.1, k.2 + o.2))
                            .iter()
                            .any(|&j| p.distance_squared(pts[j as usize]) < d2);
                });
            }
            found
        })
        .collect()
}

/// For each point, how many other points lie closer than `distance` (strictly): a particle in a
/// sheet has several, one in a chain two, a lone one none.
pub fn neighbour_counts(points: &[Vec3], distance: f64) -> Vec<usize> {
    if points.is_empty() || distance.is_nan() || distance <= 0.0 {
        return vec![0; points.len()];
    }
    let pts = to_dvec(points);
    let (lo, hi) = bounds(&pts);
    let grid = HashGrid::new(&pts, lo, distance.max((hi - lo).max_element() / KEY_RANGE));
    let d2 = distance * distance;
    (0..pts.len())
        .into_par_iter()
        .map(|i| {
            let (p, k) = (pts[i], grid.key(pts[i]));
            let mut count = 0;
            for ring in 0..=1 {
                for_ring(ring, |o| {
                    count += grid
                        .items_at((k.0 + o.0, k.1 + o.1, k.2 + o.2))
                        .iter()
                        .filter(|&&j| j as usize != i && p.distance_squared(pts[j as usize]) < d2)
                        .count();
                });
            }
            count
        })
        .collect()
}

/// For each point, whether it belongs to the largest connected component (links as in
/// [`component_sizes`]; of equal ones, the one holding the earliest point).
pub fn in_largest_component(points: &[Vec3], link: f64) -> Vec<bool> {
    let labels = component_labels(points, link);
    let mut count = vec![0usize; points.len()];
    for &l in &labels {
        count[l as usize] += 1;
    }
    let Some(&largest) = count.iter().max() else { return Vec::new() };
    let main = labels.iter().copied().find(|&l| count[l as usize] == largest);
    labels.iter().map(|&l| Some(l) == main).collect()
}

/// Pieces that leave a body, each counted once: the drops off a tap, the drips off a ball, the
/// bubbles off a nozzle. Ids already seen in an earlier piece mark a piece as counted.
#[derive(Clone, Debug, Default)]
pub struct Departures {
    seen: std::collections::HashSet<u32>,
}

impl Departures {
    /// Of the components (`labels` from [`component_labels`], `ids` the particles' ids) for which
    /// `detached(label)` holds, the particle counts of those not counted before, in label order;
    /// marks them counted.
    pub fn new_pieces(&mut self, ids: &[u32], labels: &[u32], detached: impl Fn(u32) -> bool) -> Vec<usize> {
        let mut pieces: std::collections::BTreeMap<u32, Vec<u32>> = Default::default();
        for (&id, &l) in ids.iter().zip(labels) {
            if detached(l) {
                pieces.entry(l).or_default().push(id);
            }
        }
        let mut counts = Vec::new();
        for members in pieces.values() {
            if members.iter().any(|id| self.seen.contains(id)) {
                continue;
            }
            self.seen.extend(members.iter().copied());
            counts.push(members.len());
        }
        counts
    }
}

/// Number of points outside the largest component at link length `link` (ejected particles and
/// filaments; used with 2Δx). 0 for an empty set.
pub fn outside_main_body(points: &[Vec3], link: f64) -> usize {
    points.len() - component_sizes(points, link).first().copied().unwrap_or(0)
}

/// A least-squares sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereFit {
    /// Centre of the sphere.
    pub centre: DVec3,
    /// Radius of the sphere.
    pub radius: f64,
    /// Root-mean-square geometric residual |xᵢ − centre| − radius.
    pub rms: f64,
}

/// Least-squares sphere through the points.
///
/// The algebraic fit |x|² = 2c·x + (r² − |c|²) is linear in its unknowns and solved by normal
/// equations on centred, scaled coordinates; it is biased on noisy partial caps, so a few
/// Gauss–Newton steps then minimise the geometric distances. Returns None for fewer than 4
/// points or a degenerate set (coplanar, collinear or coincident points).
pub fn fit_sphere(points: &[Vec3]) -> Option<SphereFit> {
    if points.len() < 4 {
        return None;
    }
    let m = centroid(points);
    let rel: Vec<DVec3> = points.iter().map(|p| p.as_dvec3() - m).collect();
    // Unit rms radius makes the pivot tolerance below scale-free.
    let scale = (rel.iter().map(|r| r.length_squared()).sum::<f64>() / rel.len() as f64).sqrt();
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    let u: Vec<DVec3> = rel.iter().map(|r| *r / scale).collect();
    let n = u.len() as f64;

    let mut ata = [[0.0; 4]; 4];
    let mut atb = [0.0; 4];
    for p in &u {
        let row = [2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0];
        let b = p.length_squared();
        for a in 0..4 {
            for c in 0..4 {
                ata[a][c] += row[a] * row[c];
            }
            atb[a] += row[a] * b;
        }
    }
    // f32 input rounding gives planar sets an out-of-plane variance of ~1e-14 relative; real caps,
    // even shallow ones, sit far above this.
    let sol = solve(ata, atb, 1e-12 * n)?;
    let mut c = DVec3::new(sol[0], sol[1], sol[2]);
    let r2 = sol[3] + c.length_squared();
    if !(r2 > 0.0 && r2.is_finite()) {
        return None;
    }
    let mut r = r2.sqrt();

    let cost = |c: DVec3, r: f64| u.iter().map(|p| (p.distance(c) - r).powi(2)).sum::<f64>();
    let mut current = cost(c, r);
    for _ in 0..20 {
        let mut jtj = [[0.0; 4]; 4];
        let mut jtr = [0.0; 4];
        for p in &u {
            let d = p.distance(c);
            if d == 0.0 {
                continue; // the residual's direction is undefined at the centre
            }
            let g = (c - *p) / d;
            let row = [g.x, g.y, g.z, -1.0];
            let res = d - r;
            for a in 0..4 {
                for b in 0..4 {
                    jtj[a][b] += row[a] * row[b];
                }
                jtr[a] -= row[a] * res;
            }
        }
        let Some(step) = solve(jtj, jtr, 1e-12 * n) else { break };
        // Step halving keeps the refinement from ever making the algebraic fit worse.
        let mut t = 1.0;
        let mut improved = false;
        while t > 1e-3 {
            let (c1, r1) = (c + t * DVec3::new(step[0], step[1], step[2]), r + t * step[3]);
            let next = cost(c1, r1);
            if next <= current {
                (c, r, current) = (c1, r1, next);
                improved = true;
                break;
            }
            t *= 0.5;
        }
        let size = step.iter().map(|s| s * s).sum::<f64>().sqrt();
        if !improved || size < 1e-12 {
            break;
        }
    }
    let fit = SphereFit { centre: m + c * scale, radius: r.abs() * scale, rms: (current / n).sqrt() * scale };
    (fit.centre.is_finite() && fit.radius.is_finite() && fit.rms.is_finite()).then_some(fit)
}

/// Contact-angle measurements of a sessile drop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapMeasure {
    /// θ from the cap formula 2·atan(height/base_radius), in degrees.
    pub cap_deg: f64,
    /// θ from the sphere fit, acos((wall_y − centre.y)/(radius + Δx/2)), in degrees.
    pub sphere_deg: f64,
    /// Contact radius a: the first layer's largest distance from the drop axis, plus Δx/2.
    pub base_radius: f64,
    /// Drop height above the wall: max y + Δx/2 − wall_y.
    pub height: f64,
    /// The sphere fitted to the outer-shell particle centres (radius to centres, not to the
    /// fluid surface), None if too few particles or a degenerate shell.
    pub sphere: Option<SphereFit>,
}

/// Contact angle of a sessile drop on the horizontal wall y = `wall_y` (y up); the drop's
/// particles have spacing `dx`. Angles above 90° mean a non-wetting drop.
///
/// - **Cap**: the drop's vertical axis runs through its centroid's (x, z). The contact radius a
///   is the largest horizontal distance from that axis among first-layer particles
///   (y < wall_y + 1.5Δx), plus Δx/2 for the fluid beyond the particle centres; the height is
///   max y + Δx/2 − wall_y; then θ = 2·atan(height/a), which holds for a spherical cap of any θ.
/// - **Sphere**: start from the sphere of that cap (radius (a² + h²)/2h, centre on the axis).
///   Three times: take the *outer shell*, the particles with y > wall_y + `exclude_height`
///   (clear of the distorted foot at the contact line) whose distance from the current centre
///   exceeds (current surface radius − Δx), i.e. the outermost particle layer; fit a sphere to
///   them; set the surface radius to the fitted radius + Δx/2 (the shell's centres lie about half
///   a spacing inside the surface). Then θ = acos((wall_y − centre.y)/surface radius).
///
/// Fields that cannot be measured (empty drop, no first layer, too few shell particles) are NaN
/// and `sphere` is None.
pub fn contact_angle(drop: &[Vec3], wall_y: f64, dx: f64, exclude_height: f64) -> CapMeasure {
    let mut out =
        CapMeasure { cap_deg: f64::NAN, sphere_deg: f64::NAN, base_radius: f64::NAN, height: f64::NAN, sphere: None };
    if drop.is_empty() || dx.is_nan() || dx <= 0.0 {
        return out;
    }
    let pts = to_dvec(drop);
    let c = centroid(drop);
    let first_layer = wall_y + 1.5 * dx;
    let reach = pts
        .iter()
        .filter(|p| p.y < first_layer)
        .map(|p| ((p.x - c.x).powi(2) + (p.z - c.z).powi(2)).sqrt())
        .fold(f64::NAN, f64::max);
    let top = pts.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let (a, h) = (reach + 0.5 * dx, top + 0.5 * dx - wall_y);
    out.base_radius = a;
    out.height = h;
    out.cap_deg = (2.0 * (h / a).atan()).to_degrees();
    if !(a > 0.0 && h > 0.0) {
        return out;
    }

    let r0 = (a * a + h * h) / (2.0 * h);
    let mut centre = DVec3::new(c.x, wall_y + h - r0, c.z);
    let mut radius = r0;
    let floor = wall_y + exclude_height;
    for _ in 0..3 {
        let inner = (radius - dx).max(0.0);
        let shell: Vec<Vec3> = pts
            .iter()
            .filter(|p| p.y > floor && p.distance_squared(centre) > inner * inner)
            .map(|p| p.as_vec3())
            .collect();
        let Some(fit) = fit_sphere(&shell) else { break };
        out.sphere = Some(fit);
        centre = fit.centre;
        radius = fit.radius + 0.5 * dx;
    }
    if out.sphere.is_some() {
        out.sphere_deg = ((wall_y - centre.y) / radius).clamp(-1.0, 1.0).acos().to_degrees();
    }
    out
}

/// The l = 2 deformation D = (λmax − λmin)/(λmax + λmin) of the second-moment tensor
/// M = Σ (x − c)(x − c)ᵀ / n: 0 for a sphere, (a² − b²)/(a² + b²) for a spheroid of semi-axes
/// a, b. Sign-free; see [`axis_deformation`] to follow an oscillation. NaN for an empty set or
/// coincident points.
pub fn deformation(points: &[Vec3]) -> f64 {
    let m = second_moments(points);
    let ev = symmetric_eigenvalues(m);
    (ev[2] - ev[0]) / (ev[2] + ev[0])
}

/// Signed deformation along a fixed axis (0 = x, 1 = y, 2 = z):
/// (M_aa − mean of the other two diagonal entries)/(trace/3). Positive when the set is prolate
/// along the axis, negative when oblate, so it changes sign every half period of an l = 2
/// oscillation whose axis is known. NaN for an empty set or coincident points.
///
/// # Panics
/// If `axis` > 2.
pub fn axis_deformation(points: &[Vec3], axis: usize) -> f64 {
    assert!(axis < 3, "axis_deformation: axis {axis} is not 0, 1 or 2");
    let m = second_moments(points);
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    let trace = m[0][0] + m[1][1] + m[2][2];
    (m[axis][axis] - 0.5 * (m[b][b] + m[c][c])) / (trace / 3.0)
}

/// A damped oscillation y(t) ≈ y∞ + A e^{−βt} cos(ωt + φ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillation {
    /// Angular frequency ω.
    pub omega: f64,
    /// Decay rate β (≥ 0).
    pub decay: f64,
    /// Amplitude A at the first sample time.
    pub amplitude: f64,
    /// Fraction of the variance of y (about its mean) the fit explains.
    pub explained: f64,
}

/// Angular frequency and decay rate of a damped oscillation sampled at times `t`.
///
/// After subtracting the mean of the last quarter of samples (≈ y∞, so the constant term is
/// small), ω is scanned on a grid from 2π/(time span) to π/(median sample interval) in steps
/// of 1/8 of the lowest frequency, against decay rates β·span ∈ {0, ⅛, …, 8}; at each (ω, β) the
/// basis {1, e^{−βt}cos ωt, e^{−βt}sin ωt} is fitted by linear least squares. The best pair is
/// refined by alternating golden-section searches on the residual. Samples need not be
/// uniform or sorted; non-finite samples are dropped.
///
/// Returns None for fewer than 8 samples, when the fit covers fewer than 1.5 periods of the
/// span, or when it explains less than half the variance (noise, or no oscillation).
///
/// # Panics
/// If `t` and `y` differ in length.
pub fn fit_damped_oscillation(t: &[f64], y: &[f64]) -> Option<Oscillation> {
    assert_eq!(t.len(), y.len(), "fit_damped_oscillation: t and y differ in length");
    let mut samples: Vec<(f64, f64)> =
        t.iter().zip(y).filter(|(a, b)| a.is_finite() && b.is_finite()).map(|(&a, &b)| (a, b)).collect();
    if samples.len() < 8 {
        return None;
    }
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let t0 = samples[0].0;
    // Times from the first sample keep e^{−βt} of order one whatever the clock reads.
    let ts: Vec<f64> = samples.iter().map(|s| s.0 - t0).collect();
    let span = ts[ts.len() - 1];
    if span <= 0.0 {
        return None;
    }
    let mut gaps: Vec<f64> = ts.windows(2).map(|w| w[1] - w[0]).filter(|&g| g > 0.0).collect();
    gaps.sort_by(f64::total_cmp);
    let dt = gaps[gaps.len() / 2];
    let tail = &samples[samples.len() * 3 / 4..];
    let y_inf = tail.iter().map(|s| s.1).sum::<f64>() / tail.len() as f64;
    let ys: Vec<f64> = samples.iter().map(|s| s.1 - y_inf).collect();
    let mean = ys.iter().sum::<f64>() / ys.len() as f64;
    let ss_tot: f64 = ys.iter().map(|v| (v - mean).powi(2)).sum();
    let yy: f64 = ys.iter().map(|v| v * v).sum();
    if !ss_tot.is_finite() || ss_tot <= 0.0 {
        return None;
    }

    let (w_lo, w_hi) = (2.0 * PI / span, PI / dt);
    if w_hi <= w_lo {
        return None;
    }
    let steps = (((w_hi - w_lo) / (w_lo / 8.0)).ceil() as usize).clamp(1, 20_000);
    let w_step = (w_hi - w_lo) / steps as f64;
    let betas: Vec<f64> = [0.0, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0].iter().map(|b| b / span).collect();
    let beta_hi = 32.0 / span;
    let decays: Vec<Vec<f64>> = betas.iter().map(|b| ts.iter().map(|t| (-b * t).exp()).collect()).collect();

    let mut best = (f64::INFINITY, w_lo, 0usize);
    let (mut cos, mut sin) = (vec![0.0; ts.len()], vec![0.0; ts.len()]);
    for s in 0..=steps {
        let w = w_lo + s as f64 * w_step;
        for (k, t) in ts.iter().enumerate() {
            (sin[k], cos[k]) = (w * t).sin_cos();
        }
        for (bi, e) in decays.iter().enumerate() {
            let res = damped_fit(&ys, yy, e.iter().zip(&cos).zip(&sin).map(|((e, c), s)| (e * c, e * s))).0;
            if res < best.0 {
                best = (res, w, bi);
            }
        }
    }
    let fit_at = |w: f64, b: f64| {
        let cols = ts.iter().map(|&t| {
            let (s, c) = (w * t).sin_cos();
            let e = (-b * t).exp();
            (e * c, e * s)
        });
        damped_fit(&ys, yy, cols)
    };
    let (_, mut w, bi) = best;
    let mut b = betas[bi];
    // Start with the grid cells around the best node, then shrink: the residual is close to
    // separable in ω and β near its minimum, so alternating 1-D searches converge quickly.
    let mut w_half = w_step;
    let (mut b_lo, mut b_hi) = (betas[bi.saturating_sub(1)], betas.get(bi + 1).copied().unwrap_or(beta_hi));
    for _ in 0..4 {
        w = golden((w - w_half).max(w_lo), (w + w_half).min(w_hi), |x| fit_at(x, b).0);
        b = golden(b_lo, b_hi, |x| fit_at(w, x).0);
        w_half *= 0.5;
        let b_half = 0.25 * (b_hi - b_lo); // half the last bracket's width, centred on the new β
        (b_lo, b_hi) = ((b - b_half).max(0.0), (b + b_half).min(beta_hi));
    }

    let (ss_res, coef) = fit_at(w, b);
    let explained = 1.0 - ss_res / ss_tot;
    let periods = w * span / (2.0 * PI);
    if periods < 1.5 || explained.is_nan() || explained < 0.5 {
        return None;
    }
    Some(Oscillation { omega: w, decay: b, amplitude: coef[1].hypot(coef[2]), explained })
}

// ----- private helpers -----

/// Cell keys stay below this many cells across the set's extent, far from i64 overflow.
const KEY_RANGE: f64 = (1u64 << 40) as f64;
/// Rings of cells searched for a nearest neighbour before falling back to a scan of all points.
const MAX_RING: i64 = 3;

fn to_dvec(points: &[Vec3]) -> Vec<DVec3> {
    points.iter().map(|p| p.as_dvec3()).collect()
}

fn bounds(pts: &[DVec3]) -> (DVec3, DVec3) {
    pts.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

fn brute_nearest(pts: &[DVec3], i: usize) -> f64 {
    let p = pts[i];
    let best = pts
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(_, q)| p.distance_squared(*q))
        .fold(f64::INFINITY, f64::min);
    best.sqrt()
}

/// Median nearest-neighbour distance of an evenly strided sample of up to 64 points, by brute
/// force: a cell size from the data itself, unlike one from the bounding box, is not fooled by a
/// drop plus a few far-flung particles. None if every sampled distance is 0.
fn typical_spacing(pts: &[DVec3]) -> Option<f64> {
    let samples = pts.len().min(64);
    let stride = pts.len() / samples;
    let mut d: Vec<f64> = (0..samples)
        .into_par_iter()
        .map(|s| brute_nearest(pts, s * stride))
        .filter(|&d| d > 0.0 && d.is_finite())
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// Calls `f` with each cell offset on the surface of the cube of Chebyshev radius `ring`.
fn for_ring(ring: i64, mut f: impl FnMut((i64, i64, i64))) {
    for x in -ring..=ring {
        for y in -ring..=ring {
            for z in -ring..=ring {
                if x.abs().max(y.abs()).max(z.abs()) == ring {
                    f((x, y, z));
                }
            }
        }
    }
}

type CellKey = (i64, i64, i64);

/// FxHash-style multiply–rotate hasher: cell keys are small integers, and SipHash's DoS
/// resistance is wasted on them at several times the cost.
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
}

/// Hashed uniform grid: only occupied cells are stored, so empty space around a drop and its
/// ejected particles costs nothing. Points are counting-sorted by cell into one array.
struct HashGrid {
    lo: DVec3,
    inv_cell: f64,
    cells: HashMap<CellKey, u32, BuildHasherDefault<CellHasher>>,
    keys: Vec<CellKey>,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl HashGrid {
    fn new(pts: &[DVec3], lo: DVec3, cell: f64) -> Self {
        let mut grid = HashGrid {
            lo,
            inv_cell: 1.0 / cell,
            cells: HashMap::default(),
            keys: Vec::new(),
            starts: Vec::new(),
            items: vec![0; pts.len()],
        };
        let mut counts: Vec<u32> = Vec::new();
        let ids: Vec<u32> = pts
            .iter()
            .map(|p| {
                let key = grid.key(*p);
                let next = grid.keys.len() as u32;
                let id = *grid.cells.entry(key).or_insert(next);
                if id == next {
                    grid.keys.push(key);
                    counts.push(0);
                }
                counts[id as usize] += 1;
                id
            })
            .collect();
        grid.starts = Vec::with_capacity(counts.len() + 1);
        let mut sum = 0;
        grid.starts.push(0);
        for c in &counts {
            sum += c;
            grid.starts.push(sum);
        }
        let mut fill = grid.starts.clone();
        for (i, id) in ids.into_iter().enumerate() {
            grid.items[fill[id as usize] as usize] = i as u32;
            fill[id as usize] += 1;
        }
        grid
    }

    fn key(&self, p: DVec3) -> CellKey {
        let k = ((p - self.lo) * self.inv_cell).floor();
        (k.x as i64, k.y as i64, k.z as i64)
    }

    fn items(&self, cell: usize) -> &[u32] {
        &self.items[self.starts[cell] as usize..self.starts[cell + 1] as usize]
    }

    fn items_at(&self, key: CellKey) -> &[u32] {
        self.cells.get(&key).map_or(&[], |&c| self.items(c as usize))
    }
}

/// Disjoint sets with path halving and union by size.
struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind { parent: (0..n as u32).collect(), size: vec![1; n] }
    }

    fn find(&mut self, mut i: u32) -> u32 {
        while self.parent[i as usize] != i {
            let grand = self.parent[self.parent[i as usize] as usize];
            self.parent[i as usize] = grand;
            i = grand;
        }
        i
    }

    fn union(&mut self, a: u32, b: u32) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a as usize] < self.size[b as usize] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b as usize] = a;
        self.size[a as usize] += self.size[b as usize];
    }
}

/// Solves the n×n system by Gaussian elimination with partial pivoting; None if a pivot falls
/// to `tol` or below (singular for the caller's scale).
fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N], tol: f64) -> Option<[f64; N]> {
    for col in 0..N {
        let piv = (col..N).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].is_nan() || a[piv][col].abs() <= tol {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..N {
            let f = a[row][col] / a[col][col];
            let pivot_row = a[col];
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; N];
    for row in (0..N).rev() {
        let s: f64 = (row + 1..N).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}

/// Linear least squares of y on {1, u, v} for the given (u, v) columns; returns the residual sum
/// of squares (from yᵀy − cᵀAᵀy, one pass) and the coefficients.
fn damped_fit(y: &[f64], yy: f64, cols: impl Iterator<Item = (f64, f64)>) -> (f64, [f64; 3]) {
    let mut g = [[0.0; 3]; 3];
    let mut h = [0.0; 3];
    for ((u, v), &yi) in cols.zip(y) {
        let row = [1.0, u, v];
        for a in 0..3 {
            for b in a..3 {
                g[a][b] += row[a] * row[b];
            }
            h[a] += row[a] * yi;
        }
    }
    (g[1][0], g[2][0], g[2][1]) = (g[0][1], g[0][2], g[1][2]);
    // A tiny ridge keeps the columns solvable where sin ωt vanishes at every sample (ω at the
    // Nyquist limit of uniform sampling) or e^{−βt} has killed them.
    let ridge = 1e-12 * (g[0][0] + g[1][1] + g[2][2]);
    for (a, row) in g.iter_mut().enumerate() {
        row[a] += ridge;
    }
    match solve(g, h, 0.0) {
        Some(c) => ((yy - (c[0] * h[0] + c[1] * h[1] + c[2] * h[2])).max(0.0), c),
        None => (yy, [0.0; 3]),
    }
}

/// Minimiser of `f` on [lo, hi] by golden-section search (f assumed unimodal there).
fn golden(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..50 {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

fn second_moments(points: &[Vec3]) -> [[f64; 3]; 3] {
    let c = centroid(points);
    let mut m = [[0.0; 3]; 3];
    for p in points {
        let r = (p.as_dvec3() - c).to_array();
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += r[a] * r[b];
            }
        }
    }
    let n = points.len() as f64;
    m.map(|row| row.map(|v| v / n))
}

/// Eigenvalues of a symmetric 3×3 matrix, ascending, by the trigonometric closed form
/// (Smith 1961): exact for the diagonal case and accurate to rounding otherwise.
fn symmetric_eigenvalues(m: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
    let q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    let p2 = (m[0][0] - q).powi(2) + (m[1][1] - q).powi(2) + (m[2][2] - q).powi(2) + 2.0 * p1;
    let mut ev = if p2 <= 0.0 || p1 == 0.0 {
        [m[0][0], m[1][1], m[2][2]]
    } else {
        let p = (p2 / 6.0).sqrt();
        let b = |i: usize, j: usize| (m[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1)) - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (0.5 * det).clamp(-1.0, 1.0).acos() / 3.0;
        let hi = q + 2.0 * p * phi.cos();
        let lo = q + 2.0 * p * (phi + 2.0 * PI / 3.0).cos();
        [lo, 3.0 * q - hi - lo, hi]
    };
    ev.sort_by(f64::total_cmp);
    ev
}

/// The structure of one layer of particles parallel to a wall at y = `wall_y`: those with
/// `lo`Δx ≤ y − wall_y < `hi`Δx.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayerMeasure {
    /// Particles in the layer.
    pub count: usize,
    /// Their mean height above the wall, in Δx.
    pub height: f64,
    /// Particles per Δx² of the disc they cover (radius: the farthest from their centroid +
    /// Δx/2, which a disc cut from a square lattice of spacing Δx reads as about 0.9).
    pub areal_density: f64,
    /// Mean |Σ_j exp(4iφ_ij)|/N_i over the particles with at least two in-layer neighbours
    /// within 1.25Δx (φ_ij the bond's angle in the wall's plane): 1 on a square lattice.
    pub square_order: f64,
    /// The same with exp(6iφ): 1 on a triangular (close-packed) lattice.
    pub hexagonal_order: f64,
}

/// [`LayerMeasure`] of the particles of `points` in the slab `lo`Δx ≤ y − wall_y < `hi`Δx.
pub fn wall_layer(points: &[Vec3], wall_y: f64, dx: f64, lo: f64, hi: f64) -> LayerMeasure {
    let layer: Vec<(f64, f64, f64)> = points
        .iter()
        .map(|p| (p.x as f64, p.y as f64 - wall_y, p.z as f64))
        .filter(|&(_, y, _)| y >= lo * dx && y < hi * dx)
        .collect();
    let n = layer.len();
    let mut out = LayerMeasure {
        count: n,
        height: f64::NAN,
        areal_density: f64::NAN,
        square_order: f64::NAN,
        hexagonal_order: f64::NAN,
    };
    if n == 0 {
        return out;
    }
    out.height = layer.iter().map(|p| p.1).sum::<f64>() / n as f64 / dx;
    let (cx, cz) =
        (layer.iter().map(|p| p.0).sum::<f64>() / n as f64, layer.iter().map(|p| p.2).sum::<f64>() / n as f64);
    let reach = layer.iter().map(|p| ((p.0 - cx).powi(2) + (p.2 - cz).powi(2)).sqrt()).fold(0.0, f64::max) + 0.5 * dx;
    out.areal_density = n as f64 / (PI * reach * reach) * dx * dx;
    // Nearest neighbours only: within 1.5Δx a square lattice's diagonals would cancel its ψ4.
    let link2 = (1.25 * dx).powi(2);
    let (mut square, mut hexagonal, mut counted) = (0.0, 0.0, 0usize);
    for (i, a) in layer.iter().enumerate() {
        let (mut s4, mut s6, mut k) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64), 0usize);
        for (j, b) in layer.iter().enumerate() {
            let (ux, uz) = (b.0 - a.0, b.2 - a.2);
            if i != j && ux * ux + uz * uz < link2 {
                let phi = uz.atan2(ux);
                s4 = (s4.0 + (4.0 * phi).cos(), s4.1 + (4.0 * phi).sin());
                s6 = (s6.0 + (6.0 * phi).cos(), s6.1 + (6.0 * phi).sin());
                k += 1;
            }
        }
        if k >= 2 {
            square += s4.0.hypot(s4.1) / k as f64;
            hexagonal += s6.0.hypot(s6.1) / k as f64;
            counted += 1;
        }
    }
    if counted > 0 {
        out.square_order = square / counted as f64;
        out.hexagonal_order = hexagonal / counted as f64;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::rng;

    #[test]
    fn a_wall_layer_tells_a_square_lattice_from_a_triangular_one() {
        let dx = 0.01;
        let square: Vec<Vec3> = (-10..=10)
            .flat_map(|i| (-10..=10).map(move |k| Vec3::new(i as f32 * dx, 0.5 * dx, k as f32 * dx)))
            .filter(|p| p.x * p.x + p.z * p.z < (10.0 * dx).powi(2))
            .collect();
        let s = wall_layer(&square, 0.0, dx as f64, 0.0, 1.0);
        // Triangular at the spacing of the same areal density would be denser; here the same
        // bond length Δx.
        let triangular: Vec<Vec3> = (-12..=12)
            .flat_map(|r| {
                (-12..=12).map(move |c| {
                    Vec3::new((c as f32 + 0.5 * (r & 1) as f32) * dx, 0.5 * dx, r as f32 * dx * 0.866_025_4)
                })
            })
            .filter(|p| p.x * p.x + p.z * p.z < (10.0 * dx).powi(2))
            .collect();
        let t = wall_layer(&triangular, 0.0, dx as f64, 0.0, 1.0);
        println!("square {s:?}\ntriangular {t:?}");
        assert!((s.height - 0.5).abs() < 1e-6 && (t.height - 0.5).abs() < 1e-6);
        assert!(s.square_order > 0.95 && s.hexagonal_order < 0.4, "{s:?}");
        assert!(t.hexagonal_order > 0.95 && t.square_order < 0.4, "{t:?}");
        assert!((s.areal_density - 0.9).abs() < 0.1 && (t.areal_density / s.areal_density - 1.155).abs() < 0.06);
        assert_eq!(wall_layer(&square, 0.0, dx as f64, 1.0, 2.0).count, 0);
    }

    #[test]
    fn near_finds_the_points_within_reach_of_another_set() {
        let others: Vec<Vec3> = (0..20).map(|i| Vec3::new(i as f32 * 0.1, 0.0, 0.0)).collect();
        let points = [
            Vec3::new(0.55, 0.09, 0.0),
            Vec3::new(0.55, 0.11, 0.0),
            Vec3::new(-0.5, 0.0, 0.0),
            Vec3::new(1.9, 0.0, 0.099),
        ];
        // Against a brute-force scan.
        let brute: Vec<bool> = points.iter().map(|p| others.iter().any(|q| p.distance(*q) < 0.1)).collect();
        assert_eq!(near(&points, &others, 0.1), brute);
        assert_eq!(brute, [false, false, false, true]);
        assert_eq!(near(&points, &others, 0.12), [true, false, false, true]);
        assert_eq!(near(&points, &[], 1.0), [false; 4]);
    }

    #[test]
    fn neighbour_counts_tell_a_sheet_from_a_chain() {
        // A 5×5 square sheet of spacing 1 and a chain of 5 beside it, far away.
        let mut points: Vec<Vec3> = (0..25).map(|k| Vec3::new((k % 5) as f32, 0.0, (k / 5) as f32)).collect();
        points.extend((0..5).map(|k| Vec3::new(100.0 + k as f32, 0.0, 0.0)));
        let counts = neighbour_counts(&points, 1.5);
        assert_eq!(counts[12], 8, "the sheet's centre has 4 edge and 4 diagonal neighbours");
        assert_eq!(counts[0], 3, "a corner");
        assert_eq!(&counts[25..], &[1, 2, 2, 2, 1], "the chain");
        let brute: Vec<usize> =
            points.iter().map(|p| points.iter().filter(|q| *q != p && p.distance(**q) < 1.5).count()).collect();
        assert_eq!(counts, brute);
    }

    #[test]
    fn radial_distribution_counts_the_shells_of_a_cubic_lattice() {
        let points = lattice_ball(10.0);
        let (reach, bins) = (2.0, 40);
        let g = radial_distribution(&points, DVec3::ZERO, 5.0, reach, bins);
        let width = reach / bins as f64;
        // n·g·shell volume summed up to r is the mean number of neighbours closer than r.
        let inside = points.iter().filter(|p| p.as_dvec3().length() < 5.0).count();
        let density = inside as f64 / (4.0 / 3.0 * std::f64::consts::PI * 125.0);
        let neighbours_within = |r: f64| -> f64 {
            (0..(r / width).round() as usize).map(|k| density * g[k] * shell_volume(k, width)).sum()
        };
        for (r, expected) in [(0.95, 0.0), (1.05, 6.0), (1.5, 18.0), (1.8, 26.0)] {
            let got = neighbours_within(r);
            println!("neighbours closer than {r}: {got:.6} (lattice: {expected})");
            assert!((got - expected).abs() < 1e-9, "within {r}: {got}, expected {expected}");
        }
        assert!(radial_distribution(&points, DVec3::splat(100.0), 1.0, reach, bins).is_empty());
    }

    fn lattice_ball(radius: f32) -> Vec<Vec3> {
        let r = radius.ceil() as i32;
        let mut out = Vec::new();
        for i in -r..=r {
            for j in -r..=r {
                for k in -r..=r {
                    let p = Vec3::new(i as f32, j as f32, k as f32);
                    if p.length_squared() <= radius * radius {
                        out.push(p);
                    }
                }
            }
        }
        out
    }

    fn lattice_box(nx: i32, ny: i32, nz: i32, spacing: f32, offset: Vec3) -> Vec<Vec3> {
        let mut out = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                for k in 0..nz {
                    out.push(offset + Vec3::new(i as f32, j as f32, k as f32) * spacing);
                }
            }
        }
        out
    }

    /// Lattice points (spacing 1) inside the ellipsoid of semi-axes `axes`.
    fn lattice_spheroid(axes: Vec3) -> Vec<Vec3> {
        let r = axes.max_element().ceil() as i32;
        let mut out = Vec::new();
        for i in -r..=r {
            for j in -r..=r {
                for k in -r..=r {
                    let p = Vec3::new(i as f32, j as f32, k as f32);
                    if (p / axes).length_squared() <= 1.0 {
                        out.push(p);
                    }
                }
            }
        }
        out
    }

    fn noise(state: &mut u64) -> f64 {
        rng::unit(state) as f64 - 0.5
    }

    #[test]
    fn linear_fit_exact_and_noisy() {
        let x: Vec<f64> = (0..50).map(|i| 1000.0 + i as f64 * 0.1).collect();
        let y: Vec<f64> = x.iter().map(|x| 3.0 * x - 7.0).collect();
        let fit = linear_fit(&x, &y);
        println!("exact: {fit:?}");
        assert!((fit.slope - 3.0).abs() < 1e-9 && (fit.intercept + 7.0).abs() < 1e-6 && fit.r2 > 1.0 - 1e-12);

        let mut s = 7;
        let y: Vec<f64> = x.iter().map(|x| -0.5 * x + 2.0 + 0.01 * noise(&mut s)).collect();
        let fit = linear_fit(&x, &y);
        println!("noisy: {fit:?}");
        assert!((fit.slope + 0.5).abs() < 2e-3 && fit.r2 > 0.99);

        assert!(linear_fit(&[1.0, 1.0], &[0.0, 1.0]).slope.is_nan());
        assert_eq!(linear_fit(&[0.0, 1.0, 2.0], &[4.0; 3]), LinearFit { slope: 0.0, intercept: 4.0, r2: 1.0 });
    }

    #[test]
    fn centroid_and_directions() {
        let c = centroid(&[Vec3::ZERO, Vec3::new(2.0, 4.0, -6.0)]);
        assert_eq!(c, DVec3::new(1.0, 2.0, -3.0));
        assert!(centroid(&[]).is_nan());
        let dirs = fibonacci_directions(500);
        assert!(dirs.iter().all(|d| (d.length() - 1.0).abs() < 1e-12));
        let mean = dirs.iter().sum::<DVec3>() / 500.0;
        println!("mean of 500 Fibonacci directions: {mean:?}");
        assert!(mean.length() < 1e-2);
    }

    #[test]
    fn extent_of_sphere_and_cube() {
        let ball = extent(&lattice_ball(12.0), 300);
        println!("lattice sphere R = 12: {ball:?}");
        assert!(ball.ratio < 1.0 + 2.0 / 12.0 && (ball.mean - 12.0).abs() < 1.0);
        let cube = extent(&lattice_box(20, 20, 20, 1.0, Vec3::ZERO), 300);
        println!("20³ lattice cube: {cube:?}");
        assert!(cube.ratio > 1.6 && cube.ratio < 1.8);
        assert!(extent(&[], 10).ratio.is_nan());
    }

    #[test]
    fn nearest_distances_and_clustering() {
        let lattice = lattice_box(10, 10, 10, 1.0, Vec3::ZERO);
        let d = nearest_neighbour_distances(&lattice);
        assert!(d.iter().all(|&d| d == 1.0));

        let mut pts = lattice.clone();
        for i in 0..5 {
            pts.push(lattice[i * 101] + Vec3::new(0.2, 0.0, 0.0));
        }
        let f = clustered_fraction(&pts, 0.6);
        println!("clustered fraction with 5 close pairs in 1005 points: {f}");
        assert_eq!(f, 10.0 / 1005.0);
        assert_eq!(clustered_fraction(&lattice, 0.6), 0.0);

        assert_eq!(nearest_neighbour_distances(&[Vec3::ONE]), vec![f64::INFINITY]);
        assert_eq!(nearest_neighbour_distances(&[Vec3::ONE; 3]), vec![0.0; 3]);
        let far = [Vec3::ZERO, Vec3::new(1e4, 0.0, 0.0), Vec3::new(1e4, 3.0, 4.0)];
        assert_eq!(nearest_neighbour_distances(&far), vec![1e4, 5.0, 5.0]);
    }

    #[test]
    fn components_outside_and_isolated() {
        let mut pts = lattice_box(5, 5, 5, 1.0, Vec3::ZERO);
        pts.extend(lattice_box(4, 4, 4, 1.0, Vec3::splat(100.0)));
        assert_eq!(component_sizes(&pts, 1.5), vec![125, 64]);
        assert_eq!(component_sizes(&pts, 0.9), vec![1; 189]);
        assert_eq!(component_sizes(&pts, 1e6), vec![189]);
        assert_eq!(component_sizes(&pts, 1.0), vec![1; 189], "links are strict: spacing 1 < 1 fails");

        // A chain links only through its neighbours, across many cells.
        let chain: Vec<Vec3> = (0..40).map(|i| Vec3::new(0.9 * i as f32, 0.0, 0.0)).collect();
        assert_eq!(component_sizes(&chain, 1.0), vec![40]);
        assert_eq!(component_sizes(&chain, 0.5), vec![1; 40]);

        let mut drop = lattice_box(8, 8, 8, 1.0, Vec3::ZERO);
        for i in 0..7 {
            drop.push(Vec3::new(20.0 + 5.0 * i as f32, 3.0, 3.0));
        }
        drop.push(Vec3::new(20.5, 3.0, 3.0)); // a filament pair: outside, but not isolated
        let outside = outside_main_body(&drop, 2.0);
        let isolated = isolated_count(&drop, 2.0);
        println!("8³ drop + 7 ejected particles + 1 partner: outside = {outside}, isolated = {isolated}");
        assert_eq!(outside, 8);
        assert_eq!(isolated, 6);
        assert_eq!(isolated_count(&lattice_box(5, 5, 5, 2.0, Vec3::ZERO), 1.5), 125);
        assert_eq!(outside_main_body(&[], 2.0), 0);
    }

    #[test]
    fn sphere_fit_full_and_cap() {
        let (c, r) = (DVec3::new(1.0, 2.0, 3.0), 5.0);
        let mut s = 11;
        let dirs = fibonacci_directions(2000);
        let on_sphere = |d: &DVec3, s: &mut u64| (c + *d * (r + 0.02 * noise(s))).as_vec3();
        let full: Vec<Vec3> = dirs.iter().map(|d| on_sphere(d, &mut s)).collect();
        let fit = fit_sphere(&full).unwrap();
        println!("full sphere: {fit:?}");
        assert!(fit.centre.distance(c) < 0.01 && (fit.radius - r).abs() < 0.01 && fit.rms < 0.01);

        let cap: Vec<Vec3> = dirs.iter().filter(|d| d.y > 0.2).map(|d| on_sphere(d, &mut s)).collect();
        let fit = fit_sphere(&cap).unwrap();
        println!("top 40% cap ({} points): {fit:?}", cap.len());
        assert!(fit.centre.distance(c) < 0.05 && (fit.radius - r).abs() < 0.05);

        assert!(fit_sphere(&full[..3]).is_none());
        let plane: Vec<Vec3> = dirs.iter().map(|d| Vec3::new(d.x as f32, 1.0, d.z as f32)).collect();
        assert!(fit_sphere(&plane).is_none());
        assert!(fit_sphere(&[Vec3::ONE; 10]).is_none());
    }

    /// Lattice (spacing 1, layers at wall_y + ½ + k, columns at integers + `shift`) inside a sphere
    /// of radius 15 whose contact angle with the wall y = wall_y is `theta`.
    fn sessile_cap(theta_deg: f64, wall_y: f64, shift: f64) -> Vec<Vec3> {
        let r = 15.0;
        let c = DVec3::new(0.0, wall_y - r * theta_deg.to_radians().cos(), 0.0);
        let mut out = Vec::new();
        for i in -16..=16 {
            for j in 0..32 {
                for k in -16..=16 {
                    let p = DVec3::new(i as f64 + shift, wall_y + 0.5 + j as f64, k as f64 + shift);
                    if p.distance_squared(c) <= r * r {
                        out.push(p.as_vec3());
                    }
                }
            }
        }
        out
    }

    #[test]
    fn contact_angle_of_lattice_caps() {
        for shift in [0.0, 0.5] {
            for theta in [60.0, 90.0, 120.0] {
                let drop = sessile_cap(theta, 2.0, shift);
                let m = contact_angle(&drop, 2.0, 1.0, 2.0);
                let fit = m.sphere.unwrap();
                println!(
                    "θ = {theta}° (columns +{shift}, {} particles): cap {:.2}°, sphere {:.2}°; \
                     a = {:.2}, h = {:.2}, \
                     fit centre y = {:.2} (ideal {:.2}), fit radius = {:.2}",
                    drop.len(),
                    m.cap_deg,
                    m.sphere_deg,
                    m.base_radius,
                    m.height,
                    fit.centre.y,
                    2.0 - 15.0 * theta.to_radians().cos(),
                    fit.radius,
                );
                assert!((m.cap_deg - theta).abs() < 5.0 && (m.sphere_deg - theta).abs() < 5.0);
            }
        }
        let none = contact_angle(&[], 0.0, 1.0, 2.0);
        assert!(none.cap_deg.is_nan() && none.sphere_deg.is_nan() && none.sphere.is_none());
    }

    #[test]
    fn deformation_of_sphere_and_spheroids() {
        let ball = lattice_ball(12.0);
        let d = deformation(&ball);
        println!("lattice sphere R = 12: D = {d:.5}, D_x = {:.5}", axis_deformation(&ball, 0));
        assert!(d < 0.02);

        let prolate = lattice_spheroid(Vec3::new(14.0, 10.0, 10.0));
        let oblate = lattice_spheroid(Vec3::new(8.0, 12.0, 12.0));
        let (dp, dpx) = (deformation(&prolate), axis_deformation(&prolate, 0));
        let (doo, dox) = (deformation(&oblate), axis_deformation(&oblate, 0));
        println!("prolate 14:10:10: D = {dp:.4} (ideal {:.4}), D_x = {dpx:.4}", (196.0 - 100.0) / 296.0);
        println!("oblate 8:12:12: D = {doo:.4} (ideal {:.4}), D_x = {dox:.4}", (144.0 - 64.0) / 208.0);
        assert!(dp > 0.2 && doo > 0.2);
        assert!(dpx > 0.1 && dox < -0.1);
        assert!(axis_deformation(&prolate, 1) < 0.0);

        // Rotated off the axes, the eigenvalues still find the prolate shape.
        let q = glam::Quat::from_euler(glam::EulerRot::XYZ, 0.3, 0.7, -1.1);
        let turned: Vec<Vec3> = prolate.iter().map(|p| q * *p).collect();
        assert!((deformation(&turned) - dp).abs() < 1e-4);
    }

    #[test]
    fn damped_oscillation_fit() {
        let mut s = 3;
        let t: Vec<f64> = (0..=500).map(|i| i as f64 * 0.05).collect();
        let y: Vec<f64> =
            t.iter().map(|t| 0.3 + 0.1 * (-0.2 * t).exp() * (2.5 * t + 0.4).cos() + 0.002 * noise(&mut s)).collect();
        let fit = fit_damped_oscillation(&t, &y).unwrap();
        println!("0.3 + 0.1 e^(-0.2t) cos(2.5t + 0.4) + noise: {fit:?}");
        assert!((fit.omega / 2.5 - 1.0).abs() < 0.01);
        assert!((fit.decay / 0.2 - 1.0).abs() < 0.01);
        assert!((fit.amplitude - 0.1).abs() < 0.005 && fit.explained > 0.95);

        // Offset clock, shuffled order, undamped.
        let mut pairs: Vec<(f64, f64)> = t.iter().map(|t| (t + 1000.0, 1.0 + 0.5 * (4.0 * t).sin())).collect();
        pairs.reverse();
        let (t2, y2): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let fit = fit_damped_oscillation(&t2, &y2).unwrap();
        println!("undamped, t from 1000, reversed: {fit:?}");
        assert!((fit.omega - 4.0).abs() < 1e-4 && fit.decay < 1e-4);

        let pure: Vec<f64> = t.iter().map(|_| noise(&mut s)).collect();
        assert_eq!(fit_damped_oscillation(&t, &pure), None);
        let half: Vec<f64> = (0..=100).map(|i| i as f64 * PI / 2.5 / 100.0).collect();
        let yh: Vec<f64> = half.iter().map(|t| 0.3 + 0.1 * (2.5 * t).cos()).collect();
        assert_eq!(fit_damped_oscillation(&half, &yh), None);
        assert_eq!(fit_damped_oscillation(&t[..5], &y[..5]), None);
    }

    #[test]
    fn large_sets_stay_fast() {
        let mut s = 5;
        let mut pts = lattice_box(40, 40, 40, 1.0, Vec3::ZERO);
        for p in &mut pts {
            *p += 0.1 * Vec3::new(rng::unit(&mut s), rng::unit(&mut s), rng::unit(&mut s));
        }
        pts.push(Vec3::splat(500.0));
        let start = std::time::Instant::now();
        let d = nearest_neighbour_distances(&pts);
        let t_nearest = start.elapsed().as_secs_f64();
        let sizes = component_sizes(&pts, 2.0);
        let t_components = start.elapsed().as_secs_f64() - t_nearest;
        let e = extent(&pts, 300);
        let t_extent = start.elapsed().as_secs_f64() - t_nearest - t_components;
        println!(
            "{} points: nearest {t_nearest:.3} s, components {t_components:.3} s, extent {t_extent:.3} s",
            pts.len()
        );
        for i in (0..pts.len()).step_by(997) {
            assert_eq!(d[i], brute_nearest(&to_dvec(&pts), i), "point {i}");
        }
        assert_eq!(d[64_000], brute_nearest(&to_dvec(&pts), 64_000));
        assert_eq!(sizes, vec![64_000, 1]);
        assert!(e.ratio > 1.0);
    }
}
