//! Checkpoint/restart: a run stopped at a checkpoint and restarted (on another
//! thread count) gives the same bits as one that was never stopped, in every dataset
//! of the run file; a restart from an older checkpoint drops the records written
//! after it; checkpoints of another scene, damaged ones and existing files are refused.
//!
//! The scene is the reference mesoscale case shrunk to 2.5 cells per mean radius and
//! a 2 mm wide sample (2205 cells, 33 chondrules): two tabular materials, porous
//! matrix with ε–α compaction, strength and damage in both, tension failure, and
//! material-flux tracers with histories and peaks.

#[path = "support/common.rs"]
mod common;

use common::dataset_bits as datasets;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SETS: [&str; 6] = ["resolution.cppr=2.5", "sample.width=2e-3", "time.end=1.2e-6", "output.png=[]", "output.interval=3e-7", "tracers.sample_every=7"];

/// `mesoshock run` of the test scene in `dir`, ready for more arguments.
fn run_command(dir: &Path) -> Command {
    let mut c = common::bin();
    c.current_dir(dir).arg("run").arg(common::repo("configs/reference.toml")).arg("--quiet");
    for s in SETS {
        c.args(["--set", s]);
    }
    c
}

fn mesoshock(dir: &Path, extra: &[&str]) -> Output {
    run_command(dir).args(extra).output().unwrap()
}

fn ok(o: &Output) {
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
}

fn refused(o: &Output, words: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(words), "expected `{words}` in: {err}");
}

fn assert_same_bits(a: &Path, b: &Path) {
    let (da, db) = (datasets(a), datasets(b));
    let names = |d: &[(String, Vec<u64>)]| d.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&da), names(&db), "the two files hold different datasets");
    for ((name, x), (_, y)) in da.iter().zip(&db) {
        assert_eq!(x.len(), y.len(), "{name}: lengths differ");
        let first = x.iter().zip(y).position(|(p, q)| p != q);
        assert!(first.is_none(), "{name}: differs first at element {first:?}");
    }
    for must in ["/fields/000002/density_matrix", "/tracers/history/pressure", "/tracers/peak/pressure", "/diagnostics/total_energy"] {
        assert!(da.iter().any(|d| d.0 == must), "{must} missing");
    }
}

fn reference_run(dir: &Path) -> PathBuf {
    ok(&mesoshock(dir, &["-o", "full.h5", "--threads", "2"]));
    dir.join("full.h5")
}

/// Stopped at cycle 137 (after periodic checkpoints at 50 and 100) and restarted on
/// one thread: every dataset of the run file, fields of every snapshot, tracer
/// histories, peaks and final volumes, diagnostics, equals the uninterrupted run's.
/// Then a restart from an older checkpoint into the file that went on past it: the
/// later records are dropped and written again, to the same bits.
#[test]
fn restart_continues_to_identical_bits() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let full = reference_run(d);

    let stop = mesoshock(d, &["-o", "part.h5", "--threads", "2", "--checkpoint-every", "50", "--stop-at", "137"]);
    ok(&stop);
    assert!(d.join("part.h5.partial").is_file() && d.join("part.ckpt").is_file() && !d.join("part.h5").exists());
    std::fs::copy(d.join("part.ckpt"), d.join("at137.ckpt")).unwrap();

    // Into a new file: the interrupted one stays as it was.
    ok(&mesoshock(d, &["--restart", "at137.ckpt", "-o", "copy.h5", "--threads", "1"]));
    assert!(d.join("part.h5.partial").is_file());
    assert_same_bits(&full, &d.join("copy.h5"));

    // Go on to cycle 260 (past the snapshot at 6e-7 s), then back to the checkpoint
    // at 137 into the same file: the snapshot and tracer samples after 137 go. The
    // file is named another way (`./part.h5`) with --force: it must be continued,
    // not copied onto itself (which would truncate it).
    ok(&mesoshock(d, &["--restart", "part.ckpt", "--checkpoint-every", "50", "--stop-at", "260"]));
    ok(&mesoshock(d, &["--restart", "at137.ckpt", "-o", "./part.h5", "--force", "--threads", "1"]));
    assert_same_bits(&full, &d.join("part.h5"));
}

/// SIGTERM during the run writes a checkpoint (exit 143, output kept as .partial);
/// the restart from it finishes with the uninterrupted run's bits.
#[test]
fn checkpoint_on_sigterm_restarts_to_identical_bits() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let full = reference_run(d);
    let child = run_command(d).args(["-o", "sig.h5", "--checkpoint-every", "100000"]).stderr(std::process::Stdio::piped()).spawn().unwrap();
    let partial = d.join("sig.h5.partial");
    let t0 = std::time::Instant::now();
    while !partial.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(400));
    Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(143), "the run ended before the signal? {err}");
    assert!(err.contains("checkpoint at cycle"), "{err}");
    ok(&mesoshock(d, &["--restart", "sig.ckpt"]));
    assert_same_bits(&full, &d.join("sig.h5"));
}

/// A checkpoint is only used with its own scene, intact, and existing checkpoint
/// files are not overwritten without --force.
#[test]
fn bad_restarts_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&mesoshock(d, &["-o", "a.h5", "--checkpoint-every", "20", "--stop-at", "20"]));
    let ck = std::fs::read(d.join("a.ckpt")).unwrap();

    // Another scene: one --set more.
    refused(&mesoshock(d, &["--restart", "a.ckpt", "--set", "impact.velocity=1500"]), "written for another scene");
    // One flipped bit in the state.
    let mut bad = ck.clone();
    let k = bad.len() / 2;
    bad[k] ^= 0x10;
    std::fs::write(d.join("flip.ckpt"), &bad).unwrap();
    refused(&mesoshock(d, &["--restart", "flip.ckpt"]), "checksum does not match");
    // Truncated, and not a checkpoint at all.
    std::fs::write(d.join("cut.ckpt"), &ck[..ck.len() / 3]).unwrap();
    refused(&mesoshock(d, &["--restart", "cut.ckpt"]), "damaged");
    std::fs::write(d.join("junk.ckpt"), b"[grid]\ncells = [1, 1]\n").unwrap();
    refused(&mesoshock(d, &["--restart", "junk.ckpt"]), "not a mesoshock checkpoint");
    // Another format version (one byte as a postcard varint).
    let other = mesoshock::checkpoint::FORMAT_VERSION + 1;
    let mut newer = ck.clone();
    newer[12] = u8::try_from(other).unwrap();
    std::fs::write(d.join("newer.ckpt"), &newer).unwrap();
    refused(&mesoshock(d, &["--restart", "newer.ckpt"]), &format!("format version {other}"));
    // A fresh run whose checkpoint file exists.
    refused(&mesoshock(d, &["-o", "b.h5", "--checkpoint", "a.ckpt", "--checkpoint-every", "5"]), "a.ckpt: exists (use --force");
    assert!(!d.join("b.h5.partial").exists(), "nothing written before the refusal");
    // A restart into a file that exists.
    std::fs::write(d.join("taken.h5"), b"x").unwrap();
    refused(&mesoshock(d, &["--restart", "a.ckpt", "-o", "taken.h5"]), "taken.h5 exists");
    // Bad schedule.
    refused(&mesoshock(d, &["-o", "c.h5", "--checkpoint-every", "10q"]), "unknown unit");
}
