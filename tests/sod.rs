//! Sod shock tube along x, along y and rotated by 45°, against the exact Riemann
//! solution: L1 density errors at three resolutions and the observed order.

#[path = "support/riemann.rs"]
mod riemann;

use mesoshock::scenes::parse_scene;
use mesoshock::setup;
use riemann::{GasState, RiemannSolution};

fn sod_scene(nx: usize, ny: usize, lx: f64, ly: f64, interface: &str, t_end: f64, bx: &str, by: &str) -> String {
    format!(
        r#"
[grid]
cells = [{nx}, {ny}]
size = [{lx}, {ly}]
[time]
end = {t_end}
[boundary]
x_low = "{bx}"
x_high = "{bx}"
y_low = "{by}"
y_high = "{by}"
[[materials]]
name = "gas"
eos = {{ type = "ideal_gas", gamma = 1.4 }}
[initial.background]
material = "gas"
density = 0.125
pressure = 0.1
[[initial.regions]]
half_plane = {interface}
state = {{ material = "gas", density = 1.0, pressure = 1.0 }}
"#
    )
}

fn exact() -> RiemannSolution {
    RiemannSolution::solve(GasState { rho: 1.0, u: 0.0, p: 1.0, gamma: 1.4, p_inf: 0.0 }, GasState { rho: 0.125, u: 0.0, p: 0.1, gamma: 1.4, p_inf: 0.0 })
        .unwrap()
}

/// Position where `profile` (x, ρ) crosses `level`, scanning from the right.
fn crossing_from_right(profile: &[(f64, f64)], level: f64) -> f64 {
    for w in profile.windows(2).rev() {
        let ((x0, d0), (x1, d1)) = (w[0], w[1]);
        if (d0 - level) * (d1 - level) <= 0.0 && d0 != d1 {
            return x0 + (level - d0) / (d1 - d0) * (x1 - x0);
        }
    }
    f64::NAN
}

/// Shock and contact positions of a computed Sod profile: where the density falls
/// through the midpoints of the two jumps.
fn fronts(profile: &[(f64, f64)], sol: &RiemannSolution) -> (f64, f64) {
    let shock = crossing_from_right(profile, 0.5 * (sol.rho_star_right + 0.125));
    let right_of_shock: Vec<(f64, f64)> = profile.iter().copied().filter(|p| p.0 < shock - 0.02).collect();
    let contact = crossing_from_right(&right_of_shock, 0.5 * (sol.rho_star_left + sol.rho_star_right));
    (shock, contact)
}

/// L1 error of density along x (1-D tube), per unit length.
fn sod_x(n: usize, along_y: bool) -> f64 {
    let text = if along_y {
        sod_scene(4, n, 4.0 / n as f64, 1.0, "{ normal = [0.0, 1.0], offset = 0.5 }", 0.25, "free_slip", "free_slip")
    } else {
        sod_scene(n, 4, 1.0, 4.0 / n as f64, "{ normal = [1.0, 0.0], offset = 0.5 }", 0.25, "free_slip", "free_slip")
    };
    let ov: Vec<String> = std::env::var("SOD_SET").map(|v| v.split(';').map(String::from).collect()).unwrap_or_default();
    let scene = parse_scene(&text, "sod.toml", &ov).unwrap();
    let mut solver = setup::solver(&scene);
    solver.run_until(0.25).unwrap();
    let g = &solver.state.grid;
    let sol = exact();
    let dx = 1.0 / n as f64;
    let edges: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
    let ex = riemann::cell_averaged_density(&sol, 0.5, 0.25, &edges, dx);
    let mut err = 0.0;
    for k in 0..n {
        let (i, j) = if along_y { (1, k as isize) } else { (k as isize, 1) };
        err += (solver.state.density0[g.c(i, j)] - ex[k]).abs() * dx;
    }
    if n == 400 && !along_y {
        let profile: Vec<(f64, f64)> = (0..n).map(|k| ((k as f64 + 0.5) * dx, solver.state.density0[g.c(k as isize, 1)])).collect();
        let (shock, contact) = fronts(&profile, &sol);
        let (xs, xc) = (0.5 + sol.right_shock_speed().unwrap() * 0.25, 0.5 + sol.contact_speed() * 0.25);
        eprintln!("Sod x 400: shock at {shock:.5} (exact {xs:.5}), contact at {contact:.5} (exact {xc:.5}), cell {dx}");
        assert!((shock - xs).abs() <= 2.0 * dx && (contact - xc).abs() <= 2.0 * dx);
    }
    // The other rows must be identical to this one (1-D problem).
    for r in 0..4isize {
        for k in 0..n as isize {
            let (a, b) = if along_y { (g.c(r, k), g.c(1, k)) } else { (g.c(k, r), g.c(k, 1)) };
            assert_eq!(solver.state.density0[a], solver.state.density0[b]);
        }
    }
    err
}

/// Least-squares slope of log2(L1) against log2(N) over the resolutions 100, 200, 400.
fn order(errs: &[f64]) -> f64 {
    (errs[0] / errs[errs.len() - 1]).log2() / (errs.len() - 1) as f64
}

#[test]
fn sod_along_x_converges() {
    let errs: Vec<f64> = [100, 200, 400].iter().map(|&n| sod_x(n, false)).collect();
    let p = order(&errs);
    eprintln!("Sod x: L1 = {errs:?}, fitted order {p:.2}, last pair {:.2}", (errs[1] / errs[2]).log2());
    assert!(p >= 0.8, "order {p}");
    // A front displaced by two cells costs its jump × 2Δx: 0.16·0.005 + 0.14·0.005.
    assert!(errs[2] < 1.5e-3, "L1(400) = {}", errs[2]);
}

#[test]
fn sod_along_y_matches_along_x() {
    let ex: Vec<f64> = [100, 200, 400].iter().map(|&n| sod_x(n, false)).collect();
    let ey: Vec<f64> = [100, 200, 400].iter().map(|&n| sod_x(n, true)).collect();
    eprintln!("Sod y: L1 = {ey:?}, order {:.2}", order(&ey));
    for (a, b) in ex.iter().zip(&ey) {
        assert!((a - b).abs() <= 1e-9 * a, "x {a} vs y {b}");
    }
}

/// Sod rotated by 45° on a square N × N grid: interface x + y = 1, t = 0.15. Cells in
/// the band |x − y| < 0.2 around the diagonal are compared with the exact solution in
/// the normal coordinate s = (x + y − 1)/√2; the edges' zero-gradient boundaries do
/// not reach that band by t = 0.15 (signals travel at most |u| + c < 2.2).
fn sod_rotated(n: usize) -> (f64, f64, f64) {
    let text = sod_scene(n, n, 1.0, 1.0, "{ normal = [1.0, 1.0], offset = 1.0 }", 0.15, "outflow", "outflow");
    let scene = parse_scene(&text, "sod45.toml", &[]).unwrap();
    let mut solver = setup::solver(&scene);
    solver.run_until(0.15).unwrap();
    let g = solver.state.grid.clone();
    let sol = exact();
    let dx = 1.0 / n as f64;
    let (mut err, mut cnt) = (0.0, 0.0);
    let sub = 8;
    for j in 0..n as isize {
        for i in 0..n as isize {
            if (g.xc(i) - g.yc(j)).abs() >= 0.2 {
                continue;
            }
            let mut ex = 0.0;
            for b in 0..sub {
                for a in 0..sub {
                    let x = g.xn(i) + (a as f64 + 0.5) / sub as f64 * dx;
                    let y = g.yn(j) + (b as f64 + 0.5) / sub as f64 * dx;
                    ex += sol.sample((x + y - 1.0) / 2f64.sqrt() / 0.15).rho;
                }
            }
            ex /= (sub * sub) as f64;
            err += (solver.state.density0[g.c(i, j)] - ex).abs();
            cnt += 1.0;
        }
    }
    // Fronts along the diagonal x = y, in the normal coordinate s.
    let profile: Vec<(f64, f64)> = (0..n as isize).map(|i| ((2.0 * g.xc(i) - 1.0) / 2f64.sqrt(), solver.state.density0[g.c(i, i)])).collect();
    let (shock, contact) = fronts(&profile, &sol);
    (err / cnt, shock - sol.right_shock_speed().unwrap() * 0.15, contact - sol.contact_speed() * 0.15)
}

#[test]
fn sod_rotated_45_degrees_converges() {
    let runs: Vec<(f64, f64, f64)> = [100, 200, 400].iter().map(|&n| sod_rotated(n)).collect();
    let errs: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let p = order(&errs);
    let (_, ds, dc) = runs[2];
    eprintln!("Sod 45°: mean |Δρ| in the band = {errs:?}, fitted order {p:.2}; at 400: shock off by {ds:.2e}, contact off by {dc:.2e} (cell 2.5e-3)");
    assert!(p >= 0.8, "order {p}");
    assert!(ds.abs() <= 2.0 / 400.0 && dc.abs() <= 2.0 / 400.0);
}
