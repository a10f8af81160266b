//! Lagrangian tracers: both motion methods follow a uniform flow exactly, and the
//! material-flux method keeps tracers in their own material through the shock
//! compaction of a porous matrix around chondrules (docs/method.md §4).

use mesoshock::hydro::Solver;
use mesoshock::setup;
use mesoshock::tracers::{Motion, Tracers};

#[path = "support/common.rs"]
mod common;

fn solver_with_tracers(text: &str, motion: Motion) -> Solver {
    let mut s = common::solver(text, &[]);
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

/// A run with `[tracers]` writes the tracer table, 2-D (time × tracer) histories whose
/// rows are the samples, and peaks no lower than any sampled value.
#[test]
fn run_file_holds_tracer_table_histories_and_peaks() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("chondrules.toml");
    let text = CHONDRULES.replace("end = 1.0", "end = 4.0e-7") + "[tracers]\nmethod = \"material\"\nsample_every = 20\n";
    std::fs::write(&scene, text).unwrap();
    let out_path = dir.path().join("t.h5");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mesoshock")).arg("run").arg(&scene).args(["--quiet", "-o"]).arg(&out_path).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let f = hdf5_reader::Hdf5File::open(&out_path).unwrap();
    let read = |path: &str| common::read_f64(&f, path);
    let n = read("/tracers/x0").len();
    assert_eq!(n, 120 * 60, "one tracer per cell");
    let time = read("/tracers/history/time");
    let hist = f.dataset("/tracers/history/pressure").unwrap();
    assert_eq!(hist.shape(), [time.len() as u64, n as u64]);
    assert!(time.len() >= 3 && time[0] == 0.0 && time.windows(2).all(|w| w[1] > w[0]));
    let p = read("/tracers/history/pressure");
    let peak = read("/tracers/peak/pressure");
    for k in 0..n {
        let sampled = (0..time.len()).map(|r| p[r * n + k]).filter(|x| x.is_finite()).fold(f64::NEG_INFINITY, f64::max);
        assert!(peak[k] >= sampled, "tracer {k}: peak {} below a sample {sampled}", peak[k]);
    }
    assert!(peak.iter().cloned().fold(0.0, f64::max) > 1e9, "the shock reached the tracers");
    let mass = read("/tracers/mass");
    assert!(mass.iter().all(|&m| m > 0.0));
}

/// Tracer fidelity on the reference scene (`configs/reference.toml`, 10 cppr unless
/// `CPPR` says otherwise) to its automatic end time: the share of tracers in a cell
/// holding none of their material, for both methods moved through the same flow.
/// A study, not in the default suite (≈ 25 min at 10 cppr on 2 cores):
/// `cargo test --release --test tracers reference_scene -- --ignored --nocapture`.
#[test]
#[ignore]
fn reference_scene_tracer_fidelity() {
    let cppr: f64 = std::env::var("CPPR").ok().and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let (scene, _) = mesoshock::scenes::load_scene(std::path::Path::new("configs/reference.toml"), &[format!("resolution.cppr={cppr}")]).unwrap();
    let mut s = setup::solver(&scene);
    let g = s.state.grid.clone();
    assert_eq!(s.tracers.as_ref().unwrap().motion, Motion::Material);
    let mut by_velocity = Tracers::place(&g, s.materials.as_ref().unwrap(), None, Motion::Velocity, |_, _| 0);
    let t_end = scene.time.end;
    let wall = std::time::Instant::now();
    while s.state.time < t_end {
        s.cycle(t_end, false).unwrap();
        let flow = s.tracer_flow(s.state.dt).unwrap();
        by_velocity.advance(&g, &flow, s.materials.as_ref().unwrap(), s.state.time);
    }
    let m = s.materials.as_ref().unwrap();
    let report = |t: &Tracers| {
        let inside: Vec<usize> = (0..t.len()).filter(|&n| mesoshock::tracers::cell_of(&g, t.x[n], t.y[n]).is_some()).collect();
        let out =
            inside.iter().filter(|&&n| m.volume_fraction(t.material[n] as usize)[mesoshock::tracers::cell_of(&g, t.x[n], t.y[n]).unwrap()] <= 1e-12).count();
        let out_chondrule =
            inside.iter().filter(|&&n| t.material[n] == 1 && m.volume_fraction(1)[mesoshock::tracers::cell_of(&g, t.x[n], t.y[n]).unwrap()] <= 1e-12).count();
        eprintln!(
            "{}: {} tracers, {} left the domain; {:.4} % of the rest outside their material ({} matrix, {} chondrule)",
            t.motion.name(),
            t.len(),
            t.len() - inside.len(),
            100.0 * out as f64 / inside.len() as f64,
            out - out_chondrule,
            out_chondrule
        );
        out as f64 / inside.len() as f64
    };
    eprintln!("{cppr} cppr, {} cells, {} cycles to {t_end:.3e} s in {:.0} s", g.cells(), s.state.cycle, wall.elapsed().as_secs_f64());
    let material = report(s.tracers.as_ref().unwrap());
    let velocity = report(&by_velocity);
    assert!(material < 1e-3, "material method: {material}");
    assert!(material < 0.2 * velocity, "material {material} vs velocity {velocity}");
}

/// `tracers.record = "cell"`: a tracer records its cell's partial pressure Σ f_m P_m
/// and the volume-fraction mean temperature of the materials present, recomputed
/// here from the per-material state; with `record_viscosity` the artificial
/// viscosity is added, so no recorded pressure is below the cell's and those in the
/// shock are above it.
#[test]
fn cell_records_are_the_cells_pressure_and_temperature() {
    use mesoshock::hydro::materials::{ABSENT_FRACTION, F_EPS};
    for with_q in [false, true] {
        let mut s = solver_with_tracers(CHONDRULES, Motion::Material);
        if let Some(t) = s.tracers.as_mut() {
            t.record = mesoshock::tracers::Record::Cell;
            t.record_viscosity = with_q;
        }
        s.run_until(1.0e-6).unwrap();
        let g = s.state.grid.clone();
        let (m, t) = (s.materials.as_ref().unwrap(), s.tracers.as_ref().unwrap());
        let (mut checked, mut above) = (0, 0);
        for n in 0..t.len() {
            let Some(k) = mesoshock::tracers::cell_of(&g, t.x[n], t.y[n]) else { continue };
            if m.volume_fraction(t.material[n] as usize)[k] < ABSENT_FRACTION {
                continue;
            }
            let present: Vec<usize> = (0..m.count()).filter(|&q| m.volume_fraction(q)[k] > F_EPS).collect();
            let p_cell: f64 = present.iter().map(|&q| m.volume_fraction(q)[k] * m.material_pressure(q, k)).sum();
            let f: f64 = present.iter().map(|&q| m.volume_fraction(q)[k]).sum();
            let t_cell = present.iter().map(|&q| m.volume_fraction(q)[k] * m.material_temperature(q, k)).sum::<f64>() / f;
            let scale = p_cell.abs().max(1e5);
            if with_q {
                assert!(t.pressure[n] >= p_cell - 1e-9 * scale, "tracer {n}: {} < cell {p_cell}", t.pressure[n]);
                above += usize::from(t.pressure[n] > p_cell + 1e-6 * scale);
            } else {
                assert!((t.pressure[n] - p_cell).abs() <= 1e-9 * scale, "tracer {n}: {} vs cell {p_cell}", t.pressure[n]);
            }
            assert!((t.temperature[n] - t_cell).abs() <= 1e-9 * t_cell, "tracer {n}: T {} vs {t_cell}", t.temperature[n]);
            checked += 1;
        }
        assert!(checked > t.len() / 2, "{checked} of {} tracers checked", t.len());
        assert!(!with_q || above > 0, "no tracer saw q");
    }
}

/// A tracer records its material's state only where that material fills at least
/// `ABSENT_FRACTION` of the cell, the same rule as the per-material output fields: a
/// sliver's pressure under the mixed-cell closure is not a state of the material. After a
/// shock has smeared the chondrules' edges, tracers are moved into slivers of their own
/// material and into cells where it is present, and one more cycle is observed.
#[test]
fn tracers_record_nothing_in_slivers_of_their_material() {
    use mesoshock::hydro::materials::{ABSENT_FRACTION, F_EPS};
    let mut s = solver_with_tracers(CHONDRULES, Motion::Material);
    s.run_until(1.0e-6).unwrap();
    let g = s.state.grid.clone();
    let chondrule = 1;
    let fraction = |s: &Solver, k: usize| s.materials.as_ref().unwrap().volume_fraction(chondrule)[k];
    let cells: Vec<(isize, isize)> = (0..g.nx as isize).flat_map(|i| (0..g.ny as isize).map(move |j| (i, j))).collect();
    let is_sliver = |f: f64| f > F_EPS && f < ABSENT_FRACTION;
    let sliver: Vec<_> = cells.iter().filter(|&&(i, j)| is_sliver(fraction(&s, g.c(i, j)))).copied().collect();
    assert!(!sliver.is_empty(), "no chondrule slivers to test with");
    let t = s.tracers.as_mut().unwrap();
    let movers: Vec<usize> = (0..t.len()).filter(|&n| t.material[n] as usize == chondrule).take(sliver.len()).collect();
    for (&n, &(i, j)) in movers.iter().zip(&sliver) {
        (t.x[n], t.y[n]) = (g.xc(i), g.yc(j));
    }
    s.cycle(1.0, false).unwrap();
    let (m, t) = (s.materials.as_ref().unwrap(), s.tracers.as_ref().unwrap());
    let (mut recorded, mut in_slivers) = (0, 0);
    for n in 0..t.len() {
        let Some(k) = mesoshock::tracers::cell_of(&g, t.x[n], t.y[n]) else { continue };
        let f = m.volume_fraction(t.material[n] as usize)[k];
        if f >= ABSENT_FRACTION {
            assert!(t.pressure[n].is_finite() && t.temperature[n].is_finite(), "tracer {n} at fraction {f:e}: {}", t.pressure[n]);
            recorded += 1;
        } else {
            assert!(t.pressure[n].is_nan() && t.temperature[n].is_nan(), "tracer {n} at fraction {f:e}: {}", t.pressure[n]);
            in_slivers += usize::from(f > F_EPS);
        }
    }
    eprintln!("{} sliver cells; {recorded} tracers recorded, {in_slivers} in slivers recorded nothing", sliver.len());
    assert!(recorded > t.len() / 2 && in_slivers > 0);
}
