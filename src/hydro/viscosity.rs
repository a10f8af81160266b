//! Stage `viscosity`: linear + quadratic artificial viscosity in compression
//! (PHYSICS.md §1.4; SALE form): q = ρ (c2 L² (∇·u)² + c1 c L |∇·u|) for ∇·u < 0,
//! with L = √(Δx Δy). Units: Pa.

use super::kernel::par_fill;
use crate::grid::Grid;

/// Cell velocity divergence (1/s) from node velocities, exact for bilinear fields on
/// a rectangle (the divergence theorem applied to the cell).
#[inline(always)]
pub fn divergence(g: &Grid, k: usize, u: &[f64], v: &[f64]) -> f64 {
    let s = g.stride();
    let (ll, lr, ul, ur) = (k, k + 1, k + s, k + s + 1);
    0.5 * ((u[lr] + u[ur]) - (u[ll] + u[ul])) / g.dx + 0.5 * ((v[ul] + v[ur]) - (v[ll] + v[lr])) / g.dy
}

/// Artificial viscosity on interior cells.
pub fn viscosity(g: &Grid, c1: f64, c2: f64, rho: &[f64], c: &[f64], u: &[f64], v: &[f64], q: &mut [f64]) {
    let l = (g.dx * g.dy).sqrt();
    par_fill(g, q, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |k, _, _| {
        let div = divergence(g, k, u, v);
        if div < 0.0 { rho[k] * (c2 * l * l * div * div + c1 * c[k] * l * (-div)) } else { 0.0 }
    });
}
