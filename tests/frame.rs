//! `impact.frame`: the same planar impact in the target's frame and in the symmetric
//! one (flyer +v/2, target −v/2). Physics does not depend on the frame, so a
//! homogeneous porous matrix must reach the same shocked state in both, and that of
//! its Hugoniot; `analyze` must find the shocked tracers and the front in both.

#[path = "support/common.rs"]
mod common;
use common::{mesoshock, root_attribute};

use std::path::Path;

/// The default plates, the sample of matrix only, 65 µm cells (about 3 s).
fn run_matrix(dir: &Path, frame: &str) -> serde_json::Value {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reference.toml");
    let out = dir.join(format!("{frame}.h5"));
    let frame_key = format!("impact.frame=\"{frame}\"");
    let args = [
        "run",
        scene.to_str().unwrap(),
        "--set",
        "sample.matrix_abundance=1.0",
        "--set",
        "sample.width=0.2e-3",
        "--set",
        "chondrules.diameter=[0.1e-3,0.2e-3]",
        "--set",
        "flyer.thickness=8e-3",
        "--set",
        "cover.thickness=4e-3",
        "--set",
        "sample.thickness=4e-3",
        "--set",
        "resolution.cell_size=6.5e-5",
        "--set",
        "output.png=[]",
        "--set",
        &frame_key,
        "--quiet",
        "-o",
        out.to_str().unwrap(),
    ];
    let (code, _, err) = mesoshock(&args);
    assert_eq!(code, 0, "{frame}: {err}");
    let file = hdf5_reader::Hdf5File::open(&out).unwrap();
    let u: f64 = root_attribute(&file, "frame_velocity");
    assert_eq!(u, if frame == "symmetric" { -1000.0 } else { 0.0 });
    let (code, json, err) = mesoshock(&["analyze", out.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{frame}: {err}");
    serde_json::from_str(&json).unwrap()
}

#[test]
fn a_homogeneous_matrix_is_shocked_alike_in_both_frames() {
    let dir = tempfile::tempdir().unwrap();
    let (lab, sym) = (run_matrix(dir.path(), "target"), run_matrix(dir.path(), "symmetric"));
    let f = |j: &serde_json::Value, k: &str| j[k].as_f64().unwrap_or_else(|| panic!("{k}: {}", j[k]));
    // u_p = 1 km/s: `mesoshock hugoniot --material dunite --porosity 0.7 --up 1000`
    let (p_h, t_h, phi_h) = (1.740e9, 743.7, 0.304);
    for (name, j) in [("target", &lab), ("symmetric", &sym)] {
        assert_eq!(f(j, "shocked_share"), 1.0, "{name}");
        assert!(f(j, "row_snapshots") >= 1.0, "{name}: the front was never found in the sample");
        assert!((f(j, "P_mp") / p_h - 1.0).abs() < 0.02, "{name}: P_mp {}", f(j, "P_mp"));
        assert!((f(j, "T_mf") / t_h - 1.0).abs() < 0.01, "{name}: T_mf {}", f(j, "T_mf"));
        assert!((f(j, "phi_mf") - phi_h).abs() < 0.012, "{name}: phi_mf {}", f(j, "phi_mf"));
    }
    for (k, tol) in [("P_mp", 0.005), ("T_mf", 0.01), ("P_sh_rows", 0.03)] {
        let (a, b) = (f(&lab, k), f(&sym, k));
        assert!((a / b - 1.0).abs() < tol, "{k}: target frame {a}, symmetric {b}");
    }
    assert!((f(&lab, "phi_mf") - f(&sym, "phi_mf")).abs() < 0.005);
}

#[test]
fn check_names_the_frame_and_refuses_an_unknown_one() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reference.toml");
    let (code, out, err) = mesoshock(&["check", scene.to_str().unwrap(), "--set", "impact.frame=\"symmetric\""]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("the target moves at -1000 m/s and the flyer at 1000 m/s"), "{out}");
    let (code, _, err) = mesoshock(&["check", scene.to_str().unwrap(), "--set", "impact.frame=\"flyer\""]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("frame") && err.contains("symmetric"), "{err}");
}

/// The paper's bulk-pressure figure from the cell field: in a homogeneous matrix,
/// which does not ring, the columns behind the front hold the jump pressure of its
/// Hugoniot, in every snapshot drawn; and `analyze --plots` writes the figure.
#[test]
fn the_row_profiles_hold_the_jump_pressure_behind_the_front() {
    let dir = tempfile::tempdir().unwrap();
    let json = run_matrix(dir.path(), "target");
    let path = dir.path().join("target.h5");
    let f = mesoshock::output::read::RunFile::open(&path).unwrap();
    let profiles = mesoshock::analysis::analyze::plots::row_profiles(&f).unwrap();
    let counted = json["row_snapshots"].as_f64().unwrap() as usize;
    assert_eq!(profiles.len(), counted.min(3), "{counted} snapshots counted");
    let p_h = 1.740e9; // `mesoshock hugoniot --material dunite --porosity 0.7 --up 1000`
    for (t, mean, sd) in &profiles {
        let mut behind: Vec<f64> = mean.iter().copied().filter(|&m| m > 0.5 * p_h).collect();
        assert!(behind.len() >= 10, "t = {t}: {} shocked columns", behind.len());
        behind.sort_by(f64::total_cmp);
        let median = behind[behind.len() / 2];
        assert!((median / p_h - 1.0).abs() < 0.05, "t = {t}: median column pressure {median}");
        assert!(sd.iter().all(|&s| s >= 0.0 && s.is_finite()));
    }
    let plots = dir.path().join("plots");
    let (code, _, err) = mesoshock(&["analyze", path.to_str().unwrap(), "--plots", plots.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(&std::fs::read(plots.join("pressure_rows.png")).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
}
