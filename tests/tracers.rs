//! Lagrangian tracers: both motion methods follow a uniform flow exactly, and the
//! material-flux method keeps tracers in their own material through the shock
//! compaction of a porous matrix around chondrules (METHOD.md §4).

use mesoshock::config::parse_scene;
use mesoshock::hydro::Solver;
use mesoshock::setup;
use mesoshock::tracers::{Motion, Tracers};

fn solver_with_tracers(text: &str, motion: Motion) -> Solver {
    let mut s = setup::solver(&parse_scene(text, "test.toml", &[]).unwrap());
    let g = s.state.grid.clone();
    let t = Tracers::place(&g, s.materials.as_ref().unwrap(), None, motion, |_, _| 0);
    s.set_tracers(t);
    s
}

/// Two materials side by side moving together at (300, 200) m/s in a periodic box.
const UNIFORM: &str = r#"
[grid]
cells = [40, 30]
size = [0.04, 0.03]
[time]
end = 1.0
[boundary]
x_low = "periodic"
x_high = "periodic"
y_low = "periodic"
y_high = "periodic"
[[materials]]
name = "a"
eos = { type = "ideal_gas", gamma = 1.4 }
[[materials]]
name = "b"
eos = { type = "ideal_gas", gamma = 1.4 }
[initial.background]
material = "a"
density = 1.0
pressure = 1.0e5
velocity = [300.0, 200.0]
[[initial.regions]]
disk = { centre = [0.02, 0.015], radius = 0.008 }
state = { material = "b", density = 1.0, pressure = 1.0e5, velocity = [300.0, 200.0] }
"#;

#[test]
fn both_methods_follow_a_uniform_flow_exactly() {
    for motion in [Motion::Velocity, Motion::Material] {
        let mut s = solver_with_tracers(UNIFORM, motion);
        let t_end = 2.0e-5;
        s.run_until(t_end).unwrap();
        let t = s.tracers.as_ref().unwrap();
        // displacement error modulo the periodic box (0.04 × 0.03 m)
        let off = |d: f64, len: f64| (d + 0.5 * len).rem_euclid(len) - 0.5 * len;
        let worst =
            (0..t.len()).map(|n| off(t.x[n] - t.x0[n] - 300.0 * t_end, 0.04).abs().max(off(t.y[n] - t.y0[n] - 200.0 * t_end, 0.03).abs())).fold(0.0, f64::max);
        eprintln!("{}: worst displacement error {worst:.2e} m (cell 1e-3 m)", motion.name());
        assert!(worst < 1e-9, "{}: {worst}", motion.name());
        assert_eq!(t.outside_own_material(&s.state.grid, s.materials.as_ref().unwrap()), 0.0);
    }
}

/// Three strong disks (10 cells per radius) in 70 %-porous matrix, all moving at
/// −1 km/s onto a rigid wall (a 2 km/s symmetric impact in the frame of the shocked
/// material): the disks are carried through the grid, then shocked and stopped.
const CHONDRULES: &str = r#"
[grid]
cells = [120, 60]
size = [3.0e-3, 1.5e-3]
[time]
end = 1.0
[boundary]
x_low = "free_slip"
x_high = "outflow"
y_low = "periodic"
y_high = "periodic"
[[materials]]
name = "matrix"
eos = { type = "table", table = "dunite" }
porosity = { porosity = 0.7, kappa = 0.98, eps_e = -1e-5 }
strength = { preset = "matrix" }
[[materials]]
name = "chondrule"
eos = { type = "table", table = "dunite" }
strength = { preset = "chondrule" }
[initial.background]
material = "matrix"
pressure = 1.0e5
velocity = [-1000.0, 0.0]
[[initial.regions]]
disk = { centre = [1.2e-3, 0.4e-3], radius = 0.25e-3 }
state = { material = "chondrule", density = 3320.0, pressure = 1.0e5, velocity = [-1000.0, 0.0] }
[[initial.regions]]
disk = { centre = [1.9e-3, 1.05e-3], radius = 0.25e-3 }
state = { material = "chondrule", density = 3320.0, pressure = 1.0e5, velocity = [-1000.0, 0.0] }
[[initial.regions]]
disk = { centre = [2.5e-3, 0.45e-3], radius = 0.2e-3 }
state = { material = "chondrule", density = 3320.0, pressure = 1.0e5, velocity = [-1000.0, 0.0] }
"#;

/// The share of tracers sitting in a cell that holds none of their material at the
/// end: below 0.1 % with the material-flux method and well below the velocity method.
#[test]
fn material_flux_tracers_stay_in_their_material() {
    let mut share = Vec::new();
    for motion in [Motion::Velocity, Motion::Material] {
        let mut s = solver_with_tracers(CHONDRULES, motion);
        s.run_until(2.0e-6).unwrap();
        let g = s.state.grid.clone();
        let m = s.materials.as_ref().unwrap();
        let t = s.tracers.as_ref().unwrap();
        let inside: Vec<usize> = (0..t.len()).filter(|&n| mesoshock::tracers::cell_of(&g, t.x[n], t.y[n]).is_some()).collect();
        let chondrule_tracers = inside.iter().filter(|&&n| t.material[n] == 1).count();
        let out = t.outside_own_material(&g, m);
        let peak = inside.iter().map(|&n| t.peak_pressure[n]).fold(0.0, f64::max);
        eprintln!(
            "{}: {} tracers ({chondrule_tracers} in chondrules), {:.3} % outside their material; largest peak pressure {:.2} GPa",
            motion.name(),
            t.len(),
            100.0 * out,
            peak / 1e9
        );
        assert!(peak > 1.5e9, "the shock passed");
        share.push(out);
    }
    assert!(share[1] < 1e-3, "material method: {}", share[1]);
    assert!(share[1] <= share[0], "material {} vs velocity {}", share[1], share[0]);
}
