//! Checkpoints: the whole state of a run at the end of a cycle, so that `run
//! --restart FILE` continues it and reaches the same bits as a run that was never
//! stopped.
//!
//! # File layout (format version [`FORMAT_VERSION`])
//!
//! ```text
//! magic        8 bytes  "MSHCKPT\n"
//! header_len   u32 LE
//! header       postcard(Header): format version, crate version, scene and table
//!              hashes (SHA-256), cycle, model time
//! body         postcard(Body): the solver (every field it has, by serde derive, so
//!              a field added to the solver is carried without a list to keep up)
//!              and the run loop's progress (output schedule, diagnostics so far,
//!              the totals drifts are measured against, timings, samples written)
//! checksum     32 bytes, SHA-256 of everything before it
//! ```
//!
//! The equations of state are not stored: they come from the scene, and the header's
//! hashes make sure it is the same scene (after `--set` overrides and expansion of
//! mesoscale scenes) and the same tables. Written to `FILE.tmp` then renamed, so a
//! crash while writing leaves the previous checkpoint intact.

use crate::config::Scene;
use crate::eos::Eos;
use crate::hydro::{Solver, Totals};
use crate::output::hdf5::DiagnosticsSeries;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// First bytes of every checkpoint file.
pub const MAGIC: &[u8; 8] = b"MSHCKPT\n";
/// Layout version of the header and body; bumped on any incompatible change.
pub const FORMAT_VERSION: u32 = 5;
/// Largest header accepted when reading (the real one is about 100 bytes).
const MAX_HEADER: usize = 1 << 16;

/// What identifies a checkpoint and what it may be restarted with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub format_version: u32,
    /// `CARGO_PKG_VERSION` of the mesoshock that wrote it.
    pub crate_version: String,
    /// SHA-256 of the scene as parsed (overrides applied, mesoscale scenes expanded).
    pub scene_hash: [u8; 32],
    /// SHA-256 of every material's equation of state (table nodes bit for bit).
    pub tables_hash: [u8; 32],
    /// Cycles completed and model time (s) at the checkpoint.
    pub cycle: u64,
    pub time: f64,
}

/// The run loop's own state at a checkpoint: everything besides the solver that the
/// rest of the run and its output depend on.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RunProgress {
    /// Index (into the run's output times) of the next snapshot to write.
    pub next_snapshot: usize,
    /// Remap kinetic-energy loss (J/m) accumulated since the last diagnostics sample.
    pub ke_loss_since: f64,
    /// Diagnostics series so far.
    pub diag: DiagnosticsSeries,
    /// Totals at t = 0, the reference of the drift report.
    pub initial: Totals,
    /// Seconds spent in cycles, and wall seconds of the run, before the checkpoint.
    pub compute_seconds: f64,
    pub wall_seconds: f64,
    /// Clamped EOS table lookups before the checkpoint.
    pub eos_clamps: u64,
    /// Tracer history samples written to the run file.
    pub tracer_samples: u64,
    /// The run file (final name) the run was writing.
    pub output: PathBuf,
    /// Snapshots in the run file at the checkpoint (index, time, fields).
    pub snapshots: Vec<crate::output::hdf5::SnapshotEntry>,
    /// Outputs the last cycle still owed (a write had failed).
    pub pending: PendingOutputs,
}

/// Outputs a completed cycle still owes (set before they are written, cleared as
/// each is done), so that a checkpoint taken after a failed write retries it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PendingOutputs {
    pub tracer_sample: bool,
    pub snapshot: bool,
}

#[derive(Serialize)]
struct BodyRef<'a> {
    solver: &'a Solver,
    progress: &'a RunProgress,
}

#[derive(Deserialize)]
struct Body {
    solver: Solver,
    progress: RunProgress,
}

/// A checkpoint that cannot be written or used, with the file and the reason.
#[derive(Debug, thiserror::Error)]
#[error("checkpoint {}: {reason}", .path.display())]
pub struct CheckpointError {
    pub path: PathBuf,
    pub reason: String,
}

fn fail(path: &Path, reason: impl Into<String>) -> CheckpointError {
    CheckpointError { path: path.to_path_buf(), reason: reason.into() }
}

/// SHA-256 of the scene as the run uses it. The directory it was read from is left
/// out (a restart may name the scene by another path); table contents are hashed
/// separately by [`tables_hash`].
pub fn scene_hash(scene: &Scene) -> [u8; 32] {
    let mut s = scene.clone();
    s.base_dir = PathBuf::new();
    Sha256::digest(format!("{s:?}").as_bytes()).into()
}

/// SHA-256 of the equations of state of a solver: every table node's bits (and the
/// table's sound-speed floor), or the parameters of an analytic model.
pub fn tables_hash(solver: &Solver) -> [u8; 32] {
    let mut h = Sha256::new();
    let all: Vec<&Eos> = match &solver.materials {
        Some(m) => m.equations_of_state().iter().collect(),
        None => vec![&solver.eos],
    };
    for eos in all {
        match eos {
            Eos::Table(t) => {
                let d = t.data();
                h.update(b"table");
                for v in [&d.rho, &d.temp, &d.p, &d.e, &d.cs] {
                    h.update((v.len() as u64).to_le_bytes());
                    v.iter().for_each(|x| h.update(x.to_bits().to_le_bytes()));
                }
                if let Some(s) = &d.s {
                    s.iter().for_each(|x| h.update(x.to_bits().to_le_bytes()));
                }
                for x in [d.t_ref, d.rho_ref, d.p_ref, t.sound_floor()] {
                    h.update(x.to_bits().to_le_bytes());
                }
            }
            other => h.update(format!("{other:?}").as_bytes()),
        }
    }
    h.finalize().into()
}

/// Writes `solver` and `progress` to `path` atomically (`path.tmp`, then rename).
pub fn write(path: &Path, scene: &Scene, solver: &Solver, progress: &RunProgress) -> Result<(), CheckpointError> {
    let header = Header {
        format_version: FORMAT_VERSION,
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        scene_hash: scene_hash(scene),
        tables_hash: tables_hash(solver),
        cycle: solver.state.cycle,
        time: solver.state.time,
    };
    let mut tmp_name = path.file_name().ok_or_else(|| fail(path, "the path has no file name"))?.to_os_string();
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let io = |what: &str, e: std::io::Error| fail(path, format!("{what} {}: {e}", tmp.display()));
    let file = std::fs::File::create(&tmp).map_err(|e| io("cannot create", e))?;
    let mut out = HashingWriter { inner: BufWriter::new(file), hash: Sha256::new() };
    let head = postcard::to_stdvec(&header).map_err(|e| fail(path, format!("encoding the header: {e}")))?;
    out.write_all(MAGIC).and_then(|()| out.write_all(&(head.len() as u32).to_le_bytes())).and_then(|()| out.write_all(&head)).map_err(|e| io("writing", e))?;
    let out = postcard::to_io(&BodyRef { solver, progress }, out).map_err(|e| fail(path, format!("writing the state to {}: {e}", tmp.display())))?;
    let HashingWriter { mut inner, hash } = out;
    inner.write_all(&hash.finalize()).map_err(|e| io("writing", e))?;
    let file = inner.into_inner().map_err(|e| io("writing", e.into_error()))?;
    file.sync_all().map_err(|e| io("syncing", e))?;
    std::fs::rename(&tmp, path).map_err(|e| fail(path, format!("renaming {} into place: {e}", tmp.display())))
}

/// Reads the checkpoint at `path` for `scene`, whose freshly set-up `fresh` solver
/// provides the equations of state; refuses a damaged file, another format or
/// mesoshock version, or another scene or table, each with a message saying which.
pub fn read(path: &Path, scene: &Scene, fresh: Solver) -> Result<(Solver, RunProgress, Header), CheckpointError> {
    let mut bytes = Vec::new();
    std::fs::File::open(path).and_then(|mut f| f.read_to_end(&mut bytes)).map_err(|e| fail(path, format!("cannot read: {e}")))?;
    let header = read_header(path, &bytes)?;
    check_compatible(path, &header, scene, &fresh)?;
    let (data, sum) = bytes.split_at(bytes.len() - 32);
    if Sha256::digest(data).as_slice() != sum {
        return Err(fail(path, "damaged: its checksum does not match its contents (truncated or corrupted file)"));
    }
    let head_len = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes")) as usize;
    let body: Body = postcard::from_bytes(&data[12 + head_len..]).map_err(|e| fail(path, format!("damaged: cannot decode the state: {e}")))?;
    let mut solver = body.solver;
    if solver.state.grid != fresh.state.grid {
        return Err(fail(path, "its grid differs from the scene's"));
    }
    solver.restore_stages(&fresh);
    solver.eos = fresh.eos;
    solver.void_node_mass = fresh.void_node_mass;
    match (solver.materials.as_mut(), fresh.materials) {
        (Some(m), Some(f)) if m.names() == f.names() => m.restore_equations_of_state(f),
        (None, None) => {}
        _ => return Err(fail(path, "its materials differ from the scene's")),
    }
    Ok((solver, body.progress, header))
}

/// The header of a checkpoint file's bytes, after checking the magic and lengths.
pub fn read_header(path: &Path, bytes: &[u8]) -> Result<Header, CheckpointError> {
    if bytes.len() < 12 + 32 || &bytes[..8] != MAGIC {
        return Err(fail(path, "not a mesoshock checkpoint (no MSHCKPT header)"));
    }
    let head_len = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes")) as usize;
    if head_len > MAX_HEADER || 12 + head_len + 32 > bytes.len() {
        return Err(fail(path, format!("damaged: header length {head_len} does not fit the file of {} bytes", bytes.len())));
    }
    // The format version leads the header, so an older or newer layout is named
    // before anything else is decoded.
    let (version, _) = postcard::take_from_bytes::<u32>(&bytes[12..12 + head_len]).map_err(|e| fail(path, format!("damaged header: {e}")))?;
    if version != FORMAT_VERSION {
        return Err(fail(path, format!("format version {version}; this mesoshock reads version {FORMAT_VERSION}")));
    }
    postcard::from_bytes(&bytes[12..12 + head_len]).map_err(|e| fail(path, format!("damaged header: {e}")))
}

fn check_compatible(path: &Path, h: &Header, scene: &Scene, fresh: &Solver) -> Result<(), CheckpointError> {
    let ours = env!("CARGO_PKG_VERSION");
    if h.crate_version != ours {
        return Err(fail(path, format!("written by mesoshock {}; this is mesoshock {ours}, whose state may differ", h.crate_version)));
    }
    if h.scene_hash != scene_hash(scene) {
        return Err(fail(path, "written for another scene: restart with the scene file and the --set overrides of the run that wrote it"));
    }
    if h.tables_hash != tables_hash(fresh) {
        return Err(fail(path, "written with other equation-of-state tables than the scene now names (a table file changed)"));
    }
    Ok(())
}

/// A writer that hashes what passes through it, so the checksum needs no second pass.
struct HashingWriter<W: Write> {
    inner: W,
    hash: Sha256,
}

impl<W: Write> Write for HashingWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.update(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// When to write checkpoints: every so many cycles and/or every so much wall time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Every {
    pub cycles: Option<u64>,
    pub wall: Option<std::time::Duration>,
}

/// Parses `--checkpoint-every`: a cycle count (`500`), a wall-clock interval with a
/// unit (`90s`, `10m`, `2h`), or both separated by a comma (`500,10m`).
pub fn parse_every(text: &str) -> Result<Every, String> {
    let mut every = Every::default();
    for part in text.split(',').map(str::trim) {
        let allowed = "a cycle count (500), a wall time with unit s, m or h (10m), or both (500,10m)";
        if let Some(unit) = part.chars().last().filter(|c| c.is_ascii_alphabetic()) {
            let scale = match unit {
                's' => 1.0,
                'm' => 60.0,
                'h' => 3600.0,
                _ => return Err(format!("`{part}`: unknown unit `{unit}`; allowed: {allowed}")),
            };
            let v: f64 = part[..part.len() - 1].trim().parse().map_err(|_| format!("`{part}` is not {allowed}"))?;
            if !(v.is_finite() && v > 0.0 && v * scale < 1e9) || every.wall.is_some() {
                return Err(format!("`{part}`: the wall interval must be one positive time below 1e9 s; allowed: {allowed}"));
            }
            every.wall = Some(std::time::Duration::from_secs_f64(v * scale));
        } else {
            let n: u64 = part.parse().map_err(|_| format!("`{part}` is not {allowed}"))?;
            if n == 0 || every.cycles.is_some() {
                return Err(format!("`{part}`: the cycle count must be one whole number ≥ 1; allowed: {allowed}"));
            }
            every.cycles = Some(n);
        }
    }
    Ok(every)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parses_cycles_wall_and_both() {
        assert_eq!(parse_every("500").unwrap(), Every { cycles: Some(500), wall: None });
        assert_eq!(parse_every("10m").unwrap().wall, Some(std::time::Duration::from_secs(600)));
        let both = parse_every("200, 1.5h").unwrap();
        assert_eq!((both.cycles, both.wall), (Some(200), Some(std::time::Duration::from_secs(5400))));
        for bad in ["0", "-3", "10x", "m", "1e99s", "5,6", "1m,2m", "", "nan s"] {
            assert!(parse_every(bad).is_err(), "{bad}");
        }
    }
}
