//! A built-in 5×7 bitmap font for the contact sheet's frame times: the digits, `.`, `-`,
//! `=`, `s`, `t` and space — all a label like `t=0.240s` needs, without a font file or a
//! text-rendering dependency. Other characters draw as blanks.

use image::{Rgba, RgbaImage};

/// Glyph width in font pixels.
pub const GLYPH_W: u32 = 5;
/// Glyph height in font pixels.
pub const GLYPH_H: u32 = 7;
/// Font pixels between glyphs.
const SPACING: u32 = 1;

/// Seven rows of five bits each, the leftmost pixel in bit 4.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110],
        '1' => [0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110],
        '2' => [0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111],
        '3' => [0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110],
        '4' => [0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010],
        '5' => [0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110],
        '6' => [0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110],
        '7' => [0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000],
        '8' => [0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110],
        '9' => [0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100],
        '.' => [0, 0, 0, 0, 0, 0b01100, 0b01100],
        '-' => [0, 0, 0, 0b11111, 0, 0, 0],
        '=' => [0, 0, 0b11111, 0, 0b11111, 0, 0],
        's' => [0, 0, 0b01110, 0b10000, 0b01110, 0b00001, 0b11110],
        't' => [0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110],
        _ => [0; 7],
    }
}

/// Width in image pixels of `text` drawn at `scale` (image pixels per font pixel).
pub fn text_width(text: &str, scale: u32) -> u32 {
    let n = text.chars().count() as u32;
    if n == 0 { 0 } else { (n * (GLYPH_W + SPACING) - SPACING) * scale }
}

/// Draws `text` with its top-left corner at (x, y), clipped to the image.
pub fn draw_text(img: &mut RgbaImage, x: u32, y: u32, text: &str, scale: u32, colour: [u8; 3]) {
    let px = Rgba([colour[0], colour[1], colour[2], 255]);
    for (k, c) in text.chars().enumerate() {
        let gx = x + k as u32 * (GLYPH_W + SPACING) * scale;
        for (row, bits) in glyph(c).iter().enumerate() {
            for col in 0..GLYPH_W {
                if bits & (1 << (GLYPH_W - 1 - col)) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let (u, v) = (gx + col * scale + dx, y + row as u32 * scale + dy);
                        if u < img.width() && v < img.height() {
                            img.put_pixel(u, v, px);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_draw_where_expected() {
        let mut img = RgbaImage::new(40, 10);
        draw_text(&mut img, 1, 1, "1.", 1, [255, 255, 255]);
        let lit: Vec<(u32, u32)> =
            img.enumerate_pixels().filter(|(_, _, p)| p.0[0] == 255).map(|(x, y, _)| (x, y)).collect();
        // '1' has 10 lit font pixels, '.' four.
        assert_eq!(lit.len(), 14, "{lit:?}");
        assert!(lit.contains(&(3, 1)), "top of the 1");
        assert!(lit.contains(&(8, 6)) && lit.contains(&(9, 7)), "the dot, one glyph over");
        assert_eq!(text_width("t=0.240s", 2), (8 * 6 - 1) * 2);
        assert_eq!(text_width("", 3), 0);
        // Clipped, not a panic.
        draw_text(&mut img, 38, 8, "888", 2, [1, 2, 3]);
    }
}
