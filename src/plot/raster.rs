//! Pixel drawing on an RGB [`Image`]: clipped, alpha-blended spans, thick lines,
//! discs and text in the public-domain 8×8 bitmap font of the `font8x8` crate
//! (ASCII, Latin-1 and Greek, so labels can say φ, κ, α, σ, µ, ²).

use crate::output::png::Image;
use font8x8::UnicodeFonts;

pub type Rgb = [u8; 3];

/// Pixels of one glyph side at scale 1 (the font's cell is 8 × 8).
pub const GLYPH: usize = 8;

/// A pixel rectangle [x0, x1) × [y0, y1) that drawing is confined to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clip {
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl Clip {
    pub fn whole(img: &Image) -> Self {
        Self { x0: 0, y0: 0, x1: img.width as i64, y1: img.height as i64 }
    }

    fn contains(&self, x: i64, y: i64) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }
}

/// Mixes `c` over the pixel at (x, y) with opacity `alpha` ∈ [0, 1].
pub fn blend(img: &mut Image, clip: &Clip, x: i64, y: i64, c: Rgb, alpha: f64) {
    if !clip.contains(x, y) {
        return;
    }
    let (ux, uy) = (x as usize, y as usize);
    if alpha >= 1.0 {
        img.put(ux, uy, c);
        return;
    }
    let old = img.get(ux, uy);
    let mix = |o: u8, n: u8| (o as f64 * (1.0 - alpha) + n as f64 * alpha).round() as u8;
    img.put(ux, uy, [mix(old[0], c[0]), mix(old[1], c[1]), mix(old[2], c[2])]);
}

/// Fills the pixels whose centres lie in the rectangle between the pixel
/// coordinates (xa, ya) and (xb, yb), in any order.
pub fn fill_rect(img: &mut Image, clip: &Clip, xa: f64, ya: f64, xb: f64, yb: f64, c: Rgb, alpha: f64) {
    let (lx, hx) = (xa.min(xb), xa.max(xb));
    let (ly, hy) = (ya.min(yb), ya.max(yb));
    let first = |v: f64, lo: i64| ((v - 0.5).ceil() as i64).max(lo);
    let last = |v: f64, hi: i64| ((v - 0.5).ceil() as i64).min(hi);
    for y in first(ly, clip.y0)..last(hy, clip.y1) {
        for x in first(lx, clip.x0)..last(hx, clip.x1) {
            blend(img, clip, x, y, c, alpha);
        }
    }
}

/// Liang–Barsky clipping of the segment p→q to the rectangle (widened by `pad`);
/// `None` when nothing of it is inside. Keeps far-off points from costing a walk.
fn clip_segment(p: (f64, f64), q: (f64, f64), clip: &Clip, pad: f64) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    let edges = [(-dx, p.0 - (clip.x0 as f64 - pad)), (dx, clip.x1 as f64 + pad - p.0), (-dy, p.1 - (clip.y0 as f64 - pad)), (dy, clip.y1 as f64 + pad - p.1)];
    for (den, num) in edges {
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| ((p.0 + t0 * dx, p.1 + t0 * dy), (p.0 + t1 * dx, p.1 + t1 * dy)))
}

/// A segment `width` pixels thick between pixel coordinates p and q.
pub fn line(img: &mut Image, clip: &Clip, p: (f64, f64), q: (f64, f64), width: usize, c: Rgb) {
    if !(p.0.is_finite() && p.1.is_finite() && q.0.is_finite() && q.1.is_finite()) {
        return;
    }
    let Some((a, b)) = clip_segment(p, q, clip, width as f64) else { return };
    let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as usize;
    let half = (width as i64 - 1) / 2;
    for k in 0..=steps {
        let t = k as f64 / steps as f64;
        let x = (a.0 + t * (b.0 - a.0)).floor() as i64;
        let y = (a.1 + t * (b.1 - a.1)).floor() as i64;
        for oy in -half..width as i64 - half {
            for ox in -half..width as i64 - half {
                blend(img, clip, x + ox, y + oy, c, 1.0);
            }
        }
    }
}

/// A filled disc of radius `r` pixels centred on (cx, cy).
pub fn disc(img: &mut Image, clip: &Clip, cx: f64, cy: f64, r: f64, c: Rgb) {
    if !(cx.is_finite() && cy.is_finite()) {
        return;
    }
    let reach = r.ceil() as i64 + 1;
    let (ix, iy) = (cx.floor() as i64, cy.floor() as i64);
    for y in iy - reach..=iy + reach {
        for x in ix - reach..=ix + reach {
            let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
            if dx * dx + dy * dy <= r * r {
                blend(img, clip, x, y, c, 1.0);
            }
        }
    }
}

/// The 8×8 bitmap of `ch` (row 0 on top, bit 0 the leftmost pixel); '?' when the
/// font has no such character.
fn glyph(ch: char) -> [u8; 8] {
    font8x8::BASIC_FONTS
        .get(ch)
        .or_else(|| font8x8::LATIN_FONTS.get(ch))
        .or_else(|| font8x8::GREEK_FONTS.get(ch))
        .or_else(|| font8x8::BASIC_FONTS.get('?'))
        .unwrap_or([0; 8])
}

/// Width in pixels of `text` drawn at `scale`.
pub fn text_width(text: &str, scale: usize) -> usize {
    text.chars().count() * GLYPH * scale
}

/// Draws `text` with its top-left corner at (x, y); `vertical` turns it a quarter
/// turn anticlockwise (reading upwards), with (x, y) then the bottom-left corner.
pub fn text(img: &mut Image, clip: &Clip, x: i64, y: i64, s: &str, scale: usize, c: Rgb, vertical: bool) {
    let sc = scale as i64;
    for (n, ch) in s.chars().enumerate() {
        let bits = glyph(ch);
        let advance = n as i64 * (GLYPH as i64) * sc;
        for (row, byte) in bits.iter().enumerate() {
            for col in 0..8 {
                if byte & (1 << col) == 0 {
                    continue;
                }
                let (u, v) = (advance + col as i64 * sc, row as i64 * sc);
                for dy in 0..sc {
                    for dx in 0..sc {
                        let (px, py) = if vertical { (x + v + dy, y - u - dx) } else { (x + u + dx, y + v + dy) };
                        blend(img, clip, px, py, c, 1.0);
                    }
                }
            }
        }
    }
}
