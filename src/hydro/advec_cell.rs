//! Stage `advec_cell`: one directional sweep of the remap of cell mass and internal
//! energy back to the fixed grid (docs/physics.md §1.6), donor-cell fluxes with a
//! superbee-limited slope (Roe 1985), second order in smooth flow; its compression
//! keeps contacts sharp (the L1 error of a shock tube is dominated by the contact).
//!
//! The two sweeps of a cycle share the Lagrangian volumes: the first sweep starts
//! from V + ΣδV (the Lagrangian cell) and ends at V + δV of the other direction;
//! the second ends at V, the fixed cell. Mass fluxes are antisymmetric face values,
//! so mass is conserved to round-off.

use super::kernel::{Span, commit, par_rows, superbee_slope};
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
    let s = g.stride() as isize;
    let vol = g.cell_volume();
    let gi = GHOST as isize;
    let (fx, fy) = (&ws.vol_flux_x[..], &ws.vol_flux_y[..]);
    let (all_i, all_j) = ((-gi, g.nx as isize + gi - 1), (-gi, g.ny as isize + gi - 1));
    par_rows(g, [&mut ws.pre_vol, &mut ws.post_vol], all_i, all_j, |r, [pre, post]| {
        let (fx0, fx1, fy0, fy1) = (r.at(fx, 0), r.at(fx, 1), r.at(fy, 0), r.at(fy, s));
        for c in 0..r.n {
            let dfx = fx1[c] - fx0[c];
            let dfy = fy1[c] - fy0[c];
            let dalong = match dir {
                Direction::X => dfx,
                Direction::Y => dfy,
            };
            (pre[c], post[c]) = if first {
                let p = vol + dfx + dfy;
                (p, p - dalong)
            } else {
                (vol + dalong, vol)
            };
        }
    });
}

/// Donor, upwind and downwind values of a face from the four cells around it
/// (`w_m2, w_m1 | w_0, w_1` along the sweep, the face between `w_m1` and `w_0`),
/// for a flux along the sweep (`fwd`) or against it. Selected, not branched to.
#[inline(always)]
pub fn upwind_cells(fwd: bool, w_m2: f64, w_m1: f64, w_0: f64, w_1: f64) -> (f64, f64, f64) {
    if fwd { (w_m1, w_m2, w_0) } else { (w_0, w_1, w_m1) }
}

/// One sweep: updates `rho1`, `e1` on interior cells and leaves in `ws` the face
/// mass fluxes and post-sweep volumes that the momentum sweep needs.
pub fn advec_cell(g: &Grid, dir: Direction, first: bool, rho1: &mut Vec<f64>, e1: &mut Vec<f64>, ws: &mut Workspace) {
    let d = dir.offset(g);
    let (na, nc) = extents(g, dir);
    sweep_volumes(g, dir, first, ws);
    let along_flux = match dir {
        Direction::X => &ws.vol_flux_x[..],
        Direction::Y => &ws.vol_flux_y[..],
    };
    let pre = &ws.pre_vol[..];
    let (rho, e) = (&rho1[..], &e1[..]);

    // Mass fluxes on faces one past the domain in both directions (the momentum
    // sweep averages them onto the dual faces of boundary nodes).
    let (ir, jr) = spans(dir, (-1, na + 1), (-1, nc));
    par_rows(g, [&mut ws.mass_flux], ir, jr, |r, [out]| {
        let flux = r.at(along_flux, 0);
        let (p_m1, p_0) = (r.at(pre, -d), r.at(pre, 0));
        let w = r.face_stencil(rho, d);
        for c in 0..r.n {
            let f = flux[c];
            let fwd = f > 0.0;
            let (dn, up, dw) = upwind_cells(fwd, w[0][c], w[1][c], w[2][c], w[3][c]);
            let sigma = f.abs() / if fwd { p_m1[c] } else { p_0[c] };
            out[c] = f * (dn + 0.5 * (1.0 - sigma) * superbee_slope(up, dn, dw));
        }
    });
    let mf = &ws.mass_flux[..];
    let (ir, jr) = spans(dir, (0, na), (0, nc - 1));
    par_rows(g, [&mut ws.ener_flux], ir, jr, |r, [out]| {
        let (flux, m) = (r.at(along_flux, 0), r.at(mf, 0));
        let (p_m1, p_0, r_m1, r_0) = (r.at(pre, -d), r.at(pre, 0), r.at(rho, -d), r.at(rho, 0));
        let w = r.face_stencil(e, d);
        for c in 0..r.n {
            let fwd = flux[c] > 0.0;
            let (dn, up, dw) = upwind_cells(fwd, w[0][c], w[1][c], w[2][c], w[3][c]);
            let donor_mass = if fwd { r_m1[c] * p_m1[c] } else { r_0[c] * p_0[c] };
            let sigma = if donor_mass > 0.0 { (m[c].abs() / donor_mass).min(1.0) } else { 0.0 };
            out[c] = m[c] * (dn + 0.5 * (1.0 - sigma) * superbee_slope(up, dn, dw));
        }
    });

    let (ef, post) = (&ws.ener_flux[..], &ws.post_vol[..]);
    let (ir, jr) = spans(dir, (0, na - 1), (0, nc - 1));
    par_rows(g, [&mut ws.cell_a, &mut ws.cell_b], ir, jr, |r, [rho_new, e_new]| {
        let (r0, e0, p0, v1) = (r.at(rho, 0), r.at(e, 0), r.at(pre, 0), r.at(post, 0));
        let (m_in, m_out, e_in, e_out) = (r.at(mf, 0), r.at(mf, d), r.at(ef, 0), r.at(ef, d));
        for c in 0..r.n {
            let pre_mass = r0[c] * p0[c];
            let post_mass = pre_mass + m_in[c] - m_out[c];
            let post_energy = (e0[c] * pre_mass + e_in[c] - e_out[c]) / post_mass;
            rho_new[c] = post_mass / v1[c];
            e_new[c] = post_energy;
        }
    });
    commit(g, rho1, &mut ws.cell_a, ir, jr);
    commit(g, e1, &mut ws.cell_b, ir, jr);
}

impl super::Solver {
    /// Stages `advec_cell` and `advec_materials`: one remap sweep of the cells along
    /// `dir` (`first`: the cycle's first sweep). Reads ρ¹, e¹, the volume fluxes (per
    /// material the level-1 state, the interfaces, the stress). Writes ρ¹, e¹ (per
    /// material f¹, ρ¹, e¹, α¹, ε_v¹, the stress) with their halos, the sweep's mass
    /// fluxes and volumes, and the mass that left through the boundary.
    pub(super) fn stage_advec_cells(&mut self, dir: Direction, first: bool) {
        let exact = self.exact_window();
        let (s, ws, bc) = (&mut self.state, &mut self.ws, &self.bc);
        let g = &s.grid;
        match self.materials.as_mut() {
            None => advec_cell(g, dir, first, &mut s.density1, &mut s.energy1, ws),
            Some(m) => {
                m.cell_strain_before_sweep(g, dir);
                super::advec_materials::advec_materials(g, dir, first, m, ws, &mut s.density1, &mut s.energy1);
                for a in m.vf1.iter_mut().chain(m.rho1.iter_mut()).chain(m.e1.iter_mut()) {
                    bc.fill_cells(g, a);
                }
                for a in m.alpha1.iter_mut().chain(m.epsv1.iter_mut()).filter(|a| !a.is_empty()) {
                    bc.fill_cells(g, a);
                }
                if !m.cell_strain1.is_empty() {
                    m.advect_cell_strain(g, dir, &ws.pre_vol, &ws.post_vol, &s.density1);
                    bc.fill_cells(g, &mut m.cell_strain1);
                }
                if let Some(t) = m.stress.as_mut() {
                    t.advect(g, dir.offset(g), &ws.mass_flux, &s.density1, &ws.post_vol);
                    for a in t.fields_mut() {
                        bc.fill_cells(g, a);
                    }
                }
            }
        }
        self.mass_outflow += super::diagnostics::boundary_mass_outflow(g, dir, &ws.mass_flux, exact);
        bc.fill_cells(g, &mut s.density1);
        bc.fill_cells(g, &mut s.energy1);
    }
}
