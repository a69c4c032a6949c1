//! The contact sheet: up to [`MAX_SHEET_FRAMES`] frames of a run, evenly picked, downscaled
//! in linear light and laid out in a near-square grid, each labelled with its time in the
//! built-in bitmap font ([`super::font`]).

use super::colour::{linear_to_srgb, srgb8_to_linear_table};
use super::font;
use image::{Rgba, RgbaImage};

/// The most frames a sheet shows.
pub const MAX_SHEET_FRAMES: usize = 16;

/// Thumbnails are downscaled by a whole factor to at most this width.
pub const THUMB_MAX_WIDTH: u32 = 320;

/// Pixels between thumbnails and round the edge.
const GAP: u32 = 4;

/// The sheet's background (gaps), 8-bit sRGB.
const SHEET_BACKGROUND: [u8; 3] = [12, 12, 14];

/// Which of `n` frames (by position) a sheet of at most `max` shows: the first, the last and
/// evenly spaced ones between, each once.
pub fn pick_frames(n: usize, max: usize) -> Vec<usize> {
    match (n, max) {
        (0, _) | (_, 0) => Vec::new(),
        (1, _) | (_, 1) => vec![0],
        _ if n <= max => (0..n).collect(),
        // Rounded k·(n−1)/(max−1): strictly increasing because n > max.
        _ => (0..max).map(|k| (k * (n - 1) * 2 + (max - 1)) / (2 * (max - 1))).collect(),
    }
}

/// The whole downscale factor that brings `width` to at most [`THUMB_MAX_WIDTH`].
pub fn downscale_factor(width: u32) -> u32 {
    width.div_ceil(THUMB_MAX_WIDTH).max(1)
}

/// `img` shrunk by `factor` with a box filter, averaging in linear light (averaging sRGB
/// codes would darken edges between bright particles and the background).
pub fn thumbnail(img: &RgbaImage, factor: u32) -> RgbaImage {
    let factor = factor.max(1);
    let lut = srgb8_to_linear_table();
    let (w, h) = ((img.width() / factor).max(1), (img.height() / factor).max(1));
    RgbaImage::from_fn(w, h, |x, y| {
        let mut sum = [0.0f32; 3];
        let mut n = 0u32;
        for v in y * factor..((y + 1) * factor).min(img.height()) {
            for u in x * factor..((x + 1) * factor).min(img.width()) {
                let p = img.get_pixel(u, v).0;
                for c in 0..3 {
                    sum[c] += lut[p[c] as usize];
                }
                n += 1;
            }
        }
        let px = sum.map(|s| (linear_to_srgb(s / n.max(1) as f32) * 255.0 + 0.5) as u8);
        Rgba([px[0], px[1], px[2], 255])
    })
}

/// A label for a frame at `time` s, e.g. `t=0.240s`.
pub fn time_label(time: f64) -> String {
    format!("t={time:.3}s")
}

/// Lays `thumbs` (all the same size) out in a grid of ⌈√n⌉ columns, row by row, each with
/// its label in the top-left corner on a darkened box. `None` when there are no thumbnails.
pub fn contact_sheet(thumbs: &[(RgbaImage, String)]) -> Option<RgbaImage> {
    let (tw, th) = thumbs.first().map(|(t, _)| t.dimensions())?;
    let n = thumbs.len() as u32;
    let cols = (1..=n).find(|c| c * c >= n).unwrap_or(1);
    let rows = n.div_ceil(cols);
    let bg = Rgba([SHEET_BACKGROUND[0], SHEET_BACKGROUND[1], SHEET_BACKGROUND[2], 255]);
    let mut sheet = RgbaImage::from_pixel(cols * tw + (cols + 1) * GAP, rows * th + (rows + 1) * GAP, bg);
    // Twice the font size once the thumbnails are wide enough to carry it.
    let scale = if tw >= 200 { 2 } else { 1 };
    for (k, (thumb, label)) in thumbs.iter().enumerate() {
        let (c, r) = (k as u32 % cols, k as u32 / cols);
        let (x0, y0) = (GAP + c * (tw + GAP), GAP + r * (th + GAP));
        for (x, y, p) in thumb.enumerate_pixels() {
            if x < tw && y < th {
                sheet.put_pixel(x0 + x, y0 + y, *p);
            }
        }
        let (lw, lh) = (font::text_width(label, scale) + 2 * scale, font::GLYPH_H * scale + 2 * scale);
        // A label wider than its thumbnail would spill onto the next one: leave it out.
        if lw > tw || lh > th {
            continue;
        }
        for y in y0..y0 + lh {
            for x in x0..x0 + lw {
                let p = sheet.get_pixel_mut(x, y);
                for c in 0..3 {
                    p.0[c] /= 3;
                }
            }
        }
        font::draw_text(&mut sheet, x0 + scale, y0 + scale, label, scale, [235, 235, 235]);
    }
    Some(sheet)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_are_even_and_include_both_ends() {
        assert_eq!(pick_frames(0, 16), Vec::<usize>::new());
        assert_eq!(pick_frames(1, 16), vec![0]);
        assert_eq!(pick_frames(5, 16), vec![0, 1, 2, 3, 4]);
        assert_eq!(pick_frames(101, 5), vec![0, 25, 50, 75, 100]);
        let p = pick_frames(101, 16);
        assert_eq!((p.len(), p[0], p[15]), (16, 0, 100));
        assert!(p.windows(2).all(|w| w[1] > w[0] && w[1] - w[0] <= 7), "{p:?}");
        assert_eq!(pick_frames(17, 16).len(), 16);
    }

    #[test]
    fn thumbnails_average_in_linear_light() {
        let mut img = RgbaImage::from_pixel(4, 2, Rgba([0, 0, 0, 255]));
        img.put_pixel(0, 0, Rgba([255, 255, 255, 255]));
        img.put_pixel(1, 1, Rgba([255, 255, 255, 255]));
        let t = thumbnail(&img, 2);
        assert_eq!(t.dimensions(), (2, 1));
        // Half white, half black is linear 0.5, sRGB 188 — not the 128 of averaged codes.
        assert_eq!(t.get_pixel(0, 0).0, [188, 188, 188, 255]);
        assert_eq!(t.get_pixel(1, 0).0, [0, 0, 0, 255]);
        assert_eq!(downscale_factor(640), 2);
        assert_eq!(downscale_factor(320), 1);
        assert_eq!(downscale_factor(1920), 6);
    }

    #[test]
    fn sheet_grid_size() {
        let thumb = RgbaImage::from_pixel(20, 10, Rgba([200, 0, 0, 255]));
        let thumbs: Vec<(RgbaImage, String)> = (0..5).map(|k| (thumb.clone(), time_label(k as f64 * 0.02))).collect();
        let sheet = contact_sheet(&thumbs).unwrap();
        // 5 thumbnails: 3 columns, 2 rows.
        assert_eq!(sheet.dimensions(), (3 * 20 + 4 * GAP, 2 * 10 + 3 * GAP));
        assert_eq!(sheet.get_pixel(GAP, GAP).0, [200, 0, 0, 255], "no label on a 20 px thumbnail");
        let wide = RgbaImage::from_pixel(240, 60, Rgba([200, 0, 0, 255]));
        let sheet = contact_sheet(&[(wide, time_label(0.5))]).unwrap();
        assert_eq!(sheet.get_pixel(GAP, GAP).0, [66, 0, 0, 255], "the label box darkens the corner");
        assert_eq!(sheet.get_pixel(GAP + 239, GAP + 59).0, [200, 0, 0, 255]);
        assert_eq!(sheet.get_pixel(0, 0).0[..3], SHEET_BACKGROUND);
        assert!(contact_sheet(&[]).is_none());
        assert_eq!(time_label(0.24), "t=0.240s");
    }
}
