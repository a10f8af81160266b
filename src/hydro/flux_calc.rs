//! Stage `flux_calc`: face volume fluxes of the Lagrangian step (m² per unit depth),
//! the area swept by each face moving with the time-centred velocity ½(u⁰ + u¹):
//! δV_x = Δt Δy ū_face, ū_face the mean of the face's two nodes. Positive along +x
//! (+y). Computed over the padded grid so ghost faces mirror the boundary.

use super::kernel::{Span, par_rows};
use crate::grid::{GHOST, Grid};

/// Volume fluxes through x-faces and y-faces.
#[allow(clippy::too_many_arguments)]
pub fn flux_calc(g: &Grid, dt: f64, u0: &[f64], v0: &[f64], u1: &[f64], v1: &[f64], flux_x: &mut [f64], flux_y: &mut [f64]) {
    let s = g.stride();
    let gi = GHOST as isize;
    let (nx, ny) = (g.nx as isize, g.ny as isize);
    let (fx, fy) = (0.25 * dt * g.dy, 0.25 * dt * g.dx);
    face_fluxes(g, flux_x, (-gi, nx + gi), (-gi, ny + gi - 1), fx, u0, u1, s as isize);
    face_fluxes(g, flux_y, (-gi, nx + gi - 1), (-gi, ny + gi), fy, v0, v1, 1);
}

/// `coef · ((a + a') + (b + b'))` on faces, the primes the face's other node
/// (`next` along the face).
#[allow(clippy::too_many_arguments)]
fn face_fluxes(g: &Grid, out: &mut [f64], ir: Span, jr: Span, coef: f64, a: &[f64], b: &[f64], next: isize) {
    par_rows(g, [out], ir, jr, |r, [out]| {
        let (a0, a1, b0, b1) = (r.at(a, 0), r.at(a, next), r.at(b, 0), r.at(b, next));
        for c in 0..r.n {
            out[c] = coef * ((a0[c] + a1[c]) + (b0[c] + b1[c]));
        }
    });
}

impl super::Solver {
    /// Stage `flux_calc`. Reads u⁰, u¹. Writes the face volume fluxes.
    pub(super) fn stage_flux_calc(&mut self, cx: &super::CycleContext) {
        let (s, ws) = (&self.state, &mut self.ws);
        flux_calc(&s.grid, cx.dt, &s.xvel0, &s.yvel0, &s.xvel1, &s.yvel1, &mut ws.vol_flux_x, &mut ws.vol_flux_y);
    }
}
