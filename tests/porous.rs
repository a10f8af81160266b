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

fn porous_column(v: f64, phi: f64, alpha_x: f64, strength: bool) -> String {
    let st = if strength { "strength = { preset = \"matrix\" }" } else { "" };
    format!(
        r#"
[grid]
cells = [800, 2]
size = [0.008, 2e-5]
[time]
end = 1.0
[boundary]
x_low = "outflow"
x_high = "outflow"
[[materials]]
name = "flyer"
eos = {{ type = "table", table = "dunite" }}
porosity = {{ porosity = {phi}, kappa = 0.98, eps_e = -1e-5, alpha_x = {alpha_x} }}
{st}
[[materials]]
name = "target"
eos = {{ type = "table", table = "dunite" }}
porosity = {{ porosity = {phi}, kappa = 0.98, eps_e = -1e-5, alpha_x = {alpha_x} }}
{st}
[initial.background]
material = "target"
pressure = 1.0e5
[[initial.regions]]
half_plane = {{ normal = [1.0, 0.0], offset = 0.002 }}
state = {{ material = "flyer", pressure = 1.0e5, velocity = [{v}, 0.0] }}
"#
    )
}

/// Shocked state of the target in a symmetric porous impact: (u_p, U_s, P, α).
fn measure(v: f64, phi: f64, alpha_x: f64, strength: bool, us_guess: f64) -> (f64, f64, f64, f64) {
    let mut s = solver(&porous_column(v, phi, alpha_x, strength));
    let g = s.state.grid.clone();
    let alpha0 = 1.0 / (1.0 - phi);
    // Shock front: the first cell (from the right) of the target whose distension has
    // dropped halfway to the shocked value.
    let front = |s: &Solver, a_sh: f64| {
        let m = s.materials.as_ref().unwrap();
        (0..g.nx as isize).rev().find(|&i| m.vf0[1][g.c(i, 0)] > 0.5 && m.alpha0[1][g.c(i, 0)] < 0.5 * (alpha0 + a_sh)).map(|i| g.xc(i)).unwrap_or(f64::NAN)
    };
    // Run until the shock has gone ~3.5 mm, then measure over the next 1 mm.
    let t1 = 3.5e-3 / us_guess;
    let t2 = 4.5e-3 / us_guess;
    s.run_until(t1).unwrap();
    let m = s.materials.as_ref().unwrap();
    let x_c = 0.002 + 0.5 * v * t1;
    let a_mid = m.alpha0[1][g.c(((x_c + 0.5 * (0.002 + us_guess * t1 - x_c)) / g.dx) as isize, 0)];
    let f1 = front(&s, a_mid);
    s.run_until(t2).unwrap();
    let f2 = front(&s, a_mid);
    let us = (f2 - f1) / (t2 - t1);
    let p = s.pressure();
    let m = s.materials.as_ref().unwrap();
    let (x_c, x_s) = (0.002 + 0.5 * v * t2, f2);
    let (mut ps, mut us_p, mut al, mut n) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..g.nx as isize {
        let x = g.xc(i);
        let k = g.c(i, 0);
        if x > x_c + 0.3 * (x_s - x_c) && x < x_c + 0.8 * (x_s - x_c) && m.vf0[1][k] > 0.99 {
            ps += p[i as usize];
            us_p += s.state.xvel0[g.n(i, 0)];
            al += m.alpha0[1][k];
            n += 1.0;
        }
    }
    (us_p / n, us, ps / n, al / n)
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
                let (up, us, p, a) = measure(v, phi, ax, false, us_h);
                let (_, _, p_st, a_st) = measure(v, phi, ax, true, us_h);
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
