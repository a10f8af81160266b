//! How a tracer moves over one step.

use crate::grid::Grid;
use crate::hydro::materials::{F_EPS, MaterialState};

/// Tracer motion method (scene key `tracers.method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Motion {
    /// Bilinear interpolation of the time-centred node velocity (docs/physics.md §6.1).
    Velocity,
    /// The material-flux method (docs/method.md §4.2, docs/physics.md §6.2).
    Material,
}

impl Motion {
    pub fn name(self) -> &'static str {
        match self {
            Motion::Velocity => "velocity",
            Motion::Material => "material",
        }
    }
}

/// What the step just taken leaves for the tracers: node velocities at both ends,
/// the face volume fluxes of the remap (m² per metre of depth over the step, positive
/// along +x/+y; x-face `idx(i, j)` is the left face of cell (i, j), y-face `idx(i, j)`
/// its bottom face) in total and per material, and the step Δt (s).
pub struct Flow<'a> {
    pub u_old: &'a [f64],
    pub v_old: &'a [f64],
    pub u_new: &'a [f64],
    pub v_new: &'a [f64],
    pub flux_x: &'a [f64],
    pub flux_y: &'a [f64],
    /// Per-material face fluxes, `[x, y][material]`.
    pub material_flux: [&'a [Vec<f64>]; 2],
    pub dt: f64,
    /// Whether x and y are periodic: a tracer leaving one side enters the other.
    pub periodic: [bool; 2],
}

/// Fraction by which a guarded tracer is put inside the cell it is moved to.
const NUDGE: f64 = 1e-6;

impl Flow<'_> {
    /// New position with the bilinearly interpolated, time-centred node velocity
    /// ½(u⁰ + u¹) at the old position.
    pub fn by_velocity(&self, g: &Grid, x: f64, y: f64) -> (f64, f64) {
        let (fi, fj) = (((x - g.x0) / g.dx).clamp(0.0, g.nx as f64), ((y - g.y0) / g.dy).clamp(0.0, g.ny as f64));
        let (i, j) = ((fi.floor() as isize).min(g.nx as isize - 1), (fj.floor() as isize).min(g.ny as isize - 1));
        let (a, b) = (fi - i as f64, fj - j as f64);
        let k = g.n(i, j);
        let s = g.stride();
        let lerp = |f: &[f64]| (1.0 - b) * ((1.0 - a) * f[k] + a * f[k + 1]) + b * ((1.0 - a) * f[k + s] + a * f[k + s + 1]);
        let u = 0.5 * (lerp(self.u_old) + lerp(self.u_new));
        let v = 0.5 * (lerp(self.v_old) + lerp(self.v_new));
        self.wrap(g, x + u * self.dt, y + v * self.dt)
    }

    /// Brings a point that left through a periodic side back in from the other.
    fn wrap(&self, g: &Grid, x: f64, y: f64) -> (f64, f64) {
        // Inside the domain the remainder is the offset itself: skip the division.
        let w = |p: f64, lo: f64, len: f64, on: bool| {
            let off = p - lo;
            if !on {
                p
            } else if (0.0..len).contains(&off) {
                lo + off
            } else {
                lo + off.rem_euclid(len)
            }
        };
        (w(x, g.x0, g.nx as f64 * g.dx, self.periodic[0]), w(y, g.y0, g.ny as f64 * g.dy, self.periodic[1]))
    }

    /// Face fluxes of material `m` along x and y.
    fn own_flux(&self, m: usize) -> (&[f64], &[f64]) {
        (&self.material_flux[0][m], &self.material_flux[1][m])
    }

    /// New position by the material-flux method: along each axis the velocity is
    /// v = [(1 − ξ) F_L/α_L − ξ F_R/α_R] Δx/(V Δt) (docs/method.md §4.2), with F the volume of
    /// the tracer's material entering through the low/high face, α = F_m/F_tot its
    /// share of the face flux (so F/α is the face's total flux) and ξ the fractional
    /// position in the cell. A face the material does not cross drops out, the tracer
    /// being taken to sit on the opposite face. Then the two guards: a tracer may
    /// neither enter a cell without its material (it is put back just inside its
    /// cell where its path leaves it) nor stay in a cell its material has left (it
    /// is put just across the face through which most of its material went).
    pub fn by_material_flux(&self, g: &Grid, mats: &MaterialState, m: usize, x: f64, y: f64) -> (f64, f64) {
        let (x, y, _) = self.by_material_flux_in_cell(g, mats, m, x, y);
        (x, y)
    }

    /// [`Flow::by_material_flux`], with the interior cell (i, j) that holds the new
    /// point (None outside the domain), which the guards have found on the way.
    pub fn by_material_flux_in_cell(&self, g: &Grid, mats: &MaterialState, m: usize, x: f64, y: f64) -> (f64, f64, Option<(isize, isize)>) {
        let Some((i, j)) = cell_ij(g, x, y) else { return (x, y, None) };
        let k = g.c(i, j);
        let (xi, eta) = ((x - g.x0) / g.dx - i as f64, (y - g.y0) / g.dy - j as f64);
        let s = g.stride();
        let (own_x, own_y) = self.own_flux(m);
        let vx = face_velocity([self.flux_x[k], self.flux_x[k + 1]], [own_x[k], own_x[k + 1]], xi, g.dy * self.dt);
        let vy = face_velocity([self.flux_y[k], self.flux_y[k + s]], [own_y[k], own_y[k + s]], eta, g.dx * self.dt);
        let (mut nx, mut ny) = self.wrap(g, x + vx * self.dt, y + vy * self.dt);
        let has = |k: usize| mats.volume_fraction(m)[k] > F_EPS;
        // Guard 1: no entering a cell without the material.
        let mut cell = cell_ij(g, nx, ny);
        if cell.is_none_or(|(i1, j1)| (i1, j1) != (i, j) && !has(g.c(i1, j1))) {
            (nx, ny) = clip_to_cell(g, i, j, (x, y), (nx, ny));
            cell = cell_ij(g, nx, ny);
        }
        // Guard 2: no staying in a cell the material has left.
        if let Some((i1, j1)) = cell {
            let k1 = g.c(i1, j1);
            if !has(k1) {
                if let Some(p) = self.across_outflow_face(g, mats, m, i1, j1, (nx, ny)) {
                    (nx, ny) = p;
                    cell = cell_ij(g, nx, ny);
                }
            }
        }
        (nx, ny, cell)
    }

    /// The point just across the face of cell (i, j) through which material `m` left
    /// it in the largest amount, into a neighbour that holds the material; None if
    /// no face qualifies.
    fn across_outflow_face(&self, g: &Grid, mats: &MaterialState, m: usize, i: isize, j: isize, (x, y): (f64, f64)) -> Option<(f64, f64)> {
        let k = g.c(i, j);
        let s = g.stride();
        let (fx, fy) = self.own_flux(m);
        // (outflow volume, neighbour offset)
        let faces = [(-fx[k], (-1, 0)), (fx[k + 1], (1, 0)), (-fy[k], (0, -1)), (fy[k + s], (0, 1))];
        let (xl, yl) = (g.x0 + i as f64 * g.dx, g.y0 + j as f64 * g.dy);
        faces
            .iter()
            .filter(|(out, (di, dj))| {
                let (ni, nj) = (i + di, j + dj);
                *out > 0.0 && ni >= 0 && nj >= 0 && ni < g.nx as isize && nj < g.ny as isize && mats.volume_fraction(m)[g.c(ni, nj)] > F_EPS
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|&(_, (di, dj))| match (di, dj) {
                (-1, _) => (xl - NUDGE * g.dx, y),
                (1, _) => (xl + (1.0 + NUDGE) * g.dx, y),
                (_, -1) => (x, yl - NUDGE * g.dy),
                _ => (x, yl + (1.0 + NUDGE) * g.dy),
            })
    }
}

/// Velocity along one axis from the total and own-material fluxes through a cell's
/// low and high faces (`total`, `own`), at fractional position `frac` between them,
/// over `width_dt` = face width × Δt: interpolated between the faces the material
/// crosses, from the one face if it crosses one.
#[inline(always)]
fn face_velocity(total: [f64; 2], own: [f64; 2], frac: f64, width_dt: f64) -> f64 {
    let crosses = |f: usize| own[f] != 0.0 && total[f] != 0.0;
    let flux = match (crosses(0), crosses(1)) {
        (true, true) => (1.0 - frac) * total[0] + frac * total[1],
        (true, false) => total[0],
        (false, true) => total[1],
        (false, false) => 0.0,
    };
    flux / width_dt
}

/// Interior cell (i, j) holding (x, y), None outside the domain.
pub(crate) fn cell_ij(g: &Grid, x: f64, y: f64) -> Option<(isize, isize)> {
    let (fi, fj) = ((x - g.x0) / g.dx, (y - g.y0) / g.dy);
    if !(fi >= 0.0 && fj >= 0.0 && fi < g.nx as f64 && fj < g.ny as f64) {
        return None;
    }
    Some((fi.floor() as isize, fj.floor() as isize))
}

/// The point where the segment from `a` (inside cell (i, j)) to `b` leaves the cell,
/// pulled back by a small fraction of a cell so it stays inside.
fn clip_to_cell(g: &Grid, i: isize, j: isize, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (xl, xh) = (g.x0 + i as f64 * g.dx, g.x0 + (i + 1) as f64 * g.dx);
    let (yl, yh) = (g.y0 + j as f64 * g.dy, g.y0 + (j + 1) as f64 * g.dy);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let exit = |p: f64, d: f64, lo: f64, hi: f64| {
        if d > 0.0 {
            (hi - p) / d
        } else if d < 0.0 {
            (lo - p) / d
        } else {
            f64::INFINITY
        }
    };
    let t = exit(a.0, dx, xl, xh).min(exit(a.1, dy, yl, yh)).clamp(0.0, 1.0);
    let (px, py) = (a.0 + t * dx, a.1 + t * dy);
    (px.clamp(xl + NUDGE * g.dx, xh - NUDGE * g.dx), py.clamp(yl + NUDGE * g.dy, yh - NUDGE * g.dy))
}
