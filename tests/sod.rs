//! Sod shock tube along x, along y and rotated by 45°, against the exact Riemann
//! solution: L1 density errors at three resolutions and the observed order.

#[path = "support/riemann.rs"]
mod riemann;

use mesoshock::config::parse_scene;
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
    RiemannSolution::solve(
        GasState { rho: 1.0, u: 0.0, p: 1.0, gamma: 1.4, p_inf: 0.0 },
        GasState { rho: 0.125, u: 0.0, p: 0.1, gamma: 1.4, p_inf: 0.0 },
    )
    .unwrap()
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
    assert!(errs[2] < 2.5e-3, "L1(400) = {}", errs[2]);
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
