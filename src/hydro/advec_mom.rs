//! Stage `advec_mom`: one directional sweep of the remap of node momentum on the
//! dual (node-centred) cells. Dual-face mass fluxes are averages of the four
//! neighbouring cell-face mass fluxes of the same sweep; the node mass before the
//! sweep follows from the one after it and those fluxes, so Σ M u is conserved to
//! round-off. Velocities take the same MC-limited donor reconstruction as cells.
//!
//! Kinetic energy: the momentum remap dissipates KE (at a shock by a finite amount
//! per unit time, whatever the resolution). With `ke_fix` the loss is measured per
//! node against a conservative advection of KE with the same face values, and
//! returned to the four surrounding cells as internal energy (the DeBar fix,
//! DeBar 1974; Benson 1992 §4.5), so total energy is conserved by the remap too.

use super::advec_cell::{extents, spans};
use super::kernel::{mc_slope, par_fill, par_fill3, par_fill4, par_update2};
use super::{Direction, Workspace};
use crate::grid::Grid;

/// Advects both velocity components along `dir`.
#[allow(clippy::too_many_arguments)]
pub fn advec_mom(g: &Grid, dir: Direction, ke_fix: bool, rho1: &[f64], e1: &mut [f64], xvel: &mut Vec<f64>, yvel: &mut Vec<f64>, ws: &mut Workspace) {
    let s = g.stride();
    let d = dir.offset(g);
    let a = match dir {
        Direction::X => s as isize,
        Direction::Y => 1,
    };
    let (na, nc) = extents(g, dir);
    let (mf, post) = (&ws.mass_flux, &ws.post_vol);

    // Mass flux through the dual face between node k and node k + d.
    let (ir, jr) = spans(dir, (-1, na), (0, nc));
    par_fill(g, &mut ws.node_flux, ir, jr, |k, _, _| {
        let k = k as isize;
        let at = |o: isize| mf[(k + o) as usize];
        0.25 * ((at(-a) + at(0)) + (at(d - a) + at(d)))
    });
    let (ir, jr) = spans(dir, (-1, na + 1), (0, nc));
    par_fill(g, &mut ws.node_mass_post, ir, jr, |k, _, _| {
        0.25 * ((rho1[k - s - 1] * post[k - s - 1] + rho1[k - s] * post[k - s]) + (rho1[k - 1] * post[k - 1] + rho1[k] * post[k]))
    });
    let (nf, mpost) = (&ws.node_flux, &ws.node_mass_post);
    let du = d as usize;
    let (u, v) = (&**xvel, &**yvel);

    // Both components' momentum and KE fluxes in one pass.
    let (ir, jr) = spans(dir, (-1, na), (0, nc));
    par_fill4(g, &mut ws.mom_flux_u, &mut ws.mom_flux_v, &mut ws.ke_flux_u, &mut ws.ke_flux_v, ir, jr, |k| {
        let flux = nf[k];
        let ki = k as isize;
        let (dn, up, dw) = if flux >= 0.0 { (ki, ki - d, ki + d) } else { (ki + d, ki + 2 * d, ki) };
        let (dn, up, dw) = (dn as usize, up as usize, dw as usize);
        let sigma = if mpost[dn] > 0.0 { (flux.abs() / mpost[dn]).min(1.0) } else { 1.0 };
        let (fu, fv) = (face_value(u, dn, up, dw, sigma), face_value(v, dn, up, dw, sigma));
        [flux * fu, flux * fv, 0.5 * flux * fu * fu, 0.5 * flux * fv * fv]
    });

    // New node velocities, and the KE the remap lost against a conservative
    // advection of KE with the same face values. The node mass before the sweep
    // follows from the one after it and the dual-face fluxes.
    let (mu, mv, ku, kv) = (&ws.mom_flux_u, &ws.mom_flux_v, &ws.ke_flux_u, &ws.ke_flux_v);
    let (ir, jr) = spans(dir, (0, na), (0, nc));
    par_fill3(g, &mut ws.node_u, &mut ws.node_v, &mut ws.ke_loss, ir, jr, |k, _, _| {
        let m_post = mpost[k];
        if m_post <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let m_pre = m_post - nf[k - du] + nf[k];
        let ((nu, lu), (nv, lv)) = (node_update(k, du, m_pre, m_post, u, mu, ku), node_update(k, du, m_pre, m_post, v, mv, kv));
        (nu, nv, lu + lv)
    });
    std::mem::swap(xvel, &mut ws.node_u);
    std::mem::swap(yvel, &mut ws.node_v);
    if ke_fix {
        heat_cells(g, &ws.node_mass_post, &ws.ke_loss, e1, &mut ws.heat);
    }
}

/// A node's KE loss per unit of its mass (J/kg); none for an empty node.
#[inline(always)]
fn specific_loss(mass: f64, loss: f64) -> f64 {
    if mass > 0.0 { loss / mass } else { 0.0 }
}

/// The MC-limited donor value of velocity component `w` on a dual face.
#[inline(always)]
fn face_value(w: &[f64], dn: usize, up: usize, dw: usize, sigma: f64) -> f64 {
    w[dn] + 0.5 * (1.0 - sigma) * mc_slope(w[up], w[dn], w[dw])
}

/// New velocity component of node `k` and the KE the sweep lost on it against a
/// conservative advection of KE with the same face values.
#[inline(always)]
fn node_update(k: usize, du: usize, m_pre: f64, m_post: f64, w: &[f64], mom: &[f64], ke: &[f64]) -> (f64, f64) {
    let new = (w[k] * m_pre + mom[k - du] - mom[k]) / m_post;
    let ke_conservative = 0.5 * m_pre * w[k] * w[k] + ke[k - du] - ke[k];
    (new, ke_conservative - 0.5 * m_post * new * new)
}

/// Shares each node's KE loss (J/m) among its four cells in proportion to their
/// mass, i.e. as the same specific heat L_n / (4 M_n) for each, so a nearly empty
/// cell next to a heavy node is not overheated. Where the discrete KE balance comes
/// out as a gain (an O(Δx²) mismatch in smooth flow), the heat is negative; it may
/// take at most half of a cell's internal energy, so cold gas (e = 0, as in Noh's
/// problem) never goes negative. Energy left unbalanced by that limit shows in the
/// run's reported energy drift.
fn heat_cells(g: &Grid, node_mass: &[f64], loss: &[f64], e1: &mut [f64], heat: &mut [f64]) {
    let s = g.stride();
    let (nx, ny) = (g.nx as isize - 1, g.ny as isize - 1);
    par_update2(g, e1, heat, (0, nx), (0, ny), |k, e| {
        let per_mass = |n: usize| specific_loss(node_mass[n], loss[n]);
        let de = 0.25 * ((per_mass(k) + per_mass(k + 1)) + (per_mass(k + s) + per_mass(k + s + 1)));
        let h = if de >= 0.0 || e <= 0.0 { de.max(0.0) } else { de.max(-0.5 * e) };
        (e + h, h)
    });
}
