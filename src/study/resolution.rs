//! `mesoshock study resolution`: accuracy against cost (docs/method.md §6.2).
//!
//! The scene is run at each cppr with everything else equal; the chondrule layout
//! is placed in metres from the seed, so it is the same at every resolution (the
//! study checks this on the derived disks before running). Per cppr the study
//! records cells, cycles, the child's wall time and peak resident memory (VmHWM
//! from /proc, Linux), and the `analyze` results with their relative difference
//! from the finest run, (x − x_finest)/|x_finest|. Outputs in DIR: one run file
//! and its reduction per cppr (`cppr_<c>.h5`, `.json`, `.cost.json`; a cppr whose
//! three files exist is not run again), `resolution.csv`, and `resolution_error.png`
//! (|relative difference| against wall time, log–log).

use crate::analysis::analyze::{Options, RESULT_KEYS, Reduction, number};
use crate::error::{EXIT_INPUT, EXIT_OK, EXIT_RUN_FAILED};
use crate::plot::{Chart, PALETTE, Series};
use crate::sweep::{RunCost, analyze_to_json, is_complete, run_args, run_child};
use clap::Args;
use std::path::{Path, PathBuf};

/// Arguments of `mesoshock study resolution`.
#[derive(Args, Debug)]
pub struct ResolutionArgs {
    /// Planar-impact mesoscale scene (TOML).
    pub scene: PathBuf,
    /// Resolutions in cells per mean chondrule radius, comma-separated.
    #[arg(long, value_name = "LIST", default_value = "2.5,5,10,20")]
    pub cppr: String,
    /// Override a scalar of the scene at every resolution (as for `run`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Directory of the runs and results [default: <scene name>_resolution].
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Worker threads per run [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

/// Columns shown in the text table (all of [`RESULT_KEYS`] go to the CSV).
const TABLE_KEYS: [&str; 8] = ["P_sh", "P_mp", "P_cp", "T_mf", "T_cf", "phi_mf", "phi_bf", "A_mf"];
/// Quantities drawn in the error plot.
const PLOT_KEYS: [&str; 6] = ["P_sh", "P_mp", "P_cp", "T_mf", "T_cf", "phi_mf"];

/// Parses `2.5,5,10`: positive finite numbers, no repeats, sorted ascending.
pub fn parse_cppr(list: &str) -> Result<Vec<f64>, String> {
    let mut v = Vec::new();
    for s in list.split(',').map(str::trim) {
        let c: f64 = s.parse().map_err(|_| format!("--cppr {list}: `{s}` is not a number"))?;
        if !(c.is_finite() && c > 0.0) {
            return Err(format!("--cppr {list}: {c} must be a positive number of cells per radius"));
        }
        if v.contains(&c) {
            return Err(format!("--cppr {list}: {c} is listed twice"));
        }
        v.push(c);
    }
    if v.len() < 2 {
        return Err(format!("--cppr {list}: give at least two resolutions"));
    }
    v.sort_by(f64::total_cmp);
    Ok(v)
}

/// One resolution's results.
struct Level {
    cppr: f64,
    reduction: Reduction,
    cost: RunCost,
}

fn sets_for(base: &[String], cppr: f64) -> Vec<String> {
    let mut s = base.to_vec();
    s.push(format!("resolution.cppr={cppr}"));
    s
}

/// Refuses a scene whose chondrule layout would change with the resolution.
fn check_same_layout(scene: &Path, base: &[String], cpprs: &[f64]) -> Result<(), String> {
    let (plain, _) = crate::scenes::load_scene(scene, base).map_err(|e| e.to_string())?;
    if plain.mesoscale.is_none() {
        return Err(format!("{}: not a planar-impact mesoscale scene (no [impact] table)", scene.display()));
    }
    let mut first: Option<Vec<crate::config::Inclusion>> = None;
    for &c in cpprs {
        let (s, _) = crate::scenes::load_scene(scene, &sets_for(base, c)).map_err(|e| e.to_string())?;
        let m = s.mesoscale.ok_or_else(|| format!("{}: not a planar-impact mesoscale scene (no [impact] table)", scene.display()))?;
        match &first {
            None => first = Some(m.disks),
            Some(d) if *d != m.disks => return Err(format!("{}: the chondrule layout at cppr {c} differs from cppr {}", scene.display(), cpprs[0])),
            Some(_) => {}
        }
    }
    Ok(())
}

fn cost_json(c: &RunCost) -> String {
    serde_json::json!({ "wall_seconds": c.wall_seconds, "peak_memory_bytes": c.peak_memory }).to_string()
}

fn read_cost(path: &Path) -> Option<RunCost> {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    Some(RunCost { wall_seconds: v["wall_seconds"].as_f64()?, peak_memory: v["peak_memory_bytes"].as_u64() })
}

/// Runs (or reuses) one resolution.
fn level(scene: &Path, base: &[String], dir: &Path, cppr: f64, threads: usize) -> Result<Level, String> {
    let file = |ext: &str| dir.join(format!("cppr_{cppr}.{ext}"));
    let (h5, json, cost_path) = (file("h5"), file("json"), file("cost.json"));
    if is_complete(&h5)
        && let (Some(cost), Ok(text)) = (read_cost(&cost_path), std::fs::read_to_string(&json))
    {
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", json.display()))?;
        eprintln!("mesoshock: study resolution: reused cppr {cppr} ({})", h5.display());
        return Ok(Level { cppr, reduction: Reduction::from_json(&v)?, cost });
    }
    eprintln!("mesoshock: study resolution: running cppr {cppr} → {}", h5.display());
    let cost = run_child(&run_args(scene, &sets_for(base, cppr), &h5, threads))?;
    std::fs::write(&cost_path, cost_json(&cost)).map_err(|e| format!("cannot write {}: {e}", cost_path.display()))?;
    let reduction = analyze_to_json(&h5, &json, &Options::default())?;
    Ok(Level { cppr, reduction, cost })
}

/// Relative difference from the finest value.
fn rel_diff(x: f64, finest: f64) -> f64 {
    (x - finest) / finest.abs()
}

fn mib(c: &RunCost) -> f64 {
    c.peak_memory.map_or(f64::NAN, |b| b as f64 / (1024.0 * 1024.0))
}

fn text_table(levels: &[Level]) -> String {
    let finest = &levels[levels.len() - 1].reduction;
    let mut s = format!("{:>6} {:>9} {:>7} {:>9} {:>8}", "cppr", "cells", "cycles", "wall_s", "mem_MiB");
    for k in TABLE_KEYS {
        s.push_str(&format!(" {:>19}", format!("{k} (Δ%)")));
    }
    s.push('\n');
    for l in levels {
        let r = &l.reduction;
        let g = |k: &str| r.get(k).unwrap_or(f64::NAN);
        s.push_str(&format!("{:>6} {:>9} {:>7} {:>9.1} {:>8.1}", l.cppr, g("cells"), g("cycles"), l.cost.wall_seconds, mib(&l.cost)));
        for k in TABLE_KEYS {
            let (v, f) = (g(k), finest.get(k).unwrap_or(f64::NAN));
            s.push_str(&format!(" {:>11.4e} ({:>+5.1})", v, 100.0 * rel_diff(v, f)));
        }
        s.push('\n');
    }
    s
}

fn csv_table(levels: &[Level]) -> String {
    let finest = &levels[levels.len() - 1].reduction;
    let mut header = vec!["cppr".to_string(), "cells".into(), "cycles".into(), "wall_seconds".into(), "peak_memory_bytes".into(), "matrix_material".into()];
    for k in RESULT_KEYS {
        header.push(k.into());
        header.push(format!("{k}_rel_diff"));
    }
    let mut lines = vec![header.join(",")];
    for l in levels {
        let r = &l.reduction;
        let g = |k: &str| r.get(k).unwrap_or(f64::NAN);
        let mut row = vec![
            number(l.cppr),
            number(g("cells")),
            number(g("cycles")),
            number(l.cost.wall_seconds),
            l.cost.peak_memory.map_or(String::new(), |m| m.to_string()),
            r.matrix_material.clone(),
        ];
        for k in RESULT_KEYS {
            row.push(number(g(k)));
            row.push(number(rel_diff(g(k), finest.get(k).unwrap_or(f64::NAN))));
        }
        lines.push(row.join(","));
    }
    lines.join("\n") + "\n"
}

/// |relative difference from the finest run| against wall time, one line per quantity,
/// each point labelled with its cppr.
fn error_plot(levels: &[Level], path: &Path) -> Result<(), String> {
    let finest = &levels[levels.len() - 1].reduction;
    let coarse = &levels[..levels.len() - 1];
    let walls: Vec<f64> = coarse.iter().map(|l| l.cost.wall_seconds).collect();
    let mut chart = Chart::new(800, 560)
        .title(&format!("Difference from {} cppr", levels[levels.len() - 1].cppr))
        .x_label("wall time (s)")
        .y_label("|relative difference|")
        .x_log()
        .y_log()
        .legend(true);
    for (i, k) in PLOT_KEYS.iter().enumerate() {
        let f = finest.get(k).unwrap_or(f64::NAN);
        let err: Vec<f64> = coarse.iter().map(|l| rel_diff(l.reduction.get(k).unwrap_or(f64::NAN), f).abs()).collect();
        let colour = PALETTE[i % PALETTE.len()];
        chart.push(Series::line(&walls, &err).label(k).colour(colour));
        chart.push(Series::scatter(&walls, &err).colour(colour));
    }
    let top = coarse
        .iter()
        .map(|l| PLOT_KEYS.iter().map(|k| rel_diff(l.reduction.get(k).unwrap_or(f64::NAN), finest.get(k).unwrap_or(f64::NAN)).abs()).fold(0.0, f64::max));
    for (l, y) in coarse.iter().zip(top) {
        if y > 0.0 {
            chart.push(Series::text(l.cost.wall_seconds, y, &format!("{} cppr", l.cppr)));
        }
    }
    chart.save_png(path)
}

/// Runs `mesoshock study resolution`; returns the exit code.
pub fn main(a: ResolutionArgs) -> i32 {
    let cpprs = match parse_cppr(&a.cppr) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_INPUT;
        }
    };
    if let Err(e) = check_same_layout(&a.scene, &a.set, &cpprs) {
        eprintln!("error: {e}");
        return EXIT_INPUT;
    }
    let stem = a.scene.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into());
    let dir = a.output.clone().unwrap_or_else(|| PathBuf::from(format!("{stem}_resolution")));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        return EXIT_INPUT;
    }
    let threads = a.threads.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), usize::from);
    let mut levels = Vec::new();
    for &c in &cpprs {
        match level(&a.scene, &a.set, &dir, c, threads) {
            Ok(l) => levels.push(l),
            Err(e) => {
                eprintln!("error: cppr {c}: {e}");
                return EXIT_RUN_FAILED;
            }
        }
    }
    print!("{}", text_table(&levels));
    let csv = dir.join("resolution.csv");
    let png = dir.join("resolution_error.png");
    let written = std::fs::write(&csv, csv_table(&levels)).map_err(|e| format!("cannot write {}: {e}", csv.display())).and_then(|()| error_plot(&levels, &png));
    match written {
        Ok(()) => {
            eprintln!("mesoshock: study resolution: wrote {} and {}", csv.display(), png.display());
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_RUN_FAILED
        }
    }
}
