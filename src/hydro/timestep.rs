//! Stage `timestep`: the CFL limit with the viscous bound (PHYSICS.md §1.7).
//!
//! Per cell, Δt ≤ C · min(Δx/(|u| + s), Δy/(|v| + s)), s = Q + √(Q² + c²),
//! Q = c1 c + c2 L |min(0, ∇·u)| (Benson 1992), |u|, |v| the largest node speeds of
//! the cell. The cycle then applies the growth cap and the end-time clip.

use super::viscosity::divergence;
use crate::grid::Grid;
use rayon::prelude::*;

/// The smallest stable time step over interior cells and the cell that sets it.
pub fn cfl_limit(g: &Grid, cfl: f64, c1: f64, c2: f64, c: &[f64], u: &[f64], v: &[f64]) -> (f64, (isize, isize)) {
    let l = (g.dx * g.dy).sqrt();
    let s = g.stride();
    let best = (0..g.ny as isize)
        .into_par_iter()
        .map(|j| {
            let mut best = (f64::INFINITY, (0isize, j));
            for i in 0..g.nx as isize {
                let k = g.idx(i, j);
                let umax = u[k].abs().max(u[k + 1].abs()).max(u[k + s].abs()).max(u[k + s + 1].abs());
                let vmax = v[k].abs().max(v[k + 1].abs()).max(v[k + s].abs()).max(v[k + s + 1].abs());
                let q = c1 * c[k] + c2 * l * (-divergence(g, k, u, v)).max(0.0);
                let sig = q + (q * q + c[k] * c[k]).sqrt();
                let dt = cfl * (g.dx / (umax + sig)).min(g.dy / (vmax + sig));
                // A non-finite state gives a NaN limit: keep it (and its cell), so the
                // cycle stops with an error instead of stepping over it.
                if dt.is_nan() {
                    return (f64::NAN, (i, j));
                }
                if dt < best.0 {
                    best = (dt, (i, j));
                }
            }
            best
        })
        .reduce(
            || (f64::INFINITY, (0, 0)),
            |a, b| {
                let first_nan = |x: &(f64, (isize, isize)), y: &(f64, (isize, isize))| (x.1.1, x.1.0) < (y.1.1, y.1.0);
                match (a.0.is_nan(), b.0.is_nan()) {
                    (true, true) => {
                        if first_nan(&b, &a) {
                            b
                        } else {
                            a
                        }
                    }
                    (true, false) => a,
                    (false, true) => b,
                    _ => {
                        if b.0 < a.0 || (b.0 == a.0 && (b.1.1, b.1.0) < (a.1.1, a.1.0)) {
                            b
                        } else {
                            a
                        }
                    }
                }
            },
        );
    best
}
