//! Stage `accelerate`: node velocities from the corner forces of −(P + q) I
//! (docs/physics.md §1.4). A rectangle under pressure P pushes each of its corners
//! outwards with (Δy/2, Δx/2)·P; a node gathers the forces of its four cells, so
//! the loop is race-free. The nodal mass is a quarter of each cell's mass.

use super::kernel::{par_rows, pick};
use super::materials::BLOCK;
use crate::grid::Grid;

/// u¹ = u⁰ + Δt F / M on nodes `0..=nx × 0..=ny`; `kh` adds anti-hourglass forces.
#[allow(clippy::too_many_arguments)]
pub fn accelerate(g: &Grid, dt: f64, rho0: &[f64], p: &[f64], q: &[f64], kh: Option<(&[f64], &[f64])>, u0: &[f64], v0: &[f64], u1: &mut [f64], v1: &mut [f64]) {
    let s = g.stride();
    let vol = g.cell_volume();
    let (hx, hy) = (0.5 * g.dy, 0.5 * g.dx);
    let si = s as isize;
    par_rows(g, [u1, v1], (0, g.nx as isize), (0, g.ny as isize), |r, [u_new, v_new]| {
        let (rc, pc, qc) = (r.node_cells(rho0, si), r.node_cells(p, si), r.node_cells(q, si));
        let khc = kh.map(|(kx, ky)| (r.node_cells(kx, si), r.node_cells(ky, si)));
        let (u_old, v_old) = (r.at(u0, 0), r.at(v0, 0));
        for c in 0..r.n {
            let [sw, se, nw, ne] = [0, 1, 2, 3];
            let m = 0.25 * vol * ((rc[sw][c] + rc[se][c]) + (rc[nw][c] + rc[ne][c]));
            let ps = |n: usize| pc[n][c] + qc[n][c];
            let mut fx = hx * ((ps(sw) + ps(nw)) - (ps(se) + ps(ne)));
            let mut fy = hy * ((ps(sw) + ps(se)) - (ps(nw) + ps(ne)));
            if let Some((kx, ky)) = &khc {
                // Node is ll (Γ=+1) of ne, lr (−1) of nw, ur (+1) of sw, ul (−1) of se.
                fx += (kx[nw][c] + kx[se][c]) - (kx[ne][c] + kx[sw][c]);
                fy += (ky[nw][c] + ky[se][c]) - (ky[ne][c] + ky[sw][c]);
            }
            // Selects, not a branch: the loop then vectorises.
            let moving = m > 0.0;
            (u_new[c], v_new[c]) = (pick(moving, u_old[c] + dt * fx / m, 0.0), pick(moving, v_old[c] + dt * fy / m, 0.0));
        }
    });
}

/// As [`accelerate`], with the deviatoric stress s of each cell added to the corner
/// forces: F_k,i = −σ_ij ∂A/∂x_k,j with σ = −(P + q) I + s (docs/physics.md §1.4), which
/// on a rectangle adds (s_xx Δy ± s_xy Δx)/2 terms at each corner.
#[allow(clippy::too_many_arguments)]
pub fn accelerate_deviatoric(
    g: &Grid,
    dt: f64,
    rho0: &[f64],
    p: &[f64],
    q: &[f64],
    kh: Option<(&[f64], &[f64])>,
    dev: Option<(&[f64], &[f64], &[f64])>,
    u0: &[f64],
    v0: &[f64],
    u1: &mut [f64],
    v1: &mut [f64],
) {
    let Some((sxx, syy, sxy)) = dev else {
        return accelerate(g, dt, rho0, p, q, kh, u0, v0, u1, v1);
    };
    let si = g.stride() as isize;
    let vol = g.cell_volume();
    let (hx, hy) = (0.5 * g.dy, 0.5 * g.dx);
    par_rows(g, [u1, v1], (0, g.nx as isize), (0, g.ny as isize), |r, [u_new, v_new]| {
        let (rc, pc, qc) = (r.node_cells(rho0, si), r.node_cells(p, si), r.node_cells(q, si));
        let (xx, yy, xy) = (r.node_cells(sxx, si), r.node_cells(syy, si), r.node_cells(sxy, si));
        let khc = kh.map(|(kx, ky)| (r.node_cells(kx, si), r.node_cells(ky, si)));
        let (u_old, v_old) = (r.at(u0, 0), r.at(v0, 0));
        // In blocks through local buffers, which no input can alias: the loop then
        // vectorises without run-time overlap checks.
        let (mut ub, mut vb) = ([0.0; BLOCK], [0.0; BLOCK]);
        for start in (0..r.n).step_by(BLOCK) {
            let len = BLOCK.min(r.n - start);
            let (ub, vb) = (&mut ub[..len], &mut vb[..len]);
            for i in 0..len {
                let c = start + i;
                let [sw, se, nw, ne] = [0, 1, 2, 3];
                let m = 0.25 * vol * ((rc[sw][c] + rc[se][c]) + (rc[nw][c] + rc[ne][c]));
                // σ_xx = −(P + q) + s_xx, σ_yy = −(P + q) + s_yy, σ_xy = s_xy.
                let sx = |n: usize| xx[n][c] - (pc[n][c] + qc[n][c]);
                let sy = |n: usize| yy[n][c] - (pc[n][c] + qc[n][c]);
                let mut fx = hx * ((sx(ne) + sx(se)) - (sx(nw) + sx(sw))) + hy * ((xy[ne][c] + xy[nw][c]) - (xy[sw][c] + xy[se][c]));
                let mut fy = hy * ((sy(ne) + sy(nw)) - (sy(sw) + sy(se))) + hx * ((xy[ne][c] + xy[se][c]) - (xy[nw][c] + xy[sw][c]));
                if let Some((kx, ky)) = &khc {
                    fx += (kx[nw][c] + kx[se][c]) - (kx[ne][c] + kx[sw][c]);
                    fy += (ky[nw][c] + ky[se][c]) - (ky[ne][c] + ky[sw][c]);
                }
                let moving = m > 0.0;
                (ub[i], vb[i]) = (pick(moving, u_old[c] + dt * fx / m, 0.0), pick(moving, v_old[c] + dt * fy / m, 0.0));
            }
            u_new[start..][..len].copy_from_slice(ub);
            v_new[start..][..len].copy_from_slice(vb);
        }
    });
}

impl super::Solver {
    /// Stage `accelerate`. Reads ρ⁰, P, q, u⁰, the deviatoric stress and κh where
    /// they exist. Writes u¹ with the wall conditions and its halos.
    pub(super) fn stage_accelerate(&mut self, cx: &super::CycleContext) {
        let (s, ws) = (&mut self.state, &self.ws);
        let g = &s.grid;
        let kh = (self.params.hourglass > 0.0).then(|| (&ws.kh_x[..], &ws.kh_y[..]));
        let dev = self.materials.as_ref().and_then(|m| m.stress.as_ref()).map(|t| (&t.sxx[..], &t.syy[..], &t.sxy[..]));
        accelerate_deviatoric(g, cx.dt, &s.density0, &s.pressure, &s.viscosity, kh, dev, &s.xvel0, &s.yvel0, &mut s.xvel1, &mut s.yvel1);
        super::node_boundaries(g, &self.bc, &mut s.xvel1, &mut s.yvel1);
    }
}
