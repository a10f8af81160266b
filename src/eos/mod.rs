//! Equations of state behind one trait.
//!
//! Every model maps density `rho` (kg/m³) and specific internal energy `e` (J/kg) to
//! pressure (Pa, positive in compression) and adiabatic sound speed (m/s), and gives a
//! temperature (K) from a stated thermal model. The solver dispatches once per kernel
//! call on the [`Eos`] enum, so the inner loops are monomorphic.

pub mod build;
pub mod formats;
pub mod hugoniot;
mod ideal_gas;
mod isentrope;
pub mod library;
mod mie_gruneisen;
mod stiffened_gas;
pub mod table;
pub mod tillotson;

pub use ideal_gas::IdealGas;
pub use isentrope::Isentrope;
pub use mie_gruneisen::MieGruneisen;
pub use stiffened_gas::StiffenedGas;
pub use tillotson::Tillotson;

/// The interface the hydro stages use.
pub trait EquationOfState {
    /// Pressure (Pa) and sound speed (m/s) at `rho` (kg/m³) and `e` (J/kg).
    /// A state where the squared sound speed is not positive returns the model's
    /// floor sound speed, so the time step stays finite; the pressure is returned as is.
    fn pressure_sound(&self, rho: f64, e: f64) -> (f64, f64);
    /// Temperature (K) at `rho`, `e`.
    fn temperature(&self, rho: f64, e: f64) -> f64;
    /// Pressure (Pa), sound speed (m/s) and temperature (K) at once: the same values
    /// as [`Self::pressure_sound`] and [`Self::temperature`], from one table inversion
    /// for tabular models.
    fn pressure_sound_temperature(&self, rho: f64, e: f64) -> (f64, f64, f64) {
        let (p, c) = self.pressure_sound(rho, e);
        (p, c, self.temperature(rho, e))
    }
    /// As [`Self::pressure_sound_temperature`], a tabular model starting its search
    /// from the table cell of the previous lookup in `hint` (same results bit for bit;
    /// neighbouring cells of a row mostly share a table cell). Analytic models ignore it.
    #[inline(always)]
    fn pressure_sound_temperature_hinted(&self, rho: f64, e: f64, hint: &mut table::TableHint) -> (f64, f64, f64) {
        let _ = hint;
        self.pressure_sound_temperature(rho, e)
    }
    /// As [`Self::pressure_sound`], with a search hint (see above).
    #[inline(always)]
    fn pressure_sound_hinted(&self, rho: f64, e: f64, hint: &mut table::TableHint) -> (f64, f64) {
        let _ = hint;
        self.pressure_sound(rho, e)
    }
    /// Specific internal energy (J/kg) that gives pressure `p` at density `rho`.
    fn energy_from_pressure(&self, rho: f64, p: f64) -> f64;
    /// Reference (zero-pressure, or user-stated) density (kg/m³).
    fn reference_density(&self) -> f64;
}

/// All equations of state the solver knows; static dispatch per kernel.
#[derive(Clone, Debug)]
pub enum Eos {
    IdealGas(IdealGas),
    StiffenedGas(StiffenedGas),
    Tillotson(Tillotson),
    MieGruneisen(MieGruneisen),
    /// ANEOS-style (ρ, T) table; clones share the table and its clamp counters.
    Table(table::TableEos),
}

impl Eos {
    /// Stand-in of a solver just read from a checkpoint, replaced by the scene's own
    /// before the solver runs (NaN parameters, so a slip shows at once).
    pub fn unrestored() -> Eos {
        Eos::IdealGas(IdealGas { gamma: f64::NAN, cv: f64::NAN })
    }

    /// Clamps counted by a tabular EOS (None for analytic models).
    pub fn clamps(&self) -> Option<table::ClampCounts> {
        match self {
            Eos::Table(t) => Some(t.clamps()),
            _ => None,
        }
    }

    /// Short name for logs and `check`.
    pub fn kind(&self) -> &'static str {
        match self {
            Eos::IdealGas(_) => "ideal_gas",
            Eos::StiffenedGas(_) => "stiffened_gas",
            Eos::Tillotson(_) => "tillotson",
            Eos::MieGruneisen(_) => "mie_gruneisen",
            Eos::Table(_) => "table",
        }
    }
}

/// Calls `$body` with `$m` bound to the concrete model, so generic kernels are
/// instantiated once per model instead of matching per cell.
#[macro_export]
macro_rules! with_eos {
    ($eos:expr, $m:ident => $body:expr) => {
        match $eos {
            $crate::eos::Eos::IdealGas($m) => $body,
            $crate::eos::Eos::StiffenedGas($m) => $body,
            $crate::eos::Eos::Tillotson($m) => $body,
            $crate::eos::Eos::MieGruneisen($m) => $body,
            $crate::eos::Eos::Table($m) => $body,
        }
    };
}

impl EquationOfState for Eos {
    fn pressure_sound(&self, rho: f64, e: f64) -> (f64, f64) {
        with_eos!(self, m => m.pressure_sound(rho, e))
    }
    fn temperature(&self, rho: f64, e: f64) -> f64 {
        with_eos!(self, m => m.temperature(rho, e))
    }
    fn pressure_sound_temperature(&self, rho: f64, e: f64) -> (f64, f64, f64) {
        with_eos!(self, m => m.pressure_sound_temperature(rho, e))
    }
    fn energy_from_pressure(&self, rho: f64, p: f64) -> f64 {
        with_eos!(self, m => m.energy_from_pressure(rho, p))
    }
    fn reference_density(&self) -> f64 {
        with_eos!(self, m => m.reference_density())
    }
}

/// Square root of a squared sound speed with a floor, so that tension or
/// unphysical states never produce NaN time steps.
#[inline(always)]
pub(crate) fn floored_sound(c2: f64, c_min: f64) -> f64 {
    if c2 > c_min * c_min { c2.sqrt() } else { c_min }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numerical check of c² = (∂P/∂ρ)_e + (P/ρ²)(∂P/∂e)_ρ for every model.
    fn check_sound_speed(eos: &Eos, rho: f64, e: f64) {
        let (p, c) = eos.pressure_sound(rho, e);
        let hr = rho * 1e-6;
        let he = (e.abs() + 1.0) * 1e-6;
        let dpdr = (eos.pressure_sound(rho + hr, e).0 - eos.pressure_sound(rho - hr, e).0) / (2.0 * hr);
        let dpde = (eos.pressure_sound(rho, e + he).0 - eos.pressure_sound(rho, e - he).0) / (2.0 * he);
        let c2 = dpdr + p / (rho * rho) * dpde;
        assert!((c * c - c2).abs() <= 1e-5 * c2.abs(), "{}: c² {} vs numerical {}", eos.kind(), c * c, c2);
    }

    #[test]
    fn sound_speeds_match_thermodynamic_derivative() {
        check_sound_speed(&Eos::IdealGas(IdealGas::new(1.4, 718.0)), 1.2, 2.5e5);
        check_sound_speed(&Eos::StiffenedGas(StiffenedGas::new(4.4, 6e8, 1000.0, 4186.0)), 1010.0, 1.2e6);
        let al = MieGruneisen::new(2703.0, 5350.0, 1.34, 2.0, 900.0, 300.0);
        check_sound_speed(&Eos::MieGruneisen(al.clone()), 3000.0, 1e5);
        check_sound_speed(&Eos::MieGruneisen(al), 2600.0, 1e4);
        let till = Tillotson::new(tillotson::TillotsonParams::aluminium_salec(), 896.0, 300.0);
        check_sound_speed(&Eos::Tillotson(till.clone()), 3000.0, 1e5);
    }

    #[test]
    fn energy_from_pressure_inverts_pressure() {
        let models = [
            Eos::IdealGas(IdealGas::new(1.4, 718.0)),
            Eos::StiffenedGas(StiffenedGas::new(4.4, 6e8, 1000.0, 4186.0)),
            Eos::MieGruneisen(MieGruneisen::new(2703.0, 5350.0, 1.34, 2.0, 900.0, 300.0)),
            Eos::Tillotson(Tillotson::new(tillotson::TillotsonParams::aluminium_salec(), 896.0, 300.0)),
        ];
        for eos in &models {
            let rho = eos.reference_density() * 1.1;
            let p = 2.0e9;
            let e = eos.energy_from_pressure(rho, p);
            let (p2, _) = eos.pressure_sound(rho, e);
            assert!((p2 - p).abs() < 1e-6 * p, "{}: {} vs {}", eos.kind(), p2, p);
        }
    }
}
