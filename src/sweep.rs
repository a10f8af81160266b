//! `mesoshock sweep`: parameter sweeps and seed ensembles.
//!
//! A sweep file (TOML; paths relative to it):
//!
//! ```toml
//! [base]
//! scene = "tiny_scene.toml"          # the base scene
//! set = ["resolution.cppr=2.5"]      # overrides applied to every point (optional)
//!
//! [sweep]
//! mode = "product"                   # every combination; "zip": the i-th of each list
//! seeds = [1, 2]                     # layouts per point (optional): the ensemble
//!
//! [sweep.vary]                       # override lists, keyed by `--set` paths
//! impact.velocity = [1000.0, 1500.0, 2000.0]
//!
//! [analyze]                          # optional: the rules of `mesoshock analyze`
//! min_displacement = 1e-4            # m; shock_fraction, release_fraction as there
//! ```
//!
//! Each point (and seed) is one run file `DIR/<name>.h5`, named from its overrides,
//! with its reduction `DIR/<name>.json`. A point whose run file is complete and
//! whose JSON exists is skipped, so an interrupted sweep resumes where it stopped
//! (a point left as `.partial` is run again). `DIR/results.csv` collects one row
//! per run (`row = run`) and, per point, the mean and the sample standard
//! deviation (n − 1) over its seeds (`row = seed_mean`, `row = seed_sd`). The σ rows
//! share the columns of the runs (v_i of a σ row is 0), so the tools that read the
//! file (`plot meteorites`, `fit compaction`, `equilibrate --from`) pick rows by the
//! `row` column (`--rows`, [`crate::analysis::results_table`]).

use crate::analysis::analyze::{self, META_KEYS, Options, RESULT_KEYS, Reduction, csv_field, number};
use crate::error::{EXIT_INPUT, EXIT_OK, EXIT_RUN_FAILED};
use crate::output::read::RunFile;
use clap::Args;
use serde::Deserialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Arguments of `mesoshock sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Sweep file (TOML).
    pub sweep: PathBuf,
    /// Directory of the run files and results [default: the sweep file's name, in the current directory].
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Runs at the same time; each gets cores / jobs threads (at least 1).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Print one `mesoshock run` command per unfinished point (for GNU parallel or a
    /// Slurm job array) instead of running; run the sweep again afterwards to collect.
    #[arg(long)]
    pub print_commands: bool,
    /// Start at most N runs in this call (the rest are left for the next call).
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    base: BaseSpec,
    sweep: SweepSpec,
    #[serde(default)]
    analyze: AnalyzeSpec,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct BaseSpec {
    scene: PathBuf,
    #[serde(default)]
    set: Vec<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SweepSpec {
    #[serde(default = "default_mode")]
    mode: String,
    #[serde(default)]
    seeds: Vec<u64>,
    #[serde(default)]
    vary: toml::Table,
}

fn default_mode() -> String {
    "product".into()
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct AnalyzeSpec {
    min_displacement: Option<f64>,
    shock_fraction: Option<f64>,
    release_fraction: Option<f64>,
}

/// One run of the sweep: its overrides (`key`, TOML value text), seed and file name.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Index of the parameter point (the same for every seed of it).
    pub index: usize,
    pub overrides: Vec<(String, String)>,
    pub seed: Option<u64>,
    pub name: String,
}

impl Point {
    /// Every `--set` value of the run (base overrides first).
    fn sets(&self, base: &[String]) -> Vec<String> {
        let mut s = base.to_vec();
        s.extend(self.overrides.iter().map(|(k, v)| format!("{k}={v}")));
        if let Some(seed) = self.seed {
            s.push(format!("seed={seed}"));
        }
        s
    }
}

/// A parsed sweep: the base scene, its fixed overrides, the points, the analysis rules.
pub struct Sweep {
    pub scene: PathBuf,
    pub base_set: Vec<String>,
    pub keys: Vec<String>,
    pub points: Vec<Point>,
    pub options: Options,
}

/// Flattens nested tables into dotted `--set` paths, each with its list of values.
fn flatten(prefix: &str, t: &toml::Table, out: &mut Vec<(String, Vec<toml::Value>)>) -> Result<(), String> {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(sub) => flatten(&key, sub, out)?,
            toml::Value::Array(list) if !list.is_empty() => out.push((key, list.clone())),
            _ => return Err(format!("sweep.vary.{key}: expected a non-empty list of values")),
        }
    }
    Ok(())
}

/// The text of a value as `--set` reads it back (TOML; strings quoted).
fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) if f.fract() == 0.0 && f.abs() < 1e15 => format!("{f:.1}"),
        other => other.to_string(),
    }
}

/// A file-name piece from an override: characters other than letters, digits, `.`,
/// `-`, `+` become `_`.
fn name_piece(s: &str) -> String {
    s.trim_matches('"').chars().map(|c| if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+') { c } else { '_' }).collect()
}

/// Parses sweep text (`file` labels errors; paths resolve against `dir`).
pub fn parse_sweep(text: &str, file: &str, dir: &Path) -> Result<Sweep, String> {
    let spec: SweepFile = toml::from_str(text).map_err(|e: toml::de::Error| {
        // file:line:column: the message, with a did-you-mean for a misspelt key.
        let at = e.span().map(|s| crate::config::line_col(text, s.start)).map_or(String::new(), |(l, c)| format!(":{l}:{c}"));
        format!("{file}{at}: {}", crate::config::with_suggestion(e.message()))
    })?;
    let mut lists = Vec::new();
    flatten("", &spec.sweep.vary, &mut lists).map_err(|e| format!("{file}: {e}"))?;
    let combos: Vec<Vec<usize>> = match spec.sweep.mode.as_str() {
        "product" => lists.iter().fold(vec![vec![]], |acc, (_, l)| acc.iter().flat_map(|c| (0..l.len()).map(move |i| [c.clone(), vec![i]].concat())).collect()),
        "zip" => {
            let n = lists.first().map_or(1, |(_, l)| l.len());
            if let Some((k, l)) = lists.iter().find(|(_, l)| l.len() != n) {
                return Err(format!("{file}: sweep.mode = \"zip\": sweep.vary.{k} has {} values, {} has {n}; zip needs equal lengths", l.len(), lists[0].0));
            }
            (0..n).map(|i| vec![i; lists.len()]).collect()
        }
        other => return Err(format!("{file}: sweep.mode: `{other}`; allowed are \"product\", \"zip\"")),
    };
    let mut seen = std::collections::HashSet::new();
    if let Some(s) = spec.sweep.seeds.iter().find(|s| !seen.insert(**s)) {
        return Err(format!("{file}: sweep.seeds: {s} is listed twice"));
    }
    let seeds: Vec<Option<u64>> = if spec.sweep.seeds.is_empty() { vec![None] } else { spec.sweep.seeds.iter().map(|&s| Some(s)).collect() };
    let mut points = Vec::new();
    for (index, combo) in combos.iter().enumerate() {
        let overrides: Vec<(String, String)> = lists.iter().zip(combo).map(|((k, l), &i)| (k.clone(), value_text(&l[i]))).collect();
        for &seed in &seeds {
            let mut parts: Vec<String> = overrides.iter().map(|(k, v)| format!("{}_{}", name_piece(k), name_piece(v))).collect();
            if let Some(s) = seed {
                parts.push(format!("seed_{s}"));
            }
            let name = if parts.is_empty() { "base".to_string() } else { parts.join("__") };
            points.push(Point { index, overrides: overrides.clone(), seed, name });
        }
    }
    let a = &spec.analyze;
    let d = Options::default();
    let options = Options {
        min_displacement: a.min_displacement,
        shock_time: None,
        shock_fraction: a.shock_fraction.unwrap_or(d.shock_fraction),
        release_fraction: a.release_fraction.unwrap_or(d.release_fraction),
    };
    Ok(Sweep { scene: dir.join(&spec.base.scene), base_set: spec.base.set, keys: lists.into_iter().map(|(k, _)| k).collect(), points, options })
}

/// Cost of one child run: wall time (s) and peak resident memory (bytes, if known).
#[derive(Clone, Copy, Debug)]
pub struct RunCost {
    pub wall_seconds: f64,
    pub peak_memory: Option<u64>,
}

/// The `mesoshock run` arguments of a scene with overrides into `out`.
pub fn run_args(scene: &Path, sets: &[String], out: &Path, threads: usize) -> Vec<String> {
    let mut a = vec!["run".to_string(), scene.display().to_string()];
    for s in sets {
        a.push("--set".into());
        a.push(s.clone());
    }
    a.extend(["-o".into(), out.display().to_string(), "--quiet".into(), "--force".into(), "--threads".into(), threads.to_string()]);
    a
}

/// Peak resident memory (VmHWM, bytes) of a live process, from /proc (Linux only).
fn peak_memory_of(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse::<u64>().ok().map(|kb| kb * 1024)
}

/// Runs this binary as `mesoshock run …` and waits, sampling the child's peak memory
/// every 50 ms (VmHWM only grows, so the last sample before exit is the peak up to
/// that moment); stderr of the child is passed through.
pub fn run_child(args: &[String]) -> Result<RunCost, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the mesoshock binary: {e}"))?;
    let start = Instant::now();
    let mut child = Command::new(&exe).args(args).spawn().map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    let mut peak = None;
    let status = loop {
        if let Some(m) = peak_memory_of(child.id()) {
            peak = Some(m);
        }
        match child.try_wait().map_err(|e| format!("waiting for the run: {e}"))? {
            Some(s) => break s,
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    };
    let wall_seconds = start.elapsed().as_secs_f64();
    if !status.success() {
        return Err(format!("`mesoshock {}` ended with {status}", args.join(" ")));
    }
    Ok(RunCost { wall_seconds, peak_memory: peak })
}

/// Whether the run file at `h5` is complete.
pub fn is_complete(h5: &Path) -> bool {
    h5.exists() && RunFile::open(h5).is_ok_and(|f| f.complete())
}

/// Analyses `h5` and stores the reduction as JSON at `json`.
pub fn analyze_to_json(h5: &Path, json: &Path, o: &Options) -> Result<Reduction, String> {
    let r = analyze::analyze_file(h5, o)?;
    let text = serde_json::to_string_pretty(&r.to_json()).map_err(|e| e.to_string())?;
    std::fs::write(json, text + "\n").map_err(|e| format!("cannot write {}: {e}", json.display()))?;
    Ok(r)
}

/// A shell word: quoted when it holds anything but safe characters.
fn shell_word(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=+:,".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

fn log_line(dir: &Path, line: &str) {
    eprintln!("mesoshock: sweep: {line}");
    if let Ok(mut f) = std::fs::OpenOptions::new().create(true).append(true).open(dir.join("sweep.log")) {
        let _ = writeln!(f, "{line}");
    }
}

/// Runs `mesoshock sweep`; returns the exit code.
pub fn main(a: SweepArgs) -> i32 {
    let file = a.sweep.display().to_string();
    let text = match std::fs::read_to_string(&a.sweep) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {file}: cannot read the sweep file: {e}");
            return EXIT_INPUT;
        }
    };
    let dir_of_file = a.sweep.parent().map(Path::to_path_buf).unwrap_or_default();
    let sweep = match parse_sweep(&text, &file, &dir_of_file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_INPUT;
        }
    };
    // Check every point's scene before running any, so a bad override fails at once.
    for p in &sweep.points {
        if let Err(e) = crate::scenes::load_scene(&sweep.scene, &p.sets(&sweep.base_set)) {
            eprintln!("error: point {}: {e}", p.name);
            return EXIT_INPUT;
        }
    }
    let out = a.output.clone().unwrap_or_else(|| PathBuf::from(a.sweep.file_stem().unwrap_or_default()));
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("error: cannot create {}: {e}", out.display());
        return EXIT_INPUT;
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = usize::from(a.jobs);
    let threads = (cores / jobs).max(1);
    let h5 = |p: &Point| out.join(format!("{}.h5", p.name));
    let json = |p: &Point| out.join(format!("{}.json", p.name));
    let todo: Vec<&Point> = sweep.points.iter().filter(|p| !(is_complete(&h5(p)) && json(p).exists())).collect();
    if a.print_commands {
        let exe = std::env::current_exe().map_or("mesoshock".into(), |p| p.display().to_string());
        for p in &todo {
            let args = run_args(&sweep.scene, &p.sets(&sweep.base_set), &h5(p), threads);
            println!("{} {}", shell_word(&exe), args.iter().map(|s| shell_word(s)).collect::<Vec<_>>().join(" "));
        }
        return EXIT_OK;
    }
    for p in sweep.points.iter().filter(|p| !todo.contains(p)) {
        log_line(&out, &format!("skipped {} (complete, analysed)", p.name));
    }
    let limit = a.limit.unwrap_or(usize::MAX);
    crate::run::install_signal_handlers();
    let next = AtomicUsize::new(0);
    let started = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs.min(todo.len().max(1)) {
            s.spawn(|| {
                loop {
                    if crate::run::STOP_SIGNAL.load(Ordering::SeqCst) != 0 {
                        return;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(p) = todo.get(i) else { return };
                    let result = if is_complete(&h5(p)) {
                        analyze_to_json(&h5(p), &json(p), &sweep.options).map(|_| log_line(&out, &format!("analysed {} (run already complete)", p.name)))
                    } else {
                        if started.fetch_add(1, Ordering::SeqCst) >= limit {
                            return;
                        }
                        run_child(&run_args(&sweep.scene, &p.sets(&sweep.base_set), &h5(p), threads))
                            .and_then(|c| analyze_to_json(&h5(p), &json(p), &sweep.options).map(|_| c))
                            .map(|c| log_line(&out, &format!("ran {} in {:.2} s", p.name, c.wall_seconds)))
                    };
                    if let Err(e) = result {
                        log_line(&out, &format!("failed {}: {e}", p.name));
                        failures.lock().unwrap_or_else(|e| e.into_inner()).push(p.name.clone());
                    }
                }
            });
        }
    });
    let csv = out.join("results.csv");
    let collected = match collect(&sweep, &out, &csv) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_RUN_FAILED;
        }
    };
    let failed = failures.into_inner().unwrap_or_default();
    eprintln!("mesoshock: sweep: {collected} of {} runs have results → {}", sweep.points.len(), csv.display());
    if !failed.is_empty() {
        eprintln!("error: {} run(s) failed: {}", failed.len(), failed.join(", "));
        return EXIT_RUN_FAILED;
    }
    let sig = crate::run::STOP_SIGNAL.load(Ordering::SeqCst);
    if sig != 0 {
        return 128 + sig;
    }
    EXIT_OK
}

/// Mean and sample standard deviation (n − 1; NaN for one value) of the finite values.
pub fn mean_sample_sd(v: &[f64]) -> (f64, f64) {
    let x: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let n = x.len() as f64;
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = x.iter().sum::<f64>() / n;
    let sd = if x.len() > 1 { (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() } else { f64::NAN };
    (m, sd)
}

/// Writes `csv` from the points' JSON results; returns how many runs had one.
fn collect(sweep: &Sweep, dir: &Path, csv: &Path) -> Result<usize, String> {
    let value_keys: Vec<&str> = RESULT_KEYS.iter().chain(META_KEYS.iter()).copied().collect();
    let mut lines = vec![format!(
        "row,point,seed,{}{}{}",
        sweep.keys.iter().map(|k| csv_field(k)).collect::<Vec<_>>().join(","),
        if sweep.keys.is_empty() { "" } else { "," },
        Reduction::csv_header()
    )];
    let mut spread_rows = Vec::new();
    let mut count = 0;
    let groups = sweep.points.iter().map(|p| p.index).max().map_or(0, |m| m + 1);
    for g in 0..groups {
        let members: Vec<&Point> = sweep.points.iter().filter(|p| p.index == g).collect();
        let mut results = Vec::new();
        for p in &members {
            let path = dir.join(format!("{}.json", p.name));
            let Ok(text) = std::fs::read_to_string(&path) else { continue };
            let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            let r = Reduction::from_json(&v).map_err(|e| format!("{}: {e}", path.display()))?;
            let seed = p.seed.map_or(String::new(), |s| s.to_string());
            lines.push(format!("run,{g},{seed},{}", prefix_row(&p.overrides, &r.csv_row())));
            results.push(r);
            count += 1;
        }
        if members.len() > 1 && !results.is_empty() {
            let material = results[0].matrix_material.clone();
            let (mut means, mut sds) = (Vec::new(), Vec::new());
            for k in &value_keys {
                let v: Vec<f64> = results.iter().map(|r| r.get(k).unwrap_or(f64::NAN)).collect();
                let (m, sd) = mean_sample_sd(&v);
                means.push(number(m));
                sds.push(number(sd));
            }
            let over = &members[0].overrides;
            let n = results.len();
            spread_rows.push(format!("seed_mean,{g},{n} seeds,{}", prefix_row(over, &format!(",{},{}", csv_field(&material), means.join(",")))));
            spread_rows.push(format!("seed_sd,{g},{n} seeds,{}", prefix_row(over, &format!(",{},{}", csv_field(&material), sds.join(",")))));
        }
    }
    lines.extend(spread_rows);
    std::fs::write(csv, lines.join("\n") + "\n").map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    Ok(count)
}

/// The override values, then `rest` (already CSV).
fn prefix_row(overrides: &[(String, String)], rest: &str) -> String {
    let vals: Vec<String> = overrides.iter().map(|(_, v)| csv_field(v.trim_matches('"'))).collect();
    if vals.is_empty() { rest.to_string() } else { format!("{},{rest}", vals.join(",")) }
}
