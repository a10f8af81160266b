//! Stage `viscosity`: linear + quadratic artificial viscosity in compression
//! (docs/physics.md §1.4; SALE form): q = ρ (c2 L² (∇·u)² + c1 c L |∇·u|) for ∇·u < 0,
//! with L = √(Δx Δy). Units: Pa.

use super::kernel::{at4, par_rows, pick};
use crate::grid::Grid;

/// Cell velocity divergence (1/s) from the corner velocities (ll, lr, ul, ur),
/// exact for bilinear fields on a rectangle (the divergence theorem applied to
/// the cell).
#[inline(always)]
pub fn corner_divergence(g: &Grid, [ull, ulr, uul, uur]: [f64; 4], [vll, vlr, vul, vur]: [f64; 4]) -> f64 {
    0.5 * ((ulr + uur) - (ull + uul)) / g.dx + 0.5 * ((vul + vur) - (vll + vlr)) / g.dy
}

/// Artificial viscosity on interior cells.
pub fn viscosity(g: &Grid, c1: f64, c2: f64, rho: &[f64], c: &[f64], u: &[f64], v: &[f64], q: &mut [f64]) {
    let l = (g.dx * g.dy).sqrt();
    par_rows(g, [q], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [q]| {
        let s = g.stride() as isize;
        let (uc, vc, rho, c) = (r.cell_corners(u, s), r.cell_corners(v, s), r.at(rho, 0), r.at(c, 0));
        for k in 0..r.n {
            let div = corner_divergence(g, at4(&uc, k), at4(&vc, k));
            // A select, not a branch around the loads: the loop then vectorises.
            q[k] = pick(div < 0.0, rho[k] * (c2 * l * l * div * div + c1 * c[k] * l * (-div)), 0.0);
        }
    });
}

impl super::Solver {
    /// Stage `viscosity`. Reads ρ⁰, c, u⁰ (and f⁰ of the materials). Writes q with
    /// its halos, cut where the cell holds void.
    pub(super) fn stage_viscosity(&mut self) {
        use super::{kernel, materials};
        let s = &mut self.state;
        let p = &self.params;
        let g = &s.grid;
        viscosity(g, p.viscosity_linear, p.viscosity_quadratic, &s.density0, &s.soundspeed, &s.xvel0, &s.yvel0, &mut s.viscosity);
        if let Some(m) = &self.materials {
            // No artificial viscosity where the cell holds void (SALEc): a free
            // surface or a closing gap is not a shock.
            let nm = m.count();
            kernel::par_rows(g, [&mut s.viscosity], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [q]| {
                let vf = r.at_each(&m.vf0, 0);
                for start in (0..r.n).step_by(materials::BLOCK) {
                    let len = materials::BLOCK.min(r.n - start);
                    let fsum = materials::fraction_sum(&vf[..nm], start, len);
                    let q = &mut q[start..][..len];
                    for i in 0..len {
                        q[i] = if (1.0 - fsum[i]).max(0.0) > 1e-9 { 0.0 } else { q[i] };
                    }
                }
            });
        }
        self.bc.fill_cells(&s.grid, &mut s.viscosity);
    }
}
