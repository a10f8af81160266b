//! PNG pictures of a grid: the initial materials (`mesoshock setup --png`) and cell
//! fields with a colour bar (`[output] png = [...]` of a run). 8-bit RGB.
//!
//! Fields are ny × nx, row-major, row 0 at the bottom (y up) as the solver stores
//! them; images have row 0 at the top, so rows are flipped. A grid smaller than
//! [`MIN_SIDE`] pixels along its longer side is drawn with square blocks of
//! [`scale_for`] pixels per cell, otherwise one pixel per cell.

use std::path::Path;

/// Smallest length (pixels) of the longer side of a grid picture.
pub const MIN_SIDE: usize = 400;

/// Pixels per cell along each axis: ⌈MIN_SIDE / max(nx, ny)⌉, at least 1.
pub fn scale_for(nx: usize, ny: usize) -> usize {
    MIN_SIDE.div_ceil(nx.max(ny).max(1)).max(1)
}

/// An RGB image, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

impl Image {
    pub fn new(width: usize, height: usize, fill: [u8; 3]) -> Self {
        Self { width, height, rgb: fill.repeat(width * height) }
    }

    pub fn put(&mut self, x: usize, y: usize, c: [u8; 3]) {
        if x < self.width && y < self.height {
            let k = 3 * (y * self.width + x);
            self.rgb[k..k + 3].copy_from_slice(&c);
        }
    }

    pub fn get(&self, x: usize, y: usize) -> [u8; 3] {
        let k = 3 * (y * self.width + x);
        [self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]]
    }

    /// Writes the image as an 8-bit RGB PNG.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
        let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), self.width as u32, self.height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().map_err(|e| fail(&e))?;
        w.write_image_data(&self.rgb).map_err(|e| fail(&e))?;
        w.finish().map_err(|e| fail(&e))
    }

    /// Paints `field` (ny × nx, row 0 at the bottom) at the top-left corner with
    /// `scale` pixels per cell, colouring each cell with `colour`.
    fn paint_grid(&mut self, nx: usize, ny: usize, scale: usize, colour: impl Fn(usize) -> [u8; 3]) {
        for j in 0..ny {
            for i in 0..nx {
                let c = colour(j * nx + i);
                let top = (ny - 1 - j) * scale;
                for py in top..top + scale {
                    for px in i * scale..(i + 1) * scale {
                        self.put(px, py, c);
                    }
                }
            }
        }
    }
}

/// Viridis colour map at t ∈ [0, 1] (clamped): piecewise-linear in sRGB between
/// nine samples of the perceptually uniform map, dark blue-violet at 0 to yellow at 1.
pub fn viridis(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 9] = [
        [68.0, 1.0, 84.0],
        [72.0, 40.0, 120.0],
        [62.0, 74.0, 137.0],
        [49.0, 104.0, 142.0],
        [38.0, 130.0, 142.0],
        [31.0, 158.0, 137.0],
        [53.0, 183.0, 121.0],
        [109.0, 205.0, 89.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let w = t - k as f64;
    let mix = |c: usize| (STOPS[k][c] + w * (STOPS[k + 1][c] - STOPS[k][c])).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// 3 × 5 bitmap glyphs (rows top to bottom, bit 2 = left column) of the characters
/// a number label needs.
fn glyph(ch: char) -> [u8; 5] {
    match ch {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 2, 2, 2],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        '-' => [0, 0, 7, 0, 0],
        '+' => [0, 2, 7, 2, 0],
        'e' => [2, 5, 7, 4, 3],
        _ => [0; 5],
    }
}

/// Font pixels per glyph pixel, and the advance of one character (pixels).
const TEXT_SCALE: usize = 2;
const ADVANCE: usize = 4 * TEXT_SCALE;
const GLYPH_HEIGHT: usize = 5 * TEXT_SCALE;

/// Draws `text` with its top-left corner at (x, y).
pub fn draw_text(img: &mut Image, x: usize, y: usize, text: &str, colour: [u8; 3]) {
    for (n, ch) in text.chars().enumerate() {
        let g = glyph(ch);
        for (row, bits) in g.iter().enumerate() {
            for col in 0..3 {
                if bits & (4 >> col) != 0 {
                    for dy in 0..TEXT_SCALE {
                        for dx in 0..TEXT_SCALE {
                            img.put(x + n * ADVANCE + col * TEXT_SCALE + dx, y + row * TEXT_SCALE + dy, colour);
                        }
                    }
                }
            }
        }
    }
}

/// A colour-bar label: three significant digits, exponent without padding.
pub fn label(v: f64) -> String {
    format!("{v:.2e}")
}

/// Finite minimum and maximum of `values`, widened when equal so the map has a span;
/// (0, 1) if nothing is finite.
pub fn data_range(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values.iter().filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if !(lo <= hi) {
        return (0.0, 1.0);
    }
    if lo == hi {
        let d = if lo == 0.0 { 1.0 } else { 0.5 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo, hi)
}

const BACKGROUND: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [0, 0, 0];
const BAR_GAP: usize = 8;
const BAR_WIDTH: usize = 16;
const LABEL_GAP: usize = 4;
/// Smallest height of a field picture (pixels), so that the colour bar has room for
/// its three labels.
pub const MIN_BAR_HEIGHT: usize = 5 * GLYPH_HEIGHT;

/// A field picture: the map (nx·s × ny·s pixels, s = [`scale_for`]), then a colour bar
/// (t = 1 at the top) labelled with its maximum, middle and minimum values. `range`
/// is (min, max), default [`data_range`]; values outside it take the end colours and
/// non-finite ones grey.
pub fn field_image(values: &[f64], nx: usize, ny: usize, range: Option<(f64, f64)>) -> Image {
    assert_eq!(values.len(), nx * ny, "field is not ny × nx");
    let s = scale_for(nx, ny);
    let (lo, hi) = range.unwrap_or_else(|| data_range(values));
    let labels = [label(hi), label(0.5 * (lo + hi)), label(lo)];
    let text_w = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) * ADVANCE;
    let map_h = ny * s;
    let height = map_h.max(MIN_BAR_HEIGHT);
    let bar_x = nx * s + BAR_GAP;
    let width = bar_x + BAR_WIDTH + LABEL_GAP + text_w + LABEL_GAP;
    let mut img = Image::new(width, height, BACKGROUND);
    let t = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    img.paint_grid(nx, ny, s, |k| if values[k].is_finite() { viridis(t(values[k])) } else { [128, 128, 128] });
    for py in 0..height {
        let c = viridis(1.0 - py as f64 / (height - 1).max(1) as f64);
        for px in bar_x..bar_x + BAR_WIDTH {
            img.put(px, py, c);
        }
    }
    let lx = bar_x + BAR_WIDTH + LABEL_GAP;
    draw_text(&mut img, lx, 0, &labels[0], INK);
    draw_text(&mut img, lx, (height - GLYPH_HEIGHT) / 2, &labels[1], INK);
    draw_text(&mut img, lx, height - GLYPH_HEIGHT, &labels[2], INK);
    img
}

/// Colour of a material in the material picture: a chondrule light, a matrix dark,
/// other materials from a fixed palette by index.
pub fn material_colour(name: &str, index: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 6] = [[70, 110, 180], [200, 90, 60], [90, 160, 90], [180, 150, 60], [150, 90, 160], [80, 160, 170]];
    match name {
        "chondrule" => [235, 215, 165],
        "matrix" => [85, 70, 60],
        _ => PALETTE[index % PALETTE.len()],
    }
}

/// Colour of void in the material picture.
pub const VOID_COLOUR: [u8; 3] = [0, 0, 0];
/// Colour of the plate-boundary lines.
pub const LINE_COLOUR: [u8; 3] = [220, 40, 40];

/// The material picture: each cell the volume-fraction-weighted mean of its
/// materials' colours and void ([`VOID_COLOUR`]), `s` = [`scale_for`] pixels per cell,
/// and a vertical line at each cell-index position in `lines` (fractional cell
/// coordinates x/Δx from the left edge). `vfrac[m]` is ny × nx, row 0 at the bottom.
pub fn material_image(names: &[String], vfrac: &[Vec<f64>], nx: usize, ny: usize, lines: &[f64]) -> Image {
    let s = scale_for(nx, ny);
    let mut img = Image::new(nx * s, ny * s, VOID_COLOUR);
    let colours: Vec<[u8; 3]> = names.iter().enumerate().map(|(m, n)| material_colour(n, m)).collect();
    img.paint_grid(nx, ny, s, |k| {
        let mut c = [0.0; 3];
        let mut total = 0.0;
        for (m, vf) in vfrac.iter().enumerate() {
            let f = vf[k].clamp(0.0, 1.0);
            total += f;
            for (a, b) in c.iter_mut().zip(colours[m]) {
                *a += f * b as f64;
            }
        }
        let void = (1.0 - total).max(0.0);
        let mut out = [0u8; 3];
        for ((o, a), v) in out.iter_mut().zip(c).zip(VOID_COLOUR) {
            *o = (a + void * v as f64).round().clamp(0.0, 255.0) as u8;
        }
        out
    });
    for &x in lines {
        let px = (x * s as f64).round();
        if px >= 0.0 {
            let px = (px as usize).min(img.width.saturating_sub(1));
            for py in 0..img.height {
                img.put(px, py, LINE_COLOUR);
            }
        }
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_monotone_lightness() {
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
        assert_eq!(viridis(-3.0), viridis(0.0));
        let luma = |c: [u8; 3]| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
        for k in 0..100 {
            assert!(luma(viridis((k + 1) as f64 / 100.0)) > luma(viridis(k as f64 / 100.0)), "at {k}");
        }
    }

    #[test]
    fn field_image_flips_rows_and_has_a_bar() {
        // 2 × 1 field: bottom row 0, top row 1.
        let img = field_image(&[0.0, 1.0], 1, 2, None);
        let s = scale_for(1, 2);
        assert_eq!(img.get(0, 0), viridis(1.0));
        assert_eq!(img.get(0, 2 * s - 1), viridis(0.0));
        let bar = s + BAR_GAP + 1;
        assert_eq!(img.get(bar, 0), viridis(1.0));
        assert_eq!(img.get(bar, img.height - 1), viridis(0.0));
        // labels drawn: some ink right of the bar
        assert!((bar + BAR_WIDTH..img.width).any(|x| (0..GLYPH_HEIGHT).any(|y| img.get(x, y) == INK)));
    }

    #[test]
    fn material_image_blends_and_marks_lines() {
        let names = vec!["matrix".to_string(), "chondrule".to_string()];
        let vf = vec![vec![1.0, 0.0, 0.5, 0.0], vec![0.0, 1.0, 0.0, 0.0]];
        let img = material_image(&names, &vf, 4, 1, &[2.0]);
        let s = scale_for(4, 1);
        assert_eq!((img.width, img.height), (4 * s, s));
        assert_eq!(img.get(0, 0), material_colour("matrix", 0));
        assert_eq!(img.get(s, 0), material_colour("chondrule", 1));
        assert_eq!(img.get(3 * s, 0), VOID_COLOUR);
        assert_eq!(img.get(2 * s, 0), LINE_COLOUR);
        assert_eq!(img.get(2 * s + 1, 0), [43, 35, 30]);
    }
}
