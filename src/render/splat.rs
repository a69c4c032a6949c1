//! The rasteriser: particles as ray-traced spheres, binned into screen tiles and shaded in
//! parallel, one tile per task.
//!
//! Determinism: every tile visits its particles in their snapshot order and only writes its
//! own pixels, so the image does not depend on how rayon schedules the tiles or on the
//! thread count. Ties in depth go to the earlier particle (strict comparisons).
//!
//! Fluid particles keep the nearest hit per pixel. Boundary particles keep the *farthest*
//! hit, a cutaway: the near walls of a closed container, which would hide everything inside,
//! drop out, and the far walls and floor stay as the backdrop. A fluid pixel wins when its
//! hit is nearer than the boundary's, so a solid still hides the fluid behind it.

use super::camera::Camera;
use rayon::prelude::*;
use sph_core::glam::Vec3;

/// Side of a screen tile in pixels: small enough to spread a 640×480 image over many tasks,
/// large enough that a particle usually lands in one tile.
const TILE: u32 = 32;

/// Ambient share of the shading; the rest is Lambert from [`LIGHT`].
const AMBIENT: f32 = 0.25;

/// Unit vector towards the light in camera space (x right, y up, z forward): above, to the
/// left and behind the viewer, so that spheres read as lit from the top left.
const LIGHT: Vec3 = Vec3::new(-0.408_248_3, 0.544_331_1, -0.732_828_1);

/// One particle ready to draw.
#[derive(Clone, Copy, Debug)]
pub struct Splat {
    /// Centre in camera space.
    pub centre: Vec3,
    /// Linear RGB.
    pub colour: [f32; 3],
    /// Drawn as part of the cutaway backdrop (see the module notes).
    pub boundary: bool,
    /// Pixel rectangle `[i0, i1, j0, j1]` from [`Camera::sphere_pixels`].
    pub rect: [u32; 4],
}

/// A shaded image before sRGB encoding.
pub struct Raster {
    /// Linear RGB per pixel, row-major; `None` where no particle was hit.
    pub pixels: Vec<Option<[f32; 3]>>,
    /// Camera depth of each pixel's hit (∞ where none), for compositing surfaces.
    pub depth: Vec<f32>,
}

impl Raster {
    /// Pixels some particle covers.
    pub fn covered(&self) -> usize {
        self.pixels.iter().filter(|p| p.is_some()).count()
    }
}

/// A shaded pixel: linear RGB and camera depth.
type Shaded = ([f32; 3], f32);

/// The winning hit of one pixel: splat index and depth.
#[derive(Clone, Copy)]
struct Hit {
    splat: u32,
    depth: f32,
}

/// Ray-traces `splats` (spheres of `radius` m) into `camera`'s image.
pub fn rasterise(camera: &Camera, splats: &[Splat], radius: f32) -> Raster {
    let (w, h) = (camera.width(), camera.height());
    let (tx, ty) = (w.div_ceil(TILE), h.div_ceil(TILE));
    // Binning in splat order is what makes each tile's visiting order fixed.
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); (tx * ty) as usize];
    for (k, s) in splats.iter().enumerate() {
        let [i0, i1, j0, j1] = s.rect;
        for b in j0 / TILE..=j1 / TILE {
            for a in i0 / TILE..=i1 / TILE {
                bins[(b * tx + a) as usize].push(k as u32);
            }
        }
    }
    let tiles: Vec<Vec<Option<Shaded>>> = (0..tx * ty)
        .into_par_iter()
        .map(|t| shade_tile(camera, splats, radius, &bins[t as usize], (t % tx) * TILE, (t / tx) * TILE))
        .collect();
    let mut pixels = vec![None; (w * h) as usize];
    let mut depth = vec![f32::INFINITY; (w * h) as usize];
    for (t, tile) in tiles.iter().enumerate() {
        let (x0, y0) = ((t as u32 % tx) * TILE, (t as u32 / tx) * TILE);
        let tw = TILE.min(w - x0) as usize;
        for (row, line) in tile.chunks(tw).enumerate() {
            let at = (y0 as usize + row) * w as usize + x0 as usize;
            for (k, hit) in line.iter().enumerate() {
                pixels[at + k] = hit.map(|h| h.0);
                depth[at + k] = hit.map_or(f32::INFINITY, |h| h.1);
            }
        }
    }
    Raster { pixels, depth }
}

/// Ray `d` (z = 1) against the sphere at `c`: the near hit's depth, or `None` for a miss.
#[inline]
fn hit_depth(d: Vec3, c: Vec3, r: f32) -> Option<f32> {
    let a = d.length_squared();
    // (d·c)² − |d|²(|c|² − r²) written as |d|²r² − |d×c|²: the difference of two large,
    // nearly equal squares would lose every digit in f32 for a small sphere far away.
    let disc = a * r * r - d.cross(c).length_squared();
    if disc < 0.0 {
        return None;
    }
    Some((d.dot(c) - disc.sqrt()) / a)
}

/// Shades one tile from its particles, returning its pixels (colour and depth) row-major (tile
/// width × height, clipped at the image edge).
fn shade_tile(camera: &Camera, splats: &[Splat], r: f32, bin: &[u32], x0: u32, y0: u32) -> Vec<Option<Shaded>> {
    let x1 = (x0 + TILE).min(camera.width());
    let y1 = (y0 + TILE).min(camera.height());
    let tw = (x1 - x0) as usize;
    let n = tw * (y1 - y0) as usize;
    let mut fluid: Vec<Option<Hit>> = vec![None; n];
    let mut wall: Vec<Option<Hit>> = vec![None; n];
    for &k in bin {
        let s = &splats[k as usize];
        let [i0, i1, j0, j1] = s.rect;
        for j in j0.max(y0)..=j1.min(y1 - 1) {
            for i in i0.max(x0)..=i1.min(x1 - 1) {
                let Some(depth) = hit_depth(camera.pixel_ray(i, j), s.centre, r) else { continue };
                let p = (j - y0) as usize * tw + (i - x0) as usize;
                let (slot, better) = if s.boundary {
                    let slot = &mut wall[p];
                    let better = slot.is_none_or(|h| depth > h.depth);
                    (slot, better)
                } else {
                    let slot = &mut fluid[p];
                    let better = slot.is_none_or(|h| depth < h.depth);
                    (slot, better)
                };
                if better {
                    *slot = Some(Hit { splat: k, depth });
                }
            }
        }
    }
    (0..n)
        .map(|p| {
            let winner = match (fluid[p], wall[p]) {
                (Some(f), Some(b)) => Some(if f.depth < b.depth { f } else { b }),
                (f, b) => f.or(b),
            }?;
            let (i, j) = (x0 + (p % tw) as u32, y0 + (p / tw) as u32);
            let s = &splats[winner.splat as usize];
            // The hit point is depth·d (d has z = 1); its offset from the centre is the normal.
            let normal = ((winner.depth * camera.pixel_ray(i, j) - s.centre) / r).normalize_or_zero();
            let light = AMBIENT + (1.0 - AMBIENT) * normal.dot(LIGHT).max(0.0);
            Some((s.colour.map(|c| c * light), winner.depth))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_is_a_unit_vector() {
        assert!((LIGHT.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn hit_depth_is_stable_far_away() {
        // A 1 cm sphere 100 m away: the naive discriminant cancels to noise in f32.
        let c = Vec3::new(0.0, 0.0, 100.0);
        let d = hit_depth(Vec3::Z, c, 0.01).expect("centre ray hits");
        assert!((d - 99.99).abs() < 1e-3, "{d}");
        assert!(hit_depth(Vec3::new(0.0002, 0.0, 1.0), c, 0.01).is_none(), "2 cm off at 100 m misses");
    }

    #[test]
    fn boundary_is_cut_away_in_front_of_fluid() {
        let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, 40.0, 64, 64).unwrap();
        let r = 0.1;
        let splat = |z: f32, boundary: bool, colour: [f32; 3]| {
            let centre = cam.to_camera(Vec3::new(0.0, 0.0, z));
            Splat { centre, colour, boundary, rect: cam.sphere_pixels(centre, r).unwrap() }
        };
        let centre_pixel = |splats: &[Splat]| {
            let raster = rasterise(&cam, splats, r);
            raster.pixels[32 * 64 + 32].map(|c| c.iter().cloned().fold(0.0, f32::max))
        };
        let red = [1.0, 0.0, 0.0];
        let grey = [0.5, 0.5, 0.5];
        // Near wall (z = 1), fluid (z = 0), far wall (z = −1): the fluid shows.
        let fluid_between = [splat(1.0, true, grey), splat(0.0, false, red), splat(-1.0, true, grey)];
        let seen = rasterise(&cam, &fluid_between, r).pixels[32 * 64 + 32].unwrap();
        assert!(seen[0] > 0.0 && seen[1] == 0.0, "fluid visible through the near wall: {seen:?}");
        // Fluid behind the only wall: the wall hides it.
        let behind = [splat(1.0, true, grey), splat(0.0, false, red)];
        let seen = rasterise(&cam, &behind, r).pixels[32 * 64 + 32].unwrap();
        assert!(seen[1] > 0.0, "a solid hides the fluid behind it: {seen:?}");
        assert!(centre_pixel(&[]).is_none());
    }
}
