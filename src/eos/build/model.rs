//! The analytic solid model itself: derived constants (cold reference state,
//! Thomas–Fermi constants, cold-curve polynomials), the thermodynamic state at (ρ, T),
//! and the principal Hugoniot. Equations and sources: `eos::build` module docs.

use std::fmt;

use super::params::SolidParams;
use super::special::{debye3, exp_int3, ln_one_minus_exp_neg, x_over_expm1};

/// The principal-Hugoniot state: one type for every Hugoniot solver.
pub use crate::eos::hugoniot::HugoniotPoint;

/// Reduced Planck constant (J s), CODATA 2018.
const HBAR: f64 = 1.054_571_817e-34;
/// Electron mass (kg), CODATA 2018.
const ELECTRON_MASS: f64 = 9.109_383_701_5e-31;
/// Bohr radius (m), CODATA 2018.
const BOHR_RADIUS: f64 = 5.291_772_109_03e-11;

/// Sound-speed floor (m/s) written wherever the model's c_s² = (∂P/∂ρ)_S is below
/// its square: the mechanically unstable (spinodal) part of the tension region, where
/// (∂P/∂ρ)_T < 0 at low temperature, and the zero-temperature edge of the mixed-phase
/// plateau, where the cold pressure is flat. The same value as the table lookup's
/// default floor (`eos::table::DEFAULT_SOUND_FLOOR`).
pub const SOUND_SPEED_FLOOR: f64 = 1.0;

/// Why a parameter set cannot be turned into a model.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildError {
    pub reason: String,
}

impl BuildError {
    fn new(reason: impl Into<String>) -> Self {
        BuildError { reason: reason.into() }
    }
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "eos build: {}", self.reason)
    }
}

impl std::error::Error for BuildError {}

/// Every thermodynamic quantity of the model at one (ρ, T).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermoState {
    /// Pressure P = −∂F/∂V (Pa).
    pub p: f64,
    /// Specific internal energy E = F − T ∂F/∂T (J/kg).
    pub e: f64,
    /// Specific entropy S = −∂F/∂T (J kg⁻¹ K⁻¹).
    pub s: f64,
    /// Specific Helmholtz free energy F (J/kg).
    pub f: f64,
    /// Adiabatic sound speed √max(c_s², floor²) (m/s).
    pub cs: f64,
    /// c_s² = (∂P/∂ρ)_S before the floor (m²/s²); negative in unstable states.
    pub cs2: f64,
    /// Isochoric heat capacity C_v = (∂E/∂T)_ρ (J kg⁻¹ K⁻¹).
    pub cv: f64,
    /// (∂P/∂T)_ρ = Γ ρ C_v (Pa/K).
    pub dp_dt: f64,
    /// (∂P/∂ρ)_T (m²/s²).
    pub dp_drho: f64,
    /// Grüneisen parameter Γ(ρ).
    pub gamma: f64,
    /// Debye temperature θ(ρ) (K).
    pub theta: f64,
    /// Cold (T = 0) pressure P_c(ρ) (Pa).
    pub p_cold: f64,
    /// Cold energy E_c(ρ) (J/kg).
    pub e_cold: f64,
}

/// The compressed cold curve above ρ₀₀ in η = ρ/ρ₀₀:
/// P_c(η) = C₃₂ η^{5/3} exp(−C₃₃ η^{−1/3}) − (c₀ + c₁ η^{1/3} + c₂ η^{2/3}).
#[derive(Clone, Debug)]
struct TfBranch {
    /// Polynomial coefficients c₀, c₁, c₂ (Pa).
    c: [f64; 3],
    /// Lower end of the branch in η and the cold energy there (J/kg).
    eta_from: f64,
    e_from: f64,
}

/// Mixed-phase plateau and high-pressure branch of a solid–solid transition.
#[derive(Clone, Debug)]
struct Transition {
    eta1: f64,
    eta2: f64,
    pressure: f64,
    /// Cold energy at η₁ (J/kg).
    e1: f64,
    high: TfBranch,
}

/// The analytic solid model for one parameter set, with all derived constants.
#[derive(Clone, Debug)]
pub struct SolidModel {
    params: SolidParams,
    /// N k_B (J kg⁻¹ K⁻¹).
    nk: f64,
    /// Cold zero-pressure density ρ₀₀ (kg/m³).
    rho00: f64,
    /// Cold bulk modulus at ρ₀₀, B₀₀ = ρ dP_c/dρ (Pa).
    b00: f64,
    /// Expanded branch P_c = A(ηᵐ − ηⁿ): A (Pa), m, n.
    lj_a: f64,
    lj_m: f64,
    lj_n: f64,
    /// Thomas–Fermi constant C₃₂ (Pa) and TFD exponent constant C₃₃ (dimensionless).
    c32: f64,
    c33: f64,
    /// Low-pressure compressed branch (from ρ₀₀).
    low: TfBranch,
    transition: Option<Transition>,
    /// E(ρ₀, T₀) (J/kg).
    e_ref: f64,
}

/// Solves the 3×3 linear system `a x = b` by Gaussian elimination with partial pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let piv = (col..3).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if !(a[piv][col].abs() > 0.0) {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..3 {
            let f = a[row][col] / a[col][col];
            for k in col..3 {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let mut s = b[row];
        for k in row + 1..3 {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Basis functions η^{k/3} (k = 0, 1, 2) of the cold-curve polynomial and their first
/// and second η-derivatives.
fn basis(eta: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let a = [0.0, 1.0 / 3.0, 2.0 / 3.0];
    let f = a.map(|a| eta.powf(a));
    let d1 = a.map(|a| a * eta.powf(a - 1.0));
    let d2 = a.map(|a| a * (a - 1.0) * eta.powf(a - 2.0));
    (f, d1, d2)
}

fn check_positive(name: &str, v: f64) -> Result<(), BuildError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(BuildError::new(format!("{name} must be a positive finite number, got {v}"))) }
}

impl SolidModel {
    /// Derives every constant of the model from the parameter set.
    ///
    /// 1. ρ₀₀ and B₀₀ from the reference state: P(ρ₀, T₀) = P₀ and c_s(ρ₀, T₀) = C₀
    ///    (2-D Newton iteration; ρ₀ < ρ₀₀ lies on the expanded branch, so only that
    ///    branch and the thermal terms enter).
    /// 2. The expanded branch from B₀₀ and the cohesive energy.
    /// 3. C₃₂ and C₃₃ from composition and ρ₀₀; the low-pressure polynomial from
    ///    P_c(1) = 0, dP_c/dη(1) = B₀₀ and either P_c(η₁) = D3 (transition) or
    ///    K′ = 4S₁ − 1 at ρ₀₀ (no transition); the high-pressure polynomial from D3–D5.
    /// 4. Checks that the cold pressure rises monotonically on every compressed branch.
    pub fn new(params: &SolidParams) -> Result<SolidModel, BuildError> {
        let p = params;
        for (name, v) in [
            ("rho0", p.rho0),
            ("t0", p.t0),
            ("c0", p.c0),
            ("gamma0", p.gamma0),
            ("theta0", p.theta0),
            ("atoms_per_formula", p.atoms_per_formula),
            ("molar_mass", p.molar_mass),
            ("mean_z", p.mean_z),
            ("cohesive_energy", p.cohesive_energy),
        ] {
            check_positive(name, v)?;
        }
        if !(p.gamma_inf.is_finite() && p.gamma_inf >= 0.0) {
            return Err(BuildError::new(format!("gamma_inf must be >= 0, got {}", p.gamma_inf)));
        }
        if !p.p0.is_finite() {
            return Err(BuildError::new(format!("p0 must be finite, got {}", p.p0)));
        }
        if !(p.expansion_exponent.is_finite() && p.expansion_exponent > 1.0) {
            return Err(BuildError::new(format!(
                "expansion_exponent must be > 1 (so that P -> 0 and E -> cohesive energy as rho -> 0), got {}",
                p.expansion_exponent
            )));
        }
        // Γ must stay positive on the expanded branch (it is a quadratic in η there).
        for i in 0..=100 {
            let eta = i as f64 / 100.0;
            let g = 1.0 + (3.0 * p.gamma0 - 2.0) * eta + (1.0 - 2.0 * p.gamma0) * eta * eta;
            if !(g > 0.0) {
                return Err(BuildError::new(format!("gamma0 = {} makes the expanded-state Grueneisen parameter non-positive at rho/rho0 = {eta}", p.gamma0)));
            }
        }
        if let Some(tr) = &p.transition {
            for (name, v) in [
                ("transition.rho_start", tr.rho_start),
                ("transition.rho_end", tr.rho_end),
                ("transition.pressure", tr.pressure),
                ("transition.dp_deta", tr.dp_deta),
            ] {
                check_positive(name, v)?;
            }
            if !tr.d2p_deta2.is_finite() {
                return Err(BuildError::new("transition.d2p_deta2 must be finite"));
            }
            if !(tr.rho_start > p.rho0 && tr.rho_end > tr.rho_start) {
                return Err(BuildError::new(format!(
                    "transition densities must satisfy rho0 < rho_start < rho_end, got {} < {} < {}",
                    p.rho0, tr.rho_start, tr.rho_end
                )));
            }
        }

        let nk = p.n_kb();
        let mut model = SolidModel {
            params: p.clone(),
            nk,
            rho00: p.rho0,
            b00: p.rho0 * p.c0 * p.c0,
            lj_a: 0.0,
            lj_m: 0.0,
            lj_n: p.expansion_exponent,
            c32: 0.0,
            c33: 0.0,
            low: TfBranch { c: [0.0; 3], eta_from: 1.0, e_from: 0.0 },
            transition: None,
            e_ref: 0.0,
        };
        model.solve_reference()?;
        model.set_compressed()?;
        model.check_monotone()?;
        model.e_ref = model.state(p.rho0, p.t0).e;
        Ok(model)
    }

    /// The parameters the model was made from.
    pub fn params(&self) -> &SolidParams {
        &self.params
    }

    /// Cold zero-pressure density ρ₀₀ (kg/m³).
    pub fn cold_reference_density(&self) -> f64 {
        self.rho00
    }

    /// Cold bulk modulus B₀₀ at ρ₀₀ (Pa).
    pub fn cold_bulk_modulus(&self) -> f64 {
        self.b00
    }

    /// Exponents (m, n) and amplitude A (Pa) of the expanded cold curve A(ηᵐ − ηⁿ).
    pub fn expansion_constants(&self) -> (f64, f64, f64) {
        (self.lj_m, self.lj_n, self.lj_a)
    }

    /// Thomas–Fermi constant C₃₂ (Pa) and TFD exponent C₃₃ of the compressed branch.
    pub fn thomas_fermi_constants(&self) -> (f64, f64) {
        (self.c32, self.c33)
    }

    /// Specific internal energy at the reference state (J/kg).
    pub fn reference_energy(&self) -> f64 {
        self.e_ref
    }

    /// Densities (kg/m³) where the cold curve's slope dP_c/dρ is discontinuous: the
    /// ends of the mixed-phase plateau. Finite-difference checks should not straddle them.
    pub fn kinks(&self) -> Vec<f64> {
        match &self.transition {
            Some(t) => vec![t.eta1 * self.rho00, t.eta2 * self.rho00],
            None => Vec::new(),
        }
    }

    /// Sets ρ₀₀, B₀₀ and the expanded-branch constants that follow from them.
    fn set_expanded(&mut self, rho00: f64, b00: f64) -> Result<(), BuildError> {
        let n = self.lj_n;
        // A(m−n) = B₀₀ and A/ρ₀₀ (1/(n−1) − 1/(m−1)) = E_coh  ⇒  (m−1)(n−1) = B₀₀/(ρ₀₀ E_coh).
        let q = b00 / (rho00 * self.params.cohesive_energy);
        let m = 1.0 + q / (n - 1.0);
        if !(m > n) {
            return Err(BuildError::new(format!(
                "the cohesive energy {:e} J/kg is too large for expansion exponent n = {n}: the expanded cold \
                 curve needs B00/(rho00 E_coh) = {q} > (n-1)^2 = {}",
                self.params.cohesive_energy,
                (n - 1.0) * (n - 1.0)
            )));
        }
        self.rho00 = rho00;
        self.b00 = b00;
        self.lj_m = m;
        self.lj_a = b00 / (m - n);
        Ok(())
    }

    /// Solves for the (ρ₀₀, B₀₀) that reproduce P₀ and C₀ at (ρ₀, T₀).
    fn solve_reference(&mut self) -> Result<(), BuildError> {
        let p = self.params.clone();
        let (g0, dgr0, _) = self.gamma_theta(p.rho0);
        let th = self.thermal(p.rho0, p.t0);
        let pth = g0 * p.rho0 * th.e;
        let k0 = p.rho0 * p.c0 * p.c0;
        if !(pth > p.p0) {
            return Err(BuildError::new(format!(
                "reference pressure {:e} Pa is not below the thermal pressure {:e} Pa at (rho0, T0): no cold \
                 reference state (rho00 > rho0) exists",
                p.p0, pth
            )));
        }
        // residuals, scaled to O(1)
        let residual = |model: &mut SolidModel, r00: f64, b: f64| -> Result<[f64; 2], BuildError> {
            model.set_expanded(r00, b)?;
            let c = model.cold(p.rho0);
            let r1 = (c.p + pth - p.p0) / k0;
            let r2 = (c.dp_drho + dgr0 * th.e + g0 * g0 * th.e - p.c0 * p.c0) / (p.c0 * p.c0);
            Ok([r1, r2])
        };
        let mut r00 = p.rho0 * (1.0 + (pth - p.p0) / k0);
        let mut b = k0;
        for _ in 0..100 {
            let f = residual(self, r00, b)?;
            let (h1, h2) = (r00 * 1e-7, b * 1e-7);
            let fa = residual(self, r00 + h1, b)?;
            let fb = residual(self, r00, b + h2)?;
            let j = [[(fa[0] - f[0]) / h1, (fb[0] - f[0]) / h2], [(fa[1] - f[1]) / h1, (fb[1] - f[1]) / h2]];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if !(det.abs() > 0.0) {
                break;
            }
            let mut d0 = -(f[0] * j[1][1] - f[1] * j[0][1]) / det;
            let mut d1 = -(j[0][0] * f[1] - j[1][0] * f[0]) / det;
            // damp to at most 2 % per step
            let s = (d0.abs() / (0.02 * r00)).max(d1.abs() / (0.02 * b)).max(1.0);
            d0 /= s;
            d1 /= s;
            r00 += d0;
            b += d1;
            if d0.abs() < 1e-14 * r00 && d1.abs() < 1e-14 * b {
                break;
            }
        }
        let f = residual(self, r00, b)?;
        if !(f[0].abs() < 1e-10 && f[1].abs() < 1e-10 && r00 > p.rho0) {
            return Err(BuildError::new(format!("could not match the reference state: residuals {:e}, {:e}, rho00 = {r00}", f[0], f[1])));
        }
        Ok(())
    }

    /// Thomas–Fermi term X(η) = C₃₂ η^{5/3} e^{−C₃₃ η^{−1/3}} and its first two η-derivatives.
    fn tf_term(&self, eta: f64) -> (f64, f64, f64) {
        let c33 = self.c33;
        let e13 = eta.cbrt();
        let ex = self.c32 * (-c33 / e13).exp();
        let x = ex * eta * e13 * e13;
        let g = 5.0 / 3.0 * e13 * e13 + c33 / 3.0 * e13;
        let x1 = ex * g;
        let x2 = ex * (c33 / 3.0 * g / (eta * e13) + 10.0 / 9.0 / e13 + c33 / 9.0 / (e13 * e13));
        (x, x1, x2)
    }

    /// Antiderivative G(η) of P_c(η)/η² on a compressed branch with coefficients `c`:
    /// G = 3C₃₂ η^{2/3} E₃(C₃₃ η^{−1/3}) + c₀/η + (3/2) c₁ η^{−2/3} + 3 c₂ η^{−1/3}.
    fn tf_antiderivative(&self, c: &[f64; 3], eta: f64) -> f64 {
        let e13 = eta.cbrt();
        3.0 * self.c32 * e13 * e13 * exp_int3(self.c33 / e13) + c[0] / eta + 1.5 * c[1] / (e13 * e13) + 3.0 * c[2] / e13
    }

    fn set_compressed(&mut self) -> Result<(), BuildError> {
        // Thomas–Fermi free-electron pressure at ρ₀₀: (3π²)^{2/3} ħ²/(5 mₑ) n_e^{5/3},
        // n_e = Z̄ N ρ₀₀ (Thompson & Lauson 1972 eq. 3.5).
        let n_atoms = self.params.atoms_per_kg() * self.rho00; // 1/m³
        let z = self.params.mean_z;
        let pi = std::f64::consts::PI;
        self.c32 = (3.0 * pi * pi).powf(2.0 / 3.0) * HBAR * HBAR / (5.0 * ELECTRON_MASS) * (z * n_atoms).powf(5.0 / 3.0);
        // Thomas–Fermi–Dirac exponent (Thompson & Lauson 1972 eq. 3.6), written with the
        // Bohr radius: C₃₃ = (18 Z^{1/3}/5 + 11/(12π²Z)^{1/3}) / (3.6 π a₀ (2n)^{1/3}).
        self.c33 = (3.6 * z.cbrt() + 11.0 / (12.0 * pi * pi * z).cbrt()) / (3.6 * pi * BOHR_RADIUS * (2.0 * n_atoms).cbrt());

        let (x1, dx1, d2x1) = self.tf_term(1.0);
        let (f1, g1, h1) = basis(1.0);
        let mut rows = [f1, g1, [0.0; 3]];
        let mut rhs = [x1, dx1 - self.b00, 0.0];
        match &self.params.transition {
            Some(tr) => {
                let eta1 = tr.rho_start / self.rho00;
                let (xe, _, _) = self.tf_term(eta1);
                rows[2] = basis(eta1).0;
                rhs[2] = xe - tr.pressure;
            }
            None => {
                let kp = 4.0 * self.params.s1 - 1.0;
                rows[2] = h1;
                rhs[2] = d2x1 - self.b00 * (kp - 1.0);
            }
        }
        let c = solve3(rows, rhs).ok_or_else(|| BuildError::new("singular system for the low-pressure cold curve"))?;
        self.low = TfBranch { c, eta_from: 1.0, e_from: 0.0 };

        self.transition = None;
        if let Some(tr) = self.params.transition.clone() {
            let eta1 = tr.rho_start / self.rho00;
            let eta2 = tr.rho_end / self.rho00;
            let e1 = self.cold_energy_on(&self.low, eta1);
            let e2 = e1 + tr.pressure * (1.0 / tr.rho_start - 1.0 / tr.rho_end);
            let (x2, dx2, d2x2) = self.tf_term(eta2);
            let (f2, g2, h2) = basis(eta2);
            let ch = solve3([f2, g2, h2], [x2 - tr.pressure, dx2 - tr.dp_deta, d2x2 - tr.d2p_deta2])
                .ok_or_else(|| BuildError::new("singular system for the high-pressure cold curve"))?;
            self.transition = Some(Transition { eta1, eta2, pressure: tr.pressure, e1, high: TfBranch { c: ch, eta_from: eta2, e_from: e2 } });
        }
        Ok(())
    }

    fn check_monotone(&self) -> Result<(), BuildError> {
        let (lo_end, hi) = match &self.transition {
            Some(t) => (t.eta1, Some((t.eta2, 100.0))),
            None => (100.0, None),
        };
        let check = |a: f64, b: f64, what: &str| -> Result<(), BuildError> {
            let n = 2000;
            for i in 0..=n {
                let eta = a * (b / a).powf(i as f64 / n as f64);
                let c = self.cold(eta * self.rho00 * (1.0 + 1e-12));
                if !(c.dp_drho > 0.0) {
                    return Err(BuildError::new(format!(
                        "the {what} cold curve is not increasing at rho = {:.6e} kg/m^3 (dP/drho = {:e})",
                        eta * self.rho00,
                        c.dp_drho
                    )));
                }
            }
            Ok(())
        };
        check(1.0, lo_end * (1.0 - 1e-9), "low-pressure")?;
        if let Some((a, b)) = hi {
            check(a * (1.0 + 1e-9), b, "high-pressure")?;
        }
        Ok(())
    }

    fn cold_energy_on(&self, br: &TfBranch, eta: f64) -> f64 {
        br.e_from + (self.tf_antiderivative(&br.c, eta) - self.tf_antiderivative(&br.c, br.eta_from)) / self.rho00
    }

    fn cold_on(&self, br: &TfBranch, eta: f64) -> Cold {
        let (x, dx, _) = self.tf_term(eta);
        let (f, g, _) = basis(eta);
        let p = x - (br.c[0] * f[0] + br.c[1] * f[1] + br.c[2] * f[2]);
        let dp = dx - (br.c[0] * g[0] + br.c[1] * g[1] + br.c[2] * g[2]);
        Cold { p, dp_drho: dp / self.rho00, e: self.cold_energy_on(br, eta) }
    }

    /// Cold (T = 0) pressure, its density derivative and the cold energy at ρ.
    fn cold(&self, rho: f64) -> Cold {
        let eta = rho / self.rho00;
        if eta <= 1.0 {
            let (a, m, n) = (self.lj_a, self.lj_m, self.lj_n);
            let em1 = eta.powf(m - 1.0);
            let en1 = eta.powf(n - 1.0);
            return Cold {
                p: a * (em1 - en1) * eta,
                dp_drho: a * (m * em1 - n * en1) / self.rho00,
                e: a / self.rho00 * ((em1 - 1.0) / (m - 1.0) - (en1 - 1.0) / (n - 1.0)),
            };
        }
        match &self.transition {
            Some(t) if eta > t.eta1 => {
                if eta <= t.eta2 {
                    Cold { p: t.pressure, dp_drho: 0.0, e: t.e1 + t.pressure * (eta - t.eta1) / (self.rho00 * eta * t.eta1) }
                } else {
                    self.cold_on(&t.high, eta)
                }
            }
            _ => self.cold_on(&self.low, eta),
        }
    }

    /// Γ(ρ), d(Γρ)/dρ and θ(ρ) (ANEOS forms; module docs).
    fn gamma_theta(&self, rho: f64) -> (f64, f64, f64) {
        let p = &self.params;
        let eta = rho / p.rho0;
        if eta <= 1.0 {
            let a = 3.0 * p.gamma0 - 2.0;
            let b = 1.0 - 2.0 * p.gamma0;
            let g = 1.0 + a * eta + b * eta * eta;
            let dgr = 1.0 + 2.0 * a * eta + 3.0 * b * eta * eta;
            let theta = p.theta0 * eta * (a * (eta - 1.0) + 0.5 * b * (eta * eta - 1.0)).exp();
            (g, dgr, theta)
        } else {
            let x = 1.0 / eta;
            let gi = p.gamma_inf;
            let g = p.gamma0 * x + gi * (1.0 - x) * (1.0 - x);
            let dgr = gi * (1.0 - x * x);
            let theta = p.theta0 * (p.gamma0 * (1.0 - x) + gi * (eta.ln() - 2.0 * (1.0 - x) + 0.5 * (1.0 - x * x))).exp();
            (g, dgr, theta)
        }
    }

    /// Debye thermal terms at (ρ, T).
    fn thermal(&self, rho: f64, t: f64) -> Thermal {
        let (_, _, theta) = self.gamma_theta(rho);
        if !(t > 0.0) {
            return Thermal { e: 0.0, cv: 0.0, s: 0.0, f: 0.0 };
        }
        let x = theta / t;
        let d = debye3(x);
        let nk = self.nk;
        let e = 3.0 * nk * t * d;
        let cv = 3.0 * nk * (4.0 * d - 3.0 * x_over_expm1(x));
        let l = ln_one_minus_exp_neg(x);
        let s = nk * (4.0 * d - 3.0 * l);
        let f = nk * t * (3.0 * l - d);
        Thermal { e, cv, s, f }
    }

    /// The full thermodynamic state at density `rho` (kg/m³) and temperature `t` (K).
    pub fn state(&self, rho: f64, t: f64) -> ThermoState {
        let c = self.cold(rho);
        let (g, dgr, theta) = self.gamma_theta(rho);
        let th = self.thermal(rho, t);
        let p = c.p + g * rho * th.e;
        let dp_dt = g * rho * th.cv;
        // (∂E_th/∂ρ)_T = Γ (E_th − T C_v)/ρ
        let dp_drho = c.dp_drho + dgr * th.e + g * g * (th.e - t.max(0.0) * th.cv);
        let cs2 = c.dp_drho + (dgr + g * g) * th.e;
        let cs = if cs2 > SOUND_SPEED_FLOOR * SOUND_SPEED_FLOOR { cs2.sqrt() } else { SOUND_SPEED_FLOOR };
        ThermoState { p, e: c.e + th.e, s: th.s, f: c.e + th.f, cs, cs2, cv: th.cv, dp_dt, dp_drho, gamma: g, theta, p_cold: c.p, e_cold: c.e }
    }

    /// The principal Hugoniot state at density `rho` > ρ₀: the temperature that solves
    /// the Rankine–Hugoniot energy equation E − E₀ = ½(P + P₀)(V₀ − V) from the reference
    /// state ([`crate::eos::hugoniot::on_isochore`], bisected in ln T between 1e-3 K and
    /// 1e9 K). `None` for ρ ≤ ρ₀ or when no root is bracketed (beyond the maximum
    /// compression 1 + 2/Γ).
    pub fn hugoniot(&self, rho: f64) -> Option<HugoniotPoint> {
        let p = &self.params;
        let from = crate::eos::hugoniot::Unshocked { density: p.rho0, energy: self.e_ref, pressure: p.p0 };
        let nodes = [1e-3f64.ln(), 1e9f64.ln()];
        crate::eos::hugoniot::on_isochore(from, rho, &nodes, |ln_t| {
            let t = ln_t.exp();
            let s = self.state(rho, t);
            (s.p, s.e, t)
        })
    }
}

#[derive(Clone, Copy, Debug)]
struct Cold {
    p: f64,
    dp_drho: f64,
    e: f64,
}

#[derive(Clone, Copy, Debug)]
struct Thermal {
    e: f64,
    cv: f64,
    s: f64,
    f: f64,
}

#[cfg(test)]
mod tests {
    use super::super::params::{dunite, serpentine};
    use super::*;

    fn models() -> Vec<SolidModel> {
        vec![SolidModel::new(&dunite()).unwrap(), SolidModel::new(&serpentine()).unwrap()]
    }

    #[test]
    fn reference_state_is_matched() {
        for m in models() {
            let p = m.params().clone();
            let s = m.state(p.rho0, p.t0);
            assert!((s.p - p.p0).abs() < 1.0, "{}: P(rho0, T0) = {}", p.name, s.p);
            assert!((s.cs - p.c0).abs() < 1e-6 * p.c0, "{}: cs(rho0, T0) = {}", p.name, s.cs);
            assert!(m.cold_reference_density() > p.rho0);
            // cold curve: zero pressure and energy at rho00, and E -> cohesive energy as rho -> 0
            let c = m.cold(m.cold_reference_density());
            assert!(c.p.abs() < 1e-3 && c.e.abs() < 1e-9, "{:?}", c);
            let far = m.cold(1e-9 * p.rho0);
            assert!((far.e - p.cohesive_energy).abs() < 1e-3 * p.cohesive_energy && far.p.abs() < 1.0);
        }
    }

    #[test]
    fn thomas_fermi_constants_match_the_aneos_listing() {
        // The ANEOS listings (data/maneos/*.ANEOS.OUTPUT, DATA ARRAY)
        // give C32 = 2.3257e13 dyn/cm², C33 = 2.5158 (dunite) and 1.4923e13, 2.3753
        // (serpentine) for their own rho00 and atoms/gram; ours differ only through
        // rho00 and the composition (mean Z from the formula): within 0.2 %.
        let m = models();
        let (c32, c33) = m[0].thomas_fermi_constants();
        assert!((c32 / 2.3257e12 - 1.0).abs() < 2e-3 && (c33 / 2.5158 - 1.0).abs() < 2e-3, "{c32} {c33}");
        let (c32, c33) = m[1].thomas_fermi_constants();
        assert!((c32 / 1.4923e12 - 1.0).abs() < 2e-3 && (c33 / 2.3753 - 1.0).abs() < 2e-3, "{c32} {c33}");
    }

    #[test]
    fn cold_curve_is_continuous_with_continuous_energy() {
        for m in models() {
            let r00 = m.cold_reference_density();
            let mut joints = vec![r00];
            joints.extend(m.kinks());
            for r in joints {
                let a = m.cold(r * (1.0 - 1e-12));
                let b = m.cold(r * (1.0 + 1e-12));
                // the points are 2e-12 ρ apart, so allow the slope's share (≈ 2e-12 B₀₀)
                let tol = 1e-9 * (a.p.abs() + m.cold_bulk_modulus());
                assert!((a.p - b.p).abs() < tol, "P jump at {r}: {} {}", a.p, b.p);
                assert!((a.e - b.e).abs() < 1e-6 * (1.0 + a.e.abs()), "E jump at {r}: {} {}", a.e, b.e);
            }
            // the deck's transition data are met: P_c(D1) = P_c(D2) = D3 and, at D2 on the
            // high-pressure side, dP_c/dη = D4 and d²P_c/dη² = D5 (centred differences)
            if let Some(tr) = &m.params().transition {
                assert!((m.cold(tr.rho_start * (1.0 - 1e-12)).p / tr.pressure - 1.0).abs() < 1e-9);
                let h = 1e-4;
                let pe = |eta: f64| m.cold((tr.rho_end / r00 + eta) * r00).p;
                let d1 = (pe(2.0 * h) - pe(0.0)) / (2.0 * h) - h * (pe(2.0 * h) - 2.0 * pe(h) + pe(0.0)) / (h * h);
                let d2 = (pe(3.0 * h) - 2.0 * pe(2.0 * h) + pe(h)) / (h * h);
                assert!((pe(1e-12) / tr.pressure - 1.0).abs() < 1e-9);
                assert!((d1 / tr.dp_deta - 1.0).abs() < 1e-4, "dP/deta at D2: {d1} vs {}", tr.dp_deta);
                assert!((d2 - tr.d2p_deta2).abs() < 1e-2 * tr.d2p_deta2.abs() + 2e-3 * tr.dp_deta, "{d2}");
            }
            // slope continuous at rho00 (bulk modulus B00 on both sides)
            let a = m.cold(r00 * (1.0 - 1e-10));
            let b = m.cold(r00 * (1.0 + 1e-10));
            assert!((a.dp_drho / b.dp_drho - 1.0).abs() < 1e-6);
            assert!((b.dp_drho * r00 / m.cold_bulk_modulus() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        // P = ρ² ∂F/∂ρ, S = −∂F/∂T, E = F + TS, Cv = ∂E/∂T, (∂P/∂ρ)_T, and the
        // adiabatic sound speed from P along an isentrope.
        for m in models() {
            let p = m.params().clone();
            for &(rho, t) in &[(0.7 * p.rho0, 500.0), (1.1 * p.rho0, 300.0), (1.3 * p.rho0, 2000.0), (5.0 * p.rho0, 1e4)] {
                let s = m.state(rho, t);
                let h = rho * 1e-6;
                let dfdr = (m.state(rho + h, t).f - m.state(rho - h, t).f) / (2.0 * h);
                assert!((rho * rho * dfdr - s.p).abs() < 1e-6 * s.p.abs().max(1e8), "P at {rho} {t}");
                let ht = t * 1e-6;
                let dfdt = (m.state(rho, t + ht).f - m.state(rho, t - ht).f) / (2.0 * ht);
                assert!((-dfdt - s.s).abs() < 1e-6 * s.s.abs(), "S at {rho} {t}");
                assert!((s.f + t * s.s - s.e).abs() < 1e-9 * s.e.abs());
                let dedt = (m.state(rho, t + ht).e - m.state(rho, t - ht).e) / (2.0 * ht);
                assert!((dedt - s.cv).abs() < 1e-6 * s.cv, "Cv at {rho} {t}");
                let dpdr = (m.state(rho + h, t).p - m.state(rho - h, t).p) / (2.0 * h);
                assert!((dpdr - s.dp_drho).abs() < 1e-5 * s.dp_drho.abs().max(1e6), "dP/drho at {rho} {t}");
                // isentrope: T(ρ ± h) such that S = S(ρ, T)
                let t_at = |r: f64| {
                    let (lo, hi) = crate::roots::bisect(t * 0.5, t * 2.0, 200, crate::roots::never, |tt| !(m.state(r, tt).s > s.s));
                    0.5 * (lo + hi)
                };
                let hs = rho * 1e-5;
                let c2 = (m.state(rho + hs, t_at(rho + hs)).p - m.state(rho - hs, t_at(rho - hs)).p) / (2.0 * hs);
                assert!((c2 - s.cs2).abs() < 1e-5 * s.cs2.abs(), "cs2 at {rho} {t}: {c2} vs {}", s.cs2);
            }
        }
    }

    #[test]
    fn without_a_transition_the_hugoniot_starts_on_the_linear_us_up_law() {
        // K′ = 4S₁ − 1 at ρ₀₀ gives dUs/dup ≈ S₁ at the start. Measured: Us is 0.2–0.8 %
        // above C₀ + S₁ up up to 5 % compression (the first 0.3 % of compression, ρ₀ → ρ₀₀,
        // runs on the stiffer expanded branch), 1.3–1.5 % at 10 %.
        for mut p in [dunite(), serpentine()] {
            p.transition = None;
            let m = SolidModel::new(&p).unwrap();
            for x in [1.002, 1.01, 1.02, 1.05] {
                let h = m.hugoniot(x * p.rho0).unwrap();
                let lin = p.c0 + p.s1 * h.up;
                assert!((h.us / lin - 1.0).abs() < 1e-2, "{}: Us {} vs {} at up {}", p.name, h.us, lin, h.up);
            }
        }
    }

    #[test]
    fn hugoniot_satisfies_rankine_hugoniot() {
        for m in models() {
            let p = m.params().clone();
            let h = m.hugoniot(1.2 * p.rho0).unwrap();
            let lhs = h.energy - m.reference_energy();
            let rhs = 0.5 * (h.pressure + p.p0) * (1.0 / p.rho0 - 1.0 / h.density);
            assert!((lhs - rhs).abs() < 1e-9 * lhs.abs());
            // mass and momentum: ρ₀ U_s = ρ (U_s − u_p), P − P₀ = ρ₀ U_s u_p
            assert!((p.rho0 * h.us - h.density * (h.us - h.up)).abs() < 1e-9 * p.rho0 * h.us);
            assert!((h.pressure - p.p0 - p.rho0 * h.us * h.up).abs() < 1e-9 * h.pressure);
            assert!(m.hugoniot(0.9 * p.rho0).is_none());
        }
    }
}
