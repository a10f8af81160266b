//! Stage `eos`: pressure and sound speed of every cell from (ρ, e).

use super::kernel::par_fill2;
use crate::eos::{Eos, EquationOfState};
use crate::grid::Grid;
use crate::with_eos;

/// P, c from density and energy on interior cells (ghosts are filled by the caller).
pub fn eos_update(g: &Grid, eos: &Eos, rho: &[f64], e: &[f64], p: &mut [f64], c: &mut [f64]) {
    let (nx, ny) = (g.nx as isize - 1, g.ny as isize - 1);
    with_eos!(eos, m => par_fill2(g, p, c, (0, nx), (0, ny), |k, _, _| m.pressure_sound(rho[k], e[k])));
}

impl super::Solver {
    /// Stage `eos`. Reads the level-0 state (ρ⁰, e⁰; per material f⁰, ρ⁰, e⁰, α⁰).
    /// Writes the cell's P and c with their halos (per material P, c and, when
    /// read, T), unless the tracers of the last cycle left them fresh.
    pub(super) fn stage_eos(&mut self) {
        self.evaluate_eos();
        self.eos_fresh = false;
    }

    /// Per-material level-0 EOS (P, c and, when read, T) and the cell's partial
    /// pressure and sound speed.
    pub(super) fn material_eos(&mut self) {
        let t0 = std::time::Instant::now();
        let s = &mut self.state;
        if let Some(m) = self.materials.as_mut() {
            m.eos(&s.grid, &mut s.pressure, &mut s.soundspeed);
        }
        self.eos_seconds += t0.elapsed().as_secs_f64();
    }
}
