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

/// The stable step of one cell from its corner velocities and sound speed.
#[inline(always)]
fn cell_limit(g: &Grid, (cfl, c1, c2, l): (f64, f64, f64, f64), uc: [f64; 4], vc: [f64; 4], c: f64) -> f64 {
    let [ull, ulr, uul, uur] = uc;
    let [vll, vlr, vul, vur] = vc;
    let umax = ull.abs().max(ulr.abs()).max(uul.abs()).max(uur.abs());
    let vmax = vll.abs().max(vlr.abs()).max(vul.abs()).max(vur.abs());
    let q = c1 * c + c2 * l * (-corner_divergence(g, uc, vc)).max(0.0);
    let sig = q + (q * q + c * c).sqrt();
    cfl * (g.dx / (umax + sig)).min(g.dy / (vmax + sig))
}

/// A step (s) and the cell that sets it.
type Limit = (f64, (isize, isize));

/// The least of a row's limits `dt` (cells from column 0) and its cell: the first
/// NaN if there is one (a non-finite state stops the cycle there), else the first
/// smallest value.
fn row_best(dt: &[f64], first: isize, j: isize, mut best: Limit) -> Result<Limit, Limit> {
    for (k, &dt) in dt.iter().enumerate() {
        let i = first + k as isize;
        if dt.is_nan() {
            return Err((f64::NAN, (i, j)));
        }
        if dt < best.0 {
            best = (dt, (i, j));
        }
    }
    Ok(best)
}

/// The better of two rows' results: a NaN first (the lowest row, then column),
/// else the smaller step, ties to the lowest row, then column.
fn better(a: Limit, b: Limit) -> Limit {
    let first = |x: &Limit, y: &Limit| (x.1.1, x.1.0) < (y.1.1, y.1.0);
    match (a.0.is_nan(), b.0.is_nan()) {
        (true, true) => {
            if first(&b, &a) {
                b
            } else {
                a
            }
        }
        (true, false) => a,
        (false, true) => b,
        _ => {
            if b.0 < a.0 || (b.0 == a.0 && first(&b, &a)) {
                b
            } else {
                a
            }
        }
    }
}

/// The smallest stable time step over interior cells and the cell that sets it.
/// With `limits` (a cell array), every cell's limit is kept there and only the
/// cycle's window is computed afresh: the other cells are quiet, their limits as
/// they were (stage `window`).
#[allow(clippy::too_many_arguments)]
pub fn cfl_limit(g: &Grid, cfl: f64, c1: f64, c2: f64, c: &[f64], u: &[f64], v: &[f64], limits: Option<&mut [f64]>) -> Limit {
    let k = (cfl, c1, c2, (g.dx * g.dy).sqrt());
    let s = g.stride() as isize;
    let full = Row { start: 0, n: g.nx, j: 0, i0: 0 };
    match limits {
        None => (0..g.ny as isize)
            .into_par_iter()
            .map(|j| {
                let r = Row { start: g.idx(0, j), j, ..full };
                let (uc, vc, cs) = (r.cell_corners(u, s), r.cell_corners(v, s), r.at(c, 0));
                // In chunks: the limits of a chunk first (a loop without branches, which the
                // compiler vectorises, divisions and square roots included), then the scan.
                let mut dt = [0.0; CHUNK];
                let mut best = (f64::INFINITY, (0isize, j));
                for start in (0..r.n).step_by(CHUNK) {
                    let n = CHUNK.min(r.n - start);
                    let (uc, vc, cs) = (uc.map(|a| &a[start..start + n]), vc.map(|a| &a[start..start + n]), &cs[start..start + n]);
                    for (i, dt) in dt[..n].iter_mut().enumerate() {
                        *dt = cell_limit(g, k, at4(&uc, i), at4(&vc, i), cs[i]);
                    }
                    match row_best(&dt[..n], start as isize, j, best) {
                        Ok(b) => best = b,
                        Err(nan) => return nan,
                    }
                }
                best
            })
            .reduce(|| (f64::INFINITY, (0, 0)), better),
        Some(limits) => {
            super::kernel::par_rows(g, [&mut *limits], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [dt]| {
                let (uc, vc, cs) = (r.cell_corners(u, s), r.cell_corners(v, s), r.at(c, 0));
                for (i, dt) in dt.iter_mut().enumerate() {
                    *dt = cell_limit(g, k, at4(&uc, i), at4(&vc, i), cs[i]);
                }
            });
            let limits = &*limits;
            (0..g.ny as isize)
                .into_par_iter()
                .map(|j| row_best(&limits[g.idx(0, j)..][..g.nx], 0, j, (f64::INFINITY, (0, j))).unwrap_or_else(|nan| nan))
                .reduce(|| (f64::INFINITY, (0, 0)), better)
        }
    }
}

impl super::Solver {
    /// The CFL limit of the derived fields (c, u⁰) and its cell.
    pub(super) fn cfl_limit(&mut self) -> (f64, (isize, isize)) {
        let (s, p) = (&self.state, &self.params);
        let limits = if p.skip_quiescent {
            self.ws.dt_limit.resize(s.grid.len(), 0.0);
            Some(&mut self.ws.dt_limit[..])
        } else {
            None
        };
        cfl_limit(&s.grid, p.cfl, p.viscosity_linear, p.viscosity_quadratic, &s.soundspeed, &s.xvel0, &s.yvel0, limits)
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
