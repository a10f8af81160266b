use super::{EquationOfState, floored_sound};

/// Ideal gas, P = (γ − 1) ρ e; thermal model e = c_v T (constant c_v).
#[derive(Clone, Debug)]
pub struct IdealGas {
    /// Ratio of specific heats γ (–).
    pub gamma: f64,
    /// Specific heat at constant volume (J/kg/K).
    pub cv: f64,
}

impl IdealGas {
    pub fn new(gamma: f64, cv: f64) -> Self {
        Self { gamma, cv }
    }
}

impl EquationOfState for IdealGas {
    #[inline(always)]
    fn pressure_sound(&self, rho: f64, e: f64) -> (f64, f64) {
        let p = (self.gamma - 1.0) * rho * e;
        // c² = γ P / ρ = γ (γ − 1) e
        (p, floored_sound(self.gamma * (self.gamma - 1.0) * e, 0.0))
    }
    fn temperature(&self, _rho: f64, e: f64) -> f64 {
        e / self.cv
    }
    fn energy_from_pressure(&self, rho: f64, p: f64) -> f64 {
        p / ((self.gamma - 1.0) * rho)
    }
    fn reference_density(&self) -> f64 {
        1.0
    }
}
