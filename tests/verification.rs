//! Verification against exact solutions: cylindrical Noh, cylindrical Sedov and a
//! Mie–Grüneisen flyer-plate impact; plus conservation in a closed box.

use mesoshock::hydro::Solver;
use mesoshock::scenes::load_scene;
use mesoshock::setup;
use std::path::PathBuf;

fn scene_solver(name: &str, overrides: &[&str]) -> (mesoshock::config::Scene, Solver) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/verification").join(name);
    let mut ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    if let Ok(extra) = std::env::var("VERIFY_SET") {
        ov.extend(extra.split(';').map(String::from));
    }
    let (scene, _) = load_scene(&path, &ov).unwrap();
    let solver = setup::solver(&scene);
    (scene, solver)
}

/// Angle-averaged radial profile of density: (r_centre, mean) per bin of width dr.
fn radial_profile(s: &Solver, dr: f64, r_max: f64) -> Vec<(f64, f64)> {
    let g = &s.state.grid;
    let nb = (r_max / dr) as usize;
    let mut sum = vec![0.0; nb];
    let mut cnt = vec![0usize; nb];
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let r = (g.xc(i).powi(2) + g.yc(j).powi(2)).sqrt();
            let b = (r / dr) as usize;
            if b < nb {
                sum[b] += s.state.density0[g.c(i, j)];
                cnt[b] += 1;
            }
        }
    }
    (0..nb).filter(|&b| cnt[b] > 0).map(|b| ((b as f64 + 0.5) * dr, sum[b] / cnt[b] as f64)).collect()
}

/// Radius where the angle-averaged density first drops below `level` going outwards
/// from `r_from`, by linear interpolation between bins.
fn crossing(profile: &[(f64, f64)], r_from: f64, level: f64, rising: bool) -> f64 {
    for w in profile.windows(2) {
        let ((r0, d0), (r1, d1)) = (w[0], w[1]);
        if r0 < r_from {
            continue;
        }
        let crossed = if rising { d0 < level && d1 >= level } else { d0 >= level && d1 < level };
        if crossed {
            return r0 + (level - d0) / (d1 - d0) * (r1 - r0);
        }
    }
    f64::NAN
}

#[test]
fn noh_cylindrical() {
    let (_, mut s) = scene_solver("noh_cylindrical.toml", &[]);
    s.run_until(0.6).unwrap();
    let g = s.state.grid.clone();
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.c(i, j);
            assert!(s.state.density0[k].is_finite() && s.state.density0[k] > 0.0);
            assert!(s.state.energy0[k].is_finite() && s.state.energy0[k] >= 0.0, "e = {} at {i},{j}", s.state.energy0[k]);
        }
    }
    let prof = radial_profile(&s, g.dx, 0.5);
    let r_exact = 0.6 / 3.0;
    // Shock: where the density falls through the mean of the post-shock (16) and
    // pre-shock (1 + t/r = 4) values.
    let r_shock = crossing(&prof, 0.3 * r_exact, 10.0, false);
    // Post-shock plateau away from the wall-heating region at the centre.
    let plateau: Vec<f64> = prof.iter().filter(|(r, _)| *r > 0.4 * r_exact && *r < 0.85 * r_exact).map(|p| p.1).collect();
    let mean = plateau.iter().sum::<f64>() / plateau.len() as f64;
    eprintln!("Noh 400²: shock radius {r_shock:.4} (exact {r_exact:.4}), post-shock density {mean:.3} (exact 16)");
    assert!((r_shock - r_exact).abs() <= 0.03 * r_exact, "shock radius {r_shock}");
    assert!((mean - 16.0).abs() <= 1.6, "post-shock density {mean}");
}

#[test]
fn sedov_cylindrical() {
    let (_, mut s) = scene_solver("sedov_cylindrical.toml", &[]);
    let e0 = s.totals().total_energy();
    s.run_until(1.0).unwrap();
    let e1 = s.totals().total_energy();
    let g = s.state.grid.clone();
    let prof = radial_profile(&s, g.dx, 1.15);
    // Shock front: the outermost radius where the density is still above the mean of
    // the ambient value and the peak.
    let peak = prof.iter().map(|p| p.1).fold(0.0, f64::max);
    let r_peak = prof.iter().find(|p| p.1 == peak).unwrap().0;
    let r_shock = crossing(&prof, r_peak, 0.5 * (1.0 + peak), false);
    eprintln!("Sedov 200²: shock radius {r_shock:.4} (exact 0.75), peak density {peak:.2} (exact 6), energy drift {:.2e}", (e1 - e0) / e0);
    assert!((r_shock - 0.75).abs() <= 0.03 * 0.75, "shock radius {r_shock}");
    assert!(((e1 - e0) / e0).abs() < 1e-10, "energy drift");
}

#[test]
fn mie_gruneisen_flyer_plate() {
    let t = 0.5e-6;
    let (_, mut s) = scene_solver("flyer_plate_al.toml", &["time.end=5e-7"]);
    s.run_until(t).unwrap();
    let g = s.state.grid.clone();
    let p = s.pressure();
    let (rho0, c0, sl, v) = (2703.0, 5350.0, 1.34, 500.0);
    let up = v / 2.0;
    let us = c0 + sl * up;
    let p_exact = rho0 * us * up;
    // The shocked region lies between the flyer's shock, x = 4 mm + (v − U_s) t, and
    // the target's, 4 mm + U_s t; sample it 20 cells inside each front.
    let (xl, xr) = (0.004 + (v - us) * t + 20.0 * g.dx, 0.004 + us * t - 20.0 * g.dx);
    let (mut psum, mut usum, mut n) = (0.0, 0.0, 0.0);
    for i in 0..g.nx as isize {
        if g.xc(i) > xl && g.xc(i) < xr {
            psum += p[g.nx + i as usize];
            usum += s.state.xvel0[g.n(i, 1)];
            n += 1.0;
        }
    }
    let (pm, um) = (psum / n, usum / n);
    eprintln!("flyer plate: u_p = {um:.3} m/s (exact {up}), P = {:.5} GPa (exact {:.5}) over {n} cells", pm / 1e9, p_exact / 1e9);
    assert!((um - up).abs() <= 0.01 * up);
    assert!((pm - p_exact).abs() <= 0.02 * p_exact);
}

/// A fixed-velocity wall (piston, an inflow boundary on the Eulerian grid) driving
/// into ideal gas at rest: shocked state of the Rankine–Hugoniot relations,
/// U_s = (γ+1)v/4 + √(((γ+1)v/4)² + c0²), P1 = P0 + ρ0 U_s v, ρ1 = ρ0 U_s/(U_s − v).
#[test]
fn piston_drives_the_exact_shock() {
    let text = r#"
[grid]
cells = [400, 2]
size = [4.0, 0.02]
[time]
end = 1.0
[boundary]
x_low = { kind = "velocity", velocity = 1.0 }
x_high = "outflow"
[[materials]]
name = "gas"
eos = { type = "ideal_gas", gamma = 1.4 }
[initial.background]
material = "gas"
density = 1.0
pressure = 1.0
"#;
    let scene = mesoshock::scenes::parse_scene(text, "piston.toml", &[]).unwrap();
    let mut s = setup::solver(&scene);
    s.run_until(1.0).unwrap();
    let g = s.state.grid.clone();
    let p = s.pressure();
    let (gamma, v, c0): (f64, f64, f64) = (1.4, 1.0, 1.4f64.sqrt());
    let a = (gamma + 1.0) * v / 4.0;
    let us = a + (a * a + c0 * c0).sqrt();
    let (p1, rho1) = (1.0 + us * v, us / (us - v));
    // Gas that entered through the wall fills 0 < x < v t and carries the state of the
    // cell next to it (with the start-up "wall heating" of a piston); the gas that was
    // in the domain and has been shocked fills v t < x < U_s t: sample inside that.
    // The shock is where P crosses the mean of P0 and P1 (linear interpolation).
    let row: Vec<(f64, f64, f64)> = (0..g.nx as isize).map(|i| (g.xc(i), p[g.nx + i as usize], s.state.density0[g.c(i, 1)])).collect();
    let plateau: Vec<&(f64, f64, f64)> = row.iter().filter(|r| r.0 > v + 0.1 && r.0 < us - 0.1).collect();
    let pm = plateau.iter().map(|r| r.1).sum::<f64>() / plateau.len() as f64;
    let rm = plateau.iter().map(|r| r.2).sum::<f64>() / plateau.len() as f64;
    let half = 0.5 * (1.0 + p1);
    let xs = row.windows(2).find(|w| w[0].1 >= half && w[1].1 < half).map(|w| w[0].0 + (half - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0)).unwrap();
    eprintln!("piston: P1 = {pm:.4} (exact {p1:.4}), ρ1 = {rm:.4} (exact {rho1:.4}), shock at {xs:.4} (exact {us:.4})");
    assert!((pm - p1).abs() < 0.01 * p1 && (rm - rho1).abs() < 0.01 * rho1);
    assert!((xs - us).abs() < 2.0 * g.dx);
}
