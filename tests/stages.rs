//! The cycle as it runs: observing a run (its pressure, its stable step) changes
//! nothing of it.

use mesoshock::hydro::Solver;

#[path = "support/common.rs"]
mod common;
use common::{shipped_solver as shipped, state_bits};

/// The reference mesoscale scene, small: two tabular materials, porous matrix,
/// strength with tension failure, tracers.
fn reference_small() -> Solver {
    shipped("configs/reference.toml", &["resolution.cppr=2.5", "sample.width=2e-3"])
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

fn names(s: &Solver) -> Vec<&'static str> {
    s.stages().iter().map(|s| s.name()).collect()
}

/// Runs `cycles` cycles and checks that every kind of stage was entered exactly as
/// often as the list holds it, times the cycles: none that is not in the list.
fn entered_as_listed(mut s: Solver, cycles: u64) {
    let listed = names(&s);
    for _ in 0..cycles {
        s.cycle(f64::INFINITY, false).unwrap();
    }
    for (name, count) in s.stage_entries() {
        let times = listed.iter().filter(|n| **n == name).count() as u64;
        assert_eq!(count, times * cycles, "stage {name}: entered {count} times in {cycles} cycles, listed {times} times in {listed:?}");
    }
    // The profile times exactly the stages that ran, inside the cycles' own time.
    let timed = s.stage_times();
    assert!(timed.iter().all(|(name, count, _)| listed.contains(name) && *count > 0), "{timed:?}");
    assert_eq!(timed.len(), s.stage_entries().filter(|e| e.1 > 0).count());
    let in_stages: f64 = timed.iter().map(|t| t.2).sum();
    assert!(in_stages <= s.cycle_seconds, "{in_stages} s in stages, {} s in cycles", s.cycle_seconds);
}

/// The list each kind of scene runs: only the physics it holds.
#[test]
fn the_cycle_runs_its_stage_list_and_nothing_else() {
    let remap = |cells: &str, tail: &[&'static str]| -> Vec<&'static str> {
        let mut v = Vec::new();
        for _ in 0..2 {
            v.push(if cells == "cell" { "advec_cell" } else { "advec_materials" });
            v.push("advec_mom");
            if cells == "materials" {
                v.push("void_nodes");
            }
        }
        v.push("reset_field");
        v.extend(tail);
        v
    };
    // The Lagrangian part of a cycle with strength, porosity and void insertion.
    let strong_porous = vec![
        "eos",
        "void_insertion",
        "viscosity",
        "longitudinal_speed",
        "timestep",
        "strength",
        "pdv_predict",
        "accelerate",
        "void_nodes",
        "flux_calc",
        "pdv_correct",
        "compaction",
    ];
    // With q on the longitudinal speed, that speed is needed before q.
    let mut q_on_longitudinal_speed = strong_porous.clone();
    q_on_longitudinal_speed.swap(2, 3);
    assert_eq!(&q_on_longitudinal_speed[2..4], ["longitudinal_speed", "viscosity"]);
    let cases: Vec<(&str, Solver, Vec<&'static str>)> = vec![
        (
            "one gas",
            shipped("configs/verification/sod_x.toml", &[]),
            [vec!["eos", "viscosity", "timestep", "pdv_predict", "accelerate", "flux_calc", "pdv_correct"], remap("cell", &[])].concat(),
        ),
        (
            "one gas, anti-hourglass forces",
            shipped("configs/verification/sod_x.toml", &["numerics.hourglass=0.05"]),
            [vec!["eos", "viscosity", "timestep", "pdv_predict", "hourglass", "accelerate", "flux_calc", "pdv_correct"], remap("cell", &[])].concat(),
        ),
        (
            "two fluids, pressure relaxation",
            shipped("configs/verification/water_air.toml", &[]),
            [
                vec!["eos", "viscosity", "timestep", "pdv_predict", "accelerate", "void_nodes", "flux_calc", "pdv_correct", "relax_pressures"],
                remap("materials", &[]),
            ]
            .concat(),
        ),
        ("strength, porosity, tracers", shipped("configs/bench/planar_porous.toml", &[]), [strong_porous.clone(), remap("materials", &["tracers"])].concat()),
        (
            "q with the longitudinal speed",
            shipped("configs/bench/planar_porous.toml", &["numerics.viscosity_sound_speed=\"longitudinal\""]),
            [q_on_longitudinal_speed, remap("materials", &["tracers"])].concat(),
        ),
        (
            "mesoscale reference: void, two materials, strength, porosity, tracers",
            reference_small(),
            [strong_porous.clone(), remap("materials", &["tracers"])].concat(),
        ),
    ];
    for (what, solver, want) in cases {
        // Skipping quiet cells (the default) opens the cycle with `window` and follows
        // the level swap with `activity`.
        let mut skipping = vec!["window"];
        for stage in &want {
            skipping.push(stage);
            if *stage == "reset_field" {
                skipping.push("activity");
            }
        }
        assert_eq!(names(&solver), skipping, "{what}");
        entered_as_listed(solver, 3);
    }
    let whole = shipped("configs/bench/planar_porous.toml", &["numerics.skip_quiescent=false"]);
    assert_eq!(names(&whole), [strong_porous, remap("materials", &["tracers"])].concat(), "every cell updated");
    entered_as_listed(whole, 3);
}

/// `mesoshock check` prints the list the cycle runs.
#[test]
fn check_prints_the_list_that_runs() {
    for (path, solver) in [
        ("configs/verification/water_air.toml", shipped("configs/verification/water_air.toml", &[])),
        ("configs/bench/planar_porous.toml", shipped("configs/bench/planar_porous.toml", &[])),
    ] {
        let out = common::bin().arg("check").arg(common::repo(path)).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8_lossy(&out.stdout);
        let line = text.lines().find(|l| l.starts_with("stages")).expect("a stages line");
        assert_eq!(line.trim_start_matches("stages").trim(), names(&solver).join(" → "), "{path}");
    }
}
