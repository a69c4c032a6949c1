//! Colours: the sRGB transfer curve, the viridis colour map, the fallback phase palette, and
//! the per-particle colour of a frame for each [`ColourBy`] choice.
//!
//! Everything the renderer shades is linear RGB (scene `color`s already are); only the PNG
//! bytes are sRGB.

use sph_core::io::{KIND_BOUNDARY, Snapshot};
use sph_core::scene::ColourBy;

/// The background, 8-bit sRGB: a dark blue-grey that every colour map end stands out from.
pub const BACKGROUND_SRGB: [u8; 3] = [28, 30, 36];

/// Linear RGB for phases the renderer knows no colour for (no scene, or an index past the
/// scene's phase list): a blue for the first fluid, then distinct hues.
pub const FALLBACK_PALETTE: [[f32; 3]; 6] =
    [[0.2, 0.45, 0.9], [0.9, 0.55, 0.1], [0.15, 0.7, 0.3], [0.8, 0.2, 0.25], [0.6, 0.35, 0.8], [0.9, 0.85, 0.2]];

/// Linear RGB of boundary particles when no scene gives their phase a colour.
pub const FALLBACK_BOUNDARY: [f32; 3] = [0.5, 0.5, 0.5];

/// matplotlib's viridis (sRGB, CC0), sampled at 17 evenly spaced points of its 256-entry
/// table (entry round(k·255/16)); [`viridis`] interpolates linearly between them, within
/// 1/255 of the full table.
const VIRIDIS: [[f32; 3]; 17] = [
    [0.267004, 0.004874, 0.329415],
    [0.282327, 0.094955, 0.417331],
    [0.278826, 0.175490, 0.483397],
    [0.258965, 0.251537, 0.524736],
    [0.229739, 0.322361, 0.545706],
    [0.199430, 0.387607, 0.554642],
    [0.172719, 0.448791, 0.557885],
    [0.149039, 0.508051, 0.557250],
    [0.127568, 0.566949, 0.550556],
    [0.120081, 0.622161, 0.534946],
    [0.153894, 0.680203, 0.504172],
    [0.239374, 0.735588, 0.455688],
    [0.360741, 0.785964, 0.387814],
    [0.506271, 0.828786, 0.300362],
    [0.668054, 0.861999, 0.196293],
    [0.835270, 0.886029, 0.102646],
    [0.993248, 0.906157, 0.143936],
];

/// The sRGB transfer function (IEC 61966-2-1) for one linear channel in [0, 1].
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// The inverse of [`linear_to_srgb`].
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// A linear channel as an 8-bit sRGB value (rounded to nearest).
pub fn to_srgb8(c: f32) -> u8 {
    (linear_to_srgb(c) * 255.0 + 0.5) as u8
}

/// Linear value of every 8-bit sRGB code, for averaging PNG pixels in linear light.
pub fn srgb8_to_linear_table() -> [f32; 256] {
    std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0))
}

/// viridis at `t` ∈ [0, 1] (clamped), as linear RGB.
pub fn viridis(t: f32) -> [f32; 3] {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (VIRIDIS.len() - 1) as f32;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f32;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    std::array::from_fn(|c| srgb_to_linear(a[c] + f * (b[c] - a[c])))
}

/// How a frame's particles are coloured.
#[derive(Clone, Debug, PartialEq)]
pub struct Colouring {
    /// What colours the fluid particles.
    pub by: ColourBy,
    /// A fixed attribute range; `None` = [`ColourBy::Surface`] and [`ColourBy::Film`] use
    /// their natural [0, 1], the others the frame's fluid 1st to 99th percentile.
    pub range: Option<[f32; 2]>,
    /// Linear RGB of each phase, by phase index (the scene's `[[phase]] color`s).
    pub phase_colours: Vec<[f32; 3]>,
}

impl Colouring {
    /// Phase colours from a scene, or the fallback palette (boundary grey) without one.
    pub fn new(by: ColourBy, range: Option<[f32; 2]>, scene: Option<&sph_core::Scene>) -> Self {
        let phase_colours = scene.map(|s| s.phases.iter().map(|p| p.color).collect()).unwrap_or_default();
        Self { by, range, phase_colours }
    }

    /// The linear colour of a particle of `phase` (boundary or not) by phase alone.
    pub fn phase_colour(&self, phase: u32, boundary: bool) -> [f32; 3] {
        match self.phase_colours.get(phase as usize) {
            Some(c) => *c,
            None if boundary => FALLBACK_BOUNDARY,
            None => FALLBACK_PALETTE[phase as usize % FALLBACK_PALETTE.len()],
        }
    }

    /// The attribute `by` of particle `i`; `None` for [`ColourBy::Phase`].
    fn attribute(by: ColourBy, snap: &Snapshot, i: usize) -> Option<f32> {
        Some(match by {
            ColourBy::Phase => return None,
            ColourBy::Density => snap.density[i],
            ColourBy::Pressure => snap.pressure[i],
            ColourBy::Speed => {
                let [x, y, z] = snap.velocity[i];
                (x * x + y * y + z * z).sqrt()
            }
            ColourBy::Surface => f32::from(snap.surface[i]),
            ColourBy::Film => snap.film[i],
        })
    }

    /// The range an attribute colouring maps onto viridis for this frame: the fixed range,
    /// else [0, 1] for surface and film, else the 1st to 99th percentile over the frame's
    /// fluid particles. Percentiles, because one pressure spike in a frame would otherwise
    /// squeeze every other particle into the bottom of the map; boundary values (a solid's
    /// rest density, zero pressure) are left out for the same reason. `None` for phase
    /// colouring.
    pub fn frame_range(&self, snap: &Snapshot) -> Option<[f32; 2]> {
        if self.by == ColourBy::Phase {
            return None;
        }
        if let Some(r) = self.range {
            return Some(r);
        }
        if matches!(self.by, ColourBy::Surface | ColourBy::Film) {
            return Some([0.0, 1.0]);
        }
        let mut values: Vec<f32> = (0..snap.len())
            .filter(|&i| snap.kind[i] != KIND_BOUNDARY)
            .filter_map(|i| Self::attribute(self.by, snap, i))
            .filter(|v| v.is_finite())
            .collect();
        if values.is_empty() {
            return Some([0.0, 1.0]);
        }
        values.sort_unstable_by(f32::total_cmp);
        let last = values.len() - 1;
        let lo = values[(0.01 * last as f64).floor() as usize];
        let hi = values[(0.99 * last as f64).ceil() as usize];
        // Percentiles that coincide (a mostly constant field) fall back to the full range.
        Some(if hi > lo { [lo, hi] } else { [values[0], values[last]] })
    }

    /// The linear colour of every particle of `snap`. Boundary particles keep their phase
    /// colour under an attribute colouring: their density and pressure are not the fluid's.
    pub fn colours(&self, snap: &Snapshot) -> Vec<[f32; 3]> {
        let range = self.frame_range(snap);
        (0..snap.len())
            .map(|i| {
                let boundary = snap.kind[i] == KIND_BOUNDARY;
                match (range, boundary) {
                    (Some([lo, hi]), false) => {
                        let v = Self::attribute(self.by, snap, i).unwrap_or(0.0);
                        // A constant field (lo = hi) sits mid-map rather than dividing by zero.
                        let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
                        viridis(t)
                    }
                    _ => self.phase_colour(snap.phase[i], boundary),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_hits_the_reference_points() {
        for i in 0..=255u8 {
            let lin = srgb_to_linear(i as f32 / 255.0);
            assert_eq!(to_srgb8(lin), i, "code {i}");
        }
        assert_eq!(to_srgb8(0.5), 188, "linear 0.5 is sRGB 188");
    }

    #[test]
    fn viridis_ends_and_middle() {
        let s = |t: f32| viridis(t).map(|c| (linear_to_srgb(c) * 255.0).round() as i32);
        assert_eq!(s(0.0), [68, 1, 84]);
        assert_eq!(s(1.0), [253, 231, 37]);
        assert_eq!(s(0.5), [33, 145, 140], "viridis(0.5) is #21918C");
        assert_eq!(s(-3.0), s(0.0));
        assert_eq!(s(f32::NAN), s(0.0));
    }

    #[test]
    fn attribute_ranges_skip_boundary_particles() {
        let snap = Snapshot {
            time: 0.0,
            position: vec![[0.0; 3]; 3],
            velocity: vec![[3.0, 4.0, 0.0], [0.0, 0.0, 1.0], [0.0; 3]],
            density: vec![990.0, 1010.0, 2500.0],
            pressure: vec![0.0, 50.0, 0.0],
            id: vec![0, 1, 2],
            phase: vec![0, 0, 1],
            kind: vec![0, 0, KIND_BOUNDARY],
            surface: vec![1, 0, 0],
            film: vec![0.0, 0.5, 0.0],
        };
        let by = |b: ColourBy| Colouring::new(b, None, None);
        assert_eq!(by(ColourBy::Density).frame_range(&snap), Some([990.0, 1010.0]));
        assert_eq!(by(ColourBy::Speed).frame_range(&snap), Some([1.0, 5.0]));
        assert_eq!(by(ColourBy::Film).frame_range(&snap), Some([0.0, 1.0]));
        assert_eq!(by(ColourBy::Phase).frame_range(&snap), None);
        let fixed = Colouring::new(ColourBy::Pressure, Some([0.0, 100.0]), None);
        assert_eq!(fixed.frame_range(&snap), Some([0.0, 100.0]));
        let c = by(ColourBy::Density).colours(&snap);
        assert_eq!(c[0], viridis(0.0));
        assert_eq!(c[1], viridis(1.0));
        assert_eq!(c[2], FALLBACK_BOUNDARY, "boundary keeps its phase colour");
        assert_eq!(by(ColourBy::Phase).colours(&snap)[1], FALLBACK_PALETTE[0]);
    }

    #[test]
    fn auto_range_ignores_a_spike() {
        let n = 1000;
        let mut snap = Snapshot {
            position: vec![[0.0; 3]; n],
            velocity: vec![[0.0; 3]; n],
            density: vec![1000.0; n],
            pressure: (0..n).map(|i| i as f32).collect(),
            id: (0..n as u32).collect(),
            phase: vec![0; n],
            kind: vec![0; n],
            surface: vec![0; n],
            film: vec![0.0; n],
            ..Default::default()
        };
        snap.pressure[500] = 1e9;
        let range = Colouring::new(ColourBy::Pressure, None, None).frame_range(&snap).unwrap();
        assert_eq!(range, [9.0, 991.0], "1st and 99th percentile of 0..999 with 500 moved to a spike");
        // A constant field keeps its single value; colours sit mid-map.
        let c = Colouring::new(ColourBy::Density, None, None);
        assert_eq!(c.frame_range(&snap), Some([1000.0, 1000.0]));
        assert_eq!(c.colours(&snap)[0], viridis(0.5));
    }
}
