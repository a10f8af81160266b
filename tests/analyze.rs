//! `mesoshock analyze` on a synthetic run file whose tracer values are chosen by
//! hand: the selection (sample plate, displacement threshold with the periodic y
//! image), the volume weights, the population 1σ, the NaN rule, the shock time
//! and the release rule are checked against numbers computed here by hand.

use hdf5_pure::{AttrValue, FileBuilder};
use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_mesoshock");
const MM: f64 = 1e-3;
const NAN: f64 = f64::NAN;

/// Tracers: 0 flyer, 1–6 sample, 7 cover. Materials 0 matrix, 1 chondrule.
const MATERIAL: [i64; 8] = [0, 0, 0, 0, 1, 1, 0, 0];
const PLATE: [i64; 8] = [1, 3, 3, 3, 3, 3, 3, 2];
const V0: [f64; 8] = [1.0, 1.0, 1.5, 1.0, 3.0, 1.0, 2.0, 1.0];
const VF: [f64; 8] = [0.4, 0.5, 0.8, 1.0, 2.9, 0.95, 1.9, 0.6];
const PEAK_P: [f64; 8] = [1e12, 5e9, 4e9, 1e8, 8e9, 1e10, 1e7, 1e12];
const PEAK_P_TIME: [f64; 8] = [0.0, 1.5e-6, 1.2e-6, 2e-6, 1e-6, 0.5e-6, 2e-6, 0.0];
const PEAK_T: [f64; 8] = [9e9, 1000.0, 1200.0, 320.0, 500.0, 600.0, 305.0, 9e9];
/// x displacement (m) at samples 0, 1, 2.
const DX: [[f64; 3]; 8] = [
    [0.0, 5.0 * MM, 6.0 * MM],
    [0.0, 2.0 * MM, 3.0 * MM],
    [0.0, 0.5 * MM, 2.0 * MM],
    [0.0, 0.0, 0.5 * MM],
    [0.0, 1.5 * MM, 2.5 * MM],
    [0.0, 1.2 * MM, 2.0 * MM],
    [0.0, 0.0, 0.0],
    [0.0, 4.0 * MM, 5.0 * MM],
];
const Y0: [f64; 8] = [1.0 * MM, 1.5 * MM, 2.5 * MM, 0.5 * MM, 2.0 * MM, 3.0 * MM, 0.1 * MM, 1.0 * MM];
/// Tracer 6 crosses the periodic side y = 4 mm: raw Δy 3.7 mm, nearest image −0.3 mm.
const Y_END_6: f64 = 3.8 * MM;
const PRESSURE_1: [f64; 8] = [1e12, 2e9, 1e5, 1e5, 3e9, 5e8, 1e5, 1e12];
const POROSITY_0: [f64; 8] = [0.7, 0.7, 0.7, 0.7, 0.0, 0.0, 0.6, 0.7];
const POROSITY_2: [f64; 8] = [0.1, 0.2, 0.3, 0.65, 0.0, 0.0, 0.6, 0.1];
const TEMPERATURE_2: [f64; 8] = [9e9, 900.0, NAN, 310.0, 400.0, 450.0, 300.0, 9e9];

fn f64_ds(g: &mut hdf5_pure::GroupBuilder, name: &str, v: &[f64], shape: &[u64]) {
    g.create_dataset(name).with_f64_data(v).with_shape(shape);
}

/// The scene facts `run` writes at the root of a planar-impact run file, as a run of
/// the reference scene at 1500 m/s and 2.5 cppr would (speeds and plates invented).
fn scene_facts() -> Vec<(&'static str, AttrValue)> {
    vec![
        ("impact_velocity", AttrValue::F64(1500.0)),
        ("cppr", AttrValue::F64(2.5)),
        ("matrix_material", AttrValue::VarLenString("dunite".into())),
        ("shock_speed", AttrValue::F64(2.0e3)),
        ("release_speed", AttrValue::F64(3.5e3)),
        ("plate_x_flyer", AttrValue::F64Array(vec![-2.0 * MM, 0.0])),
        ("plate_x_sample", AttrValue::F64Array(vec![0.5 * MM, 4.5 * MM])),
    ]
}

/// Writes the synthetic run file: 10 × 4 cells of 1 mm, 3 history samples.
fn write_synthetic(path: &Path) {
    let scene = std::fs::read_to_string("configs/reference.toml").unwrap();
    let command_line = "mesoshock run configs/reference.toml --set impact.velocity=1500 --set=resolution.cppr=2.5 -o x.h5";
    write_synthetic_as(path, &scene, command_line, &scene_facts());
}

/// The synthetic run file with the given scene text, command line and root facts.
fn write_synthetic_as(path: &Path, scene: &str, command_line: &str, facts: &[(&str, AttrValue)]) {
    write_synthetic_run(path, scene, command_line, facts, true);
}

/// The synthetic run file; a run that has not `ended` is marked incomplete and has
/// no final tracer volumes or peaks, as a run file is while its run goes on.
fn write_synthetic_run(path: &Path, scene: &str, command_line: &str, facts: &[(&str, AttrValue)], ended: bool) {
    let n = MATERIAL.len();
    let mut b = FileBuilder::new();
    b.set_attr("config", AttrValue::String(scene.into()));
    b.set_attr("scene_path", AttrValue::String("configs/reference.toml".into()));
    b.set_attr("command_line", AttrValue::String(command_line.into()));
    for (name, value) in facts {
        b.set_attr(name, value.clone());
    }
    b.set_attr("complete", AttrValue::I64(i64::from(ended)));
    b.set_attr("cycles", AttrValue::I64(123));
    b.set_attr("wall_seconds", AttrValue::F64(4.5));
    b.set_attr("model_time", AttrValue::F64(2e-6));
    b.set_attr("seed", AttrValue::U64(7));
    let mut grid = b.create_group("grid");
    let xn: Vec<f64> = (0..=10).map(|i| i as f64 * MM).collect();
    let yn: Vec<f64> = (0..=4).map(|i| i as f64 * MM).collect();
    let centres = |v: &[f64]| v.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect::<Vec<_>>();
    for (name, v) in [("x_nodes", xn.clone()), ("y_nodes", yn.clone()), ("x_cells", centres(&xn)), ("y_cells", centres(&yn))] {
        f64_ds(&mut grid, name, &v, &[v.len() as u64]);
    }
    b.add_group(grid.finish());
    let fields = b.create_group("fields");
    b.add_group(fields.finish());

    let mut t = b.create_group("tracers");
    t.set_attr("material_names", AttrValue::String("matrix,chondrule".into()));
    t.set_attr("plate_names", AttrValue::String("none,flyer,cover,sample,buffer".into()));
    t.create_dataset("material").with_i64_data(&MATERIAL).with_shape(&[n as u64]);
    t.create_dataset("plate").with_i64_data(&PLATE).with_shape(&[n as u64]);
    let x0: Vec<f64> = (0..n).map(|i| (1.0 + i as f64) * 0.5 * MM).collect();
    let scale = |v: &[f64], s: f64| v.iter().map(|x| x * s).collect::<Vec<_>>();
    for (name, v) in [("x0", x0.clone()), ("y0", Y0.to_vec()), ("volume0", scale(&V0, 1e-6)), ("mass", vec![1.0; n])] {
        f64_ds(&mut t, name, &v, &[n as u64]);
    }
    if ended {
        f64_ds(&mut t, "volume", &scale(&VF, 1e-6), &[n as u64]);
        let mut peak = t.create_group("peak");
        f64_ds(&mut peak, "pressure", &PEAK_P, &[n as u64]);
        f64_ds(&mut peak, "time_of_peak_pressure", &PEAK_P_TIME, &[n as u64]);
        f64_ds(&mut peak, "temperature", &PEAK_T, &[n as u64]);
        t.add_group(peak.finish());
    }
    let mut h = t.create_group("history");
    f64_ds(&mut h, "time", &[0.0, 1e-6, 2e-6], &[3]);
    let rows = |f: &dyn Fn(usize, usize) -> f64| (0..3).flat_map(|k| (0..n).map(move |i| (k, i))).map(|(k, i)| f(k, i)).collect::<Vec<_>>();
    let shape = [3, n as u64];
    f64_ds(&mut h, "x", &rows(&|k, i| x0[i] + DX[i][k]), &shape);
    f64_ds(&mut h, "y", &rows(&|k, i| if i == 6 && k == 2 { Y_END_6 } else { Y0[i] }), &shape);
    f64_ds(&mut h, "pressure", &rows(&|k, i| if k == 1 { PRESSURE_1[i] } else { 1e5 }), &shape);
    f64_ds(&mut h, "temperature", &rows(&|k, i| if k == 2 { TEMPERATURE_2[i] } else { 300.0 }), &shape);
    f64_ds(&mut h, "porosity", &rows(&|k, i| [POROSITY_0[i], POROSITY_0[i], POROSITY_2[i]][k]), &shape);
    t.add_group(h.finish());
    b.add_group(t.finish());
    b.write(path).unwrap();
}

/// Weighted mean and population σ over the listed tracers, written out longhand.
fn mean_sd(x: &[f64], w: &[f64], idx: &[usize]) -> (f64, f64) {
    let sw: f64 = idx.iter().map(|&i| w[i]).sum();
    let m = idx.iter().map(|&i| w[i] * x[i]).sum::<f64>() / sw;
    let var = idx.iter().map(|&i| w[i] * (x[i] - m) * (x[i] - m)).sum::<f64>() / sw;
    (m, var.sqrt())
}

fn analyze(path: &Path, extra: &[&str]) -> serde_json::Value {
    let out = Command::new(BIN).arg("analyze").arg(path).arg("--json").args(extra).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn close(got: &serde_json::Value, key: &str, want: f64) {
    let g = got[key].as_f64().unwrap_or_else(|| panic!("{key}: {:?}", got[key]));
    assert!((g - want).abs() <= 1e-12 * want.abs().max(1e-300), "{key}: {g} != {want}");
}

#[test]
fn synthetic_file_gives_the_hand_computed_reduction() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("synthetic.h5");
    write_synthetic(&path);
    let r = analyze(&path, &[]);

    // Shocked at the end (displacement > 1 mm): 1, 2, 4, 5; not 3 (0.5 mm), not 6
    // (3.7 mm raw, 0.3 mm by the periodic image); 0 and 7 are outside the sample.
    let (matrix, chondrules, shocked) = ([1, 2], [4, 5], [1, 2, 4, 5]);
    assert_eq!(r["sample_tracers"], 6.0);
    assert_eq!(r["shocked_tracers"], 4.0);
    assert_eq!(r["matrix_material"], "dunite");
    assert_eq!(r["v_i"], 1500.0);
    assert_eq!(r["cppr"], 2.5);
    assert_eq!(r["cells"], 40.0);
    assert_eq!(r["seed"], 7.0);
    assert_eq!(r["cycles"], 123.0);
    assert_eq!(r["wall_seconds"], 4.5);
    assert_eq!(r["min_displacement"], 1e-3);

    // Initial values over all six sample tracers, weighted by V0.
    close(&r, "A_mi", (1.0 + 1.5 + 1.0 + 2.0) / 9.5);
    close(&r, "phi_mi", (0.7 * 1.0 + 0.7 * 1.5 + 0.7 * 1.0 + 0.6 * 2.0) / 5.5);
    close(&r, "phi_bi", (0.7 * 1.0 + 0.7 * 1.5 + 0.7 * 1.0 + 0.6 * 2.0) / 9.5);

    // Final values over the shocked tracers, weighted by VF.
    close(&r, "A_mf", (0.5 + 0.8) / (0.5 + 0.8 + 2.9 + 0.95));
    let (phi_mf, phi_mf_sd) = mean_sd(&POROSITY_2, &VF, &matrix);
    close(&r, "phi_mf", phi_mf);
    close(&r, "phi_mf_sd", phi_mf_sd);
    close(&r, "phi_mf", (0.2 * 0.5 + 0.3 * 0.8) / 1.3);
    close(&r, "phi_bf", (0.2 * 0.5 + 0.3 * 0.8) / (0.5 + 0.8 + 2.9 + 0.95));
    // Tracer 2's final temperature is NaN: left out with its weight.
    close(&r, "T_bf", (900.0 * 0.5 + 400.0 * 2.9 + 450.0 * 0.95) / (0.5 + 2.9 + 0.95));
    close(&r, "T_mf", 900.0);
    assert_eq!(r["T_mf_sd"], 0.0);
    assert_eq!(r["nan_values"], 2.0);
    let (t_cf, t_cf_sd) = mean_sd(&TEMPERATURE_2, &VF, &chondrules);
    close(&r, "T_cf", t_cf);
    close(&r, "T_cf_sd", t_cf_sd);
    close(&r, "T_bp", mean_sd(&PEAK_T, &VF, &shocked).0);
    for (key, q, idx) in [("P_mp", &PEAK_P, &matrix), ("T_mp", &PEAK_T, &matrix), ("P_cp", &PEAK_P, &chondrules), ("T_cp", &PEAK_T, &chondrules)] {
        let (m, sd) = mean_sd(q, &VF, idx);
        close(&r, key, m);
        close(&r, &format!("{key}_sd"), sd);
    }
    // Population σ of two values: half their difference when the weights are equal
    // — here, unequal weights: √(w1 w2)/(w1 + w2) |x1 − x2|.
    close(&r, "P_cp_sd", (2.9f64 * 0.95).sqrt() / (2.9 + 0.95) * 2e9);

    // Shock time: at sample 1, tracers 1, 4, 5 are shocked, 5/9.5 ≥ 0.5 of the
    // sample's volume; tracer 5 peaked at 0.5 µs and is down to 5 % of its peak:
    // released. P_sh over 1 and 4.
    assert_eq!(r["shock_time"], 1e-6);
    assert_eq!(r["shock_tracers"], 2.0);
    let (p_sh, p_sh_sd) = mean_sd(&PRESSURE_1, &VF, &[1, 4]);
    close(&r, "P_sh", p_sh);
    close(&r, "P_sh_sd", p_sh_sd);
}

/// The facts come from the file's root attributes: a scene text that does not parse
/// and a command line asking for another velocity change nothing, and a file
/// without the facts is refused with the attribute it lacks.
/// A run still going: the file has no final tracer table yet. `analyze` reduces what
/// it can (here no snapshots, so no row figures), reports the tracer figures as
/// missing and says why, instead of failing.
#[test]
fn a_run_that_has_not_ended_gives_its_field_figures_and_says_the_rest_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("going.h5.partial");
    let scene = std::fs::read_to_string("configs/reference.toml").unwrap();
    write_synthetic_run(&path, &scene, "mesoshock run configs/reference.toml -o going.h5", &scene_facts(), false);
    let out = Command::new(BIN).arg("analyze").arg(&path).arg("--json").output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("has not ended") && err.contains("going.h5.partial"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["P_mp", "P_cp", "T_mf", "phi_mf", "P_sh", "A_mi", "sample_tracers"] {
        assert!(v[key].is_null(), "{key}: {:?}", v[key]);
    }
    close(&v, "v_i", 1500.0);
    close(&v, "cycles", 123.0);
    close(&v, "complete", 0.0);
    close(&v, "row_snapshots", 0.0);
    let plots = dir.path().join("plots");
    let out = Command::new(BIN).arg("analyze").arg(&path).arg("--plots").arg(&plots).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn scene_facts_are_read_from_the_run_file_not_re_derived_from_its_scene() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("facts.h5");
    write_synthetic_as(&path, "this is [not a scene", "mesoshock run x.toml --set impact.velocity=999 --set resolution.cppr=7", &scene_facts());
    let r = analyze(&path, &[]);
    assert_eq!(r["v_i"], 1500.0);
    assert_eq!(r["cppr"], 2.5);
    assert_eq!(r["matrix_material"], "dunite");
    assert_eq!(r["shocked_tracers"], 4.0);

    let old = dir.path().join("old.h5");
    let scene = std::fs::read_to_string("configs/reference.toml").unwrap();
    let without_velocity: Vec<_> = scene_facts().into_iter().filter(|(k, _)| *k != "impact_velocity").collect();
    write_synthetic_as(&old, &scene, "mesoshock run configs/reference.toml", &without_velocity);
    let out = Command::new(BIN).arg("analyze").arg(&old).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no root attribute `impact_velocity`") && err.contains("predates"), "{err}");
}

/// A real planar-impact run reduces the same after its scene text is replaced by one
/// that does not parse and its command line by one asking for another velocity:
/// what `run` writes at the root is all `analyze` needs of the scene.
#[test]
fn a_run_file_whose_scene_text_is_unusable_reduces_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let sets = ["resolution.cppr=2.5", "sample.width=2e-3", "time.max_cycles=40", "output.png=[]", "tracers.sample_every=5"];
    let mut cmd = Command::new(BIN);
    cmd.args(["run", "configs/reference.toml", "--quiet", "-o"]).arg(&path);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let before = analyze(&path, &[]);

    let file = hdf5_pure::File::open_rw(&path).unwrap();
    file.root().set_attr("config", AttrValue::VarLenString("this is [not a scene".into())).unwrap();
    file.root().set_attr("command_line", AttrValue::VarLenString("mesoshock run elsewhere.toml --set impact.velocity=1".into())).unwrap();
    file.commit().unwrap();
    file.close().unwrap();
    let after = analyze(&path, &[]);
    assert_eq!(before, after);
    assert_eq!(after["cppr"], 2.5);
    assert!(after["v_i"].as_f64().unwrap() > 1.0, "{}", after["v_i"]);
}

#[test]
fn options_change_the_selection_and_bad_values_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("synthetic.h5");
    write_synthetic(&path);
    // A threshold of 0.4 mm takes tracer 3 (0.5 mm) and tracer 6 (0.3 mm) stays out.
    let r = analyze(&path, &["--min-displacement", "4e-4"]);
    assert_eq!(r["shocked_tracers"], 5.0);
    close(&r, "A_mf", (0.5 + 0.8 + 1.0) / (0.5 + 0.8 + 1.0 + 2.9 + 0.95));
    // Shock time by hand, and with no release (fraction ≤ 5 %): tracer 5 counts.
    let r = analyze(&path, &["--shock-time", "0.9e-6", "--release-fraction", "0.04"]);
    assert_eq!(r["shock_time"], 1e-6);
    close(&r, "P_sh", mean_sd(&PRESSURE_1, &VF, &[1, 4, 5]).0);

    // CSV: header and row agree with the JSON.
    let out = Command::new(BIN).arg("analyze").arg(&path).arg("--csv").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), row.len());
    let at = |k: &str| row[header.iter().position(|h| *h == k).unwrap_or_else(|| panic!("no column {k}"))];
    for key in [
        "matrix_material",
        "v_i",
        "A_mi",
        "phi_mi",
        "phi_bi",
        "A_mf",
        "phi_mf",
        "phi_mf_sd",
        "phi_bf",
        "P_sh",
        "T_bf",
        "T_bp",
        "P_mp",
        "P_mp_sd",
        "T_mf",
        "T_mf_sd",
        "T_mp",
        "T_mp_sd",
        "P_cp",
        "P_cp_sd",
        "T_cf",
        "T_cf_sd",
        "T_cp",
        "T_cp_sd",
        "cppr",
        "cells",
        "wall_seconds",
        "seed",
    ] {
        assert!(!at(key).is_empty(), "{key} empty");
    }
    let json = analyze(&path, &[]);
    assert_eq!(at("P_sh").parse::<f64>().unwrap(), json["P_sh"].as_f64().unwrap());

    for (args, needle) in [
        (vec!["--shock-fraction", "1.5"], "--shock-fraction 1.5"),
        (vec!["--min-displacement=-1"], "--min-displacement -1"),
        (vec!["--shock-time", "1"], "after the last tracer sample"),
    ] {
        let out = Command::new(BIN).arg("analyze").arg(&path).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(needle), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    // Plots: the histograms, pressure profiles and porosity strips as PNG files.
    let plots = dir.path().join("plots");
    let out = Command::new(BIN).arg("analyze").arg(&path).arg("--plots").arg(&plots).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for name in ["histograms.png", "pressure_profiles.png", "porosity_strips.png"] {
        let png = std::fs::read(plots.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}");
    }
    let out = Command::new(BIN).args(["analyze", "no-such-file.h5"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-file.h5"));
}

/// `--plots DIR` is checked before any work: a path that is a file, or a directory
/// holding an earlier analysis's figures, is refused with exit 2 and nothing on
/// stdout; `--force` overwrites.
#[test]
fn plots_into_a_file_or_over_earlier_figures_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("synthetic.h5");
    write_synthetic(&path);
    let run = |plots: &Path, extra: &[&str]| Command::new(BIN).arg("analyze").arg(&path).arg("--plots").arg(plots).args(extra).output().unwrap();
    let file = dir.path().join("not_a_dir");
    std::fs::write(&file, "x").unwrap();
    let out = run(&file, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(out.stdout.is_empty() && err.contains("not_a_dir") && err.contains("not a directory"), "{err}");
    let plots = dir.path().join("plots");
    let first = run(&plots, &[]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let written = std::fs::read(plots.join("histograms.png")).unwrap();
    std::fs::write(plots.join("histograms.png"), b"mine").unwrap();
    let again = run(&plots, &[]);
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(again.status.code(), Some(2), "{err}");
    assert!(again.stdout.is_empty() && err.contains("histograms.png") && err.contains("--force"), "{err}");
    assert_eq!(std::fs::read(plots.join("histograms.png")).unwrap(), b"mine", "nothing overwritten");
    let forced = run(&plots, &["--force"]);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    assert_eq!(std::fs::read(plots.join("histograms.png")).unwrap(), written);
}
