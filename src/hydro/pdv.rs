//! Stages `pdv_predict` and `pdv_correct`: the Lagrangian energy and density update
//! (PHYSICS.md §1.5), e¹ = e⁰ − (P + q) ΔV / m, ρ¹ = m / (V + ΔV).
//!
//! The predictor takes ΔV from u⁰ over Δt/2 and gives the time-centred pressure the
//! forces use. The corrector takes ΔV from the face volume fluxes of ½(u⁰ + u¹) over
//! Δt, i.e. the same corner forces and velocities as the momentum update, so the
//! Lagrangian step conserves total energy exactly ("compatible" update).

use super::kernel::par_fill2;
use crate::grid::Grid;

/// Half-step predictor: writes ρ¹, e¹ on interior cells.
#[allow(clippy::too_many_arguments)]
pub fn pdv_predict(g: &Grid, dt: f64, rho0: &[f64], e0: &[f64], p: &[f64], q: &[f64], u: &[f64], v: &[f64], rho1: &mut [f64], e1: &mut [f64]) {
    let vol = g.cell_volume();
    par_fill2(g, rho1, e1, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |k, _, _| {
        let dv = predicted_volume_change(g, dt, u, v, k);
        let m = rho0[k] * vol;
        (m / (vol + dv), e0[k] - (p[k] + q[k]) * dv / m)
    });
}

/// Full-step corrector from the face volume fluxes; `hg_work` (J/m per cell, or
/// `None`) is the work of the anti-hourglass forces, returned to the cell as heat.
#[allow(clippy::too_many_arguments)]
pub fn pdv_correct(
    g: &Grid,
    rho0: &[f64],
    e0: &[f64],
    p: &[f64],
    q: &[f64],
    vol_flux_x: &[f64],
    vol_flux_y: &[f64],
    hg_work: Option<&[f64]>,
    rho1: &mut [f64],
    e1: &mut [f64],
) {
    let vol = g.cell_volume();
    par_fill2(g, rho1, e1, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |k, _, _| {
        let dv = flux_volume_change(g, vol_flux_x, vol_flux_y, k);
        let m = rho0[k] * vol;
        let work = hg_work.map_or(0.0, |w| w[k]);
        (m / (vol + dv), e0[k] + (work - (p[k] + q[k]) * dv) / m)
    });
}

/// Half-step volume change of cell `k` (m² per unit depth) from the node velocities
/// u⁰: ½ Δt A ∇·u⁰ with the divergence of the rectangle's corner velocities.
#[inline(always)]
pub fn predicted_volume_change(g: &Grid, dt: f64, u: &[f64], v: &[f64], k: usize) -> f64 {
    let s = g.stride();
    let (ll, lr, ul, ur) = (k, k + 1, k + s, k + s + 1);
    0.5 * dt * (0.5 * g.dy * ((u[lr] + u[ur]) - (u[ll] + u[ul])) + 0.5 * g.dx * ((v[ul] + v[ur]) - (v[ll] + v[lr])))
}

/// Full-step volume change of cell `k` from the face volume fluxes (the same
/// volumes the remap starts from, so mass is consistent to round-off).
#[inline(always)]
pub fn flux_volume_change(g: &Grid, vol_flux_x: &[f64], vol_flux_y: &[f64], k: usize) -> f64 {
    (vol_flux_x[k + 1] - vol_flux_x[k]) + (vol_flux_y[k + g.stride()] - vol_flux_y[k])
}
