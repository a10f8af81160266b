//! Stage `advec_cell`: one directional sweep of the remap of cell mass and internal
//! energy back to the fixed grid (PHYSICS.md §1.6), donor-cell fluxes with a
//! superbee-limited slope (Roe 1985), second order in smooth flow; its compression
//! keeps contacts sharp (the L1 error of a shock tube is dominated by the contact).
//!
//! The two sweeps of a cycle share the Lagrangian volumes: the first sweep starts
//! from V + ΣδV (the Lagrangian cell) and ends at V + δV of the other direction;
//! the second ends at V, the fixed cell. Mass fluxes are antisymmetric face values,
//! so mass is conserved to round-off.

use super::kernel::{Span, par_fill, par_fill2, superbee_slope};
use super::{Direction, Workspace};
use crate::grid::{GHOST, Grid};

/// (i, j) ranges for an (along, across) range pair in sweep direction `dir`.
pub fn spans(dir: Direction, along: Span, across: Span) -> (Span, Span) {
    match dir {
        Direction::X => (along, across),
        Direction::Y => (across, along),
    }
}

/// Cells along and across the sweep.
pub fn extents(g: &Grid, dir: Direction) -> (isize, isize) {
    match dir {
        Direction::X => (g.nx as isize, g.ny as isize),
        Direction::Y => (g.ny as isize, g.nx as isize),
    }
}

/// Volumes of every padded cell before and after this sweep (into `ws.pre_vol`,
/// `ws.post_vol`).
pub fn sweep_volumes(g: &Grid, dir: Direction, first: bool, ws: &mut Workspace) {
    let s = g.stride();
    let vol = g.cell_volume();
    let gi = GHOST as isize;
    let (fx, fy) = (&ws.vol_flux_x, &ws.vol_flux_y);
    let (all_i, all_j) = ((-gi, g.nx as isize + gi - 1), (-gi, g.ny as isize + gi - 1));
    par_fill2(g, &mut ws.pre_vol, &mut ws.post_vol, all_i, all_j, |k, _, _| {
        let dfx = fx[k + 1] - fx[k];
        let dfy = fy[k + s] - fy[k];
        let dalong = match dir {
            Direction::X => dfx,
            Direction::Y => dfy,
        };
        if first {
            let pre = vol + dfx + dfy;
            (pre, pre - dalong)
        } else {
            (vol + dalong, vol)
        }
    });
}

/// (donor, upwind, downwind) cells of face `f` for a flux of sign `flux`.
#[inline(always)]
pub fn donor_cells(f: usize, flux: f64, d: isize) -> (usize, usize, usize) {
    let f = f as isize;
    if flux > 0.0 { ((f - d) as usize, (f - 2 * d) as usize, f as usize) } else { (f as usize, (f + d) as usize, (f - d) as usize) }
}

/// One sweep: updates `rho1`, `e1` on interior cells and leaves in `ws` the face
/// mass fluxes and post-sweep volumes that the momentum sweep needs.
pub fn advec_cell(g: &Grid, dir: Direction, first: bool, rho1: &mut Vec<f64>, e1: &mut Vec<f64>, ws: &mut Workspace) {
    let d = dir.offset(g);
    let (na, nc) = extents(g, dir);
    sweep_volumes(g, dir, first, ws);
    let along_flux = match dir {
        Direction::X => &ws.vol_flux_x,
        Direction::Y => &ws.vol_flux_y,
    };
    let pre = &ws.pre_vol;
    let (rho, e) = (&*rho1, &*e1);
    let donor = |f: usize, flux: f64| donor_cells(f, flux, d);

    // Mass fluxes on faces one past the domain in both directions (the momentum
    // sweep averages them onto the dual faces of boundary nodes).
    let (ir, jr) = spans(dir, (-1, na + 1), (-1, nc));
    par_fill(g, &mut ws.mass_flux, ir, jr, |k, _, _| {
        let flux = along_flux[k];
        let (dn, up, dw) = donor(k, flux);
        let sigma = flux.abs() / pre[dn];
        flux * (rho[dn] + 0.5 * (1.0 - sigma) * superbee_slope(rho[up], rho[dn], rho[dw]))
    });
    let mf = &ws.mass_flux;
    let (ir, jr) = spans(dir, (0, na), (0, nc - 1));
    par_fill(g, &mut ws.ener_flux, ir, jr, |k, _, _| {
        let (dn, up, dw) = donor(k, along_flux[k]);
        let m = rho[dn] * pre[dn];
        let sigma = if m > 0.0 { (mf[k].abs() / m).min(1.0) } else { 0.0 };
        mf[k] * (e[dn] + 0.5 * (1.0 - sigma) * superbee_slope(e[up], e[dn], e[dw]))
    });

    let (ef, post) = (&ws.ener_flux, &ws.post_vol);
    let du = d as usize;
    let (ir, jr) = spans(dir, (0, na - 1), (0, nc - 1));
    par_fill2(g, &mut ws.cell_a, &mut ws.cell_b, ir, jr, |k, _, _| {
        let pre_mass = rho[k] * pre[k];
        let post_mass = pre_mass + mf[k] - mf[k + du];
        let post_energy = (e[k] * pre_mass + ef[k] - ef[k + du]) / post_mass;
        (post_mass / post[k], post_energy)
    });
    std::mem::swap(rho1, &mut ws.cell_a);
    std::mem::swap(e1, &mut ws.cell_b);
}
