//! PNG pictures of a grid: the initial materials (`mesoshock setup --png`, one block
//! of pixels per cell, no axes) and cell fields as figures with axes in mm and a
//! labelled colour bar (`[output] png = [...]` of a run, drawn by
//! [`crate::plot::map`]). 8-bit RGB.
//!
//! Fields are ny × nx, row-major, row 0 at the bottom (y up) as the solver stores
//! them; images have row 0 at the top, so rows are flipped. A grid smaller than
//! [`MIN_SIDE`] pixels along its longer side is drawn with square blocks of
//! [`scale_for`] pixels per cell, otherwise one pixel per cell.

pub use crate::plot::map::{MapGeometry, data_range};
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

    /// Copies `src` with its top-left corner at (x, y), clipped to this image.
    pub fn blit(&mut self, src: &Image, x: usize, y: usize) {
        for row in 0..src.height.min(self.height.saturating_sub(y)) {
            let n = src.width.min(self.width.saturating_sub(x));
            let d = 3 * ((y + row) * self.width + x);
            let s = 3 * (row * src.width);
            self.rgb[d..d + 3 * n].copy_from_slice(&src.rgb[s..s + 3 * n]);
        }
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

/// A field picture as a figure (see [`crate::plot::map::field_picture`]): title,
/// map with axes in mm, colour bar labelled `name (unit)` in the display unit
/// chosen for the range from the SI unit `si_unit`.
pub fn field_image(values: &[f64], g: &MapGeometry, title: &str, name: &str, si_unit: &str) -> Result<Image, String> {
    crate::plot::map::field_picture(values, g, title, name, si_unit, None)
}

/// The SI unit of a cell field of a run file by its name ("pressure", "density_matrix",
/// …), as the run writes it; "1" for fractions and porosities.
pub fn field_unit(name: &str) -> &'static str {
    let base = |p: &str| name == p || name.starts_with(&format!("{p}_"));
    if base("pressure") {
        "Pa"
    } else if base("density") {
        "kg/m^3"
    } else if base("internal_energy") {
        "J/kg"
    } else if base("temperature") {
        "K"
    } else if name.starts_with("vx") || name.starts_with("vy") {
        "m/s"
    } else {
        "1"
    }
}

/// The name of a field as a chart says it: underscores as spaces.
pub fn field_title(name: &str) -> String {
    name.replace('_', " ")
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

/// Colour of cell `k`: the volume-fraction-weighted mean of the materials' `colours`
/// and void ([`VOID_COLOUR`]).
pub fn material_mix(colours: &[[u8; 3]], vfrac: &[Vec<f64>], k: usize) -> [u8; 3] {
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
    fn field_image_flips_rows_and_has_a_labelled_bar() {
        // 1 × 2 field, 1 mm cells: bottom row 0, top row 1.
        let g = MapGeometry { nx: 1, ny: 2, x0: 0.0, y0: 0.0, dx: 1e-3, dy: 1e-3 };
        let img = field_image(&[0.0, 1e9], &g, "pressure", "pressure", "Pa").unwrap();
        let lay = crate::plot::map::field_layout(&g);
        let (m, b) = (lay.map, lay.bar);
        assert_eq!((m.w, m.h), (scale_for(1, 2), 2 * scale_for(1, 2)), "square cells stay square");
        assert_eq!(img.get(m.x, m.y), viridis(1.0));
        assert_eq!(img.get(m.x + m.w - 1, m.y + m.h - 1), viridis(0.0));
        assert_eq!(img.get(b.x + 1, b.y), viridis(1.0));
        assert_eq!(img.get(b.x + 1, b.y + b.h - 1), viridis(0.0));
        // numbers and the label right of the bar, axis numbers left of and below the map
        let dark = |xs: std::ops::Range<usize>, ys: std::ops::Range<usize>| {
            xs.flat_map(|x| ys.clone().map(move |y| (x, y))).filter(|&(x, y)| img.get(x, y)[0] < 100).count()
        };
        assert!(dark(b.x + b.w + 2..img.width, 0..img.height) > 50);
        assert!(dark(0..m.x - 2, m.y..m.y + m.h) > 20);
        assert!(dark(m.x..m.x + m.w, m.y + m.h + 2..img.height) > 20);
    }

    #[test]
    fn material_mix_blends_by_volume_fraction_with_void() {
        let names = ["matrix", "chondrule"];
        let colours: Vec<[u8; 3]> = names.iter().enumerate().map(|(m, n)| material_colour(n, m)).collect();
        let vf = vec![vec![1.0, 0.0, 0.5, 0.0], vec![0.0, 1.0, 0.0, 0.0]];
        assert_eq!(material_mix(&colours, &vf, 0), material_colour("matrix", 0));
        assert_eq!(material_mix(&colours, &vf, 1), material_colour("chondrule", 1));
        assert_eq!(material_mix(&colours, &vf, 3), VOID_COLOUR);
        assert_eq!(material_mix(&colours, &vf, 2), [43, 35, 30], "half matrix, half void");
    }
}
