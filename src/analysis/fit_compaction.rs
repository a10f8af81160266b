//! `mesoshock fit compaction`: the ε–α parameters κ and α_x of the homogenised
//! chondrule/matrix mixture that make its porous Hugoniot reproduce the bulk
//! results of a velocity sweep (docs/method.md §6.4).
//!
//! Model of one run: the mixture is the solid EOS (dunite by default) with the ε–α
//! model of initial porosity φ_bi (α_0 = 1/(1 − φ_bi)), ε_e (−1e-5 unless given),
//! χ = 1, and the trial κ, α_x; strength is neglected. The impact is symmetric (a
//! flyer of the same mixture), so the shocked state is the Hugoniot point at
//! u_p = v_i/2 ([`Hugoniot::symmetric_impact`]). It predicts the shock pressure
//! P (Pa), the shocked temperature T (K) and the porosity 1 − 1/α; compaction is
//! irreversible in the ε–α model, so the porosity of the shocked state is also the
//! porosity after release.
//!
//! Least squares on the residuals of each row (weights w_P, w_T, w_φ, default 1):
//! r_P = w_P (P − P_sh)/P_sh, r_T = w_T (T − T_bp)/T_bp and
//! r_φ = w_φ (φ − φ_bf)/φ_bi — porosity relative to the initial porosity because
//! φ_bf may be near zero. The cost Σ r² is minimised by Nelder–Mead in the bounded
//! coordinates κ = 1.5 s(u), α_x = 1 + (α_e − 1) s(w), s the logistic function, so
//! κ ∈ (0, 1.5] and α_x ∈ [1, α_e] (α_e ≤ α_0 the distension at the end of the
//! elastic regime, the smallest over the rows), started from the best point of a
//! coarse grid and restarted once from its result. The ±1σ estimate is the usual
//! linearisation: cov = s² (JᵀJ)⁻¹, s² = Σr²/(n − 2), J the finite-difference
//! Jacobian of the residuals in (κ, α_x).

use crate::analysis::hugoniot::Hugoniot;
use crate::analysis::results_table::{ResultsTable, Rows, Selection};
use crate::eos::{Eos, library};
use crate::porosity::{EpsAlpha, EpsAlphaSpec};
use clap::Args;
use std::path::{Path, PathBuf};

/// Upper bound of κ.
pub const KAPPA_MAX: f64 = 1.5;

/// The bulk result of one run (SI).
#[derive(Clone, Debug)]
pub struct Observation {
    /// Where it came from ("line 3"), for reports.
    pub source: String,
    /// Impact velocity v_i, m/s.
    pub v_i: f64,
    /// Initial bulk porosity φ_bi.
    pub phi_bi: f64,
    /// Bulk shock pressure P_sh, Pa.
    pub p_sh: f64,
    /// Bulk peak temperature T_bp, K.
    pub t_bp: f64,
    /// Final bulk porosity φ_bf.
    pub phi_bf: f64,
}

/// The model's shocked state for one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    pub pressure: f64,
    pub temperature: f64,
    pub porosity: f64,
}

/// Settings of the fit.
#[derive(Clone, Copy, Debug)]
pub struct FitSettings {
    /// ε_e of the ε–α model (≤ 0).
    pub eps_e: f64,
    /// Weights of the pressure, temperature and porosity residuals (≥ 0).
    pub weights: [f64; 3],
}

impl Default for FitSettings {
    fn default() -> Self {
        Self { eps_e: -1e-5, weights: [1.0, 1.0, 1.0] }
    }
}

impl FitSettings {
    pub fn check(&self) -> Result<(), String> {
        if !(self.eps_e.is_finite() && self.eps_e <= 0.0) {
            return Err(format!("--eps-e {}: must be a finite number ≤ 0", self.eps_e));
        }
        if self.weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) || self.weights.iter().all(|w| *w == 0.0) {
            return Err(format!("--weights {:?}: need finite numbers ≥ 0, not all 0", self.weights));
        }
        Ok(())
    }
}

/// The fitted parameters with their residuals.
#[derive(Clone, Debug)]
pub struct Fit {
    pub kappa: f64,
    pub alpha_x: f64,
    /// ±1σ estimates (None when there are no more residuals than parameters or the
    /// Jacobian is singular).
    pub sigma_kappa: Option<f64>,
    pub sigma_alpha_x: Option<f64>,
    /// Σ r² at the optimum.
    pub cost: f64,
    /// Upper bound of α_x used.
    pub alpha_x_max: f64,
    /// Whether any fitted shocked state reaches below α_x (the power-law regime):
    /// otherwise the data only say α_x ≤ the smallest shocked distension.
    pub alpha_x_constrained: bool,
    /// Per row: the prediction and the weighted residuals (r_P, r_T, r_φ).
    pub rows: Vec<(Prediction, [f64; 3])>,
    pub evaluations: usize,
}

/// The symmetric-impact state of the mixture with these parameters.
pub fn predict(eos: &Eos, phi_bi: f64, kappa: f64, alpha_x: f64, eps_e: f64, v_i: f64) -> Result<Prediction, String> {
    let model = EpsAlpha::try_from(EpsAlphaSpec { porosity: phi_bi, eps_e: eps_e, kappa: kappa, alpha_x: alpha_x, chi: 1.0 })?;
    let h = Hugoniot::new(eos.clone(), Some(model))?;
    let p = h.symmetric_impact(v_i)?.target;
    Ok(Prediction { pressure: p.pressure, temperature: p.temperature, porosity: 1.0 - 1.0 / p.distension })
}

/// The weighted residuals (r_P, r_T, r_φ) of one row.
pub fn residuals(obs: &Observation, pred: &Prediction, w: [f64; 3]) -> [f64; 3] {
    [w[0] * (pred.pressure - obs.p_sh) / obs.p_sh, w[1] * (pred.temperature - obs.t_bp) / obs.t_bp, w[2] * (pred.porosity - obs.phi_bf) / obs.phi_bi]
}

/// Checks the rows: positive velocities, pressures and temperatures, porosities
/// in (0, 1) initially and [0, 1) finally.
pub fn validate(obs: &[Observation]) -> Result<(), String> {
    if obs.is_empty() {
        return Err("no rows to fit".into());
    }
    for o in obs {
        let checks = [
            ("v_i", o.v_i, o.v_i > 0.0, "> 0 m/s"),
            ("phi_bi", o.phi_bi, o.phi_bi > 0.0 && o.phi_bi < 1.0, "in (0, 1)"),
            ("P_sh", o.p_sh, o.p_sh > 0.0, "> 0 Pa"),
            ("T_bp", o.t_bp, o.t_bp > 0.0, "> 0 K"),
            ("phi_bf", o.phi_bf, (0.0..1.0).contains(&o.phi_bf), "in [0, 1)"),
        ];
        for (name, v, ok, what) in checks {
            if !(v.is_finite() && ok) {
                return Err(format!("{}: column {name}: value {v} must be {what}", o.source));
            }
        }
    }
    Ok(())
}

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

fn logit(s: f64) -> f64 {
    let s = s.clamp(1e-12, 1.0 - 1e-12);
    (s / (1.0 - s)).ln()
}

/// The problem in the bounded coordinates (u, w).
struct Problem<'a> {
    eos: &'a Eos,
    obs: &'a [Observation],
    settings: FitSettings,
    alpha_x_max: f64,
    evaluations: usize,
}

impl Problem<'_> {
    fn params(&self, z: [f64; 2]) -> (f64, f64) {
        (KAPPA_MAX * logistic(z[0]), 1.0 + (self.alpha_x_max - 1.0) * logistic(z[1]))
    }
    fn coords(&self, kappa: f64, alpha_x: f64) -> [f64; 2] {
        [logit(kappa / KAPPA_MAX), logit((alpha_x - 1.0) / (self.alpha_x_max - 1.0))]
    }
    fn rows(&mut self, kappa: f64, alpha_x: f64) -> Result<Vec<(Prediction, [f64; 3])>, String> {
        self.evaluations += 1;
        let s = self.settings;
        self.obs
            .iter()
            .map(|o| {
                let p = predict(self.eos, o.phi_bi, kappa, alpha_x, s.eps_e, o.v_i).map_err(|e| format!("{}: {e}", o.source))?;
                Ok((p, residuals(o, &p, s.weights)))
            })
            .collect()
    }
    /// Σ r², or +∞ where the model has no state (outside the EOS range).
    fn cost(&mut self, z: [f64; 2]) -> f64 {
        let (k, a) = self.params(z);
        match self.rows(k, a) {
            Ok(rows) => rows.iter().flat_map(|(_, r)| r.iter()).map(|r| r * r).sum(),
            Err(_) => f64::INFINITY,
        }
    }
}

/// Nelder–Mead minimisation of `f` from `start` with initial steps `step`.
fn nelder_mead(f: &mut impl FnMut([f64; 2]) -> f64, start: [f64; 2], step: f64, max_evals: usize) -> ([f64; 2], f64) {
    let mut simplex: Vec<([f64; 2], f64)> = [start, [start[0] + step, start[1]], [start[0], start[1] + step]].iter().map(|&p| (p, f(p))).collect();
    let mut evals = 3;
    let lerp = |a: [f64; 2], b: [f64; 2], t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    while evals < max_evals {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (best, worst) = (simplex[0], simplex[2]);
        let size = (1..3).map(|k| (simplex[k].0[0] - best.0[0]).abs().max((simplex[k].0[1] - best.0[1]).abs())).fold(0.0, f64::max);
        if size < 1e-10 || (worst.1 - best.1).abs() <= 1e-16 * best.1.abs() + 1e-300 && size < 1e-6 {
            break;
        }
        let centroid = lerp(simplex[0].0, simplex[1].0, 0.5);
        let reflected = lerp(centroid, worst.0, -1.0);
        let fr = f(reflected);
        evals += 1;
        if fr < best.1 {
            let expanded = lerp(centroid, worst.0, -2.0);
            let fe = f(expanded);
            evals += 1;
            simplex[2] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[1].1 {
            simplex[2] = (reflected, fr);
        } else {
            let contracted = if fr < worst.1 { lerp(centroid, reflected, 0.5) } else { lerp(centroid, worst.0, 0.5) };
            let fc = f(contracted);
            evals += 1;
            if fc < worst.1.min(fr) {
                simplex[2] = (contracted, fc);
            } else {
                for k in 1..3 {
                    let p = lerp(best.0, simplex[k].0, 0.5);
                    simplex[k] = (p, f(p));
                    evals += 1;
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    (simplex[0].0, simplex[0].1)
}

/// Fits κ and α_x to `obs` with the solid EOS `eos`.
pub fn fit(eos: &Eos, obs: &[Observation], settings: FitSettings) -> Result<Fit, String> {
    validate(obs)?;
    settings.check()?;
    let alpha_x_max = obs
        .iter()
        .map(|o| EpsAlpha::try_from(EpsAlphaSpec { porosity: o.phi_bi, eps_e: settings.eps_e, kappa: 1.0, alpha_x: 1.0, chi: 1.0 }).map(|m| m.alpha_e()))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    let mut pb = Problem { eos, obs, settings, alpha_x_max, evaluations: 0 };
    let start = coarse_start(&mut pb)?;
    let mut cost = |z: [f64; 2]| pb.cost(z);
    let (z, _) = nelder_mead(&mut cost, start, 0.5, 400);
    let (z, c) = nelder_mead(&mut cost, z, 0.05, 400);
    let (kappa, alpha_x) = pb.params(z);
    let rows = pb.rows(kappa, alpha_x)?;
    let (sigma_kappa, sigma_alpha_x) = sigmas(&mut pb, kappa, alpha_x, &rows, c);
    let alpha_x_constrained = rows.iter().any(|(p, _)| 1.0 / (1.0 - p.porosity) < alpha_x * (1.0 - 1e-9));
    Ok(Fit { kappa, alpha_x, sigma_kappa, sigma_alpha_x, cost: c, alpha_x_max, alpha_x_constrained, rows, evaluations: pb.evaluations })
}

/// The best point of a 6 × 6 grid over the bounds, or the model's error when no
/// grid point has a state for every row.
fn coarse_start(pb: &mut Problem) -> Result<[f64; 2], String> {
    let mut best: Option<([f64; 2], f64)> = None;
    for i in 0..6 {
        for j in 0..6 {
            let kappa = KAPPA_MAX * (0.1 + 0.16 * i as f64);
            let alpha_x = 1.0 + (pb.alpha_x_max - 1.0) * (0.02 + 0.19 * j as f64);
            let z = pb.coords(kappa, alpha_x);
            let c = pb.cost(z);
            if c.is_finite() && best.is_none_or(|b| c < b.1) {
                best = Some((z, c));
            }
        }
    }
    match best {
        Some((z, _)) => Ok(z),
        None => Err(pb.rows(0.9, 1.0 + 0.5 * (pb.alpha_x_max - 1.0)).err().unwrap_or_else(|| "no parameters give a state for every row".into())),
    }
}

/// ±1σ of (κ, α_x) from cov = s² (JᵀJ)⁻¹ with a central-difference Jacobian.
fn sigmas(pb: &mut Problem, kappa: f64, alpha_x: f64, rows: &[(Prediction, [f64; 3])], cost: f64) -> (Option<f64>, Option<f64>) {
    let n = rows.len() * pb.settings.weights.iter().filter(|w| **w > 0.0).count();
    if n <= 2 {
        return (None, None);
    }
    let flat = |r: &[(Prediction, [f64; 3])]| r.iter().flat_map(|(_, r)| *r).collect::<Vec<f64>>();
    // Central differences, one-sided where a bound is near.
    let (hk, ha) = (1e-4 * kappa, 1e-4 * (pb.alpha_x_max - 1.0));
    let (k_lo, k_hi) = ((kappa - hk).max(1e-9), (kappa + hk).min(KAPPA_MAX));
    let (a_lo, a_hi) = ((alpha_x - ha).max(1.0), (alpha_x + ha).min(pb.alpha_x_max));
    let mut column = |(k0, a0): (f64, f64), (k1, a1): (f64, f64), span: f64| -> Option<Vec<f64>> {
        let (lo, hi) = (pb.rows(k0, a0).ok()?, pb.rows(k1, a1).ok()?);
        (span > 0.0).then(|| flat(&hi).iter().zip(flat(&lo)).map(|(h, l)| (h - l) / span).collect())
    };
    let jk = column((k_lo, alpha_x), (k_hi, alpha_x), k_hi - k_lo);
    let ja = column((kappa, a_lo), (kappa, a_hi), a_hi - a_lo);
    let (Some(jk), Some(ja)) = (jk, ja) else { return (None, None) };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let (a, b, d) = (dot(&jk, &jk), dot(&jk, &ja), dot(&ja, &ja));
    let det = a * d - b * b;
    if !(det > 0.0) {
        return (None, None);
    }
    let s2 = cost / (n - 2) as f64;
    (Some((s2 * d / det).sqrt()), Some((s2 * a / det).sqrt()))
}

/// The run rows of a results table to fit: all, or those of one `matrix_material`.
pub fn observations(table: &ResultsTable, material: Option<&str>) -> Result<Vec<Observation>, String> {
    observations_of(table, &table.select(Rows::Runs)?, material)
}

/// The selected rows of a results table to fit: all, or those of one `matrix_material`.
pub fn observations_of(table: &ResultsTable, selection: &Selection, material: Option<&str>) -> Result<Vec<Observation>, String> {
    table.require(&["v_i", "phi_bi", "P_sh", "T_bp", "phi_bf"])?;
    let kinds: std::collections::BTreeSet<&str> = selection.rows.iter().filter_map(|&r| table.text(r, "matrix_material")).collect();
    if material.is_none() && kinds.len() > 1 {
        let list: Vec<&str> = kinds.into_iter().collect();
        return Err(format!("{}: rows of several mixtures (matrix_material: {}); choose one with --matrix-material", table.file(), list.join(", ")));
    }
    let mut out = Vec::new();
    for &r in &selection.rows {
        if material.is_some_and(|m| table.text(r, "matrix_material") != Some(m)) {
            continue;
        }
        let n = |c| table.number(r, c);
        out.push(Observation {
            source: format!("{}: {}", table.file(), table.place(r)),
            v_i: n("v_i")?,
            phi_bi: n("phi_bi")?,
            p_sh: n("P_sh")?,
            t_bp: n("T_bp")?,
            phi_bf: n("phi_bf")?,
        });
    }
    if out.is_empty() {
        return Err(format!("{}: no {} rows with matrix_material = {}", table.file(), selection.kind.name(), material.unwrap_or("?")));
    }
    Ok(out)
}

/// Arguments of `mesoshock fit compaction`.
#[derive(Args, Debug)]
#[command(after_help = "Example:\n  mesoshock fit compaction sweep.csv --matrix-material serpentine --json")]
pub struct FitCompactionArgs {
    /// Results of a velocity sweep (CSV with a header line, or JSON) with columns
    /// v_i, phi_bi, P_sh, T_bp, phi_bf (SI), one row per run.
    pub results: PathBuf,
    /// Rows to fit: every run, or the seed means of a sweep with seeds (fewer points,
    /// the same weight each).
    #[arg(long, value_enum, default_value = "runs", value_name = "ROWS")]
    pub rows: Rows,
    /// The solid EOS of the mixture: a shipped table's name or a table file.
    #[arg(long, default_value = "dunite", value_name = "NAME_OR_TABLE")]
    pub solid: String,
    /// Only the rows whose matrix_material is this.
    #[arg(long, value_name = "NAME")]
    pub matrix_material: Option<String>,
    /// ε_e of the ε–α model (≤ 0).
    #[arg(long = "eps-e", default_value_t = -1e-5, allow_hyphen_values = true)]
    pub eps_e: f64,
    /// Weights of the pressure, temperature and porosity residuals.
    #[arg(long, value_delimiter = ',', num_args = 3, default_values_t = [1.0, 1.0, 1.0], value_name = "WP,WT,WPHI")]
    pub weights: Vec<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mesoshock fit compaction`; returns the exit code.
pub fn main(a: FitCompactionArgs) -> i32 {
    let prepared = (|| {
        let table = ResultsTable::load(&a.results)?;
        let selection = table.select(a.rows)?;
        let obs = observations_of(&table, &selection, a.matrix_material.as_deref())?;
        let material = a.matrix_material.as_ref().map_or(String::new(), |m| format!(", {} of them with matrix_material = {m}", obs.len()));
        eprintln!("mesoshock: fit compaction: {}{material}", selection.note);
        let eos = Eos::Table(library::load(&a.solid, Path::new(".")).map_err(|e| format!("--solid {}: {e}", a.solid))?);
        let weights: [f64; 3] = a.weights.clone().try_into().map_err(|_| "--weights: give three numbers WP,WT,WPHI".to_string())?;
        let settings = FitSettings { eps_e: a.eps_e, weights };
        validate(&obs)?;
        settings.check()?;
        Ok::<_, String>((obs, eos, settings))
    })();
    let (obs, eos, settings) = match prepared {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return crate::error::EXIT_INPUT;
        }
    };
    match fit(&eos, &obs, settings) {
        Ok(f) => {
            for w in conditioning_warnings(&obs, &f) {
                eprintln!("warning: {w}");
            }
            if a.json {
                println!("{}", json_report(&a, &obs, &f));
            } else {
                print!("{}", table_report(&a, &obs, &f));
            }
            crate::error::EXIT_OK
        }
        Err(e) => {
            eprintln!("error: fit failed: {e}");
            crate::error::EXIT_RUN_FAILED
        }
    }
}

/// σ above this share of the value (of κ, or of α_x − 1) counts as ill-conditioned.
pub const ILL_CONDITIONED: f64 = 0.5;

/// Why the fitted (κ, α_x) are poorly determined by these rows, each with the runs
/// that would help; empty when the fit is well conditioned.
pub fn conditioning_warnings(obs: &[Observation], f: &Fit) -> Vec<String> {
    let mut out = Vec::new();
    let mut speeds: Vec<f64> = obs.iter().map(|o| o.v_i).collect();
    speeds.sort_by(f64::total_cmp);
    let (slowest, fastest) = (speeds.first().copied().unwrap_or(f64::NAN), speeds.last().copied().unwrap_or(f64::NAN));
    let listed = speeds.iter().map(|v| format!("{v:.0}")).collect::<Vec<_>>().join(", ");
    // Which runs would add information on κ.
    let more_for_kappa = if obs.iter().all(|o| o.phi_bf < 0.01) {
        format!(
            "every row ends fully compacted (φ_bf < 0.01), so porosity says nothing about κ: add slower runs (below {slowest:.0} m/s) whose samples keep porosity"
        )
    } else if fastest < 1.5 * slowest {
        format!("the rows span {slowest:.0}–{fastest:.0} m/s only: add runs below and above that range")
    } else {
        format!("add runs between the present speeds ({listed} m/s)")
    };
    match f.sigma_kappa {
        None => out.push(format!("κ has no error estimate ({} rows, 3 residuals each, for 2 parameters, or a singular Jacobian): {more_for_kappa}", obs.len())),
        Some(s) if s > ILL_CONDITIONED * f.kappa => {
            out.push(format!("the fit is ill-conditioned: κ = {:.3} ± {s:.3} (σ is {:.0} % of κ); {more_for_kappa}", f.kappa, 100.0 * s / f.kappa))
        }
        _ => {}
    }
    if f.alpha_x_constrained
        && let Some(s) = f.sigma_alpha_x
        && f.alpha_x > 1.0
        && s > ILL_CONDITIONED * (f.alpha_x - 1.0)
    {
        out.push(format!(
            "α_x is poorly determined: α_x = {:.4} ± {s:.4} (σ above {:.0} % of α_x − 1): add faster runs (above {fastest:.0} m/s), whose shocked states reach the power-law regime",
            f.alpha_x,
            100.0 * ILL_CONDITIONED
        ));
    }
    out
}

fn json_report(a: &FitCompactionArgs, obs: &[Observation], f: &Fit) -> String {
    let rows: Vec<serde_json::Value> = obs
        .iter()
        .zip(&f.rows)
        .map(|(o, (p, r))| {
            serde_json::json!({
                "source": o.source, "v_i": o.v_i, "phi_bi": o.phi_bi,
                "P_sh": o.p_sh, "T_bp": o.t_bp, "phi_bf": o.phi_bf,
                "P_model": p.pressure, "T_model": p.temperature, "phi_model": p.porosity,
                "r_P": r[0], "r_T": r[1], "r_phi": r[2],
            })
        })
        .collect();
    let doc = serde_json::json!({
        "kappa": f.kappa, "alpha_x": f.alpha_x, "sigma_kappa": f.sigma_kappa, "sigma_alpha_x": f.sigma_alpha_x,
        "cost": f.cost, "alpha_x_max": f.alpha_x_max, "alpha_x_constrained": f.alpha_x_constrained, "eps_e": a.eps_e, "solid": a.solid, "weights": a.weights,
        "evaluations": f.evaluations, "row_kind": a.rows.kind().name(), "rows": rows,
        "warnings": conditioning_warnings(obs, f),
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

fn table_report(a: &FitCompactionArgs, obs: &[Observation], f: &Fit) -> String {
    let pm = |s: Option<f64>| s.map_or("n/a".to_string(), |s| format!("{s:.2e}"));
    let mut out = format!(
        "# ε–α fit of the homogenised mixture: solid {}, ε_e = {:e}, symmetric impact (u_p = v_i/2), strength neglected\n\
         # residuals: r_P = (P − P_sh)/P_sh, r_T = (T − T_bp)/T_bp, r_φ = (φ − φ_bf)/φ_bi, weights {:?}\n\
         kappa   = {:.5} ± {}   (bounds (0, {KAPPA_MAX}])\n\
         alpha_x = {:.5} ± {}   (bounds [1, {:.5}])\n\
         cost Σr² = {:.3e} over {} {} rows ({} model evaluations)\n",
        a.solid,
        a.eps_e,
        a.weights,
        f.kappa,
        pm(f.sigma_kappa),
        f.alpha_x,
        pm(f.sigma_alpha_x),
        f.alpha_x_max,
        f.cost,
        obs.len(),
        a.rows.kind().name(),
        f.evaluations
    );
    if !f.alpha_x_constrained {
        out += "# warning: no shocked state reaches α < α_x, so the data do not constrain α_x (only α_x ≤ the smallest shocked distension); add faster runs\n";
    }
    for w in conditioning_warnings(obs, f) {
        out += &format!("# warning: {w}\n");
    }
    out += &format!(
        "{:>8} {:>7} {:>10} {:>10} {:>8} {:>8} {:>7} {:>7} {:>8} {:>8} {:>8}\n",
        "v_i m/s", "phi_bi", "P_sh GPa", "P GPa", "T_bp K", "T K", "phi_bf", "phi", "r_P", "r_T", "r_phi"
    );
    for (o, (p, r)) in obs.iter().zip(&f.rows) {
        out += &format!(
            "{:>8.1} {:>7.4} {:>10.4} {:>10.4} {:>8.1} {:>8.1} {:>7.4} {:>7.4} {:>8.4} {:>8.4} {:>8.4}\n",
            o.v_i,
            o.phi_bi,
            o.p_sh * 1e-9,
            p.pressure * 1e-9,
            o.t_bp,
            p.temperature,
            o.phi_bf,
            p.porosity,
            r[0],
            r[1],
            r[2]
        );
    }
    out
}
