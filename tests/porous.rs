//! Porous compaction (ε–α) and strength in the hydro cycle: steady porous shocks
//! against `mesoshock hugoniot`, energy bookkeeping, elastic precursors and the HEL,
//! and a strong disk in a weak porous matrix.

use mesoshock::hydro::Solver;
use mesoshock::setup;
use std::process::Command;

#[path = "support/common.rs"]
mod common;
use common::solver;

/// `mesoshock hugoniot … --json` for a symmetric impact: (u_p, U_s, P, ρ, α, T).
fn hugoniot_symmetric(v: f64, phi: f64, alpha_x: f64) -> (f64, f64, f64, f64, f64, f64) {
    let out = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .args(["hugoniot", "--material", "dunite", "--porosity", &phi.to_string(), "--kappa", "0.98", "--eps-e", "-1e-5", "--alpha-x", &alpha_x.to_string()])
        .args(["--impact", &v.to_string(), "--flyer", "same", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &json[0];
    let f = |k: &str| p[k].as_f64().unwrap();
    (f("up"), f("us"), f("pressure"), f("density"), f("distension"), f("temperature"))
}

/// A 1D-like column of porous dunite moving at −u_p onto a rigid wall at x = 0: the
/// frame of a piston pushing into the target at u_p. The shocked material is at rest
/// on the grid, so only the front moves through it (in the frame of a symmetric
/// impact the flyer's shock would stand almost still on the grid, with all of the
/// flyer streaming through it).
fn porous_column(up: f64, phi: f64, alpha_x: f64, strength: bool, numerics: &str) -> String {
    let st = if strength { "strength = { preset = \"matrix\" }" } else { "" };
    format!(
        r#"
[numerics]
{numerics}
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

/// The shocked state behind a porous piston shock, in the frame of the target at
/// rest, and the initial state ahead of it.
struct Shocked {
    up: f64,
    us: f64,
    pressure: f64,
    alpha: f64,
    /// Specific internal energy gained, e − e₀ (J/kg).
    heat: f64,
    temperature: f64,
    /// Initial bulk density ρ00 and pressure P₀.
    rho00: f64,
    p0: f64,
}

/// Runs the column at piston speed `up`; `us_guess` (the Hugoniot's U_s) only sets
/// when to measure: the front has run 3 and 5 mm.
fn measure(up: f64, phi: f64, alpha_x: f64, strength: bool, us_guess: f64, numerics: &str) -> Shocked {
    let mut s = solver(&porous_column(up, phi, alpha_x, strength, numerics), &[]);
    let g = s.state.grid.clone();
    let alpha0 = 1.0 / (1.0 - phi);
    let far = g.c(g.nx as isize - 5, 0);
    let p_init = s.pressure();
    let (rho00, e0, p0) = {
        let m = s.materials.as_ref().unwrap();
        (m.density(0)[far], m.specific_energy(0)[far], p_init[g.nx - 5])
    };
    let grid_speed = us_guess - up; // of the front on the grid
    // The front: the last cell from the wall whose distension has dropped halfway.
    let front = |s: &Solver, a_sh: f64| {
        let m = s.materials.as_ref().unwrap();
        (0..g.nx as isize).rev().find(|&i| m.distension_field(0)[g.c(i, 0)] < 0.5 * (alpha0 + a_sh)).map(|i| g.xc(i) + 0.5 * g.dx).unwrap_or(f64::NAN)
    };
    let (t1, t2) = (3.0e-3 / grid_speed, 5.0e-3 / grid_speed);
    s.run_until(t1).unwrap();
    let a_mid = s.materials.as_ref().unwrap().distension_field(0)[g.c((1.5e-3 / g.dx) as isize, 0)];
    let f1 = front(&s, a_mid);
    s.run_until(t2).unwrap();
    let f2 = front(&s, a_mid);
    let us = (f2 - f1) / (t2 - t1) + up;
    let p = s.pressure();
    let m = s.materials.as_ref().unwrap();
    // Averages over 30–80 % of the shocked column, clear of the wall's start-up heating.
    let band: Vec<isize> = (0..g.nx as isize).filter(|&i| g.xc(i) > 0.3 * f2 && g.xc(i) < 0.8 * f2).collect();
    let mean = |f: &dyn Fn(isize) -> f64| band.iter().map(|&i| f(i)).sum::<f64>() / band.len() as f64;
    Shocked {
        up: up + mean(&|i| s.state.xvel0[g.n(i, 0)]),
        us,
        pressure: mean(&|i| p[i as usize]),
        alpha: mean(&|i| m.distension_field(0)[g.c(i, 0)]),
        heat: mean(&|i| m.specific_energy(0)[g.c(i, 0)]) - e0,
        temperature: mean(&|i| m.material_temperature(0, g.c(i, 0))),
        rho00,
        p0,
    }
}

/// One row of the comparison: simulated against `mesoshock hugoniot` at impact speed
/// `v` (u_p = v/2). Returns the worst relative difference of u_p, U_s, P, α, e − e₀
/// and T, and the porosity difference; prints the row with the strength run beside.
fn compare_row(v: f64, phi: f64, ax: f64, with_strength: bool, numerics: &str) -> (f64, f64) {
    let (up_h, us_h, p_h, rho_h, a_h, t_h) = hugoniot_symmetric(v, phi, ax);
    let sim = measure(up_h, phi, ax, false, us_h, numerics);
    // Hugoniot energy jump e − e₀ = ½ (P + P₀)(1/ρ00 − 1/ρ): all of it, the crushing
    // of the pores included, comes from the P dV work of the energy equation.
    let heat_h = 0.5 * (p_h + sim.p0) * (1.0 / sim.rho00 - 1.0 / rho_h);
    let st = with_strength.then(|| measure(up_h, phi, ax, true, us_h, numerics));
    let (phi_s, phi_h) = (1.0 - 1.0 / sim.alpha, 1.0 - 1.0 / a_h);
    let strength = st.map_or(String::from("-"), |t| format!("{:.3} GPa, {:.3}, {:.0} K", t.pressure / 1e9, 1.0 - 1.0 / t.alpha, t.temperature));
    eprintln!(
        "{v:5} {phi:.1} {ax:.2} | {:7.1} {up_h:7.1} | {:5.0} {us_h:5.0} | {:6.3} {:6.3} | {phi_s:.3} {phi_h:.3} | {:6.1} {:6.1} | {:5.0} {t_h:5.0} | {strength}",
        sim.up,
        sim.us,
        sim.pressure / 1e9,
        p_h / 1e9,
        sim.heat / 1e3,
        heat_h / 1e3,
        sim.temperature
    );
    let pairs = [(sim.up, up_h), (sim.us, us_h), (sim.pressure, p_h), (sim.alpha, a_h), (sim.heat, heat_h), (sim.temperature, t_h)];
    (pairs.iter().map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max), (phi_s - phi_h).abs())
}

const ROW_HEADER: &str =
    "   v   φ0   αx |  u_p sim/hug   |  U_s sim/hug | P (GPa) sim/hug | φ behind  | e−e0 (kJ/kg)  |  T (K) sim/hug | with strength: P, φ, T";

/// The acceptance matrix: 0.75–3 km/s, φ0 0.5 and 0.7, α_x 1 and 1.06 (κ 0.98,
/// ε_e −1e-5), each also with the matrix strength model on (reported beside).
/// About 15 min: `cargo test --release --test porous -- --ignored --nocapture`;
/// `PCASE=v,φ0,αx` runs one case. Three cases run in the default suite below.
#[test]
#[ignore]
fn porous_shocks_match_the_porous_hugoniot() {
    let (mut worst, mut worst_phi) = (0.0f64, 0.0f64);
    eprintln!("{ROW_HEADER}");
    // PNUMERICS="compaction_strain = 'cell'" runs the matrix with those scene keys.
    let numerics = std::env::var("PNUMERICS").unwrap_or_default();
    let only: Option<Vec<f64>> = std::env::var("PCASE").ok().map(|s| s.split(',').map(|x| x.parse().unwrap()).collect());
    for &phi in &[0.5, 0.7] {
        for &ax in &[1.0, 1.06] {
            for &v in &[750.0, 1000.0, 1500.0, 2000.0, 3000.0] {
                if only.as_ref().is_some_and(|o| (o[0], o[1], o[2]) != (v, phi, ax)) {
                    continue;
                }
                let (w, wp) = compare_row(v, phi, ax, true, &numerics);
                worst = worst.max(w);
                worst_phi = worst_phi.max(wp);
            }
        }
    }
    eprintln!("worst relative difference {:.2} %, worst porosity difference {worst_phi:.4}", 100.0 * worst);
    assert!(worst < 0.03, "worst relative difference {worst}");
    assert!(worst_phi < 0.02, "worst porosity difference {worst_phi}");
}

/// Three corners of the acceptance matrix in the default suite.
#[test]
fn porous_shocks_match_the_porous_hugoniot_three_cases() {
    eprintln!("{ROW_HEADER}");
    for (v, phi, ax) in [(750.0, 0.7, 1.06), (2000.0, 0.5, 1.0), (3000.0, 0.7, 1.06)] {
        let (w, wp) = compare_row(v, phi, ax, false, "");
        assert!(w < 0.03 && wp < 0.02, "v {v}, φ0 {phi}, α_x {ax}: worst relative difference {w}, porosity {wp}");
    }
}

/// A per-cell compaction strain and the pressure and motion gates (docs/physics.md
/// §3.10) leave a single material's steady porous shock on its Hugoniot, within the
/// same tolerances. (The step along the local slope does not: §3.10.)
#[test]
fn porous_shocks_with_a_cell_strain_and_gates_match_the_porous_hugoniot() {
    eprintln!("{ROW_HEADER}");
    let options = "compaction_strain = \"cell\"\ncompaction_gates = true";
    for (v, phi, ax) in [(750.0, 0.7, 1.06), (2000.0, 0.5, 1.0), (3000.0, 0.7, 1.06)] {
        let (w, wp) = compare_row(v, phi, ax, false, options);
        assert!(w < 0.03 && wp < 0.02, "v {v}, φ0 {phi}, α_x {ax}: worst relative difference {w}, porosity {wp}");
    }
}

/// The per-cell compaction strain on one mixed cell (docs/physics.md §3.10): a porous
/// matrix beside a solid grain at equal volumetric strain. The cell's strain takes
/// the matter's volume change less the volume-fraction mean of the solids' thermal
/// expansion; the matrix compacts only while that shared strain lies beyond ε*(α);
/// with the gates, a cell at rest or under tension does not compact, though its
/// strain accumulates.
#[test]
fn a_two_material_cell_shares_one_compaction_strain() {
    use mesoshock::config::EosSpec;
    use mesoshock::grid::Grid;
    use mesoshock::hydro::compaction::{CompactionHistory, GateFields};
    use mesoshock::hydro::materials::{MaterialState, MixedCellModel};
    use mesoshock::porosity::{EpsAlpha, EpsAlphaSpec};
    let g = Grid { nx: 1, ny: 1, dx: 1e-3, dy: 1e-3, x0: 0.0, y0: 0.0, window: None };
    let eos = setup::eos(&EosSpec::Table { table: "dunite".into() }, std::path::Path::new("."));
    let ea = EpsAlpha::try_from(EpsAlphaSpec { porosity: 0.7, eps_e: -1e-5, kappa: 0.98, alpha_x: 1.0, chi: 1.0 }).unwrap();
    let (theta_m, theta_c) = (2.0e-7, 1.0e-7);
    let build = |gates: bool| {
        let mut m = MaterialState::new(&g, vec!["matrix".into(), "grain".into()], vec![eos.clone(), eos.clone()], vec![None, None], MixedCellModel::default());
        m.set_porous(&g, 0, ea, theta_m);
        m.set_compaction_history(&g, CompactionHistory { cell_strain: true, local_slope: true, gates });
        m.set_thermal_expansion(1, theta_c);
        m
    };
    let k = g.c(0, 0);
    let (f_m, f_c) = (0.6, 0.4);
    // One step of the Lagrangian phase: both materials at the volumetric strain `d`,
    // heated by `de` (matrix) and `de / 10` (grain).
    let step = |m: &mut MaterialState, d: f64, de: f64, open: bool| {
        let (rho_m, rho_c) = (m.density(0)[k], m.density(1)[k]);
        let (e_m, e_c) = (m.specific_energy(0)[k], m.specific_energy(1)[k]);
        let l1 = m.level1_mut();
        (l1.vf[0][k], l1.rho[0][k], l1.e[0][k]) = (f_m, rho_m * (-d).exp(), e_m + de);
        (l1.vf[1][k], l1.rho[1][k], l1.e[1][k]) = (f_c, rho_c * (-d).exp(), e_c + 0.1 * de);
        let n = g.len();
        let (p, u) = (vec![if open { 1e9 } else { -1e6 }; n], vec![if open { 10.0 } else { 0.0 }; n]);
        m.compaction_with_history(&g, Some(GateFields { pressure: &p, xvel: &u, yvel: &u }));
        m.reset();
        (m.distension_field(0)[k], m.cell_compaction_strain()[k])
    };
    let init = |m: &mut MaterialState| {
        let l0 = m.level0_mut();
        (l0.vf[0][k], l0.rho[0][k], l0.e[0][k]) = (f_m, 3320.0 * 0.3, 1e4);
        (l0.vf[1][k], l0.rho[1][k], l0.e[1][k]) = (f_c, 3320.0, 1e4);
    };
    let mut m = build(false);
    init(&mut m);
    // Loading: the shared strain is ln(V1/V0) less Σ f θ Δe; α follows the curve of it.
    let (d, de) = (-0.02, 5e3);
    let mut eps = 0.0;
    for _ in 0..20 {
        let (a, e) = step(&mut m, d, de, true);
        eps += d - (f_m * theta_m * de + f_c * theta_c * 0.1 * de);
        assert!((e - eps).abs() < 1e-12, "cell strain {e} vs {eps}");
        assert!((a - ea.alpha_of_strain(eps)).abs() < 1e-9 * a, "α {a} vs the curve of the cell strain {}", ea.alpha_of_strain(eps));
    }
    let loaded = m.distension_field(0)[k];
    // Unloading by 0.1, then reloading by 0.1 at no heating: the strain comes back,
    // α does not move; past it the matrix compacts again.
    for d in [0.05, 0.05, -0.05, -0.05] {
        let (a, _) = step(&mut m, d, 0.0, true);
        assert!((a - loaded).abs() < 1e-12 * loaded, "no compaction below the previous strain: {a} vs {loaded}");
    }
    let (a, e) = step(&mut m, -0.05, 0.0, true);
    assert!(a < loaded && (a - ea.alpha_of_strain(e)).abs() < 1e-9 * a);
    // Gates: at rest or in tension the strain accumulates but α stays.
    let mut m = build(true);
    init(&mut m);
    let (a, e) = step(&mut m, -0.1, 0.0, false);
    assert_eq!(a, ea.alpha0, "a gated cell does not compact");
    assert!((e + 0.1).abs() < 1e-12, "its strain accumulates: {e}");
    // Opened, it compacts from its present α along the local slope, not to the curve.
    let (a, e) = step(&mut m, -0.05, 0.0, true);
    assert!((a - ea.alpha0 * (0.98 * -0.05f64).exp()).abs() < 1e-12 * a, "α {a}");
    assert!(a > ea.alpha_of_strain(e) + 0.1, "it stays on the less compacted side of the curve");
}

/// Analytic master curve of docs/physics.md §3.2 for χ = 1 (α_e = α0), written out
/// independently of the model code: exponential, power law, compacted.
fn master_curve(alpha0: f64, eps_e: f64, kappa: f64, alpha_x: f64, eps: f64) -> f64 {
    let eps_x = eps_e + (alpha_x / alpha0).ln() / kappa;
    let eps_c = eps_x + 2.0 * (1.0 - alpha_x) / (kappa * alpha_x);
    if eps > eps_e {
        alpha0
    } else if eps > eps_x {
        alpha0 * (kappa * (eps - eps_e)).exp()
    } else if eps > eps_c {
        1.0 + (alpha_x - 1.0) * ((eps_c - eps) / (eps_c - eps_x)).powi(2)
    } else {
        1.0
    }
}

/// The `compaction` stage on one homogeneous cell whose density is driven slowly:
/// loading to ε_v = −0.9, unloading to −0.6, reloading to −1.4. Loading follows the
/// analytic regimes, unloading keeps α, reloading is elastic until the curve is met;
/// α and dα/dε_v are continuous at ε_x; 1 ≤ α ≤ α0 throughout.
#[test]
fn a_homogeneous_cell_follows_the_eps_alpha_curve_loading_and_unloading() {
    use mesoshock::config::EosSpec;
    use mesoshock::grid::Grid;
    use mesoshock::hydro::materials::{MaterialState, MixedCellModel};
    let g = Grid { nx: 1, ny: 1, dx: 1e-3, dy: 1e-3, x0: 0.0, y0: 0.0, window: None };
    let eos = setup::eos(&EosSpec::Table { table: "dunite".into() }, std::path::Path::new("."));
    let (phi, eps_e, kappa, alpha_x) = (0.7, -1e-5, 0.98, 1.06);
    let alpha0 = 1.0 / (1.0 - phi);
    let mut m = MaterialState::new(&g, vec!["matrix".into()], vec![eos], vec![None], MixedCellModel::default());
    m.set_porous(
        &g,
        0,
        mesoshock::porosity::EpsAlpha::try_from(mesoshock::porosity::EpsAlphaSpec { porosity: phi, eps_e: eps_e, kappa: kappa, alpha_x: alpha_x, chi: 1.0 })
            .unwrap(),
        0.0,
    );
    let k = g.c(0, 0);
    let rho00 = 3320.0 / alpha0;
    let mut eps = 0.0f64;
    let mut path = Vec::new();
    let step = |m: &mut MaterialState, eps: &mut f64, d: f64| {
        let l0 = m.level0_mut();
        (l0.vf[0][k], l0.rho[0][k]) = (1.0, rho00 * (-*eps).exp());
        let l1 = m.level1_mut();
        (l1.vf[0][k], l1.rho[0][k]) = (1.0, rho00 * (-(*eps + d)).exp());
        m.compaction(&g);
        m.reset();
        *eps += d;
        m.distension_field(0)[k]
    };
    let de = 1e-4;
    while eps > -0.9 {
        let a = step(&mut m, &mut eps, -de);
        let exact = master_curve(alpha0, eps_e, kappa, alpha_x, eps);
        assert!((a - exact).abs() < 1e-9 * exact, "loading ε {eps}: α {a} vs {exact}");
        path.push((eps, a));
    }
    let a_peak = m.distension_field(0)[k];
    while eps < -0.6 {
        let a = step(&mut m, &mut eps, de);
        assert_eq!(a, a_peak, "unloading at ε {eps} changed α");
    }
    while eps > -1.4 {
        let a = step(&mut m, &mut eps, -de);
        let exact = master_curve(alpha0, eps_e, kappa, alpha_x, eps).min(a_peak);
        assert!((a - exact).abs() < 1e-9 * exact, "reloading ε {eps}: α {a} vs {exact}");
        assert!((1.0..=alpha0).contains(&a));
        path.push((eps, a));
    }
    assert_eq!(m.distension_field(0)[k], 1.0, "fully compacted beyond ε_c");
    // continuity of α and of the slope at ε_x (≈ −1.17), from the recorded path
    let eps_x = eps_e + (alpha_x / alpha0).ln() / kappa;
    let i = path.iter().position(|&(e, _)| e < eps_x).unwrap();
    let slope = |j: usize| (path[j - 1].1 - path[j + 1].1) / (path[j - 1].0 - path[j + 1].0);
    let (before, after) = (slope(i - 3), slope(i + 3));
    assert!((path[i].1 - path[i - 1].1).abs() < 2.0 * kappa * alpha_x * de, "α jumps at ε_x");
    assert!((before - kappa * alpha_x).abs() < 0.01 && (after - kappa * alpha_x).abs() < 0.01, "slopes {before} {after}, κα_x = {}", kappa * alpha_x);
}

/// Dense dunite with chondrule strength moving at −u onto a rigid wall at x = 0
/// (the frame of a piston pushing at u): an elastic precursor at the longitudinal
/// speed, then the plastic shock.
fn strong_column(u: f64) -> String {
    format!(
        r#"
[grid]
cells = [1600, 2]
size = [0.008, 1e-5]
[time]
end = 1.0
[boundary]
x_low = "free_slip"
x_high = "outflow"
[[materials]]
name = "chondrule"
eos = {{ type = "table", table = "dunite" }}
strength = {{ preset = "chondrule" }}
[initial.background]
material = "chondrule"
density = 3320.0
pressure = 1.0e5
velocity = [{v}, 0.0]
"#,
        v = -u
    )
}

/// Compressive longitudinal stress σ = P − s_xx (Pa) of every interior cell of row 0.
fn longitudinal_stress(s: &mut Solver) -> Vec<f64> {
    let p = s.pressure();
    let g = s.state.grid.clone();
    let st = s.materials.as_ref().unwrap().stress().expect("strength on");
    (0..g.nx as isize).map(|i| p[i as usize] - st.sxx[g.c(i, 0)]).collect()
}

/// Runs a strong column at piston speed `u` and returns (c_L of the state ahead,
/// σ_HEL of docs/physics.md §8, the σ profile at the end, the speed of the level
/// `level` (Pa) between two times, and the grid).
fn precursor_run(u: f64, level: impl Fn(f64) -> f64) -> (f64, f64, Vec<f64>, f64, f64, mesoshock::grid::Grid) {
    use mesoshock::strength::{StrengthParams, shear_modulus, yield_strength};
    let mut s = solver(&strong_column(u), &[]);
    let g = s.state.grid.clone();
    let _ = s.pressure();
    let m = s.materials.as_ref().unwrap();
    let k0 = g.c(g.nx as isize - 10, 0);
    let (rho, c) = (m.density(0)[k0], m.sound_speed(0)[k0]);
    let bulk = rho * c * c;
    let params = StrengthParams::chondrule();
    let shear = shear_modulus(bulk, params.poisson);
    let c_l = ((bulk + 4.0 * shear / 3.0) / rho).sqrt();
    // HEL: bisection on the uniaxial elastic strain ε where √J2 = (2/√3) G ε meets Y(K ε)
    let excess = |eps: f64| 2.0 / 3f64.sqrt() * shear * eps - yield_strength(bulk * eps, 0.0, 300.0, &params);
    let (lo, _) = mesoshock::roots::bisect(0.0, 0.2, 100, mesoshock::roots::never, |eps| !(excess(eps) > 0.0));
    let sigma_hel = (bulk + 4.0 * shear / 3.0) * lo;
    let at = level(sigma_hel);
    let front = |sig: &[f64]| (0..sig.len()).rev().find(|&i| sig[i] > at).map(|i| g.xc(i as isize) + 0.5 * g.dx).unwrap();
    let (t1, t2) = (3.0e-3 / (c_l - u), 6.0e-3 / (c_l - u));
    s.run_until(t1).unwrap();
    let f1 = front(&longitudinal_stress(&mut s));
    s.run_until(t2).unwrap();
    let sig = longitudinal_stress(&mut s);
    let f2 = front(&sig);
    (c_l, sigma_hel, sig, (f2 - f1) / (t2 - t1) + u, f2, g)
}

/// A weak elastic wave (30 m/s, below the HEL) runs at c_L = √((K + 4G/3)/ρ) of the
/// state ahead (within 2 %; finite amplitude stiffens it slightly). A 600 m/s impact
/// gives an elastic precursor whose amplitude is the Hugoniot elastic limit of
/// docs/physics.md §8 with the pressure-dependent yield strength (within 5 %), followed
/// by the slower plastic shock.
#[test]
fn elastic_precursor_speed_and_hugoniot_elastic_limit() {
    let u_weak = 30.0;
    // amplitude of a weak elastic wave ρ c_L u ≈ 0.9 GPa; its half-height point
    let (c_l, _, sig, speed, _, _) = precursor_run(u_weak, |_| 0.5 * 3320.0 * 9.0e3 * u_weak);
    let amplitude = sig[20];
    eprintln!("weak wave: {speed:.0} m/s against c_L {c_l:.0} m/s ({:+.2} %), amplitude {:.3} GPa", 100.0 * (speed / c_l - 1.0), amplitude / 1e9);
    assert!((speed / c_l - 1.0).abs() < 0.02);
    let (_, sigma_hel, sig, speed, f2, g) = precursor_run(600.0, |hel| 0.5 * hel);
    // Plateau: between 0.25 and 0.75 mm behind the precursor front.
    let plateau: Vec<f64> = (0..g.nx).filter(|&i| (f2 - g.xc(i as isize)) > 0.25e-3 && (f2 - g.xc(i as isize)) < 0.75e-3).map(|i| sig[i]).collect();
    let hel = plateau.iter().sum::<f64>() / plateau.len() as f64;
    let spread = plateau.iter().fold(0.0f64, |a, &x| a.max((x - hel).abs())) / hel;
    eprintln!(
        "600 m/s: precursor {speed:.0} m/s; HEL {:.3} GPa (formula {:.3} GPa, {:+.2} %), plateau spread {:.1} %; behind the plastic shock {:.2} GPa",
        hel / 1e9,
        sigma_hel / 1e9,
        100.0 * (hel / sigma_hel - 1.0),
        100.0 * spread,
        sig[20] / 1e9
    );
    assert!((hel / sigma_hel - 1.0).abs() < 0.05);
    assert!(spread < 0.02, "the precursor has a plateau");
    assert!(sig[20] > 1.5 * sigma_hel, "the plastic shock behind carries more than the HEL");
}

/// A strong dense disk (chondrule parameters, radius 0.25 mm, 10 cells per radius)
/// in a weak 70 %-porous dunite matrix, all moving at −u_p onto a rigid wall: the
/// frame of a symmetric impact at v = 2 u_p.
fn disk_in_matrix(up: f64) -> String {
    format!(
        r#"
[grid]
cells = [160, 60]
size = [4.0e-3, 1.5e-3]
[time]
end = 1.0
[boundary]
x_low = "free_slip"
x_high = "outflow"
[[materials]]
name = "matrix"
eos = {{ type = "table", table = "dunite" }}
porosity = {{ porosity = 0.7, kappa = 0.98, eps_e = -1e-5 }}
strength = {{ preset = "matrix" }}
[[materials]]
name = "chondrule"
eos = {{ type = "table", table = "dunite" }}
strength = {{ preset = "chondrule" }}
[initial.background]
material = "matrix"
pressure = 1.0e5
velocity = [{v}, 0.0]
[[initial.regions]]
disk = {{ centre = [1.5e-3, 0.75e-3], radius = 0.25e-3 }}
state = {{ material = "chondrule", density = 3320.0, pressure = 1.0e5, velocity = [{v}, 0.0] }}
"#,
        v = -up
    )
}

/// Area (m² per unit depth) and the ratio of the extent along the shock to the
/// extent across it, √(I_xx/I_yy) from the central second moments, of material `m`.
fn area_and_aspect(s: &Solver, m: usize) -> (f64, f64) {
    let g = &s.state.grid;
    let vf = &s.materials.as_ref().unwrap().volume_fraction(m);
    let da = g.dx * g.dy;
    let (mut a, mut sx, mut sy) = (0.0, 0.0, 0.0);
    let cells = || (0..g.ny as isize).flat_map(|j| (0..g.nx as isize).map(move |i| (i, j)));
    for (i, j) in cells() {
        let w = vf[g.c(i, j)] * da;
        a += w;
        sx += w * g.xc(i);
        sy += w * g.yc(j);
    }
    let (cx, cy) = (sx / a, sy / a);
    let (mut ixx, mut iyy) = (0.0, 0.0);
    for (i, j) in cells() {
        let w = vf[g.c(i, j)] * da;
        ixx += w * (g.xc(i) - cx).powi(2);
        iyy += w * (g.yc(j) - cy).powi(2);
    }
    (a, (ixx / iyy).sqrt())
}

/// At a 0.75 km/s impact the chondrule keeps its area within 1 % and stays nearly
/// circular; at 2 km/s it is measurably shortened along the shock.
#[test]
fn a_strong_disk_in_a_porous_matrix_keeps_its_shape_at_low_speed() {
    let mut aspects = Vec::new();
    let matrix = mesoshock::analysis::Hugoniot::new(
        mesoshock::eos::Eos::Table(mesoshock::eos::library::load("dunite", std::path::Path::new(".")).unwrap()),
        Some(
            mesoshock::porosity::EpsAlpha::try_from(mesoshock::porosity::EpsAlphaSpec { porosity: 0.7, eps_e: -1e-5, kappa: 0.98, alpha_x: 1.0, chi: 1.0 })
                .unwrap(),
        ),
    )
    .unwrap()
    .with_thermal_strain();
    for v in [750.0, 2000.0] {
        let up = 0.5 * v;
        let us = matrix.at_up(up).unwrap().us;
        let mut s = solver(&disk_in_matrix(up), &[]);
        let (a0, asp0) = area_and_aspect(&s, 1);
        // the shock meets the disk centre at 1.5 mm / U_s and leaves it 3 radii behind
        let t_end = (1.5e-3 + 0.75e-3 * us / (us - up)) / us;
        let mut asp_min = asp0;
        for n in 1..=40 {
            s.run_until(t_end * n as f64 / 40.0).unwrap();
            asp_min = asp_min.min(area_and_aspect(&s, 1).1);
        }
        let (a1, asp1) = area_and_aspect(&s, 1);
        eprintln!(
            "v {v} m/s: disk area {:+.3} %, aspect (along/across the shock) {asp0:.4} -> {asp1:.4} at the end, least {asp_min:.4} while the shock crosses",
            100.0 * (a1 / a0 - 1.0)
        );
        aspects.push((a1 / a0, asp1 / asp0, asp_min / asp0));
    }
    let (area_slow, aspect_slow, dip_slow) = aspects[0];
    let (_, aspect_fast, dip_fast) = aspects[1];
    assert!((area_slow - 1.0).abs() < 0.01, "area change {area_slow}");
    assert!((aspect_slow - 1.0).abs() < 0.005 && dip_slow > 0.995, "0.75 km/s: aspect {aspect_slow}, least {dip_slow}");
    // At 2 km/s the disk is shortened along the shock while it is loaded, by several
    // times more than at 0.75 km/s; most of it is elastic and recovers behind the shock.
    // (0.84 % with the compaction strain free of thermal expansion, the default: the
    // matrix then compacts fully at a lower pressure than the 1 %+ it needed before.)
    assert!(dip_fast < 0.995 && 1.0 - dip_fast > 4.0 * (1.0 - dip_slow), "2 km/s: least aspect {dip_fast} (0.75 km/s: {dip_slow})");
    assert!(aspect_fast < aspect_slow, "2 km/s ends flatter: {aspect_fast} vs {aspect_slow}");
}

/// A one-material scene with the given material keys (porosity, strength or none).
fn one_material(extra: &str) -> String {
    format!(
        r#"
[grid]
cells = [20, 2]
size = [0.002, 2e-4]
[time]
end = 1e-7
[[materials]]
name = "rock"
eos = {{ type = "table", table = "dunite" }}
{extra}
[initial.background]
material = "rock"
density = 1000.0
pressure = 1.0e5
"#
    )
}

/// Only the stages some material needs: no strength stage without strength, no
/// compaction without a porous material, no void-node work in a single-material
/// scene without void.
#[test]
fn stage_list_holds_only_what_the_materials_need() {
    let names = |extra: &str| -> Vec<&'static str> {
        let text = one_material(extra).replace("density = 1000.0\n", if extra.contains("porosity") { "" } else { "density = 3320.0\n" });
        solver(&text, &[]).stages().iter().map(|s| s.name()).collect()
    };
    let hydro = names("");
    assert!(!hydro.contains(&"strength") && !hydro.contains(&"compaction") && !hydro.contains(&"void_nodes"), "{hydro:?}");
    let porous = names("porosity = { porosity = 0.7 }");
    assert!(porous.contains(&"compaction") && !porous.contains(&"strength"), "{porous:?}");
    let strong = names("strength = { preset = \"chondrule\" }");
    assert!(strong.contains(&"strength") && !strong.contains(&"compaction"), "{strong:?}");
    let both = names("porosity = { porosity = 0.7 }\nstrength = { preset = \"matrix\" }");
    assert!(both.contains(&"strength") && both.contains(&"compaction"), "{both:?}");
}

/// Bad porosity or strength parameters: exit code 2 and one line naming the file, the
/// key and the value, with what is allowed.
#[test]
fn bad_compaction_and_strength_parameters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("porosity = { porosity = 1.2 }", vec!["bad.toml", "porosity", "1.2", "[0, 1)"]),
        ("porosity = { porosity = 0.7, kappa = -1.0 }", vec!["kappa", "-1", "> 0"]),
        ("porosity = { porosity = 0.7, eps_e = 0.01 }", vec!["eps_e", "0.01"]),
        ("porosity = { porosity = 0.7, alpha_x = 5.0 }", vec!["alpha_x", "5"]),
        ("porosity = { porosity = 0.7, chi = 0.0 }", vec!["chi", "(0, 1]"]),
        ("strength = { preset = \"chondrule\", poisson = 0.6 }", vec!["poisson", "0.6"]),
        ("strength = { preset = \"granite\" }", vec!["preset", "granite", "chondrule"]),
        ("strength = { preset = \"matrix\", cohesion = -5.0 }", vec!["cohesion", "-5"]),
    ];
    for (extra, want) in cases {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, one_material(extra)).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_mesoshock")).arg("check").arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{extra}: one line, got {err}");
        for w in want {
            assert!(err.contains(w), "{extra}: `{w}` missing in {err}");
        }
    }
}
