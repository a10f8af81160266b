//! Skipping quiet cells (`numerics.skip_quiescent`, docs/physics.md §1.9) changes no
//! bit of a run: every dataset of the run file (fields, tracers, diagnostics) is the
//! same with and without it, on one and two threads; and it does skip cells where a
//! scene has them.

#[path = "support/common.rs"]
mod common;

use std::path::Path;

/// Datasets that hold the machine's timings rather than the run's results.
fn timing(name: &str) -> bool {
    ["wall", "elapsed", "seconds", "updates_per"].iter().any(|s| name.contains(s))
}

/// Runs `scene` with `sets` and skipping on or off, on `threads`, into `dir`;
/// returns the run file's results and the share of cell-updates it skipped.
fn run(dir: &Path, scene: &str, sets: &[&str], skip: bool, threads: usize) -> (Vec<(String, Vec<u64>)>, f64) {
    let out = dir.join(format!("{}_{skip}_{threads}.h5", scene.replace('/', "_")));
    let mut c = common::bin();
    c.arg("run").arg(common::repo(scene)).arg("-o").arg(&out).args(["--quiet", "--force", "--threads", &threads.to_string()]);
    c.args(["--set", "output.png=[]", "--set", &format!("numerics.skip_quiescent={skip}")]);
    for s in sets {
        c.args(["--set", s]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{scene}: {}", String::from_utf8_lossy(&o.stderr));
    let f = hdf5_reader::Hdf5File::open(&out).unwrap();
    let skipped: f64 = common::root_attribute(&f, "skipped_share");
    let results = common::dataset_bits(&out).into_iter().filter(|(n, _)| !timing(n)).collect();
    (results, skipped)
}

/// The scene's run with skipping, on 1 and 2 threads, against the run without; the
/// skipped share must reach `least`.
fn same_bits(scene: &str, sets: &[&str], least: f64) {
    let dir = tempfile::tempdir().unwrap();
    let (whole, none) = run(dir.path(), scene, sets, false, 1);
    assert_eq!(none, 0.0, "{scene}: nothing is skipped when skipping is off");
    for threads in [1, 2] {
        let (skipping, share) = run(dir.path(), scene, sets, true, threads);
        assert!(share >= least, "{scene}: {:.1} % of cell-updates skipped, expected at least {:.1} %", 100.0 * share, 100.0 * least);
        assert_eq!(whole.len(), skipping.len(), "{scene}: the same datasets");
        for ((name, a), (other, b)) in whole.iter().zip(&skipping) {
            assert_eq!(name, other);
            let differ = a.iter().zip(b).filter(|(x, y)| x != y).count();
            assert!(differ == 0 && a.len() == b.len(), "{scene}, {threads} threads: {name} differs in {differ} of {} values", a.len());
        }
    }
}

/// A flyer into a porous target at rest: strength, porosity, void insertion,
/// tracers; the shock enters the quiet target cycle by cycle.
#[test]
fn the_planar_porous_bench_is_the_same_to_the_bit() {
    same_bits("configs/bench/planar_porous.toml", &[], 0.25);
}

/// The mesoscale reference scene, small: two tabular materials, void behind the
/// flyer. Its target is not quiet (docs/physics.md §1.9): what is skipped is the
/// space the flyer leaves.
#[test]
fn the_reference_scene_is_the_same_to_the_bit() {
    same_bits("configs/reference.toml", &["resolution.cppr=2.5", "sample.width=2e-3", "time.end=3e-6", "tracers.sample_every=7"], 0.0);
}

/// A shock tube: both states at rest, uniform, until the waves reach them late in
/// the run; one material, no per-material state.
#[test]
fn a_shock_tube_is_the_same_to_the_bit() {
    same_bits("configs/verification/sod_x.toml", &[], 0.2);
}

/// A blast in two dimensions: the window grows along both axes.
#[test]
fn a_cylindrical_blast_is_the_same_to_the_bit() {
    same_bits("configs/verification/sedov_cylindrical.toml", &["time.end=0.3"], 0.2);
}
