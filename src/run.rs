//! The `run` job: set up a scene, advance it to its end time, write the HDF5 run
//! file as it goes (snapshots flushed at every output time), and summarise.

use crate::checkpoint::{self, CheckpointError, Every, PendingOutputs, RunProgress};
use crate::config::Scene;
use crate::hydro::materials::ABSENT_FRACTION;
use crate::hydro::{Solver, Totals};
use crate::output::hdf5::{Centring, DiagnosticsSeries, FieldData, OutputError, Provenance, RunSummary, RunWriter, Snapshot};
use crate::output::progress::Progress;
use crate::output::tracers as tracer_output;
use crate::setup;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Final output path (`.h5`).
    pub output: PathBuf,
    /// Worker threads (None: rayon's default, all cores or RAYON_NUM_THREADS).
    pub threads: Option<usize>,
    /// Show a progress bar (if stderr is a terminal).
    pub progress: bool,
    /// Overwrite existing output.
    pub force: bool,
    /// The command line, for provenance.
    pub command_line: String,
}

/// How a run ended.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// Where the output is (final name, or `.partial` if incomplete).
    pub path: PathBuf,
    pub summary: RunSummary,
    /// Why the run stopped early, if it did.
    pub failure: Option<String>,
    /// The signal that stopped it, if any.
    pub signal: Option<i32>,
    /// The stage list the run used.
    pub stages: Vec<&'static str>,
    /// The last checkpoint this run wrote, if any.
    pub checkpoint: Option<PathBuf>,
    /// True when the run stopped where `--stop-at` asked (with a checkpoint).
    pub stopped_as_asked: bool,
}

/// Checkpoints and restarts of a run (all off by default).
#[derive(Clone, Debug, Default)]
pub struct CheckpointOptions {
    /// When to write checkpoints (none when both are None).
    pub every: Every,
    /// Checkpoint file [default: the output's name with extension `.ckpt`].
    pub path: Option<PathBuf>,
    /// Continue from this checkpoint.
    pub restart: Option<PathBuf>,
    /// On a restart, continue into this run file instead of the checkpoint's own
    /// (its records up to the checkpoint are copied first).
    pub restart_into: Option<PathBuf>,
    /// Stop once this many cycles are complete, writing a checkpoint there.
    pub stop_at_cycle: Option<u64>,
}

impl CheckpointOptions {
    fn enabled(&self) -> bool {
        self.every.cycles.is_some() || self.every.wall.is_some() || self.stop_at_cycle.is_some()
    }
}

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
}

/// Set by the signal handlers: 0 = keep going, else the signal number.
pub static STOP_SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Installs SIGINT/SIGTERM handlers that ask the run loop to stop cleanly.
pub fn install_signal_handlers() {
    static INSTALLED: AtomicBool = AtomicBool::new(false);
    if INSTALLED.swap(true, Ordering::SeqCst) {
        return;
    }
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
        let _ = unsafe { signal_hook::low_level::register(sig, move || STOP_SIGNAL.store(sig, Ordering::SeqCst)) };
    }
}

fn push_diag(d: &mut DiagnosticsSeries, s: &Solver, tot: &Totals, ke_loss: f64) {
    d.cycle.push(s.state.cycle);
    d.time.push(s.state.time);
    d.dt.push(s.state.dt);
    d.mass.push(tot.mass);
    d.momentum_x.push(tot.momentum_x);
    d.momentum_y.push(tot.momentum_y);
    d.internal_energy.push(tot.internal_energy);
    d.kinetic_energy.push(tot.kinetic_energy);
    d.total_energy.push(tot.total_energy());
    d.remap_kinetic_energy_loss.push(ke_loss);
}

/// Cell averages of a node field (`vx_cell`, `vy_cell`: cell fields for the PNG
/// pictures and for readers of cell data; ParaView reads the node fields as they are).
fn node_to_cell(s: &Solver, a: &[f64]) -> Vec<f64> {
    let g = &s.state.grid;
    let st = g.stride();
    let mut out = Vec::with_capacity(g.cells());
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.n(i, j);
            out.push(0.25 * ((a[k] + a[k + 1]) + (a[k + st] + a[k + st + 1])));
        }
    }
    out
}

/// Per-material fields of a multi-material run: (name, unit, values, fill) for
/// volume fraction, density, specific energy, pressure and temperature of each
/// material, and the porosity 1 − 1/α of porous ones. Where the material's volume
/// fraction is below [`ABSENT_FRACTION`] (the rule tracers follow too) these hold
/// NaN, which ParaView leaves out of colour ranges and h5py/numpy users skip with
/// `nanmean`; `fill` says so (`"NaN where vfrac_M < 1e-6"`, the dataset attribute
/// `fill`). A cell-mean
/// temperature of a mixed cell means nothing, so only per-material temperatures
/// are written then.
fn material_fields(s: &Solver) -> Vec<(String, &'static str, Vec<f64>, Option<String>)> {
    let Some(m) = &s.materials else { return Vec::new() };
    let g = &s.state.grid;
    let mut out = Vec::new();
    for (n, name) in m.names().iter().enumerate() {
        let present = |k: usize| m.volume_fraction(n)[k] >= ABSENT_FRACTION;
        let pick = |f: &dyn Fn(usize) -> f64| -> Vec<f64> {
            let mut v = Vec::with_capacity(g.cells());
            for j in 0..g.ny as isize {
                for i in 0..g.nx as isize {
                    let k = g.c(i, j);
                    v.push(if present(k) { f(k) } else { f64::NAN });
                }
            }
            v
        };
        let fill = Some(format!("NaN where vfrac_{name} < {ABSENT_FRACTION:e}"));
        out.push((format!("vfrac_{name}"), "1", g.interior_cells(&m.volume_fraction(n)), None));
        out.push((format!("density_{name}"), "kg/m^3", pick(&|k| m.density(n)[k]), fill.clone()));
        out.push((format!("internal_energy_{name}"), "J/kg", pick(&|k| m.specific_energy(n)[k]), fill.clone()));
        out.push((format!("pressure_{name}"), "Pa", pick(&|k| m.material_pressure(n, k)), fill.clone()));
        out.push((format!("temperature_{name}"), "K", pick(&|k| m.material_temperature(n, k)), fill.clone()));
        if m.is_porous(n) {
            out.push((format!("porosity_{name}"), "1", pick(&|k| 1.0 - 1.0 / m.distension(n, k)), fill.clone()));
        }
    }
    out
}

/// The derived facts of a planar-impact scene, written as root attributes of its run
/// file (all SI; the root attribute `seed`, the layout seed, comes with the
/// provenance):
///
/// | attribute | value |
/// |---|---|
/// | `impact_velocity` | flyer velocity relative to the target (m/s) |
/// | `frame_velocity` | the target's velocity in the grid's frame before the impact (m/s; `impact.frame`) |
/// | `cppr`, `cell_size` | cells per mean chondrule radius; Δx (m) |
/// | `sample_width` | y extent of the layout, its period (m) |
/// | `matrix_material`, `chondrule_material` | the EOS tables of the matrix and the chondrules (`matrix.material`, `chondrules.material`) |
/// | `matrix_abundance_requested`, `matrix_abundance_achieved` | A_mi asked for, and achieved in the sample plate (fractions) |
/// | `matrix_porosity`, `bulk_porosity` | φ_mi and φ_bi = A_mi φ_mi (achieved A_mi) |
/// | `chondrule_count` | chondrules placed (each once; periodic copies not counted) |
/// | `shock_speed`, `release_speed` | the estimated shock speed U and Lagrangian release speed c_L (m/s) |
/// | `end_time`, `end_time_auto` | the scene's end time (s), and 1 if it was estimated (`time.end = "auto"`) |
/// | `plates` | the plate names in order along +x (flyer, cover, sample, buffer), an array of strings |
/// | `plate_x_<name>` | each plate's extent along x, [x_lo, x_hi] (m) |
///
/// `mesoshock analyze` takes its scene facts from here and never expands the scene
/// text again, so these are written once, when the run file is created.
fn impact_attrs(scene: &Scene, m: &crate::config::Mesoscale) -> Vec<(String, hdf5_pure::AttrValue)> {
    use hdf5_pure::AttrValue::{F64, F64Array, I64, VarLenString, VarLenStringArray};
    let table = |material: &str| {
        scene.materials.iter().find(|s| s.name == material).map_or(String::new(), |s| match &s.eos {
            crate::config::EosSpec::Table { table } => table.clone(),
            _ => String::new(),
        })
    };
    let mut a = vec![
        ("impact_velocity".to_string(), F64(m.velocity)),
        ("frame_velocity".into(), F64(m.frame_velocity)),
        ("cppr".into(), F64(m.cppr)),
        ("cell_size".into(), F64(m.cell_size)),
        ("sample_width".into(), F64(m.width)),
        ("matrix_material".into(), VarLenString(table("matrix"))),
        ("chondrule_material".into(), VarLenString(table("chondrule"))),
        ("matrix_abundance_requested".into(), F64(m.matrix_abundance_requested)),
        ("matrix_abundance_achieved".into(), F64(m.matrix_abundance)),
        ("matrix_porosity".into(), F64(m.matrix_porosity)),
        ("bulk_porosity".into(), F64(m.bulk_porosity)),
        ("chondrule_count".into(), I64(m.disks.len() as i64)),
        ("shock_speed".into(), F64(m.shock_speed)),
        ("release_speed".into(), F64(m.release_speed)),
        ("end_time".into(), F64(m.end_time)),
        ("end_time_auto".into(), I64(i64::from(m.end_time_auto))),
        ("plates".into(), VarLenStringArray(m.plates.iter().map(|p| p.name.to_string()).collect())),
    ];
    a.extend(m.plates.iter().map(|p| (format!("plate_x_{}", p.name), F64Array(p.x.to_vec()))));
    a
}

/// Bulk porosity of the matter in each cell: the pore volume of the porous
/// materials over the matter volume, Σ_m f_m (1 − 1/α_m) / Σ_m f_m; NaN where the
/// matter fills less than [`ABSENT_FRACTION`] of the cell (void: no matter to have
/// pores, and a sliver's α is not a state worth drawing). None without porous
/// materials.
fn porosity_field(s: &Solver) -> Option<Vec<f64>> {
    let m = s.materials.as_ref().filter(|m| m.any_porous())?;
    let g = &s.state.grid;
    let mut out = Vec::with_capacity(g.cells());
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.c(i, j);
            let (mut pores, mut matter) = (0.0, 0.0);
            for n in 0..m.count() {
                let f = m.volume_fraction(n)[k];
                matter += f;
                if m.is_porous(n) {
                    pores += f * (1.0 - 1.0 / m.distension_field(n)[k]);
                }
            }
            out.push(if matter >= ABSENT_FRACTION { pores / matter } else { f64::NAN });
        }
    }
    Some(out)
}

/// Where PNG pictures of a run go: `<stem>_<field>_<NNNNNN>.png` for each field.
struct PngOutput<'a> {
    stem: PathBuf,
    fields: &'a [String],
    /// The scene's end time (s), which sets the time unit of the pictures' titles.
    end: f64,
}

impl PngOutput<'_> {
    fn write(&self, fields: &[FieldData], g: &crate::grid::Grid, time: f64, index: usize) -> Result<(), OutputError> {
        for name in self.fields {
            let path = PathBuf::from(format!("{}_{name}_{index:06}.png", self.stem.display()));
            let bad = |reason: String| OutputError::InvalidPath { path: path.clone(), reason };
            let f = fields
                .iter()
                .find(|f| f.name == name.as_str() && f.centring == Centring::Cell)
                .ok_or_else(|| bad(format!("no cell field `{name}` in this run")))?;
            let geometry = crate::output::png::MapGeometry::of(g);
            let t = crate::plot::units::pick(crate::plot::units::Quantity::Time, self.end);
            let title = format!("{}, t = {:.3} {}", crate::output::png::field_title(name), t.apply(time), t.symbol);
            let img = crate::output::png::field_image(f.data, &geometry, &title, &crate::output::png::field_title(name), f.unit).map_err(&bad)?;
            img.save(&path).map_err(bad)?;
        }
        Ok(())
    }
}

fn write_snapshot(w: &mut RunWriter, s: &mut Solver, index: usize, diag: &DiagnosticsSeries, png: &PngOutput) -> Result<(), OutputError> {
    let g = s.state.grid.clone();
    let density = g.interior_cells(&s.state.density0);
    let energy = g.interior_cells(&s.state.energy0);
    let pressure = s.pressure();
    let temperature = if s.materials.is_none() { s.temperature() } else { Vec::new() };
    let per_material = material_fields(s);
    let vxc = node_to_cell(s, &s.state.xvel0);
    let vyc = node_to_cell(s, &s.state.yvel0);
    let vx = g.interior_nodes(&s.state.xvel0);
    let vy = g.interior_nodes(&s.state.yvel0);
    // (vx, vy, 0) per node, for ParaView's vector filters (see `output::xdmf`).
    let velocity: Vec<f64> = vx.iter().zip(&vy).flat_map(|(&u, &v)| [u, v, 0.0]).collect();
    let cell = |name, unit, data| FieldData { name, unit, centring: Centring::Cell, data, fill: None };
    let node = |name, unit, data| FieldData { name, unit, centring: Centring::Node, data, fill: None };
    let mut fields = vec![cell("density", "kg/m^3", &density), cell("pressure", "Pa", &pressure), cell("internal_energy", "J/kg", &energy)];
    if s.materials.is_none() {
        fields.push(cell("temperature", "K", &temperature));
    }
    fields.extend([cell("vx_cell", "m/s", &vxc), cell("vy_cell", "m/s", &vyc), node("vx", "m/s", &vx), node("vy", "m/s", &vy)]);
    fields.push(FieldData { name: "velocity", unit: "m/s", centring: Centring::NodeVector, data: &velocity, fill: None });
    let porosity = porosity_field(s);
    let porosity_fill = format!("NaN where the matter fills less than {ABSENT_FRACTION:e} of the cell");
    if let Some(p) = &porosity {
        fields.push(FieldData { name: "porosity", unit: "1", centring: Centring::Cell, data: p, fill: Some(&porosity_fill) });
    }
    for (name, unit, data, fill) in &per_material {
        fields.push(FieldData { name, unit, centring: Centring::Cell, data, fill: fill.as_deref() });
    }
    png.write(&fields, &g, s.state.time, index)?;
    let snap = Snapshot { index, time: s.state.time, cycle: s.state.cycle, fields };
    w.write_snapshot(&snap, diag)
}

/// One history sample of the tracers, if the run has them.
fn sample_tracers(w: &mut RunWriter, s: &Solver) -> Result<(), OutputError> {
    match &s.tracers {
        Some(t) => tracer_output::append_sample(w, t, s.state.time),
        None => Ok(()),
    }
}

/// Clamped table lookups of the run's equations of state (each set of counters once).
fn solver_clamps(s: &Solver) -> u64 {
    let mut seen: Vec<&crate::eos::table::TableEos> = Vec::new();
    let mut total = 0;
    let all: Vec<&crate::eos::Eos> = match &s.materials {
        Some(m) => m.equations_of_state().iter().collect(),
        None => vec![&s.eos],
    };
    for e in all {
        if let crate::eos::Eos::Table(t) = e {
            if !seen.iter().any(|x| x.shares_clamps_with(t)) {
                seen.push(t);
                total += t.clamps().total();
            }
        }
    }
    total
}

/// Runs `scene` without checkpoints. Errors before the first cycle (bad output
/// path, existing file) are `Err`; a failure or interruption during the run is
/// reported in the `RunReport` with the output kept and marked incomplete.
pub fn run(scene: &Scene, scene_path: &Path, scene_text: &str, opts: &RunOptions) -> Result<RunReport, OutputError> {
    match run_checkpointed(scene, scene_path, scene_text, opts, &CheckpointOptions::default()) {
        Ok(r) => Ok(r),
        Err(RunError::Output(e)) => Err(e),
        Err(RunError::Checkpoint(e)) => Err(OutputError::InvalidPath { path: e.path, reason: e.reason }),
    }
}

/// Everything the loop carries besides the solver; `progress` is what a checkpoint
/// stores.
struct Loop<'a> {
    scene: &'a Scene,
    progress: RunProgress,
    pending: PendingOutputs,
    times: Vec<f64>,
    writer: RunWriter,
    png: PngOutput<'a>,
    checkpoint_path: Option<PathBuf>,
    last_checkpoint: Option<(u64, Instant)>,
    written_checkpoint: Option<PathBuf>,
    wall: Instant,
    clamps_at_start: u64,
}

impl Loop<'_> {
    /// Writes what the last cycle owes: a tracer sample, then a snapshot.
    fn flush(&mut self, solver: &mut Solver) -> Result<(), OutputError> {
        if self.pending.tracer_sample {
            sample_tracers(&mut self.writer, solver)?;
            self.progress.tracer_samples += 1;
            self.pending.tracer_sample = false;
        }
        if self.pending.snapshot {
            let index = self.progress.next_snapshot;
            // A snapshot committed before its XDMF refresh failed is not written twice.
            if !self.writer.snapshot_entries().iter().any(|e| e.0 == index) {
                write_snapshot(&mut self.writer, solver, index, &self.progress.diag, &self.png)?;
            }
            self.progress.next_snapshot += 1;
            self.pending.snapshot = false;
        }
        Ok(())
    }

    fn checkpoint_due(&self, solver: &Solver, every: &Every) -> bool {
        let Some((cycle, at)) = self.last_checkpoint else { return false };
        let c = solver.state.cycle;
        c > cycle && (every.cycles.is_some_and(|n| c % n == 0) || every.wall.is_some_and(|w| at.elapsed() >= w))
    }

    /// Writes a checkpoint of the state at the end of the last cycle.
    fn checkpoint(&mut self, solver: &Solver, compute_seconds: f64) -> Result<(), CheckpointError> {
        let Some(path) = self.checkpoint_path.clone() else { return Ok(()) };
        let mut p = self.progress.clone();
        p.compute_seconds += compute_seconds;
        p.wall_seconds += self.wall.elapsed().as_secs_f64();
        p.eos_clamps += solver_clamps(solver).saturating_sub(self.clamps_at_start);
        p.snapshots = self.writer.snapshot_entries().to_vec();
        p.pending = self.pending;
        checkpoint::write(&path, self.scene, solver, &p)?;
        self.last_checkpoint = Some((solver.state.cycle, Instant::now()));
        self.written_checkpoint = Some(path);
        Ok(())
    }
}

/// A run error during the loop: (reason, signal, whether the state may be
/// checkpointed).
type Stop = (String, Option<i32>, bool);

/// Runs `scene` with checkpoints and restarts as `ck` says.
pub fn run_checkpointed(scene: &Scene, scene_path: &Path, scene_text: &str, opts: &RunOptions, ck: &CheckpointOptions) -> Result<RunReport, RunError> {
    let wall = Instant::now();
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(n) = opts.threads {
            b = b.num_threads(n);
        }
        b.build().expect("thread pool")
    };
    let threads = pool.current_num_threads();
    let fresh = pool.install(|| setup::solver(scene));
    let g = fresh.state.grid.clone();
    let png_fields = &scene.output.png;
    let (mut solver, mut lp) = match &ck.restart {
        None => {
            let prov = Provenance {
                version: env!("CARGO_PKG_VERSION").to_string(),
                command_line: opts.command_line.clone(),
                scene_path: scene_path.display().to_string(),
                scene_text: scene_text.to_string(),
                seed: scene.mesoscale.as_ref().map(|m| m.seed),
            };
            let checkpoint_path = ck.enabled().then(|| ck.path.clone().unwrap_or_else(|| opts.output.with_extension("ckpt")));
            if let Some(p) = &checkpoint_path {
                refuse_existing_checkpoint(p, opts.force, None)?;
            }
            refuse_existing_pictures(&opts.output, png_fields, opts.force)?;
            let mut writer = RunWriter::create(&opts.output, &prov, &g.x_nodes(), &g.y_nodes(), opts.force)?;
            if let Some(meso) = &scene.mesoscale {
                writer.set_root_attrs("writing the scene's derived facts", &impact_attrs(scene, meso))?;
            }
            if let (Some(t), Some(m)) = (&fresh.tracers, &fresh.materials) {
                tracer_output::write_table(&mut writer, t, &m.names(), &setup::plate_names(scene))?;
            }
            let mut progress = RunProgress { output: opts.output.clone(), ..Default::default() };
            progress.initial = pool.install(|| fresh.totals());
            push_diag(&mut progress.diag, &fresh, &progress.initial, 0.0);
            let png = PngOutput { stem: opts.output.with_extension(""), fields: png_fields, end: scene.time.end };
            let lp = Loop {
                scene,
                progress,
                pending: PendingOutputs { tracer_sample: true, snapshot: true },
                times: setup::output_times(scene),
                writer,
                png,
                last_checkpoint: checkpoint_path.as_ref().map(|_| (0, Instant::now())),
                checkpoint_path,
                written_checkpoint: None,
                wall,
                clamps_at_start: 0,
            };
            (fresh, lp)
        }
        Some(file) => resume(scene, opts, ck, file, fresh, wall)?,
    };
    let stages: Vec<&'static str> = solver.stages().iter().map(|s| s.name()).collect();
    if opts.progress {
        eprintln!("mesoshock: stages: {}", stages.join(" → "));
    }
    let sample_every = scene.tracers.as_ref().map_or(u64::MAX, |t| t.sample_every);
    let t_end = scene.time.end;
    let every = scene.output.diagnostics_every;
    let max_cycles = scene.time.max_cycles.unwrap_or(u64::MAX);
    let progress_bar = Progress::new(opts.progress, t_end);
    let mut compute_seconds = 0.0;
    let mut stopped_as_asked = false;
    let outcome: Result<(), Stop> = pool.install(|| {
        crate::hydro::kernel::with_active_workers(|workers| {
            let output_failed = |e: OutputError| (e.to_string(), None, true);
            lp.flush(&mut solver).map_err(output_failed)?;
            while lp.progress.next_snapshot < lp.times.len() {
                let cycle = solver.state.cycle;
                if lp.checkpoint_due(&solver, &ck.every) {
                    lp.checkpoint(&solver, compute_seconds).map_err(|e| (e.to_string(), None, false))?;
                }
                if ck.stop_at_cycle.is_some_and(|k| cycle >= k) {
                    stopped_as_asked = true;
                    return Err((format!("stopped at cycle {cycle} as asked (--stop-at)"), None, true));
                }
                let sig = STOP_SIGNAL.load(Ordering::SeqCst);
                if sig != 0 {
                    return Err((format!("interrupted by signal {sig} at cycle {cycle}"), Some(sig), true));
                }
                if cycle >= max_cycles {
                    // The scene's own stop condition: write the final state and end normally.
                    if solver.state.time < lp.times[lp.times.len() - 1] {
                        let tot = solver.totals();
                        if lp.progress.diag.cycle.last() != Some(&cycle) {
                            push_diag(&mut lp.progress.diag, &solver, &tot, lp.progress.ke_loss_since);
                        }
                        // A tracer sample with the last snapshot, as at every other
                        // snapshot (unless this cycle's sample is already written).
                        if solver.tracers.is_some() && !tracer_output::sampled_at(&lp.writer, solver.state.time) {
                            sample_tracers(&mut lp.writer, &solver).map_err(|e| (e.to_string(), None, false))?;
                            lp.progress.tracer_samples += 1;
                        }
                        let index = lp.progress.next_snapshot;
                        write_snapshot(&mut lp.writer, &mut solver, index, &lp.progress.diag, &lp.png).map_err(|e| (e.to_string(), None, false))?;
                    }
                    break;
                }
                let t_stop = lp.times[lp.progress.next_snapshot];
                let diagnose = (cycle + 1) % every == 0;
                workers.keep_polling();
                let t0 = Instant::now();
                let info = solver.cycle(t_stop, diagnose).map_err(|e| (e.to_string(), None, false))?;
                compute_seconds += t0.elapsed().as_secs_f64();
                lp.progress.ke_loss_since += info.remap_ke_loss.unwrap_or(0.0);
                let at_output = solver.state.time >= t_stop;
                if diagnose || at_output {
                    let tot = info.totals.unwrap_or_else(|| solver.totals());
                    push_diag(&mut lp.progress.diag, &solver, &tot, lp.progress.ke_loss_since);
                    lp.progress.ke_loss_since = 0.0;
                }
                progress_bar.update(solver.state.cycle, solver.state.time, info.dt);
                lp.pending = PendingOutputs { tracer_sample: at_output || solver.state.cycle % sample_every == 0, snapshot: at_output };
                lp.flush(&mut solver).map_err(output_failed)?;
            }
            Ok(())
        })
    });
    progress_bar.finish();

    let mut failure = None;
    let mut signal = None;
    if let Err((reason, sig, sound)) = outcome {
        let mut reason = reason;
        let written_here = lp.written_checkpoint.is_some() && lp.last_checkpoint.is_some_and(|c| c.0 == solver.state.cycle);
        if sound && lp.checkpoint_path.is_some() {
            let result = if written_here { Ok(()) } else { lp.checkpoint(&solver, compute_seconds) };
            match result {
                Ok(()) => reason.push_str(&format!("; checkpoint at cycle {} in {}", solver.state.cycle, lp.checkpoint_path.as_ref().expect("path").display())),
                Err(e) => reason.push_str(&format!("; and no checkpoint could be written: {e}")),
            }
        }
        failure = Some(reason);
        signal = sig;
    }
    let last = pool.install(|| solver.totals());
    let initial = lp.progress.initial;
    let cycles = solver.state.cycle;
    let compute_total = lp.progress.compute_seconds + compute_seconds;
    let rel = |a: f64, b: f64| if b != 0.0 { (a - b) / b.abs() } else { a - b };
    let summary = RunSummary {
        cycles,
        model_time: solver.state.time,
        wall_seconds: lp.progress.wall_seconds + wall.elapsed().as_secs_f64(),
        cell_updates_per_second: if compute_total > 0.0 { (g.cells() as f64 * cycles as f64) / compute_total } else { 0.0 },
        skipped_share: solver.skipped_share(),
        mass_drift: rel(last.mass, initial.mass),
        energy_drift: rel(last.total_energy(), initial.total_energy()),
        momentum_drift: [(last.momentum_x - initial.momentum_x) / initial.mass, (last.momentum_y - initial.momentum_y) / initial.mass],
        threads,
        eos_clamps: lp.progress.eos_clamps + solver_clamps(&solver).saturating_sub(lp.clamps_at_start),
        void_insertions: solver.materials.as_ref().map_or(0, |m| m.void_insertions()),
        stage_times: solver.stage_times().into_iter().map(|(n, c, t)| (n.to_string(), c, t)).collect(),
    };
    if let Some(t) = &solver.tracers {
        tracer_output::finish(&mut lp.writer, t, failure.is_none())?;
    }
    let checkpoint = lp.written_checkpoint.clone();
    let path = match &failure {
        None => lp.writer.finish(&summary, &lp.progress.diag)?,
        Some(reason) => lp.writer.abort(&summary, &lp.progress.diag, reason)?,
    };
    Ok(RunReport { path, summary, failure, signal, stages, checkpoint, stopped_as_asked })
}

/// Refuses, without `force`, the files a run writes beside its output that exist
/// already: the XDMF descriptors and the pictures of the first snapshot.
fn refuse_existing_pictures(output: &Path, png_fields: &[String], force: bool) -> Result<(), OutputError> {
    if force {
        return Ok(());
    }
    let stem = output.with_extension("");
    let pictures = png_fields.iter().map(|f| PathBuf::from(format!("{}_{f}_{:06}.png", stem.display(), 0)));
    let xmf = [crate::output::hdf5::xmf_path_for(output), crate::output::hdf5::tracer_xmf_path_for(output)];
    for path in xmf.into_iter().chain(pictures) {
        if path.exists() {
            return Err(OutputError::Exists { path });
        }
    }
    Ok(())
}

/// Refuses to overwrite an existing checkpoint file without `--force`, except the
/// one the run restarts from.
fn refuse_existing_checkpoint(path: &Path, force: bool, restarted_from: Option<&Path>) -> Result<(), CheckpointError> {
    let same = restarted_from.is_some_and(|r| r.canonicalize().ok() == path.canonicalize().ok());
    if path.exists() && !force && !same {
        return Err(CheckpointError { path: path.to_path_buf(), reason: "exists (use --force to overwrite)".into() });
    }
    Ok(())
}

/// Sets up a restart from `file`: the solver and loop state of the checkpoint, and
/// the run file opened where the checkpoint left it.
fn resume<'a>(scene: &'a Scene, opts: &RunOptions, ck: &CheckpointOptions, file: &Path, fresh: Solver, wall: Instant) -> Result<(Solver, Loop<'a>), RunError> {
    let (solver, progress, header) = checkpoint::read(file, scene, fresh)?;
    let output = ck.restart_into.clone().unwrap_or_else(|| progress.output.clone());
    if output != progress.output {
        copy_run_file(&progress.output, &output, opts.force)?;
    }
    let checkpoint_path = ck.enabled().then(|| ck.path.clone().unwrap_or_else(|| output.with_extension("ckpt")));
    if let Some(p) = &checkpoint_path {
        refuse_existing_checkpoint(p, opts.force, Some(file))?;
    }
    let g = &solver.state.grid;
    let mut writer = RunWriter::resume(&output, &g.x_nodes(), &g.y_nodes(), progress.snapshots.clone())?;
    if let Some(t) = &solver.tracers {
        tracer_output::resume(&mut writer, progress.tracer_samples, t.len())?;
    }
    let note = format!("cycle {} from {}: {}", header.cycle, file.display(), opts.command_line);
    writer.edit("recording the restart", |root| {
        let before = match root.attrs()?.get("restarts") {
            Some(hdf5_pure::AttrValue::VarLenString(s)) | Some(hdf5_pure::AttrValue::String(s)) => format!("{s}\n"),
            _ => String::new(),
        };
        root.set_attr("restarts", hdf5_pure::AttrValue::VarLenString(format!("{before}{note}")))
    })?;
    let clamps_at_start = solver_clamps(&solver);
    let lp = Loop {
        scene,
        pending: progress.pending,
        progress: RunProgress { output: output.clone(), ..progress },
        times: setup::output_times(scene),
        writer,
        png: PngOutput { stem: output.with_extension(""), fields: &scene.output.png, end: scene.time.end },
        last_checkpoint: checkpoint_path.as_ref().map(|_| (header.cycle, Instant::now())),
        checkpoint_path,
        written_checkpoint: None,
        wall,
        clamps_at_start,
    };
    Ok((solver, lp))
}

/// Copies the interrupted run file of a checkpoint (`from`, at its `.partial` name)
/// to `to`'s `.partial` name, so a restart can continue into a new file and leave
/// the old one as it was.
fn copy_run_file(from: &Path, to: &Path, force: bool) -> Result<(), OutputError> {
    let partial = |p: &Path| {
        let mut n = p.file_name().map(|n| n.to_os_string()).unwrap_or_default();
        n.push(".partial");
        p.with_file_name(n)
    };
    let (src, dst) = (partial(from), partial(to));
    // The same file by another spelling (`./run.h5` for `run.h5`): copying it onto
    // itself would truncate it, so there is nothing to copy.
    if let (Ok(a), Ok(b)) = (src.canonicalize(), dst.canonicalize()) {
        if a == b {
            return Ok(());
        }
    }
    for p in [to, dst.as_path()] {
        if p.exists() && !force {
            return Err(OutputError::Exists { path: p.to_path_buf() });
        }
    }
    std::fs::copy(&src, &dst).map(|_| ()).map_err(|source| OutputError::Io { path: src.clone(), action: format!("copying to {}", dst.display()), source })
}
