//! Conservation, symmetry and determinism of the hydro core.

use mesoshock::hydro::Solver;
use mesoshock::scenes::parse_scene;
use mesoshock::setup;

/// A closed box (free-slip walls) with a 2D blast and a shear, so every stage works.
fn box_scene(nx: usize, ny: usize, transposed: bool) -> String {
    let (lx, ly) = if transposed { (0.6, 1.0) } else { (1.0, 0.6) };
    let (cx, cy) = if transposed { (0.25, 0.3) } else { (0.3, 0.25) };
    let (vx, vy) = if transposed { (0.0, 0.3) } else { (0.3, 0.0) };
    let sweep = if transposed { "y" } else { "x" };
    format!(
        r#"
[grid]
cells = [{nx}, {ny}]
size = [{lx}, {ly}]
[time]
end = 0.15
[numerics]
first_sweep = "{sweep}"
hourglass = 0.05
[[materials]]
name = "gas"
eos = {{ type = "ideal_gas", gamma = 1.4 }}
[initial.background]
material = "gas"
density = 1.0
pressure = 0.1
[[initial.regions]]
disk = {{ centre = [{cx}, {cy}], radius = 0.12 }}
state = {{ material = "gas", density = 2.0, pressure = 5.0, velocity = [{vx}, {vy}] }}
"#
    )
}

fn run(text: &str, threads: usize) -> Solver {
    let scene = parse_scene(text, "box.toml", &[]).unwrap();
    let mut s = setup::solver(&scene);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| s.run_until(scene.time.end).unwrap());
    s
}

#[test]
fn closed_box_conserves_mass_and_energy() {
    let scene = parse_scene(&box_scene(60, 36, false), "box.toml", &[]).unwrap();
    let mut s = setup::solver(&scene);
    let t0 = s.totals();
    s.run_until(0.15).unwrap();
    let t1 = s.totals();
    let dm = (t1.mass - t0.mass) / t0.mass;
    let de = (t1.total_energy() - t0.total_energy()) / t0.total_energy();
    eprintln!("closed box: {} cycles, mass drift {dm:.2e}, energy drift {de:.2e}", s.state.cycle);
    assert!(dm.abs() < 1e-12, "mass drift {dm}");
    // Exact but for the DeBar limit (heat may take at most half of a cell's energy).
    assert!(de.abs() < 1e-6, "energy drift {de}");
}

#[test]
fn transposed_scene_gives_transposed_result() {
    let a = run(&box_scene(30, 18, false), 1);
    let b = run(&box_scene(18, 30, true), 1);
    assert_eq!(a.state.cycle, b.state.cycle);
    let (ga, gb) = (&a.state.grid, &b.state.grid);
    let mut worst: f64 = 0.0;
    for j in 0..ga.ny as isize {
        for i in 0..ga.nx as isize {
            let (x, y) = (a.state.density0[ga.c(i, j)], b.state.density0[gb.c(j, i)]);
            worst = worst.max((x - y).abs() / x);
            let (u, v) = (a.state.xvel0[ga.n(i, j)], b.state.yvel0[gb.n(j, i)]);
            worst = worst.max((u - v).abs() / 1.0);
        }
    }
    eprintln!("transposition: worst relative difference {worst:.2e} after {} cycles", a.state.cycle);
    assert!(worst < 1e-10, "transposed run differs by {worst}");
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    let a = run(&box_scene(40, 30, false), 1);
    let b = run(&box_scene(40, 30, false), 2);
    assert_eq!(a.state.cycle, b.state.cycle);
    assert_eq!(a.state.time.to_bits(), b.state.time.to_bits());
    for (x, y) in
        [(&a.state.density0, &b.state.density0), (&a.state.energy0, &b.state.energy0), (&a.state.xvel0, &b.state.xvel0), (&a.state.yvel0, &b.state.yvel0)]
    {
        assert!(x.iter().zip(y.iter()).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    let (ta, tb) = (a.totals(), b.totals());
    assert_eq!(ta.total_energy().to_bits(), tb.total_energy().to_bits());
}

/// Two materials and void in a closed box: a dense disk thrown through a light gas
/// towards a void pocket. Mass to round-off; identical bits on 1 and 2 threads.
fn multi_scene() -> String {
    r#"
[grid]
cells = [48, 32]
size = [1.2, 0.8]
[time]
end = 0.3
[[materials]]
name = "gas"
eos = { type = "ideal_gas", gamma = 1.4 }
[[materials]]
name = "liquid"
eos = { type = "stiffened_gas", gamma = 4.4, p_inf = 2.0, rho_ref = 5.0 }
min_pressure = -0.5
[initial.background]
material = "gas"
density = 1.0
pressure = 1.0
[[initial.regions]]
disk = { centre = [0.4, 0.4], radius = 0.2 }
state = { material = "liquid", density = 5.0, pressure = 1.0, velocity = [1.0, 0.3] }
[[initial.regions]]
rect = { x = [0.9, 1.1], y = [0.2, 0.6] }
state = { material = "void" }
"#
    .to_string()
}

#[test]
fn multi_material_box_conserves_mass_and_is_thread_independent() {
    let text = multi_scene();
    let scene = parse_scene(&text, "multi.toml", &[]).unwrap();
    let t0 = setup::solver(&scene).totals();
    let a = run(&text, 1);
    let b = run(&text, 2);
    let t1 = a.totals();
    let dm = (t1.mass - t0.mass) / t0.mass;
    let de = (t1.total_energy() - t0.total_energy()) / t0.total_energy();
    eprintln!("multi-material box: {} cycles, mass drift {dm:.2e}, energy drift {de:.2e}", a.state.cycle);
    assert!(dm.abs() < 1e-12, "mass drift {dm}");
    let (ma, mb) = (a.materials.as_ref().unwrap(), b.materials.as_ref().unwrap());
    for n in 0..ma.count() {
        for (x, y) in [(ma.volume_fraction(n), mb.volume_fraction(n)), (ma.density(n), mb.density(n)), (ma.specific_energy(n), mb.specific_energy(n))] {
            assert!(x.iter().zip(y.iter()).all(|(p, q)| p.to_bits() == q.to_bits()));
        }
    }
    assert!(a.state.xvel0.iter().zip(&b.state.xvel0).all(|(p, q)| p.to_bits() == q.to_bits()));
    // Volume fractions stay in [0, 1] and sum to at most 1.
    let g = &a.state.grid;
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.c(i, j);
            let sum: f64 = (0..ma.count()).map(|n| ma.volume_fraction(n)[k]).sum();
            assert!((0..ma.count()).all(|n| (0.0..=1.0 + 1e-12).contains(&ma.volume_fraction(n)[k])) && sum <= 1.0 + 1e-9, "cell {i},{j}: sum {sum}");
        }
    }
}

/// A state whose sound speed jumps a million-fold (one cell given 1e12 × its energy,
/// as a failing run might reach) stops with `TimestepCollapse` at the relative floor
/// 1e-4 × Δt₀ instead of stepping on at ever smaller steps.
#[test]
fn a_collapsing_step_stops_at_the_relative_floor() {
    use mesoshock::hydro::SolverError;
    let scene = parse_scene(&box_scene(30, 18, false), "box.toml", &[]).unwrap();
    let mut s = setup::solver(&scene);
    let first = s.cycle(f64::INFINITY, false).unwrap().dt;
    assert_eq!(s.first_dt, Some(first), "the first step is the reference");
    for _ in 0..5 {
        s.cycle(f64::INFINITY, false).unwrap();
    }
    let k = s.state.grid.c(15, 9);
    s.state.energy0[k] *= 1e12;
    let err = (0..200).find_map(|_| s.cycle(f64::INFINITY, false).err()).expect("the step collapses");
    match err {
        SolverError::TimestepCollapse { dt, floor, first_dt, .. } => {
            assert_eq!(first_dt, Some(first));
            assert_eq!(floor, 1e-4 * first, "default time.dt_min_relative = 1e-4");
            assert!(dt < floor);
            assert!(err.to_string().contains("dt_min_relative"), "{err}");
        }
        other => panic!("expected a time-step collapse, got {other}"),
    }
    // Switched off, the absolute floor (1e-30 s) alone applies: the same state steps on.
    let text = box_scene(30, 18, false).replace("end = 0.15", "end = 0.15\ndt_min_relative = 0.0");
    let scene = parse_scene(&text, "box.toml", &[]).unwrap();
    let mut s = setup::solver(&scene);
    for _ in 0..6 {
        s.cycle(f64::INFINITY, false).unwrap();
    }
    let k = s.state.grid.c(15, 9);
    s.state.energy0[k] *= 1e12;
    for _ in 0..3 {
        s.cycle(f64::INFINITY, false).unwrap();
    }
}
