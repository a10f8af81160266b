//! Stage `diagnostics`: conserved totals per unit depth — mass (kg/m), momentum
//! (kg/s), internal and kinetic energy (J/m). Node masses count interior cells only,
//! so a wall node carries half a dual cell and totals are not double counted.
//! Sums are ordered by rows, so they are the same bits for any thread count.

use super::Direction;
use super::kernel::ordered_sum;
use crate::grid::{Cells, Grid};

/// Totals at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Totals {
    pub mass: f64,
    pub momentum_x: f64,
    pub momentum_y: f64,
    pub internal_energy: f64,
    pub kinetic_energy: f64,
}

impl Totals {
    pub fn total_energy(&self) -> f64 {
        self.internal_energy + self.kinetic_energy
    }
}

/// Mass and internal energy of the cells.
pub fn cell_totals(g: &Grid, rho: &[f64], e: &[f64]) -> (f64, f64) {
    let vol = g.cell_volume();
    let [m, ie] = ordered_sum(g, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |k, _, _| [rho[k] * vol, rho[k] * e[k] * vol]);
    (m, ie)
}

/// Momentum and kinetic energy of the nodes, node masses from `rho`.
pub fn node_totals(g: &Grid, rho: &[f64], u: &[f64], v: &[f64]) -> (f64, f64, f64) {
    node_sums(g, rho, u, v, (0, g.nx as isize), (0, g.ny as isize))
}

/// [`node_totals`] over the nodes `ir × jr`.
fn node_sums(g: &Grid, rho: &[f64], u: &[f64], v: &[f64], ir: (isize, isize), jr: (isize, isize)) -> (f64, f64, f64) {
    let s = g.stride();
    let (nx, ny) = (g.nx as isize, g.ny as isize);
    let q = 0.25 * g.cell_volume();
    let [px, py, ke] = ordered_sum(g, ir, jr, |k, i, j| {
        let (w, e, so, n) = (i > 0, i < nx, j > 0, j < ny);
        let mut m = 0.0;
        if w && so {
            m += rho[k - s - 1];
        }
        if e && so {
            m += rho[k - s];
        }
        if w && n {
            m += rho[k - 1];
        }
        if e && n {
            m += rho[k];
        }
        m *= q;
        [m * u[k], m * v[k], 0.5 * m * (u[k] * u[k] + v[k] * v[k])]
    });
    (px, py, ke)
}

/// Node kinetic energy (J/m) as [`node_totals`] sums it, over the node box `exact`
/// only (None: all nodes): the same bits when every node outside it is at rest, since
/// each of their terms is then +0.
pub fn node_kinetic_energy(g: &Grid, rho: &[f64], u: &[f64], v: &[f64], exact: Option<Cells>) -> f64 {
    match exact {
        None => node_totals(g, rho, u, v).2,
        Some(((i0, i1), (j0, j1))) => node_sums(g, rho, u, v, (i0, i1 + 1), (j0, j1 + 1)).2,
    }
}

/// All totals of a state.
pub fn totals(g: &Grid, rho: &[f64], e: &[f64], u: &[f64], v: &[f64]) -> Totals {
    let (mass, internal_energy) = cell_totals(g, rho, e);
    let (momentum_x, momentum_y, kinetic_energy) = node_totals(g, rho, u, v);
    Totals { mass, momentum_x, momentum_y, internal_energy, kinetic_energy }
}

/// Mass (kg/m) that one remap sweep along `dir` carried out of the domain through
/// its two boundary faces, from the sweep's face mass fluxes `mass_flux` (kg/m at
/// the low face of each cell, positive along +x / +y): the high-side face flux minus
/// the low-side one, summed in row order. Walls carry none and periodic sides cancel,
/// so the interior mass changes by exactly minus this. With `exact` (the cycle's
/// exact window) only its faces count: the others are quiet and carry +0 or −0, which
/// leave the sum as it is.
pub fn boundary_mass_outflow(g: &Grid, dir: Direction, mass_flux: &[f64], exact: Option<Cells>) -> f64 {
    let (along, across) = match dir {
        Direction::X => (g.nx as isize, g.ny as isize),
        Direction::Y => (g.ny as isize, g.nx as isize),
    };
    let face = |a: isize, c: isize| match dir {
        Direction::X => mass_flux[g.c(a, c)],
        Direction::Y => mass_flux[g.c(c, a)],
    };
    let Some(((i0, i1), (j0, j1))) = exact else {
        return (0..across).map(|c| face(along, c) - face(0, c)).sum();
    };
    let ((a0, a1), (c0, c1)) = match dir {
        Direction::X => ((i0, i1), (j0, j1)),
        Direction::Y => ((j0, j1), (i0, i1)),
    };
    let (low, high) = (a0 == 0, a1 == along - 1);
    (c0..=c1).map(|c| pick_face(high, face(along, c)) - pick_face(low, face(0, c))).sum()
}

/// A boundary face's flux, or +0 where the window does not reach that boundary.
fn pick_face(inside: bool, flux: f64) -> f64 {
    if inside { flux } else { 0.0 }
}
