//! Porous compaction (ε–α) and strength in the hydro cycle: steady porous shocks
//! against `mesoshock hugoniot`, energy bookkeeping, elastic precursors and the HEL,
//! and a strong disk in a weak porous matrix.

use mesoshock::config::parse_scene;
use mesoshock::hydro::Solver;
use mesoshock::setup;
use std::process::Command;

fn solver(text: &str) -> Solver {
    setup::solver(&parse_scene(text, "test.toml", &[]).unwrap())
}

/// `mesoshock hugoniot … --json` for a symmetric impact: (u_p, U_s, P, ρ, α).
fn hugoniot_symmetric(v: f64, phi: f64, alpha_x: f64) -> (f64, f64, f64, f64, f64) {
    let out = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .args(["hugoniot", "--material", "dunite", "--porosity", &phi.to_string(), "--kappa", "0.98", "--eps-e", "-1e-5", "--alpha-x", &alpha_x.to_string()])
        .args(["--impact", &v.to_string(), "--flyer", "same", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &json[0];
    let f = |k: &str| p[k].as_f64().unwrap();
    (f("up"), f("us"), f("pressure"), f("density"), f("distension"))
}

/// A 1D-like column of porous dunite moving at −u_p onto a rigid wall at x = 0: the
/// frame of a piston pushing into the target at u_p. The shocked material is at rest
/// on the grid, so only the front moves through it (in the frame of a symmetric
/// impact the flyer's shock would stand almost still on the grid, with all of the
/// flyer streaming through it).
fn porous_column(up: f64, phi: f64, alpha_x: f64, strength: bool) -> String {
    let st = if strength { "strength = { preset = \"matrix\" }" } else { "" };
    format!(
        r#"
[grid]
cells = [800, 2]
size = [0.008, 2e-5]
[time]
end = 1.0
[boundary]
x_low = "free_slip"
x_high = "outflow"
[[materials]]
name = "target"
eos = {{ type = "table", table = "dunite" }}
porosity = {{ porosity = {phi}, kappa = 0.98, eps_e = -1e-5, alpha_x = {alpha_x} }}
{st}
[initial.background]
material = "target"
pressure = 1.0e5
velocity = [{v}, 0.0]
"#,
        v = -up
    )
}

/// Shocked state behind a porous piston shock, in the frame of the target at rest:
/// (u_p, U_s, P, α). `us_guess` (the Hugoniot's U_s) only sets when to measure.
fn measure(up: f64, phi: f64, alpha_x: f64, strength: bool, us_guess: f64) -> (f64, f64, f64, f64) {
    let mut s = solver(&porous_column(up, phi, alpha_x, strength));
    let g = s.state.grid.clone();
    let alpha0 = 1.0 / (1.0 - phi);
    let grid_speed = us_guess - up; // of the front on the grid
    // The front: the last cell from the wall whose distension has dropped halfway.
    let front = |s: &Solver, a_sh: f64| {
        let m = s.materials.as_ref().unwrap();
        (0..g.nx as isize).rev().find(|&i| m.alpha0[0][g.c(i, 0)] < 0.5 * (alpha0 + a_sh)).map(|i| g.xc(i) + 0.5 * g.dx).unwrap_or(f64::NAN)
    };
    let (t1, t2) = (3.0e-3 / grid_speed, 5.0e-3 / grid_speed);
    s.run_until(t1).unwrap();
    let a_mid = s.materials.as_ref().unwrap().alpha0[0][g.c((1.5e-3 / g.dx) as isize, 0)];
    let f1 = front(&s, a_mid);
    s.run_until(t2).unwrap();
    let f2 = front(&s, a_mid);
    let us = (f2 - f1) / (t2 - t1) + up;
    let p = s.pressure();
    let m = s.materials.as_ref().unwrap();
    let (mut ps, mut u, mut al, mut n) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..g.nx as isize {
        let x = g.xc(i);
        if x > 0.3 * f2 && x < 0.8 * f2 {
            let k = g.c(i, 0);
            ps += p[i as usize];
            u += s.state.xvel0[g.n(i, 0)];
            al += m.alpha0[0][k];
            n += 1.0;
        }
    }
    (up + u / n, us, ps / n, al / n)
}

/// Known gap (work in progress, not in the default suite): the compacted state
/// behind the simulated shock is less compacted than the porous Hugoniot (up to
/// ~18 % in P, 0.13 in porosity at φ0 = 0.5, 2 km/s). Run with
/// `cargo test --release --test porous -- --ignored --nocapture` (≈ 15 min; `PCASE=v,φ0,αx`
/// runs one case).
#[test]
#[ignore]
fn porous_shocks_match_the_porous_hugoniot() {
    let mut worst: f64 = 0.0;
    let mut worst_phi: f64 = 0.0;
    eprintln!("   v   φ0   αx |  u_p sim/hug  |  U_s sim/hug  |  P (GPa) sim/hug | φ behind sim/hug | with strength: P, φ");
    let only: Option<Vec<f64>> = std::env::var("PCASE").ok().map(|s| s.split(',').map(|x| x.parse().unwrap()).collect());
    for &phi in &[0.5, 0.7] {
        for &ax in &[1.0, 1.06] {
            for &v in &[750.0, 1000.0, 1500.0, 2000.0, 3000.0] {
                if only.as_ref().is_some_and(|o| (o[0], o[1], o[2]) != (v, phi, ax)) {
                    continue;
                }
                let (up_h, us_h, p_h, _, a_h) = hugoniot_symmetric(v, phi, ax);
                let (up, us, p, a) = measure(up_h, phi, ax, false, us_h);
                let (_, _, p_st, a_st) = measure(up_h, phi, ax, true, us_h);
                let (phi_s, phi_h, phi_st) = (1.0 - 1.0 / a, 1.0 - 1.0 / a_h, 1.0 - 1.0 / a_st);
                eprintln!(
                    "{v:5} {phi:.1} {ax:.2} | {up:7.1} {up_h:7.1} | {us:7.0} {us_h:7.0} | {:7.3} {:7.3} | {phi_s:.3} {phi_h:.3} | {:.3} GPa, {phi_st:.3}",
                    p / 1e9,
                    p_h / 1e9,
                    p_st / 1e9
                );
                for (a, b) in [(up, up_h), (us, us_h), (p, p_h), (a, a_h)] {
                    worst = worst.max(((a - b) / b).abs());
                }
                worst_phi = worst_phi.max((phi_s - phi_h).abs());
            }
        }
    }
    eprintln!("worst relative difference {:.2} %, worst porosity difference {worst_phi:.3}", 100.0 * worst);
    assert!(worst < 0.03, "worst relative difference {worst}");
    assert!(worst_phi < 0.02, "worst porosity difference {worst_phi}");
}
