//! Liquid surfaces in the preview: triangle meshes (`sph_mesh`) rasterised with a depth buffer
//! and shaded like the particle spheres (ambient plus Lambert from the same light), in the
//! phase's colour; a bubble's film is drawn translucent, so the bubbles behind it and the
//! shared walls of a cluster show through.
//!
//! Determinism: the image is cut into bands of rows, each band visits the triangles in mesh
//! order and writes only its own pixels, and ties in depth go to the earlier triangle, so the
//! image does not depend on the thread count. Films are composited order-independently: k film
//! layers in front of the opaque surface let (1 − α)^k of it through, and add the mean film
//! colour for the rest.

use super::camera::Camera;
use rayon::prelude::*;
use sph_core::glam::Vec3;
use sph_mesh::TriangleMesh;

/// Rows per band of the parallel rasteriser.
const BAND: u32 = 16;

/// Opacity of one film layer.
pub const FILM_ALPHA: f32 = 0.3;

/// Ambient share and light direction of the particle shading, so both views light alike.
const AMBIENT: f32 = 0.25;
const LIGHT: Vec3 = Vec3::new(-0.408_248_3, 0.544_331_1, -0.732_828_1);

/// One surface to draw.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceLayer<'a> {
    /// The mesh, in world space.
    pub mesh: &'a TriangleMesh,
    /// Linear RGB.
    pub colour: [f32; 3],
    /// Drawn translucent (a bubble's film).
    pub film: bool,
}

/// A surface hit: camera depth and shaded linear RGB.
type Fragment = (f32, [f32; 3]);

/// The rasterised surfaces, per pixel row-major.
pub struct SurfaceRaster {
    /// Nearest opaque hit: depth and shaded colour.
    pub opaque: Vec<Option<Fragment>>,
    /// Film fragments per pixel: depth of each (front to back not needed), and shaded colour.
    films: Vec<Vec<Fragment>>,
}

impl SurfaceRaster {
    /// The colour of pixel `p` over `behind` (what is there without the surfaces: a wall hit
    /// at its depth, or the background at infinity).
    pub fn composite(&self, p: usize, behind: Option<Fragment>, background: [f32; 3]) -> Option<[f32; 3]> {
        let base = match (self.opaque[p], behind) {
            (Some(a), Some(b)) => Some(if a.0 < b.0 { a } else { b }),
            (a, b) => a.or(b),
        };
        let depth = base.map_or(f32::INFINITY, |b| b.0);
        let (mut k, mut sum) = (0i32, [0.0f32; 3]);
        for &(d, c) in &self.films[p] {
            if d < depth {
                k += 1;
                (0..3).for_each(|i| sum[i] += c[i]);
            }
        }
        if k == 0 {
            return base.map(|b| b.1);
        }
        let through = (1.0 - FILM_ALPHA).powi(k);
        let under = base.map_or(background, |b| b.1);
        Some(std::array::from_fn(|i| under[i] * through + sum[i] / k as f32 * (1.0 - through)))
    }
}

/// A vertex in screen space: pixel coordinates, camera depth, camera-space normal.
#[derive(Clone, Copy)]
struct ScreenVertex {
    x: f32,
    y: f32,
    z: f32,
    normal: Vec3,
}

/// Rasterises `layers` into `camera`'s image.
pub fn rasterise_surfaces(camera: &Camera, layers: &[SurfaceLayer<'_>]) -> SurfaceRaster {
    let (w, h) = (camera.width(), camera.height());
    let (w2, h2, f) = (0.5 * w as f32, 0.5 * h as f32, camera.focal());
    let rotate = |n: [f32; 3]| {
        let origin = camera.to_camera(Vec3::ZERO);
        camera.to_camera(Vec3::from(n)) - origin
    };
    // Every triangle in front of the eye, projected, with its layer.
    let mut triangles: Vec<([ScreenVertex; 3], usize)> = Vec::new();
    for (l, layer) in layers.iter().enumerate() {
        let m = layer.mesh;
        let screen: Vec<ScreenVertex> = m
            .vertices
            .par_iter()
            .zip(&m.normals)
            .map(|(v, n)| {
                let c = camera.to_camera(Vec3::from(*v));
                ScreenVertex { x: w2 + f * c.x / c.z - 0.5, y: h2 - f * c.y / c.z - 0.5, z: c.z, normal: rotate(*n) }
            })
            .collect();
        triangles.extend(m.triangles.iter().filter_map(|t| {
            let v = t.map(|i| screen[i as usize]);
            v.iter().all(|s| s.z > 1e-4 && s.x.is_finite() && s.y.is_finite()).then_some((v, l))
        }));
    }
    let bands = h.div_ceil(BAND);
    let results: Vec<SurfaceRaster> = (0..bands)
        .into_par_iter()
        .map(|b| {
            let (y0, y1) = (b * BAND, ((b + 1) * BAND).min(h));
            let n = (w * (y1 - y0)) as usize;
            let mut opaque: Vec<Option<Fragment>> = vec![None; n];
            let mut films: Vec<Vec<Fragment>> = vec![Vec::new(); n];
            for (v, l) in &triangles {
                let layer = &layers[*l];
                fill_triangle(v, (w, y0, y1), |p, z, normal| {
                    // Two-sided: a normal facing away is the inside seen through a cut.
                    let toward = if normal.z > 0.0 { -normal } else { normal };
                    let light = AMBIENT + (1.0 - AMBIENT) * toward.normalize_or_zero().dot(LIGHT).max(0.0);
                    let colour = layer.colour.map(|c| c * light);
                    if layer.film {
                        films[p].push((z, colour));
                    } else if opaque[p].is_none_or(|(d, _)| z < d) {
                        opaque[p] = Some((z, colour));
                    }
                });
            }
            SurfaceRaster { opaque, films }
        })
        .collect();
    let mut raster = SurfaceRaster { opaque: Vec::with_capacity((w * h) as usize), films: Vec::new() };
    for band in results {
        raster.opaque.extend(band.opaque);
        raster.films.extend(band.films);
    }
    raster
}

/// Calls `shade(pixel, depth, normal)` for every pixel centre of rows [y0, y1) inside the
/// triangle; the pixel index is relative to row y0. Depth and normal are interpolated
/// perspective-correctly (linear in 1/z on the screen).
fn fill_triangle(v: &[ScreenVertex; 3], (w, y0, y1): (u32, u32, u32), mut shade: impl FnMut(usize, f32, Vec3)) {
    let area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
    if area.abs() < 1e-12 {
        return;
    }
    let lo_y = v.iter().map(|s| s.y).fold(f32::INFINITY, f32::min).ceil().max(y0 as f32) as u32;
    let hi_y = v.iter().map(|s| s.y).fold(f32::NEG_INFINITY, f32::max).floor().min(y1 as f32 - 1.0);
    let lo_x = v.iter().map(|s| s.x).fold(f32::INFINITY, f32::min).ceil().max(0.0) as u32;
    let hi_x = v.iter().map(|s| s.x).fold(f32::NEG_INFINITY, f32::max).floor().min(w as f32 - 1.0);
    if hi_y < lo_y as f32 || hi_x < lo_x as f32 {
        return;
    }
    let (hi_x, hi_y) = (hi_x as u32, hi_y as u32);
    let inv_z = v.map(|s| 1.0 / s.z);
    for j in lo_y..=hi_y {
        for i in lo_x..=hi_x {
            let (px, py) = (i as f32, j as f32);
            let edge = |a: &ScreenVertex, b: &ScreenVertex| (b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y);
            let b0 = edge(&v[1], &v[2]) / area;
            let b1 = edge(&v[2], &v[0]) / area;
            let b2 = 1.0 - b0 - b1;
            if b0 < 0.0 || b1 < 0.0 || b2 < 0.0 {
                continue;
            }
            let (w0, w1, w2) = (b0 * inv_z[0], b1 * inv_z[1], b2 * inv_z[2]);
            let inv = w0 + w1 + w2;
            let z = 1.0 / inv;
            let normal = (v[0].normal * w0 + v[1].normal * w1 + v[2].normal * w2) * z;
            shade(((j - y0) * w + i) as usize, z, normal);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side 2 at z = `z` facing +z, as two triangles.
    fn square(z: f32) -> TriangleMesh {
        TriangleMesh {
            vertices: vec![[-1.0, -1.0, z], [1.0, -1.0, z], [1.0, 1.0, z], [-1.0, 1.0, z]],
            normals: vec![[0.0, 0.0, 1.0]; 4],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn the_nearer_surface_wins_and_a_film_lets_it_through() {
        let cam = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, 40.0, 64, 64).unwrap();
        let (near, far) = (square(0.5), square(-0.5));
        let red = [1.0, 0.0, 0.0];
        let blue = [0.0, 0.0, 1.0];
        let layers = [
            SurfaceLayer { mesh: &far, colour: red, film: false },
            SurfaceLayer { mesh: &near, colour: blue, film: false },
        ];
        let centre = 32 * 64 + 32;
        let r = rasterise_surfaces(&cam, &layers);
        let (depth, colour) = r.opaque[centre].unwrap();
        assert!((depth - 4.5).abs() < 1e-3 && colour[2] > 0.0 && colour[0] == 0.0, "{depth} {colour:?}");
        // The near square as a film: the red one shows through, tinted.
        let layers = [layers[0], SurfaceLayer { film: true, ..layers[1] }];
        let seen = rasterise_surfaces(&cam, &layers).composite(centre, None, [0.0; 3]).unwrap();
        assert!(seen[0] > 0.0 && seen[2] > 0.0, "{seen:?}");
        // Every pixel of the image's middle is covered; the corners are not (the square spans
        // 2 m at 5.5 m through a 40° view).
        assert!(r.opaque[0].is_none());
    }
}
