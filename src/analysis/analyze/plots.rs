//! Plots of one analysed run (docs/method.md §5.5), written by `mesoshock analyze --plots DIR`:
//!
//! * `histograms.png`: peak pressure (GPa), peak temperature (K) and final porosity
//!   (%) of the shocked sample tracers, matrix and chondrules, as shares of each
//!   component's final volume per bin: 30 bins over the 0.5–99.5 percentiles of
//!   the shocked tracers' values (both components), so that a few outliers do not
//!   set the range; how many tracers fall outside is stated on the chart.
//! * `pressure_profiles.png`: pressure against x at four times (a quarter, half,
//!   three quarters and all of the time to the shock time t_sh, then the end),
//!   from the tracer histories: in each column of cells, the mean over the tracers
//!   in it weighted by their initial volumes, with its 1σ band (population).
//! * `pressure_rows.png`: the paper's bulk-pressure figure, from the cell field:
//!   in up to three of the snapshots that count for `P_sh_rows` (the front inside
//!   the sample, before the flyer's release), the mean cell pressure of each column
//!   of cells with the 1σ band of its cells.
//! * `porosity_strips.png`: final matrix porosity in strips 5 cells wide by the
//!   tracers' starting x, through cover and sample, mean ± 1σ weighted by final volume.
//! * `final_<field>.png`, `final_materials.png`: the last snapshot's fields, with
//!   axes in mm and a colour bar in the field's display unit (or a legend of the
//!   material colours).
//!
//! A run that has not ended has no final tracer table: only `pressure_rows.png` and
//! its last snapshot's fields are drawn.
//!
//! Lengths are drawn in mm, pressures in GPa, times in µs (or the unit
//! [`crate::plot::units::pick`] chooses for the range).

use super::{FinalSelection, Options, final_selection};
use crate::output::png::{MapGeometry, field_image, field_title, field_unit};
use crate::output::read::{RunFile, TracerTable};
use crate::plot::units::{self, Quantity};
use crate::plot::{Chart, PALETTE, Series, save_tiled_png};
use std::path::{Path, PathBuf};

/// Fields drawn from the last snapshot, when the run file holds them.
const FINAL_FIELDS: [&str; 4] = ["pressure", "density", "porosity", "temperature_matrix"];
const BINS: usize = 30;
const STRIP_CELLS: f64 = 5.0;
/// Percentiles that bound a histogram's range.
pub const HISTOGRAM_PERCENTILES: (f64, f64) = (0.5, 99.5);

/// Whether `dir` can take the figures before any work is done: not a file, and
/// holding no figure of an earlier analysis unless `force` (the names this writes:
/// the fixed ones and `final_*.png`).
pub fn check_dir(dir: &Path, force: bool) -> Result<(), String> {
    if dir.exists() && !dir.is_dir() {
        return Err("exists and is not a directory".into());
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return Ok(()) };
    let fixed = ["histograms.png", "pressure_profiles.png", "pressure_rows.png", "porosity_strips.png"];
    let mut earlier: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| fixed.contains(&n.as_str()) || (n.starts_with("final_") && n.ends_with(".png")))
        .collect();
    earlier.sort();
    if earlier.is_empty() || force {
        return Ok(());
    }
    Err(format!("holds the figures of an earlier analysis ({}); use --force to overwrite them, or another directory", earlier.join(", ")))
}

/// Writes every plot of the run at `path` into `dir` (created if missing); returns the files.
pub fn write_all(path: &Path, o: &Options, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let f = RunFile::open(path)?;
    if !f.complete() && !f.has_final_tracers() {
        let mut written: Vec<PathBuf> = pressure_rows(&f, &dir.join("pressure_rows.png"))?.into_iter().collect();
        written.extend(final_fields(&f, dir)?);
        return Ok(written);
    }
    let t = f.tracers()?;
    let h = f.history(t.len())?;
    let sel = final_selection(&f, &t, &h, o)?;
    let last = h.len() - 1;
    let porosity = h.sample("porosity", last)?;
    let mut written = vec![histograms(&t, &sel, &porosity, &dir.join("histograms.png"))?];
    let t_sh = super::analyze_file(path, o)?.get("shock_time").unwrap_or(f64::NAN);
    let (xn, _) = f.grid_nodes()?;
    let times: Vec<f64> = [0.25, 0.5, 0.75, 1.0].iter().map(|q| q * t_sh).chain([h.time[last]]).collect();
    let p = dir.join("pressure_profiles.png");
    let mut profiles = Vec::new();
    for &time in &times {
        let k = (0..h.len()).min_by(|&a, &b| (h.time[a] - time).abs().total_cmp(&(h.time[b] - time).abs())).unwrap_or(last);
        let (x, pr) = (h.sample("x", k)?, h.sample("pressure", k)?);
        profiles.push((h.time[k], binned(&x, &pr, &t.volume0, &(0..t.len()).collect::<Vec<_>>(), &xn)));
    }
    let lines: Vec<_> = profiles.iter().map(|(time, (xs, mean, sd))| (*time, &xs[..], &mean[..], &sd[..])).collect();
    profile_chart("Pressure along the shock direction", &xn, h.time[last], &lines).save_png(&p)?;
    written.push(p);
    written.extend(pressure_rows(&f, &dir.join("pressure_rows.png"))?);
    written.push(strips(&t, &sel, &porosity, &xn, &dir.join("porosity_strips.png"))?);
    written.extend(final_fields(&f, dir)?);
    Ok(written)
}

/// How many counted snapshots `pressure_rows.png` shows at most (the paper: three).
const ROW_PROFILES: usize = 3;

/// Column means of the cell pressure with their 1σ bands in up to [`ROW_PROFILES`]
/// snapshots spread over those that count for `P_sh_rows`: (time, column means,
/// column 1σ), in Pa. Empty without such snapshots.
pub fn row_profiles(f: &RunFile) -> Result<Vec<(f64, Vec<f64>, Vec<f64>)>, String> {
    let Some(scene) = super::row_scene_of(f)? else { return Ok(Vec::new()) };
    let counted = super::rows::counted(f, &scene)?;
    let (x, y) = f.grid()?;
    // The first, the last and evenly between.
    let (n, m) = (counted.len(), ROW_PROFILES.min(counted.len()));
    Ok((0..m)
        .map(|k| if m == 1 { 0 } else { k * (n - 1) / (m - 1) })
        .map(|k| {
            let (_, time, p, _) = &counted[k];
            let (m, s) = super::rows::column_means(p, x.len(), y.len());
            (*time, m, s)
        })
        .collect())
}

/// `pressure_rows.png` (module docs); None when no snapshot counts.
fn pressure_rows(f: &RunFile, path: &Path) -> Result<Option<PathBuf>, String> {
    let profiles = row_profiles(f)?;
    let Some(last) = profiles.last() else { return Ok(None) };
    let (xn, _) = f.grid_nodes()?;
    let (xc, _) = f.grid()?;
    let lines: Vec<_> = profiles.iter().map(|(time, mean, sd)| (*time, &xc[..], &mean[..], &sd[..])).collect();
    profile_chart("Column-mean cell pressure while the front crosses the sample", &xn, last.0, &lines).save_png(path)?;
    Ok(Some(path.to_path_buf()))
}

/// Pressure against x, one line with its ±1σ band per profile (time, x, mean, 1σ;
/// SI), in the length unit of the grid nodes `xn` and the time unit of `t_ref`.
fn profile_chart(title: &str, xn: &[f64], t_ref: f64, profiles: &[(f64, &[f64], &[f64], &[f64])]) -> Chart {
    let lu = units::pick_for(Quantity::Length, xn);
    let pu = units::pick(Quantity::Pressure, profiles.iter().map(|(_, _, m, s)| units::magnitude(m).max(units::magnitude(s))).fold(0.0, f64::max));
    let tu = units::pick(Quantity::Time, t_ref);
    let mut chart = Chart::new(900, 520).title(title).x_label(&lu.label("x")).y_label(&pu.label("pressure")).legend(true);
    for (i, (time, xs, mean, sd)) in profiles.iter().enumerate() {
        let lo: Vec<f64> = mean.iter().zip(*sd).map(|(m, s)| pu.apply(m - s)).collect();
        let hi: Vec<f64> = mean.iter().zip(*sd).map(|(m, s)| pu.apply(m + s)).collect();
        let xs = lu.apply_all(xs);
        let c = PALETTE[i % PALETTE.len()];
        chart.push(Series::band(&xs, &lo, &hi).colour(c));
        chart.push(Series::line(&xs, &pu.apply_all(mean)).colour(c).label(&format!("t = {:.3} {}", tu.apply(*time), tu.symbol)));
    }
    chart
}

/// Volume-weighted mean and population σ of `q` over the tracers `idx`, binned by
/// `x` into the intervals of `edges`; bins without tracers are left out.
fn binned(x: &[f64], q: &[f64], w: &[f64], idx: &[usize], edges: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let nb = edges.len() - 1;
    let (x0, width) = (edges[0], (edges[nb] - edges[0]) / nb as f64);
    let mut members: Vec<Vec<(f64, f64)>> = vec![Vec::new(); nb];
    for &n in idx {
        let b = ((x[n] - x0) / width).floor();
        if b >= 0.0 && (b as usize) < nb && q[n].is_finite() {
            members[b as usize].push((q[n], w[n]));
        }
    }
    let (mut xs, mut means, mut sds) = (Vec::new(), Vec::new(), Vec::new());
    for (b, m) in members.iter().enumerate() {
        let (mean, sd, _) = super::weighted_mean_sd(m.iter().copied());
        if mean.is_finite() {
            xs.push(0.5 * (edges[b] + edges[b + 1]));
            means.push(mean);
            sds.push(sd);
        }
    }
    (xs, means, sds)
}

/// The `p`-th percentile (0–100) of sorted values, linearly interpolated.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let r = (p / 100.0).clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (k, w) = (r.floor() as usize, r - r.floor());
    if k + 1 < sorted.len() { sorted[k] + w * (sorted[k + 1] - sorted[k]) } else { sorted[k] }
}

/// The histogram range of `values`: their [`HISTOGRAM_PERCENTILES`], widened when
/// equal; and how many finite values lie outside it.
pub fn robust_range(values: &[f64]) -> ((f64, f64), usize) {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return ((0.0, 1.0), 0);
    }
    let (mut lo, mut hi) = (percentile(&v, HISTOGRAM_PERCENTILES.0), percentile(&v, HISTOGRAM_PERCENTILES.1));
    if hi <= lo {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo, hi) = (lo - d, hi + d);
    }
    let outside = v.iter().filter(|&&x| x < lo || x > hi).count();
    ((lo, hi), outside)
}

/// Shares of final volume per bin for each component, for one quantity given in
/// SI (`q`) and drawn in `unit`; the bins span the [`robust_range`] of the shocked
/// tracers' values and the chart says how many lie outside. Shares are of each
/// component's whole shocked volume, so the bars of a component sum to less than 1
/// when some of its tracers are left out.
fn component_histogram(title: &str, name: &str, unit: units::Unit, q: &[f64], t: &TracerTable, sel: &FinalSelection) -> Chart {
    let shown: Vec<f64> = sel.shocked.iter().map(|&n| unit.apply(q[n])).filter(|v| v.is_finite()).collect();
    let ((lo, hi), outside) = robust_range(&shown);
    let edges: Vec<f64> = (0..=BINS).map(|k| lo + (hi - lo) * k as f64 / BINS as f64).collect();
    let note = format!("{outside} of {} tracers outside the {}–{} percentiles left out", shown.len(), HISTOGRAM_PERCENTILES.0, HISTOGRAM_PERCENTILES.1);
    let mut chart = Chart::new(520, 400).title(title).note(&note).x_label(&unit.label(name)).y_label("share of component volume").legend(true);
    for (i, (label, m)) in [("matrix", sel.s.matrix), ("chondrules", sel.s.chondrule)].into_iter().enumerate() {
        let mut heights = vec![0.0; BINS];
        let mut total = 0.0;
        for &n in sel.shocked.iter().filter(|&&n| t.material[n] == m && q[n].is_finite()) {
            total += t.volume[n];
            let v = unit.apply(q[n]);
            if v < lo || v > hi {
                continue;
            }
            let b = (((v - lo) / (hi - lo)) * BINS as f64).floor().clamp(0.0, (BINS - 1) as f64) as usize;
            heights[b] += t.volume[n];
        }
        if total > 0.0 {
            heights.iter_mut().for_each(|h| *h /= total);
            chart.push(Series::histogram(&edges, &heights).colour(PALETTE[i]).alpha(0.5).label(label));
        }
    }
    chart
}

fn histograms(t: &TracerTable, sel: &FinalSelection, porosity: &[f64], path: &Path) -> Result<PathBuf, String> {
    let shocked = |q: &[f64]| sel.shocked.iter().map(|&n| q[n]).collect::<Vec<_>>();
    let percent = units::Unit { factor: 100.0, symbol: "%" };
    let charts = [
        component_histogram("Peak pressure", "peak pressure", units::pick_for(Quantity::Pressure, &shocked(&t.peak_pressure)), &t.peak_pressure, t, sel),
        component_histogram("Peak temperature", "peak temperature", units::pick(Quantity::Temperature, 1.0), &t.peak_temperature, t, sel),
        component_histogram("Final porosity", "final porosity", percent, porosity, t, sel),
    ];
    save_tiled_png(path, &charts, 3)?;
    Ok(path.to_path_buf())
}

/// Least top of the porosity axis of the strips (%).
const MIN_STRIP_TOP: f64 = 10.0;

/// Final matrix porosity in strips of [`STRIP_CELLS`] cells by starting x, cover and sample.
fn strips(t: &TracerTable, sel: &FinalSelection, porosity: &[f64], xn: &[f64], path: &Path) -> Result<PathBuf, String> {
    let plates: Vec<usize> = ["cover", "sample"].iter().filter_map(|p| t.plate_index(p)).collect();
    let idx: Vec<usize> = (0..t.len()).filter(|&n| t.material[n] == sel.s.matrix && plates.contains(&t.plate[n])).collect();
    let lo = idx.iter().map(|&n| t.x0[n]).fold(f64::INFINITY, f64::min);
    let hi = idx.iter().map(|&n| t.x0[n]).fold(f64::NEG_INFINITY, f64::max);
    let width = STRIP_CELLS * (xn[1] - xn[0]);
    let nb = (((hi - lo) / width).ceil() as usize).max(1);
    let edges: Vec<f64> = (0..=nb).map(|k| lo + k as f64 * width).collect();
    let (xs, mean, sd) = binned(&t.x0, porosity, &t.volume, &idx, &edges);
    let lu = units::pick_for(Quantity::Length, xn);
    let (xs, mean, sd) = (lu.apply_all(&xs), mean.iter().map(|m| 100.0 * m).collect::<Vec<_>>(), sd.iter().map(|s| 100.0 * s).collect::<Vec<_>>());
    // At least 0-10 %: a fully compacted matrix (round-off porosity) reads as zero
    // instead of being magnified into noise, and a few percent read as they are.
    let top = mean.iter().zip(&sd).map(|(m, s)| m + s).filter(|v| v.is_finite()).fold(MIN_STRIP_TOP, f64::max);
    let mut chart = Chart::new(900, 480)
        .title("Final matrix porosity, 5-cell strips")
        .x_label(&lu.label("starting x"))
        .y_label("final matrix porosity (%)")
        .y_range(0.0, 1.05 * top)
        .legend(true);
    if let Some(p) = t.plate_index("sample") {
        let x_s = idx.iter().filter(|&&n| t.plate[n] == p).map(|&n| t.x0[n]).fold(f64::INFINITY, f64::min);
        chart.push(Series::rect(lu.apply(x_s), f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY).label("sample").alpha(0.1));
    }
    chart.push(Series::error_bars(&xs, &mean, &sd).colour(PALETTE[0]));
    chart.push(Series::line(&xs, &mean).colour(PALETTE[0]).label("mean ± 1σ"));
    chart.save_png(path)?;
    Ok(path.to_path_buf())
}

/// The last snapshot's fields and materials as pictures.
fn final_fields(f: &RunFile, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let snaps = f.snapshots()?;
    let Some((snap, time)) = snaps.last() else { return Ok(Vec::new()) };
    let (xn, yn) = f.grid_nodes()?;
    let g = MapGeometry::from_nodes(&xn, &yn);
    let (xc, yc) = f.grid()?;
    if (g.nx, g.ny) != (xc.len(), yc.len()) {
        return Err(format!("the run file's grid has {} × {} cells but {} × {} cell centres", g.nx, g.ny, xc.len(), yc.len()));
    }
    let tu = units::pick(Quantity::Time, *time);
    let when = format!("t = {:.3} {} (last snapshot)", tu.apply(*time), tu.symbol);
    let mut out = Vec::new();
    for name in FINAL_FIELDS.iter().filter(|n| f.has_field(snap, n)) {
        let values = f.field(snap, name)?;
        let p = dir.join(format!("final_{name}.png"));
        let title = format!("{}, {when}", field_title(name));
        field_image(&values, &g, &title, &field_title(name), field_unit(name))?.save(&p)?;
        out.push(p);
    }
    let names: Vec<String> = ["matrix", "chondrule"].iter().filter(|m| f.has_field(snap, &format!("vfrac_{m}"))).map(|m| m.to_string()).collect();
    if !names.is_empty() {
        let vfrac = names.iter().map(|m| f.field(snap, &format!("vfrac_{m}"))).collect::<Result<Vec<_>, _>>()?;
        let p = dir.join("final_materials.png");
        crate::plot::map::materials_picture(&names, &vfrac, &g, &format!("materials, {when}"))?.save(&p)?;
        out.push(p);
    }
    Ok(out)
}
