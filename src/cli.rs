//! The command line: `mesoshock run | check | setup | eos | hugoniot | analyze | sweep | study | fit | equilibrate | plot`. Errors go to stderr with context;
//! exit codes are in [`crate::error`].

use crate::config::Scene;
use crate::error::*;
use crate::run::{CheckpointOptions, RunOptions, install_signal_handlers, run_checkpointed};
use crate::scenes::load_scene;
use crate::setup;
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};

/// mesoshock — a 2D plane-strain Eulerian shock hydrocode (SALE lineage).
///
/// A scene file (TOML, SI units: m, kg, s, Pa, J/kg, K) describes the grid, the
/// materials and their equations of state, the initial state, boundaries and
/// outputs. `check` validates a scene and prints what a run would do; `run` runs it
/// and writes an HDF5 file (plus an XDMF file for ParaView).
#[derive(Parser, Debug)]
#[command(name = "mesoshock", version, about, long_about, after_help = EXAMPLES)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

const EXAMPLES: &str = "\
Examples:
  mesoshock check configs/verification/sod_x.toml
  mesoshock check configs/reference.toml --set resolution.cppr=20
  mesoshock setup configs/reference.toml --set seed=7 --png layout.png
  mesoshock run configs/verification/sod_x.toml -o sod.h5
  mesoshock run configs/verification/sod_x.toml --set grid.cells=[800,4] --set time.end=0.2
  for v in 300 500 700; do mesoshock run impact.toml --set initial.regions.0.state.velocity=[$v,0] -o v$v.h5; done

Exit codes: 0 success; 1 the run failed part-way (output kept, marked incomplete);
2 invalid input or usage; 130/143 stopped by SIGINT/SIGTERM (output kept).";

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scene and write its HDF5 output.
    Run(RunArgs),
    /// Validate a scene and print the derived set-up without running it.
    Check(SceneArgs),
    /// Build a scene's initial state and draw its materials as a PNG without running
    /// it: chondrules light, matrix dark, void black, plate boundaries red.
    Setup(SetupArgs),
    /// Equation-of-state tables: build our own, inspect, convert between formats.
    #[command(subcommand)]
    Eos(EosCommand),
    /// Principal Hugoniot of a material from its EOS, optionally porous (ε–α), for
    /// given particle velocities or impacts (strength neglected).
    Hugoniot(crate::analysis::hugoniot::HugoniotArgs),
    /// Reduce a run file to the paper's numbers: bulk and component means of the
    /// shocked sample tracers, with tables, JSON/CSV and plots.
    Analyze(crate::analysis::analyze::AnalyzeArgs),
    /// Expand a base scene and lists of overrides into runs, run them (or print the
    /// commands), and collect their `analyze` results into one CSV.
    Sweep(crate::sweep::SweepArgs),
    /// Studies made of many runs: resolution, stability, shock duration.
    #[command(subcommand)]
    Study(crate::study::StudyCommand),
    /// Fit model parameters to run results.
    #[command(subcommand)]
    Fit(FitCommand),
    /// Chondrule–matrix heat conduction after the shock (1D): the equilibration time.
    Equilibrate(crate::analysis::equilibrate::EquilibrateArgs),
    /// Plots of collected results.
    #[command(subcommand)]
    Plot(PlotCommand),
}

/// `mesoshock fit …`
#[derive(Subcommand, Debug)]
pub enum FitCommand {
    /// Fit κ and α_x of the homogenised mixture's ε–α model to bulk results of a velocity sweep.
    Compaction(crate::analysis::fit_compaction::FitCompactionArgs),
}

/// `mesoshock plot …`
#[derive(Subcommand, Debug)]
pub enum PlotCommand {
    /// Final bulk porosity against final matrix fraction, with the chondrite groups shaded.
    Meteorites(crate::plot::meteorites::MeteoritesArgs),
}

/// `mesoshock eos …`
#[derive(Subcommand, Debug)]
pub enum EosCommand {
    /// Generate a (ρ, T) table from the analytic solid model (cold curve + Debye
    /// thermal model) for a named parameter set; the command goes into its header.
    Build {
        /// Parameter set: dunite or serpentine.
        material: String,
        /// Output file.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
        /// Table layout: mstab (ours), antab (iSALE .aneos) or sesame (SESAME 301 text).
        #[arg(long, default_value = "mstab")]
        format: String,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
    /// Print a table's reference state, ranges and principal Hugoniot.
    Info {
        /// A shipped table's name (dunite, serpentine, dunite-aneos, serpentine-aneos) or a
        /// table file.
        table: String,
    },
    /// Write a table in another layout, so our tables work in iSALE and theirs here.
    Convert {
        /// A shipped table's name or a table file (.aneos, SESAME text, .mstab).
        input: String,
        /// Output file.
        output: PathBuf,
        /// antab (iSALE .aneos), sesame (SESAME 301 text) or mstab (ours).
        #[arg(long)]
        format: String,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

/// A scene and its overrides.
#[derive(Args, Debug)]
pub struct SceneArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Override a scalar of the scene: `--set key.path=value`, e.g.
    /// `--set time.end=1e-6` or `--set initial.regions.0.state.density=2700`
    /// (array elements by index). Repeatable; applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Args, Debug)]
pub struct SetupArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// PNG file to write: one pixel per cell, or square blocks of pixels per cell when
    /// the grid is small (the longer side at least 400 pixels).
    #[arg(long, value_name = "FILE")]
    pub png: PathBuf,
    /// Overwrite an existing PNG file.
    #[arg(long)]
    pub force: bool,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output HDF5 file [default: the scene's name with extension .h5, in the
    /// current directory]. Written as OUT.partial and renamed when complete.
    #[arg(short, long, value_name = "OUT.h5")]
    pub output: Option<PathBuf>,
    /// Worker threads [default: all cores, or RAYON_NUM_THREADS]. Results are
    /// bitwise identical for any thread count.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// No progress bar and no summary line.
    #[arg(short, long)]
    pub quiet: bool,
    /// Overwrite an existing output file (and checkpoint file).
    #[arg(long)]
    pub force: bool,
    /// Write a restartable checkpoint every N cycles (`500`), every wall-clock
    /// interval (`90s`, `10m`, `2h`), or both (`500,10m`); also when stopped by
    /// SIGINT/SIGTERM, by --stop-at, or by a failed output write. Each replaces the
    /// last, atomically.
    #[arg(long, value_name = "CYCLES|TIME", value_parser = crate::checkpoint::parse_every)]
    pub checkpoint_every: Option<crate::checkpoint::Every>,
    /// Checkpoint file [default: OUT with extension .ckpt].
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Stop once CYCLE cycles are complete, with a checkpoint (exit 0; the output
    /// stays OUT.partial until a restart finishes it).
    #[arg(long, value_name = "CYCLE")]
    pub stop_at: Option<u64>,
    /// Continue the run that wrote checkpoint FILE, with the same scene and --set
    /// overrides (refused otherwise), to bit-identical results. Without -o it
    /// continues into that run's own OUT.partial: records up to the checkpoint are
    /// kept, later snapshots and tracer samples are dropped and written again. With
    /// -o NEW, the old OUT.partial is copied to NEW.partial and left as it was.
    #[arg(long, value_name = "FILE")]
    pub restart: Option<PathBuf>,
    /// Before the summary line, print the wall time each kind of stage took since
    /// the run (or its restart) began, as in CloverLeaf's profile. The run file always
    /// records it (root attributes stage_names, stage_calls, stage_seconds).
    #[arg(long)]
    pub profile: bool,
}

/// Entry point of the binary; returns the exit code.
pub fn main() -> i32 {
    exit_quietly_when_the_reader_goes_away();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_INPUT } else { EXIT_OK };
            let _ = e.print();
            return code;
        }
    };
    match cli.command {
        Command::Run(a) => cmd_run(a),
        Command::Check(a) => cmd_check(a),
        Command::Setup(a) => cmd_setup(a),
        Command::Eos(c) => cmd_eos(c),
        Command::Analyze(a) => crate::analysis::analyze::main(a),
        Command::Sweep(a) => crate::sweep::main(a),
        Command::Study(c) => crate::study::main(c),
        Command::Fit(FitCommand::Compaction(a)) => crate::analysis::fit_compaction::main(a),
        Command::Equilibrate(a) => crate::analysis::equilibrate::main(a),
        Command::Plot(PlotCommand::Meteorites(a)) => crate::plot::meteorites::main(a),
        Command::Hugoniot(a) => match crate::analysis::hugoniot::run(&a) {
            Ok(text) => {
                print!("{text}");
                EXIT_OK
            }
            Err(e) => {
                eprintln!("error: {e}");
                EXIT_INPUT
            }
        },
    }
}

/// What the summary's counts of clamped lookups and tension failures mean, when it
/// has any (each is counted per evaluation: cells × cycles, not distinct cells).
fn count_meanings(s: &crate::output::hdf5::RunSummary) -> Option<String> {
    let mut parts = Vec::new();
    if s.eos_clamps > 0 {
        parts.push("a clamped lookup is an EOS evaluation whose state lay beyond its table's density or energy range, taken at the table's edge (docs/physics.md §5.1)");
    }
    if s.void_insertions > 0 {
        parts.push(
            "a tension failure is a cell-step in which a material fell below its tensile limit and was relaxed to it, opening void (docs/physics.md §2.4)",
        );
    }
    (!parts.is_empty()).then(|| format!("counts per evaluation, cells × cycles: {}", parts.join("; ")))
}

/// A reader that goes away (`mesoshock eos info dunite-aneos | head -n 1`) ends the
/// command quietly with exit code 0, as ripgrep does: Rust ignores SIGPIPE, so the
/// print macros panic on the broken pipe; this hook exits instead. A run's output
/// file is complete before it prints its summary, so nothing is lost.
fn exit_quietly_when_the_reader_goes_away() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload.downcast_ref::<String>().map(String::as_str).or_else(|| payload.downcast_ref::<&str>().copied()).unwrap_or("");
        // The print macros' message, or an unwrapped write's `Os { kind: BrokenPipe, .. }`.
        if message.contains("Broken pipe") || message.contains("BrokenPipe") {
            std::process::exit(EXIT_OK);
        }
        default(info);
    }));
}

fn load(args: &SceneArgs) -> Result<(Scene, String), i32> {
    load_scene(&args.scene, &args.set).map_err(|e| {
        eprintln!("error: {e}");
        EXIT_INPUT
    })
}

fn cmd_run(a: RunArgs) -> i32 {
    let (scene, text) = match load(&a.scene) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let output = a.output.clone().unwrap_or_else(|| default_output(&a.scene.scene));
    let ck = CheckpointOptions {
        every: a.checkpoint_every.unwrap_or_default(),
        path: a.checkpoint.clone(),
        restart: a.restart.clone(),
        restart_into: a.output.clone(),
        stop_at_cycle: a.stop_at,
    };
    let opts = RunOptions {
        output,
        threads: a.threads.map(usize::from),
        progress: !a.quiet,
        force: a.force,
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
    };
    install_signal_handlers();
    match run_checkpointed(&scene, &a.scene.scene, &text, &opts, &ck) {
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_INPUT
        }
        Ok(r) => {
            let s = &r.summary;
            let line = format!(
                "{} cycles, t = {:.6e} s, wall {:.2} s, {:.3e} cell-updates/s on {} thread{}{}, mass change {:.2e}, energy change {:.2e}{}{}",
                s.cycles,
                s.model_time,
                s.wall_seconds,
                s.cell_updates_per_second,
                s.threads,
                if s.threads == 1 { "" } else { "s" },
                if s.skipped_share > 0.0 { format!(" ({:.1} % skipped as quiet)", 100.0 * s.skipped_share) } else { String::new() },
                s.mass_drift,
                s.energy_drift,
                if s.eos_clamps > 0 { format!(", {} EOS table lookups clamped", s.eos_clamps) } else { String::new() },
                if s.void_insertions > 0 { format!(", {} tension failures", s.void_insertions) } else { String::new() }
            );
            if a.profile {
                eprint!("{}", stage_profile(s));
            }
            match (&r.failure, r.signal) {
                (Some(why), _) if r.stopped_as_asked => {
                    if !a.quiet {
                        eprintln!(
                            "mesoshock: {why}; {line}; continue with --restart {}",
                            r.checkpoint.as_ref().map_or("?".into(), |p| p.display().to_string())
                        );
                    }
                    EXIT_OK
                }
                (None, _) => {
                    if !a.quiet {
                        eprintln!("mesoshock: done: {line} → {}", r.path.display());
                        if let Some(meaning) = count_meanings(s) {
                            eprintln!("mesoshock: {meaning}");
                        }
                    }
                    EXIT_OK
                }
                (Some(why), sig) => {
                    eprintln!("error: run incomplete: {why}; {line}; output kept, marked incomplete: {}", r.path.display());
                    match sig {
                        Some(2) => EXIT_SIGINT,
                        Some(15) => EXIT_SIGTERM,
                        _ => EXIT_RUN_FAILED,
                    }
                }
            }
        }
    }
}

/// The table of `--profile`: per kind of stage its calls, seconds and share of the
/// time in stages, then the time in all stages.
fn stage_profile(s: &crate::output::hdf5::RunSummary) -> String {
    let in_stages: f64 = s.stage_times.iter().map(|t| t.2).sum();
    let mut out =
        format!("mesoshock: time per stage since the run (or its restart) began\n  {:<20} {:>10} {:>12} {:>7}\n", "stage", "calls", "seconds", "share");
    for (name, calls, seconds) in &s.stage_times {
        let share = if in_stages > 0.0 { 100.0 * seconds / in_stages } else { 0.0 };
        out.push_str(&format!("  {name:<20} {calls:>10} {seconds:>12.3} {share:>6.1} %\n"));
    }
    out.push_str(&format!("  {:<20} {:>10} {:>12.3}\n", "all stages", "", in_stages));
    out
}

fn default_output(scene: &Path) -> PathBuf {
    let stem = scene.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    PathBuf::from(format!("{stem}.h5"))
}

fn cmd_check(a: SceneArgs) -> i32 {
    let (scene, _) = match load(&a) {
        Ok(s) => s,
        Err(code) => return code,
    };
    print!("{}", setup::describe(&scene, &a.scene.display().to_string()));
    EXIT_OK
}

fn cmd_setup(a: SetupArgs) -> i32 {
    let (scene, _) = match load(&a.scene) {
        Ok(s) => s,
        Err(code) => return code,
    };
    if let Err(e) = refuse_existing(&a.png, a.force) {
        eprintln!("error: {e}");
        return EXIT_INPUT;
    }
    let g = setup::grid(&scene);
    let eos: Vec<_> = scene.materials.iter().map(|m| setup::eos(&m.eos, &scene.base_dir)).collect();
    let (_, mats) = setup::initial_state(&scene, &g, &eos);
    let (names, vfrac) = match &mats {
        Some(m) => (m.names().to_vec(), (0..m.count()).map(|n| g.interior_cells(m.volume_fraction(n))).collect()),
        None => (vec![scene.materials[0].name.clone()], vec![vec![1.0; g.cells()]]),
    };
    let domain_end = g.x0 + g.nx as f64 * g.dx;
    let lines: Vec<f64> =
        scene.mesoscale.as_ref().map_or(Vec::new(), |m| m.plates.iter().flat_map(|p| p.x).filter(|&x| x < domain_end).map(|x| (x - g.x0) / g.dx).collect());
    let geometry = crate::plot::map::MapGeometry::of(&g);
    let title = if scene.title.is_empty() { "initial materials".to_string() } else { format!("{}: initial materials", scene.title) };
    let mut img = match crate::plot::map::materials_picture(&names, &vfrac, &geometry, &title) {
        Ok(img) => img,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_RUN_FAILED;
        }
    };
    // The plate boundaries across the map (cell columns from the domain's start).
    let map = crate::plot::map::field_layout(&geometry).map;
    for x in lines {
        let px = map.x + ((x * map.w as f64 / g.nx as f64).round() as usize).min(map.w.saturating_sub(1));
        for py in map.y..map.y + map.h {
            img.put(px, py, crate::output::png::LINE_COLOUR);
        }
    }
    match img.save(&a.png) {
        Ok(()) => {
            eprintln!("mesoshock: wrote {} ({} × {} pixels for {} × {} cells)", a.png.display(), img.width, img.height, g.nx, g.ny);
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_INPUT
        }
    }
}

fn table_format(name: &str) -> Result<crate::eos::formats::TableFormat, String> {
    use crate::eos::formats::TableFormat;
    match name {
        "mstab" => Ok(TableFormat::Ours),
        "antab" => Ok(TableFormat::Antab),
        "sesame" => Ok(TableFormat::Sesame),
        other => Err(format!("--format {other}: allowed are mstab, antab, sesame")),
    }
}

fn refuse_existing(path: &Path, force: bool) -> Result<(), String> {
    if path.exists() && !force {
        return Err(format!("{} exists (use --force to overwrite)", path.display()));
    }
    Ok(())
}

fn cmd_eos(c: EosCommand) -> i32 {
    let result: Result<(), String> = match c {
        EosCommand::Build { material, output, format, force } => (|| {
            let fmt = table_format(&format)?;
            refuse_existing(&output, force)?;
            let params = crate::eos::build::material(&material)
                .ok_or_else(|| format!("unknown parameter set `{material}`; known: {}", crate::eos::build::MATERIALS.join(", ")))?;
            let grid = crate::eos::build::default_grid(&params);
            let mut data = crate::eos::build::build_table(&params, &grid);
            // Round to 12 significant digits, the precision of the iSALE #ANTAB
            // layout, so the table converts between all our layouts without change.
            let round = |v: &mut Vec<f64>| v.iter_mut().for_each(|x| *x = format!("{:.11e}", *x).parse().unwrap_or(*x));
            for v in [&mut data.rho, &mut data.temp, &mut data.p, &mut data.e, &mut data.cs] {
                round(v);
            }
            if let Some(s) = data.s.as_mut() {
                round(s);
            }
            data.description.push("values rounded to 12 significant digits (the #ANTAB precision)".into());
            let args: Vec<String> = std::env::args().skip(1).collect();
            data.description.insert(0, format!("made by: mesoshock {} (mesoshock {})", args.join(" "), env!("CARGO_PKG_VERSION")));
            crate::eos::formats::write_table(&data, &output, fmt).map_err(|e| e.to_string())?;
            eprintln!("mesoshock: wrote {} ({} ρ × {} T nodes)", output.display(), data.rho.len(), data.temp.len());
            Ok(())
        })(),
        EosCommand::Info { table } => (|| {
            let data = crate::eos::library::load_data(&table).map_err(|e| e.to_string())?;
            let eos = crate::eos::table::TableEos::new(data, &table).map_err(|e| e.to_string())?;
            print!("{}", eos.info());
            if let Some(licence) = crate::eos::library::shipped(&table).and_then(|s| s.licence) {
                println!("licence of the table data:");
                licence.lines().for_each(|l| println!("  | {l}"));
            }
            Ok(())
        })(),
        EosCommand::Convert { input, output, format, force } => (|| {
            let fmt = table_format(&format)?;
            refuse_existing(&output, force)?;
            let data = crate::eos::library::load_data(&input).map_err(|e| e.to_string())?;
            crate::eos::formats::write_table(&data, &output, fmt).map_err(|e| e.to_string())?;
            eprintln!("mesoshock: wrote {} as {format}", output.display());
            Ok(())
        })(),
    };
    match result {
        Ok(()) => EXIT_OK,
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_INPUT
        }
    }
}
