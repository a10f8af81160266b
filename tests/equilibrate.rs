//! Chondrule–matrix heat conduction (`mesoshock equilibrate`): the contact of two
//! half-spaces against the exact erf solution, conservation of heat, the exact
//! Fourier-series equilibration time of a uniform segment, and the L²/κ0 scaling.

use mesoshock::analysis::equilibrate::{Case, Layer, Rod, Settings, Weighting, equilibrate};

#[path = "support/common.rs"]
mod common;
use common::mesoshock;

/// erf(x) from its Taylor series (|x| < 3) or the asymptotic complement; accurate
/// to ~1e-12 over the range used here.
fn erf(x: f64) -> f64 {
    if x < 0.0 {
        return -erf(-x);
    }
    if x > 5.0 {
        return 1.0;
    }
    // Σ (−1)ⁿ x^(2n+1) / (n! (2n+1)), summed until the terms are negligible.
    let (mut term, mut sum, mut n) = (x, x, 0.0);
    while term.abs() > 1e-17 * sum.abs() && n < 400.0 {
        n += 1.0;
        term *= -x * x / n;
        sum += term / (2.0 * n + 1.0);
    }
    2.0 / std::f64::consts::PI.sqrt() * sum
}

#[test]
fn erf_reference_values() {
    assert!((erf(0.5) - 0.520_499_877_813_046_5).abs() < 1e-12);
    assert!((erf(1.5) - 0.966_105_146_475_310_7).abs() < 1e-12);
}

/// A chondrule half-space at 500 K against matrix (φ = 0.3) at 1200 K, each 10 mm
/// long, after 1 s (diffusion lengths ≤ 2 mm): the interface sits at the contact
/// temperature and each side follows T_c + (T_far − T_c) erf(|x|/2√(κt)).
#[test]
fn half_spaces_in_contact_follow_the_erf_solution() {
    let kappa0 = 1e-6;
    let chondrule = Layer::porous_solid(0.01, 1000, 0.0, kappa0, 500.0);
    let matrix = Layer::porous_solid(0.01, 1000, 0.3, kappa0, 1200.0);
    let mut rod = Rod::new(&[chondrule, matrix]).unwrap();
    let t = 1.0;
    rod.advance_to(t, 2e-3);
    let effusivity = |l: &Layer| (l.conductivity * l.density * l.heat_capacity).sqrt();
    let (e1, e2) = (effusivity(&chondrule), effusivity(&matrix));
    let tc = (e1 * 500.0 + e2 * 1200.0) / (e1 + e2);
    let interface = rod.face_temperature(999);
    eprintln!("contact: interface {interface} K, exact {tc} K");
    assert!((interface - tc).abs() / tc < 1e-3, "interface {interface} K, contact {tc} K");
    let kappa = |l: &Layer| l.conductivity / (l.density * l.heat_capacity);
    let mut worst: f64 = 0.0;
    for (x, &temp) in rod.centres().iter().zip(rod.temperatures()) {
        let d = x - 0.01;
        let exact = if d < 0.0 {
            tc + (500.0 - tc) * erf(-d / (2.0 * (kappa(&chondrule) * t).sqrt()))
        } else {
            tc + (1200.0 - tc) * erf(d / (2.0 * (kappa(&matrix) * t).sqrt()))
        };
        worst = worst.max((temp - exact).abs());
    }
    eprintln!("contact: largest deviation from erf {worst} K of 700 K");
    assert!(worst / 700.0 < 5e-3, "largest deviation from the erf solution {worst} K");
}

#[test]
fn heat_is_conserved() {
    let mut rod = Rod::new(&[Layer::porous_solid(1e-3, 60, 0.0, 7e-7, 300.0), Layer::porous_solid(2e-3, 90, 0.45, 7e-7, 1500.0)]).unwrap();
    let h0 = rod.heat();
    // Steps growing with the elapsed time, as `equilibrate` takes them, to ~25
    // matrix diffusion times (L²/κ ≈ 850 s).
    while rod.time() < 2e4 {
        rod.step(1e-4_f64.max(0.01 * rod.time()), if rod.steps() < 4 { 1.0 } else { 0.5 });
    }
    assert!(((rod.heat() - h0) / h0).abs() < 1e-9, "heat drift {}", (rod.heat() - h0) / h0);
    // Long enough for the whole segment to be at the bulk temperature.
    let tb = rod.bulk_temperature();
    assert!(rod.temperatures().iter().all(|t| (t - tb).abs() < 1e-6 * tb));
    let case = Case { a_mf: 0.4, t_chondrule: 450.0, t_matrix: 1300.0, phi_matrix: 0.25, length: 1e-3, kappa0: 1e-7 };
    let r = equilibrate(&case, &Settings::default()).unwrap();
    assert!(r.heat_drift.abs() < 1e-9, "heat drift {}", r.heat_drift);
}

/// With φ = 0 the segment is uniform and T(x, t) is a cosine series:
/// T = T̄ + Σ aₙ cos(nπx/L) exp(−κ (nπ/L)² t), aₙ = 2 ΔT sin(nπ(1−A))/(nπ); the
/// volume-weighted variance is Σ aₙ²/2 exp(−2κ(nπ/L)² t). Its 1 % crossing time is
/// found by bisection and must match the solver's equilibration time.
#[test]
fn uniform_segment_matches_the_cosine_series() {
    let (a, tc, tm, l, kappa) = (0.3, 400.0, 1000.0, 2e-3, 7e-7);
    let mean = (1.0 - a) * tc + a * tm;
    let variance = |t: f64| -> f64 {
        (1..4000)
            .map(|n| {
                let k = n as f64 * std::f64::consts::PI;
                let an = 2.0 * (tc - tm) * (k * (1.0 - a)).sin() / k;
                an * an / 2.0 * (-2.0 * kappa * (k / l).powi(2) * t).exp()
            })
            .sum()
    };
    let target = (0.01 * mean).powi(2);
    let (lo, hi) = mesoshock::roots::bisect(0.0, 100.0, 200, mesoshock::roots::never, |t| variance(t) > target);
    let exact = 0.5 * (lo + hi);
    let case = Case { a_mf: a, t_chondrule: tc, t_matrix: tm, phi_matrix: 0.0, length: l, kappa0: kappa };
    let r = equilibrate(&case, &Settings::default()).unwrap();
    assert!((r.bulk_temperature - mean).abs() < 1e-9 * mean);
    eprintln!("uniform segment: solver {} s, series {exact} s", r.time);
    assert!((r.time - exact).abs() / exact < 5e-3, "solver {} s, series {exact} s", r.time);
}

#[test]
fn equilibration_time_scales_as_length_squared_over_kappa() {
    let base = Case { a_mf: 0.5, t_chondrule: 500.0, t_matrix: 1100.0, phi_matrix: 0.3, length: 1e-3, kappa0: 1e-7 };
    let t1 = equilibrate(&base, &Settings::default()).unwrap().time;
    let t2 = equilibrate(&Case { length: 2e-3, ..base }, &Settings::default()).unwrap().time;
    let t3 = equilibrate(&Case { kappa0: 7e-7, ..base }, &Settings::default()).unwrap().time;
    eprintln!("scaling: t(2L)/t(L) = {}, t(κ0)/t(7κ0) = {}", t2 / t1, t1 / t3);
    assert!((t2 / t1 - 4.0).abs() < 0.04, "doubling L: ratio {}", t2 / t1);
    assert!((t1 / t3 - 7.0).abs() < 0.07, "κ0 × 7: ratio {}", t1 / t3);
    // A more porous matrix conducts worse and takes longer.
    let t4 = equilibrate(&Case { phi_matrix: 0.5, ..base }, &Settings::default()).unwrap().time;
    assert!(t4 > t1);
    // The heat-capacity weighting gives a spread of the same order.
    let s = Settings { weighting: Weighting::HeatCapacity, ..Settings::default() };
    let t5 = equilibrate(&base, &s).unwrap().time;
    assert!(t5 > 0.5 * t1 && t5 < 2.0 * t1);
}

#[test]
fn bad_cases_are_errors() {
    let base = Case { a_mf: 0.5, t_chondrule: 500.0, t_matrix: 1100.0, phi_matrix: 0.3, length: 1e-3, kappa0: 1e-7 };
    for (case, key) in [(Case { a_mf: 1.0, ..base }, "A_mf"), (Case { phi_matrix: -0.1, ..base }, "phi_mf"), (Case { length: 0.0, ..base }, "length")] {
        let e = equilibrate(&case, &Settings::default()).unwrap_err();
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn cli_reads_results_by_column_name_and_reports_errors() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("r.csv");
    std::fs::write(&good, "matrix_material,v_i,A_mf,phi_mf,T_mf,T_cf\ndunite,1000,0.5,0.3,1100,500\ndunite,1500,0.45,0.2,1400,600\n").unwrap();
    let (code, out, err) = mesoshock(&["equilibrate", "--from", good.to_str().unwrap(), "--length", "1e-3", "--kappa0", "1e-7", "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = doc["results"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    let direct =
        equilibrate(&Case { a_mf: 0.5, t_chondrule: 500.0, t_matrix: 1100.0, phi_matrix: 0.3, length: 1e-3, kappa0: 1e-7 }, &Settings::default()).unwrap();
    assert_eq!(rows[0]["t_eq"].as_f64().unwrap(), direct.time);

    let json = dir.path().join("r.json");
    std::fs::write(&json, r#"{"A_mf": 0.5, "T_cf": 500, "T_mf": 1100, "phi_mf": 0.3, "cppr": 5}"#).unwrap();
    let (code, out, err) = mesoshock(&["equilibrate", "--from", json.to_str().unwrap(), "--length", "1e-3", "--kappa0", "1e-7"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("t_eq/s"), "{out}");

    let missing = dir.path().join("m.csv");
    std::fs::write(&missing, "A_mf,T_cf,phi_mf\n0.5,500,0.3\n").unwrap();
    let (code, _, err) = mesoshock(&["equilibrate", "--from", missing.to_str().unwrap(), "--length", "1e-3", "--kappa0", "1e-7"]);
    assert_eq!(code, 2);
    assert!(err.contains("m.csv") && err.contains("T_mf"), "{err}");

    let bad = dir.path().join("b.csv");
    std::fs::write(&bad, "A_mf,T_cf,T_mf,phi_mf\n0.5,500,1100,0.3\n0.5,hot,1100,0.3\n").unwrap();
    let (code, _, err) = mesoshock(&["equilibrate", "--from", bad.to_str().unwrap(), "--length", "1e-3", "--kappa0", "1e-7"]);
    assert_eq!(code, 2);
    assert!(err.contains("b.csv") && err.contains("line 3") && err.contains("T_cf") && err.contains("hot"), "{err}");

    let (code, _, err) = mesoshock(&["equilibrate", "--a-mf", "0.5", "--length", "1e-3", "--kappa0", "1e-7"]);
    assert_eq!(code, 2);
    assert!(err.contains("--t-chondrule"), "{err}");
}
