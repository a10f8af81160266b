//! Stages `pdv_predict` and `pdv_correct`: the Lagrangian energy and density update
//! (docs/physics.md §1.5), e¹ = e⁰ − (P + q) ΔV / m, ρ¹ = m / (V + ΔV).
//!
//! The predictor takes ΔV from u⁰ over Δt/2 and gives the time-centred pressure the
//! forces use. The corrector takes ΔV from the face volume fluxes of ½(u⁰ + u¹) over
//! Δt, i.e. the same corner forces and velocities as the momentum update, so the
//! Lagrangian step conserves total energy exactly ("compatible" update).

use super::kernel::{at4, par_rows};
use crate::grid::Grid;

/// Half-step predictor: writes ρ¹, e¹ on interior cells.
#[allow(clippy::too_many_arguments)]
pub fn pdv_predict(g: &Grid, dt: f64, rho0: &[f64], e0: &[f64], p: &[f64], q: &[f64], u: &[f64], v: &[f64], rho1: &mut [f64], e1: &mut [f64]) {
    let vol = g.cell_volume();
    let s = g.stride() as isize;
    par_rows(g, [rho1, e1], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [rho_new, e_new]| {
        let (r0, e_old, p0, q0) = (r.at(rho0, 0), r.at(e0, 0), r.at(p, 0), r.at(q, 0));
        let (uc, vc) = (r.cell_corners(u, s), r.cell_corners(v, s));
        for c in 0..r.n {
            let dv = half_step_volume_change(g, dt, at4(&uc, c), at4(&vc, c));
            let m = r0[c] * vol;
            rho_new[c] = m / (vol + dv);
            e_new[c] = e_old[c] - (p0[c] + q0[c]) * dv / m;
        }
    });
}

/// Full-step corrector from the face volume fluxes; `hg_work` (J/m per cell, or
/// `None`) is the work of the anti-hourglass forces, returned to the cell as heat.
#[allow(clippy::too_many_arguments)]
pub fn pdv_correct(
    g: &Grid,
    rho0: &[f64],
    e0: &[f64],
    p: &[f64],
    q: &[f64],
    vol_flux_x: &[f64],
    vol_flux_y: &[f64],
    hg_work: Option<&[f64]>,
    rho1: &mut [f64],
    e1: &mut [f64],
) {
    let vol = g.cell_volume();
    let s = g.stride() as isize;
    par_rows(g, [rho1, e1], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [rho_new, e_new]| {
        let (r0, e_old, p0, q0) = (r.at(rho0, 0), r.at(e0, 0), r.at(p, 0), r.at(q, 0));
        let (fx0, fx1, fy0, fy1) = (r.at(vol_flux_x, 0), r.at(vol_flux_x, 1), r.at(vol_flux_y, 0), r.at(vol_flux_y, s));
        let work = hg_work.map(|w| r.at(w, 0));
        for c in 0..r.n {
            let dv = (fx1[c] - fx0[c]) + (fy1[c] - fy0[c]);
            let m = r0[c] * vol;
            let w = work.map_or(0.0, |w| w[c]);
            rho_new[c] = m / (vol + dv);
            e_new[c] = e_old[c] + (w - (p0[c] + q0[c]) * dv) / m;
        }
    });
}

/// Half-step volume change of every interior cell (m² per unit depth) from the
/// node velocities u⁰: ½ Δt A ∇·u⁰ with the divergence of the rectangle's corner
/// velocities.
pub fn predicted_volume_changes(g: &Grid, dt: f64, u: &[f64], v: &[f64], out: &mut [f64]) {
    let s = g.stride() as isize;
    par_rows(g, [out], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [dv]| {
        let (uc, vc) = (r.cell_corners(u, s), r.cell_corners(v, s));
        for c in 0..r.n {
            dv[c] = half_step_volume_change(g, dt, at4(&uc, c), at4(&vc, c));
        }
    });
}

/// The half-step volume change of one cell from its corner velocities (ll, lr, ul, ur).
#[inline(always)]
pub fn half_step_volume_change(g: &Grid, dt: f64, [ull, ulr, uul, uur]: [f64; 4], [vll, vlr, vul, vur]: [f64; 4]) -> f64 {
    0.5 * dt * (0.5 * g.dy * ((ulr + uur) - (ull + uul)) + 0.5 * g.dx * ((vul + vur) - (vll + vlr)))
}

/// Full-step volume change of every interior cell from the face volume fluxes (the
/// same volumes the remap starts from, so mass is consistent to round-off).
pub fn flux_volume_changes(g: &Grid, vol_flux_x: &[f64], vol_flux_y: &[f64], out: &mut [f64]) {
    let s = g.stride() as isize;
    par_rows(g, [out], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [dv]| {
        let (fx0, fx1, fy0, fy1) = (r.at(vol_flux_x, 0), r.at(vol_flux_x, 1), r.at(vol_flux_y, 0), r.at(vol_flux_y, s));
        for c in 0..r.n {
            dv[c] = (fx1[c] - fx0[c]) + (fy1[c] - fy0[c]);
        }
    });
}

impl super::Solver {
    /// Stage `pdv_predict`: the half-step state and its EOS, whose pressure the
    /// forces take. Reads ρ⁰, e⁰, P, q, u⁰ (per material the level-0 state). Writes
    /// the predicted ρ¹, e¹ (per material f¹, ρ¹, e¹, P, c) and the cell's P and c
    /// with their halos.
    pub(super) fn stage_pdv_predict(&mut self, cx: &super::CycleContext) {
        use super::eos_update::eos_update;
        let (s, ws, bc) = (&mut self.state, &mut self.ws, &self.bc);
        let g = &s.grid;
        let t_eos;
        match self.materials.as_mut() {
            None => {
                pdv_predict(g, cx.dt, &s.density0, &s.energy0, &s.pressure, &s.viscosity, &s.xvel0, &s.yvel0, &mut s.density1, &mut s.energy1);
                t_eos = std::time::Instant::now();
                eos_update(g, &self.eos, &s.density1, &s.energy1, &mut s.pressure, &mut s.soundspeed);
            }
            Some(mats) => {
                predicted_volume_changes(g, cx.dt, &s.xvel0, &s.yvel0, &mut ws.cell_a);
                mats.mixed_pdv(g, &ws.cell_a, &s.viscosity, None, &s.density0, &s.pressure);
                t_eos = std::time::Instant::now();
                mats.eos_level1(g);
                mats.cell_pressure(g, true, &mut s.pressure, &mut s.soundspeed);
            }
        }
        self.eos_seconds += t_eos.elapsed().as_secs_f64();
        bc.fill_cells(g, &mut s.pressure);
        bc.fill_cells(g, &mut s.soundspeed);
    }

    /// Stage `pdv_correct`: the Lagrangian energy and density update with the face
    /// volume fluxes, heated by the stress power and the anti-hourglass work where
    /// they run. Reads ρ⁰, e⁰, P, q, the fluxes, u⁰ and u¹ (per material the level-0
    /// state, the stress). Writes ρ¹, e¹ (per material f¹, ρ¹, e¹) with their halos.
    pub(super) fn stage_pdv_correct(&mut self, cx: &super::CycleContext) {
        let (s, ws, bc) = (&mut self.state, &mut self.ws, &self.bc);
        let g = &s.grid;
        let hourglass = self.params.hourglass > 0.0;
        if hourglass {
            super::hourglass::hourglass_work(g, cx.dt, &ws.kh_x, &ws.kh_y, &s.xvel0, &s.yvel0, &s.xvel1, &s.yvel1, &mut ws.hg_work);
        }
        match self.materials.as_mut() {
            None => {
                let work = hourglass.then_some(&ws.hg_work[..]);
                pdv_correct(g, &s.density0, &s.energy0, &s.pressure, &s.viscosity, &ws.vol_flux_x, &ws.vol_flux_y, work, &mut s.density1, &mut s.energy1);
            }
            Some(mats) => {
                if let Some(t) = mats.stress.as_ref() {
                    t.work(g, cx.dt, &s.xvel0, &s.yvel0, &s.xvel1, &s.yvel1, &mut ws.heat);
                    if hourglass {
                        let hg = &ws.hg_work;
                        super::kernel::par_update(g, &mut ws.heat, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |k, w| w + hg[k]);
                    }
                }
                flux_volume_changes(g, &ws.vol_flux_x, &ws.vol_flux_y, &mut ws.cell_a);
                let work = if mats.stress.is_some() { Some(&ws.heat[..]) } else { hourglass.then_some(&ws.hg_work[..]) };
                mats.mixed_pdv(g, &ws.cell_a, &s.viscosity, work, &s.density0, &s.pressure);
                mats.finish_level1(g, bc, &mut s.density1, &mut s.energy1);
            }
        }
        bc.fill_cells(g, &mut s.density1);
        bc.fill_cells(g, &mut s.energy1);
    }
}
