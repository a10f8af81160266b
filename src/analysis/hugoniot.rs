//! Principal Hugoniot of a material from its equation of state, optionally porous with
//! the ε–α model (docs/physics.md §3.8, the approach of Davison, Collins & Ciesla 2010,
//! Icarus 208:468), strength neglected; and the states of planar impacts.
//!
//! # Equations (SI: m³/kg, J/kg, Pa, m/s)
//!
//! A steady shock into the state (V_00 = α_0/ρ_s0, e_0, P_0, u = 0) obeys the
//! Rankine–Hugoniot conditions
//!
//! * mass: ρ_00 U_s = ρ (U_s − u_p), i.e. U_s = u_p V_00/(V_00 − V);
//! * momentum: P − P_0 = ρ_00 U_s u_p, i.e. P − P_0 = u_p²/(V_00 − V);
//! * energy: e − e_0 = ½ (P + P_0)(V_00 − V), which with the two above is
//!   e = e_0 + ½ u_p² + P_0 (V_00 − V);
//!
//! and the porous EOS (docs/physics.md §3.5): ε_v = ln(V/V_00), α = α(ε_v) on the ε–α
//! master curve (§3.2), ρ_s = α/V, P = P_s(ρ_s, e)/α, T = T_s(ρ_s, e).
//!
//! # Solving for a given u_p
//!
//! Marching in V and solving for e on each isochore, the usual route, fails near the
//! anomalous-Hugoniot limit V_00/V → 1 + 2/Γ of highly porous media, where
//! ∂g/∂e = 1 − Γ(V_00 − V)/(2V) → 0 and V(P) turns back. Here u_p is the parameter:
//! the energy condition then gives e explicitly for every V, and the one unknown V
//! solves the scalar equation
//!
//! F(V) = P_s(α(V)/V, e(V))/α(V) − P_0 − u_p²/(V_00 − V) = 0.
//!
//! dF/dV = (∂P/∂V)_e − P_0 (∂P/∂e)_V − u_p²/(V_00 − V)² < 0 for any EOS with
//! (∂P/∂V)_e ≤ 0 and Γ ≥ 0, so the root is unique and, in x = V_00 − V, is bracketed
//! by F → −∞ as x → 0. It is found by a geometric scan in x (the first sign change,
//! i.e. the largest-V root if an EOS ever had several) and bisection to the last
//! floating-point digit, which keeps the jump conditions exact to rounding near the
//! limit as anywhere else. The anomalous limit shows only as V → V_00/(1 + 2/Γ) at
//! large u_p; it is no obstacle.
//!
//! A state outside the EOS's range (denser than the largest density it covers, or for
//! a table hotter than its top temperature) is an error naming the limit, never NaN.
//! With the thermal-strain correction (as the hydrocode's default,
//! `numerics.compaction_thermal_strain`), the strain that sets α leaves out the
//! solid's thermal expansion: α = α(ln(V/V_00) − θ (e − e_0)), θ = Γ₀/c₀²
//! ([`crate::porosity::thermal_expansion`]). On a monotonic loading path this is
//! what the hydrocode's incremental update accumulates. e is known from u_p and V,
//! so F(V) stays one scalar equation; the monotonicity argument above no longer
//! holds exactly, and the scan takes the first sign change from the weak end.

use crate::eos::{Eos, EquationOfState, library};
use crate::porosity::{EpsAlpha, EpsAlphaSpec};
use clap::{Args, ValueEnum};
use std::fmt::Write as _;
use std::path::Path;

/// One state on a Hugoniot: the point type of every Hugoniot solver.
pub use crate::eos::hugoniot::HugoniotPoint;

/// The unshocked state a Hugoniot starts from (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialState {
    /// Solid (matrix) density ρ_s0: the EOS reference density (kg/m³).
    pub solid_density: f64,
    /// Bulk density ρ_00 = ρ_s0/α_0 (kg/m³).
    pub density: f64,
    /// α_0 (1 if non-porous).
    pub distension: f64,
    /// e_0 (J/kg): a table's value at (ρ_ref, T_ref); 0 for analytic models.
    pub energy: f64,
    /// Bulk pressure P_0 = P_s(ρ_s0, e_0)/α_0 (Pa).
    pub pressure: f64,
    /// T_0 = T_s(ρ_s0, e_0) (K); a table's T_ref.
    pub temperature: f64,
}

/// A planar impact: the target's and the flyer's shocked states. The flyer's point is
/// in its own frame: its `up` is the velocity jump v − u (u the interface velocity,
/// the target's `up`) and `us` is relative to the unshocked flyer. Equal pressures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// Impact velocity v (m/s).
    pub velocity: f64,
    pub target: HugoniotPoint,
    pub flyer: HugoniotPoint,
}

/// Why F(V) could not be evaluated at a trial volume.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Outside {
    /// Matrix density above the EOS's range.
    Dense,
    /// e below the lowest energy of the table's isochore (colder than its lowest T).
    Cold,
    /// e above the table's top-temperature energy.
    Hot,
}

#[derive(Clone, Copy, Debug)]
struct Trial {
    f: f64,
    p: f64,
    alpha: f64,
    rho_s: f64,
    e: f64,
}

/// The principal Hugoniot of one material (an EOS and optionally its ε–α model).
#[derive(Clone, Debug)]
pub struct Hugoniot {
    eos: Eos,
    model: Option<EpsAlpha>,
    initial: InitialState,
    rho_s_max: f64,
    v_min: f64,
    /// Thermal expansion θ = Γ₀/c₀² (kg/J) left out of the compaction strain (0: none).
    thermal_expansion: f64,
}

impl Hugoniot {
    /// The Hugoniot of `eos`, porous with `model` if given (α_0 > 1; `None` or
    /// α_0 = 1: the solid). Initial state: see [`InitialState`].
    pub fn new(eos: Eos, model: Option<EpsAlpha>) -> Result<Self, String> {
        let model = model.filter(|m| m.alpha0 > 1.0);
        let rho_s0 = eos.reference_density();
        if !(rho_s0.is_finite() && rho_s0 > 0.0) {
            return Err(format!("the EOS reference density {rho_s0} kg/m^3 is not a positive number"));
        }
        let (e0, ps0, t0, rho_s_max) = match &eos {
            Eos::Table(t) => {
                let (t_ref, _, _) = t.reference();
                let (p, e, _) = t.state_rt(rho_s0, t_ref);
                let rho = &t.data().rho;
                (e, p, t_ref, rho[rho.len() - 1])
            }
            Eos::MieGruneisen(m) => {
                // beyond η = 0.95/s the model caps its reference curve
                let cap = if m.s > 0.0 { rho_s0 / (1.0 - 0.95 / m.s).max(1e-3) } else { 20.0 * rho_s0 };
                (0.0, eos.pressure_sound(rho_s0, 0.0).0, eos.temperature(rho_s0, 0.0), cap)
            }
            Eos::Tillotson(_) => (0.0, eos.pressure_sound(rho_s0, 0.0).0, eos.temperature(rho_s0, 0.0), 100.0 * rho_s0),
            _ => (0.0, eos.pressure_sound(rho_s0, 0.0).0, eos.temperature(rho_s0, 0.0), 1e3 * rho_s0),
        };
        if !(ps0.is_finite() && e0.is_finite()) {
            return Err(format!("the EOS has no finite state at its reference density {rho_s0} kg/m^3"));
        }
        let alpha0 = model.map_or(1.0, |m| m.alpha0);
        let initial = InitialState { solid_density: rho_s0, density: rho_s0 / alpha0, distension: alpha0, energy: e0, pressure: ps0 / alpha0, temperature: t0 };
        let mut h = Self { eos, model, initial, rho_s_max, v_min: 0.0, thermal_expansion: 0.0 };
        // smallest bulk volume with ρ_s = α(V)/V ≤ ρ_s,max (fixed point, increasing)
        let mut v = 1.0 / rho_s_max;
        for _ in 0..50 {
            let next = h.alpha_at(v) / rho_s_max;
            if next.is_nan() || next <= v * (1.0 + 1e-15) {
                break;
            }
            v = next;
        }
        h.v_min = v;
        if h.v_min.is_nan() || h.v_min >= 1.0 / h.initial.density {
            return Err(format!("the EOS's density range (up to {rho_s_max} kg/m^3) does not extend above the initial state"));
        }
        Ok(h)
    }

    /// The same Hugoniot with the thermal-strain correction of the module docs
    /// (θ from the EOS). The smallest volume is then that of the fully compacted
    /// solid at its largest density, since α may reach 1 anywhere.
    pub fn with_thermal_strain(mut self) -> Self {
        if self.model.is_some() {
            self.thermal_expansion = crate::porosity::thermal_expansion(&self.eos);
            self.v_min = 1.0 / self.rho_s_max;
        }
        self
    }

    /// The non-porous Hugoniot of the same EOS.
    pub fn solid(&self) -> Hugoniot {
        Hugoniot::new(self.eos.clone(), None).expect("the solid Hugoniot of a valid porous one")
    }

    pub fn initial(&self) -> &InitialState {
        &self.initial
    }

    /// The ε–α model (None: non-porous).
    pub fn model(&self) -> Option<&EpsAlpha> {
        self.model.as_ref()
    }

    pub fn eos(&self) -> &Eos {
        &self.eos
    }

    /// Largest matrix density the EOS covers (kg/m³).
    pub fn max_solid_density(&self) -> f64 {
        self.rho_s_max
    }

    fn v00(&self) -> f64 {
        1.0 / self.initial.density
    }

    fn alpha_at(&self, v: f64) -> f64 {
        match &self.model {
            Some(m) => m.alpha_of_strain((v * self.initial.density).ln()),
            None => 1.0,
        }
    }

    /// Lowest and top-temperature energies of a table's interpolated isochore at ρ.
    fn table_energy_range(t: &crate::eos::table::TableEos, rho: f64) -> (f64, f64) {
        let d = t.data();
        let nr = d.rho.len();
        let k = d.rho.partition_point(|&r| r <= rho).saturating_sub(1).min(nr - 2);
        let w = ((rho - d.rho[k]) / (d.rho[k + 1] - d.rho[k])).clamp(0.0, 1.0);
        let mut lo = f64::INFINITY;
        let mut top = 0.0;
        for j in 0..d.temp.len() {
            let e = (1.0 - w) * d.e[d.index(j, k)] + w * d.e[d.index(j, k + 1)];
            lo = lo.min(e);
            top = e;
        }
        (lo, top)
    }

    /// F at x = V_00 − V for particle velocity `up` (module documentation).
    fn trial(&self, up: f64, x: f64) -> Result<Trial, Outside> {
        let v00 = self.v00();
        let v = v00 - x;
        let e = self.initial.energy + 0.5 * up * up + self.initial.pressure * x;
        let alpha = match &self.model {
            Some(m) if self.thermal_expansion > 0.0 => m.alpha_of_strain((v * self.initial.density).ln() - self.thermal_expansion * (e - self.initial.energy)),
            _ => self.alpha_at(v),
        };
        let rho_s = alpha / v;
        if rho_s.is_nan() || rho_s > self.rho_s_max * (1.0 + 1e-12) {
            return Err(Outside::Dense);
        }
        if let Eos::Table(t) = &self.eos {
            let (lo, top) = Self::table_energy_range(t, rho_s);
            // exact bounds: a lookup inside them is never a (counted) table clamp
            if e < lo {
                return Err(Outside::Cold);
            }
            if e > top {
                return Err(Outside::Hot);
            }
        }
        let p = self.eos.pressure_sound(rho_s, e).0 / alpha;
        let f = p - self.initial.pressure - up * up / x;
        Ok(Trial { f, p, alpha, rho_s, e })
    }

    /// "F ≥ 0" (the root lies at smaller x) for a trial; outside states count as the
    /// side they lie on (denser or colder: ≥ 0; hotter: < 0).
    fn positive(t: &Result<Trial, Outside>) -> bool {
        match t {
            Ok(t) => t.f >= 0.0,
            Err(Outside::Dense) | Err(Outside::Cold) => true,
            Err(Outside::Hot) => false,
        }
    }

    /// The Hugoniot state with particle velocity `up` (m/s, > 0).
    pub fn at_up(&self, up: f64) -> Result<HugoniotPoint, String> {
        if !(up.is_finite() && up > 0.0) {
            return Err(format!("u_p = {up} m/s: must be a positive finite particle velocity"));
        }
        let v00 = self.v00();
        let x_max = v00 - self.v_min;
        // geometric scan in x from 1e-12 x_max up, for the first sign change
        let n = 240;
        let mut lo: Option<f64> = None;
        let mut hi: Option<f64> = None;
        let mut saw_hot = false;
        for i in 0..=n {
            let x = x_max * 10f64.powf(-12.0 + 12.0 * i as f64 / n as f64);
            let t = self.trial(up, x);
            if matches!(t, Err(Outside::Hot)) {
                saw_hot = true;
            }
            if Self::positive(&t) {
                hi = Some(x);
                break;
            }
            lo = Some(x);
        }
        let Some(hi) = hi else {
            return Err(self.beyond(up, saw_hot));
        };
        let (lo, hi) = crate::roots::bisect(lo.unwrap_or(0.0), hi, usize::MAX, crate::roots::unseparated, |x| !Self::positive(&self.trial(up, x)));
        // the end with the smaller residual
        let best =
            [lo, hi].into_iter().filter(|&x| x > 0.0).filter_map(|x| self.trial(up, x).ok().map(|t| (x, t))).min_by(|a, b| a.1.f.abs().total_cmp(&b.1.f.abs()));
        let Some((x, t)) = best else {
            return Err(self.beyond(up, saw_hot || matches!(self.trial(up, hi), Err(Outside::Hot))));
        };
        let scale = t.p.abs().max(self.initial.pressure.abs()).max(up * up / x);
        if t.f.is_nan() || t.f.abs() > 1e-9 * scale {
            // the bisection ended on the edge of the EOS's range, or on a jump of P
            let ends = [self.trial(up, lo), self.trial(up, hi)];
            if ends.iter().any(|t| matches!(t, Err(Outside::Hot))) {
                return Err(self.beyond(up, true));
            }
            if ends.iter().any(|t| matches!(t, Err(Outside::Dense))) {
                return Err(self.beyond(up, false));
            }
            let why = if ends.iter().any(|t| matches!(t, Err(Outside::Cold))) {
                "it would lie below the table's lowest temperature".to_string()
            } else {
                format!("the EOS pressure jumps there (residual {:.3e} Pa at rho_s = {:.6e} kg/m^3)", t.f, t.rho_s)
            };
            return Err(format!("u_p = {up} m/s: no Hugoniot state consistent with the EOS: {why}"));
        }
        let v = v00 - x;
        Ok(HugoniotPoint {
            up,
            us: up * v00 / x,
            pressure: t.p,
            density: 1.0 / v,
            distension: t.alpha,
            temperature: self.eos.temperature(t.rho_s, t.e),
            energy: t.e,
        })
    }

    fn beyond(&self, up: f64, hot: bool) -> String {
        let kind = if self.model.is_some() { "porous Hugoniot" } else { "Hugoniot" };
        if hot {
            let tmax = match &self.eos {
                Eos::Table(t) => *t.data().temp.last().unwrap_or(&f64::NAN),
                _ => f64::NAN,
            };
            format!(
                "u_p = {up} m/s is beyond the reachable range of this {kind}: the shocked state would be hotter \
                 than the table's highest temperature ({tmax} K)"
            )
        } else {
            format!(
                "u_p = {up} m/s is beyond the reachable range of this {kind}: the shocked matrix would be denser \
                 than the EOS covers ({:.6e} kg/m^3)",
                self.rho_s_max
            )
        }
    }

    /// Symmetric impact of a flyer of the same (porous) material at `v` (m/s):
    /// u_p = v/2.
    pub fn symmetric_impact(&self, v: f64) -> Result<Impact, String> {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("impact velocity {v} m/s: must be a positive finite number"));
        }
        let p = self.at_up(0.5 * v)?;
        Ok(Impact { velocity: v, target: p, flyer: p })
    }

    /// Impact of `flyer` at `v` (m/s) onto this material at rest: the interface
    /// velocity u solves P_target(u) = P_flyer(v − u) (equal pressure and velocity at
    /// the contact), bracketed in (0, v) and bisected.
    pub fn impact_by(&self, flyer: &Hugoniot, v: f64) -> Result<Impact, String> {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("impact velocity {v} m/s: must be a positive finite number"));
        }
        let f = |u: f64| -> Result<(f64, HugoniotPoint, HugoniotPoint), String> {
            let t = self.at_up(u)?;
            let fl = flyer.at_up(v - u)?;
            Ok((t.pressure - fl.pressure, t, fl))
        };
        let (lo, hi) = (v * 1e-9, v * (1.0 - 1e-9));
        let (f_lo, _, _) = f(lo)?;
        let (f_hi, _, _) = f(hi)?;
        if !(f_lo < 0.0 && f_hi > 0.0) {
            return Err(format!(
                "impact at {v} m/s: no interface velocity in (0, v) gives equal pressures (P_target - P_flyer = \
                 {f_lo:e} Pa at u -> 0, {f_hi:e} Pa at u -> v)"
            ));
        }
        let converged = |lo: f64, hi: f64| crate::roots::unseparated(lo, hi) || hi - lo <= 1e-14 * v;
        let (lo, hi) = crate::roots::try_bisect(lo, hi, 200, converged, |u| Ok::<_, String>(f(u)?.0 < 0.0))?;
        let (a, b) = (f(lo)?, f(hi)?);
        let (_, target, fl) = if a.0.abs() <= b.0.abs() { a } else { b };
        Ok(Impact { velocity: v, target, flyer: fl })
    }
}

/// The flyer of an `--impact`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Flyer {
    /// A flyer of the same (porous) material: symmetric impact, u_p = v/2.
    Same,
    /// The non-porous solid of the same material onto the porous target
    /// (impedance match).
    Dense,
}

/// `mesoshock hugoniot`: principal Hugoniot points or impact states of a material,
/// optionally porous (ε–α, strength neglected). SI units; lists are comma-separated
/// velocities in m/s.
#[derive(Args, Debug, Clone, PartialEq)]
pub struct HugoniotArgs {
    /// A shipped table's name (dunite, serpentine, dunite-aneos, serpentine-aneos) or a
    /// table file (.mstab, .aneos, SESAME text).
    #[arg(long, value_name = "NAME_OR_TABLE")]
    pub material: String,
    /// Initial porosity φ0 in [0, 1) (α0 = 1/(1 − φ0); 0: non-porous).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_name = "PHI0")]
    pub porosity: f64,
    /// ε–α compaction rate κ > 0 (iSALE KAPPA).
    #[arg(long, default_value_t = 0.98, allow_hyphen_values = true)]
    pub kappa: f64,
    /// Distension at the exponential → power-law transition, 1 ≤ αx ≤ αe (iSALE
    /// ALPHAX; 1: no power law).
    #[arg(long = "alpha-x", default_value_t = 1.0, allow_hyphen_values = true, value_name = "ALPHA_X")]
    pub alpha_x: f64,
    /// Volumetric strain at the onset of plastic compaction εe ≤ 0 (iSALE EPSE0).
    #[arg(long = "eps-e", default_value_t = -1e-5, allow_hyphen_values = true, value_name = "EPS_E")]
    pub eps_e: f64,
    /// Ratio χ of the porous elastic to the matrix sound speed at α0, in (0, 1]
    /// (iSALE CHI).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub chi: f64,
    /// Particle velocities (m/s), comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "LIST", allow_hyphen_values = true, required_unless_present = "impact", conflicts_with = "impact")]
    pub up: Vec<f64>,
    /// Impact velocities (m/s), comma-separated: the target's shocked state.
    #[arg(long, value_delimiter = ',', value_name = "LIST", allow_hyphen_values = true)]
    pub impact: Vec<f64>,
    /// With --impact: `same` (a flyer of the same porous material, u_p = v/2;
    /// the default) or `dense` (the non-porous solid of the same material).
    /// (`run` refuses it with --up.)
    #[arg(long, value_enum)]
    pub flyer: Option<Flyer>,
    /// Print JSON (a list of {up, us, pressure, density, distension, temperature}, SI)
    /// instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Keep the solid's thermal expansion in the strain that drives compaction (the
    /// ε–α model without the correction of Wünnemann et al. 2006; a scene's
    /// `numerics.compaction_thermal_strain = false`). By default it is left out, as
    /// the hydrocode does.
    #[arg(long)]
    pub no_thermal_strain: bool,
}

/// Runs `mesoshock hugoniot`: the text (a table with units) or JSON to print.
/// Errors name the option, the value and what is allowed.
pub fn run(args: &HugoniotArgs) -> Result<String, String> {
    // parameters, checked with the option names
    let phi0 = args.porosity;
    if !(phi0.is_finite() && (0.0..1.0).contains(&phi0)) {
        return Err(format!("--porosity {phi0}: must lie in [0, 1)"));
    }
    if !(args.kappa.is_finite() && args.kappa > 0.0) {
        return Err(format!("--kappa {}: must be a finite number > 0", args.kappa));
    }
    if !(args.eps_e.is_finite() && args.eps_e <= 0.0) {
        return Err(format!("--eps-e {}: must be a finite number <= 0 (strain is negative in compression)", args.eps_e));
    }
    if !(args.chi.is_finite() && args.chi > 0.0 && args.chi <= 1.0) {
        return Err(format!("--chi {}: must lie in (0, 1]", args.chi));
    }
    let model = EpsAlpha::try_from(EpsAlphaSpec { porosity: phi0, eps_e: args.eps_e, kappa: args.kappa, alpha_x: 1.0, chi: args.chi })
        .map_err(|e| format!("--porosity {phi0}: {e}"))?;
    let alpha_e = model.alpha_e();
    if !(args.alpha_x.is_finite() && args.alpha_x >= 1.0 && args.alpha_x <= alpha_e) {
        return Err(format!(
            "--alpha-x {}: must lie in [1, alpha_e] = [1, {alpha_e}] (alpha_e: the distension at the end of the \
             elastic regime; 1 for --porosity 0)",
            args.alpha_x
        ));
    }
    let model = EpsAlpha { alpha_x: args.alpha_x, ..model };
    // velocities
    let (list, name) = match (args.up.is_empty(), args.impact.is_empty()) {
        (false, true) => (&args.up, "--up"),
        (true, false) => (&args.impact, "--impact"),
        (true, true) => return Err("one of --up LIST or --impact LIST is required (velocities in m/s)".into()),
        (false, false) => return Err("--up and --impact cannot be used together".into()),
    };
    if args.flyer.is_some() && name == "--up" {
        return Err("--flyer: only used with --impact".into());
    }
    for &v in list {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} {v}: must be a positive finite velocity in m/s"));
        }
    }
    let table = library::load(&args.material, Path::new(".")).map_err(|e| format!("--material {}: {e}", args.material))?;
    let source = table.source().to_string();
    let target = Hugoniot::new(Eos::Table(table), Some(model)).map_err(|e| format!("--material {}: {e}", args.material))?;
    let target = if args.no_thermal_strain { target } else { target.with_thermal_strain() };
    let flyer_kind = args.flyer.unwrap_or(Flyer::Same);
    let dense = if name == "--impact" && flyer_kind == Flyer::Dense { Some(target.solid()) } else { None };

    let mut rows: Vec<(Option<f64>, HugoniotPoint)> = Vec::with_capacity(list.len());
    for &v in list {
        let point = if name == "--up" {
            target.at_up(v)
        } else if let Some(fl) = &dense {
            target.impact_by(fl, v).map(|i| i.target)
        } else {
            target.symmetric_impact(v).map(|i| i.target)
        };
        let point = point.map_err(|e| format!("{name} {v}: {e}"))?;
        rows.push(((name == "--impact").then_some(v), point));
    }

    if args.json {
        let pts: Vec<HugoniotPoint> = rows.iter().map(|r| r.1).collect();
        let mut s = serde_json::to_string_pretty(&pts).map_err(|e| format!("JSON output: {e}"))?;
        s.push('\n');
        return Ok(s);
    }
    let ini = target.initial();
    let mut s = String::new();
    let _ = writeln!(s, "# principal Hugoniot of {} (table {source}), strength neglected", args.material);
    let _ = writeln!(
        s,
        "# solid initial state: rho_s0 = {:.6} kg/m^3, T0 = {} K, e0 = {:.6e} J/kg, P_s0 = {:.4e} Pa",
        ini.solid_density,
        ini.temperature,
        ini.energy,
        ini.pressure * ini.distension
    );
    if let Some(m) = target.model() {
        let d = m.derived();
        let _ = writeln!(
            s,
            "# porous (eps-alpha): porosity {} (alpha0 {:.6}), kappa {}, eps_e {:e}, alpha_x {}, chi {}; \
             alpha_e {:.6}, eps_x {:.6}, eps_c {:.6}",
            phi0, m.alpha0, m.kappa, m.eps_e, m.alpha_x, m.chi, d.alpha_e, d.eps_x, d.eps_c
        );
        if !args.no_thermal_strain {
            let _ = writeln!(
                s,
                "# compaction strain without the solid's thermal expansion Gamma0/c0^2 = {:.4e} kg/J (--no-thermal-strain: with it)",
                crate::porosity::thermal_expansion(target.eos())
            );
        }
        let _ = writeln!(s, "# bulk initial density rho00 = {:.6} kg/m^3, P0 = {:.4e} Pa", ini.density, ini.pressure);
    } else {
        let _ = writeln!(s, "# non-porous");
    }
    if name == "--impact" {
        let _ = writeln!(
            s,
            "# impact: {} onto the target at rest; rows are the target's shocked state",
            match flyer_kind {
                Flyer::Same => "flyer of the same material (symmetric, u_p = v/2)",
                Flyer::Dense => "flyer of the non-porous solid of the same material (impedance match)",
            }
        );
    }
    let _ = writeln!(
        s,
        "{}{:>10} {:>10} {:>11} {:>12} {:>10} {:>10}",
        if name == "--impact" { format!("{:>10} ", "v m/s") } else { String::new() },
        "up m/s",
        "Us m/s",
        "P GPa",
        "rho kg/m^3",
        "alpha",
        "T K"
    );
    for (v, p) in &rows {
        let _ = writeln!(
            s,
            "{}{:>10.2} {:>10.2} {:>11.5} {:>12.3} {:>10.5} {:>10.1}",
            v.map_or(String::new(), |v| format!("{v:>10.1} ")),
            p.up,
            p.us,
            p.pressure * 1e-9,
            p.density,
            p.distension,
            p.temperature
        );
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::MieGruneisen;

    fn mg() -> Eos {
        Eos::MieGruneisen(MieGruneisen::new(3320.0, 6600.0, 0.86, 0.82, 1000.0, 298.0))
    }

    #[test]
    fn mie_gruneisen_hugoniot_is_linear_us_up() {
        let h = Hugoniot::new(mg(), None).unwrap();
        for up in [10.0, 500.0, 2000.0, 4000.0] {
            let p = h.at_up(up).unwrap();
            let us = 6600.0 + 0.86 * up;
            assert!((p.us - us).abs() < 1e-9 * us, "{} vs {us}", p.us);
            assert!((p.pressure - 3320.0 * us * up).abs() < 1e-9 * p.pressure);
            assert_eq!(p.distension, 1.0);
        }
    }

    #[test]
    fn porous_point_obeys_jump_conditions_and_curve() {
        for (m, up) in [
            (EpsAlpha::try_from(EpsAlphaSpec { porosity: 0.6, eps_e: -1e-5, kappa: 0.98, alpha_x: 1.0, chi: 1.0 }).unwrap(), [50.0, 500.0, 1500.0, 5000.0]),
            (EpsAlpha::try_from(EpsAlphaSpec { porosity: 0.5, eps_e: -1e-3, kappa: 0.9, alpha_x: 1.1, chi: 0.5 }).unwrap(), [1.0, 100.0, 1000.0, 3000.0]),
        ] {
            check_porous(&m, &up);
        }
    }

    fn check_porous(m: &EpsAlpha, ups: &[f64]) {
        let m = *m;
        let h = Hugoniot::new(mg(), Some(m)).unwrap();
        let ini = *h.initial();
        for &up in ups {
            let p = h.at_up(up).unwrap();
            let (v00, v) = (1.0 / ini.density, 1.0 / p.density);
            let mom = ini.density * p.us * p.up;
            assert!(((p.pressure - ini.pressure) - mom).abs() <= 1e-9 * mom);
            let de = 0.5 * (p.pressure + ini.pressure) * (v00 - v);
            assert!(((p.energy - ini.energy) - de).abs() <= 1e-9 * de);
            assert!((p.distension - m.alpha_of_strain((v / v00).ln())).abs() < 1e-12);
        }
    }

    #[test]
    fn refuses_nonpositive_up() {
        let h = Hugoniot::new(mg(), None).unwrap();
        assert!(h.at_up(0.0).is_err());
        assert!(h.at_up(f64::NAN).is_err());
        // beyond the capped Mie–Grüneisen reference curve: an error, not NaN
        let e = h.at_up(1e6).unwrap_err();
        assert!(e.contains("beyond the reachable range"), "{e}");
    }
}
