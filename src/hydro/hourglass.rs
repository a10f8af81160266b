//! Stage `hourglass`: Flanagan–Belytschko (1981) viscous anti-hourglass forces
//! (docs/physics.md §1.4). Per cell the hourglass mode h = Σ Γ_k u_k, Γ = (+1, −1, +1, −1)
//! over the corners (ll, lr, ur, ul), draws corner forces f_k = −κ Γ_k h with
//! κ = C_hg ρ c L / 4 (N·s/m² per unit depth). Σ Γ_k = 0, so momentum is untouched;
//! the forces' work goes back to the cell as heat in `pdv_correct`.

use super::kernel::{par_fill, par_fill2};
use crate::grid::{GHOST, Grid};

/// κ h per cell (N/m), over every padded cell that has its four nodes.
pub fn hourglass_modes(g: &Grid, coeff: f64, rho: &[f64], c: &[f64], u: &[f64], v: &[f64], kh_x: &mut [f64], kh_y: &mut [f64]) {
    let s = g.stride();
    let l = (g.dx * g.dy).sqrt();
    let gi = GHOST as isize;
    par_fill2(g, kh_x, kh_y, (-gi, g.nx as isize + gi - 1), (-gi, g.ny as isize + gi - 1), |k, _, _| {
        let kappa = 0.25 * coeff * rho[k] * c[k] * l;
        let (ll, lr, ul, ur) = (k, k + 1, k + s, k + s + 1);
        (kappa * (u[ll] - u[lr] + u[ur] - u[ul]), kappa * (v[ll] - v[lr] + v[ur] - v[ul]))
    });
}

/// Work (J/m) done against the hourglass forces over the step, per interior cell:
/// Δt κ h · h̄ with h̄ the mode of the time-centred velocity ½(u⁰ + u¹).
#[allow(clippy::too_many_arguments)]
pub fn hourglass_work(g: &Grid, dt: f64, kh_x: &[f64], kh_y: &[f64], u0: &[f64], v0: &[f64], u1: &[f64], v1: &[f64], work: &mut [f64]) {
    let s = g.stride();
    par_fill(g, work, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |k, _, _| {
        let (ll, lr, ul, ur) = (k, k + 1, k + s, k + s + 1);
        let mode = |a: &[f64], b: &[f64]| 0.5 * ((a[ll] + b[ll]) - (a[lr] + b[lr]) + (a[ur] + b[ur]) - (a[ul] + b[ul]));
        dt * (kh_x[k] * mode(u0, u1) + kh_y[k] * mode(v0, v1))
    });
}

impl super::Solver {
    /// Stage `hourglass`. Reads ρ⁰, the predicted c and u⁰. Writes κh (halos
    /// included); `pdv_correct` returns the forces' work as heat.
    pub(super) fn stage_hourglass(&mut self) {
        let (s, ws) = (&self.state, &mut self.ws);
        hourglass_modes(&s.grid, self.params.hourglass, &s.density0, &s.soundspeed, &s.xvel0, &s.yvel0, &mut ws.kh_x, &mut ws.kh_y);
    }
}
