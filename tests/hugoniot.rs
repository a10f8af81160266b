//! The Hugoniot calculator (`mesoshock::analysis::hugoniot`): non-porous against the
//! table's own Hugoniot and an analytic Mie–Grüneisen U_s–u_p line, impacts, porous
//! (ε–α) points against the Rankine–Hugoniot conditions and the master curve, the
//! `run` entry point (text, JSON, errors).

use clap::Parser;
use mesoshock::analysis::hugoniot::{Flyer, Hugoniot, HugoniotArgs, HugoniotPoint, run};
use mesoshock::eos::{Eos, EquationOfState, MieGruneisen, library};
use std::path::Path;

fn dunite() -> Eos {
    Eos::Table(library::load("dunite", Path::new(".")).unwrap())
}

fn porous_dunite(phi0: f64, alpha_x: f64) -> Hugoniot {
    Hugoniot::new(
        dunite(),
        Some(
            mesoshock::porosity::EpsAlpha::try_from(mesoshock::porosity::EpsAlphaSpec {
                porosity: phi0,
                eps_e: -1e-5,
                kappa: 0.98,
                alpha_x: alpha_x,
                chi: 1.0,
            })
            .unwrap(),
        ),
    )
    .unwrap()
}

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: HugoniotArgs,
}

fn args(line: &[&str]) -> HugoniotArgs {
    let mut v = vec!["hugoniot"];
    v.extend_from_slice(line);
    Cli::try_parse_from(v).unwrap().args
}

#[test]
fn solid_dunite_matches_the_tables_own_hugoniot() {
    let Eos::Table(t) = dunite() else { unreachable!() };
    let (t_ref, rho_ref, _) = t.reference();
    let h = Hugoniot::new(dunite(), None).unwrap();
    let table_pts = t.principal_hugoniot(rho_ref, t_ref, 200e9, 40);
    assert!(table_pts.len() >= 30);
    let mut worst: f64 = 0.0;
    for tp in &table_pts {
        let p = h.at_up(tp.up).unwrap();
        for (ours, theirs) in [(p.pressure, tp.pressure), (p.us, tp.us), (p.density, tp.density), (p.temperature, tp.temperature)] {
            let rel = (ours - theirs).abs() / theirs.abs();
            worst = worst.max(rel);
            assert!(rel < 5e-3, "u_p {} m/s: {ours} vs table {theirs}", tp.up);
        }
        assert_eq!(p.distension, 1.0);
    }
    println!("dunite solid vs TableEos::principal_hugoniot: worst relative difference {worst:.2e}");
}

#[test]
fn mie_gruneisen_gives_the_linear_us_up() {
    let (rho0, c0, s) = (2703.0, 5350.0, 1.34);
    let h = Hugoniot::new(Eos::MieGruneisen(MieGruneisen::new(rho0, c0, s, 2.0, 900.0, 300.0)), None).unwrap();
    for up in [1.0, 100.0, 250.0, 1000.0, 3000.0, 8000.0] {
        let p = h.at_up(up).unwrap();
        let us = c0 + s * up;
        assert!((p.us - us).abs() <= 1e-6 * us, "u_p {up}: U_s {} vs {us}", p.us);
        assert!((p.pressure - rho0 * us * up).abs() <= 1e-6 * rho0 * us * up);
        assert!((p.density - rho0 * us / (us - up)).abs() <= 1e-6 * p.density);
    }
}

#[test]
fn symmetric_impact_is_half_the_velocity() {
    for h in [Hugoniot::new(dunite(), None).unwrap(), porous_dunite(0.7, 1.0)] {
        for v in [750.0, 2000.0] {
            let imp = h.symmetric_impact(v).unwrap();
            assert_eq!(imp.target.up, 0.5 * v);
            assert_eq!(imp.target, h.at_up(0.5 * v).unwrap());
        }
    }
}

#[test]
fn dense_flyer_impact_balances_momentum() {
    for phi0 in [0.5, 0.7] {
        let target = porous_dunite(phi0, 1.0);
        let flyer = target.solid();
        for v in [750.0, 1000.0, 3000.0] {
            let imp = target.impact_by(&flyer, v).unwrap();
            let u = imp.target.up;
            let p_t = target.at_up(u).unwrap().pressure;
            let p_f = flyer.at_up(v - u).unwrap().pressure;
            assert!((p_t - p_f).abs() <= 1e-6 * p_t, "v {v}: P_target {p_t} vs P_flyer {p_f}");
            assert!((imp.flyer.up - (v - u)).abs() < 1e-9 * v);
            // the dense flyer is barely slowed: u close to v
            assert!(u > 0.5 * v && u < v);
        }
    }
    // non-porous on non-porous of the same material: v/2
    let solid = Hugoniot::new(dunite(), None).unwrap();
    let imp = solid.impact_by(&solid.solid(), 1000.0).unwrap();
    assert!((imp.target.up - 500.0).abs() < 1e-6, "{}", imp.target.up);
}

fn check_jump_conditions(h: &Hugoniot, p: &HugoniotPoint) {
    check_jump_conditions_theta(h, p, 0.0);
}

/// The jump conditions, the porous EOS and the master curve at ln(V/V00) − θ(e − e0).
fn check_jump_conditions_theta(h: &Hugoniot, p: &HugoniotPoint, theta: f64) {
    let ini = h.initial();
    let m = h.model().unwrap();
    let (v00, v) = (1.0 / ini.density, 1.0 / p.density);
    // mass
    let mass = ini.density * p.us;
    assert!((mass - p.density * (p.us - p.up)).abs() <= 1e-8 * mass, "mass");
    // momentum
    let mom = ini.density * p.us * p.up;
    assert!(((p.pressure - ini.pressure) - mom).abs() <= 1e-8 * mom, "momentum: {} vs {mom}", p.pressure - ini.pressure);
    // energy
    let de = 0.5 * (p.pressure + ini.pressure) * (v00 - v);
    assert!(((p.energy - ini.energy) - de).abs() <= 1e-8 * de, "energy: {} vs {de}", p.energy - ini.energy);
    // the porous EOS
    let rho_s = p.distension * p.density;
    let ps = h.eos().pressure_sound(rho_s, p.energy).0;
    assert!((ps / p.distension - p.pressure).abs() <= 1e-8 * p.pressure, "EOS");
    // the ε–α master curve at ε_v = ln(V/V00), less the thermal strain
    let a = m.alpha_of_strain((v / v00).ln() - theta * (p.energy - ini.energy));
    assert!((p.distension - a).abs() <= 1e-12 * a, "α {} vs curve {a}", p.distension);
    assert!((1.0..=m.alpha0).contains(&p.distension));
}

#[test]
fn porous_points_satisfy_rankine_hugoniot_and_the_master_curve() {
    for phi0 in [0.5, 0.7] {
        for alpha_x in [1.0, 1.06] {
            let h = porous_dunite(phi0, alpha_x);
            let ini = *h.initial();
            assert!((ini.density - 3320.0 * (1.0 - phi0)).abs() < 1e-9);
            let mut last_p = 0.0;
            for up in [5.0, 50.0, 200.0, 375.0, 500.0, 750.0, 1000.0, 1500.0, 2500.0, 4000.0, 6000.0] {
                let p = h.at_up(up).unwrap();
                check_jump_conditions(&h, &p);
                assert!(p.pressure > last_p, "P increases with u_p");
                last_p = p.pressure;
            }
        }
    }
    // 80 % porous at high u_p: close to the anomalous limit V00/V -> 1 + 2/Γ, where the
    // bulk density stays below the solid's (ρ/ρ_s0 ≈ 0.69 at 12 km/s, α ≈ 1.48)
    let h = porous_dunite(0.8, 1.0);
    let mut last_rho = 0.0;
    for up in [3000.0, 5000.0, 8000.0, 10000.0, 12000.0] {
        let p = h.at_up(up).unwrap();
        check_jump_conditions(&h, &p);
        assert!(p.density > last_rho && p.density < 0.7 * 3320.0 && p.distension > 1.4, "{p:?}");
        last_rho = p.density;
    }
}

/// With the thermal strain left out of the compaction strain (the default), the
/// points still obey the jump conditions, α sits on the master curve at
/// ln(V/V00) − θ(e − e0), θ = Γ0/c0² of the table (Γ0 = 0.82 and c0 = 6.6 km/s of
/// the dunite deck: 1.8825e-8 kg/J), and the matrix compacts more than without it.
#[test]
fn thermal_strain_hugoniot_obeys_the_jump_conditions_and_the_shifted_curve() {
    let theta = mesoshock::porosity::thermal_expansion(&dunite());
    assert!((theta / (0.82 / (6600.0f64 * 6600.0)) - 1.0).abs() < 1e-3, "theta {theta}");
    let plain = porous_dunite(0.7, 1.0);
    let h = porous_dunite(0.7, 1.0).with_thermal_strain();
    let (ini, m) = (*h.initial(), *h.model().unwrap());
    for up in [100.0, 300.0, 700.0, 1000.0, 1500.0] {
        let p = h.at_up(up).unwrap();
        check_jump_conditions_theta(&h, &p, theta);
        let (v00, v) = (1.0 / ini.density, 1.0 / p.density);
        let e = ini.energy + 0.5 * up * up + ini.pressure * (v00 - v);
        let want = m.alpha_of_strain((v / v00).ln() - theta * (e - ini.energy));
        assert!((p.distension - want).abs() < 1e-12, "u_p {up}: alpha {} vs {want}", p.distension);
        assert!(p.distension < plain.at_up(up).unwrap().distension, "u_p {up}");
    }
    // `mesoshock hugoniot` applies it unless told not to.
    let with = run(&args(&["--material", "dunite", "--porosity", "0.7", "--up", "1000", "--json"])).unwrap();
    let without = run(&args(&["--material", "dunite", "--porosity", "0.7", "--up", "1000", "--json", "--no-thermal-strain"])).unwrap();
    let alpha = |s: &str| serde_json::from_str::<serde_json::Value>(s).unwrap()[0]["distension"].as_f64().unwrap();
    assert_eq!(alpha(&with), h.at_up(1000.0).unwrap().distension);
    assert_eq!(alpha(&without), plain.at_up(1000.0).unwrap().distension);
}

#[test]
fn porous_hugoniot_is_much_hotter_than_the_solid_one_at_equal_pressure() {
    let solid = Hugoniot::new(dunite(), None).unwrap();
    for phi0 in [0.5, 0.7] {
        let h = porous_dunite(phi0, 1.0);
        for up in [500.0, 1000.0, 2000.0] {
            let p = h.at_up(up).unwrap();
            // the solid point at the same pressure (bisection in u_p)
            let (lo, hi) = mesoshock::roots::bisect(1.0, 10_000.0, 100, mesoshock::roots::never, |up| solid.at_up(up).unwrap().pressure < p.pressure);
            let s = solid.at_up(0.5 * (lo + hi)).unwrap();
            assert!((s.pressure - p.pressure).abs() < 1e-6 * p.pressure);
            let t0 = h.initial().temperature;
            println!("phi0 {phi0}, P {:.3} GPa: porous T {:.1} K, solid T {:.1} K", p.pressure * 1e-9, p.temperature, s.temperature);
            assert!(
                p.temperature - t0 > 20.0 * (s.temperature - t0) && p.temperature > t0 + 100.0,
                "φ0 {phi0}, P {:.3} GPa: porous T {:.0} K vs solid {:.0} K",
                p.pressure * 1e-9,
                p.temperature,
                s.temperature
            );
        }
    }
}

#[test]
fn run_prints_a_table_and_json_that_parses_back() {
    let text = run(&args(&["--material", "dunite", "--porosity", "0.7", "--up", "500,1000"])).unwrap();
    assert!(text.contains("up m/s") && text.contains("P GPa") && text.contains("rho kg/m^3"), "{text}");
    assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 3, "{text}");

    let a = args(&[
        "--material",
        "dunite",
        "--porosity",
        "0.5",
        "--eps-e",
        "-1e-5",
        "--alpha-x",
        "1.06",
        "--impact",
        "750,1000,3000",
        "--flyer",
        "dense",
        "--json",
    ]);
    assert_eq!(a.flyer, Some(Flyer::Dense));
    assert_eq!(a.impact, vec![750.0, 1000.0, 3000.0]);
    let json = run(&a).unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let list = v.as_array().unwrap();
    assert_eq!(list.len(), 3);
    let target = porous_dunite(0.5, 1.06).with_thermal_strain();
    let flyer = target.solid();
    for (obj, vel) in list.iter().zip([750.0, 1000.0, 3000.0]) {
        let o = obj.as_object().unwrap();
        let mut keys: Vec<&str> = o.keys().map(|k| k.as_str()).collect();
        keys.sort_unstable();
        assert_eq!(keys, ["density", "distension", "pressure", "temperature", "up", "us"]);
        let expect = target.impact_by(&flyer, vel).unwrap().target;
        // (serde_json's default float parser may differ in the last bit)
        for (key, x) in [
            ("up", expect.up),
            ("us", expect.us),
            ("pressure", expect.pressure),
            ("density", expect.density),
            ("distension", expect.distension),
            ("temperature", expect.temperature),
        ] {
            let got = o[key].as_f64().unwrap();
            assert!((got - x).abs() <= 1e-14 * x.abs(), "{key}: {got} vs {x}");
        }
    }
    // defaults
    let d = args(&["--material", "serpentine", "--up", "1000"]);
    assert_eq!((d.porosity, d.kappa, d.alpha_x, d.eps_e, d.chi), (0.0, 0.98, 1.0, -1e-5, 1.0));
    assert!(run(&d).unwrap().contains("non-porous"));
}

#[test]
fn bad_options_give_errors_naming_them() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["--porosity", "1.2", "--up", "1000"], &["--porosity 1.2", "[0, 1)"]),
        (&["--porosity", "-0.1", "--up", "1000"], &["--porosity -0.1", "[0, 1)"]),
        (&["--porosity", "0.7", "--kappa", "0", "--up", "1000"], &["--kappa 0", "> 0"]),
        (&["--porosity", "0.7", "--eps-e", "0.01", "--up", "1000"], &["--eps-e 0.01", "<= 0"]),
        (&["--porosity", "0.7", "--chi", "1.5", "--up", "1000"], &["--chi 1.5", "(0, 1]"]),
        (&["--porosity", "0.7", "--alpha-x", "5", "--up", "1000"], &["--alpha-x 5", "[1, "]),
        (&["--porosity", "0.7", "--alpha-x", "0.9", "--up", "1000"], &["--alpha-x 0.9"]),
        (&["--up", "0"], &["--up 0", "positive"]),
        (&["--up", "500,-3"], &["--up -3", "positive"]),
        (&["--impact", "-750"], &["--impact -750", "positive"]),
    ];
    for (line, needles) in cases {
        let mut l = vec!["--material", "dunite"];
        l.extend_from_slice(line);
        let err = run(&args(&l)).unwrap_err();
        for n in *needles {
            assert!(err.contains(n), "{l:?}: {err:?} lacks {n:?}");
        }
    }
    let err = run(&args(&["--material", "no_such_rock", "--up", "1000"])).unwrap_err();
    assert!(err.contains("--material no_such_rock") && err.contains("dunite"), "{err}");
    // beyond the reachable range: an error message, not a panic or NaN
    for phi0 in ["0", "0.7"] {
        let err = run(&args(&["--material", "dunite", "--porosity", phi0, "--up", "1e6"])).unwrap_err();
        assert!(err.starts_with("--up 1000000: ") && err.contains("beyond the reachable range"), "{err}");
        assert!(!err.contains("NaN"), "{err}");
    }
    // clap-level: --up with --impact, neither, a bad --flyer
    assert!(Cli::try_parse_from(["h", "--material", "dunite", "--up", "1", "--impact", "1"]).is_err());
    assert!(Cli::try_parse_from(["h", "--material", "dunite"]).is_err());
    let err = run(&args(&["--material", "dunite", "--up", "1", "--flyer", "dense"])).unwrap_err();
    assert!(err.contains("--flyer") && err.contains("--impact"), "{err}");
    assert!(Cli::try_parse_from(["h", "--material", "dunite", "--impact", "1", "--flyer", "foam"]).is_err());
}

/// The reference numbers for the hydro tests (printed with `--nocapture`).
#[test]
fn reference_impact_table() {
    println!("dunite table, kappa 0.98, eps_e -1e-5, chi 1: target state of impacts");
    println!("{:>5} {:>6} {:>6} {:>8} {:>9} {:>9} {:>10} {:>9} {:>8}", "phi0", "alpha_x", "flyer", "v m/s", "up m/s", "Us m/s", "P GPa", "alpha", "T K");
    for phi0 in [0.5, 0.7] {
        for alpha_x in [1.0, 1.06] {
            let h = porous_dunite(phi0, alpha_x);
            let solid = h.solid();
            for v in [750.0, 1000.0, 1500.0, 2000.0, 3000.0] {
                for (name, imp) in [("same", h.symmetric_impact(v).unwrap()), ("dense", h.impact_by(&solid, v).unwrap())] {
                    let p = imp.target;
                    check_jump_conditions(&h, &p);
                    println!(
                        "{phi0:>5} {alpha_x:>6} {name:>6} {v:>8.0} {:>9.2} {:>9.2} {:>10.5} {:>9.5} {:>8.1}",
                        p.up,
                        p.us,
                        p.pressure * 1e-9,
                        p.distension,
                        p.temperature
                    );
                }
            }
        }
    }
}
