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
use super::kernel::{Row, at4, commit, mc_slope, par_rows, pick};
use super::{Direction, Workspace};
use crate::grid::Grid;

/// What the sweep does with the kinetic energy its momentum remap dissipates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeFix {
    /// Nothing: the loss leaves the total energy.
    Off,
    /// Returned to the cells as heat (the DeBar fix).
    Heat,
    /// As `Heat`, and the specific heat per cell is kept in `ws.heat` for the
    /// materials of mixed cells.
    HeatAndRecord,
}

/// Advects both velocity components along `dir`; nodes below `void_mass` (kg/m)
/// return no heat.
#[allow(clippy::too_many_arguments)]
pub fn advec_mom(
    g: &Grid,
    dir: Direction,
    ke_fix: KeFix,
    void_mass: f64,
    rho1: &[f64],
    e1: &mut [f64],
    xvel: &mut Vec<f64>,
    yvel: &mut Vec<f64>,
    ws: &mut Workspace,
) {
    let s = g.stride();
    let d = dir.offset(g);
    let a = match dir {
        Direction::X => s as isize,
        Direction::Y => 1,
    };
    let (na, nc) = extents(g, dir);
    let (mf, post) = (&ws.mass_flux[..], &ws.post_vol[..]);

    let (ir, jr) = spans(dir, (-1, na + 1), (0, nc));
    let si = s as isize;
    par_rows(g, [&mut ws.node_mass_post], ir, jr, |r, [out]| {
        let (r_sw, r_se, r_nw, r_ne) = (r.at(rho1, -si - 1), r.at(rho1, -si), r.at(rho1, -1), r.at(rho1, 0));
        let (v_sw, v_se, v_nw, v_ne) = (r.at(post, -si - 1), r.at(post, -si), r.at(post, -1), r.at(post, 0));
        for c in 0..r.n {
            out[c] = 0.25 * ((r_sw[c] * v_sw[c] + r_se[c] * v_se[c]) + (r_nw[c] * v_nw[c] + r_ne[c] * v_ne[c]));
        }
    });
    let mpost = &ws.node_mass_post[..];
    let (u, v) = (&**xvel, &**yvel);

    // Both components' face values in one pass. The donor, upwind and downwind
    // nodes of a dual face are selected, not branched to, so the row loop has no
    // data-dependent jumps. Only the face values are stored: the momentum and KE
    // fluxes are their products with the dual-face mass flux, which the update
    // computes anyway (two arrays to write and read instead of four).
    let (ir, jr) = spans(dir, (-1, na), (0, nc));
    par_rows(g, [&mut ws.face_u, &mut ws.face_v], ir, jr, |r, [fu, fv]| {
        let flux = DualFlux::new(&r, mf, d, a);
        let (m0, m1) = (r.at(mpost, 0), r.at(mpost, d));
        let u_ = [r.at(u, -d), r.at(u, 0), r.at(u, d), r.at(u, 2 * d)];
        let v_ = [r.at(v, -d), r.at(v, 0), r.at(v, d), r.at(v, 2 * d)];
        for c in 0..r.n {
            let f = flux.out(c);
            let fwd = f >= 0.0;
            let m_dn = if fwd { m0[c] } else { m1[c] };
            let sigma = if m_dn > 0.0 { (f.abs() / m_dn).min(1.0) } else { 1.0 };
            fu[c] = upwind_face_value(fwd, u_[0][c], u_[1][c], u_[2][c], u_[3][c], sigma);
            fv[c] = upwind_face_value(fwd, v_[0][c], v_[1][c], v_[2][c], v_[3][c], sigma);
        }
    });

    // New node velocities, and the KE the remap lost against a conservative
    // advection of KE with the same face values. The node mass before the sweep
    // follows from the one after it and the dual-face fluxes.
    let (fu, fv) = (&ws.face_u[..], &ws.face_v[..]);
    let (ir, jr) = spans(dir, (0, na), (0, nc));
    par_rows(g, [&mut ws.node_u, &mut ws.node_v, &mut ws.ke_loss], ir, jr, |r, [nu, nv, kl]| {
        let (m_post, flux) = (r.at(mpost, 0), DualFlux::new(&r, mf, d, a));
        let (u0, fu_in, fu_out) = (r.at(u, 0), r.at(fu, -d), r.at(fu, 0));
        let (v0, fv_in, fv_out) = (r.at(v, 0), r.at(fv, -d), r.at(fv, 0));
        for c in 0..r.n {
            let mp = m_post[c];
            let (f_in, f_out) = (flux.inward(c), flux.out(c));
            let m_pre = mp - f_in + f_out;
            let (xu, lu) = node_update(m_pre, mp, u0[c], [f_in, f_out], [fu_in[c], fu_out[c]]);
            let (xv, lv) = node_update(m_pre, mp, v0[c], [f_in, f_out], [fv_in[c], fv_out[c]]);
            // Selects (`pick`), not branches, so that the loop vectorises.
            let empty = mp <= 0.0;
            nu[c] = pick(empty, 0.0, xu);
            nv[c] = pick(empty, 0.0, xv);
            // A void node's KE balance is round-off over almost no mass (module
            // `void_nodes`): none of it is returned as heat.
            kl[c] = pick(empty | (mp < void_mass), 0.0, lu + lv);
        }
    });
    commit(g, xvel, &mut ws.node_u, ir, jr);
    commit(g, yvel, &mut ws.node_v, ir, jr);
    match ke_fix {
        KeFix::Off => {}
        KeFix::Heat => heat_cells(g, &ws.node_mass_post, &ws.ke_loss, e1, None),
        KeFix::HeatAndRecord => heat_cells(g, &ws.node_mass_post, &ws.ke_loss, e1, Some(&mut ws.heat)),
    }
}

/// Mass fluxes through the two dual faces of each node of a row along the sweep
/// (offset `d`; `a` across it): the mean of the four cell-face mass fluxes of the
/// same sweep around the dual face. Computed where used, from six windows of the
/// cell-face fluxes, rather than stored: a whole array less to write and read
/// twice per sweep.
struct DualFlux<'a> {
    /// Cell-face fluxes at offsets −d−a, −d, −a, 0, d−a, d of each node.
    w: [&'a [f64]; 6],
}

impl<'a> DualFlux<'a> {
    #[inline(always)]
    fn new(r: &Row, mf: &'a [f64], d: isize, a: isize) -> Self {
        Self { w: [r.at(mf, -d - a), r.at(mf, -d), r.at(mf, -a), r.at(mf, 0), r.at(mf, d - a), r.at(mf, d)] }
    }
    /// Through the face between node k and node k + d.
    #[inline(always)]
    fn out(&self, c: usize) -> f64 {
        0.25 * ((self.w[2][c] + self.w[3][c]) + (self.w[4][c] + self.w[5][c]))
    }
    /// Through the face between node k − d and node k.
    #[inline(always)]
    fn inward(&self, c: usize) -> f64 {
        0.25 * ((self.w[0][c] + self.w[1][c]) + (self.w[2][c] + self.w[3][c]))
    }
}

/// A node's KE loss per unit of its mass (J/kg); none for an empty node.
#[inline(always)]
fn specific_loss(mass: f64, loss: f64) -> f64 {
    pick(mass > 0.0, loss / mass, 0.0)
}

/// The MC-limited donor value of a velocity component on a dual face, from the
/// four nodes behind and ahead of it (`w_m1, w_0 | w_1, w_2` along the sweep),
/// upwind of the flow direction `fwd`.
#[inline(always)]
fn upwind_face_value(fwd: bool, w_m1: f64, w_0: f64, w_1: f64, w_2: f64, sigma: f64) -> f64 {
    let (dn, up, dw) = if fwd { (w_0, w_m1, w_1) } else { (w_1, w_2, w_0) };
    dn + 0.5 * (1.0 - sigma) * mc_slope(up, dn, dw)
}

/// New velocity component of a node from its old value `w`, the mass fluxes
/// through its dual faces in and out (`f`) and the component's face values there
/// (`w_face`), and the KE the sweep lost on it against a conservative advection of
/// KE with the same face values: momentum flux f·w_f, KE flux ½ f·w_f².
#[inline(always)]
fn node_update(m_pre: f64, m_post: f64, w: f64, f: [f64; 2], w_face: [f64; 2]) -> (f64, f64) {
    let (mom_in, mom_out) = (f[0] * w_face[0], f[1] * w_face[1]);
    let (ke_in, ke_out) = (0.5 * f[0] * w_face[0] * w_face[0], 0.5 * f[1] * w_face[1] * w_face[1]);
    let new = (w * m_pre + mom_in - mom_out) / m_post;
    let ke_conservative = 0.5 * m_pre * w * w + ke_in - ke_out;
    (new, ke_conservative - 0.5 * m_post * new * new)
}

/// Shares each node's KE loss (J/m) among its four cells in proportion to their
/// mass, i.e. as the same specific heat L_n / (4 M_n) for each, so a nearly empty
/// cell next to a heavy node is not overheated. Where the discrete KE balance comes
/// out as a gain (an O(Δx²) mismatch in smooth flow), the heat is negative; it may
/// take at most half of a cell's internal energy, so cold gas (e = 0, as in Noh's
/// problem) never goes negative. Energy left unbalanced by that limit shows in the
/// run's reported energy drift.
fn heat_cells(g: &Grid, node_mass: &[f64], loss: &[f64], e1: &mut [f64], record: Option<&mut [f64]>) {
    let s = g.stride() as isize;
    let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
    match record {
        None => par_rows(g, [e1], all.0, all.1, |r, [e]| {
            let (m, l) = (r.cell_corners(node_mass, s), r.cell_corners(loss, s));
            for c in 0..r.n {
                e[c] += cell_heat(at4(&m, c), at4(&l, c), e[c]);
            }
        }),
        Some(h) => par_rows(g, [e1, h], all.0, all.1, |r, [e, h]| {
            let (m, l) = (r.cell_corners(node_mass, s), r.cell_corners(loss, s));
            for c in 0..r.n {
                h[c] = cell_heat(at4(&m, c), at4(&l, c), e[c]);
                e[c] += h[c];
            }
        }),
    }
}

/// The heat (J/kg) a cell of specific energy `e` takes from the KE losses of its
/// four nodes (masses `m`, losses `l`), limited as described at [`heat_cells`].
#[inline(always)]
fn cell_heat(m: [f64; 4], l: [f64; 4], e: f64) -> f64 {
    let de = 0.25 * ((specific_loss(m[0], l[0]) + specific_loss(m[1], l[1])) + (specific_loss(m[2], l[2]) + specific_loss(m[3], l[3])));
    pick((de >= 0.0) | (e <= 0.0), de.max(0.0), de.max(-0.5 * e))
}

impl super::Solver {
    /// Stage `advec_mom`: one remap sweep of node momentum along `dir`. Reads the
    /// remapped ρ¹, the sweep's mass fluxes and volumes, u¹. Writes u¹ with the wall
    /// conditions and its halos, and with the DeBar fix the heat into e¹ (per
    /// material too, the same specific heat for each) with its halos.
    pub(super) fn stage_advec_mom(&mut self, dir: Direction) {
        let (s, ws, bc) = (&mut self.state, &mut self.ws, &self.bc);
        let g = &s.grid;
        let ke_fix = match (self.params.remap_ke_fix, self.materials.is_some()) {
            (false, _) => KeFix::Off,
            (true, false) => KeFix::Heat,
            (true, true) => KeFix::HeatAndRecord,
        };
        advec_mom(g, dir, ke_fix, self.void_node_mass, &s.density1, &mut s.energy1, &mut s.xvel1, &mut s.yvel1, ws);
        if ke_fix == KeFix::HeatAndRecord {
            let m = self.materials.as_mut().expect("per-material state");
            for (e, vf) in m.e1.iter_mut().zip(&m.vf1) {
                par_rows(g, [e], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [e]| {
                    let (vf, heat) = (r.at(vf, 0), r.at(&ws.heat, 0));
                    for c in 0..r.n {
                        e[c] = if vf[c] > 0.0 { e[c] + heat[c] } else { e[c] };
                    }
                });
                bc.fill_cells(g, e);
            }
        }
        if ke_fix != KeFix::Off {
            bc.fill_cells(g, &mut s.energy1);
        }
        super::node_boundaries(g, bc, &mut s.xvel1, &mut s.yvel1);
    }
}
