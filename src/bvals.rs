//! Boundary conditions by ghost layers: free-slip walls, outflow, periodic sides
//! and fixed-velocity walls (pistons). Each kernel that reads past the domain edge
//! reads ghosts filled here, so the kernels themselves have no boundary branches.

use crate::config::BoundaryKind;
use crate::grid::{GHOST, Grid};

/// Which vector component a node field is, for the sign of mirrored values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    Scalar,
    X,
    Y,
}

/// The four sides of the domain.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Boundaries {
    pub x_low: BoundaryKind,
    pub x_high: BoundaryKind,
    pub y_low: BoundaryKind,
    pub y_high: BoundaryKind,
}

const GI: isize = GHOST as isize;

/// Source of a ghost value: an interior index along the axis, a sign, or a constant.
enum Src {
    Copy(isize, f64),
    Const(f64),
}

impl Boundaries {
    pub fn from_scene(b: &crate::config::Boundaries) -> Self {
        Self { x_low: b.x_low.0, x_high: b.x_high.0, y_low: b.y_low.0, y_high: b.y_high.0 }
    }

    /// True when no side lets material in or out (mass is then exactly conserved).
    pub fn closed(&self) -> bool {
        [self.x_low, self.x_high, self.y_low, self.y_high].iter().all(|k| matches!(k, BoundaryKind::FreeSlip | BoundaryKind::Periodic))
    }

    /// Fills the ghost cells of a cell-centred scalar.
    pub fn fill_cells(&self, g: &Grid, a: &mut [f64]) {
        let (nx, ny) = (g.nx as isize, g.ny as isize);
        for j in 0..ny {
            for k in 1..=GI {
                a[g.c(-k, j)] = a[g.c(cell_src(self.x_low, k, nx, true), j)];
                a[g.c(nx - 1 + k, j)] = a[g.c(cell_src(self.x_high, k, nx, false), j)];
            }
        }
        // Whole ghost rows (their ghost columns included) as contiguous copies, in
        // the order of k: a source row that is itself a ghost row on a grid of fewer
        // than GHOST rows is then already filled, as cell by cell.
        let width = (nx + 2 * GI) as usize;
        for k in 1..=GI {
            for (dst, src) in [(-k, cell_src(self.y_low, k, ny, true)), (ny - 1 + k, cell_src(self.y_high, k, ny, false))] {
                a.copy_within(g.c(-GI, src)..g.c(-GI, src) + width, g.c(-GI, dst));
            }
        }
    }

    /// Fills the ghost nodes of a node field of the given component.
    pub fn fill_nodes(&self, g: &Grid, a: &mut [f64], comp: Component) {
        let (nx, ny) = (g.nx as isize, g.ny as isize);
        for j in 0..=ny {
            if self.x_low == BoundaryKind::Periodic {
                a[g.n(nx, j)] = a[g.n(0, j)];
            }
            for k in 1..=GI {
                let lo = node_src(self.x_low, k, nx, true, comp == Component::X);
                let hi = node_src(self.x_high, k, nx, false, comp == Component::X);
                a[g.n(-k, j)] = resolve(lo, |s| a[g.n(s, j)]);
                a[g.n(nx + k, j)] = resolve(hi, |s| a[g.n(s, j)]);
            }
        }
        for i in -GI..=nx + GI {
            if self.y_low == BoundaryKind::Periodic {
                a[g.n(i, ny)] = a[g.n(i, 0)];
            }
            for k in 1..=GI {
                let lo = node_src(self.y_low, k, ny, true, comp == Component::Y);
                let hi = node_src(self.y_high, k, ny, false, comp == Component::Y);
                a[g.n(i, -k)] = resolve(lo, |s| a[g.n(i, s)]);
                a[g.n(i, ny + k)] = resolve(hi, |s| a[g.n(i, s)]);
            }
        }
    }

    /// Sets the normal velocity of the nodes on walls: zero on free-slip walls,
    /// the prescribed value on velocity walls.
    pub fn enforce_walls(&self, g: &Grid, xvel: &mut [f64], yvel: &mut [f64]) {
        let (nx, ny) = (g.nx as isize, g.ny as isize);
        for (kind, i) in [(self.x_low, 0), (self.x_high, nx)] {
            if let Some(v) = wall_velocity(kind) {
                for j in 0..=ny {
                    xvel[g.n(i, j)] = v;
                }
            }
        }
        for (kind, j) in [(self.y_low, 0), (self.y_high, ny)] {
            if let Some(v) = wall_velocity(kind) {
                for i in 0..=nx {
                    yvel[g.n(i, j)] = v;
                }
            }
        }
    }
}

fn wall_velocity(kind: BoundaryKind) -> Option<f64> {
    match kind {
        BoundaryKind::FreeSlip => Some(0.0),
        BoundaryKind::Velocity(v) => Some(v),
        _ => None,
    }
}

/// Interior cell feeding ghost layer `k` (1-based) on the low or high side.
fn cell_src(kind: BoundaryKind, k: isize, n: isize, low: bool) -> isize {
    match (kind, low) {
        (BoundaryKind::FreeSlip, true) => k - 1,
        (BoundaryKind::FreeSlip, false) => n - k,
        (BoundaryKind::Periodic, true) => n - k,
        (BoundaryKind::Periodic, false) => k - 1,
        (_, true) => 0,
        (_, false) => n - 1,
    }
}

fn node_src(kind: BoundaryKind, k: isize, n: isize, low: bool, normal: bool) -> Src {
    match (kind, low) {
        (BoundaryKind::FreeSlip, true) => Src::Copy(k, if normal { -1.0 } else { 1.0 }),
        (BoundaryKind::FreeSlip, false) => Src::Copy(n - k, if normal { -1.0 } else { 1.0 }),
        (BoundaryKind::Periodic, true) => Src::Copy(n - k, 1.0),
        (BoundaryKind::Periodic, false) => Src::Copy(k, 1.0),
        (BoundaryKind::Velocity(v), _) if normal => Src::Const(v),
        (_, true) => Src::Copy(0, 1.0),
        (_, false) => Src::Copy(n, 1.0),
    }
}

fn resolve(src: Src, get: impl Fn(isize) -> f64) -> f64 {
    match src {
        Src::Copy(s, sign) => sign * get(s),
        Src::Const(v) => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid { nx: 5, ny: 4, dx: 1.0, dy: 1.0, x0: 0.0, y0: 0.0, window: None }
    }

    #[test]
    fn free_slip_mirrors_and_negates_normal_velocity() {
        let g = grid();
        let b = Boundaries { x_low: BoundaryKind::FreeSlip, x_high: BoundaryKind::Outflow, y_low: BoundaryKind::Periodic, y_high: BoundaryKind::Periodic };
        let mut c = vec![0.0; g.len()];
        for j in 0..4 {
            for i in 0..5 {
                c[g.c(i, j)] = (10 * i + j) as f64;
            }
        }
        b.fill_cells(&g, &mut c);
        assert_eq!(c[g.c(-1, 2)], c[g.c(0, 2)]);
        assert_eq!(c[g.c(-3, 2)], c[g.c(2, 2)]);
        assert_eq!(c[g.c(7, 1)], c[g.c(4, 1)]);
        assert_eq!(c[g.c(2, -1)], c[g.c(2, 3)]);
        assert_eq!(c[g.c(2, 5)], c[g.c(2, 1)]);
        let mut u = vec![0.0; g.len()];
        for j in 0..=4 {
            for i in 0..=5 {
                u[g.n(i, j)] = 1.0 + i as f64;
            }
        }
        b.fill_nodes(&g, &mut u, Component::X);
        assert_eq!(u[g.n(-2, 1)], -u[g.n(2, 1)]);
        assert_eq!(u[g.n(7, 1)], u[g.n(5, 1)]);
    }
}
