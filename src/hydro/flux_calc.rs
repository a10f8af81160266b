//! Stage `flux_calc`: face volume fluxes of the Lagrangian step (m² per unit depth),
//! the area swept by each face moving with the time-centred velocity ½(u⁰ + u¹):
//! δV_x = Δt Δy ū_face, ū_face the mean of the face's two nodes. Positive along +x
//! (+y). Computed over the padded grid so ghost faces mirror the boundary.

use super::kernel::par_fill;
use crate::grid::{GHOST, Grid};

/// Volume fluxes through x-faces and y-faces.
#[allow(clippy::too_many_arguments)]
pub fn flux_calc(g: &Grid, dt: f64, u0: &[f64], v0: &[f64], u1: &[f64], v1: &[f64], flux_x: &mut [f64], flux_y: &mut [f64]) {
    let s = g.stride();
    let gi = GHOST as isize;
    let (nx, ny) = (g.nx as isize, g.ny as isize);
    let (fx, fy) = (0.25 * dt * g.dy, 0.25 * dt * g.dx);
    par_fill(g, flux_x, (-gi, nx + gi), (-gi, ny + gi - 1), |k, _, _| fx * ((u0[k] + u0[k + s]) + (u1[k] + u1[k + s])));
    par_fill(g, flux_y, (-gi, nx + gi - 1), (-gi, ny + gi), |k, _, _| fy * ((v0[k] + v0[k + 1]) + (v1[k] + v1[k + 1])));
}
