//! Runs with tabular equations of state: a scene can point at a shipped table or at a
//! real ANEOS table (in any layout we read) and gets the same answers for the same
//! table; a planar impact on the table reproduces the table's own Hugoniot.
//! The real ANEOS table is the M-ANEOS dunite vendored under `data/maneos/`
//! (data/SOURCES.md).

use mesoshock::eos::formats::{TableFormat, write_table};
use mesoshock::eos::library::load_data;
use mesoshock::hydro::Solver;
use mesoshock::scenes::parse_scene_in;
use mesoshock::setup;
use std::path::Path;

#[path = "support/common.rs"]
mod common;
#[path = "support/refdata.rs"]
mod refdata;
use refdata::vendored;

/// Dunite flyer at 1 km/s onto dunite at rest, both on `table`.
fn impact(table: &str, base: &Path) -> Solver {
    let text = format!(
        r#"
[grid]
cells = [300, 2]
size = [0.003, 2e-5]
[time]
end = 1.5e-7
[boundary]
x_low = "outflow"
x_high = "outflow"
[[materials]]
name = "flyer"
eos = {{ type = "table", table = "{table}" }}
[[materials]]
name = "target"
eos = {{ type = "table", table = "{table}" }}
[initial.background]
material = "target"
density = 3320.0
pressure = 1.0e5
[[initial.regions]]
half_plane = {{ normal = [1.0, 0.0], offset = 0.0012 }}
state = {{ material = "flyer", density = 3320.0, pressure = 1.0e5, velocity = [1000.0, 0.0] }}
"#
    );
    let scene = parse_scene_in(&text, "impact.toml", &[], base).unwrap();
    let mut s = setup::solver(&scene);
    s.run_until(1.5e-7).unwrap();
    s
}

fn same_bits(a: &Solver, b: &Solver) -> bool {
    a.state.cycle == b.state.cycle && common::state_bits(a) == common::state_bits(b)
}

#[test]
fn shipped_table_and_its_antab_copy_give_identical_runs() {
    let dir = tempfile::tempdir().unwrap();
    write_table(&load_data("dunite").unwrap(), &dir.path().join("ours.aneos"), TableFormat::Antab).unwrap();
    let a = impact("dunite", dir.path());
    let b = impact("ours.aneos", dir.path());
    assert!(same_bits(&a, &b), "shipped table and its #ANTAB copy differ");
}

#[test]
fn real_aneos_table_in_two_layouts_gives_identical_runs() {
    let dir = tempfile::tempdir().unwrap();
    let real = vendored("dunite_.aneos");
    write_table(&load_data(real.to_str().unwrap()).unwrap(), &dir.path().join("real.mstab"), TableFormat::Ours).unwrap();
    let a = impact(real.to_str().unwrap(), dir.path());
    let b = impact("real.mstab", dir.path());
    assert!(same_bits(&a, &b), "the ANEOS table and its .mstab copy differ");
    // The impact on the real table: symmetric, u_p = v/2; P against the table's own
    // Hugoniot at that particle velocity.
    let g = a.state.grid.clone();
    let p = {
        let mut s = a;
        s.pressure()
    };
    let (mut ps, mut n) = (0.0, 0.0);
    for i in 0..g.nx as isize {
        if (g.xc(i) - 0.00125).abs() < 0.0003 {
            ps += p[g.nx + i as usize];
            n += 1.0;
        }
    }
    let pm = ps / n;
    let t = mesoshock::eos::library::load(real.to_str().unwrap(), Path::new(".")).unwrap();
    let hug = t.principal_hugoniot(3320.0, 270.0, 3e10, 200);
    let h = hug.windows(2).find(|w| w[0].up <= 500.0 && w[1].up > 500.0).expect("Hugoniot brackets 500 m/s");
    let w = (500.0 - h[0].up) / (h[1].up - h[0].up);
    let p_h = h[0].pressure + w * (h[1].pressure - h[0].pressure);
    eprintln!("dunite (ANEOS table) 1 km/s symmetric impact: P = {:.3} GPa, table Hugoniot at u_p = 500 m/s: {:.3} GPa", pm / 1e9, p_h / 1e9);
    assert!((pm - p_h).abs() < 0.03 * p_h);
}
