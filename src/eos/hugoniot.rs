//! The principal Hugoniot: one point type for every solver, and the solver on an
//! isochore that tables and the analytic solid model share.
//!
//! A steady shock from the state (ρ₀, e₀, P₀) at rest to density ρ obeys the
//! Rankine–Hugoniot conditions: e − e₀ = ½ (P + P₀)(V₀ − V) (energy),
//! P − P₀ = ρ₀ U_s u_p (momentum) and ρ₀ U_s = ρ (U_s − u_p) (mass). On the isochore ρ
//! the energy condition is one equation in the temperature; [`on_isochore`] solves it.
//! The porous (ε–α) Hugoniot for a given particle velocity, where the density is the
//! unknown, is `analysis::hugoniot`; it returns the same [`HugoniotPoint`].

use serde::Serialize;

/// One state on a principal Hugoniot (SI). Serialised (JSON) with exactly the keys
/// `up, us, pressure, density, distension, temperature`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HugoniotPoint {
    /// Particle velocity jump u_p = √((P − P₀)(V₀ − V)) (m/s).
    pub up: f64,
    /// Shock velocity U_s = V₀ √((P − P₀)/(V₀ − V)) relative to the unshocked material (m/s).
    pub us: f64,
    /// Bulk pressure P (Pa); P_s/α for a porous material.
    pub pressure: f64,
    /// Bulk density ρ = 1/V (kg/m³); the matrix density of a porous one is α ρ.
    pub density: f64,
    /// Distension α = ρ_s/ρ (1 when non-porous or fully compacted).
    pub distension: f64,
    /// Temperature (K).
    pub temperature: f64,
    /// Specific internal energy e (J/kg); not in the JSON output.
    #[serde(skip)]
    pub energy: f64,
}

/// The unshocked state a Hugoniot starts from, at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unshocked {
    /// Density ρ₀ (kg/m³).
    pub density: f64,
    /// Specific internal energy e₀ (J/kg).
    pub energy: f64,
    /// Pressure P₀ (Pa).
    pub pressure: f64,
}

impl Unshocked {
    /// The non-porous point at density `rho` with pressure `p`, energy `e` and
    /// temperature `t`: the velocities follow from the mass and momentum conditions
    /// (0 where P ≤ P₀ or ρ ≤ ρ₀).
    pub fn point(&self, rho: f64, p: f64, e: f64, t: f64) -> HugoniotPoint {
        let (v0, v) = (1.0 / self.density, 1.0 / rho);
        let (dp, dv) = ((p - self.pressure).max(0.0), v0 - v);
        let (up, us) = if dv > 0.0 { ((dp * dv).sqrt(), v0 * (dp / dv).sqrt()) } else { (0.0, 0.0) };
        HugoniotPoint { up, us, pressure: p, density: rho, distension: 1.0, temperature: t, energy: e }
    }
}

/// The Hugoniot state on the isochore `rho` > ρ₀ of a non-porous material whose
/// states along it are `state(x) = (P, e, T)` for a parameter x increasing with
/// temperature. The root of e − e₀ − ½ (P + P₀)(V₀ − V) is taken in the first
/// interval of `nodes` (increasing x) where it changes sign from below, so the
/// lowest-temperature root, and bisected there to the last floating-point digit.
/// `None` for ρ ≤ ρ₀ or when no interval brackets a root.
pub fn on_isochore(from: Unshocked, rho: f64, nodes: &[f64], state: impl Fn(f64) -> (f64, f64, f64)) -> Option<HugoniotPoint> {
    if !(rho > from.density) {
        return None;
    }
    let dv = 1.0 / from.density - 1.0 / rho;
    let residual = |x: f64| {
        let (p, e, _) = state(x);
        e - from.energy - 0.5 * (p + from.pressure) * dv
    };
    let mut below = residual(*nodes.first()?);
    for w in nodes.windows(2) {
        let above = residual(w[1]);
        if below == 0.0 || (below < 0.0 && above > 0.0) {
            let x = if below == 0.0 {
                w[0]
            } else {
                let (lo, hi) = crate::roots::bisect(w[0], w[1], usize::MAX, crate::roots::unseparated, |x| !(residual(x) > 0.0));
                if residual(lo).abs() <= residual(hi).abs() { lo } else { hi }
            };
            let (p, e, t) = state(x);
            return Some(from.point(rho, p, e, t));
        }
        below = above;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ideal gas (γ = 5/3, c_v = 1000 J/kg/K) from (1 kg/m³, 300 K): the strong
    /// shock limit and the exact Hugoniot ρ/ρ₀ = ((γ+1)P + (γ−1)P₀)/((γ−1)P + (γ+1)P₀).
    #[test]
    fn ideal_gas_isochore_gives_the_exact_hugoniot() {
        let (gamma, cv) = (5.0 / 3.0, 1000.0);
        let from = Unshocked { density: 1.0, energy: cv * 300.0, pressure: (gamma - 1.0) * cv * 300.0 };
        let nodes: Vec<f64> = (0..=60).map(|i| 300.0 * 1.2f64.powi(i)).collect();
        for rho in [1.5, 2.5, 3.5, 3.9] {
            let h = on_isochore(from, rho, &nodes, |t| ((gamma - 1.0) * rho * cv * t, cv * t, t)).unwrap();
            let r = h.pressure / from.pressure;
            let exact = ((gamma + 1.0) * r + (gamma - 1.0)) / ((gamma - 1.0) * r + (gamma + 1.0));
            assert!((rho - exact).abs() < 1e-12 * rho, "rho {rho}: exact {exact}");
            assert!((h.pressure - from.pressure - from.density * h.us * h.up).abs() < 1e-9 * h.pressure);
        }
        // beyond the limit (γ+1)/(γ−1) = 4 there is no state
        assert!(on_isochore(from, 4.1, &nodes, |t| ((gamma - 1.0) * 4.1 * cv * t, cv * t, t)).is_none());
        assert!(on_isochore(from, 0.9, &nodes, |t| (0.0, t, t)).is_none());
    }
}
