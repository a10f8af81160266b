//! Stage `timestep`: the CFL limit with the viscous bound (docs/physics.md §1.7).
//!
//! Per cell, Δt ≤ C · min(Δx/(|u| + s), Δy/(|v| + s)), s = Q + √(Q² + c²),
//! Q = c1 c + c2 L |min(0, ∇·u)| (Benson 1992), |u|, |v| the largest node speeds of
//! the cell. The cycle then applies the growth cap and the end-time clip.

use super::kernel::{Row, at4};
use super::viscosity::corner_divergence;
use crate::grid::Grid;
use rayon::prelude::*;

/// Cells per chunk of a row in [`cfl_limit`].
const CHUNK: usize = 64;

/// The smallest stable time step over interior cells and the cell that sets it.
pub fn cfl_limit(g: &Grid, cfl: f64, c1: f64, c2: f64, c: &[f64], u: &[f64], v: &[f64]) -> (f64, (isize, isize)) {
    let l = (g.dx * g.dy).sqrt();
    let s = g.stride() as isize;
    let best = (0..g.ny as isize)
        .into_par_iter()
        .map(|j| {
            let mut best = (f64::INFINITY, (0isize, j));
            let r = Row { start: g.idx(0, j), n: g.nx, j, i0: 0 };
            let (uc, vc, cs) = (r.cell_corners(u, s), r.cell_corners(v, s), r.at(c, 0));
            // In chunks: the limits of a chunk first (a loop without branches, which the
            // compiler vectorises, divisions and square roots included), then the scan.
            let mut dt = [0.0; CHUNK];
            for start in (0..r.n).step_by(CHUNK) {
                let n = CHUNK.min(r.n - start);
                let (uc, vc, cs) = (uc.map(|a| &a[start..start + n]), vc.map(|a| &a[start..start + n]), &cs[start..start + n]);
                for (k, dt) in dt[..n].iter_mut().enumerate() {
                    let [ull, ulr, uul, uur] = at4(&uc, k);
                    let [vll, vlr, vul, vur] = at4(&vc, k);
                    let umax = ull.abs().max(ulr.abs()).max(uul.abs()).max(uur.abs());
                    let vmax = vll.abs().max(vlr.abs()).max(vul.abs()).max(vur.abs());
                    let q = c1 * cs[k] + c2 * l * (-corner_divergence(g, at4(&uc, k), at4(&vc, k))).max(0.0);
                    let sig = q + (q * q + cs[k] * cs[k]).sqrt();
                    *dt = cfl * (g.dx / (umax + sig)).min(g.dy / (vmax + sig));
                }
                for (k, &dt) in dt[..n].iter().enumerate() {
                    let i = (start + k) as isize;
                    // A non-finite state gives a NaN limit: keep it (and its cell), so
                    // the cycle stops with an error instead of stepping over it.
                    if dt.is_nan() {
                        return (f64::NAN, (i, j));
                    }
                    if dt < best.0 {
                        best = (dt, (i, j));
                    }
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

impl super::Solver {
    /// The CFL limit of the derived fields (c, u⁰) and its cell.
    pub(super) fn cfl_limit(&self) -> (f64, (isize, isize)) {
        let (s, p) = (&self.state, &self.params);
        cfl_limit(&s.grid, p.cfl, p.viscosity_linear, p.viscosity_quadratic, &s.soundspeed, &s.xvel0, &s.yvel0)
    }

    /// Stage `timestep`. Reads c and u⁰. Chooses the step (CFL limit, growth cap,
    /// dt_max, the clip to the cycle's end) into the cycle context; a non-finite
    /// state or a step below the floor stops the cycle here, before anything moved.
    pub(super) fn stage_timestep(&mut self, cx: &mut super::CycleContext) -> Result<(), super::SolverError> {
        use super::SolverError;
        let (limit, cell) = self.cfl_limit();
        let (time, cycle) = (self.state.time, self.state.cycle);
        if !limit.is_finite() && limit != f64::INFINITY || limit.is_nan() {
            return Err(SolverError::NonFinite { cell, time, cycle });
        }
        let dt = self.choose_dt(limit, cx.t_stop);
        if !dt.is_finite() {
            return Err(SolverError::NonFinite { cell, time, cycle });
        }
        if self.first_dt.is_none() {
            // The reference of the relative floor: the first step, unclipped by t_stop.
            self.first_dt = Some(self.choose_dt(limit, f64::INFINITY));
        }
        let floor = self.dt_floor();
        if dt < floor && dt < cx.t_stop - time {
            return Err(SolverError::TimestepCollapse { dt, floor, first_dt: self.first_dt, cell, time, cycle });
        }
        (cx.dt, cx.limiting_cell) = (dt, cell);
        Ok(())
    }
}
