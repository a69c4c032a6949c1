//! A dependency-light PNG plot of measured contact angles against the coefficient ratio
//! c̄_σβ/c̄_ββ, with the three relations (the measured calibration, vacuum, paper) as curves. Everything is drawn by
//! hand (Bresenham lines, discs, a 5×7 bitmap font scaled 2×) so the output is byte-for-byte
//! deterministic and needs no system fonts; only `image` is used, to encode the PNG.

use std::path::Path;

use crate::contact::ContactRun;
use image::{Rgb, RgbImage};
use sph_core::calibration::wetting::{WettingRelation, contact_angle};

// Each run of the sweep is one pair of markers: receding hollow, advancing filled; the cap
// angle a circle, the sphere-fit angle a square; NaN angles are skipped.

const WIDTH: u32 = 900;
const HEIGHT: u32 = 640;
/// Plot-area edges in pixels (the axes lie on them).
const LEFT: i64 = 100;
const RIGHT: i64 = 870;
const TOP: i64 = 30;
const BOTTOM: i64 = 560;
const X_MAX: f64 = 1.25;
const Y_MAX: f64 = 180.0;
/// Horizontal offset of cap (−) and sphere (+) markers from their ratio, in pixels.
const DODGE: i64 = 5;

const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const GRID: Rgb<u8> = Rgb([225, 225, 225]);
const BLUE: Rgb<u8> = Rgb([31, 119, 180]);
const ORANGE: Rgb<u8> = Rgb([255, 127, 14]);
const GREEN: Rgb<u8> = Rgb([44, 160, 44]);

/// Font scale: each 5×7 glyph pixel becomes a SCALE×SCALE block.
const SCALE: i64 = 2;
/// Horizontal advance per character, in pixels (5 columns + 1 spacing, scaled).
const ADVANCE: i64 = 6 * SCALE;
/// Glyph height in pixels.
const GLYPH_H: i64 = 7 * SCALE;

/// Draws `points` over the three relations' predictions and saves the PNG to `path`.
pub fn contact_angle_plot(points: &[ContactRun], path: &Path) -> Result<(), String> {
    render(points).save(path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The plot as an image (what [`contact_angle_plot`] saves).
pub fn render(points: &[ContactRun]) -> RgbImage {
    let mut c = Canvas { img: RgbImage::from_pixel(WIDTH, HEIGHT, WHITE) };

    // Grid and ticks on y every 30°.
    for k in 0..=6 {
        let deg = 30.0 * k as f64;
        let y = py(deg);
        if k > 0 && k < 6 {
            c.line(LEFT + 1, y, RIGHT, y, GRID);
        }
        c.line(LEFT - 6, y, LEFT, y, BLACK);
        let label = format!("{}°", 30 * k);
        c.text(LEFT - 10 - text_width(&label), y - GLYPH_H / 2, &label, BLACK);
    }
    // Ticks on x every 0.25.
    for k in 0..=5 {
        let r = 0.25 * k as f64;
        let x = px(r);
        c.line(x, BOTTOM, x, BOTTOM + 6, BLACK);
        let label = if k == 0 { "0".to_string() } else { format!("{r:.2}") };
        c.text(x - text_width(&label) / 2, BOTTOM + 12, &label, BLACK);
    }
    // Axis titles.
    let x_title = "C_SB/C_BB";
    c.text((LEFT + RIGHT) / 2 - text_width(x_title) / 2, BOTTOM + 44, x_title, BLACK);
    let y_title = "THETA (DEG)";
    c.text_up(22, (TOP + BOTTOM) / 2 + text_width(y_title) / 2, y_title, BLACK);

    // Predicted relations, sampled finely; clamped values sit on 0° / 180°.
    for (relation, colour) in
        [(WettingRelation::Paper, ORANGE), (WettingRelation::Vacuum, BLUE), (WettingRelation::Measured, GREEN)]
    {
        let samples = 1000;
        let mut prev: Option<(i64, i64)> = None;
        for i in 0..=samples {
            let r = X_MAX * i as f64 / samples as f64;
            let next = contact_angle(relation, r, 1.0).ok().map(|a| a.degrees).filter(|d| d.is_finite());
            let next = next.map(|d| (px(r), py(d)));
            if let (Some((x0, y0)), Some((x1, y1))) = (prev, next) {
                c.thick_line(x0, y0, x1, y1, 1, colour);
            }
            prev = next;
        }
    }

    // Axes on top of the grid and curves.
    c.line(LEFT, TOP, LEFT, BOTTOM, BLACK);
    c.line(LEFT, BOTTOM, RIGHT, BOTTOM, BLACK);
    c.line(RIGHT, TOP, RIGHT, BOTTOM, BLACK);
    c.line(LEFT, TOP, RIGHT, TOP, BLACK);

    // Measured points.
    for p in points {
        let ratio = p.ratio;
        if !ratio.is_finite() {
            continue;
        }
        // Cap and sphere angles of one run are usually close: dodge them apart a few pixels.
        let x = px(ratio.clamp(0.0, X_MAX));
        for (deg, shape, dodge) in [(p.cap_deg, Marker::Circle, -DODGE), (p.sphere_deg, Marker::Square, DODGE)] {
            if deg.is_finite() {
                c.marker(x + dodge, py(deg.clamp(0.0, Y_MAX)), shape, !p.receding);
            }
        }
    }

    legend(&mut c);
    c.img
}

/// The legend box in the top-right corner of the plot area.
fn legend(c: &mut Canvas) {
    let entries: [(&str, Key); 7] = [
        ("MEASURED (CURVE)", Key::Line(GREEN)),
        ("VACUUM", Key::Line(BLUE)),
        ("PAPER", Key::Line(ORANGE)),
        ("ADVANCING CAP", Key::Mark(Marker::Circle, true)),
        ("RECEDING CAP", Key::Mark(Marker::Circle, false)),
        ("ADVANCING SPHERE", Key::Mark(Marker::Square, true)),
        ("RECEDING SPHERE", Key::Mark(Marker::Square, false)),
    ];
    let row = 24;
    let key_w = 34;
    let pad = 10;
    let text_w = entries.iter().map(|(t, _)| text_width(t)).max().unwrap_or(0);
    let w = pad + key_w + 8 + text_w + pad;
    let h = pad + row * entries.len() as i64 + pad - (row - GLYPH_H);
    let (x0, y0) = (RIGHT - 12 - w, TOP + 12);
    c.fill_rect(x0, y0, x0 + w, y0 + h, WHITE);
    c.rect(x0, y0, x0 + w, y0 + h, BLACK);
    for (i, (text, key)) in entries.iter().enumerate() {
        let ty = y0 + pad + row * i as i64;
        let cy = ty + GLYPH_H / 2;
        let kx = x0 + pad;
        match *key {
            Key::Line(colour) => c.thick_line(kx, cy, kx + key_w, cy, 1, colour),
            Key::Mark(shape, filled) => c.marker(kx + key_w / 2, cy, shape, filled),
        }
        c.text(kx + key_w + 8, ty, text, BLACK);
    }
}

#[derive(Clone, Copy)]
enum Marker {
    Circle,
    Square,
}

#[derive(Clone, Copy)]
enum Key {
    Line(Rgb<u8>),
    Mark(Marker, bool),
}

/// Data x (ratio) → pixel column.
fn px(r: f64) -> i64 {
    LEFT + (r / X_MAX * (RIGHT - LEFT) as f64).round() as i64
}

/// Data y (degrees) → pixel row.
fn py(deg: f64) -> i64 {
    BOTTOM - (deg / Y_MAX * (BOTTOM - TOP) as f64).round() as i64
}

/// Width in pixels of `text` drawn with [`Canvas::text`] (no trailing spacing).
fn text_width(text: &str) -> i64 {
    let n = text.chars().count() as i64;
    if n == 0 { 0 } else { n * ADVANCE - SCALE }
}

struct Canvas {
    img: RgbImage,
}

impl Canvas {
    fn put(&mut self, x: i64, y: i64, colour: Rgb<u8>) {
        if (0..WIDTH as i64).contains(&x) && (0..HEIGHT as i64).contains(&y) {
            self.img.put_pixel(x as u32, y as u32, colour);
        }
    }

    /// Bresenham line, both ends included.
    fn line(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: Rgb<u8>) {
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        loop {
            self.put(x, y, colour);
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// A line of width 2·half+1 px: the Bresenham line repeated at every offset within a disc.
    fn thick_line(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, half: i64, colour: Rgb<u8>) {
        for oy in -half..=half {
            for ox in -half..=half {
                if ox * ox + oy * oy <= half * half + half {
                    self.line(x0 + ox, y0 + oy, x1 + ox, y1 + oy, colour);
                }
            }
        }
    }

    fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: Rgb<u8>) {
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.put(x, y, colour);
            }
        }
    }

    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: Rgb<u8>) {
        self.line(x0, y0, x1, y0, colour);
        self.line(x0, y1, x1, y1, colour);
        self.line(x0, y0, x0, y1, colour);
        self.line(x1, y0, x1, y1, colour);
    }

    /// Pixels whose centre lies within `r_in < d ≤ r_out` of (cx, cy); r_in < 0 fills the disc.
    fn annulus(&mut self, cx: i64, cy: i64, r_in: f64, r_out: f64, colour: Rgb<u8>) {
        let reach = r_out.ceil() as i64;
        for oy in -reach..=reach {
            for ox in -reach..=reach {
                let d = ((ox * ox + oy * oy) as f64).sqrt();
                if d <= r_out && d > r_in {
                    self.put(cx + ox, cy + oy, colour);
                }
            }
        }
    }

    /// A black circle or square centred on (x, y): filled, or a 2 px outline over white.
    fn marker(&mut self, x: i64, y: i64, shape: Marker, filled: bool) {
        match shape {
            Marker::Circle => {
                let r = 6.5;
                if filled {
                    self.annulus(x, y, -1.0, r, BLACK);
                } else {
                    self.annulus(x, y, -1.0, r, WHITE);
                    self.annulus(x, y, r - 2.0, r, BLACK);
                }
            }
            Marker::Square => {
                let h = 6;
                self.fill_rect(x - h, y - h, x + h, y + h, BLACK);
                if !filled {
                    self.fill_rect(x - h + 2, y - h + 2, x + h - 2, y + h - 2, WHITE);
                }
            }
        }
    }

    /// `text` with its top-left corner at (x, y), left to right.
    fn text(&mut self, x: i64, y: i64, text: &str, colour: Rgb<u8>) {
        self.glyphs(text, colour, |col, row| (x + col, y + row));
    }

    /// `text` rotated 90° anticlockwise (reading bottom to top), starting at (x, y_start) with
    /// the glyph tops facing left.
    fn text_up(&mut self, x: i64, y_start: i64, text: &str, colour: Rgb<u8>) {
        self.glyphs(text, colour, |col, row| (x + row, y_start - col));
    }

    /// Draws `text` in the 5×7 font; `at` maps a pixel's (column, row) in unrotated text
    /// coordinates to the image.
    fn glyphs(&mut self, text: &str, colour: Rgb<u8>, at: impl Fn(i64, i64) -> (i64, i64)) {
        for (i, ch) in text.chars().enumerate() {
            let rows = glyph(ch);
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..5 {
                    if bits & (0b10000 >> col) == 0 {
                        continue;
                    }
                    for sy in 0..SCALE {
                        for sx in 0..SCALE {
                            let (gx, gy) = at(i as i64 * ADVANCE + col * SCALE + sx, r as i64 * SCALE + sy);
                            self.put(gx, gy, colour);
                        }
                    }
                }
            }
        }
    }
}

/// The 5×7 bitmap of `ch` (one byte per row, bit 4 = leftmost column). Lowercase letters use the
/// uppercase glyphs; a character outside the table draws as a hollow box.
fn glyph(ch: char) -> [u8; 7] {
    let ch = ch.to_ascii_uppercase();
    FONT.iter()
        .find(|(c, _)| *c == ch)
        .map(|(_, g)| *g)
        .unwrap_or([0b11111, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b11111])
}

#[rustfmt::skip]
const FONT: &[(char, [u8; 7])] = &[
    (' ', [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000]),
    ('0', [0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110]),
    ('1', [0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110]),
    ('2', [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111]),
    ('3', [0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110]),
    ('4', [0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010]),
    ('5', [0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110]),
    ('6', [0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110]),
    ('7', [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000]),
    ('8', [0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110]),
    ('9', [0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100]),
    ('.', [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b01100]),
    ('°', [0b01100, 0b10010, 0b10010, 0b01100, 0b00000, 0b00000, 0b00000]),
    ('/', [0b00001, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b10000]),
    ('_', [0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b11111]),
    ('-', [0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000]),
    ('(', [0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010]),
    (')', [0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000]),
    ('[', [0b01110, 0b01000, 0b01000, 0b01000, 0b01000, 0b01000, 0b01110]),
    (']', [0b01110, 0b00010, 0b00010, 0b00010, 0b00010, 0b00010, 0b01110]),
    ('A', [0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001]),
    ('B', [0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110]),
    ('C', [0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110]),
    ('D', [0b11110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b11110]),
    ('E', [0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111]),
    ('G', [0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111]),
    ('H', [0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001]),
    ('I', [0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110]),
    ('M', [0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001]),
    ('N', [0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001]),
    ('O', [0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110]),
    ('P', [0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000]),
    ('R', [0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001]),
    ('S', [0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110]),
    ('T', [0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100]),
    ('U', [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110]),
    ('V', [0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100]),
];
