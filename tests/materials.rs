//! Several materials in one grid: interface-preserving advection, two-material
//! shock tubes, unlike-material impact, free surfaces and void.

#[path = "support/riemann.rs"]
mod riemann;

use mesoshock::config::parse_scene;
use mesoshock::hydro::Solver;
use mesoshock::setup;

fn solver(text: &str, overrides: &[&str]) -> Solver {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    setup::solver(&parse_scene(text, "test.toml", &ov).unwrap())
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
    let exact = s.materials.as_ref().unwrap().vf0[1].clone();
    let v0: f64 = (0..g.ny as isize).flat_map(|j| (0..g.nx as isize).map(move |i| (i, j))).map(|(i, j)| exact[g.c(i, j)]).sum();
    s.run_until(15.0).unwrap();
    let vf = &s.materials.as_ref().unwrap().vf0[1];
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
    eprintln!("disk advection, 20 cells per radius, 21 R: PLIC volume error {dv_plic:.1e}, misplaced area {:.2} %; donor cell {dv_donor:.1e}, {:.2} %", 100.0 * wrong_plic, 100.0 * wrong_donor);
    assert!(dv_plic.abs() < 1e-12, "PLIC volume error {dv_plic}");
    assert!(dv_donor.abs() < 1e-9, "donor-cell volume error {dv_donor}");
    assert!(wrong_plic < 0.05, "PLIC misplaced area {wrong_plic}");
    assert!(wrong_plic < 0.5 * wrong_donor);
}
