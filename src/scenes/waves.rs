//! Wave-speed and arrival-time estimates of a planar-impact scene (the derivations
//! are in the docs of `scenes/planar_impact.rs`): they size the plates, set the
//! automatic end time and the crossing snapshots, and are printed by `check`.

use crate::config::PorositySpec;
use crate::config::impact::Mesoscale;

/// Flyer thickness L_f (m) that gives a shock duration `d` (s) at X_s, the sample's
/// far side, for shock speed `u` and Lagrangian release speed `c_l` (m/s): the release
/// from the flyer's rear reaches X_s at L_f/U + (L_f + X_s)/c_L, the shock at X_s/U, so
/// L_f = (d + X_s (1/U − 1/c_L)) / (1/U + 1/c_L). The duration is shortest there
/// (c_L > U), so every sample point sees at least `d`.
pub fn flyer_for_duration(d: f64, x_s: f64, u: f64, c_l: f64) -> f64 {
    (d + x_s * (1.0 / u - 1.0 / c_l)) / (1.0 / u + 1.0 / c_l)
}

/// Expected times (s) of a planar-impact scene, from the estimated speeds: the
/// shock's arrival at the sample, its exit at the sample's far side, the arrival of
/// the flyer's rear release there, and the shock duration at the far side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timeline {
    pub shock_in: f64,
    pub shock_out: f64,
    pub release_out: f64,
    pub duration_out: f64,
}

impl Mesoscale {
    /// The expected timeline (see [`Timeline`]).
    pub fn timeline(&self) -> Timeline {
        let (u, c) = (self.shock_speed, self.release_speed);
        let l_f = self.plates[0].thickness();
        let (x_in, x_out) = (self.plates[2].x[0], self.plates[2].x[1]);
        let release_out = l_f / u + (l_f + x_out) / c;
        Timeline { shock_in: x_in / u, shock_out: x_out / u, release_out, duration_out: release_out - x_out / u }
    }
}

/// Shock speed U and Lagrangian release speed c_L = c ρ/ρ_00 (m/s) of the symmetric
/// impact at `v` into the matrix solid at bulk porosity `phi_b`, with the matrix's
/// ε–α parameters `m` otherwise (see
/// `scenes/planar_impact.rs`).
pub fn wave_speeds(table: &crate::eos::table::TableEos, phi_b: f64, m: &PorositySpec, v: f64, thermal_strain: bool) -> Result<(f64, f64), String> {
    use crate::eos::EquationOfState;
    let model =
        crate::porosity::EpsAlpha::try_from(crate::porosity::EpsAlphaSpec { porosity: phi_b, eps_e: m.eps_e, kappa: m.kappa, alpha_x: m.alpha_x, chi: m.chi })?;
    let eos = crate::eos::Eos::Table(table.clone());
    let h = crate::analysis::hugoniot::Hugoniot::new(eos.clone(), Some(model))?;
    let h = if thermal_strain { h.with_thermal_strain() } else { h };
    let p = h.symmetric_impact(v).map_err(|e| format!("value {v} m/s: no shock-speed estimate for the derived plates and end time: {e}"))?.target;
    let rho_00 = h.initial().density;
    let c = eos.pressure_sound(p.density * p.distension, p.energy).1;
    let c_l = c * p.density / rho_00;
    if !(p.us.is_finite() && p.us > 0.0 && c_l.is_finite() && c_l > 0.0) {
        return Err(format!("value {v} m/s: the Hugoniot estimate gave U = {} m/s, c_L = {c_l} m/s", p.us));
    }
    // A release slower than the shock would contradict the shock's stability; the
    // bound keeps the derivation's premise c_L > U.
    Ok((p.us, c_l.max(p.us * 1.01)))
}
