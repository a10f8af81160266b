use super::{EquationOfState, Isentrope, floored_sound};

/// Parameters of the Tillotson (1962) EOS in SI units, names as in Melosh (1989).
#[derive(Clone, Debug, PartialEq)]
pub struct TillotsonParams {
    /// Reference density ρ0 (kg/m³).
    pub rho0: f64,
    /// a (–).
    pub a: f64,
    /// b (–).
    pub b: f64,
    /// Bulk modulus A (Pa).
    pub bulk_a: f64,
    /// Nonlinear modulus B (Pa).
    pub bulk_b: f64,
    /// E0 (J/kg).
    pub e0: f64,
    /// α (–).
    pub alpha: f64,
    /// β (–).
    pub beta: f64,
    /// Energy of incipient vaporisation E_iv (J/kg).
    pub e_iv: f64,
    /// Energy of complete vaporisation E_cv (J/kg).
    pub e_cv: f64,
}

impl TillotsonParams {
    /// Aluminium as in SALEc's `aluminu.tillotson` (SI).
    pub fn aluminium_salec() -> Self {
        Self { rho0: 2700.0, a: 0.5, b: 1.63, bulk_a: 75.2e9, bulk_b: 65.0e9, e0: 5.0e6, alpha: 5.0, beta: 5.0, e_iv: 3.0e6, e_cv: 13.9e6 }
    }
}

/// Tillotson EOS (docs/physics.md §5.3): compressed branch
/// P_c = (a + b/ω) ρ e + A μ + B μ², expanded branch
/// P_e = a ρ e + [b ρ e/ω + A μ exp(−β(ρ0/ρ − 1))] exp(−α(ρ0/ρ − 1)²), and a linear
/// blend in e between E_iv and E_cv for expanded states; η = ρ/ρ0, μ = η − 1,
/// ω = e/(E0 η²) + 1. The standard form keeps B for η < 1 in the cold term.
/// Sound speed: the analytic compressed-branch formula; expanded and blended states use
/// a central difference of c² = (∂P/∂ρ)_e + (P/ρ²)(∂P/∂e)_ρ; floor ½√(A/ρ0).
/// Temperature: constant c_v about the isentrope through (ρ0, 0, T0) (§5.5).
#[derive(Clone, Debug)]
pub struct Tillotson {
    pub params: TillotsonParams,
    /// Specific heat (J/kg/K).
    pub cv: f64,
    /// Reference temperature (K).
    pub t0: f64,
    c_min: f64,
    isentrope: Isentrope,
}

impl Tillotson {
    pub fn new(params: TillotsonParams, cv: f64, t0: f64) -> Self {
        let c_min = 0.5 * (params.bulk_a / params.rho0).sqrt();
        let placeholder = Isentrope::build(1.0, 1.0, 0.5, 2.0, 0.5, |_, _| 0.0, |_, _| 0.0);
        let mut m = Self { params, cv, t0, c_min, isentrope: placeholder };
        let probe = m.clone();
        let rho0 = m.params.rho0;
        m.isentrope = Isentrope::build(
            rho0,
            t0,
            0.3 * rho0,
            4.0 * rho0,
            2e-3,
            |r, e| probe.pressure(r, e),
            |r, e| {
                let h = (e.abs() + probe.params.e0 * 1e-3) * 1e-6;
                (probe.pressure(r, e + h) - probe.pressure(r, e - h)) / (2.0 * h * r)
            },
        );
        m
    }

    fn compressed(&self, rho: f64, e: f64) -> f64 {
        let p = &self.params;
        let eta = rho / p.rho0;
        let mu = eta - 1.0;
        let omega = e / (p.e0 * eta * eta) + 1.0;
        (p.a + p.b / omega) * rho * e + p.bulk_a * mu + p.bulk_b * mu * mu
    }

    fn expanded(&self, rho: f64, e: f64) -> f64 {
        let p = &self.params;
        let eta = rho / p.rho0;
        let mu = eta - 1.0;
        let omega = e / (p.e0 * eta * eta) + 1.0;
        let z = p.rho0 / rho - 1.0;
        p.a * rho * e + (p.b * rho * e / omega + p.bulk_a * mu * (-p.beta * z).exp()) * (-p.alpha * z * z).exp()
    }

    /// Pressure (Pa) with the branch selection of Tillotson (1962).
    pub fn pressure(&self, rho: f64, e: f64) -> f64 {
        let p = &self.params;
        if rho >= p.rho0 || e <= p.e_iv {
            self.compressed(rho, e)
        } else if e >= p.e_cv {
            self.expanded(rho, e)
        } else {
            ((e - p.e_iv) * self.expanded(rho, e) + (p.e_cv - e) * self.compressed(rho, e)) / (p.e_cv - p.e_iv)
        }
    }
}

impl EquationOfState for Tillotson {
    fn pressure_sound(&self, rho: f64, e: f64) -> (f64, f64) {
        let p = &self.params;
        if rho >= p.rho0 || e <= p.e_iv {
            let pc = self.compressed(rho, e);
            let eta = rho / p.rho0;
            let mu = eta - 1.0;
            let omega = e / (p.e0 * eta * eta) + 1.0;
            let c2 = (p.bulk_a + 2.0 * p.bulk_b * mu) / p.rho0
                + p.a * e
                + p.b * e * (3.0 * omega - 2.0) / (omega * omega)
                + pc / rho * (p.a + p.b / (omega * omega));
            return (pc, floored_sound(c2, self.c_min));
        }
        let pr = self.pressure(rho, e);
        let hr = rho * 1e-6;
        let he = (e.abs() + p.e0 * 1e-3) * 1e-6;
        let dpdr = (self.pressure(rho + hr, e) - self.pressure(rho - hr, e)) / (2.0 * hr);
        let dpde = (self.pressure(rho, e + he) - self.pressure(rho, e - he)) / (2.0 * he);
        (pr, floored_sound(dpdr + pr / (rho * rho) * dpde, self.c_min))
    }
    fn temperature(&self, rho: f64, e: f64) -> f64 {
        let (es, ts) = self.isentrope.at(rho);
        ts + (e - es) / self.cv
    }
    fn energy_from_pressure(&self, rho: f64, p_target: f64) -> f64 {
        // P is increasing in e on every branch; bracket and bisect (then secant polish).
        let (mut lo, mut hi) = (-self.params.e0, self.params.e0);
        while self.pressure(rho, lo) > p_target && lo > -1e3 * self.params.e0 {
            lo *= 2.0;
        }
        while self.pressure(rho, hi) < p_target && hi < 1e3 * self.params.e0 {
            hi *= 2.0;
        }
        let converged = |lo: f64, hi: f64| hi - lo <= 1e-13 * hi.abs().max(1.0);
        let (lo, hi) = crate::roots::bisect(lo, hi, 200, converged, |e| self.pressure(rho, e) < p_target);
        0.5 * (lo + hi)
    }
    fn reference_density(&self) -> f64 {
        self.params.rho0
    }
}
