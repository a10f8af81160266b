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
