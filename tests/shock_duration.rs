//! `mesoshock study shock-duration` on a synthetic run file whose pressure
//! histories are trapezoids with known crossing times: durations, skips and bin
//! statistics are reproduced to rounding.

use hdf5_pure::{AttrValue, FileBuilder};
use mesoshock::study::shock_duration::{Histories, bin, read_histories, shocks};
use std::path::Path;

#[path = "support/common.rs"]
mod common;
use common::mesoshock;

const NT: usize = 100;
const DT: f64 = 1e-7;
/// (ramp-up start sample, ramp-down start sample, peak Pa, final φ, final T K, plate)
const TRACERS: [(usize, usize, f64, f64, f64, i64); 4] =
    [(10, 30, 2e9, 0.10, 600.0, 1), (15, 45, 3e9, 0.20, 700.0, 3), (20, 60, 4e9, 0.05, 800.0, 3), (25, 75, 5e9, 0.15, 900.0, 1)];
const N: usize = 6;

/// Trapezoid: 0 until `up`, rising over 3 samples to `peak`, flat, falling over 3
/// samples from `down`. With threshold ½ peak the crossings are at up + 1.5 and
/// down + 1.5 samples, so the duration is (down − up) samples.
fn trapezoid(k: usize, up: usize, down: usize, peak: f64) -> f64 {
    let ramp = |x: f64| peak * (x / 3.0).clamp(0.0, 1.0);
    if k < down { ramp(k as f64 - up as f64) } else { peak - ramp(k as f64 - down as f64) }
}

fn write_synthetic(path: &Path) {
    let mut p = vec![0.0; NT * N];
    let mut t = vec![300.0; NT * N];
    let mut phi = vec![0.5; NT * N];
    for k in 0..NT {
        for (i, &(up, down, peak, fphi, ft, _)) in TRACERS.iter().enumerate() {
            p[k * N + i] = trapezoid(k, up, down, peak);
            if k == NT - 1 {
                phi[k * N + i] = fphi;
                t[k * N + i] = ft;
            }
        }
        // Tracer 1 dips below the threshold behind its front: the last crossing counts.
        if k == 35 {
            p[k * N + 1] = 0.4 * 3e9;
        }
        // Tracer 2 is in a cell without its material before the shock.
        if k < 5 {
            p[k * N + 2] = f64::NAN;
        }
        // Tracer 4 is never compressed; tracer 5 is still shocked at the end.
        p[k * N + 4] = -1e5;
        p[k * N + 5] = trapezoid(k, 50, NT + 10, 1e9);
    }
    let time: Vec<f64> = (0..NT).map(|k| k as f64 * DT).collect();
    let mut b = FileBuilder::new();
    let mut g = b.create_group("tracers");
    g.set_attr("plate_names", AttrValue::String("none,flyer,cover,sample,buffer".into()));
    let plates: Vec<i64> = TRACERS.iter().map(|x| x.5).chain([3, 3]).collect();
    g.create_dataset("plate").with_i64_data(&plates).with_shape(&[N as u64]);
    let mut h = g.create_group("history");
    h.create_dataset("time").with_f64_data(&time).with_shape(&[NT as u64]);
    for (q, v) in [("pressure", &p), ("temperature", &t), ("porosity", &phi)] {
        h.create_dataset(q).with_f64_data(v).with_shape(&[NT as u64, N as u64]);
    }
    g.add_group(h.finish());
    b.add_group(g.finish());
    b.write(path).unwrap();
}

fn read() -> (tempfile::TempDir, std::path::PathBuf, Histories) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("synthetic.h5");
    write_synthetic(&path);
    let h = read_histories(&path).unwrap();
    (dir, path, h)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-30)
}

#[test]
fn durations_and_skips_are_exact() {
    let (_d, _p, h) = read();
    assert_eq!((h.tracers, h.time.len()), (N, NT));
    let (list, never, unreleased) = shocks(&h, 0.5, None);
    assert_eq!((list.len(), never, unreleased), (4, 1, 1));
    for (s, &(up, down, peak, fphi, ft, _)) in list.iter().zip(&TRACERS) {
        assert!(close(s.arrival, (up as f64 + 1.5) * DT), "tracer {}: arrival {}", s.tracer, s.arrival);
        assert!(close(s.release, (down as f64 + 1.5) * DT), "tracer {}: release {}", s.tracer, s.release);
        assert!(close(s.duration(), (down - up) as f64 * DT));
        assert_eq!((s.peak_pressure, s.final_porosity, s.final_temperature), (peak, fphi, ft));
    }
}

#[test]
fn bin_statistics_are_exact() {
    let (_d, _p, h) = read();
    let (list, _, _) = shocks(&h, 0.5, None);
    // Durations 20, 30, 40, 50 samples: two bins [20, 35) and [35, 50].
    let bins = bin(&list, 2);
    assert_eq!(bins.len(), 2);
    assert!(close(bins[0].lo, 20.0 * DT) && close(bins[0].hi, 35.0 * DT) && close(bins[1].hi, 50.0 * DT));
    assert_eq!((bins[0].count, bins[1].count), (2, 2));
    // Population σ of two values is half their difference.
    let check = |got: (f64, f64), a: f64, b: f64| assert!(close(got.0, 0.5 * (a + b)) && close(got.1, 0.5 * (a - b).abs()), "{got:?} for {a}, {b}");
    check(bins[0].peak_pressure, 2e9, 3e9);
    check(bins[1].peak_pressure, 4e9, 5e9);
    check(bins[0].final_porosity, 0.10, 0.20);
    check(bins[1].final_temperature, 800.0, 900.0);
    // Four bins: one tracer each (the longest in the closed last bin).
    let four = bin(&list, 4);
    assert!(four.iter().all(|b| b.count == 1 && b.peak_pressure.1 == 0.0));
}

#[test]
fn cli_filters_plates_writes_a_plot_and_reports_errors() {
    let (dir, path, _) = read();
    let p = path.to_str().unwrap();
    let png = dir.path().join("sd.png");
    let (code, out, err) = mesoshock(&["study", "shock-duration", p, "--plate", "sample", "--bins", "1", "--json", "--png", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    // Sample tracers: 1 and 2 have durations; 4 never compressed, 5 not released.
    assert_eq!((doc["tracers_with_duration"].as_u64(), doc["never_compressed"].as_u64(), doc["not_released"].as_u64()), (Some(2), Some(1), Some(1)));
    assert!(close(doc["bins"][0]["peak_pressure_mean"].as_f64().unwrap(), 3.5e9));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let (code, _, err) = mesoshock(&["study", "shock-duration", p, "--plate", "lid"]);
    assert_eq!(code, 2);
    assert!(err.contains("--plate lid") && err.contains("sample"), "{err}");
    let (code, _, err) = mesoshock(&["study", "shock-duration", p, "--fraction", "1.5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--fraction"), "{err}");
    let (code, _, err) = mesoshock(&["study", "shock-duration", dir.path().join("missing.h5").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.h5"), "{err}");
}

/// The shipped scene at 1 cell per mean radius (a few seconds): every sample tracer
/// is released before the end, and durations shorten with distance from the impact
/// plane, where the release from the flyer's rear catches up with the shock.
#[test]
fn shipped_scene_runs_and_durations_shorten_with_depth() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sd.h5");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/shock_duration.toml");
    let (code, _, err) = mesoshock(&["run", scene.to_str().unwrap(), "--set", "resolution.cppr=1", "--quiet", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let h = read_histories(&out).unwrap();
    let sample = h.plate_names.iter().position(|p| p == "sample").unwrap() as i64;
    let keep = |i: usize| h.plate[i] == sample;
    let (list, never, unreleased) = shocks(&h, 0.5, Some(&keep));
    assert!(list.len() > 20 && never == 0 && unreleased == 0, "{} with durations, {never} never compressed, {unreleased} unreleased", list.len());
    let x0 = hdf5_pure::File::open(&out).unwrap().dataset("tracers/x0").unwrap().read_f64().unwrap();
    let (lo, hi) = list.iter().map(|s| x0[s.tracer]).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let mid = 0.5 * (lo + hi);
    let mean = |near: bool| {
        let d: Vec<f64> = list.iter().filter(|s| (x0[s.tracer] < mid) == near).map(|s| s.duration()).collect();
        d.iter().sum::<f64>() / d.len() as f64
    };
    let (near, far) = (mean(true), mean(false));
    eprintln!("sample tracers: {}; mean duration near the impact plane {near:.3e} s, far {far:.3e} s", list.len());
    assert!(near > far, "near {near} s, far {far} s");
}
