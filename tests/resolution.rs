//! `mesoshock study resolution` on the tiny scene at two resolutions: one run per
//! cppr with the same layout, the cost columns, the differences from the finest
//! run computed again here from the per-run reductions, the plot, reuse of
//! finished resolutions, and refusal of bad lists.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_mesoshock");
const SCENE: &str = "configs/sweeps/tiny_scene.toml";

fn study(dir: &Path, cppr: &str) -> std::process::Output {
    Command::new(BIN).args(["study", "resolution", SCENE, "--cppr", cppr, "--threads", "1", "-o"]).arg(dir).output().unwrap()
}

#[test]
fn two_resolutions_give_cost_and_differences_from_the_finest() {
    let dir = tempfile::tempdir().unwrap();
    let out = study(dir.path(), "2.5,1.5");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{err}");
    assert_eq!(err.matches("running cppr").count(), 2, "{err}");

    let text = std::fs::read_to_string(dir.path().join("resolution.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    let col = |k: &str| header.iter().position(|h| *h == k).unwrap_or_else(|| panic!("no column {k}"));
    let num = |r: &Vec<&str>, k: &str| r[col(k)].parse::<f64>().unwrap_or_else(|_| panic!("{k}: `{}`", r[col(k)]));
    // Sorted coarse to fine; more cells and cycles at the finer one.
    assert_eq!((num(&rows[0], "cppr"), num(&rows[1], "cppr")), (1.5, 2.5));
    assert!(num(&rows[1], "cells") > 2.0 * num(&rows[0], "cells"));
    assert!(num(&rows[1], "cycles") > num(&rows[0], "cycles"));
    for r in &rows {
        assert!(num(r, "wall_seconds") > 0.0);
        // Peak memory of the child from /proc: more than a megabyte, less than a gigabyte.
        assert!((1e6..1e9).contains(&num(r, "peak_memory_bytes")), "{}", r[col("peak_memory_bytes")]);
    }
    // Differences from the finest run, from the two per-run reductions.
    let json = |c: &str| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(dir.path().join(format!("cppr_{c}.json"))).unwrap()).unwrap() };
    let (coarse, fine) = (json("1.5"), json("2.5"));
    assert_eq!(coarse["cppr"], 1.5);
    assert_eq!(fine["cppr"], 2.5);
    for key in ["P_sh", "P_mp", "P_cp", "T_mf", "T_cf", "phi_mf", "phi_bf", "A_mf"] {
        let (c, f) = (coarse[key].as_f64().unwrap(), fine[key].as_f64().unwrap());
        assert_eq!(num(&rows[1], &format!("{key}_rel_diff")), 0.0, "{key}");
        let d = num(&rows[0], &format!("{key}_rel_diff"));
        assert!((d - (c - f) / f.abs()).abs() <= 1e-12, "{key}: {d} vs {c}, {f}");
        // serde_json's default float parsing may differ from the exact value by 1 ulp.
        assert!((num(&rows[0], key) - c).abs() <= 4.0 * f64::EPSILON * c.abs(), "{key}");
    }
    // The same layout at both resolutions: the sample's chondrules are the same disks,
    // so the initial matrix abundance differs only by how the cells cut them.
    let (a0, a1) = (coarse["A_mi"].as_f64().unwrap(), fine["A_mi"].as_f64().unwrap());
    assert!((a0 - a1).abs() < 0.05, "A_mi {a0} vs {a1}");

    let png = std::fs::read(dir.path().join("resolution_error.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // The text table on stdout: a header and a line per cppr.
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 3);

    // Again: both resolutions are reused, not run.
    let again = study(dir.path(), "1.5,2.5");
    let err = String::from_utf8_lossy(&again.stderr).to_string();
    assert!(again.status.success(), "{err}");
    assert_eq!(err.matches("reused cppr").count(), 2, "{err}");
    assert!(!err.contains("running cppr"), "{err}");
}

#[test]
fn bad_resolution_lists_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (list, needle) in [("2.5", "at least two"), ("2.5,x", "`x` is not a number"), ("0,5", "must be a positive"), ("5,5", "listed twice")] {
        let out = study(dir.path(), list);
        assert_eq!(out.status.code(), Some(2), "{list}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(needle), "{list}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let out = Command::new(BIN).args(["study", "resolution", "configs/verification/sod_x.toml", "--cppr", "1,2", "-o"]).arg(dir.path()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a planar-impact mesoscale scene"));
}
