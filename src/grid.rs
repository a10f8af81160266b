//! Geometry of the fixed Eulerian grid: uniform rectangular cells, node and cell
//! indexing, and the ghost layers that boundary conditions fill.
//!
//! Cells are numbered `i = 0..nx`, `j = 0..ny`; node `(i, j)` is the lower-left
//! corner of cell `(i, j)`, so nodes run `0..=nx`, `0..=ny`. Every field, whatever
//! its centring, is stored in one padded layout of `(ny + 1 + 2G)` rows of
//! `(nx + 1 + 2G)` values (G = [`GHOST`]), row-major with unit stride along x, so a
//! row is one contiguous slice (the unit rayon splits work by) and a neighbour along
//! x or y is a fixed offset (1 or the stride) for every centring.

/// Ghost layers on each side. Three are needed: a face flux next to the boundary
/// reads a limited slope whose stencil reaches two cells past its donor.
pub const GHOST: usize = 3;
const G: isize = GHOST as isize;

/// A uniform 2D Cartesian grid (plane strain, unit depth along z).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grid {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Cell width along x (m).
    pub dx: f64,
    /// Cell height along y (m).
    pub dy: f64,
    /// x of the left domain edge (m).
    pub x0: f64,
    /// y of the bottom domain edge (m).
    pub y0: f64,
    /// The cells a cycle updates, when it skips quiescent ones (set by the solver
    /// for the length of one cycle; None: all of them). Not part of the geometry.
    #[serde(skip)]
    pub window: Option<Window>,
}

/// An inclusive box of cells, (i0, i1) × (j0, j1).
pub type Cells = ((isize, isize), (isize, isize));

/// The part of the grid one cycle updates (`numerics.skip_quiescent`, docs/physics.md
/// §1.9): every loop of the cycle runs over `cells` instead of the interior, its halo
/// ranges shifted with it; only `exact`, `cells` less a ring as deep as the cycle's
/// stencils reach, is guaranteed to hold what an update of the whole grid would.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    /// Inclusive cell ranges along x and y that the loops cover.
    pub cells: Cells,
    /// Inclusive cell ranges along x and y whose results are exact.
    pub exact: Cells,
}

impl Window {
    /// Whether the window holds no cell (nothing in the grid moves).
    pub fn is_empty(&self) -> bool {
        let ((i0, i1), (j0, j1)) = self.cells;
        i1 < i0 || j1 < j0
    }
}

impl Grid {
    /// Row stride shared by every padded array (cells, nodes, x- and y-faces).
    /// One layout for all centrings keeps a sweep direction a single index offset.
    pub fn stride(&self) -> usize {
        self.nx + 1 + 2 * GHOST
    }
    /// Padded rows of every array.
    pub fn rows(&self) -> usize {
        self.ny + 1 + 2 * GHOST
    }
    /// Length of every padded array.
    pub fn len(&self) -> usize {
        self.stride() * self.rows()
    }
    /// Flat index of `(i, j)`: cell `(i, j)`, node `(i, j)`, the x-face at node
    /// column `i` in cell row `j`, or the y-face at cell column `i` on node row `j`.
    #[inline(always)]
    pub fn idx(&self, i: isize, j: isize) -> usize {
        ((j + G) as usize) * self.stride() + (i + G) as usize
    }
    /// Index of cell `(i, j)`.
    #[inline(always)]
    pub fn c(&self, i: isize, j: isize) -> usize {
        self.idx(i, j)
    }
    /// Index of node `(i, j)`.
    #[inline(always)]
    pub fn n(&self, i: isize, j: isize) -> usize {
        self.idx(i, j)
    }
    /// Cell area (m² per unit depth, i.e. volume per metre along z).
    pub fn cell_volume(&self) -> f64 {
        self.dx * self.dy
    }
    /// Number of interior cells.
    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }
    /// x of cell centre `i` (m).
    pub fn xc(&self, i: isize) -> f64 {
        self.x0 + (i as f64 + 0.5) * self.dx
    }
    /// y of cell centre `j` (m).
    pub fn yc(&self, j: isize) -> f64 {
        self.y0 + (j as f64 + 0.5) * self.dy
    }
    /// x of node column `i` (m).
    pub fn xn(&self, i: isize) -> f64 {
        self.x0 + i as f64 * self.dx
    }
    /// y of node row `j` (m).
    pub fn yn(&self, j: isize) -> f64 {
        self.y0 + j as f64 * self.dy
    }
    /// Node x coordinates `0..=nx` (m).
    pub fn x_nodes(&self) -> Vec<f64> {
        (0..=self.nx as isize).map(|i| self.xn(i)).collect()
    }
    /// Node y coordinates `0..=ny` (m).
    pub fn y_nodes(&self) -> Vec<f64> {
        (0..=self.ny as isize).map(|j| self.yn(j)).collect()
    }
    /// Interior cell values of a padded cell array, row-major `(ny, nx)`.
    pub fn interior_cells(&self, a: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.cells());
        for j in 0..self.ny as isize {
            let s = self.idx(0, j);
            out.extend_from_slice(&a[s..s + self.nx]);
        }
        out
    }
    /// Interior node values of a padded node array, row-major `(ny+1, nx+1)`.
    pub fn interior_nodes(&self, a: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity((self.nx + 1) * (self.ny + 1));
        for j in 0..=self.ny as isize {
            let s = self.idx(0, j);
            out.extend_from_slice(&a[s..s + self.nx + 1]);
        }
        out
    }
    /// A loop range given for the whole grid, `ir × jr` (spans relative to the
    /// interior, e.g. `(-1, nx)`), moved to the cycle's window if there is one: the
    /// same offsets from the window's edges as from the domain's.
    #[inline]
    pub fn clip(&self, ir: (isize, isize), jr: (isize, isize)) -> Cells {
        match self.window {
            None => (ir, jr),
            Some(w) if w.is_empty() => ((0, -1), (0, -1)),
            Some(w) => {
                let ((i0, i1), (j0, j1)) = w.cells;
                let (nx, ny) = (self.nx as isize, self.ny as isize);
                ((ir.0 + i0, ir.1 - (nx - 1) + i1), (jr.0 + j0, jr.1 - (ny - 1) + j1))
            }
        }
    }
    /// Padded row index (as used by `par_chunks_mut(stride).enumerate()`) to grid row.
    #[inline(always)]
    pub fn row_of(padded_row: usize) -> isize {
        padded_row as isize - G
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_are_row_major_with_ghosts() {
        let g = Grid { nx: 4, ny: 3, dx: 1.0, dy: 2.0, x0: 0.0, y0: 0.0, window: None };
        assert_eq!(g.c(0, 0), GHOST * g.stride() + GHOST);
        assert_eq!(g.c(1, 0) - g.c(0, 0), 1);
        assert_eq!(g.c(0, 1) - g.c(0, 0), g.stride());
        assert_eq!(g.c(-(GHOST as isize), -(GHOST as isize)), 0);
        assert_eq!(g.n(g.nx as isize + GHOST as isize, g.ny as isize + GHOST as isize), g.len() - 1);
        assert_eq!(g.interior_cells(&vec![1.0; g.len()]).len(), 12);
        assert_eq!(g.x_nodes(), vec![0.0, 1.0, 2.0, 3.0, 4.0]);
    }
}
