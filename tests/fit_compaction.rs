//! `mesoshock fit compaction`: rows made by the porous Hugoniot itself with known
//! κ and α_x are fitted back to those values.

use mesoshock::analysis::fit_compaction::{Fit, FitSettings, Observation, conditioning_warnings, fit, predict};
use mesoshock::eos::{Eos, library};
use std::path::Path;

#[path = "support/common.rs"]
mod common;
use common::mesoshock;

fn dunite() -> Eos {
    Eos::Table(library::load("dunite", Path::new(".")).unwrap())
}

/// Rows of symmetric impacts of a mixture with porosity `phi` and the given ε–α
/// parameters, as the mesoscale runs would report them if the model were exact.
fn synthetic(eos: &Eos, phi: f64, kappa: f64, alpha_x: f64, velocities: &[f64]) -> Vec<Observation> {
    velocities
        .iter()
        .map(|&v| {
            let p = predict(eos, phi, kappa, alpha_x, -1e-5, v).unwrap();
            Observation { source: format!("v = {v}"), v_i: v, phi_bi: phi, p_sh: p.pressure, t_bp: p.temperature, phi_bf: p.porosity }
        })
        .collect()
}

#[test]
fn recovers_known_parameters() {
    let eos = dunite();
    for (phi, kappa, alpha_x, vs) in [(0.3, 0.9, 1.06, [500.0, 1000.0, 2000.0, 2500.0]), (0.25, 0.6, 1.25, [400.0, 800.0, 1500.0, 2200.0])] {
        let obs = synthetic(&eos, phi, kappa, alpha_x, &vs);
        let t = std::time::Instant::now();
        let f = fit(&eos, &obs, FitSettings::default()).unwrap();
        eprintln!(
            "truth κ = {kappa}, α_x = {alpha_x}: fit κ = {:.6}, α_x = {:.6}, cost {:.2e}, {} evaluations, {:.2} s",
            f.kappa,
            f.alpha_x,
            f.cost,
            f.evaluations,
            t.elapsed().as_secs_f64()
        );
        assert!((f.kappa - kappa).abs() / kappa < 0.01, "κ {} vs {kappa}", f.kappa);
        assert!((f.alpha_x - alpha_x).abs() / alpha_x < 0.01, "α_x {} vs {alpha_x}", f.alpha_x);
        assert!(f.cost < 1e-8, "cost {}", f.cost);
        assert!(f.alpha_x_constrained);
        for (_, r) in &f.rows {
            assert!(r.iter().all(|r| r.abs() < 1e-4), "{r:?}");
        }
    }
}

#[test]
fn perturbed_data_give_a_finite_uncertainty() {
    let eos = dunite();
    let mut obs = synthetic(&eos, 0.3, 0.9, 1.06, &[500.0, 1000.0, 2000.0, 2500.0]);
    for (k, o) in obs.iter_mut().enumerate() {
        let s = if k % 2 == 0 { 1.02 } else { 0.98 };
        o.p_sh *= s;
        o.t_bp *= 2.0 - s;
    }
    let f = fit(&eos, &obs, FitSettings::default()).unwrap();
    let (sk, sa) = (f.sigma_kappa.unwrap(), f.sigma_alpha_x.unwrap());
    assert!(sk > 0.0 && sk < 0.5 && sa > 0.0 && sa < 0.5, "σ {sk} {sa}");
    assert!((f.kappa - 0.9).abs() < 0.2 && (f.alpha_x - 1.06).abs() < 0.1, "κ {} α_x {}", f.kappa, f.alpha_x);
    assert!(f.cost > 1e-5);
}

#[test]
fn cli_fits_a_csv_and_reports_bad_input() {
    let eos = dunite();
    let obs = synthetic(&eos, 0.3, 0.9, 1.06, &[500.0, 1000.0, 2000.0, 2500.0]);
    let mut csv = String::from("matrix_material,v_i,A_mi,phi_bi,P_sh,T_bp,phi_bf\n");
    for o in &obs {
        csv += &format!("dunite,{},0.5,{},{:e},{},{}\n", o.v_i, o.phi_bi, o.p_sh, o.t_bp, o.phi_bf);
    }
    csv += "serpentine,1000,0.5,0.3,1e9,500,0.1\n";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sweep.csv");
    std::fs::write(&path, &csv).unwrap();
    let p = path.to_str().unwrap();
    let (code, _, err) = mesoshock(&["fit", "compaction", p]);
    assert_eq!(code, 2);
    assert!(err.contains("--matrix-material") && err.contains("serpentine"), "{err}");
    let (code, out, err) = mesoshock(&["fit", "compaction", p, "--matrix-material", "dunite", "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((doc["kappa"].as_f64().unwrap() - 0.9).abs() < 0.009, "{out}");
    assert_eq!(doc["rows"].as_array().unwrap().len(), 4);
    // Slow impacts alone never reach the power-law regime: α_x is then unconstrained.
    let slow = synthetic(&eos, 0.3, 0.9, 1.06, &[300.0, 600.0]);
    let f = fit(&eos, &slow, FitSettings::default()).unwrap();
    assert!(!f.alpha_x_constrained && f.sigma_alpha_x.is_none());

    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "v_i,phi_bi,P_sh,phi_bf\n1000,0.3,1e9,0.1\n").unwrap();
    let (code, _, err) = mesoshock(&["fit", "compaction", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.csv") && err.contains("T_bp"), "{err}");
    std::fs::write(&bad, "v_i,phi_bi,P_sh,T_bp,phi_bf\n1000,0.3,1e9,500,0.1\n-5,0.3,1e9,500,0.1\n").unwrap();
    let (code, _, err) = mesoshock(&["fit", "compaction", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("line 3") && err.contains("v_i") && err.contains("-5"), "{err}");
}

/// A well-determined fit warns of nothing; one whose σ dwarfs κ (κ 1.39 ± 802, as
/// seen on fully compacted rows) is called ill-conditioned, with the runs to add.
#[test]
fn an_ill_conditioned_fit_is_named_with_the_runs_to_add() {
    let eos = dunite();
    let mut obs = synthetic(&eos, 0.3, 0.9, 1.06, &[500.0, 1000.0, 2000.0, 2500.0]);
    for (k, o) in obs.iter_mut().enumerate() {
        o.p_sh *= if k % 2 == 0 { 1.02 } else { 0.98 };
    }
    let f = fit(&eos, &obs, FitSettings::default()).unwrap();
    assert!(conditioning_warnings(&obs, &f).is_empty(), "{:?} (κ {} ± {:?})", conditioning_warnings(&obs, &f), f.kappa, f.sigma_kappa);
    let compacted: Vec<Observation> = [2000.0, 2500.0, 3000.0]
        .iter()
        .map(|&v| Observation { source: format!("v = {v}"), v_i: v, phi_bi: 0.5, p_sh: 3e9, t_bp: 900.0, phi_bf: 0.0 })
        .collect();
    let bad = Fit { kappa: 1.39, sigma_kappa: Some(802.0), alpha_x: 1.0, sigma_alpha_x: None, alpha_x_constrained: false, ..f.clone() };
    let w = conditioning_warnings(&compacted, &bad);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("ill-conditioned") && w[0].contains("1.390 ± 802") && w[0].contains("below 2000 m/s"), "{w:?}");
    let no_sigma = Fit { sigma_kappa: None, ..bad.clone() };
    assert!(conditioning_warnings(&compacted[..2], &no_sigma)[0].contains("no error estimate"));
    let narrow: Vec<Observation> = compacted.iter().map(|o| Observation { phi_bf: 0.1, ..o.clone() }).collect();
    assert!(conditioning_warnings(&narrow[..2], &bad)[0].contains("2000–2500 m/s only"));
}
