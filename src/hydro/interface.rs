//! Interface reconstruction for mixed cells: Youngs (1982) PLIC. In each mixed cell a
//! material is the half-plane n·x ≤ d of the cell, with the normal from a 3×3
//! gradient of its volume fraction and d placed so the half-plane holds exactly the
//! material's volume fraction (analytic area of a half-plane in a rectangle and its
//! inverse, Scardovelli & Zaleski 2000, JCP 164:228). The remap takes each
//! material's share of a face flux from the part of its half-plane inside the donor
//! strip next to the face, so interfaces stay one to two cells sharp.

/// Fraction of the unit square below the line a X + b Y = c, for a, b ≥ 0.
#[inline]
pub fn unit_fraction_below(a: f64, b: f64, c: f64) -> f64 {
    let sum = a + b;
    if c <= 0.0 {
        return 0.0;
    }
    if c >= sum {
        return 1.0;
    }
    let (m1, m2) = if a < b { (a / sum, b / sum) } else { (b / sum, a / sum) };
    let alpha = c / sum;
    if m1 < 1e-12 {
        return alpha;
    }
    if alpha <= m1 {
        alpha * alpha / (2.0 * m1 * m2)
    } else if alpha <= m2 {
        (2.0 * alpha - m1) / (2.0 * m2)
    } else {
        1.0 - (1.0 - alpha) * (1.0 - alpha) / (2.0 * m1 * m2)
    }
}

/// The c with `unit_fraction_below(a, b, c) = f`, for a, b ≥ 0, a + b > 0, f ∈ [0, 1].
#[inline]
pub fn unit_line_constant(a: f64, b: f64, f: f64) -> f64 {
    let sum = a + b;
    let (m1, m2) = if a < b { (a / sum, b / sum) } else { (b / sum, a / sum) };
    let f = f.clamp(0.0, 1.0);
    let alpha = if m1 < 1e-12 {
        f
    } else {
        let v1 = m1 / (2.0 * m2);
        if f <= v1 {
            (2.0 * m1 * m2 * f).sqrt()
        } else if f <= 1.0 - v1 {
            f * m2 + 0.5 * m1
        } else {
            1.0 - (2.0 * m1 * m2 * (1.0 - f)).sqrt()
        }
    };
    alpha * sum
}

/// A material's half-plane in cell-local coordinates (x, y) ∈ [0, 1]²:
/// points with nx·x + ny·y ≤ d.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HalfPlane {
    pub nx: f64,
    pub ny: f64,
    pub d: f64,
}

impl HalfPlane {
    /// The half-plane with outward normal (nx, ny) holding fraction `f` of the cell.
    /// In local coordinates the cell is the unit square; `aspect` = Δy/Δx scales the
    /// normal so that the geometry is that of the physical rectangle.
    pub fn fit(nx: f64, ny: f64, aspect: f64, f: f64) -> Self {
        // Work in unit coordinates: a physical normal (nx, ny) becomes (nx Δx, ny Δy).
        let (ax, ay) = (nx, ny * aspect);
        let (a, b) = (ax.abs(), ay.abs());
        // Corner that minimises n·x is the origin of the reflected frame.
        let corner = (if ax < 0.0 { ax } else { 0.0 }) + (if ay < 0.0 { ay } else { 0.0 });
        let c = unit_line_constant(a, b, f);
        HalfPlane { nx: ax, ny: ay, d: c + corner }
    }

    /// Fraction of the sub-rectangle [x0, x1] × [y0, y1] (local, within [0, 1]²) that
    /// lies in the half-plane, times the sub-rectangle's area (i.e. in cell units).
    pub fn area_in(&self, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
        let (w, h) = (x1 - x0, y1 - y0);
        if w <= 0.0 || h <= 0.0 {
            return 0.0;
        }
        let cx = if self.nx < 0.0 { x1 } else { x0 };
        let cy = if self.ny < 0.0 { y1 } else { y0 };
        let c = self.d - (self.nx * cx + self.ny * cy);
        unit_fraction_below(self.nx.abs() * w, self.ny.abs() * h, c) * w * h
    }
}

/// Youngs' normal of a material from the 3×3 block of its volume fractions around a
/// cell (`f[r][c]`, r = row offset +1 (j−1..j+1), c = column offset +1), pointing out
/// of the material (towards decreasing f). Returns None if the gradient vanishes.
pub fn youngs_normal(f: [[f64; 3]; 3], dx: f64, dy: f64) -> Option<(f64, f64)> {
    let gx = ((f[0][2] + 2.0 * f[1][2] + f[2][2]) - (f[0][0] + 2.0 * f[1][0] + f[2][0])) / (8.0 * dx);
    let gy = ((f[2][0] + 2.0 * f[2][1] + f[2][2]) - (f[0][0] + 2.0 * f[0][1] + f[0][2])) / (8.0 * dy);
    let norm = (gx * gx + gy * gy).sqrt();
    (norm > 0.0).then(|| (-gx / norm, -gy / norm))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_constant_inverts_fraction() {
        for &(a, b) in &[(1.0, 0.0), (0.3, 0.7), (2.0, 1.0), (0.5, 0.5), (1e-14, 1.0)] {
            for k in 0..=20 {
                let f = k as f64 / 20.0;
                let c = unit_line_constant(a, b, f);
                assert!((unit_fraction_below(a, b, c) - f).abs() < 1e-12, "a {a} b {b} f {f}");
            }
        }
    }

    #[test]
    fn half_plane_holds_its_fraction_for_every_orientation() {
        for deg in (0..360).step_by(15) {
            let t = (deg as f64).to_radians();
            for &f in &[0.01, 0.3, 0.5, 0.77, 0.999] {
                let h = HalfPlane::fit(t.cos(), t.sin(), 1.0, f);
                assert!((h.area_in(0.0, 1.0, 0.0, 1.0) - f).abs() < 1e-12, "angle {deg} f {f}");
                // Two strips partition the cell.
                let s = h.area_in(0.0, 0.3, 0.0, 1.0) + h.area_in(0.3, 1.0, 0.0, 1.0);
                assert!((s - f).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn vertical_interface_fluxes_only_its_side() {
        // Material fills the left 40 % (normal +x): a strip at the right face holds none.
        let h = HalfPlane::fit(1.0, 0.0, 1.0, 0.4);
        assert!(h.area_in(0.7, 1.0, 0.0, 1.0).abs() < 1e-14);
        assert!((h.area_in(0.0, 0.2, 0.0, 1.0) - 0.2).abs() < 1e-14);
        assert_eq!(youngs_normal([[1.0, 0.5, 0.0]; 3], 1.0, 1.0), Some((1.0, 0.0)));
    }
}
