//! `mesoshock analyze`: a run file reduced to the paper's numbers (docs/method.md §5).
//!
//! # Rules (all SI: Pa, K, m, s; abundances and porosities as fractions 0–1)
//! * **Sample tracers**: tracers whose starting point lies in the sample plate.
//! * **Shocked** at a history sample: the tracer's displacement from its start,
//!   √(Δx² + Δy²) with Δy taken as the nearest periodic image (the sides are
//!   periodic with the grid's y extent), exceeds `--min-displacement` (default: one
//!   cell width Δx). The final values use the shocked sample tracers at the last
//!   history sample, which the automatic end time puts after the flyer's release
//!   has crossed the sample (`scenes/planar_impact.rs`).
//! * **Means**: volume-weighted over the selected tracers with each tracer's final
//!   volume V_f (`/tracers/volume`): m = Σ V_f x / Σ V_f. **1σ** is the weighted
//!   population standard deviation σ = √(Σ V_f (x − m)² / Σ V_f), no Bessel
//!   correction. A value that is NaN (the tracer's cell held none of its material)
//!   is left out of that mean with its weight, and counted (`nan_values`).
//! * **Initial values** use the initial volumes V_0 over all sample tracers:
//!   A_mi = Σ_matrix V_0 / Σ V_0, φ_mi and φ_bi the V_0-weighted porosities of the
//!   matrix and of all sample tracers at the first history sample (chondrules carry
//!   porosity 0, so φ_bi = A_mi φ_mi).
//! * **Final values**: A_mf = Σ_matrix V_f / Σ V_f over the shocked sample tracers;
//!   φ_mf ± σ, φ_bf, T_bf, T_mf ± σ, T_cf ± σ from the last history sample; peak
//!   values P_mp, P_cp, T_bp, T_mp, T_cp from `/tracers/peak/*`.
//! * **Bulk shock pressure P_sh**: the V_f-weighted mean pressure at the shock time
//!   t_sh over the sample tracers shocked at t_sh and not yet released. t_sh is the
//!   first history sample at which the shocked share of the sample's initial volume
//!   reaches `--shock-fraction` (default 0.5: the front is mid-sample), or the
//!   sample nearest `--shock-time`. A tracer counts as released at t_sh when its
//!   peak came earlier and its pressure has fallen below `--release-fraction`
//!   (default 0.1) of that peak.
//! * **A run that has not ended** (no final tracer table yet): the field figures
//!   (`P_sh_rows` and the front) from the snapshots written so far, the tracer
//!   figures NaN.

pub mod plots;
pub mod rows;

use crate::error::{EXIT_INPUT, EXIT_OK, EXIT_RUN_FAILED};
use crate::output::read::{History, RunFile, TracerTable};
use clap::Args;
use std::path::{Path, PathBuf};

/// Arguments of `mesoshock analyze`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// Run files (HDF5) of planar-impact mesoscale runs.
    #[arg(required = true, value_name = "OUT.h5")]
    pub files: Vec<PathBuf>,
    /// Print JSON (one object per file; a list for several files).
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV: a header and one row per file.
    #[arg(long)]
    pub csv: bool,
    /// Displacement (m) above which a tracer counts as shocked [default: one cell width].
    #[arg(long, value_name = "M")]
    pub min_displacement: Option<f64>,
    /// Time (s) of the bulk shock pressure [default: when --shock-fraction of the sample is shocked].
    #[arg(long, value_name = "S")]
    pub shock_time: Option<f64>,
    /// Shocked share of the sample's volume that sets the shock time.
    #[arg(long, value_name = "F", default_value_t = 0.5)]
    pub shock_fraction: f64,
    /// A tracer past its peak is released once its pressure falls below this share of the peak.
    #[arg(long, value_name = "F", default_value_t = 0.1)]
    pub release_fraction: f64,
    /// Write PNG plots (histograms, profiles, final fields) into this directory (one file only).
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// With --plots: overwrite the figures an earlier analysis left in DIR.
    #[arg(long)]
    pub force: bool,
}

/// The selection and timing rules of a reduction (see the module docs).
#[derive(Clone, Debug)]
pub struct Options {
    pub min_displacement: Option<f64>,
    pub shock_time: Option<f64>,
    pub shock_fraction: f64,
    pub release_fraction: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { min_displacement: None, shock_time: None, shock_fraction: 0.5, release_fraction: 0.1 }
    }
}

impl Options {
    fn validate(&self) -> Result<(), String> {
        if let Some(d) = self.min_displacement
            && !(d.is_finite() && d >= 0.0)
        {
            return Err(format!("--min-displacement {d}: must be a finite length ≥ 0 (m)"));
        }
        if let Some(t) = self.shock_time
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(format!("--shock-time {t}: must be a finite time ≥ 0 (s)"));
        }
        for (name, f) in [("--shock-fraction", self.shock_fraction), ("--release-fraction", self.release_fraction)] {
            if !(f > 0.0 && f <= 1.0) {
                return Err(format!("{name} {f}: must be in (0, 1]"));
            }
        }
        Ok(())
    }
}

/// The paper's per-run numbers in table order (docs/method.md §5.3), after `matrix_material`.
pub const RESULT_KEYS: [&str; 23] = [
    "v_i",
    "A_mi",
    "phi_mi",
    "phi_bi",
    "A_mf",
    "phi_mf",
    "phi_mf_sd",
    "phi_bf",
    "P_sh",
    "T_bf",
    "T_bp",
    "P_mp",
    "P_mp_sd",
    "T_mf",
    "T_mf_sd",
    "T_mp",
    "T_mp_sd",
    "P_cp",
    "P_cp_sd",
    "T_cf",
    "T_cf_sd",
    "T_cp",
    "T_cp_sd",
];

/// Run metadata and selection figures reported beside the results.
pub const META_KEYS: [&str; 20] = [
    "P_sh_sd",
    "P_sh_rows",
    "P_sh_rows_band",
    "P_sh_rows_spread",
    "front_thickness",
    "row_snapshots",
    "shock_time",
    "cppr",
    "cells",
    "cycles",
    "wall_seconds",
    "seed",
    "model_time",
    "complete",
    "sample_tracers",
    "shocked_tracers",
    "shock_tracers",
    "min_displacement",
    "nan_values",
    "shocked_share",
];

/// Units and meaning of each column, for the human table.
fn describe(key: &str) -> (&'static str, &'static str) {
    match key {
        "v_i" => ("m/s", "impact velocity"),
        "A_mi" => ("1", "initial matrix abundance (volume share of the sample)"),
        "phi_mi" => ("1", "initial matrix porosity"),
        "phi_bi" => ("1", "initial bulk porosity"),
        "A_mf" => ("1", "final matrix abundance"),
        "phi_mf" => ("1", "final matrix porosity"),
        "phi_bf" => ("1", "final bulk porosity"),
        "P_sh" => ("Pa", "bulk shock pressure"),
        "T_bf" => ("K", "final bulk temperature"),
        "T_bp" => ("K", "peak bulk temperature"),
        "P_mp" => ("Pa", "matrix peak pressure"),
        "T_mf" => ("K", "matrix final temperature"),
        "T_mp" => ("K", "matrix peak temperature"),
        "P_cp" => ("Pa", "chondrule peak pressure"),
        "T_cf" => ("K", "chondrule final temperature"),
        "T_cp" => ("K", "chondrule peak temperature"),
        "shock_time" => ("s", "time of P_sh"),
        "P_sh_rows" => ("Pa", "bulk shock pressure from the cell field: mean over the shocked columns while the front crosses the sample (the paper's)"),
        "P_sh_rows_band" => ("Pa", "1σ of the cell pressures in those columns"),
        "P_sh_rows_spread" => ("Pa", "1σ of P_sh_rows over the snapshots"),
        "front_thickness" => ("m", "shock front thickness, 10 % to 90 % of P_sh_rows"),
        "row_snapshots" => ("1", "field snapshots that counted for P_sh_rows"),
        "cppr" => ("1", "cells per mean chondrule radius"),
        "cells" => ("1", "grid cells"),
        "cycles" => ("1", "cycles run"),
        "wall_seconds" => ("s", "wall time of the run"),
        "seed" => ("1", "layout seed"),
        "model_time" => ("s", "model time reached"),
        "complete" => ("1", "1 if the run finished"),
        "sample_tracers" => ("1", "tracers starting in the sample"),
        "shocked_tracers" => ("1", "of those shocked at the end"),
        "shock_tracers" => ("1", "tracers averaged for P_sh"),
        "min_displacement" => ("m", "displacement threshold for 'shocked'"),
        "nan_values" => ("1", "values left out as NaN (tracer outside its material)"),
        "shocked_share" => ("1", "shocked share of the sample volume at the end"),
        _ => ("", ""),
    }
}

/// One run reduced: the matrix material name, then [`RESULT_KEYS`] and
/// [`META_KEYS`] values in that order (NaN where there was nothing to average).
#[derive(Clone, Debug)]
pub struct Reduction {
    pub file: String,
    pub matrix_material: String,
    pub values: Vec<(&'static str, f64)>,
}

impl Reduction {
    /// The value of column `key`.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.values.iter().find(|(k, _)| *k == key).map(|&(_, v)| v)
    }

    /// As a JSON object (NaN as null).
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        m.insert("file".into(), self.file.clone().into());
        m.insert("matrix_material".into(), self.matrix_material.clone().into());
        for &(k, v) in &self.values {
            m.insert(k.into(), serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number));
        }
        serde_json::Value::Object(m)
    }

    /// Reads an object written by [`to_json`](Self::to_json); missing or null values become NaN.
    pub fn from_json(v: &serde_json::Value) -> Result<Self, String> {
        let o = v.as_object().ok_or("not a JSON object")?;
        let text = |k: &str| o.get(k).and_then(|v| v.as_str()).map(str::to_string).ok_or_else(|| format!("no text `{k}`"));
        let values = RESULT_KEYS.iter().chain(META_KEYS.iter()).map(|&k| (k, o.get(k).and_then(serde_json::Value::as_f64).unwrap_or(f64::NAN))).collect();
        Ok(Reduction { file: text("file")?, matrix_material: text("matrix_material")?, values })
    }

    /// The CSV header: `file,matrix_material,` then every value column.
    pub fn csv_header() -> String {
        let mut h = vec!["file", "matrix_material"];
        h.extend(RESULT_KEYS.iter().chain(META_KEYS.iter()));
        h.join(",")
    }

    /// The CSV row matching [`csv_header`](Self::csv_header) (NaN as an empty field).
    pub fn csv_row(&self) -> String {
        let mut r = vec![csv_field(&self.file), csv_field(&self.matrix_material)];
        r.extend(self.values.iter().map(|&(_, v)| number(v)));
        r.join(",")
    }

    /// The human table: key, value, unit, meaning.
    pub fn table(&self) -> String {
        let mut s = format!("{}\n  {:<17} {:>14}       {}\n", self.file, "matrix_material", self.matrix_material, "matrix solid");
        for &(k, v) in &self.values {
            let (base, sd) = match k.strip_suffix("_sd") {
                Some(b) => (b, true),
                None => (k, false),
            };
            let (unit, meaning) = describe(base);
            let meaning = if sd { format!("1σ of {base}") } else { meaning.to_string() };
            let shown = if v.is_nan() {
                "n/a".to_string()
            } else if v.fract() == 0.0 && v.abs() < 1e15 {
                format!("{v}")
            } else {
                format!("{v:.5e}")
            };
            s.push_str(&format!("  {k:<17} {shown:>14} {unit:<5} {meaning}\n"));
        }
        s
    }
}

/// A number for CSV and tables: the shortest text that reads back to the same f64,
/// in exponent form below 1e-4 and from 1e15; NaN empty.
pub fn number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// Weighted mean and population σ, √(Σw(x−m)²/Σw), of the pairs (x, w) with finite
/// x; returns (mean, σ, count of non-finite x left out). NaN when no weight remains.
pub fn weighted_mean_sd(pairs: impl Iterator<Item = (f64, f64)> + Clone) -> (f64, f64, usize) {
    let (mut sw, mut swx, mut dropped) = (0.0, 0.0, 0);
    for (x, w) in pairs.clone() {
        if x.is_finite() {
            sw += w;
            swx += w * x;
        } else {
            dropped += 1;
        }
    }
    if sw <= 0.0 {
        return (f64::NAN, f64::NAN, dropped);
    }
    let mean = swx / sw;
    let var = pairs.filter(|(x, _)| x.is_finite()).map(|(x, w)| w * (x - mean).powi(2)).sum::<f64>() / sw;
    (mean, var.sqrt(), dropped)
}

/// What a run file says about its scene: impact velocity (m/s), matrix material,
/// cppr, the sample's extent and the flyer's thickness along x (m), and the
/// estimated shock and release speeds (m/s).
struct SceneFacts {
    velocity: f64,
    matrix_material: String,
    cppr: f64,
    sample_x: [f64; 2],
    flyer_thickness: f64,
    shock_speed: f64,
    release_speed: f64,
}

/// The scene facts `run` wrote at the root of a planar-impact run file. They are
/// read, not re-derived from the file's scene text, so the reduction uses what the
/// run used, whatever this build would make of the scene.
fn scene_facts(f: &RunFile) -> Result<SceneFacts, String> {
    let file = f.path.display();
    let missing = |name: &str| {
        format!(
            "{file}: no root attribute `{name}`: not a planar-impact run file, or one that predates the scene facts written at the root of run files \
             (run its scene again to analyse it)"
        )
    };
    let number = |name: &str| f.attr_f64(name).ok_or_else(|| missing(name));
    let plate = |name: &str| {
        let key = format!("plate_x_{name}");
        match f.attr_f64s(&key).as_deref() {
            Some(&[lo, hi]) => Ok([lo, hi]),
            _ => Err(missing(&key)),
        }
    };
    let flyer = plate("flyer")?;
    Ok(SceneFacts {
        velocity: number("impact_velocity")?,
        matrix_material: f.attr_str("matrix_material").ok_or_else(|| missing("matrix_material"))?,
        cppr: number("cppr")?,
        sample_x: plate("sample")?,
        flyer_thickness: flyer[1] - flyer[0],
        shock_speed: number("shock_speed")?,
        release_speed: number("release_speed")?,
    })
}

/// Tracer indices of the sample, split by component.
pub(crate) struct Selection {
    pub sample: Vec<usize>,
    pub matrix: usize,
    pub chondrule: usize,
}

fn select(f: &RunFile, t: &TracerTable) -> Result<Selection, String> {
    let file = f.path.display();
    let plate = t.plate_index("sample").ok_or_else(|| format!("{file}: no `sample` plate among the tracer plates {:?}", t.plate_names))?;
    let matrix = t.material_index("matrix").ok_or_else(|| format!("{file}: no `matrix` material among {:?}", t.material_names))?;
    let chondrule = t.material_index("chondrule").ok_or_else(|| format!("{file}: no `chondrule` material among {:?}", t.material_names))?;
    let sample: Vec<usize> = (0..t.len()).filter(|&n| t.plate[n] == plate).collect();
    if sample.is_empty() {
        return Err(format!("{file}: no tracer starts in the sample plate"));
    }
    Ok(Selection { sample, matrix, chondrule })
}

/// How an unshocked tracer moves: along x at the frame's velocity (m/s, 0 in the
/// target's frame), y periodic with `period` (m).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Drift {
    pub period: f64,
    pub velocity: f64,
}

/// Displacements (m) of the sample tracers at history sample `k` from where they
/// would be unshocked (their start moved with the frame), y by the nearest periodic
/// image.
fn displacements(h: &History, t: &TracerTable, idx: &[usize], k: usize, drift: Drift) -> Result<Vec<f64>, String> {
    let (x, y) = (h.sample("x", k)?, h.sample("y", k)?);
    let (period, shift) = (drift.period, drift.velocity * h.time[k]);
    Ok(idx
        .iter()
        .map(|&n| {
            let dy = y[n] - t.y0[n];
            let dy = dy - period * (dy / period).round();
            (x[n] - t.x0[n] - shift).hypot(dy)
        })
        .collect())
}

/// Shocked share of the sample's initial volume at sample `k`.
fn shocked_share(h: &History, t: &TracerTable, s: &Selection, k: usize, drift: Drift, threshold: f64) -> Result<f64, String> {
    let d = displacements(h, t, &s.sample, k, drift)?;
    let total: f64 = s.sample.iter().map(|&n| t.volume0[n]).sum();
    let shocked: f64 = s.sample.iter().zip(&d).filter(|&(_, &d)| d > threshold).map(|(&n, _)| t.volume0[n]).sum();
    Ok(shocked / total)
}

/// The history sample of the bulk shock pressure: nearest `shock_time`, or the first
/// sample whose shocked share reaches `fraction` (bisection: the share grows as
/// the shock crosses the sample; the last sample if it never does).
fn shock_sample(h: &History, t: &TracerTable, s: &Selection, o: &Options, drift: Drift, threshold: f64) -> Result<usize, String> {
    if let Some(ts) = o.shock_time {
        let last = *h.time.last().unwrap_or(&0.0);
        if ts > last {
            return Err(format!("--shock-time {ts}: after the last tracer sample at {last} s"));
        }
        return Ok((0..h.len()).min_by(|&a, &b| (h.time[a] - ts).abs().total_cmp(&(h.time[b] - ts).abs())).unwrap_or(0));
    }
    let (mut lo, mut hi) = (0, h.len() - 1);
    if shocked_share(h, t, s, hi, drift, threshold)? < o.shock_fraction {
        return Ok(hi);
    }
    while lo < hi {
        let mid = (lo + hi) / 2;
        if shocked_share(h, t, s, mid, drift, threshold)? >= o.shock_fraction {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    Ok(lo)
}

/// The sample tracers, those shocked at the last history sample, the displacement
/// threshold (m) and how unshocked tracers move.
pub(crate) struct FinalSelection {
    pub s: Selection,
    pub shocked: Vec<usize>,
    pub threshold: f64,
    pub drift: Drift,
}

pub(crate) fn final_selection(f: &RunFile, t: &TracerTable, h: &History, o: &Options) -> Result<FinalSelection, String> {
    let s = select(f, t)?;
    let (xn, yn) = f.grid_nodes()?;
    let (dx, period) = (xn[1] - xn[0], yn[yn.len() - 1] - yn[0]);
    // Run files from before `impact.frame` are all in the target's frame.
    let drift = Drift { period, velocity: f.attr_f64("frame_velocity").unwrap_or(0.0) };
    let threshold = o.min_displacement.unwrap_or(dx);
    let d_end = displacements(h, t, &s.sample, h.len() - 1, drift)?;
    let shocked = s.sample.iter().zip(&d_end).filter(|&(_, &d)| d > threshold).map(|(&n, _)| n).collect();
    Ok(FinalSelection { s, shocked, threshold, drift })
}

/// Reduces the run file at `path` (see the module docs for the rules). A run that
/// has not ended yet has no final tracer table: its field figures (P_sh_rows and the
/// front) are reduced, the tracer figures are NaN.
pub fn analyze_file(path: &Path, o: &Options) -> Result<Reduction, String> {
    o.validate()?;
    let f = RunFile::open(path)?;
    let facts = scene_facts(&f)?;
    let traced = if f.complete() || f.has_final_tracers() { tracer_figures(&f, &f.tracers()?, o)? } else { Vec::new() };
    let rows = row_figures(&f, &facts)?;
    let (xc, yc) = f.grid()?;
    let meta = |k: &str| f.attr_f64(k).unwrap_or(f64::NAN);
    let value = |key: &'static str| -> f64 {
        match key {
            "v_i" => facts.velocity,
            "P_sh_rows" => rows.mean,
            "P_sh_rows_band" => rows.band,
            "P_sh_rows_spread" => rows.time_sd,
            "front_thickness" => rows.front_thickness,
            "row_snapshots" => rows.snapshots as f64,
            "cppr" => facts.cppr,
            "cells" => (xc.len() * yc.len()) as f64,
            "cycles" | "wall_seconds" | "seed" | "model_time" => meta(key),
            "complete" => f64::from(u8::from(f.complete())),
            _ => traced.iter().find(|(k, _)| *k == key).map_or(f64::NAN, |(_, v)| *v),
        }
    };
    let values = RESULT_KEYS.iter().chain(META_KEYS.iter()).map(|&k| (k, value(k))).collect();
    Ok(Reduction { file: path.display().to_string(), matrix_material: facts.matrix_material, values })
}

/// The figures of the tracer table: initial, final and peak means of the shocked
/// sample tracers, the bulk shock pressure P_sh and the selection counts.
fn tracer_figures(f: &RunFile, t: &TracerTable, o: &Options) -> Result<Vec<(&'static str, f64)>, String> {
    let h = f.history(t.len())?;
    let FinalSelection { s, shocked, threshold, drift } = final_selection(f, t, &h, o)?;
    let last = h.len() - 1;

    let mut nan_values = 0;
    let mut stat = |pairs: Vec<(f64, f64)>| {
        let (m, sd, dropped) = weighted_mean_sd(pairs.into_iter());
        nan_values += dropped;
        (m, sd)
    };
    let is_matrix = |n: usize| t.material[n] == s.matrix;
    let is_chondrule = |n: usize| t.material[n] == s.chondrule;

    // Initial state over the whole sample, weighted by V_0.
    let phi0 = h.sample("porosity", 0)?;
    let v0_total: f64 = s.sample.iter().map(|&n| t.volume0[n]).sum();
    let a_mi = s.sample.iter().filter(|&&n| is_matrix(n)).map(|&n| t.volume0[n]).sum::<f64>() / v0_total;
    let (phi_mi, _) = stat(s.sample.iter().filter(|&&n| is_matrix(n)).map(|&n| (phi0[n], t.volume0[n])).collect());
    let (phi_bi, _) = stat(s.sample.iter().map(|&n| (phi0[n], t.volume0[n])).collect());

    // Final state over the shocked sample tracers, weighted by V_f.
    let shocked_share_end = shocked.iter().map(|&n| t.volume0[n]).sum::<f64>() / v0_total;
    let (phi_f, temp_f) = (h.sample("porosity", last)?, h.sample("temperature", last)?);
    let vf_total: f64 = shocked.iter().map(|&n| t.volume[n]).sum();
    let a_mf = shocked.iter().filter(|&&n| is_matrix(n)).map(|&n| t.volume[n]).sum::<f64>() / vf_total;
    let over = |keep: &dyn Fn(usize) -> bool, q: &[f64]| -> Vec<(f64, f64)> { shocked.iter().filter(|&&n| keep(n)).map(|&n| (q[n], t.volume[n])).collect() };
    let all = |_: usize| true;
    let (phi_mf, phi_mf_sd) = stat(over(&is_matrix, &phi_f));
    let (phi_bf, _) = stat(over(&all, &phi_f));
    let (t_bf, _) = stat(over(&all, &temp_f));
    let (t_bp, _) = stat(over(&all, &t.peak_temperature));
    let (p_mp, p_mp_sd) = stat(over(&is_matrix, &t.peak_pressure));
    let (t_mf, t_mf_sd) = stat(over(&is_matrix, &temp_f));
    let (t_mp, t_mp_sd) = stat(over(&is_matrix, &t.peak_temperature));
    let (p_cp, p_cp_sd) = stat(over(&is_chondrule, &t.peak_pressure));
    let (t_cf, t_cf_sd) = stat(over(&is_chondrule, &temp_f));
    let (t_cp, t_cp_sd) = stat(over(&is_chondrule, &t.peak_temperature));

    // Bulk shock pressure at the shock time.
    let k_sh = shock_sample(&h, t, &s, o, drift, threshold)?;
    let t_sh = h.time[k_sh];
    let d_sh = displacements(&h, t, &s.sample, k_sh, drift)?;
    let p_now = h.sample("pressure", k_sh)?;
    let peak_time = f.read_f64("tracers/peak/time_of_peak_pressure")?;
    let released = |n: usize| peak_time[n] < t_sh && p_now[n] < o.release_fraction * t.peak_pressure[n];
    let in_shock: Vec<usize> = s.sample.iter().zip(&d_sh).filter(|&(&n, &d)| d > threshold && !released(n)).map(|(&n, _)| n).collect();
    let (p_sh, p_sh_sd) = stat(in_shock.iter().map(|&n| (p_now[n], t.volume[n])).collect());

    Ok(vec![
        ("A_mi", a_mi),
        ("phi_mi", phi_mi),
        ("phi_bi", phi_bi),
        ("A_mf", a_mf),
        ("phi_mf", phi_mf),
        ("phi_mf_sd", phi_mf_sd),
        ("phi_bf", phi_bf),
        ("P_sh", p_sh),
        ("T_bf", t_bf),
        ("T_bp", t_bp),
        ("P_mp", p_mp),
        ("P_mp_sd", p_mp_sd),
        ("T_mf", t_mf),
        ("T_mf_sd", t_mf_sd),
        ("T_mp", t_mp),
        ("T_mp_sd", t_mp_sd),
        ("P_cp", p_cp),
        ("P_cp_sd", p_cp_sd),
        ("T_cf", t_cf),
        ("T_cf_sd", t_cf_sd),
        ("T_cp", t_cp),
        ("T_cp_sd", t_cp_sd),
        ("P_sh_sd", p_sh_sd),
        ("shock_time", t_sh),
        ("sample_tracers", s.sample.len() as f64),
        ("shocked_tracers", shocked.len() as f64),
        ("shock_tracers", in_shock.len() as f64),
        ("min_displacement", threshold),
        ("nan_values", nan_values as f64),
        ("shocked_share", shocked_share_end),
    ])
}

/// The paper's bulk shock pressure from the cell field (`rows`); a file without
/// field snapshots (only tracers) has none: NaN, 0 snapshots.
fn row_figures(f: &RunFile, facts: &SceneFacts) -> Result<rows::RowPressure, String> {
    match row_scene(f, facts)? {
        None => Ok(rows::RowPressure::NONE),
        Some(scene) => rows::bulk_rows(f, &scene),
    }
}

/// What the cell-field reduction needs of the run at `f`; None without snapshots.
fn row_scene(f: &RunFile, facts: &SceneFacts) -> Result<Option<rows::RowScene>, String> {
    let Some(first) = f.snapshots()?.into_iter().next() else { return Ok(None) };
    let rho_00 = rows::mean_over(f, &first.0, "density", facts.sample_x)?;
    let l_f = facts.flyer_thickness;
    Ok(Some(rows::RowScene {
        sample_x: facts.sample_x,
        // Run files from before `impact.frame` are all in the target's frame.
        frame_velocity: f.attr_f64("frame_velocity").unwrap_or(0.0),
        threshold: 0.1 * rho_00 * facts.shock_speed * 0.5 * facts.velocity,
        latest: l_f / facts.shock_speed + l_f / facts.release_speed,
    }))
}

/// The cell-field reduction's scene of the run file at `path` (None without
/// snapshots), for the plots.
pub(crate) fn row_scene_of(f: &RunFile) -> Result<Option<rows::RowScene>, String> {
    row_scene(f, &scene_facts(f)?)
}

/// Runs `mesoshock analyze`; returns the exit code.
pub fn main(a: AnalyzeArgs) -> i32 {
    let o = Options { min_displacement: a.min_displacement, shock_time: a.shock_time, shock_fraction: a.shock_fraction, release_fraction: a.release_fraction };
    if let Err(e) = o.validate() {
        eprintln!("error: {e}");
        return EXIT_INPUT;
    }
    if a.plots.is_some() && a.files.len() != 1 {
        eprintln!("error: --plots takes exactly one run file ({} given)", a.files.len());
        return EXIT_INPUT;
    }
    if let Some(dir) = &a.plots
        && let Err(e) = plots::check_dir(dir, a.force)
    {
        eprintln!("error: --plots {}: {e}", dir.display());
        return EXIT_INPUT;
    }
    let mut results = Vec::new();
    for path in &a.files {
        match analyze_file(path, &o) {
            Ok(r) => {
                if r.get("sample_tracers").is_some_and(f64::is_nan) {
                    eprintln!(
                        "warning: {}: the run has not ended (complete = 0, no final tracer table yet): the tracer figures are NaN; \
                         P_sh_rows and the front are from the snapshots written so far",
                        path.display()
                    );
                } else if r.get("complete") != Some(1.0) {
                    eprintln!("warning: {}: the run did not finish (complete = 0); its last sample is not the final state", path.display());
                }
                results.push(r);
            }
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_INPUT;
            }
        }
    }
    if a.json {
        let v: Vec<_> = results.iter().map(Reduction::to_json).collect();
        let out = if v.len() == 1 { v[0].clone() } else { serde_json::Value::Array(v) };
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    } else if a.csv {
        println!("{}", Reduction::csv_header());
        results.iter().for_each(|r| println!("{}", r.csv_row()));
    } else {
        results.iter().for_each(|r| print!("{}", r.table()));
    }
    if let Some(dir) = &a.plots {
        match plots::write_all(&a.files[0], &o, dir) {
            Ok(files) => files.iter().for_each(|p| eprintln!("mesoshock: wrote {}", p.display())),
            Err(e) => {
                eprintln!("error: plots: {e}");
                return EXIT_RUN_FAILED;
            }
        }
    }
    EXIT_OK
}
