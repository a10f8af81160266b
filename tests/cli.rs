//! The binary as a user meets it: bad input gives one clear line and exit code 2,
//! a run writes an HDF5 file another reader can read, a killed run keeps its output.

#[path = "support/common.rs"]
mod common;

use common::{bin, read_f64, repo, root_attribute};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sod() -> PathBuf {
    repo("configs/verification/sod_x.toml")
}

fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Exit code 2, exactly one line on stderr starting with "error:", no panic.
fn assert_input_error(out: &Output, must_contain: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "expected one line, got: {err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    for m in must_contain {
        assert!(lines[0].contains(m), "`{m}` missing in: {err}");
    }
}

#[test]
fn unknown_key_is_refused_with_suggestion() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(sod()).unwrap().replace("cells =", "celss =");
    let p = write_scene(dir.path(), "typo.toml", &text);
    let out = bin().arg("check").arg(&p).output().unwrap();
    assert_input_error(&out, &["typo.toml", "grid", "celss", "did you mean `cells`?"]);
}

#[test]
fn negative_density_is_refused() {
    let out = bin().arg("check").arg(sod()).args(["--set", "initial.background.density=-1.0"]).output().unwrap();
    assert_input_error(&out, &["initial.background.density", "-1", "positive"]);
}

#[test]
fn empty_grid_is_refused() {
    let out = bin().arg("run").arg(sod()).args(["--set", "grid.cells=[0,4]", "-o", "never.h5"]).output().unwrap();
    assert_input_error(&out, &["grid.cells", "empty"]);
    assert!(!Path::new("never.h5").exists());
}

#[test]
fn missing_file_is_refused() {
    let out = bin().args(["run", "no/such/scene.toml"]).output().unwrap();
    assert_input_error(&out, &["no/such/scene.toml", "cannot read"]);
}

#[test]
fn bad_set_syntax_is_refused() {
    let out = bin().arg("check").arg(sod()).args(["--set", "time.end"]).output().unwrap();
    assert_input_error(&out, &["--set", "key.path=value"]);
}

#[test]
fn check_prints_the_derived_setup() {
    let out = bin().arg("check").arg(sod()).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("400 × 4 = 1600 cells"), "{s}");
    assert!(s.contains("stages     window → eos → viscosity → timestep"), "{s}");
    assert!(s.contains("initial stable Δt"), "{s}");
}

#[test]
fn run_writes_a_file_a_second_reader_reads() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("sod.h5");
    let out = bin().arg("run").arg(sod()).args(["--quiet", "--threads", "2", "-o"]).arg(&out_path).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.path().join("sod.xmf").exists());
    let f = hdf5_reader::Hdf5File::open(&out_path).unwrap();
    assert_eq!(root_attribute::<i64>(&f, "complete"), 1);
    let cycles = root_attribute::<i64>(&f, "cycles");
    assert!(cycles > 100);
    assert!(root_attribute::<f64>(&f, "cell_updates_per_second") > 0.0);
    // Three snapshots: 0, 0.125, 0.25; the last holds the shocked tube.
    let last = f.group("/fields/000002").unwrap();
    assert_eq!(last.attribute("time").unwrap().read_scalar::<f64>().unwrap(), 0.25);
    assert_eq!(f.dataset("/fields/000002/density").unwrap().shape(), [4, 400]);
    let rho = read_f64(&f, "/fields/000002/density");
    assert!((rho[0] - 1.0).abs() < 1e-12 && (rho[399] - 0.125).abs() < 1e-12);
    assert!(rho.iter().any(|&r| (r - 0.4263).abs() < 2e-3), "plateau of the exact solution present");
    let mass = read_f64(&f, "/diagnostics/mass");
    assert_eq!(mass.len() as i64, cycles + 1);
    assert!(mass.iter().all(|x| ((x - mass[0]) / mass[0]).abs() < 1e-12));
}

/// `--profile` prints the time of every kind of stage the run's list holds, and the
/// run file records the same calls: each stage entered once per cycle per listing.
#[test]
fn profile_lists_every_stage_and_the_file_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("sod.h5");
    let out = bin().arg("run").arg(sod()).args(["--profile", "--threads", "1", "-o"]).arg(&out_path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let listed: Vec<String> =
        err.lines().find_map(|l| l.strip_prefix("mesoshock: stages: ")).expect("stage list line").split(" → ").map(str::to_string).collect();
    assert!(err.contains("time per stage"), "{err}");
    let f = hdf5_reader::Hdf5File::open(&out_path).unwrap();
    let root = f.root_group().unwrap();
    let names = root.attribute("stage_names").unwrap().read_strings().unwrap();
    let calls = root.attribute("stage_calls").unwrap().read_1d::<i64>().unwrap();
    let seconds = root.attribute("stage_seconds").unwrap().read_1d::<f64>().unwrap();
    let cycles = root_attribute::<i64>(&f, "cycles");
    let wall = root_attribute::<f64>(&f, "wall_seconds");
    let mut distinct = listed.clone();
    distinct.sort();
    distinct.dedup();
    let mut recorded = names.clone();
    recorded.sort();
    assert_eq!(recorded, distinct, "recorded stages against the list");
    for (k, name) in names.iter().enumerate() {
        let times = listed.iter().filter(|n| *n == name).count() as i64;
        assert_eq!(calls[k], times * cycles, "stage {name}");
        assert!(err.lines().any(|l| l.split_whitespace().next() == Some(name.as_str())), "{name} not in the table: {err}");
    }
    assert!(seconds.iter().all(|&t| t >= 0.0) && seconds.iter().sum::<f64>() <= wall, "{seconds:?} against wall {wall}");
}

#[test]
fn existing_output_is_not_overwritten_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("x.h5");
    std::fs::write(&out_path, b"precious").unwrap();
    let out = bin().arg("run").arg(sod()).args(["--quiet", "-o"]).arg(&out_path).output().unwrap();
    assert_input_error(&out, &["exists", "--force"]);
    assert_eq!(std::fs::read(&out_path).unwrap(), b"precious");
}

#[test]
fn terminated_run_keeps_a_readable_incomplete_file() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("long.h5");
    let mut child =
        bin().arg("run").arg(sod()).args(["--quiet", "--set", "grid.cells=[4000,4]", "--set", "output.interval=0.002", "-o"]).arg(&out_path).spawn().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let _ = Command::new("kill").args(["-TERM", &child.id().to_string()]).status();
    let status = child.wait().unwrap();
    let partial = dir.path().join("long.h5.partial");
    assert_eq!(status.code(), Some(143), "exit status {status:?}");
    assert!(!out_path.exists() && partial.exists());
    let f = hdf5_reader::Hdf5File::open(&partial).unwrap();
    assert_eq!(root_attribute::<i64>(&f, "complete"), 0);
    assert!(f.dataset("/fields/000000/density").is_ok());
}

/// The shipped tables are what `mesoshock eos build` makes today (all but the
/// "made by" header line), so the command in their header reproduces them.
#[test]
fn shipped_tables_are_reproducible() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["dunite", "serpentine"] {
        let out = dir.path().join(format!("{name}.mstab"));
        let o = bin().args(["eos", "build", name, "-o"]).arg(&out).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let shipped = std::fs::read_to_string(repo("tables").join(format!("{name}.mstab"))).unwrap();
        let fresh = std::fs::read_to_string(&out).unwrap();
        let body = |t: &str| t.lines().filter(|l| !l.starts_with("# made by:")).map(String::from).collect::<Vec<_>>();
        assert!(body(&shipped) == body(&fresh), "tables/{name}.mstab differs from a fresh `mesoshock eos build {name}`");
        assert!(shipped.lines().nth(1).unwrap().starts_with(&format!("# made by: mesoshock eos build {name} -o tables/{name}.mstab")));
    }
}

#[test]
fn eos_info_and_convert_work_by_name() {
    let o = bin().args(["eos", "info", "serpentine"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("principal Hugoniot") && s.contains("reference"), "{s}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.aneos");
    let o = bin().args(["eos", "convert", "dunite"]).arg(&out).args(["--format", "antab"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("#ANTAB"));
    let o = bin().args(["eos", "info", "no-such-table"]).output().unwrap();
    assert_input_error(&o, &["no-such-table"]);
}

/// A reader that goes away before the command has printed (`… | head -n 1`): the
/// command exits 0 with nothing on stderr, instead of panicking on the broken pipe.
#[test]
fn a_closed_pipe_ends_a_printing_command_quietly() {
    for args in [&["eos", "info", "dunite-aneos"][..], &["check", "configs/reference.toml"][..]] {
        let mut child = bin().args(args).current_dir(repo(".")).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take()); // the reader is gone before the first line
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

/// The bulk `porosity` field has no value where the cell holds (almost) no matter:
/// NaN exactly where the materials fill less than 1e-6 of it (the void behind the
/// flyer), finite elsewhere, and the dataset says so in its `fill` attribute.
#[test]
fn the_bulk_porosity_field_is_nan_where_there_is_no_matter() {
    let dir = tempfile::tempdir().unwrap();
    let h5 = dir.path().join("tiny.h5");
    let reference = repo("configs/reference.toml");
    let out = bin()
        .arg("run")
        .arg(&reference)
        .args(["--set", "resolution.cppr=2.5", "--set", "time.max_cycles=2", "--set", "output.png=[]", "--quiet", "-o"])
        .arg(&h5)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let f = hdf5_reader::Hdf5File::open(&h5).unwrap();
    let phi = read_f64(&f, "fields/000000/porosity");
    let (m, c) = (read_f64(&f, "fields/000000/vfrac_matrix"), read_f64(&f, "fields/000000/vfrac_chondrule"));
    let void = (0..phi.len()).filter(|&k| m[k] + c[k] < 1e-6).count();
    assert!(void > 0, "the scene has void behind the flyer");
    for k in 0..phi.len() {
        assert_eq!(phi[k].is_nan(), m[k] + c[k] < 1e-6, "cell {k}: porosity {}, matter {}", phi[k], m[k] + c[k]);
    }
    let fill = f.dataset("fields/000000/porosity").unwrap().attribute("fill").unwrap().read_string().unwrap();
    assert!(fill.contains("NaN") && fill.contains("1e-6"), "{fill}");
}

/// The run summary says what its counts of clamped lookups and tension failures are,
/// on a line of its own, only when it has such counts.
#[test]
fn the_summary_explains_its_clamp_and_tension_counts() {
    let dir = tempfile::tempdir().unwrap();
    let reference = repo("configs/reference.toml");
    let out = bin()
        .arg("run")
        .arg(&reference)
        .args(["--set", "resolution.cppr=2.5", "--set", "time.max_cycles=200", "--set", "output.png=[]", "-o"])
        .arg(dir.path().join("r.h5"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let done = err.lines().find(|l| l.starts_with("mesoshock: done: ")).expect("summary line");
    assert!(done.contains("EOS table lookups clamped") && done.contains("tension failures"), "{done}");
    let meaning = err.lines().find(|l| l.starts_with("mesoshock: counts per evaluation")).expect("the counts explained");
    assert!(meaning.contains("beyond its table's density or energy range") && meaning.contains("below its tensile limit"), "{meaning}");
    let out = bin().arg("run").arg(sod()).arg("-o").arg(dir.path().join("s.h5")).output().unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("counts per evaluation"), "no counts, no explanation");
}
