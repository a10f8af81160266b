//! The HDF5 run file: provenance, grid, field snapshots and conserved-quantity
//! diagnostics of one run, written with the pure-Rust `hdf5-pure` crate.
//!
//! # Layout (all quantities SI; 2D plane strain, so extensive quantities are
//! per unit depth in z)
//!
//! ```text
//! /                      attrs: mesoshock_version, command_line, scene_path,
//!                               config (full scene text), seed (if any),
//!                               units = "SI (m, kg, s, Pa, J/kg, K)",
//!                               complete (0/1), incomplete_reason (abort only),
//!                               and at finish/abort the run summary: cycles,
//!                               wall_seconds, cell_updates_per_second, skipped_share, model_time,
//!                               mass_drift, energy_drift, momentum_drift[2], threads,
//!                               stage_names, stage_calls, stage_seconds (the wall
//!                               time of each kind of stage since the run or its
//!                               last restart began);
//!                               planar-impact runs: the scene's derived facts
//!                               (impact_velocity, cppr, cell_size, plates, plate_x_<name>,
//!                               ...; listed where they are written, `run::impact_attrs`)
//!                        every text attribute here and below is a variable-length
//!                        UTF-8 string (h5py: str), name lists arrays of them
//! /grid/x_nodes (nx+1)   m      /grid/y_nodes (ny+1)   m
//! /grid/x_cells (nx)     m      /grid/y_cells (ny)     m   (cell centres)
//! /fields/NNNNNN/        attrs: time (s), cycle
//!     <field>            f64 (ny, nx) cell-centred, (ny+1, nx+1) node-centred or
//!                        (ny+1, nx+1, 3) a node vector (`velocity`), row-major
//!                        (y slowest), attrs units, centring = cell|node
//! /diagnostics/<series>  1-D (chunked, unlimited), one entry per diagnostics
//!                        sample, attr units (except the dimensionless cycle)
//! ```
//!
//! # Crash safety
//!
//! The file is written as `<final>.partial` and renamed to its final name only
//! by [`RunWriter::finish`]. It is never held open between calls: each call
//! opens it for editing, stages its changes, commits them (hdf5-pure appends new
//! objects and repoints the superblock last) and closes it, so a crash between
//! or even during calls leaves a readable file holding every snapshot committed
//! so far, with `complete = 0`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hdf5_pure::{AttrValue, DatasetBuilder, File, FileAccessProperties, FileBuilder, FileLocking, Group, MaxExtent};

pub use super::xdmf::{SnapshotEntry, TracerEntries};
use super::xdmf::{write_tracer_xdmf, write_xdmf};

/// Value of the root `units` attribute: every quantity in the file is SI.
pub const UNITS_DESCRIPTION: &str = "SI (m, kg, s, Pa, J/kg, K)";

/// Default deflate level for field datasets. Level 1 compresses solver fields
/// nearly as well as the gzip default 4 at about 2.5x the speed (compression
/// runs single-threaded inside the commit, ~0.5 s per 8 fields of 10^6 cells).
pub const DEFAULT_DEFLATE_LEVEL: u32 = 1;

/// Upper bound on the elements in one field chunk (1 Mi f64 = 8 MiB), so very
/// wide grids do not produce huge chunks.
const MAX_CHUNK_ELEMENTS: usize = 1 << 20;

/// Largest number of rows in one field chunk.
const MAX_CHUNK_ROWS: usize = 64;

/// Largest chunk dimension written. HDF5 stores the chunk dimensions in the fewest
/// bytes that hold the largest of them (1 to 8) and refuses to open a dataset whose
/// layout message says otherwise; the writer encodes them in 1, 2 or 4 bytes only,
/// so a chunk dimension from 65 536 to 16 777 215 (3 bytes) made the dataset
/// unreadable in h5py and ParaView (the tracer histories of the reference scene at
/// 10 cppr, 109 956 tracers per row, did). Kept at or below 65 535: 2 bytes or 1.
pub(crate) const MAX_CHUNK_DIM: usize = 32_768;

/// Chunk shape of a 2-D dataset of `rows × cols`: at most `max_rows` rows and
/// [`MAX_CHUNK_DIM`] columns, and about [`MAX_CHUNK_ELEMENTS`] values.
pub(crate) fn chunk_2d(rows: usize, cols: usize, max_rows: usize) -> [u64; 2] {
    let cols = cols.clamp(1, MAX_CHUNK_DIM);
    let rows = (MAX_CHUNK_ELEMENTS / cols).clamp(1, max_rows.min(rows).clamp(1, MAX_CHUNK_DIM));
    [rows as u64, cols as u64]
}

/// Chunk length (samples) of the appendable diagnostics datasets.
const DIAG_CHUNK: u64 = 1024;

/// Who produced a run file and from what, stored as root attributes so a file
/// can be traced back to (and re-run from) its inputs.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    /// mesoshock version string (normally `CARGO_PKG_VERSION`).
    pub version: String,
    /// The command line the run was started with.
    pub command_line: String,
    /// Path of the scene file as given on the command line.
    pub scene_path: String,
    /// Full text of the scene file (stored as root attr `config`).
    pub scene_text: String,
    /// Random seed used for stochastic setup, if any.
    pub seed: Option<u64>,
}

/// Where on the grid a field lives: cell centres `(ny, nx)`, nodes (cell corners)
/// `(ny+1, nx+1)`, or nodes with a 3-vector each `(ny+1, nx+1, 3)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Centring {
    /// Cell-centred (density, pressure, ...): shape `(ny, nx)`.
    Cell,
    /// Node-centred (the staggered velocities): shape `(ny+1, nx+1)`.
    Node,
    /// A node-centred vector (x, y, z) per node, for visualisation (`velocity`:
    /// vx, vy, 0): shape `(ny+1, nx+1, 3)`, centring attribute `node`.
    NodeVector,
}

impl Centring {
    /// The value of the dataset attribute `centring`: `"cell"` or `"node"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Centring::Cell => "cell",
            Centring::Node | Centring::NodeVector => "node",
        }
    }

    /// Array shape `(rows, columns)` = `(y, x)` of a field with this centring
    /// on a grid of `nx` by `ny` cells (without the vector dimension).
    pub fn shape(self, nx: usize, ny: usize) -> (usize, usize) {
        match self {
            Centring::Cell => (ny, nx),
            Centring::Node | Centring::NodeVector => (ny + 1, nx + 1),
        }
    }

    /// Values per grid point: 3 for [`Centring::NodeVector`], else 1.
    pub fn components(self) -> usize {
        if self == Centring::NodeVector { 3 } else { 1 }
    }

    /// The dataset dimensions: [`shape`](Self::shape), then 3 for a vector.
    pub fn dims(self, nx: usize, ny: usize) -> Vec<u64> {
        let (rows, cols) = self.shape(nx, ny);
        let mut d = vec![rows as u64, cols as u64];
        if self.components() > 1 {
            d.push(self.components() as u64);
        }
        d
    }
}

/// One field of a snapshot, borrowed from the solver state.
#[derive(Clone, Copy, Debug)]
pub struct FieldData<'a> {
    /// Dataset name inside the snapshot group (no `/`), e.g. `density`.
    pub name: &'a str,
    /// Units written as the dataset's `units` attribute, e.g. `kg/m^3`.
    pub unit: &'a str,
    /// Cell or node centring; fixes the expected shape.
    pub centring: Centring,
    /// Row-major values, y slowest: `(ny, nx)` for cells, `(ny+1, nx+1)` for nodes,
    /// `(ny+1, nx+1, 3)` for node vectors (the components fastest).
    pub data: &'a [f64],
    /// What fills the cells where the field has no value, written as the dataset's
    /// attribute `fill` (e.g. `"NaN where vfrac_matrix < 1e-6"`); None: no fill.
    pub fill: Option<&'a str>,
}

/// One output snapshot: the fields at a model time.
#[derive(Clone, Debug)]
pub struct Snapshot<'a> {
    /// Snapshot number; names the group `/fields/NNNNNN` (zero-padded to 6 digits).
    pub index: usize,
    /// Model time in s.
    pub time: f64,
    /// Solver cycle number at which the snapshot was taken.
    pub cycle: u64,
    /// The fields to store.
    pub fields: Vec<FieldData<'a>>,
}

/// Time series of global diagnostics, one entry per sample (all series should
/// have the same length). Extensive quantities are per unit depth in z.
#[derive(Default, Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct DiagnosticsSeries {
    /// Cycle number of each sample (dimensionless).
    pub cycle: Vec<u64>,
    /// Model time in s.
    pub time: Vec<f64>,
    /// Time step in s.
    pub dt: Vec<f64>,
    /// Total mass in kg/m.
    pub mass: Vec<f64>,
    /// Total x momentum in kg/s (kg m/s per m of depth).
    pub momentum_x: Vec<f64>,
    /// Total y momentum in kg/s (kg m/s per m of depth).
    pub momentum_y: Vec<f64>,
    /// Total internal energy in J/m.
    pub internal_energy: Vec<f64>,
    /// Total kinetic energy in J/m.
    pub kinetic_energy: Vec<f64>,
    /// Internal + kinetic energy in J/m.
    pub total_energy: Vec<f64>,
    /// Cumulative kinetic energy lost in the remap in J/m.
    pub remap_kinetic_energy_loss: Vec<f64>,
}

/// Units of each diagnostics series, in the order written (`None` = no units
/// attribute, for the dimensionless cycle count).
pub const DIAGNOSTICS_UNITS: [(&str, Option<&str>); 10] = [
    ("cycle", None),
    ("time", Some("s")),
    ("dt", Some("s")),
    ("mass", Some("kg/m")),
    ("momentum_x", Some("kg/s")),
    ("momentum_y", Some("kg/s")),
    ("internal_energy", Some("J/m")),
    ("kinetic_energy", Some("J/m")),
    ("total_energy", Some("J/m")),
    ("remap_kinetic_energy_loss", Some("J/m")),
];

impl DiagnosticsSeries {
    /// The floating-point series (everything but `cycle`) as
    /// `(dataset name, values, units)`, in the order of [`DIAGNOSTICS_UNITS`].
    fn f64_series(&self) -> [(&'static str, &[f64], &'static str); 9] {
        [
            ("time", &self.time, "s"),
            ("dt", &self.dt, "s"),
            ("mass", &self.mass, "kg/m"),
            ("momentum_x", &self.momentum_x, "kg/s"),
            ("momentum_y", &self.momentum_y, "kg/s"),
            ("internal_energy", &self.internal_energy, "J/m"),
            ("kinetic_energy", &self.kinetic_energy, "J/m"),
            ("total_energy", &self.total_energy, "J/m"),
            ("remap_kinetic_energy_loss", &self.remap_kinetic_energy_loss, "J/m"),
        ]
    }

    /// True when every series of `self` starts with the corresponding series of
    /// `old` (bit-for-bit), i.e. `self` only appends samples to `old`.
    fn extends(&self, old: &DiagnosticsSeries) -> bool {
        let prefix_f64 = |new: &[f64], old: &[f64]| new.len() >= old.len() && new.iter().zip(old).all(|(a, b)| a.to_bits() == b.to_bits());
        self.cycle.starts_with(&old.cycle) && self.f64_series().iter().zip(old.f64_series().iter()).all(|(n, o)| prefix_f64(n.1, o.1))
    }
}

/// End-of-run figures, stored as root attributes by [`RunWriter::finish`] and
/// [`RunWriter::abort`].
#[derive(Clone, Debug, Default)]
pub struct RunSummary {
    /// Number of cycles completed.
    pub cycles: u64,
    /// Model time reached, in s.
    pub model_time: f64,
    /// Wall-clock duration of the run, in s.
    pub wall_seconds: f64,
    /// Throughput: cells times cycles per wall-clock second (the cells a cycle
    /// skipped as quiet included: what an update of the whole grid would do).
    pub cell_updates_per_second: f64,
    /// Share of those cell-updates skipped as quiet (`numerics.skip_quiescent`),
    /// since the run (or its last restart) began.
    pub skipped_share: f64,
    /// Relative change of total mass over the run (dimensionless).
    pub mass_drift: f64,
    /// Relative change of total energy over the run (dimensionless).
    pub energy_drift: f64,
    /// Change of total (x, y) momentum over the run, normalised as the solver
    /// reports it (dimensionless).
    pub momentum_drift: [f64; 2],
    /// Number of worker threads used.
    pub threads: usize,
    /// Lookups outside tabular EOS ranges (clamped and counted), over all tables.
    pub eos_clamps: u64,
    /// Tension failures (void insertions) over the run.
    pub void_insertions: u64,
    /// Wall time per kind of stage that ran, since the run (or its last restart)
    /// began: (stage name, times entered, seconds), in the solver's stage order.
    pub stage_times: Vec<(String, u64, f64)>,
}

/// Errors of the run-file writers. Every message names the file and what failed.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The final output file already exists and `force` was not given.
    #[error("output file {} exists (use --force to overwrite)", .path.display())]
    Exists {
        /// The existing file.
        path: PathBuf,
    },
    /// A `.partial` file, left by an interrupted run, is in the way.
    #[error(
        "partial output file {} exists, left by an interrupted or running run (use --force to overwrite)",
        .path.display()
    )]
    PartialExists {
        /// The existing `.partial` file.
        path: PathBuf,
    },
    /// The output path cannot be used (no file name, or it would collide with
    /// the XDMF file written beside it).
    #[error("output file {}: {reason}", .path.display())]
    InvalidPath {
        /// The requested output path.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The grid node coordinates are unusable.
    #[error("output file {}: invalid grid: {reason}", .path.display())]
    InvalidGrid {
        /// The file being written.
        path: PathBuf,
        /// What is wrong with the grid.
        reason: String,
    },
    /// A snapshot's fields do not fit the grid or repeat a name or index.
    #[error("output file {}: snapshot {index}: {reason}", .path.display())]
    InvalidSnapshot {
        /// The file being written.
        path: PathBuf,
        /// The offending snapshot index.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The HDF5 library failed.
    #[error("output file {}: {action}: {source}", .path.display())]
    Hdf5 {
        /// The file being written.
        path: PathBuf,
        /// What was being done, e.g. "writing snapshot 3".
        action: String,
        /// The library's error.
        source: hdf5_pure::Error,
    },
    /// A file-system operation failed.
    #[error("output file {}: {action}: {source}", .path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What was being done, e.g. "renaming to run.h5".
        action: String,
        /// The OS error.
        source: std::io::Error,
    },
}

/// Writes one run file incrementally: [`create`](Self::create), any number of
/// [`write_snapshot`](Self::write_snapshot) calls, then exactly one of
/// [`finish`](Self::finish) or [`abort`](Self::abort).
///
/// The HDF5 file is only open during a call, so it is always valid on disk and
/// may be read (e.g. by h5py or ParaView) while the run goes on. After every
/// snapshot the XDMF descriptor beside it is refreshed too, so an in-progress
/// or crashed run can be viewed.
#[derive(Debug)]
pub struct RunWriter {
    final_path: PathBuf,
    partial_path: PathBuf,
    xmf_path: PathBuf,
    x_nodes: Vec<f64>,
    y_nodes: Vec<f64>,
    deflate: Option<u32>,
    snapshots: Vec<SnapshotEntry>,
    /// The units of every field written, by name, for the XDMF descriptor.
    units: BTreeMap<String, String>,
    /// The tracer samples written so far, for the tracer XDMF descriptor (None
    /// without tracers).
    tracers: Option<TracerEntries>,
    /// The diagnostics series as last committed to the file.
    diag_written: DiagnosticsSeries,
}

impl RunWriter {
    /// Creates `<final>.partial` (e.g. `run.h5.partial`) holding the root
    /// attributes, `/grid`, and empty `/fields` and `/diagnostics` groups.
    ///
    /// `x_nodes`, `y_nodes` are the node coordinates in m (strictly increasing,
    /// at least 2 each). Refuses with [`OutputError::Exists`] if `final_path`
    /// exists, and with [`OutputError::PartialExists`] if the `.partial` file
    /// exists, unless `force`, in which case both (and any old XDMF file) are
    /// removed/overwritten.
    pub fn create(final_path: &Path, prov: &Provenance, x_nodes: &[f64], y_nodes: &[f64], force: bool) -> Result<Self, OutputError> {
        let final_path = final_path.to_path_buf();
        let file_name = final_path
            .file_name()
            .ok_or_else(|| OutputError::InvalidPath { path: final_path.clone(), reason: "the path has no file name".into() })?
            .to_os_string();
        let mut partial_name = file_name.clone();
        partial_name.push(".partial");
        let partial_path = final_path.with_file_name(partial_name);
        let xmf_path = xmf_path_for(&final_path);
        if xmf_path == final_path {
            return Err(OutputError::InvalidPath {
                path: final_path,
                reason: "the XDMF descriptor written beside the run file would have the same name; use a .h5 extension".into(),
            });
        }
        validate_nodes(&final_path, "x", x_nodes)?;
        validate_nodes(&final_path, "y", y_nodes)?;

        for (path, partial) in [(&final_path, false), (&partial_path, true)] {
            if path.exists() {
                if !force {
                    return Err(if partial { OutputError::PartialExists { path: path.clone() } } else { OutputError::Exists { path: path.clone() } });
                }
                std::fs::remove_file(path).map_err(|source| OutputError::Io {
                    path: path.clone(),
                    action: "removing the existing file (--force)".into(),
                    source,
                })?;
            }
        }
        for xmf in [&xmf_path, &tracer_xmf_path_for(&final_path)] {
            if force && xmf.exists() {
                std::fs::remove_file(xmf).map_err(|source| OutputError::Io {
                    path: xmf.clone(),
                    action: "removing the existing XDMF file (--force)".into(),
                    source,
                })?;
            }
        }

        let mut b = FileBuilder::new();
        b.set_attr("mesoshock_version", text(&prov.version));
        b.set_attr("command_line", text(&prov.command_line));
        b.set_attr("scene_path", text(&prov.scene_path));
        b.set_attr("config", text(&prov.scene_text));
        if let Some(seed) = prov.seed {
            b.set_attr("seed", AttrValue::U64(seed));
        }
        b.set_attr("units", text(UNITS_DESCRIPTION));
        b.set_attr("complete", AttrValue::I64(0));

        let centres = |n: &[f64]| n.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect::<Vec<_>>();
        let x_cells = centres(x_nodes);
        let y_cells = centres(y_nodes);
        let mut grid = b.create_group("grid");
        for (name, values) in [("x_nodes", x_nodes), ("y_nodes", y_nodes), ("x_cells", &x_cells[..]), ("y_cells", &y_cells[..])] {
            grid.create_dataset(name).with_f64_data(values).with_shape(&[values.len() as u64]).set_attr("units", AttrValue::VarLenString("m".into()));
        }
        b.add_group(grid.finish());
        let fields = b.create_group("fields");
        b.add_group(fields.finish());
        let mut diagnostics = b.create_group("diagnostics");
        let empty = DiagnosticsSeries::default();
        diagnostics.create_dataset("cycle").with_u64_data(&[]).with_shape(&[0]).with_maxshape(&[MaxExtent::Unlimited]).with_chunks(&[DIAG_CHUNK]);
        for (name, values, unit) in empty.f64_series() {
            diag_dataset(diagnostics.create_dataset(name), values, unit);
        }
        b.add_group(diagnostics.finish());
        b.write(&partial_path).map_err(|source| OutputError::Hdf5 { path: partial_path.clone(), action: "creating the file".into(), source })?;

        Ok(RunWriter {
            final_path,
            partial_path,
            xmf_path,
            x_nodes: x_nodes.to_vec(),
            y_nodes: y_nodes.to_vec(),
            deflate: Some(DEFAULT_DEFLATE_LEVEL),
            snapshots: Vec::new(),
            units: BTreeMap::new(),
            tracers: None,
            diag_written: DiagnosticsSeries::default(),
        })
    }

    /// Sets the deflate level (0-9) used for later field datasets, or `None`
    /// for uncompressed contiguous storage (fastest to write and read).
    pub fn set_compression(&mut self, deflate_level: Option<u32>) {
        self.deflate = deflate_level.map(|l| l.min(9));
    }

    /// Number of cells along x (`x_nodes.len() - 1`).
    pub fn nx(&self) -> usize {
        self.x_nodes.len() - 1
    }

    /// Number of cells along y (`y_nodes.len() - 1`).
    pub fn ny(&self) -> usize {
        self.y_nodes.len() - 1
    }

    /// Appends group `/fields/NNNNNN` (6 digits, = `snap.index`) with attrs
    /// `time` (s) and `cycle`, and one f64 dataset per field, shape `(ny, nx)`,
    /// `(ny+1, nx+1)` or `(ny+1, nx+1, 3)` by centring, each with attrs `units` and `centring`
    /// (`"cell"` | `"node"`), chunked by row blocks and deflate-compressed.
    /// Stores the full series `diag` in `/diagnostics` (appending the new
    /// samples when `diag` extends what was written before, replacing the
    /// group otherwise), leaves the root
    /// attr `complete = 0`, commits and closes the file, then refreshes the
    /// XDMF descriptor (pointing at the `.partial` file).
    pub fn write_snapshot(&mut self, snap: &Snapshot, diag: &DiagnosticsSeries) -> Result<(), OutputError> {
        self.validate_snapshot(snap)?;
        let (nx, ny) = (self.nx(), self.ny());
        let group = format!("fields/{:06}", snap.index);
        let deflate = self.deflate;
        let action = format!("writing snapshot {}", snap.index);
        self.edit(&action, |root| {
            root.create_group_with(&group, |g| {
                g.set_attr("time", AttrValue::F64(snap.time));
                g.set_attr("cycle", AttrValue::I64(to_i64(snap.cycle)));
            })?;
            for field in &snap.fields {
                let (rows, cols) = field.centring.shape(nx, ny);
                root.create_dataset(&format!("{group}/{}", field.name), |b| {
                    b.with_f64_data(field.data).with_shape(&field.centring.dims(nx, ny));
                    if let Some(level) = deflate {
                        let mut chunks = chunk_2d(rows, cols, MAX_CHUNK_ROWS).to_vec();
                        if field.centring.components() > 1 {
                            chunks.push(field.centring.components() as u64);
                        }
                        b.with_chunks(&chunks).with_shuffle().with_deflate(level);
                    }
                    b.set_attr("units", AttrValue::VarLenString(field.unit.to_string()))
                        .set_attr("centring", AttrValue::VarLenString(field.centring.as_str().into()));
                    if let Some(fill) = field.fill {
                        b.set_attr("fill", AttrValue::VarLenString(fill.to_string()));
                    }
                })?;
            }
            stage_diagnostics(root, &self.diag_written, diag)
        })?;
        self.diag_written.clone_from(diag);
        for f in &snap.fields {
            self.units.insert(f.name.to_string(), f.unit.to_string());
        }
        self.snapshots.push((snap.index, snap.time, snap.fields.iter().map(|f| (f.name.to_string(), f.centring)).collect()));
        self.write_xdmf_for(&self.partial_path)
    }

    /// Completes the run: stores the full series `diag` in `/diagnostics` (as
    /// [`write_snapshot`](Self::write_snapshot) does), sets root attrs
    /// `complete = 1` and the summary, commits, renames the `.partial` file to
    /// its final name, and writes the XDMF beside it. Returns the final path.
    pub fn finish(self, summary: &RunSummary, diag: &DiagnosticsSeries) -> Result<PathBuf, OutputError> {
        self.edit("finalising the run file", |root| {
            stage_diagnostics(root, &self.diag_written, diag)?;
            stage_summary(root, summary)?;
            root.set_attr("complete", AttrValue::I64(1))
        })?;
        std::fs::rename(&self.partial_path, &self.final_path).map_err(|source| OutputError::Io {
            path: self.partial_path.clone(),
            action: format!("renaming to {}", self.final_path.display()),
            source,
        })?;
        self.write_xdmf_for(&self.final_path)?;
        Ok(self.final_path)
    }

    /// Closes a failed or interrupted run: stores `diag` in `/diagnostics`, sets root
    /// attrs `complete = 0`, `incomplete_reason = reason` and the summary,
    /// commits, and leaves the file at its `.partial` name with the XDMF
    /// pointing at it. Returns the `.partial` path.
    pub fn abort(self, summary: &RunSummary, diag: &DiagnosticsSeries, reason: &str) -> Result<PathBuf, OutputError> {
        self.edit("recording the aborted run", |root| {
            stage_diagnostics(root, &self.diag_written, diag)?;
            stage_summary(root, summary)?;
            root.set_attr("complete", AttrValue::I64(0))?;
            root.set_attr("incomplete_reason", text(reason))
        })?;
        self.write_xdmf_for(&self.partial_path)?;
        Ok(self.partial_path)
    }

    /// Sets root attributes (`action` names the step in errors) and commits.
    pub fn set_root_attrs(&self, action: &str, attrs: &[(String, AttrValue)]) -> Result<(), OutputError> {
        self.edit(action, |root| {
            for (name, value) in attrs {
                root.set_attr(name, value.clone())?;
            }
            Ok(())
        })
    }

    /// The snapshots written so far (index, time, fields), as the XDMF lists them.
    pub fn snapshot_entries(&self) -> &[SnapshotEntry] {
        &self.snapshots
    }

    /// Reopens the `.partial` file of an interrupted run (beside `final_path`) to
    /// continue it from a checkpoint that had written `snapshots`: later snapshot
    /// groups are deleted, `incomplete_reason` is removed, and the diagnostics are
    /// treated as unknown, so the next write replaces them with the checkpoint's
    /// series. The caller trims the tracer streams.
    pub fn resume(final_path: &Path, x_nodes: &[f64], y_nodes: &[f64], snapshots: Vec<SnapshotEntry>) -> Result<Self, OutputError> {
        let file_name =
            final_path.file_name().ok_or_else(|| OutputError::InvalidPath { path: final_path.to_path_buf(), reason: "the path has no file name".into() })?;
        let mut partial_name = file_name.to_os_string();
        partial_name.push(".partial");
        let partial_path = final_path.with_file_name(partial_name);
        if !partial_path.is_file() {
            return Err(OutputError::InvalidPath {
                path: partial_path,
                reason: "the run file to continue is not there (a restart continues the .partial file of the interrupted run)".into(),
            });
        }
        let mut w = RunWriter {
            final_path: final_path.to_path_buf(),
            xmf_path: xmf_path_for(final_path),
            partial_path,
            x_nodes: x_nodes.to_vec(),
            y_nodes: y_nodes.to_vec(),
            deflate: Some(DEFAULT_DEFLATE_LEVEL),
            snapshots,
            units: BTreeMap::new(),
            tracers: None,
            diag_written: DiagnosticsSeries::default(),
        };
        let keep: Vec<String> = w.snapshots.iter().map(|s| format!("{:06}", s.0)).collect();
        let mut units = BTreeMap::new();
        w.edit("dropping the records past the checkpoint", |root| {
            for name in root.group("fields")?.groups()? {
                if !keep.contains(&name) {
                    root.delete(&format!("fields/{name}"))?;
                }
            }
            if root.attrs()?.contains_key("incomplete_reason") {
                root.remove_attr("incomplete_reason")?;
            }
            // The units of the fields kept, for the XDMF descriptor.
            for (index, _, fields) in &w.snapshots {
                for (field, _) in fields {
                    if let Some(unit) = root.dataset(&format!("fields/{index:06}/{field}"))?.attrs()?.get("units").and_then(AttrValue::as_str) {
                        units.insert(field.clone(), unit.to_string());
                    }
                }
            }
            Ok(())
        })?;
        w.units = units;
        w.write_xdmf_for(&w.partial_path)?;
        Ok(w)
    }

    /// The `.partial` path the file lives at until [`finish`](Self::finish).
    pub fn partial_path(&self) -> &Path {
        &self.partial_path
    }

    /// The name the file gets once [`finish`](Self::finish) succeeds.
    pub fn final_path(&self) -> &Path {
        &self.final_path
    }

    /// The XDMF descriptor written beside the run file (final path with
    /// extension `.xmf`).
    pub fn xmf_path(&self) -> &Path {
        &self.xmf_path
    }

    /// Checks a snapshot against the grid before anything is written.
    fn validate_snapshot(&self, snap: &Snapshot) -> Result<(), OutputError> {
        let bad = |reason: String| OutputError::InvalidSnapshot { path: self.partial_path.clone(), index: snap.index, reason };
        if self.snapshots.iter().any(|s| s.0 == snap.index) {
            return Err(bad("this snapshot index was already written".into()));
        }
        let (nx, ny) = (self.nx(), self.ny());
        for (i, field) in snap.fields.iter().enumerate() {
            let name = field.name;
            if name.is_empty() || name == "." || name == ".." || name.contains('/') {
                return Err(bad(format!("invalid field name {name:?}")));
            }
            if snap.fields[..i].iter().any(|f| f.name == name) {
                return Err(bad(format!("field {name:?} given twice")));
            }
            let (rows, cols) = field.centring.shape(nx, ny);
            let c = field.centring.components();
            if field.data.len() != rows * cols * c {
                let times_c = if c > 1 { format!(" x {c}") } else { String::new() };
                return Err(bad(format!(
                    "field {name:?} ({}-centred) has {} values, expected {rows} x {cols}{times_c} = {}",
                    field.centring.as_str(),
                    field.data.len(),
                    rows * cols * c
                )));
            }
        }
        Ok(())
    }

    /// Opens the `.partial` file for editing, stages `stage` on its root,
    /// commits and closes it. The file is held open only for this call.
    pub(crate) fn edit(&self, action: &str, stage: impl FnOnce(&Group) -> Result<(), hdf5_pure::Error>) -> Result<(), OutputError> {
        let err = |source| OutputError::Hdf5 { path: self.partial_path.clone(), action: action.to_string(), source };
        let file = open_for_edit(&self.partial_path).map_err(err)?;
        {
            let root = file.root();
            stage(&root).map_err(err)?;
        }
        file.commit().map_err(err)?;
        file.close().map_err(err)
    }

    /// Writes the XDMF descriptors for the snapshots and tracer samples so far,
    /// referencing `h5_path` by its base name: the fields' `.xmf` always, the
    /// tracers' `.xmf2` once a tracer sample is written.
    fn write_xdmf_for(&self, h5_path: &Path) -> Result<(), OutputError> {
        let h5_name = h5_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| OutputError::Io { path, action: "writing the XDMF descriptor".into(), source }
        };
        write_xdmf(&self.xmf_path, &h5_name, &self.x_nodes, &self.y_nodes, &self.snapshots, &self.units).map_err(io(&self.xmf_path))?;
        if let Some(t) = self.tracers.as_ref().filter(|t| !t.times.is_empty()) {
            let path = tracer_xmf_path_for(&self.final_path);
            write_tracer_xdmf(&path, &h5_name, t).map_err(io(&path))?;
        }
        Ok(())
    }

    /// Rewrites the XDMF descriptors, pointing at the `.partial` file (after the
    /// tracer records changed).
    pub(crate) fn refresh_xdmf(&self) -> Result<(), OutputError> {
        self.write_xdmf_for(&self.partial_path)
    }

    /// The tracer samples as the tracer XDMF descriptor lists them (set by
    /// `output::tracers`).
    pub(crate) fn tracer_entries_mut(&mut self) -> &mut Option<TracerEntries> {
        &mut self.tracers
    }

    /// The tracer samples written so far, if the run has tracers.
    pub fn tracer_entries(&self) -> Option<&TracerEntries> {
        self.tracers.as_ref()
    }
}

/// The XDMF path written beside a run file: `run.h5` -> `run.xmf`.
pub fn xmf_path_for(final_path: &Path) -> PathBuf {
    final_path.with_extension("xmf")
}

/// The tracer XDMF path written beside a run file with tracers: `run.h5` ->
/// `run_tracers.xmf2` (an extension only ParaView's XDMF 2 reader claims; see
/// `output::xdmf`).
pub fn tracer_xmf_path_for(final_path: &Path) -> PathBuf {
    let stem = final_path.file_stem().map(|s| s.to_os_string()).unwrap_or_default();
    let mut name = stem;
    name.push("_tracers.xmf2");
    final_path.with_file_name(name)
}

/// Opens `path` for in-place editing. The exclusive advisory lock is taken when
/// possible; if another process holds a lock (typically a reader such as h5py
/// with the file open), the edit proceeds without it: this run is the file's
/// only writer, and hdf5-pure's commits leave the previous state intact for
/// readers until the superblock is repointed.
fn open_for_edit(path: &Path) -> Result<File, hdf5_pure::Error> {
    match File::open_rw(path) {
        Err(hdf5_pure::Error::FileLocked(_)) => File::open_rw_with_options(path, FileAccessProperties::new().with_locking(FileLocking::Disabled)),
        other => other,
    }
}

/// Stages writing the full series `diag` to `/diagnostics`, given that the
/// file holds `written`. The usual case, `diag` extending `written`, appends
/// only the new samples to the chunked, unlimited datasets, so the cost per
/// call is proportional to the new samples and no dead copies pile up in the
/// file; otherwise the whole group is replaced.
fn stage_diagnostics(root: &Group, written: &DiagnosticsSeries, diag: &DiagnosticsSeries) -> Result<(), hdf5_pure::Error> {
    // Append only onto what the file is known to hold: the in-memory record
    // must be a prefix of `diag` and match the datasets' current lengths.
    let stored_len = |name: &str| -> Option<usize> {
        let shape = root.dataset(&format!("diagnostics/{name}")).ok()?.shape().ok()?;
        (shape.len() == 1).then(|| shape[0] as usize)
    };
    let in_sync = stored_len("cycle") == Some(written.cycle.len()) && written.f64_series().iter().all(|(name, old, _)| stored_len(name) == Some(old.len()));
    if in_sync && diag.extends(written) {
        let tail = &diag.cycle[written.cycle.len()..];
        if !tail.is_empty() {
            root.dataset("diagnostics/cycle")?.append_staged(|a| {
                a.append(tail);
            })?;
        }
        for ((name, new, _), (_, old, _)) in diag.f64_series().into_iter().zip(written.f64_series()) {
            let tail = &new[old.len()..];
            if !tail.is_empty() {
                root.dataset(&format!("diagnostics/{name}"))?.append_staged(|a| {
                    a.append(tail);
                })?;
            }
        }
        return Ok(());
    }
    root.delete("diagnostics")?;
    root.create_group("diagnostics")?;
    root.create_dataset("diagnostics/cycle", |b| {
        b.with_u64_data(&diag.cycle).with_shape(&[diag.cycle.len() as u64]).with_maxshape(&[MaxExtent::Unlimited]).with_chunks(&[DIAG_CHUNK]);
    })?;
    for (name, values, unit) in diag.f64_series() {
        root.create_dataset(&format!("diagnostics/{name}"), |b| {
            diag_dataset(b, values, unit);
        })?;
    }
    Ok(())
}

/// Configures a 1-D, chunked, unlimited f64 diagnostics dataset holding
/// `values`, with attribute `units`.
fn diag_dataset(b: &mut DatasetBuilder, values: &[f64], unit: &str) {
    b.with_f64_data(values)
        .with_shape(&[values.len() as u64])
        .with_maxshape(&[MaxExtent::Unlimited])
        .with_chunks(&[DIAG_CHUNK])
        .set_attr("units", AttrValue::VarLenString(unit.to_string()));
}

/// Stages the run-summary root attributes.
fn stage_summary(root: &Group, s: &RunSummary) -> Result<(), hdf5_pure::Error> {
    root.set_attr("cycles", AttrValue::I64(to_i64(s.cycles)))?;
    root.set_attr("model_time", AttrValue::F64(s.model_time))?;
    root.set_attr("wall_seconds", AttrValue::F64(s.wall_seconds))?;
    root.set_attr("cell_updates_per_second", AttrValue::F64(s.cell_updates_per_second))?;
    root.set_attr("skipped_share", AttrValue::F64(s.skipped_share))?;
    root.set_attr("mass_drift", AttrValue::F64(s.mass_drift))?;
    root.set_attr("energy_drift", AttrValue::F64(s.energy_drift))?;
    root.set_attr("momentum_drift", AttrValue::F64Array(s.momentum_drift.to_vec()))?;
    root.set_attr("eos_clamps", AttrValue::I64(to_i64(s.eos_clamps)))?;
    root.set_attr("void_insertions", AttrValue::I64(to_i64(s.void_insertions)))?;
    root.set_attr("stage_names", AttrValue::VarLenStringArray(s.stage_times.iter().map(|t| t.0.clone()).collect()))?;
    root.set_attr("stage_calls", AttrValue::I64Array(s.stage_times.iter().map(|t| to_i64(t.1)).collect()))?;
    root.set_attr("stage_seconds", AttrValue::F64Array(s.stage_times.iter().map(|t| t.2).collect()))?;
    root.set_attr("threads", AttrValue::I64(to_i64(s.threads as u64)))
}

/// A text attribute: variable-length UTF-8, which h5py reads back as `str`
/// and which has no size limit (long scene files go to dense storage).
fn text(s: &str) -> AttrValue {
    AttrValue::VarLenString(s.to_string())
}

/// Saturating `u64` -> `i64` for integer attributes.
fn to_i64(v: u64) -> i64 {
    i64::try_from(v).unwrap_or(i64::MAX)
}

/// Node coordinates must be finite, strictly increasing, and at least 2.
fn validate_nodes(path: &Path, axis: &str, nodes: &[f64]) -> Result<(), OutputError> {
    let bad = |reason: String| OutputError::InvalidGrid { path: path.to_path_buf(), reason };
    if nodes.len() < 2 {
        return Err(bad(format!("{axis}_nodes has {} entries, need at least 2", nodes.len())));
    }
    if nodes.iter().any(|v| !v.is_finite()) {
        return Err(bad(format!("{axis}_nodes contains a non-finite value")));
    }
    if nodes.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad(format!("{axis}_nodes is not strictly increasing")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const NX: usize = 3;
    const NY: usize = 2;

    fn nodes() -> (Vec<f64>, Vec<f64>) {
        // dx = 1 mm, dy = 1 mm, origin (0, -1 mm).
        let x = (0..=NX).map(|i| i as f64 * 1e-3).collect();
        let y = (0..=NY).map(|j| -1e-3 + j as f64 * 1e-3).collect();
        (x, y)
    }

    fn prov() -> Provenance {
        Provenance {
            version: "0.1.0".into(),
            command_line: "mesoshock run scene.toml -o run.h5".into(),
            scene_path: "scene.toml".into(),
            scene_text: "[grid]\nnx = 3\nny = 2\n".into(),
            seed: Some(42),
        }
    }

    /// Cell values `base + 10 j + i`, node values `-(base + 10 j + i)`.
    fn cell(base: f64) -> Vec<f64> {
        (0..NY).flat_map(|j| (0..NX).map(move |i| base + 10.0 * j as f64 + i as f64)).collect()
    }
    fn node(base: f64) -> Vec<f64> {
        (0..=NY).flat_map(|j| (0..=NX).map(move |i| -(base + 10.0 * j as f64 + i as f64))).collect()
    }

    fn diag_upto(n: usize) -> DiagnosticsSeries {
        let f = |k: f64| (0..n).map(|i| k + i as f64).collect::<Vec<_>>();
        DiagnosticsSeries {
            cycle: (0..n as u64).map(|i| 10 * i).collect(),
            time: (0..n).map(|i| i as f64 * 1e-7).collect(),
            dt: vec![1e-8; n],
            mass: f(1.0),
            momentum_x: f(2.0),
            momentum_y: f(3.0),
            internal_energy: f(4.0),
            kinetic_energy: f(5.0),
            total_energy: f(9.0),
            remap_kinetic_energy_loss: f(0.0),
        }
    }

    fn write_snap(w: &mut RunWriter, index: usize, d: &DiagnosticsSeries) {
        let rho = cell(index as f64 * 100.0);
        let p = cell(index as f64 * 100.0 + 0.5);
        let vx = node(index as f64 * 100.0);
        let snap = Snapshot {
            index,
            time: index as f64 * 1e-6,
            cycle: index as u64 * 50,
            fields: vec![
                FieldData { name: "density", unit: "kg/m^3", centring: Centring::Cell, data: &rho, fill: None },
                FieldData { name: "pressure", unit: "Pa", centring: Centring::Cell, data: &p, fill: Some("NaN where vfrac_x < 1e-6") },
                FieldData { name: "vx", unit: "m/s", centring: Centring::Node, data: &vx, fill: None },
            ],
        };
        w.write_snapshot(&snap, d).unwrap();
    }

    fn summary() -> RunSummary {
        RunSummary {
            cycles: 100,
            model_time: 2e-6,
            wall_seconds: 1.5,
            cell_updates_per_second: 400.0,
            skipped_share: 0.25,
            mass_drift: 1e-15,
            energy_drift: -2e-12,
            momentum_drift: [3e-14, -4e-14],
            threads: 2,
            eos_clamps: 3,
            void_insertions: 0,
            stage_times: vec![("eos".into(), 100, 0.25), ("tracers".into(), 100, 0.5)],
        }
    }

    fn attr_str(a: &std::collections::HashMap<String, AttrValue>, k: &str) -> String {
        a.get(k).and_then(AttrValue::as_str).unwrap_or_else(|| panic!("attr {k}: {:?}", a.get(k))).to_string()
    }

    /// A run still going has no final tracer table: the reader says so, and why.
    #[test]
    fn a_run_still_going_is_refused_by_the_tracer_reader_with_the_reason() {
        let dir = tempfile::tempdir().unwrap();
        let final_path = dir.path().join("run.h5");
        let (x, y) = nodes();
        let mut w = RunWriter::create(&final_path, &prov(), &x, &y, false).unwrap();
        write_snap(&mut w, 0, &diag_upto(1));
        let f = crate::output::read::RunFile::open(&dir.path().join("run.h5.partial")).unwrap();
        assert!(!f.complete());
        let e = f.tracers().unwrap_err();
        assert!(e.contains("run.h5.partial") && e.contains("has not ended") && e.contains("--stop-at"), "{e}");
    }

    #[test]
    fn finished_run_reads_back() {
        let dir = tempfile::tempdir().unwrap();
        let final_path = dir.path().join("run.h5");
        let (x, y) = nodes();
        let mut w = RunWriter::create(&final_path, &prov(), &x, &y, false).unwrap();
        assert_eq!(w.partial_path(), dir.path().join("run.h5.partial"));
        assert!(w.partial_path().exists());
        write_snap(&mut w, 0, &diag_upto(1));
        // Readable between calls, and still marked incomplete.
        {
            let f = File::open(w.partial_path()).unwrap();
            assert_eq!(f.root().attrs().unwrap()["complete"], AttrValue::I64(0));
            assert_eq!(f.dataset("fields/000000/density").unwrap().read_f64().unwrap(), cell(0.0));
        }
        write_snap(&mut w, 1, &diag_upto(2));
        let out = w.finish(&summary(), &diag_upto(3)).unwrap();
        assert_eq!(out, final_path);
        assert!(final_path.exists());
        assert!(!dir.path().join("run.h5.partial").exists());

        let f = File::open(&final_path).unwrap();
        let a = f.root().attrs().unwrap();
        assert_eq!(a["complete"], AttrValue::I64(1));
        assert_eq!(a["cycles"], AttrValue::I64(100));
        assert_eq!(a["threads"], AttrValue::I64(2));
        assert_eq!(a["seed"], AttrValue::U64(42));
        assert_eq!(a["wall_seconds"], AttrValue::F64(1.5));
        assert_eq!(a["model_time"], AttrValue::F64(2e-6));
        assert_eq!(a["cell_updates_per_second"], AttrValue::F64(400.0));
        assert_eq!(a["mass_drift"], AttrValue::F64(1e-15));
        assert_eq!(a["energy_drift"], AttrValue::F64(-2e-12));
        assert_eq!(a["momentum_drift"], AttrValue::F64Array(vec![3e-14, -4e-14]));
        assert_eq!(a["stage_names"], AttrValue::VarLenStringArray(vec!["eos".into(), "tracers".into()]));
        assert_eq!(a["stage_calls"], AttrValue::I64Array(vec![100, 100]));
        assert_eq!(a["stage_seconds"], AttrValue::F64Array(vec![0.25, 0.5]));
        assert_eq!(attr_str(&a, "config"), "[grid]\nnx = 3\nny = 2\n");
        assert_eq!(attr_str(&a, "mesoshock_version"), "0.1.0");
        assert_eq!(attr_str(&a, "scene_path"), "scene.toml");
        assert_eq!(attr_str(&a, "command_line"), "mesoshock run scene.toml -o run.h5");
        assert_eq!(attr_str(&a, "units"), UNITS_DESCRIPTION);
        assert!(!a.contains_key("incomplete_reason"));

        // Grid.
        assert_eq!(f.dataset("grid/x_nodes").unwrap().read_f64().unwrap(), x);
        assert_eq!(f.dataset("grid/y_nodes").unwrap().read_f64().unwrap(), y);
        let xc = f.dataset("grid/x_cells").unwrap().read_f64().unwrap();
        assert_eq!(xc.len(), NX);
        assert!((xc[0] - 0.5e-3).abs() < 1e-15);
        let yc = f.dataset("grid/y_cells").unwrap().read_f64().unwrap();
        assert!((yc[1] - 0.5e-3).abs() < 1e-15);
        let gx = f.dataset("grid/x_nodes").unwrap().attrs().unwrap();
        assert_eq!(attr_str(&gx, "units"), "m");

        // Fields.
        let mut groups = f.group("fields").unwrap().groups().unwrap();
        groups.sort();
        assert_eq!(groups, ["000000", "000001"]);
        for s in 0..2usize {
            let g = f.group(&format!("fields/{s:06}")).unwrap();
            let ga = g.attrs().unwrap();
            assert_eq!(ga["time"], AttrValue::F64(s as f64 * 1e-6));
            assert_eq!(ga["cycle"], AttrValue::I64(s as i64 * 50));
            let rho = f.dataset(&format!("fields/{s:06}/density")).unwrap();
            assert_eq!(rho.shape().unwrap(), [NY as u64, NX as u64]);
            assert_eq!(rho.read_f64().unwrap(), cell(s as f64 * 100.0));
            assert!(rho.is_chunked());
            let ra = rho.attrs().unwrap();
            assert_eq!(attr_str(&ra, "units"), "kg/m^3");
            assert_eq!(attr_str(&ra, "centring"), "cell");
            // Variable-length UTF-8, which h5py reads as str (fixed-length reads as bytes).
            assert!(matches!(ra["units"], AttrValue::VarLenString(_)) && matches!(ra["centring"], AttrValue::VarLenString(_)), "{ra:?}");
            let vx = f.dataset(&format!("fields/{s:06}/vx")).unwrap();
            assert_eq!(vx.shape().unwrap(), [NY as u64 + 1, NX as u64 + 1]);
            assert_eq!(vx.read_f64().unwrap(), node(s as f64 * 100.0));
            assert_eq!(attr_str(&vx.attrs().unwrap(), "centring"), "node");
            let p = f.dataset(&format!("fields/{s:06}/pressure")).unwrap();
            assert_eq!(p.read_f64().unwrap(), cell(s as f64 * 100.0 + 0.5));
            assert_eq!(attr_str(&p.attrs().unwrap(), "units"), "Pa");
            assert_eq!(attr_str(&p.attrs().unwrap(), "fill"), "NaN where vfrac_x < 1e-6");
            assert!(!rho.attrs().unwrap().contains_key("fill"));
        }

        // Diagnostics: the series passed to finish, with units.
        let d = diag_upto(3);
        assert_eq!(f.dataset("diagnostics/cycle").unwrap().read_u64().unwrap(), d.cycle);
        assert!(!f.dataset("diagnostics/cycle").unwrap().attrs().unwrap().contains_key("units"));
        assert_eq!(f.dataset("diagnostics/time").unwrap().read_f64().unwrap(), d.time);
        assert_eq!(f.dataset("diagnostics/total_energy").unwrap().read_f64().unwrap(), d.total_energy);
        for (name, unit) in DIAGNOSTICS_UNITS {
            let ds = f.dataset(&format!("diagnostics/{name}")).unwrap();
            assert_eq!(ds.shape().unwrap(), [3]);
            if let Some(unit) = unit {
                assert_eq!(attr_str(&ds.attrs().unwrap(), "units"), unit, "{name}");
            }
        }

        // XDMF beside it, pointing at the final file by base name.
        let xmf = std::fs::read_to_string(dir.path().join("run.xmf")).unwrap();
        assert!(xmf.contains("run.h5:/fields/000001/density"));
        assert!(!xmf.contains(".partial"));
        assert!(xmf.contains("TopologyType=\"2DRectMesh\" Dimensions=\"3 4\""));
        assert!(xmf.contains("<Information Name=\"units\" Value=\"kg/m^3\"/>"));
    }

    #[test]
    fn abort_leaves_readable_partial_file() {
        let dir = tempfile::tempdir().unwrap();
        let final_path = dir.path().join("run.h5");
        let (x, y) = nodes();
        let mut w = RunWriter::create(&final_path, &prov(), &x, &y, false).unwrap();
        write_snap(&mut w, 0, &diag_upto(1));
        let out = w.abort(&summary(), &diag_upto(2), "interrupted (SIGINT)").unwrap();
        assert_eq!(out, dir.path().join("run.h5.partial"));
        assert!(!final_path.exists());

        let f = File::open(&out).unwrap();
        let a = f.root().attrs().unwrap();
        assert_eq!(a["complete"], AttrValue::I64(0));
        assert_eq!(attr_str(&a, "incomplete_reason"), "interrupted (SIGINT)");
        assert_eq!(a["cycles"], AttrValue::I64(100));
        assert_eq!(f.dataset("fields/000000/density").unwrap().read_f64().unwrap(), cell(0.0));
        assert_eq!(f.dataset("fields/000000/vx").unwrap().read_f64().unwrap(), node(0.0));
        assert_eq!(f.dataset("diagnostics/mass").unwrap().read_f64().unwrap(), diag_upto(2).mass);
        let xmf = std::fs::read_to_string(dir.path().join("run.xmf")).unwrap();
        assert!(xmf.contains("run.h5.partial:/fields/000000/density"));
    }

    #[test]
    fn abort_before_any_snapshot_has_empty_diagnostics() {
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = nodes();
        let w = RunWriter::create(&dir.path().join("r.h5"), &Provenance::default(), &x, &y, false).unwrap();
        let out = w.abort(&RunSummary::default(), &DiagnosticsSeries::default(), "").unwrap();
        let f = File::open(&out).unwrap();
        let a = f.root().attrs().unwrap();
        assert_eq!(a["complete"], AttrValue::I64(0));
        assert!(!a.contains_key("seed"));
        assert_eq!(f.dataset("diagnostics/time").unwrap().shape().unwrap(), [0]);
        assert!(f.group("fields").unwrap().groups().unwrap().is_empty());
    }

    #[test]
    fn existing_output_is_refused_without_force() {
        let dir = tempfile::tempdir().unwrap();
        let final_path = dir.path().join("out.h5");
        std::fs::write(&final_path, b"old").unwrap();
        let (x, y) = nodes();
        let err = RunWriter::create(&final_path, &prov(), &x, &y, false).unwrap_err();
        assert!(matches!(err, OutputError::Exists { .. }));
        let msg = err.to_string();
        assert!(msg.contains("out.h5 exists (use --force to overwrite)"), "{msg}");
        assert_eq!(std::fs::read(&final_path).unwrap(), b"old");
        assert!(!dir.path().join("out.h5.partial").exists());

        // A stale .partial is refused too.
        std::fs::remove_file(&final_path).unwrap();
        std::fs::write(dir.path().join("out.h5.partial"), b"stale").unwrap();
        let err = RunWriter::create(&final_path, &prov(), &x, &y, false).unwrap_err();
        assert!(matches!(err, OutputError::PartialExists { .. }), "{err}");
        assert!(err.to_string().contains("out.h5.partial"));

        // With force both are replaced.
        std::fs::write(&final_path, b"old").unwrap();
        let w = RunWriter::create(&final_path, &prov(), &x, &y, true).unwrap();
        assert!(!final_path.exists());
        let out = w.finish(&summary(), &diag_upto(1)).unwrap();
        let f = File::open(&out).unwrap();
        assert_eq!(f.root().attrs().unwrap()["complete"], AttrValue::I64(1));
    }

    #[test]
    fn bad_input_is_rejected_with_context() {
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = nodes();
        let p = dir.path().join("g.h5");
        let err = RunWriter::create(&p, &prov(), &[0.0, 0.0, 1.0], &y, false).unwrap_err();
        assert!(matches!(err, OutputError::InvalidGrid { .. }), "{err}");
        assert!(err.to_string().contains("g.h5"));
        let err = RunWriter::create(&dir.path().join("g.xmf"), &prov(), &x, &y, false).unwrap_err();
        assert!(matches!(err, OutputError::InvalidPath { .. }), "{err}");

        let mut w = RunWriter::create(&p, &prov(), &x, &y, false).unwrap();
        let short = vec![0.0; NX * NY - 1];
        let snap = Snapshot {
            index: 0,
            time: 0.0,
            cycle: 0,
            fields: vec![FieldData { name: "density", unit: "kg/m^3", centring: Centring::Cell, data: &short, fill: None }],
        };
        let err = w.write_snapshot(&snap, &diag_upto(1)).unwrap_err();
        assert!(matches!(err, OutputError::InvalidSnapshot { index: 0, .. }), "{err}");
        assert!(err.to_string().contains("expected 2 x 3 = 6"), "{err}");
        write_snap(&mut w, 0, &diag_upto(1));
        // Index 0 again is refused before touching the file.
        let ok = cell(0.0);
        let snap = Snapshot {
            index: 0,
            time: 0.0,
            cycle: 0,
            fields: vec![FieldData { name: "density", unit: "kg/m^3", centring: Centring::Cell, data: &ok, fill: None }],
        };
        assert!(w.write_snapshot(&snap, &diag_upto(1)).is_err());
        // The file is still fine.
        let out = w.finish(&summary(), &diag_upto(1)).unwrap();
        let f = File::open(&out).unwrap();
        assert_eq!(f.group("fields").unwrap().groups().unwrap(), ["000000"]);
    }

    #[test]
    fn many_snapshots_and_uncompressed_storage() {
        // More than 8 links per group and 8 attributes on the root exercise
        // hdf5-pure's dense (fractal heap) storage paths.
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = nodes();
        let mut w = RunWriter::create(&dir.path().join("m.h5"), &prov(), &x, &y, false).unwrap();
        for i in 0..12 {
            if i == 6 {
                w.set_compression(None);
            }
            write_snap(&mut w, i, &diag_upto(i + 1));
        }
        let out = w.finish(&summary(), &diag_upto(12)).unwrap();
        let f = File::open(&out).unwrap();
        assert_eq!(f.group("fields").unwrap().groups().unwrap().len(), 12);
        let d = f.dataset("fields/000011/density").unwrap();
        assert!(!d.is_chunked());
        assert_eq!(d.read_f64().unwrap(), cell(1100.0));
        assert_eq!(f.dataset("fields/000005/vx").unwrap().read_f64().unwrap(), node(500.0));
        assert_eq!(f.dataset("diagnostics/dt").unwrap().read_f64().unwrap().len(), 12);
    }

    #[test]
    fn diagnostics_rewrites_do_not_bloat_the_file() {
        // Each write_snapshot stores the full series; appending only the new
        // samples keeps the file from accumulating dead copies of old ones.
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = nodes();
        let mut w = RunWriter::create(&dir.path().join("d.h5"), &prov(), &x, &y, false).unwrap();
        let samples_per_snapshot = 2000;
        for i in 0..10 {
            write_snap(&mut w, i, &diag_upto((i + 1) * samples_per_snapshot));
        }
        let live = 10 * samples_per_snapshot * 10 * 8; // 10 series of 8-byte values
        let size = std::fs::metadata(w.partial_path()).unwrap().len() as usize;
        // Without reuse the dead copies alone would be 4.5x the live series.
        assert!(size < 3 * live, "file {size} bytes for {live} bytes of diagnostics");
        let out = w.finish(&summary(), &diag_upto(10 * samples_per_snapshot)).unwrap();
        let f = File::open(&out).unwrap();
        assert_eq!(f.dataset("diagnostics/mass").unwrap().read_f64().unwrap(), diag_upto(10 * samples_per_snapshot).mass);
        assert_eq!(f.dataset("fields/000009/vx").unwrap().read_f64().unwrap(), node(900.0));
    }

    #[test]
    fn diagnostics_that_do_not_extend_are_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = nodes();
        let mut w = RunWriter::create(&dir.path().join("r.h5"), &prov(), &x, &y, false).unwrap();
        write_snap(&mut w, 0, &diag_upto(3));
        // Same length, one old value changed; then a shorter series.
        let mut changed = diag_upto(4);
        changed.mass[1] = -1.0;
        write_snap(&mut w, 1, &changed);
        let shorter = diag_upto(2);
        let out = w.finish(&summary(), &shorter).unwrap();
        let f = File::open(&out).unwrap();
        assert_eq!(f.dataset("diagnostics/mass").unwrap().read_f64().unwrap(), shorter.mass);
        assert_eq!(f.dataset("diagnostics/cycle").unwrap().read_u64().unwrap(), shorter.cycle);
        assert_eq!(attr_str(&f.dataset("diagnostics/mass").unwrap().attrs().unwrap(), "units"), "kg/m");
    }

    #[test]
    fn independent_reader_reads_our_files() {
        let dir = tempfile::tempdir().unwrap();
        let (x, y) = nodes();
        let mut w = RunWriter::create(&dir.path().join("x.h5"), &prov(), &x, &y, false).unwrap();
        write_snap(&mut w, 0, &diag_upto(1));
        write_snap(&mut w, 1, &diag_upto(2));
        let out = w.finish(&summary(), &diag_upto(2)).unwrap();

        let f = hdf5_reader::Hdf5File::open(&out).unwrap();
        // A chunked, shuffled, deflated 2-D field.
        let ds = f.dataset("/fields/000001/density").unwrap();
        assert_eq!(ds.shape(), [NY as u64, NX as u64]);
        let mut buf = vec![0.0f64; NX * NY];
        ds.read_into(&mut buf).unwrap();
        assert_eq!(buf, cell(100.0));
        let vx = f.dataset("/fields/000000/vx").unwrap();
        let mut buf = vec![0.0f64; (NX + 1) * (NY + 1)];
        vx.read_into(&mut buf).unwrap();
        assert_eq!(buf, node(0.0));
        assert_eq!(ds.attribute("units").unwrap().read_string().unwrap(), "kg/m^3");
        // Root attributes (dense storage: more than 8 of them).
        let root = f.root_group().unwrap();
        assert_eq!(root.attribute("complete").unwrap().read_scalar::<i64>().unwrap(), 1);
        assert_eq!(root.attribute("wall_seconds").unwrap().read_scalar::<f64>().unwrap(), 1.5);
        let g = f.group("/fields/000001").unwrap();
        assert_eq!(g.attribute("time").unwrap().read_scalar::<f64>().unwrap(), 1e-6);
        let t = f.dataset("/diagnostics/time").unwrap();
        let mut tb = vec![0.0f64; 2];
        t.read_into(&mut tb).unwrap();
        assert_eq!(tb, diag_upto(2).time);
    }

    #[test]
    fn output_error_is_send_sync() {
        fn check<T: Send + Sync + std::error::Error + 'static>() {}
        check::<OutputError>();
    }
}
