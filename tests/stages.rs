//! The cycle as it runs: observing a run (its pressure, its stable step) changes
//! nothing of it.

use mesoshock::config::parse_scene;
use mesoshock::hydro::Solver;
use mesoshock::setup;

/// The reference mesoscale scene, small: two tabular materials, porous matrix,
/// strength with tension failure, tracers.
fn reference_small() -> Solver {
    let text = include_str!("../configs/reference.toml");
    let sets = ["resolution.cppr=2.5", "sample.width=2e-3"].map(String::from);
    setup::solver(&parse_scene(text, "reference.toml", &sets).unwrap())
}

/// Every level-0 field of the state, cell and per material, as raw bits.
fn state_bits(s: &Solver) -> Vec<u64> {
    let st = &s.state;
    let mut fields: Vec<&Vec<f64>> = vec![&st.density0, &st.energy0, &st.xvel0, &st.yvel0];
    if let Some(m) = &s.materials {
        fields.extend(m.vf0.iter().chain(&m.rho0).chain(&m.e0).chain(&m.alpha0).chain(&m.epsv0));
    }
    fields.iter().flat_map(|f| f.iter().map(|x| x.to_bits())).collect()
}

#[test]
fn observing_a_run_does_not_change_it() {
    let (mut plain, mut watched) = (reference_small(), reference_small());
    // Past the shock's passage through the cover, into release and tension.
    for cycle in 0..700 {
        plain.cycle(f64::INFINITY, false).unwrap();
        if cycle % 7 == 0 {
            let _ = watched.pressure();
            let _ = watched.stable_dt();
        }
        watched.cycle(f64::INFINITY, false).unwrap();
    }
    assert_eq!(plain.state.cycle, watched.state.cycle);
    assert!(state_bits(&plain) == state_bits(&watched), "observed run differs from the unobserved one");
}
