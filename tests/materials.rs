//! Several materials in one grid: interface-preserving advection, two-material
//! shock tubes, unlike-material impact, free surfaces and void.

#[path = "support/common.rs"]
mod common;
#[path = "support/riemann.rs"]
mod riemann;

use mesoshock::eos::EquationOfState;
use mesoshock::hydro::Solver;

/// `common::solver`, with extra overrides from `MAT_SET` (`;`-separated) for trying
/// a case under other numerics by hand.
fn solver(text: &str, overrides: &[&str]) -> Solver {
    let extra = std::env::var("MAT_SET").unwrap_or_default();
    let all: Vec<&str> = overrides.iter().copied().chain(extra.split(';').filter(|s| !s.is_empty())).collect();
    common::solver(text, &all)
}

/// A disk (radius R, 20 cells per radius) of one gas in another at equal pressure,
/// carried by a uniform diagonal velocity across a periodic 5R × 5R box three times
/// in x and y (a path of 21 R, more than ten diameters), back to where it started.
fn disk_advection(interface: &str) -> (f64, f64) {
    let text = r#"
[grid]
cells = [100, 100]
size = [5.0, 5.0]
[time]
end = 15.0
[numerics]
interface = "INTERFACE"
[boundary]
x_low = "periodic"
x_high = "periodic"
y_low = "periodic"
y_high = "periodic"
[[materials]]
name = "light"
eos = { type = "ideal_gas", gamma = 1.4 }
[[materials]]
name = "heavy"
eos = { type = "ideal_gas", gamma = 1.4 }
[initial.background]
material = "light"
density = 1.0
pressure = 1.0
velocity = [1.0, 1.0]
[[initial.regions]]
disk = { centre = [2.5, 2.5], radius = 1.0 }
state = { material = "heavy", density = 4.0, pressure = 1.0, velocity = [1.0, 1.0] }
"#
    .replace("INTERFACE", interface);
    let mut s = solver(&text, &["numerics.init_subsamples=16"]);
    let g = s.state.grid.clone();
    let exact = s.materials.as_ref().unwrap().volume_fraction(1).to_vec();
    let v0: f64 = (0..g.ny as isize).flat_map(|j| (0..g.nx as isize).map(move |i| (i, j))).map(|(i, j)| exact[g.c(i, j)]).sum();
    s.run_until(15.0).unwrap();
    let vf = &s.materials.as_ref().unwrap().volume_fraction(1);
    let (mut v1, mut wrong) = (0.0, 0.0);
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.c(i, j);
            v1 += vf[k];
            wrong += (vf[k] - exact[k]).abs();
        }
    }
    ((v1 - v0) / v0, wrong / v0)
}

#[test]
fn disk_keeps_its_volume_and_shape() {
    let (dv_plic, wrong_plic) = disk_advection("plic");
    let (dv_donor, wrong_donor) = disk_advection("donor_cell");
    eprintln!(
        "disk advection, 20 cells per radius, 21 R: PLIC volume error {dv_plic:.1e}, misplaced area {:.2} %; donor cell {dv_donor:.1e}, {:.2} %",
        100.0 * wrong_plic,
        100.0 * wrong_donor
    );
    assert!(dv_plic.abs() < 1e-12, "PLIC volume error {dv_plic}");
    assert!(dv_donor.abs() < 1e-9, "donor-cell volume error {dv_donor}");
    assert!(wrong_plic < 0.05, "PLIC misplaced area {wrong_plic}");
    assert!(wrong_plic < 0.5 * wrong_donor);
}

/// Water (stiffened gas γ 4.4, P∞ 6e8 Pa, ρ 1000, P 1e9) against air (γ 1.4, ρ 50,
/// P 1e5) against the exact Riemann solution.
#[test]
fn water_air_shock_tube() {
    water_air("equal_strain");
    water_air("pressure_relaxation");
}

fn water_air(closure: &str) {
    let text = r#"
[grid]
cells = [400, 2]
size = [1.0, 0.005]
[time]
end = 2.0e-4
[boundary]
x_low = "outflow"
x_high = "outflow"
[[materials]]
name = "water"
eos = { type = "stiffened_gas", gamma = 4.4, p_inf = 6.0e8, rho_ref = 1000.0 }
[[materials]]
name = "air"
eos = { type = "ideal_gas", gamma = 1.4 }
[initial.background]
material = "air"
density = 50.0
pressure = 1.0e5
[[initial.regions]]
half_plane = { normal = [1.0, 0.0], offset = 0.7 }
state = { material = "water", density = 1000.0, pressure = 1.0e9 }
"#;
    let closure_set = format!("numerics.mixed_cell_closure=\"{closure}\"");
    let mut s = solver(text, &[closure_set.as_str()]);
    let sol = riemann::RiemannSolution::solve(
        riemann::GasState { rho: 1000.0, u: 0.0, p: 1e9, gamma: 4.4, p_inf: 6e8 },
        riemann::GasState { rho: 50.0, u: 0.0, p: 1e5, gamma: 1.4, p_inf: 0.0 },
    )
    .unwrap();
    let g = s.state.grid.clone();
    let jump = 1e9 - 1e5;
    let mut worst: f64 = 0.0;
    while s.state.time < 2.0e-4 {
        s.cycle(2.0e-4, false).unwrap();
        if s.state.cycle < 20 {
            continue;
        }
        // Pressure in the two cells either side of the computed interface, against
        // the exact solution's cell average there (early on the rarefaction tail and
        // the air shock are only a few cells away).
        let vf = &s.materials.as_ref().unwrap().volume_fraction(0);
        let ic = (0..g.nx as isize).find(|&i| vf[g.c(i, 1)] < 0.5).unwrap();
        let p = s.pressure();
        let t = s.state.time;
        let mut now: f64 = 0.0;
        let x_shock = 0.7 + sol.right_shock_speed().unwrap() * t;
        for i in (ic - 2).max(0)..(ic + 2).min(g.nx as isize) {
            // A cell the smeared air shock still overlaps measures the shock, not the
            // contact: skip cells within three cells of the exact shock.
            if (g.xc(i) - x_shock).abs() < 3.0 * g.dx {
                continue;
            }
            let exact: f64 = (0..16).map(|q| sol.sample((g.xn(i) + (q as f64 + 0.5) / 16.0 * g.dx - 0.7) / t).p).sum::<f64>() / 16.0;
            now = now.max((p[g.nx + i as usize] - exact).abs());
        }
        if std::env::var("TRACE").is_ok() && s.state.cycle % 20 == 0 {
            eprintln!("cycle {} t {:.3e} dev {:.3e}", s.state.cycle, s.state.time, now);
        }
        worst = worst.max(now);
    }
    let vf = &s.materials.as_ref().unwrap().volume_fraction(0);
    let mut x_int = f64::NAN;
    for i in 0..g.nx as isize - 1 {
        let (a, b) = (vf[g.c(i, 1)], vf[g.c(i + 1, 1)]);
        if a >= 0.5 && b < 0.5 {
            x_int = g.xc(i) + (a - 0.5) / (a - b) * g.dx;
        }
    }
    let exact = 0.7 + sol.contact_speed() * 2.0e-4;
    eprintln!(
        "water–air ({closure}): interface at {x_int:.5} m (exact {exact:.5}, {:.2} cells off); worst |P − P_exact| at the contact after 20 cycles {:.3e} Pa = {:.2} % of the jump",
        (x_int - exact) / g.dx,
        worst,
        100.0 * worst / jump
    );
    assert!((x_int - exact).abs() <= 2.0 * g.dx);
    assert!(worst <= 0.01 * jump);
}

/// Aluminium flyer (2 mm, 700 m/s) onto copper (pyKO test 1, hydrodynamic): the
/// impedance match gives u_p = 209.2 m/s, P = 7.867 GPa (docs/data.md §4).
#[test]
fn aluminium_onto_copper_impedance_match() {
    let text = r#"
[grid]
cells = [500, 2]
size = [0.005, 2e-5]
[time]
end = 0.25e-6
[boundary]
x_low = "outflow"
x_high = "outflow"
[[materials]]
name = "aluminium"
eos = { type = "mie_gruneisen", rho0 = 2700.0, c0 = 5200.0, s = 1.5, gamma0 = 2.0, cv = 900.0 }
[[materials]]
name = "copper"
eos = { type = "mie_gruneisen", rho0 = 8930.0, c0 = 3900.0, s = 1.49, gamma0 = 1.99, cv = 385.0 }
[initial.background]
material = "copper"
density = 8930.0
pressure = 0.0
[[initial.regions]]
half_plane = { normal = [1.0, 0.0], offset = 0.002 }
state = { material = "aluminium", density = 2700.0, pressure = 0.0, velocity = [700.0, 0.0] }
"#;
    let mut s = solver(text, &[]);
    s.run_until(0.25e-6).unwrap();
    let g = s.state.grid.clone();
    let p = s.pressure();
    let (mut ps, mut us, mut n) = (0.0, 0.0, 0.0);
    for i in 0..g.nx as isize {
        let x = g.xc(i);
        if x > 0.0009 && x < 0.00285 {
            ps += p[g.nx + i as usize];
            us += s.state.xvel0[g.n(i, 1)];
            n += 1.0;
        }
    }
    let (pm, um) = (ps / n, us / n);
    eprintln!("Al → Cu 700 m/s: P = {:.4} GPa (impedance match 7.867), u_p = {um:.2} m/s (209.2)", pm / 1e9);
    assert!((pm - 7.867e9).abs() < 0.02 * 7.867e9);
    assert!((um - 209.2).abs() < 0.02 * 209.2);
}

const AL: &str = r#"
[[materials]]
name = "aluminium"
eos = { type = "mie_gruneisen", rho0 = 2703.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0, cv = 900.0 }
"#;

/// A plate flying through void keeps its mass and its speed.
#[test]
fn plate_flies_through_void() {
    let text = format!(
        r#"
[grid]
cells = [400, 2]
size = [0.008, 4e-5]
[time]
end = 4.0e-6
[boundary]
x_low = "outflow"
x_high = "outflow"
{AL}
[initial.background]
material = "void"
[[initial.regions]]
rect = {{ x = [0.001, 0.003], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0, velocity = [500.0, 0.0] }}
"#
    );
    let mut s = solver(&text, &[]);
    let t0 = s.totals();
    s.run_until(4.0e-6).unwrap();
    let t1 = s.totals();
    let g = s.state.grid.clone();
    // Centre of mass of the plate.
    let vf = &s.materials.as_ref().unwrap().volume_fraction(0);
    let rho = &s.materials.as_ref().unwrap().density(0);
    let (mut m, mut mx) = (0.0, 0.0);
    for i in 0..g.nx as isize {
        let k = g.c(i, 0);
        m += vf[k] * rho[k];
        mx += vf[k] * rho[k] * g.xc(i);
    }
    let xcm = mx / m;
    let v = t1.momentum_x / t1.mass;
    eprintln!(
        "plate in void: mass drift {:.1e}, speed {v:.4} m/s (500), centre of mass at {xcm:.6} m (exact {:.6})",
        (t1.mass - t0.mass) / t0.mass,
        0.002 + 500.0 * 4e-6
    );
    assert!(((t1.mass - t0.mass) / t0.mass).abs() < 1e-12);
    assert!((v - 500.0).abs() < 1e-6 * 500.0);
    assert!((xcm - 0.004).abs() < 0.5 * g.dx);
}

/// Al onto Al at 500 m/s with void behind the target: the shock reaches the free
/// surface and the surface moves off at twice the particle velocity (2 u_p = 500 m/s).
#[test]
fn free_surface_doubles_the_particle_velocity() {
    let text = format!(
        r#"
[grid]
cells = [800, 2]
size = [0.008, 2e-5]
[time]
end = 0.6e-6
[boundary]
x_low = "outflow"
x_high = "outflow"
{AL}
[initial.background]
material = "void"
[[initial.regions]]
rect = {{ x = [0.001, 0.003], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0, velocity = [500.0, 0.0] }}
[[initial.regions]]
rect = {{ x = [0.003, 0.005], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0 }}
"#
    );
    let mut s = solver(&text, &[]);
    s.run_until(0.6e-6).unwrap();
    let g = s.state.grid.clone();
    let vf = &s.materials.as_ref().unwrap().volume_fraction(0);
    let surface = (0..g.nx as isize).rev().find(|&i| vf[g.c(i, 0)] > 0.5).unwrap();
    // Mean node velocity of the released layer: 0.1–0.4 mm behind the free surface.
    let (mut us, mut n) = (0.0, 0.0);
    for i in 0..=surface {
        let depth = g.xn(surface) - g.xn(i);
        if depth > 1e-4 && depth < 4e-4 {
            us += s.state.xvel0[g.n(i, 0)];
            n += 1.0;
        }
    }
    let v = us / n;
    eprintln!("free surface: released layer moves at {v:.1} m/s (2 u_p = 500), surface at {:.5} m", g.xn(surface));
    assert!((v - 500.0).abs() < 0.03 * 500.0);
}

/// A flyer crossing a void gap closes it and drives the same shock as a flyer in
/// contact: Al onto Al at 500 m/s across 0.2 mm of void, sampled 0.25 µs after the
/// gap closed: u_p = 250 m/s, P = ρ0 (C0 + s u_p) u_p = 3.8416 GPa.
#[test]
fn gap_closes_and_drives_the_impact_shock() {
    let text = format!(
        r#"
[grid]
cells = [700, 2]
size = [0.007, 2e-5]
[time]
end = 0.65e-6
[boundary]
x_low = "outflow"
x_high = "outflow"
{AL}
[initial.background]
material = "void"
[[initial.regions]]
rect = {{ x = [0.0005, 0.0025], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0, velocity = [500.0, 0.0] }}
[[initial.regions]]
rect = {{ x = [0.0027, 0.0067], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0 }}
"#
    );
    let mut s = solver(&text, &[]);
    s.run_until(0.65e-6).unwrap();
    let g = s.state.grid.clone();
    let p = s.pressure();
    let (mut ps, mut us, mut n) = (0.0, 0.0, 0.0);
    for i in 0..g.nx as isize {
        let x = g.xc(i);
        if x > 0.0016 && x < 0.0039 {
            ps += p[g.nx + i as usize];
            us += s.state.xvel0[g.n(i, 0)];
            n += 1.0;
        }
    }
    let (pm, um) = (ps / n, us / n);
    let vf = &s.materials.as_ref().unwrap().volume_fraction(0);
    let void_left: f64 = (0..g.nx as isize).filter(|&i| g.xc(i) > 0.0016 && g.xc(i) < 0.0039).map(|i| 1.0 - vf[g.c(i, 0)]).sum();
    eprintln!("gap closure: P = {:.4} GPa (3.8416), u_p = {um:.2} m/s (250), void left in the shocked zone {void_left:.2e} cells", pm / 1e9);
    assert!((pm - 3.8416e9).abs() < 0.02 * 3.8416e9);
    assert!((um - 250.0).abs() < 0.01 * 250.0);
    assert!(void_left < 1e-6);
}

/// Spall: a thin flyer (1 mm) onto a thicker target (3 mm), Al on Al at 500 m/s with
/// free surfaces. The two release waves meet inside the target and put it in tension
/// (≈ −P_shock, about −3.8 GPa). With min_pressure = −1 GPa the target fails there:
/// void opens inside it and no material pressure stays below the limit; without it,
/// the target holds the tension and stays whole.
#[test]
fn spall_opens_void_where_tension_exceeds_the_limit() {
    let scene = |pmin: &str| {
        format!(
            r#"
[grid]
cells = [700, 2]
size = [0.007, 2e-5]
[time]
end = 1.6e-6
[boundary]
x_low = "outflow"
x_high = "outflow"
[[materials]]
name = "aluminium"
eos = {{ type = "mie_gruneisen", rho0 = 2703.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0, cv = 900.0 }}
{pmin}
[initial.background]
material = "void"
[[initial.regions]]
rect = {{ x = [0.001, 0.002], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0, velocity = [500.0, 0.0] }}
[[initial.regions]]
rect = {{ x = [0.002, 0.005], y = [-1.0, 1.0] }}
state = {{ material = "aluminium", density = 2703.0, pressure = 0.0 }}
"#
        )
    };
    let interior_void = |s: &Solver| {
        let g = &s.state.grid;
        let vf = &s.materials.as_ref().unwrap().volume_fraction(0);
        // Material span, then the void inside it.
        let first = (0..g.nx as isize).find(|&i| vf[g.c(i, 0)] > 0.5).unwrap();
        let last = (0..g.nx as isize).rev().find(|&i| vf[g.c(i, 0)] > 0.5).unwrap();
        ((first + 3)..(last - 3)).map(|i| 1.0 - vf[g.c(i, 0)]).sum::<f64>()
    };
    let mut strong = solver(&scene(""), &[]);
    strong.run_until(1.6e-6).unwrap();
    let mut weak = solver(&scene("min_pressure = -1.0e9"), &[]);
    let mut p_min: f64 = 0.0;
    while weak.state.time < 1.6e-6 {
        weak.cycle(1.6e-6, false).unwrap();
        let m = weak.materials.as_ref().unwrap();
        let g = &weak.state.grid;
        for i in 0..g.nx as isize {
            let k = g.c(i, 0);
            if m.volume_fraction(0)[k] > 1e-6 {
                p_min = p_min.min(m.equations_of_state()[0].pressure_sound(m.density(0)[k], m.specific_energy(0)[k]).0);
            }
        }
    }
    let (vs, vw) = (interior_void(&strong), interior_void(&weak));
    let events = weak.materials.as_ref().unwrap().void_insertions();
    eprintln!(
        "spall: void inside the target {vs:.3} cells without a limit, {vw:.3} cells with min_pressure −1 GPa ({events} failures); lowest pressure after failure {:.3} GPa",
        p_min / 1e9
    );
    assert!(vs < 0.05, "no limit: the target stays whole");
    assert!(vw > 1.0 && events > 0, "with the limit, a spall gap opens");
}
