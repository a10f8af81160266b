//! The ε–α porous compaction model (docs/physics.md §3): Wünnemann, Collins & Melosh
//! (2006, Icarus 180:514), with the elastic regime of Collins, Melosh & Wünnemann
//! (2011, IJIE 38:434), in the form iSALE uses (input names `ALPHA0`, `EPSE0`,
//! `KAPPA`, `ALPHAX`, `CHI`).
//!
//! Notation (all dimensionless): distension α = ρ_s/ρ = V/V_s ≥ 1 (ρ_s solid-matrix
//! density, ρ bulk density), porosity φ = 1 − 1/α, volumetric strain
//! ε_v = ln(V/V_0) ≤ 0 in compression (docs/physics.md §0).
//!
//! # Master curve α(ε_v) (docs/physics.md §3.2, compaction path, ε_v decreasing)
//!
//! 1. elastic, ε_e < ε_v ≤ 0: dα/dε_v = α (1 − f(α)²), f(α) = c_e/c_s =
//!    1 + (χ − 1)(α − 1)/(α_0 − 1) (fraction clamped to [0, 1]); α(0) = α_0.
//!    With χ = 1 the rate is zero (α = α_0). This ODE is integrated in closed form
//!    (see [`EpsAlpha::elastic_strain`]), so α_e = α(ε_e) is exact, not the
//!    first-order α_0[1 + (1 − χ²) ε_e] of SALEc.
//! 2. exponential, ε_x < ε_v ≤ ε_e: α = α_e exp[κ (ε_v − ε_e)], dα/dε_v = κ α.
//! 3. power law, ε_c < ε_v ≤ ε_x: α = 1 + (α_x − 1)[(ε_c − ε_v)/(ε_c − ε_x)]²,
//!    dα/dε_v = κ α_x √((α − 1)/(α_x − 1)).
//! 4. compacted, ε_v ≤ ε_c: α = 1.
//!
//! Derived constants (docs/physics.md §3.3, with α_e, as Spheral and the 2011 paper):
//! ε_x = ε_e + ln(α_x/α_e)/κ, ε_c = ε_x + 2(1 − α_x)/(κ α_x).
//!
//! α is continuous everywhere; dα/dε_v is continuous at ε_x (= κ α_x) and, for
//! α_x > 1, at ε_c (= 0). At ε_e the slope jumps from the elastic α_e(1 − f(α_e)²)
//! to the plastic κ α_e: the onset of plastic compaction is a kink by construction of
//! the model. With α_x = 1 there is no power-law regime (ε_c = ε_x) and the slope
//! jumps from κ to 0 where α reaches 1.

/// Strains within this (times 1 + |ε*|) of the master curve count as on it, so a
/// point put on the curve by a previous step is not mistaken for an elastic one
/// through rounding.
const ON_CURVE: f64 = 1e-12;

/// Parameters of the ε–α model. Build with [`EpsAlpha::new`] or from an
/// [`EpsAlphaSpec`] (`EpsAlpha::try_from`), which validate them.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EpsAlpha {
    /// Initial distension α_0 = 1/(1 − φ_0) ≥ 1 (iSALE `ALPHA0`; or the porosity φ_0).
    pub alpha0: f64,
    /// Volumetric strain at the end of the elastic regime, the onset of plastic
    /// compaction, ε_e ≤ 0 (iSALE `EPSE0`).
    pub eps_e: f64,
    /// Exponential compaction rate κ > 0 (iSALE `KAPPA`).
    pub kappa: f64,
    /// Distension at the exponential → power-law transition, 1 ≤ α_x ≤ α_e
    /// (iSALE `ALPHAX`; 1: no power-law regime).
    pub alpha_x: f64,
    /// χ = c_e0/c_s, ratio of the porous elastic bulk sound speed at α_0 to the
    /// matrix sound speed, in (0, 1] (iSALE `CHI`).
    pub chi: f64,
}

/// Derived constants of the master curve (docs/physics.md §3.3), dimensionless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derived {
    /// α_e = α(ε_e), the distension at the end of the elastic regime (α_0 if χ = 1).
    pub alpha_e: f64,
    /// ε_x = ε_e + ln(α_x/α_e)/κ, start of the power-law regime.
    pub eps_x: f64,
    /// ε_c = ε_x + 2(1 − α_x)/(κ α_x), full compaction (α = 1).
    pub eps_c: f64,
}

/// Bulk pressure of a porous material, P = P_s/α (Pa; docs/physics.md §3.5, Carroll &
/// Holt 1972): `solid_p` is the matrix pressure P_s(ρ_s = α ρ, e) in Pa.
#[inline]
pub fn pressure(solid_p: f64, alpha: f64) -> f64 {
    solid_p / alpha
}

/// The model's parameters as a scene states them, by name (five numbers in a row
/// are easy to swap): the initial porosity φ_0 in [0, 1), α_0 = 1/(1 − φ_0), and the
/// others as in [`EpsAlpha`]. `EpsAlpha::try_from` validates them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpsAlphaSpec {
    pub porosity: f64,
    pub eps_e: f64,
    pub kappa: f64,
    pub alpha_x: f64,
    pub chi: f64,
}

impl TryFrom<EpsAlphaSpec> for EpsAlpha {
    type Error = String;

    fn try_from(s: EpsAlphaSpec) -> Result<Self, String> {
        let phi0 = s.porosity;
        if !(phi0.is_finite() && (0.0..1.0).contains(&phi0)) {
            return Err(format!("porosity = {phi0}: must lie in [0, 1) (the initial pore volume fraction)"));
        }
        Self::new(1.0 / (1.0 - phi0), s.eps_e, s.kappa, s.alpha_x, s.chi)
    }
}

impl EpsAlpha {
    /// Validates and builds: α_0 ≥ 1, ε_e ≤ 0, κ > 0, χ in (0, 1], 1 ≤ α_x ≤ α_e.
    /// α_0 = 1 is a non-porous material (α stays 1; α_x must then be 1).
    pub fn new(alpha0: f64, eps_e: f64, kappa: f64, alpha_x: f64, chi: f64) -> Result<Self, String> {
        if !(alpha0.is_finite() && alpha0 >= 1.0) {
            return Err(format!("alpha0 (ALPHA0) = {alpha0}: must be a finite number >= 1 (alpha0 = 1/(1 - porosity))"));
        }
        if !(eps_e.is_finite() && eps_e <= 0.0) {
            return Err(format!("eps_e (EPSE0) = {eps_e}: must be a finite number <= 0 (volumetric strain is negative in compression)"));
        }
        if !(kappa.is_finite() && kappa > 0.0) {
            return Err(format!("kappa (KAPPA) = {kappa}: must be a finite number > 0"));
        }
        if !(chi.is_finite() && chi > 0.0 && chi <= 1.0) {
            return Err(format!("chi (CHI) = {chi}: must lie in (0, 1]"));
        }
        let m = Self { alpha0, eps_e, kappa, alpha_x, chi };
        let alpha_e = m.alpha_e();
        if !(alpha_x.is_finite() && alpha_x >= 1.0 && alpha_x <= alpha_e) {
            return Err(format!(
                "alpha_x (ALPHAX) = {alpha_x}: must lie in [1, alpha_e] = [1, {alpha_e}] \
                 (alpha_e: the distension at the end of the elastic regime)"
            ));
        }
        Ok(m)
    }

    /// Initial porosity φ_0 = 1 − 1/α_0.
    pub fn porosity(&self) -> f64 {
        1.0 - 1.0 / self.alpha0
    }

    fn porous(&self) -> bool {
        self.alpha0 > 1.0
    }

    fn elastic_active(&self) -> bool {
        self.porous() && self.chi < 1.0
    }

    /// α_e = α(ε_e): the elastic ODE of regime 1 integrated exactly from (0, α_0).
    pub fn alpha_e(&self) -> f64 {
        if !self.elastic_active() || self.eps_e >= 0.0 {
            return self.alpha0;
        }
        let u = self.elastic_u_of_strain(self.eps_e);
        self.alpha_of_u(u)
    }

    /// ε_x = ε_e + ln(α_x/α_e)/κ (docs/physics.md §3.3).
    pub fn eps_x(&self) -> f64 {
        self.derived().eps_x
    }

    /// ε_c = ε_x + 2(1 − α_x)/(κ α_x) (docs/physics.md §3.3); ε_c = ε_x if α_x = 1.
    pub fn eps_c(&self) -> f64 {
        self.derived().eps_c
    }

    /// α_e, ε_x and ε_c at once (callers in loops compute them once).
    pub fn derived(&self) -> Derived {
        let alpha_e = self.alpha_e();
        let eps_x = self.eps_e + (self.alpha_x / alpha_e).ln() / self.kappa;
        let eps_c = eps_x + 2.0 * (1.0 - self.alpha_x) / (self.kappa * self.alpha_x);
        Derived { alpha_e, eps_x, eps_c }
    }

    // --- regime 1 in closed form ---------------------------------------------------
    //
    // With D = α_0 − 1, a = 1 − χ, β = (α − 1)/D, f = 1 − aβ, 1 − f² = aβ(2 − aβ), the
    // elastic ODE dε = dα/[α(1 − f²)] integrates by partial fractions to
    //   G(α) = ε(α) − ε(α_0) = (D/a)[½ ln β − D/(2D + a) ln(α/α_0)
    //                                 − a/(2(a + 2D)) ln((2 − aβ)/(2 − a))],
    // written in u = ln β (α = 1 + D e^u) with ln_1p/exp_m1 so it stays accurate for
    // the tiny strains (~1e-5) of this regime. dG/du = D/[α a (2 − aβ)] lies between
    // D/[α_0 a (1 + χ)] and D/(2a), so Newton on u converges from anywhere.

    fn alpha_of_u(&self, u: f64) -> f64 {
        (self.alpha0 + (self.alpha0 - 1.0) * u.exp_m1()).clamp(1.0, self.alpha0)
    }

    fn u_of_alpha(&self, alpha: f64) -> f64 {
        if alpha <= 1.0 {
            return f64::NEG_INFINITY;
        }
        ((alpha - self.alpha0) / (self.alpha0 - 1.0)).ln_1p()
    }

    fn elastic_g_u(&self, u: f64) -> f64 {
        let d = self.alpha0 - 1.0;
        let a = 1.0 - self.chi;
        let em1 = u.exp_m1();
        (d / a) * (0.5 * u - d / (2.0 * d + a) * (d * em1 / self.alpha0).ln_1p() - a / (2.0 * (a + 2.0 * d)) * (-a * em1 / (2.0 - a)).ln_1p())
    }

    fn elastic_dg_du(&self, u: f64) -> f64 {
        let d = self.alpha0 - 1.0;
        let a = 1.0 - self.chi;
        let beta = u.exp();
        d / ((1.0 + d * beta) * a * (2.0 - a * beta))
    }

    /// u = ln β on the elastic curve with G = `eps` (≤ 0); safeguarded Newton.
    fn elastic_u_of_strain(&self, eps: f64) -> f64 {
        if eps >= 0.0 {
            return 0.0;
        }
        let mut u = eps / self.elastic_dg_du(0.0);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, 0.0f64);
        for _ in 0..200 {
            let g = self.elastic_g_u(u) - eps;
            if g == 0.0 {
                return u;
            }
            if g > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let mut next = u - g / self.elastic_dg_du(u);
            if !(next > lo && next < hi) {
                next = if lo.is_finite() { 0.5 * (lo + hi) } else { 2.0 * hi - 1.0 };
            }
            if (next - u).abs() <= 1e-15 * (1.0 + u.abs()) {
                return next;
            }
            u = next;
        }
        u
    }

    /// Strain along the regime-1 elastic curve through (0, α_0) at distension α:
    /// G(α) = ∫_{α_0}^{α} dα'/[α'(1 − f(α')²)] (closed form above). −∞ at α = 1;
    /// −∞ for every α < α_0 when χ = 1 (the elastic rate vanishes).
    pub fn elastic_strain(&self, alpha: f64) -> f64 {
        if !self.porous() {
            return 0.0;
        }
        let alpha = alpha.clamp(1.0, self.alpha0);
        if alpha >= self.alpha0 {
            return 0.0;
        }
        if !self.elastic_active() {
            return f64::NEG_INFINITY;
        }
        self.elastic_g_u(self.u_of_alpha(alpha))
    }

    /// α after an elastic strain increment `d_eps` from α (exact integration of the
    /// regime-1 rate: G(α_new) = G(α) + Δε_v), clamped to [1, α_0].
    fn elastic_alpha_after(&self, alpha: f64, d_eps: f64) -> f64 {
        if !self.elastic_active() || alpha <= 1.0 {
            return alpha.clamp(1.0, self.alpha0);
        }
        let target = self.elastic_g_u(self.u_of_alpha(alpha)) + d_eps;
        if target >= 0.0 {
            return self.alpha0;
        }
        self.alpha_of_u(self.elastic_u_of_strain(target))
    }

    // --- plastic regimes 2–4 ---------------------------------------------------

    /// Φ(α): the strain coordinate of α on the plastic branch (the integral of
    /// dε = dα / (plastic slope)), extended above α_e by the exponential law.
    fn plastic_strain(&self, dv: &Derived, alpha: f64) -> f64 {
        if alpha <= 1.0 {
            dv.eps_c
        } else if alpha >= self.alpha_x {
            self.eps_e + (alpha / dv.alpha_e).ln() / self.kappa
        } else {
            dv.eps_c - (dv.eps_c - dv.eps_x) * ((alpha - 1.0) / (self.alpha_x - 1.0)).sqrt()
        }
    }

    /// Φ⁻¹(ε): regimes 2–4 of the master curve (regime 2 extended to ε > ε_e).
    fn plastic_alpha(&self, dv: &Derived, eps: f64) -> f64 {
        if eps >= dv.eps_x {
            dv.alpha_e * (self.kappa * (eps - self.eps_e)).exp()
        } else if eps > dv.eps_c {
            let r = (dv.eps_c - eps) / (dv.eps_c - dv.eps_x);
            1.0 + (self.alpha_x - 1.0) * r * r
        } else {
            1.0
        }
    }

    fn curve_strain(&self, dv: &Derived, alpha: f64) -> f64 {
        if alpha >= dv.alpha_e { self.eps_e } else { self.plastic_strain(dv, alpha) }
    }

    /// The master curve α(ε_v), regimes 1–4 (module documentation); α_0 for ε_v > 0.
    pub fn alpha_of_strain(&self, eps_v: f64) -> f64 {
        if !self.porous() {
            return 1.0;
        }
        if eps_v > self.eps_e {
            if eps_v >= 0.0 || !self.elastic_active() {
                return self.alpha0;
            }
            return self.alpha_of_u(self.elastic_u_of_strain(eps_v));
        }
        let dv = self.derived();
        self.plastic_alpha(&dv, eps_v).clamp(1.0, self.alpha0)
    }

    /// ε*(α) of docs/physics.md §3.4: the strain at which α sits on the plastic part of the
    /// master curve (ε_e for α ≥ α_e; ε_c for α = 1). A loading point with
    /// ε_v < ε*(α) compacts plastically.
    pub fn strain_on_curve(&self, alpha: f64) -> f64 {
        let dv = self.derived();
        self.curve_strain(&dv, alpha)
    }

    /// Elastic (regime-1) slope dα/dε_v = α(1 − f(α)²) (0 for χ = 1).
    pub fn elastic_slope(&self, alpha: f64) -> f64 {
        let f = self.sound_factor(alpha);
        alpha * (1.0 - f * f)
    }

    /// Plastic slope dα/dε_v: κ α for α ≥ α_x (regime 2), κ α_x √((α−1)/(α_x−1))
    /// for 1 < α < α_x (regime 3), 0 at α = 1 (regime 4).
    pub fn plastic_slope(&self, alpha: f64) -> f64 {
        if !self.porous() || alpha <= 1.0 {
            0.0
        } else if alpha >= self.alpha_x {
            self.kappa * alpha
        } else {
            self.kappa * self.alpha_x * ((alpha - 1.0) / (self.alpha_x - 1.0)).sqrt()
        }
    }

    /// dα/dε_v at the state (α, ε_v): the plastic slope when `loading` (ε_v
    /// decreasing) and ε_v ≤ ε*(α) (on or below the master curve, within rounding),
    /// otherwise the elastic slope (unloading, elastic reloading, expansion).
    pub fn dalpha_deps(&self, alpha: f64, eps_v: f64, loading: bool) -> f64 {
        if !self.porous() {
            return 0.0;
        }
        let alpha = alpha.clamp(1.0, self.alpha0);
        let es = self.strain_on_curve(alpha);
        if loading && eps_v <= es + ON_CURVE * (1.0 + es.abs()) { self.plastic_slope(alpha) } else { self.elastic_slope(alpha) }
    }

    /// One history-robust step (docs/physics.md §3.4): the new α after the volumetric
    /// strain goes from `eps_v` to `eps_v + d_eps`, clamped to [1, α_0].
    ///
    /// Plastic compaction happens only when `d_eps < 0` and `eps_v + d_eps < ε*(α)`;
    /// otherwise (unloading, expansion, elastic loading) α follows the elastic
    /// regime-1 rate (constant for χ = 1), so there is no compaction on unloading.
    ///
    /// The step is integrated exactly rather than by forward Euler, so one step of
    /// any size (a shock gives Δε_v ~ −0.5 in one cycle) equals the limit of many
    /// small ones:
    /// 1. if the point lies off the curve on the elastic side (ε_v > ε*(α)), the
    ///    first part of the step follows the elastic path (α constant for χ = 1;
    ///    otherwise G(α') − G(α) = ε' − ε_v, see [`EpsAlpha::elastic_strain`]) until
    ///    it meets the curve, ε' = ε*(α') (`elastic_hit`: at ε_e in
    ///    closed form while α' ≥ α_e, else sampled and bisected in α'). Once on the
    ///    curve, loading continues plastically, as many small steps would;
    /// 2. the rest, Δε_p = ε_v + Δε_v − ε', is plastic. The plastic rate depends on α
    ///    only, so dε = dα/slope(α) integrates to the strain coordinate Φ(α) (the
    ///    inverse master curve, regimes 2–4): α_new = Φ⁻¹(Φ(α') + Δε_p). For a point
    ///    on the curve that is α_new = α(ε_v + Δε_v) exactly.
    ///
    /// A point on the less compacted side of the curve (α above α(ε_v), which only
    /// the mixing of two loaded parcels in an Eulerian remap produces) goes to the
    /// curve, α_new = α(ε_v + Δε_v), at its next compression: the curve is the
    /// envelope of loading states.
    pub fn update(&self, alpha: f64, eps_v: f64, d_eps: f64) -> f64 {
        self.step(alpha, eps_v, d_eps, false)
    }

    /// As [`EpsAlpha::update`], except for a point on the less compacted side of the
    /// curve (α above α(ε_v)): it compacts from its present α along the local plastic
    /// slope, dα/dε_v = slope(α), integrated exactly over the step (α_new =
    /// Φ⁻¹(Φ(α) + Δε_v)), and never returns to the curve (docs/physics.md §3.10;
    /// iSALE's explicit step, in its limit of small steps). On the curve and on its
    /// elastic side both agree.
    pub fn update_along_local_slope(&self, alpha: f64, eps_v: f64, d_eps: f64) -> f64 {
        self.step(alpha, eps_v, d_eps, true)
    }

    fn step(&self, alpha: f64, eps_v: f64, d_eps: f64, local_slope: bool) -> f64 {
        if !self.porous() {
            return 1.0;
        }
        let a = alpha.clamp(1.0, self.alpha0);
        if d_eps == 0.0 || !d_eps.is_finite() || !eps_v.is_finite() || a <= 1.0 {
            return a;
        }
        let dv = self.derived();
        let e1 = eps_v + d_eps;
        let es = self.curve_strain(&dv, a);
        if !(d_eps < 0.0 && e1 < es) {
            return self.elastic_alpha_after(a, d_eps);
        }
        if eps_v <= es + ON_CURVE * (1.0 + es.abs()) {
            // On the curve, or on its less compacted side (a state only mixing can
            // make, ε_v < ε*(α)): the master curve is the loading envelope, so α
            // goes to it. For a point on the curve this is Φ⁻¹(Φ(α) + Δε_v).
            // `local_slope`: from the present α along its own slope instead.
            if local_slope {
                return self.plastic_alpha(&dv, self.plastic_strain(&dv, a) + d_eps).clamp(1.0, a);
            }
            return self.plastic_alpha(&dv, e1).clamp(1.0, a);
        }
        let (ah, eh) = if !self.elastic_active() {
            (a, es)
        } else {
            match self.elastic_hit(&dv, a, eps_v, d_eps) {
                Some(hit) => hit,
                None => return self.elastic_alpha_after(a, d_eps),
            }
        };
        let phi = self.plastic_strain(&dv, ah) + (e1 - eh);
        self.plastic_alpha(&dv, phi).clamp(1.0, self.alpha0)
    }

    /// χ < 1: the first point (α', ε') where the elastic path from (α, ε_v) over the
    /// strain increment `d_eps` (< 0) meets the curve, ε' ≤ ε*(α'); None if it never
    /// does within the step. On the path ε'(α') = ε_v + G(α') − G(α).
    /// For α' ≥ α_e the curve is ε* = ε_e, met where the path reaches ε_e (explicit);
    /// below α_e the path is sampled for the first h(α') = ε'(α') − ε*(α') ≤ 0 and the
    /// crossing bisected.
    fn elastic_hit(&self, dv: &Derived, a: f64, eps_v: f64, d_eps: f64) -> Option<(f64, f64)> {
        let ga = self.elastic_strain(a);
        let path = |x: f64| eps_v + self.elastic_strain(x) - ga;
        let e1 = eps_v + d_eps;
        let a_end = self.elastic_alpha_after(a, d_eps);
        let mut top = a;
        if a >= dv.alpha_e {
            if e1 <= self.eps_e {
                let a_c = self.elastic_alpha_after(a, self.eps_e - eps_v);
                if a_c >= dv.alpha_e {
                    return Some((a_c, self.eps_e));
                }
            }
            top = dv.alpha_e;
        }
        if a_end >= top {
            return None;
        }
        let h = |x: f64| path(x) - self.curve_strain(dv, x);
        let n = 64;
        let mut prev = top;
        let mut bracket = None;
        for i in 1..=n {
            let x = top + (a_end - top) * i as f64 / n as f64;
            if h(x) <= 0.0 {
                bracket = Some((x, prev));
                break;
            }
            prev = x;
        }
        let (lo, hi) = bracket?; // h(lo) ≤ 0 < h(hi)
        let (_, hi) = crate::roots::bisect(lo, hi, 200, crate::roots::unseparated, |x| h(x) <= 0.0);
        Some((hi, path(hi)))
    }

    /// Porous sound-speed factor c/c_s = 1 + (χ − 1)(α − 1)/(α_0 − 1), the fraction
    /// clamped to [0, 1] (docs/physics.md §3.5; 1 for a non-porous material).
    pub fn sound_factor(&self, alpha: f64) -> f64 {
        if !self.porous() {
            return 1.0;
        }
        let frac = ((alpha - 1.0) / (self.alpha0 - 1.0)).clamp(0.0, 1.0);
        1.0 + (self.chi - 1.0) * frac
    }

    /// Bulk pressure P = P_s/α (Pa), `solid_p` the matrix pressure in Pa (§3.5).
    #[inline]
    pub fn pressure(solid_p: f64, alpha: f64) -> f64 {
        pressure(solid_p, alpha)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dunite_matrix(alpha_x: f64) -> EpsAlpha {
        EpsAlpha::try_from(EpsAlphaSpec { porosity: 0.7, eps_e: -1e-5, kappa: 0.98, alpha_x: alpha_x, chi: 1.0 }).unwrap()
    }

    #[test]
    fn continuity_at_regime_boundaries() {
        for m in [
            dunite_matrix(1.0),
            dunite_matrix(1.06),
            EpsAlpha::new(1.05, -1.88e-4, 0.9, 1.0, 0.3).unwrap(), // iSALE basalt example
            EpsAlpha::new(2.0, -1e-3, 0.98, 1.3, 0.6).unwrap(),
        ] {
            let dv = m.derived();
            let h = 1e-9;
            // α continuous at all three
            for e in [m.eps_e, dv.eps_x, dv.eps_c] {
                let (a, b) = (m.alpha_of_strain(e - h), m.alpha_of_strain(e + h));
                assert!((a - b).abs() < 1e-7, "{m:?}: α jumps at {e}: {a} vs {b}");
            }
            let slope = |e: f64| m.dalpha_deps(m.alpha_of_strain(e), e, true);
            // slope continuous at ε_x (κ α_x); at ε_c (0) when there is a power law
            let (a, b) = (slope(dv.eps_x - h), slope(dv.eps_x + h));
            assert!((b - m.kappa * m.alpha_x).abs() < 1e-6, "{b}");
            if m.alpha_x > 1.0 {
                assert!((a - m.kappa * m.alpha_x).abs() < 1e-6, "{a} {b}");
                assert!(slope(dv.eps_c + h).abs() < 1e-3 && slope(dv.eps_c - h) == 0.0);
            } else {
                // no power law: ε_c = ε_x, the slope drops from κ to 0 where α reaches 1
                assert_eq!(dv.eps_c, dv.eps_x);
                assert_eq!(a, 0.0);
            }
            // at ε_e: elastic slope above, plastic slope κ α_e below (kink by construction)
            let above = m.dalpha_deps(m.alpha_of_strain(m.eps_e + h), m.eps_e + h, true);
            let below = slope(m.eps_e - h);
            assert!((above - m.elastic_slope(dv.alpha_e)).abs() < 1e-6);
            assert!((below - m.kappa * dv.alpha_e).abs() < 1e-6);
        }
    }

    #[test]
    fn slopes_are_derivatives_of_the_master_curve() {
        for m in [dunite_matrix(1.06), EpsAlpha::new(2.0, -0.05, 0.7, 1.3, 0.6).unwrap()] {
            let dv = m.derived();
            let pts = [0.5 * m.eps_e, m.eps_e + 0.5 * (dv.eps_x - m.eps_e), 0.5 * (dv.eps_x + dv.eps_c), dv.eps_c - 0.1];
            for e in pts {
                let h = if e > m.eps_e { 1e-2 * m.eps_e.abs() } else { 1e-6 };
                let num = (m.alpha_of_strain(e + h) - m.alpha_of_strain(e - h)) / (2.0 * h);
                let ana = m.dalpha_deps(m.alpha_of_strain(e), e, true);
                assert!((num - ana).abs() <= 1e-5 * (1.0 + ana.abs()), "ε {e}: numerical {num} vs {ana}");
            }
        }
    }

    #[test]
    fn elastic_regime_matches_rk4_and_first_order_alpha_e() {
        let m = EpsAlpha::new(2.0, -0.05, 0.98, 1.0, 0.4).unwrap();
        // RK4 of dα/dε = α(1 − f²) from (0, α0) down to ε_e
        let n = 20000;
        let h = m.eps_e / n as f64;
        let mut a = m.alpha0;
        for _ in 0..n {
            let k1 = m.elastic_slope(a);
            let k2 = m.elastic_slope(a + 0.5 * h * k1);
            let k3 = m.elastic_slope(a + 0.5 * h * k2);
            let k4 = m.elastic_slope(a + h * k3);
            a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        assert!((a - m.alpha_e()).abs() < 1e-12, "{a} vs {}", m.alpha_e());
        assert!((m.alpha_of_strain(m.eps_e) - a).abs() < 1e-12);
        // small ε_e: α_e ≈ α0 [1 + (1 − χ²) ε_e] (SALEc)
        let m = EpsAlpha::new(3.0, -1e-5, 0.98, 1.0, 0.5).unwrap();
        let approx = 3.0 * (1.0 + (1.0 - 0.25) * -1e-5);
        assert!((m.alpha_e() - approx).abs() < 1e-9, "{} vs {approx}", m.alpha_e());
        // χ = 1: no elastic change
        assert_eq!(dunite_matrix(1.0).alpha_e(), dunite_matrix(1.0).alpha0);
        // G inverts
        for alpha in [1.9999, 1.5, 1.01] {
            let mm = EpsAlpha::new(2.0, -0.05, 0.98, 1.0, 0.4).unwrap();
            let e = mm.elastic_strain(alpha);
            assert!((mm.alpha_of_u(mm.elastic_u_of_strain(e)) - alpha).abs() < 1e-12);
        }
    }

    #[test]
    fn alpha_stays_within_bounds() {
        let models = [dunite_matrix(1.0), dunite_matrix(1.06), EpsAlpha::new(1.5, -1e-3, 0.5, 1.2, 0.3).unwrap()];
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / (1u64 << 53) as f64
        };
        for m in models {
            for i in 0..2000 {
                let e = 1.0 - 8.0 * i as f64 / 2000.0;
                let a = m.alpha_of_strain(e);
                assert!((1.0..=m.alpha0).contains(&a), "{a}");
            }
            let (mut a, mut e) = (m.alpha0, 0.0);
            for _ in 0..20000 {
                let de = (rnd() - 0.6) * 0.2;
                a = m.update(a, e, de);
                e += de;
                assert!((1.0..=m.alpha0).contains(&a), "{a}");
            }
            // out-of-range input is clamped
            assert_eq!(m.update(0.5, -1.0, -0.1), 1.0);
            assert!(m.update(10.0, 0.0, 0.1) <= m.alpha0);
        }
    }

    #[test]
    fn slow_loading_follows_curve_and_unloading_keeps_alpha() {
        for m in [dunite_matrix(1.0), dunite_matrix(1.06)] {
            let n = 100_000;
            let de = -1.5 / n as f64;
            let (mut a, mut e) = (m.alpha0, 0.0);
            for _ in 0..n {
                a = m.update(a, e, de);
                e += de;
                let c = m.alpha_of_strain(e);
                assert!((a - c).abs() <= 1e-9 * c, "loading: ε {e}: α {a} vs curve {c}");
            }
            // partial unloading from a mid-curve point, then reloading
            let (mut a, mut e) = (m.alpha0, 0.0);
            for _ in 0..n / 2 {
                a = m.update(a, e, de);
                e += de;
            }
            let a_peak = a;
            for _ in 0..n / 4 {
                a = m.update(a, e, -de);
                e -= de;
                assert_eq!(a, a_peak, "unloading must not change α (χ = 1)");
            }
            // reloading: elastic until the curve is met again, then on the curve
            for _ in 0..n / 2 {
                a = m.update(a, e, de);
                e += de;
                let c = m.alpha_of_strain(e);
                assert!((a - a_peak.min(c)).abs() <= 1e-9 * c, "reloading ε {e}: {a} vs {}", a_peak.min(c));
            }
        }
    }

    #[test]
    fn chi_below_one_unloads_elastically() {
        let m = EpsAlpha::new(2.0, -1e-3, 0.98, 1.0, 0.5).unwrap();
        let (mut a, mut e) = (m.alpha0, 0.0);
        for _ in 0..1000 {
            a = m.update(a, e, -4e-4);
            e -= 4e-4;
        }
        assert!((a - m.alpha_of_strain(e)).abs() < 1e-9);
        let a_peak = a;
        let a_un = m.update(a, e, 0.1);
        // recovery along the elastic path: G(α_new) = G(α_peak) + 0.1
        assert!(a_un > a_peak && a_un < m.alpha0);
        assert!((m.elastic_strain(a_un) - m.elastic_strain(a_peak) - 0.1).abs() < 1e-12);
        assert!(a_un < m.alpha_of_strain(e + 0.1), "unloaded point lies below the curve");
    }

    #[test]
    fn large_step_equals_many_small_steps() {
        for m in
            [dunite_matrix(1.0), dunite_matrix(1.06), EpsAlpha::new(2.0, -1e-3, 0.98, 1.2, 0.5).unwrap(), EpsAlpha::new(2.0, -0.02, 0.6, 1.0, 0.3).unwrap()]
        {
            for (a0, e0) in [(m.alpha0, 0.0), (m.alpha_of_strain(-0.3), -0.3), (m.alpha_of_strain(-0.3), -0.1)] {
                for big in [-0.5, -0.05, -1.2] {
                    let one = m.update(a0, e0, big);
                    let n = 200_000;
                    let de = big / n as f64;
                    let (mut a, mut e) = (a0, e0);
                    for _ in 0..n {
                        a = m.update(a, e, de);
                        e += de;
                    }
                    assert!((one - a).abs() <= 1e-6 * a, "{m:?} from ({a0}, {e0}) by {big}: one step {one}, many {a}");
                }
            }
        }
        // on the curve, one step lands exactly on the curve
        let m = dunite_matrix(1.06);
        assert!((m.update(m.alpha0, 0.0, -0.5) - m.alpha_of_strain(-0.5)).abs() < 1e-14);
    }

    #[test]
    fn a_mixed_state_above_the_curve_returns_to_it_on_compression() {
        for m in [dunite_matrix(1.0), dunite_matrix(1.06), EpsAlpha::new(2.0, -1e-3, 0.98, 1.2, 0.5).unwrap()] {
            // Equal volumes of two loaded parcels: solid fractions 1/α and densities
            // (∝ e^{−ε}) average; the mixture lies on the less compacted side.
            let (e1, e2) = (-0.1f64, -0.6f64);
            let (a1, a2) = (m.alpha_of_strain(e1), m.alpha_of_strain(e2));
            let e_mix = -(0.5 * (-e1).exp() + 0.5 * (-e2).exp()).ln();
            let a_mix = 1.0 / (0.5 / a1 + 0.5 / a2);
            assert!(a_mix > m.alpha_of_strain(e_mix), "{a_mix} vs {}", m.alpha_of_strain(e_mix));
            let a = m.update(a_mix, e_mix, -0.01);
            assert!((a - m.alpha_of_strain(e_mix - 0.01)).abs() < 1e-12, "{a} vs {}", m.alpha_of_strain(e_mix - 0.01));
            if m.chi == 1.0 {
                assert_eq!(m.update(a_mix, e_mix, 0.01), a_mix, "no compaction on unloading");
            }
        }
    }

    #[test]
    fn a_mixed_state_above_the_curve_compacts_along_its_local_slope() {
        for m in [dunite_matrix(1.0), dunite_matrix(1.06), EpsAlpha::new(2.0, -1e-3, 0.98, 1.2, 0.5).unwrap()] {
            let (e1, e2) = (-0.1f64, -0.6f64);
            let (a1, a2) = (m.alpha_of_strain(e1), m.alpha_of_strain(e2));
            let e_mix = -(0.5 * (-e1).exp() + 0.5 * (-e2).exp()).ln();
            let a_mix = 1.0 / (0.5 / a1 + 0.5 / a2);
            // One step equals many small forward-Euler steps dα = slope(α) dε from
            // the present α (iSALE's explicit update in the limit of small steps).
            let (n, de) = (100_000, -0.05 / 100_000.0);
            let mut a = a_mix;
            for _ in 0..n {
                a += m.plastic_slope(a) * de;
            }
            let one = m.update_along_local_slope(a_mix, e_mix, -0.05);
            assert!((one - a).abs() < 1e-6 * a, "{m:?}: one step {one}, forward Euler {a}");
            // It stays on the less compacted side: the curve is not the envelope here.
            assert!(one > m.alpha_of_strain(e_mix - 0.05) + 1e-3, "{one} vs curve {}", m.alpha_of_strain(e_mix - 0.05));
            // On the curve and on its elastic side both updates agree to the bit.
            for (a0, e0, d) in [(m.alpha0, 0.0, -0.3), (m.alpha_of_strain(-0.3), -0.1, -0.4), (m.alpha_of_strain(-0.3), -0.3, 0.1)] {
                assert_eq!(m.update(a0, e0, d), m.update_along_local_slope(a0, e0, d));
            }
            // On the curve a step along the local slope lands on it (to rounding).
            let a = m.update_along_local_slope(m.alpha_of_strain(-0.3), -0.3, -0.2);
            assert!((a - m.alpha_of_strain(-0.5)).abs() < 1e-12, "{a} vs {}", m.alpha_of_strain(-0.5));
        }
    }

    #[test]
    fn load_unload_reload_compacts_only_on_the_first_loading() {
        for m in [dunite_matrix(1.0), dunite_matrix(1.06)] {
            for local in [false, true] {
                let step = |a, e, d| if local { m.update_along_local_slope(a, e, d) } else { m.update(a, e, d) };
                let (mut a, mut e) = (m.alpha0, 0.0);
                // Steps that are powers of two, so that the strain returns exactly.
                let de = 1.0 / 1024.0;
                for _ in 0..400 {
                    a = step(a, e, -de);
                    e -= de;
                }
                let loaded = a;
                assert!((loaded - m.alpha_of_strain(e)).abs() < 1e-9, "first loading follows the curve");
                // unload by 0.2, then reload to the same strain in small steps: no compaction
                for d in std::iter::repeat_n(2.0 * de, 100).chain(std::iter::repeat_n(-2.0 * de, 100)) {
                    a = step(a, e, d);
                    e += d;
                    assert_eq!(a, loaded, "unloading and reloading below the previous strain do not compact (local {local})");
                }
                // loading beyond it compacts again, from the curve
                a = step(a, e, -0.1);
                assert!((a - m.alpha_of_strain(e - 0.1)).abs() < 1e-9 && a < loaded);
            }
        }
    }

    #[test]
    fn no_power_law_when_alpha_x_is_one() {
        let m = dunite_matrix(1.0);
        let dv = m.derived();
        assert_eq!(dv.eps_c, dv.eps_x);
        // exponential all the way: α = α0 exp(κ(ε − ε_e)) reaches 1 at ε_x
        assert!((dv.eps_x - (m.eps_e - m.alpha0.ln() / m.kappa)).abs() < 1e-15);
        let e = 0.5 * dv.eps_x;
        assert!((m.alpha_of_strain(e) - m.alpha0 * (m.kappa * (e - m.eps_e)).exp()).abs() < 1e-14);
        assert_eq!(m.alpha_of_strain(dv.eps_x - 1e-9), 1.0);
        assert_eq!(m.update(m.alpha_of_strain(-1.0), -1.0, -2.0), 1.0);
    }

    #[test]
    fn strain_on_curve_inverts_the_curve() {
        for m in [dunite_matrix(1.0), dunite_matrix(1.06), EpsAlpha::new(2.0, -1e-3, 0.98, 1.2, 0.5).unwrap()] {
            let dv = m.derived();
            for i in 1..100 {
                let e = m.eps_e + (dv.eps_c - m.eps_e) * i as f64 / 100.0;
                let a = m.alpha_of_strain(e);
                assert!((m.strain_on_curve(a) - e).abs() < 1e-10, "{e}: {}", m.strain_on_curve(a));
            }
            assert_eq!(m.strain_on_curve(m.alpha0), m.eps_e);
            assert_eq!(m.strain_on_curve(1.0), dv.eps_c);
        }
    }

    #[test]
    fn sound_factor_and_pressure() {
        let m = EpsAlpha::new(3.0, -1e-5, 0.98, 1.0, 0.4).unwrap();
        assert!((m.sound_factor(3.0) - 0.4).abs() < 1e-15);
        assert_eq!(m.sound_factor(1.0), 1.0);
        assert!((m.sound_factor(2.0) - 0.7).abs() < 1e-15);
        assert!((m.sound_factor(5.0) - 0.4).abs() < 1e-15, "fraction clamped");
        assert_eq!(EpsAlpha::pressure(3e9, 3.0), 1e9);
        assert_eq!(pressure(3e9, 1.5), 2e9);
        let solid = EpsAlpha::new(1.0, -1e-5, 0.98, 1.0, 1.0).unwrap();
        assert_eq!(solid.sound_factor(1.0), 1.0);
        assert_eq!(solid.alpha_of_strain(-0.3), 1.0);
        assert_eq!(solid.update(1.0, 0.0, -0.3), 1.0);
    }

    #[test]
    fn invalid_parameters_are_refused_with_reasons() {
        let err = EpsAlpha::try_from(EpsAlphaSpec { porosity: 1.2, eps_e: -1e-5, kappa: 0.98, alpha_x: 1.0, chi: 1.0 }).unwrap_err();
        assert!(err.contains("porosity = 1.2") && err.contains("[0, 1)"), "{err}");
        assert!(EpsAlpha::try_from(EpsAlphaSpec { porosity: 1.0, eps_e: -1e-5, kappa: 0.98, alpha_x: 1.0, chi: 1.0 }).is_err());
        assert!(EpsAlpha::new(0.9, -1e-5, 0.98, 1.0, 1.0).unwrap_err().contains("alpha0"));
        assert!(EpsAlpha::new(2.0, 1e-5, 0.98, 1.0, 1.0).unwrap_err().contains("eps_e (EPSE0) = 0.00001"));
        assert!(EpsAlpha::new(2.0, -1e-5, 0.0, 1.0, 1.0).unwrap_err().contains("kappa"));
        assert!(EpsAlpha::new(2.0, -1e-5, 0.98, 1.0, 0.0).unwrap_err().contains("chi (CHI) = 0"));
        assert!(EpsAlpha::new(2.0, -1e-5, 0.98, 1.0, 1.5).unwrap_err().contains("(0, 1]"));
        let err = EpsAlpha::new(2.0, -1e-5, 0.98, 2.5, 1.0).unwrap_err();
        assert!(err.contains("alpha_x (ALPHAX) = 2.5") && err.contains("[1, 2]"), "{err}");
        assert!(EpsAlpha::new(2.0, -1e-5, 0.98, 0.9, 1.0).is_err());
        assert!(EpsAlpha::new(f64::NAN, -1e-5, 0.98, 1.0, 1.0).is_err());
        assert!(EpsAlpha::new(2.0, -1e-5, 0.98, 2.0, 1.0).is_ok());
    }
}
