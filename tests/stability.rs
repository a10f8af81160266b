//! The stability matrix, small versions (`mesoshock study stability --size small`):
//! every case must run to its end time with the soundness checks of
//! `mesoshock::study::stability` after every cycle (finite fields, positive
//! densities, energies above the table's lowest, fractions in [0, 1], no Δt
//! collapse, mass balanced to round-off with the outflow counted). The checker
//! itself is tested on states broken on purpose, and the outflow count on a flow
//! leaving a box.

use mesoshock::scenes::parse_scene;
use mesoshock::study::stability::{self, Case, Floors, Size};
use std::process::Command;

fn case(name: &str) -> Case {
    stability::cases(Size::Small).into_iter().find(|c| c.name == name).unwrap_or_else(|| panic!("no case {name}"))
}

/// Runs one small case and asserts it passed, printing its table row.
fn passes(name: &str) {
    let r = stability::run_case(&case(name));
    eprint!("{}", stability::table(std::slice::from_ref(&r)));
    assert!(r.passed(), "{name}: {}", r.failure.as_deref().unwrap_or(""));
    assert!(r.cycles > 50, "{name}: only {} cycles", r.cycles);
    assert!(r.mass_drift.abs() <= stability::MASS_TOL_PER_CYCLE * r.cycles as f64);
    assert!(r.min_dt_ratio >= stability::DT_FLOOR_RATIO && r.min_energy_margin >= 0.0 && r.min_density_ratio > 0.0);
}

macro_rules! stability_cases {
    ($($test:ident => $name:literal),* $(,)?) => {
        $(
            #[test]
            fn $test() {
                passes($name);
            }
        )*
        /// Every case of the small matrix has a test above.
        #[test]
        fn every_case_is_tested() {
            let tested = [$($name),*];
            for c in stability::cases(Size::Small) {
                assert!(tested.contains(&c.name), "case {} has no test", c.name);
            }
        }
    };
}

stability_cases! {
    reference_mixture => "reference",
    impact_at_0_1_km_s => "v0.1",
    impact_at_6_km_s => "v6",
    matrix_porosity_0_3 => "phi0.3",
    matrix_porosity_0_9 => "phi0.9",
    matrix_abundance_90_percent => "abundance0.9",
    matrix_abundance_20_percent_chondrule_chains => "abundance0.2",
    serpentine_matrix => "serpentine",
    serpentine_matrix_at_6_km_s => "serpentine-v6",
    chondrules_cut_by_the_domain_sides => "cut-sides",
    flyer_separates_from_a_thin_plate => "separation",
    slivers_of_1e_6_volume_fraction => "slivers",
    chondrule_hit_at_an_angle => "oblique",
    coarsest_resolution_2_5_cppr => "coarse",
    fine_resolution => "fine",
}

/// The separation case does open void between flyer and plate: after the run
/// some cell between matter on both sides is (nearly) empty, and void was inserted.
#[test]
fn separation_opens_void_inside_the_stack() {
    let c = case("separation");
    let mut s = mesoshock::setup::solver(&stability::scene(&c).unwrap());
    s.run_until(1.0e-6).unwrap();
    let g = s.state.grid.clone();
    let m = s.materials.as_ref().unwrap();
    let j = g.ny as isize / 2;
    let matter: Vec<f64> = (0..g.nx as isize).map(|i| (0..m.count()).map(|n| m.volume_fraction(n)[g.c(i, j)]).sum()).collect();
    let first = matter.iter().position(|&f| f > 0.5).unwrap();
    let last = matter.iter().rposition(|&f| f > 0.5).unwrap();
    let gap = (first..last).filter(|&i| matter[i] < 0.5).count();
    eprintln!("matter from column {first} to {last}, {gap} emptied columns between; {} void insertions", m.void_insertions());
    assert!(gap >= 1, "no void opened inside the stack");
    assert!(m.void_insertions() > 0);
}

/// The checker fails a state broken on purpose, naming the cell and the material.
#[test]
fn the_checks_catch_broken_states() {
    let c = case("slivers");
    let mut s = mesoshock::setup::solver(&stability::scene(&c).unwrap());
    let floors = Floors::of(&s);
    assert!(stability::inspect(&s, &floors).is_ok());
    let g = s.state.grid.clone();
    let k = g.c(20, 5);
    let m = s.materials.as_mut().unwrap();
    assert!(m.volume_fraction(0)[k] > 0.5, "a matrix cell");
    let keep = (m.volume_fraction(0)[k], m.density(0)[k], m.specific_energy(0)[k], m.volume_fraction(1)[k]);
    let broken: [(&str, Box<dyn Fn(&mut mesoshock::hydro::materials::MaterialState)>); 5] = [
        ("density", Box::new(|m| m.level0_mut().rho[0][k] = -1.0)),
        ("specific energy", Box::new(|m| m.level0_mut().e[0][k] = -1.0e5)),
        ("volume fraction", Box::new(|m| m.level0_mut().vf[0][k] = 1.5)),
        ("sum to 1 +", Box::new(|m| m.level0_mut().vf[1][k] = 0.5)),
        ("density NaN", Box::new(|m| m.level0_mut().rho[0][k] = f64::NAN)),
    ];
    for (what, brk) in &broken {
        let m = s.materials.as_mut().unwrap();
        brk(m);
        let e = stability::inspect(&s, &floors).expect_err(what);
        eprintln!("{what}: {e}");
        assert!(e.contains("cell (20, 5)"), "{e}");
        let m = s.materials.as_mut().unwrap();
        let l = m.level0_mut();
        (l.vf[0][k], l.rho[0][k], l.e[0][k], l.vf[1][k]) = keep;
    }
    s.state.xvel0[g.n(3, 4)] = f64::INFINITY;
    assert!(stability::inspect(&s, &floors).unwrap_err().contains("node (3, 4)"));
}

/// A 1e-6 sliver is seeded in every cell beside an interface, and mass and cell
/// means stay consistent.
#[test]
fn slivers_are_seeded_on_every_interface() {
    let c = case("slivers");
    let mut s = mesoshock::setup::solver(&stability::scene(&c).unwrap());
    let before = s.totals().mass;
    stability::seed_slivers(&mut s, 1e-6);
    let g = s.state.grid.clone();
    let m = s.materials.as_ref().unwrap();
    let count =
        |n: usize| (0..g.ny as isize).flat_map(|j| (0..g.nx as isize).map(move |i| (i, j))).filter(|&(i, j)| m.volume_fraction(n)[g.c(i, j)] == 1e-6).count();
    let (matrix, chondrule) = (count(0), count(1));
    eprintln!("{matrix} matrix and {chondrule} chondrule slivers");
    assert!(matrix >= 8 && chondrule >= 8);
    let mass: f64 = (0..g.ny as isize).flat_map(|j| (0..g.nx as isize).map(move |i| (i, j))).map(|(i, j)| s.state.density0[g.c(i, j)] * g.cell_volume()).sum();
    assert!((s.totals().mass - mass).abs() <= 1e-14 * mass);
    // the chondrule slivers add mass, the void slivers at the flyer's rear take some
    assert!((s.totals().mass - before).abs() < 1e-4 * before);
}

/// Gas leaving a box through its outflow side: the mass the solver counts as gone
/// out balances the interior loss to round-off.
#[test]
fn outflow_is_counted_in_the_mass_balance() {
    let text = r#"
[grid]
cells = [40, 8]
size = [0.04, 0.008]
[time]
end = 1.0
[boundary]
x_low = "free_slip"
x_high = "outflow"
y_low = "periodic"
y_high = "periodic"
[[materials]]
name = "gas"
eos = { type = "ideal_gas", gamma = 1.4 }
[initial.background]
material = "gas"
density = 1.0
pressure = 1.0e5
velocity = [200.0, 0.0]
"#;
    let mut s = mesoshock::setup::solver(&parse_scene(text, "outflow.toml", &[]).unwrap());
    let m0 = s.totals().mass;
    s.run_until(4.0e-5).unwrap();
    let m1 = s.totals().mass;
    eprintln!("interior mass {m0:.6e} → {m1:.6e}, counted outflow {:.6e}", s.mass_outflow);
    assert!(s.mass_outflow > 0.1 * m0 * 200.0 * 4.0e-5 / 0.04);
    assert!((m1 - m0 + s.mass_outflow).abs() <= 1e-13 * m0, "imbalance {:e}", (m1 - m0 + s.mass_outflow) / m0);
}

#[test]
fn the_command_prints_the_table_and_refuses_unknown_cases() {
    let bin = env!("CARGO_BIN_EXE_mesoshock");
    let out = Command::new(bin).args(["study", "stability", "--size", "small", "--case", "v0.1"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.lines().any(|l| l.starts_with("v0.1") && l.ends_with("pass")), "{text}");
    assert!(text.contains("1 of 1 passed"), "{text}");
    let bad = Command::new(bin).args(["study", "stability", "--case", "v7"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("\"v7\"") && err.contains("reference"), "{err}");
    let list = Command::new(bin).args(["study", "stability", "--list"]).output().unwrap();
    assert_eq!(String::from_utf8_lossy(&list.stdout).lines().count(), stability::cases(Size::Full).len());
}
