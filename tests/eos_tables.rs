//! Tabular EOS: readers on real ANEOS tables, lookups, inversion, round trips,
//! rejection of broken files, and the principal Hugoniot against the M-ANEOS listing.
//!
//! The M-ANEOS tables are vendored under `data/maneos/` (data/SOURCES.md) and read in
//! place. The checks on tables that stay outside the repository (the iSALE
//! `dunite_.aneos`, the pyKO water SESAME table) are the `reference_data_*` tests:
//! ignored by default, run with
//! `MESOSHOCK_REFERENCE_DATA=/path/to/reference/data cargo test --release --test eos_tables reference_data_ -- --ignored`
//! (they fail, not skip, when the variable or the file is missing).
//!
//! Run with `--nocapture` to see the measured numbers.

use std::path::{Path, PathBuf};

use mesoshock::eos::EquationOfState;
use mesoshock::eos::formats::{self, TableFormat, read_table, sesame, write_table};
use mesoshock::eos::table::{TableData, TableEos, TableError, TableErrorKind, TableHint};

#[path = "support/refdata.rs"]
mod refdata;
use refdata::{reference, vendored};

/// Outside the repository (`$MESOSHOCK_REFERENCE_DATA/...`).
const ISALE_DUNITE: &str = "isale-dellen-eos/eos/dunite_.aneos";
const WATER_STD: &str = "pyko/eos/sesext-5phase-h2o/NEW-SESAME-STD.TXT";
/// Vendored (`data/maneos/...`).
const MANEOS_DUNITE: &str = "dunite_.aneos";
const MANEOS_SERP: &str = "serpentine_.aneos";
const MANEOS_DUNITE_STD: &str = "dunite_.NEW-SESAME-STD.TXT";
const MANEOS_DUNITE_EXT: &str = "dunite_.NEW-SESAME-EXT.TXT";
const MANEOS_SERP_STD: &str = "serpentine_.NEW-SESAME-STD.TXT";
const MANEOS_SERP_EXT: &str = "serpentine_.NEW-SESAME-EXT.TXT";

fn node(d: &TableData, j: usize, k: usize) -> (f64, f64, f64) {
    let i = d.index(j, k);
    (d.e[i], d.p[i], d.cs[i])
}

fn sci(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>().join(", ")
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b { 0.0 } else { (a - b).abs() / a.abs().max(b.abs()) }
}

/// Deterministic xorshift64* generator (seeded), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

// ---------------------------------------------------------------------------------
// Readers: spot values read from the file text
// ---------------------------------------------------------------------------------

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_isale_antab_spot_values() {
    let d = read_table(&reference(ISALE_DUNITE)).unwrap();
    assert_eq!((d.temp.len(), d.rho.len()), (60, 120));
    assert_eq!(d.description[0], "Dunite with molecules, ANEOS version: Ivanov, 2000");
    assert_eq!((d.t_ref, d.rho_ref, d.p_ref), (300.0, 3320.0, 1e5));
    assert_eq!(d.temp[9], 300.0);
    assert_eq!(d.temp[59], 0.867006569490e5);
    assert_eq!(d.rho[0], 1e-3);
    assert_eq!(d.rho[65], 0.323878611760e4);
    assert_eq!(d.rho[119], 0.316477699757e5);
    // line 21: `.124067360510E+04   .454278442155-101   .100000000000E-11`
    assert_eq!(node(&d, 0, 0), (1240.6736051, 0.454278442155e-101, 1e-12));
    assert_eq!(node(&d, 9, 65), (389082.905736, -2672621144.39, 5264.616978));
    assert_eq!(node(&d, 9, 66), (369969.150844, 1026132768.01, 6683.82841979));
    assert_eq!(node(&d, 30, 80), (0.615789261778e7, 0.763319230228e11, 0.179535170203e4));
    assert_eq!(node(&d, 59, 119), (798137667.02, 3.36837274064e13, 46951.3814392));
    assert!(d.s.is_none());
    let t = TableEos::new(d, "dunite_.aneos").unwrap();
    println!("iSALE dunite: {} E(T) defects: {:?}", t.energy_defects().len(), t.energy_defects());
    assert_eq!(t.energy_defects().len(), 1);
}

#[test]
fn maneos_antab_spot_values() {
    let d = read_table(&vendored(MANEOS_DUNITE)).unwrap();
    assert_eq!((d.temp.len(), d.rho.len()), (60, 120));
    assert_eq!((d.t_ref, d.rho_ref, d.p_ref), (298.0, 3320.0, 1e5));
    assert_eq!(node(&d, 0, 0), (-1.21522454, 9.99999968e-22, 1e-12));
    assert_eq!(node(&d, 9, 65), (1.55693707e5, -3.25236505e9, 6.09869218e3));
    assert_eq!(node(&d, 9, 66), (1.36921142e5, 1.02343455e9, 6.63798461e3));
    assert_eq!(node(&d, 59, 119), (7.72667335e8, 3.30489032e13, 4.65761912e4));
    assert_eq!(d.rho[65], 3.23878612e3);
    let t = TableEos::new(d, "dunite_.aneos").unwrap();
    let low_t = t.energy_defects().iter().filter(|x| x.t_hi <= 80.0).count();
    println!(
        "M-ANEOS dunite: {} E(T) defects, {} of them below 80 K; others: {:?}",
        t.energy_defects().len(),
        low_t,
        t.energy_defects().iter().filter(|x| x.t_hi > 80.0).collect::<Vec<_>>()
    );

    let s = read_table(&vendored(MANEOS_SERP)).unwrap();
    assert_eq!((s.t_ref, s.rho_ref, s.p_ref), (298.0, 2500.0, 1e5));
    assert_eq!(node(&s, 0, 0), (-8.99469305e-3, 9.99999968e-22, 1e-12));
    assert_eq!(node(&s, 9, 65), (1.06469992e6, 2.09317499e10, 5.72774811e3));
    assert_eq!(node(&s, 59, 119), (8.07572848e8, 3.33161059e13, 4.73949570e4));
    let t = TableEos::new(s, "serpentine_.aneos").unwrap();
    println!("M-ANEOS serpentine: {} E(T) defects", t.energy_defects().len());
}

#[test]
fn maneos_sesame_matches_antab() {
    // read_table pairs the STD file with the EXT file beside it
    for (std, ext, antab) in [(MANEOS_DUNITE_STD, MANEOS_DUNITE_EXT, MANEOS_DUNITE), (MANEOS_SERP_STD, MANEOS_SERP_EXT, MANEOS_SERP)] {
        let s = read_table(&vendored(std)).unwrap();
        assert!(s.description.iter().any(|l| l.contains("c_s and S from")), "{:?}", s.description);
        assert_eq!(sesame::read_sesame(&vendored(std), Some(&vendored(ext))).unwrap(), s);
        let a = read_table(&vendored(antab)).unwrap();
        assert_eq!((s.rho.len(), s.temp.len()), (120, 60));
        assert_eq!((s.t_ref, s.rho_ref), (a.t_ref, a.rho_ref));
        let mut worst = [0.0f64; 5];
        for k in 0..120 {
            worst[0] = worst[0].max(rel(s.rho[k], a.rho[k]));
        }
        for j in 0..60 {
            worst[1] = worst[1].max(rel(s.temp[j], a.temp[j]));
        }
        for i in 0..s.p.len() {
            worst[2] = worst[2].max(rel(s.p[i], a.p[i]));
            worst[3] = worst[3].max(rel(s.e[i], a.e[i]));
            worst[4] = worst[4].max(rel(s.cs[i], a.cs[i]));
        }
        println!("{std} vs {antab}: max relative difference rho, T, P, E, cs = {}", sci(&worst));
        // The .aneos files are the same numbers printed to 9 digits after the unit change.
        assert!(worst.iter().all(|&w| w < 1e-8), "{worst:?}");
        // spot values from the SESAME text (GPa, MJ/kg, cm/s, MJ/K/kg)
        let i = s.index(9, 66);
        if std == MANEOS_DUNITE_STD {
            assert_eq!(s.rho[66], 3.34323277 * 1e3);
            assert_eq!(s.p[i], 1.02343455 * 1e9);
            assert_eq!(s.e[i], 1.36921142e-1 * 1e6);
            assert_eq!(s.cs[i], 6.63798461e5 * 1e-2);
            assert_eq!(s.s.as_ref().unwrap()[i], 6.96495055e-4 * 1e6);
        }
        // Without EXT: c_s computed from the STD table.
        let no_ext = sesame::read_sesame(&vendored(std), None).unwrap();
        let mut errs: Vec<f64> = Vec::new();
        let mut errs_all: Vec<f64> = Vec::new();
        for j in 0..60 {
            for k in 0..120 {
                let i = s.index(j, k);
                if s.cs[i] < 1.0 {
                    continue; // ANEOS floor (1e-12 m/s) where P is the 1e-21 Pa floor too
                }
                let r = rel(no_ext.cs[i], s.cs[i]);
                errs_all.push(r);
                if s.rho[k] > 2000.0 && s.rho[k] < 7000.0 && s.temp[j] > 200.0 && s.temp[j] < 5000.0 && s.p[i] > 0.0 {
                    errs.push(r);
                }
            }
        }
        errs.sort_by(f64::total_cmp);
        errs_all.sort_by(f64::total_cmp);
        let within = |v: &[f64], x: f64| 100.0 * v.iter().filter(|&&r| r <= x).count() as f64 / v.len() as f64;
        println!(
            "{std}: c_s from STD thermodynamics vs EXT (nodes with c_EXT >= 1 m/s): compressed solid (2000<rho<7000, 200<T<5000 K, P>0, {} nodes): \
             {:.0} % within 1 %, median {:.2e}, 90 % {:.2e}, max {:.2e}; whole table ({} nodes) {:.0} % within 1 %, median {:.2e}, 90 % {:.2e}",
            errs.len(),
            within(&errs, 0.01),
            errs[errs.len() / 2],
            errs[errs.len() * 9 / 10],
            errs[errs.len() - 1],
            errs_all.len(),
            within(&errs_all, 0.01),
            errs_all[errs_all.len() / 2],
            errs_all[errs_all.len() * 9 / 10]
        );
        assert!(errs[errs.len() / 2] < 0.05);
    }
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_pyko_water_sesame() {
    let path = reference(WATER_STD);
    let d = read_table(&path).unwrap();
    assert_eq!((d.rho.len(), d.temp.len()), (345, 230));
    assert!(d.s.is_none() && d.description.iter().any(|l| l.contains("c_s computed")));
    assert_eq!((d.t_ref, d.rho_ref), (298.0, 1000.0));
    // line 7 column 51: 5.00000007e-14 g/cm^3
    assert_eq!(d.rho[1], 5.00000007e-14 * 1e3);
    assert_eq!(d.rho[0], 0.0);
    assert_eq!(d.temp[229], 1e5);
    let i = d.index(100, 200);
    assert_eq!(d.rho[200], 1.089375 * 1e3);
    assert_eq!(d.temp[100], 3.15125e2);
    assert_eq!(d.p[i], 2.87132030e-1 * 1e9);
    assert_eq!(d.e[i], 7.82264222e-1 * 1e6);
    let i = d.index(229, 344);
    assert_eq!((d.p[i], d.e[i]), (2.16647301e3 * 1e9, 5.32602540e2 * 1e6));
    // the rho = 0 (and T = 0) nodes are ordinary nodes: the file reads as it is
    let w = TableEos::from_file(&path).unwrap();
    println!("water as read: {} E(T) defects", w.energy_defects().len());
    let (p, e, _) = w.state_rt(1000.0, 298.0);
    let st = w.state(1000.0, e);
    assert!(rel(st.t, 298.0) < 1e-9 && rel(st.p, p) < 1e-9, "{st:?}");
    println!("water at (1000 kg/m^3, 298 K): P = {p:.4e} Pa, E = {e:.4e} J/kg, c = {:.1} m/s", st.c);
    // above the first positive node the lookups are those of the table without it
    let trimmed = TableEos::new(d.without_density_nodes_below(0.0), "water").unwrap();
    for (r, t) in [(1000.0, 298.0), (d.rho[1], 300.0), (2.5 * d.rho[1], 1e3), (3000.0, 5e4)] {
        assert_eq!(w.state_rt(r, t), trimmed.state_rt(r, t), "rho {r}, T {t}");
        let e = w.state_rt(r, t).1;
        assert_eq!(w.state(r, e), trimmed.state(r, e), "rho {r}, e {e}");
    }
}

/// A small SESAME STD text in the M-ANEOS layout whose grids start at ρ = 0 and T = 0,
/// as the pyKO water table does (which cannot be vendored: GPL). File units (g/cm³, K,
/// GPa, MJ/kg) of P = 0.01 (ρ − 1) + 1e-4 ρ T and E = 1e-3 T + 0.1 ρ + 1e-5 ρ T, both of
/// the form a + bρ + cT + dρT, which bilinear interpolation reproduces exactly: any
/// wrong cell or weight shows.
fn zero_node_sesame() -> String {
    let rho = [0.0, 0.5, 1.0, 2.0];
    let temp = [0.0, 300.0, 1000.0];
    let p = |r: f64, t: f64| 0.01 * (r - 1.0) + 1e-4 * r * t;
    let e = |r: f64, t: f64| 1e-3 * t + 0.1 * r + 1e-5 * r * t;
    let mut words = vec![rho.len() as f64, temp.len() as f64];
    words.extend(rho);
    words.extend(temp);
    for f in [&p as &dyn Fn(f64, f64) -> f64, &e, &|r: f64, t: f64| e(r, t) - t * 1e-3] {
        for &t in &temp {
            words.extend(rho.iter().map(|&r| f(r, t)));
        }
    }
    let lines = |w: &[f64]| w.chunks(5).map(|c| c.iter().map(|x| format!("{x:>16.8E}")).collect::<String>() + "\n").collect::<String>();
    format!(
        " INDEX      MATID =      1    NWDS =        9\n{} RECORD     TYPE =  201     NWDS =        5\n{} RECORD     TYPE =  301     NWDS = {:>8}\n{}",
        lines(&[1.0, 0.0, 0.0, 1.0, 2.0, 201.0, 301.0, 5.0, words.len() as f64]),
        lines(&[1.0, 2.0, 1.0, 2e10, 300.0]),
        words.len(),
        lines(&words)
    )
}

#[test]
fn sesame_with_zero_first_nodes_reads_and_works() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("zero.NEW-SESAME-STD.TXT");
    std::fs::write(&path, zero_node_sesame()).unwrap();
    let d = read_table(&path).unwrap();
    assert_eq!((d.rho[0], d.temp[0]), (0.0, 0.0));
    assert_eq!((d.rho[1], d.temp[1]), (500.0, 300.0));
    let t = TableEos::from_file(&path).unwrap();
    let p_si = |r: f64, tt: f64| (0.01 * (r * 1e-3 - 1.0) + 1e-4 * r * 1e-3 * tt) * 1e9;
    let e_si = |r: f64, tt: f64| (1e-3 * tt + 0.1 * r * 1e-3 + 1e-5 * r * 1e-3 * tt) * 1e6;
    // Everywhere in the grid, including the cells at the zero nodes.
    let mut rng = Rng(0x005e_5a0e);
    for _ in 0..500 {
        let (r, tt) = (2000.0 * rng.next(), 1000.0 * rng.next());
        let (p, e, c) = t.state_rt(r, tt);
        assert!(rel(p, p_si(r, tt)) < 1e-12 || (p - p_si(r, tt)).abs() < 1e-3, "P at rho {r}, T {tt}: {p} vs {}", p_si(r, tt));
        assert!(rel(e, e_si(r, tt)) < 1e-12, "E at rho {r}, T {tt}: {e} vs {}", e_si(r, tt));
        assert!(c.is_finite() && c >= 0.0, "c_s at rho {r}, T {tt}: {c}");
        // the inversion above the first positive nodes, where E rises with T
        if r >= d.rho[1] && tt >= d.temp[1] {
            let st = t.state(r, e);
            assert!(rel(st.t, tt) < 1e-9, "T at rho {r}, e {e}: {} vs {tt}", st.t);
            assert!(rel(st.p, p) < 1e-9);
        }
    }
    assert_eq!(t.clamps().total(), 0, "{}", t.clamps());
    // The computed sound speed uses the isothermal derivative at rho = 0.
    let dpdr: f64 = 0.01 * 1e9 / 1e3;
    assert!(rel(d.cs[0], dpdr.sqrt()) < 1e-9, "c_s(0, 0) = {}", d.cs[0]);
    // `eos info` reads it too.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_mesoshock")).args(["eos", "info"]).arg(&path).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("rho  0.000000e0 .. 2.000000e3 kg/m^3") && out.contains("T    0.000000e0 .. 1.000000e3 K"), "{out}");
}

// ---------------------------------------------------------------------------------
// Lookups
// ---------------------------------------------------------------------------------

/// Column k increases strictly in E for all T intervals at or above j.
fn column_monotone_from(d: &TableData, k: usize, j: usize) -> bool {
    (j..d.temp.len() - 1).all(|jj| d.e[d.index(jj + 1, k)] > d.e[d.index(jj, k)])
}

/// P, E, c_s exact at every node of the table at `path`; T(rho, E) exact where the
/// isochore is monotone.
fn check_lookups_reproduce_nodes(path: &Path, rel_path: &str) {
    let d = read_table(path).unwrap();
    let t = TableEos::new(d.clone(), rel_path).unwrap();
    let (mut checked_t, mut skipped) = (0, 0);
    for j in 0..d.temp.len() {
        for k in 0..d.rho.len() {
            let (e, p, c) = node(&d, j, k);
            assert_eq!(t.state_rt(d.rho[k], d.temp[j]), (p, e, c), "{rel_path} node ({j}, {k})");
            if column_monotone_from(&d, k, j) && (j == 0 || d.e[d.index(j - 1, k)] < e) {
                let st = t.state(d.rho[k], e);
                assert_eq!(st.t, d.temp[j], "{rel_path} T at node ({j}, {k})");
                assert_eq!(st.p, p, "{rel_path} P at node ({j}, {k})");
                assert_eq!(st.c, c.max(t.sound_floor()));
                checked_t += 1;
            } else {
                skipped += 1;
            }
        }
    }
    println!("{rel_path}: P, E, cs exact at all nodes; T(rho, E) exact at {checked_t} nodes ({skipped} on non-monotone isochore parts)");
    assert_eq!(t.clamps().total(), 0);
}

#[test]
fn lookups_reproduce_nodes() {
    for name in [MANEOS_DUNITE, MANEOS_SERP] {
        check_lookups_reproduce_nodes(&vendored(name), name);
    }
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_lookups_reproduce_nodes_isale() {
    check_lookups_reproduce_nodes(&reference(ISALE_DUNITE), ISALE_DUNITE);
}

/// T(rho, E) inverts E(rho, T) at 200 000 random interior points of the table at
/// `path` (seeded; the same points for every table), and the speed of the lookups.
fn check_inversion_at_random_interior_points(path: &Path, rel_path: &str) {
    let d = read_table(path).unwrap();
    let t = TableEos::new(d.clone(), rel_path).unwrap();
    let mut rng = Rng(0x9E3779B97F4A7C15);
    // Log-uniform sampling needs positive bounds: a table whose grid starts at 0 (SESAME)
    // is sampled from its first positive node.
    let positive = |g: &[f64]| g.iter().copied().find(|&x| x > 0.0).unwrap();
    let (lr0, lr1) = (positive(&d.rho).ln(), d.rho[d.rho.len() - 1].ln());
    let (lt0, lt1) = (positive(&d.temp).ln(), d.temp[d.temp.len() - 1].ln());
    let n = 200_000;
    let (mut worst_t, mut worst_e, mut nonmono) = (0.0f64, 0.0f64, 0);
    let mut hint = TableHint::default();
    for _ in 0..n {
        let rho = (lr0 + (lr1 - lr0) * rng.next()).exp().clamp(d.rho[0], d.rho[d.rho.len() - 1]);
        let temp = (lt0 + (lt1 - lt0) * rng.next()).exp().clamp(d.temp[0], d.temp[d.temp.len() - 1]);
        let (_, e, _) = t.state_rt(rho, temp);
        let st = t.state(rho, e);
        // a hint (stale, from the previous point, or exact) never changes the result
        assert_eq!(t.state_with_hint(rho, e, &mut hint), st);
        assert_eq!(t.state_with_hint(rho, e, &mut hint), st);
        let (p2, e2, _) = t.state_rt(rho, st.t);
        let scale = e.abs().max(1.0);
        worst_e = worst_e.max((e2 - e).abs() / scale);
        assert!((e2 - e).abs() <= 1e-9 * scale, "{rel_path}: rho {rho} T {temp}: E {e} -> T {} -> E {e2}", st.t);
        assert!((p2 - st.p).abs() <= 1e-9 * st.p.abs().max(1e8), "{p2} vs {}", st.p);
        let k = d.rho.partition_point(|&r| r <= rho).saturating_sub(1).min(d.rho.len() - 2);
        let j = d.temp.partition_point(|&x| x <= temp).saturating_sub(1).min(d.temp.len() - 2);
        if column_monotone_from(&d, k, j) && column_monotone_from(&d, k + 1, j) {
            worst_t = worst_t.max(rel(st.t, temp));
            assert!(rel(st.t, temp) <= 1e-6, "{rel_path}: rho {rho} T {temp} -> {}", st.t);
        } else {
            nonmono += 1;
        }
    }
    println!(
        "{rel_path}: {n} random (rho, T): max |dT|/T = {worst_t:.2e} (monotone cells), \
         max |E(T(e)) - e|/|e| = {worst_e:.2e}; {nonmono} points in non-monotone cells (E checked only)"
    );
    assert_eq!(t.clamps().total(), 0);
    // speed of state(rho, e) (informational)
    let pts: Vec<(f64, f64)> = (0..4096)
        .map(|_| {
            let rho = 2000.0 + 5000.0 * rng.next();
            let temp = 250.0 + 5000.0 * rng.next();
            (rho, t.state_rt(rho, temp).1)
        })
        .collect();
    let reps = 250;
    let start = std::time::Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for &(r, e) in &pts {
            let s = t.state(r, e);
            acc += s.p + s.c + s.t;
        }
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / (reps * pts.len()) as f64;
    // coherent: neighbouring lookups in neighbouring states, as along a grid row
    let line: Vec<(f64, f64)> = (0..4096)
        .map(|i| {
            let x = i as f64 / 4096.0;
            let rho = 3000.0 + 1500.0 * x + 50.0 * (40.0 * x).sin();
            let temp = 300.0 + 1500.0 * x * x;
            (rho, t.state_rt(rho, temp).1)
        })
        .collect();
    let start = std::time::Instant::now();
    for _ in 0..reps {
        for &(r, e) in &line {
            let s = t.state(r, e);
            acc += s.p + s.c + s.t;
        }
    }
    let ns_line = start.elapsed().as_secs_f64() * 1e9 / (reps * line.len()) as f64;
    let start = std::time::Instant::now();
    let mut hint = TableHint::default();
    for _ in 0..reps {
        for &(r, e) in &line {
            let s = t.state_with_hint(r, e, &mut hint);
            acc += s.p + s.c + s.t;
        }
    }
    let ns_hint = start.elapsed().as_secs_f64() * 1e9 / (reps * line.len()) as f64;
    println!(
        "{rel_path}: TableEos::state {ns:.1} ns per call at random states, {ns_line:.1} ns along a smooth path, \
         {ns_hint:.1} ns there with state_with_hint (checksum {acc:.3e})"
    );
}

#[test]
fn inversion_at_random_interior_points() {
    for name in [MANEOS_DUNITE, MANEOS_SERP] {
        check_inversion_at_random_interior_points(&vendored(name), name);
    }
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_inversion_at_random_interior_points_isale() {
    check_inversion_at_random_interior_points(&reference(ISALE_DUNITE), ISALE_DUNITE);
}

#[test]
fn table_eos_is_shareable_between_threads() {
    fn check<T: Send + Sync + Clone + std::fmt::Debug>() {}
    check::<TableEos>();
}

#[test]
fn clamps_are_counted_across_threads() {
    use rayon::prelude::*;
    let t = TableEos::from_file(&vendored(MANEOS_DUNITE)).unwrap();
    let before = t.clamps();
    assert_eq!(before.total(), 0);
    let clone = t.clone();
    (0..10_000).into_par_iter().for_each(|i| {
        let _ = clone.state(1e-5, 1e6); // rho below the grid
        let _ = clone.state(1e6, 1e6); // rho above
        let _ = clone.state(3320.0, -1e12); // e below
        if i % 2 == 0 {
            let _ = clone.state(3320.0, 1e12); // e above
        }
    });
    let c = t.clamps();
    println!("clamps after the parallel loop: {c}");
    assert_eq!((c.rho_low, c.rho_high, c.e_high), (10_000, 10_000, 5_000));
    // e = 1e6 J/kg lies inside the 1e-3 kg/m^3 isochore but below the cold energy of the
    // densest one, so the rho_high lookups are also e_low clamps
    assert_eq!(c.e_low, 20_000);
    t.reset_clamps();
    assert_eq!(clone.clamps().total(), 0);
    // below the isochore: T of the lowest energy (40 K on these isochores, see the report)
    let st = t.state(3320.0, -1e12);
    println!("e far below the table at 3320 kg/m^3: T = {} K, P = {:.4e} Pa", st.t, st.p);
    let st = t.state(3320.0, 1e12);
    assert_eq!(st.t, t.data().temp[59]);
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_isale_reference_state() {
    let t = TableEos::from_file(&reference(ISALE_DUNITE)).unwrap();
    assert_eq!(t.reference_density(), 3320.0);
    let r = t.consistent_reference_density().unwrap();
    println!("iSALE dunite: P = 1e5 Pa on the 300 K isotherm at rho = {r:.2} kg/m^3");
    assert!((r - 3314.3).abs() < 0.5, "{r}");
}

#[test]
fn trait_and_reference_state() {
    let m = TableEos::from_file(&vendored(MANEOS_DUNITE)).unwrap();
    let eos: &dyn EquationOfState = &m;
    for (rho, p) in [(3320.0, 1e5), (2000.0, 1e5), (3600.0, 15e9), (4200.0, 50e9)] {
        let e = eos.energy_from_pressure(rho, p);
        let (p2, c) = eos.pressure_sound(rho, e);
        let temp = eos.temperature(rho, e);
        println!("M-ANEOS dunite: rho {rho}, P {p:.3e} -> E {e:.6e} J/kg, T {temp:.2} K, c {c:.1} m/s");
        assert!((p2 - p).abs() < 1e-6 * p.abs().max(1e6), "{p2} vs {p}");
    }
    for (rho, temp) in [(3320.0, 298.0), (4000.0, 1500.0), (5500.0, 20000.0), (100.0, 5000.0)] {
        let (p, e, _) = m.state_rt(rho, temp);
        let e2 = eos.energy_from_pressure(rho, p);
        assert!(rel(e2, e) < 1e-9 && rel(eos.temperature(rho, e2), temp) < 1e-9, "{rho} {temp}: {e2} vs {e}");
    }
    assert_eq!(m.clamps().total(), 0);
    // 10 GPa is below the cold pressure at 3600 kg/m^3 (about 11.9 GPa): clamped, counted
    let e = eos.energy_from_pressure(3600.0, 10e9);
    println!("M-ANEOS dunite: rho 3600, P 1e10 (below the isochore) -> E {e:.6e}, T {} K, clamps {}", eos.temperature(3600.0, e), m.clamps());
    assert_eq!(m.clamps().e_low, 1);
    m.reset_clamps();
    println!("{}", m.info());
    assert!(m.info().contains("principal Hugoniot"));
}

// ---------------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------------

/// The `#ANTAB` table at `path` through mstab and back to `#ANTAB`: bit-identical f64.
fn check_antab_ours_antab(path: &Path, rel_path: &str, dir: &Path) {
    let d = read_table(path).unwrap();
    let ours = dir.join("t.mstab");
    write_table(&d, &ours, TableFormat::Ours).unwrap();
    let d2 = read_table(&ours).unwrap();
    assert_eq!(d2, d, "{rel_path}: ANTAB -> mstab not lossless");
    let back = dir.join("t.aneos");
    write_table(&d2, &back, TableFormat::Antab).unwrap();
    let d3 = read_table(&back).unwrap();
    assert_eq!(d3, d, "{rel_path}: ANTAB -> mstab -> ANTAB changed values");
}

#[test]
fn round_trip_antab_ours_antab() {
    let dir = tempfile::tempdir().unwrap();
    for name in [MANEOS_DUNITE, MANEOS_SERP] {
        check_antab_ours_antab(&vendored(name), name, dir.path());
    }
    // with entropy (from SESAME EXT): mstab keeps it bit for bit
    let s = read_table(&vendored(MANEOS_DUNITE_STD)).unwrap();
    let ours = dir.path().join("s.mstab");
    write_table(&s, &ours, TableFormat::Ours).unwrap();
    assert_eq!(read_table(&ours).unwrap(), s);
    println!("ANTAB -> mstab -> ANTAB: bit-identical f64 for 2 tables; SESAME (with S) -> mstab bit-identical");
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_round_trip_antab_ours_antab_isale() {
    let dir = tempfile::tempdir().unwrap();
    check_antab_ours_antab(&reference(ISALE_DUNITE), ISALE_DUNITE, dir.path());
    println!("iSALE dunite ANTAB -> mstab -> ANTAB: bit-identical f64");
}

/// Relative tolerance of a value through the 9-digit SESAME text (`file_unit`: the factor
/// from SI to the file's unit); looser where the value in file units is below 1e-99 (two
/// digits go to the 3-digit exponent).
fn sesame_tol(orig: f64, file_unit: f64) -> f64 {
    if (orig * file_unit).abs() < 1e-99 { 6e-8 } else { 6e-9 }
}

/// A table with more than 9 digits through the SESAME text: within [`sesame_tol`].
fn check_sesame_rounding(i: &TableData, dir: &Path) -> [f64; 4] {
    let std3 = dir.join("i.NEW-SESAME-STD.TXT");
    write_table(i, &std3, TableFormat::Sesame).unwrap();
    let j = read_table(&std3).unwrap();
    let mut w = [0.0f64; 4];
    for (n, (a, b, u)) in [(&i.rho, &j.rho, 1e-3), (&i.temp, &j.temp, 1.0), (&i.p, &j.p, 1e-9), (&i.e, &j.e, 1e-6)].into_iter().enumerate() {
        for (x, y) in a.iter().zip(b.iter()) {
            assert!(rel(*x, *y) <= sesame_tol(*x, u), "{x} vs {y}");
            w[n] = w[n].max(rel(*x, *y));
        }
    }
    w
}

#[test]
fn round_trip_sesame() {
    let dir = tempfile::tempdir().unwrap();
    let s = read_table(&vendored(MANEOS_DUNITE_STD)).unwrap();
    let std = dir.path().join("x.NEW-SESAME-STD.TXT");
    let ext = dir.path().join("x.NEW-SESAME-EXT.TXT");
    // STD alone: P, E kept; c_s recomputed
    write_table(&s, &std, TableFormat::Sesame).unwrap();
    let only = read_table(&std).unwrap();
    assert!(only.s.is_none());
    sesame::write_sesame_ext(&s, &ext).unwrap();
    let r = read_table(&std).unwrap();
    let tol = sesame_tol;
    let mut worst = [0.0f64; 6];
    let check = |w: &mut f64, a: &[f64], b: &[f64], unit: f64| {
        for (x, y) in a.iter().zip(b) {
            let e = rel(*x, *y);
            assert!(e <= tol(*x, unit), "{x} vs {y}");
            *w = w.max(e);
        }
    };
    check(&mut worst[0], &s.rho, &r.rho, 1e-3);
    check(&mut worst[1], &s.temp, &r.temp, 1.0);
    check(&mut worst[2], &s.p, &r.p, 1e-9);
    check(&mut worst[3], &s.e, &r.e, 1e-6);
    check(&mut worst[4], &s.cs, &r.cs, 1e2);
    check(&mut worst[5], s.s.as_ref().unwrap(), r.s.as_ref().unwrap(), 1e-6);
    assert_eq!(only.p, r.p);
    println!("SESAME STD+EXT write -> read: max relative change rho, T, P, E, cs, S = {}", sci(&worst));
    assert_eq!((r.t_ref, r.rho_ref), (s.t_ref, s.rho_ref));
    // an ANTAB table written as SESAME and read back
    let a = read_table(&vendored(MANEOS_DUNITE)).unwrap();
    let std2 = dir.path().join("a.NEW-SESAME-STD.TXT");
    write_table(&a, &std2, TableFormat::Sesame).unwrap();
    let b = read_table(&std2).unwrap();
    for (x, y) in a.p.iter().zip(&b.p) {
        assert!(rel(*x, *y) <= tol(*x, 1e-9));
    }
    for (x, y) in a.e.iter().zip(&b.e) {
        assert!(rel(*x, *y) <= tol(*x, 1e-6));
    }
    // a full-precision source (the shipped table, f64) through the 9-digit SESAME text:
    // the stated bound (the 12-digit iSALE table: reference_data_round_trip_sesame_isale)
    let w = check_sesame_rounding(&mesoshock::eos::library::load_data("dunite").unwrap(), dir.path());
    println!("shipped dunite (f64) -> SESAME -> read: max relative change rho, T, P, E = {}", sci(&w));
    // the writer's text is the M-ANEOS layout
    let text = std::fs::read_to_string(&std2).unwrap();
    let head: Vec<&str> = text.lines().take(6).collect();
    println!("written SESAME header:\n{}", head.join("\n"));
    assert_eq!(head[0], " INDEX     MATID =      1   NWDS =        9");
    assert_eq!(head[5], " RECORD     TYPE =  301     NWDS =    21782");
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_round_trip_sesame_isale() {
    // a 12-digit source (iSALE) through the 9-digit SESAME text: the stated bound
    let dir = tempfile::tempdir().unwrap();
    let w = check_sesame_rounding(&read_table(&reference(ISALE_DUNITE)).unwrap(), dir.path());
    println!("iSALE dunite (12 digits) -> SESAME -> read: max relative change rho, T, P, E = {}", sci(&w));
}

// ---------------------------------------------------------------------------------
// Broken tables
// ---------------------------------------------------------------------------------

/// Byte ranges and (line, column) of the whitespace tokens after `skip` lines.
fn token_spans(text: &str, skip: usize) -> Vec<(usize, usize, usize, usize)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i >= skip {
            let b = line.as_bytes();
            let mut c = 0;
            while c < b.len() {
                if b[c].is_ascii_whitespace() {
                    c += 1;
                    continue;
                }
                let s = c;
                while c < b.len() && !b[c].is_ascii_whitespace() {
                    c += 1;
                }
                out.push((offset + s, offset + c, i + 1, s + 1));
            }
        }
        offset += line.len();
    }
    out
}

fn write_broken(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn expect_err(path: &Path, kind: TableErrorKind, needles: &[&str]) -> TableError {
    let err = read_table(path).unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    assert_eq!(err.kind, kind, "{msg}");
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} lacks {n:?}");
    }
    err
}

#[test]
fn broken_tables_are_rejected_with_position_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(vendored(MANEOS_DUNITE)).unwrap();
    let spans = token_spans(&text, 3);
    assert_eq!(spans.len(), 5 + 60 + 3 * 60 * 120 + 120);

    // truncated: the last 10 lines gone
    let lines: Vec<&str> = text.lines().collect();
    let cut = lines[..lines.len() - 10].join("\n");
    let p = write_broken(dir.path(), "truncated.aneos", &cut);
    expect_err(&p, TableErrorKind::Truncated, &["truncated.aneos: line 5440", "truncated", "21783", "21743"]);

    // a swapped pair in the density grid: rho[5] <-> rho[6]
    let o = 5 + 60 + 3 * 60 * 120;
    let (a, b) = (spans[o + 5], spans[o + 6]);
    let mut t = text.clone();
    let (ta, tb) = (text[a.0..a.1].to_string(), text[b.0..b.1].to_string());
    assert_eq!(ta.len(), tb.len());
    t.replace_range(b.0..b.1, &ta);
    t.replace_range(a.0..a.1, &tb);
    let p = write_broken(dir.path(), "swapped.aneos", &t);
    let pos = format!("line {}, column {}", b.2, b.3);
    expect_err(&p, TableErrorKind::NonMonotone, &["swapped.aneos", &pos, "array rho, index 6", "not strictly increasing"]);

    // a NaN: P at node (iT=10, iRho=70)
    let tok = spans[5 + 60 + (10 * 120 + 70) * 3 + 1];
    let mut t = text.clone();
    t.replace_range(tok.0..tok.1, &format!("{:>w$}", "NaN", w = tok.1 - tok.0));
    let p = write_broken(dir.path(), "nan.aneos", &t);
    let pos = format!("nan.aneos: line {}, column {}", tok.2, tok.3 + (tok.1 - tok.0) - 3);
    expect_err(&p, TableErrorKind::NonFinite, &[&pos, "node (iT=10, iRho=70)", "p is NaN"]);
    // the same through TableEos::from_file
    let err = TableEos::from_file(&p).unwrap_err();
    assert!(err.to_string().starts_with("nan.aneos: line"), "{err}");

    // wrong counts in the size line: 121 densities announced (too few values), 119 (too many)
    let t = text.replacen("    60   120", "    60   121", 1);
    let p = write_broken(dir.path(), "count121.aneos", &t);
    expect_err(&p, TableErrorKind::Truncated, &["count121.aneos", "nDen = 121", "call for 21964", "found 21783"]);
    let t = text.replacen("    60   120", "    60   119", 1);
    let p = write_broken(dir.path(), "count119.aneos", &t);
    let extra = spans[5 + 60 + 3 * 60 * 119 + 119];
    let pos = format!("count119.aneos: line {}, column {}", extra.2, extra.3);
    expect_err(&p, TableErrorKind::Count, &[&pos, "wrong counts", "nDen = 119", "call for 21602", "found 21783"]);

    // a token that is not a number
    let tok = spans[100];
    let mut t = text.clone();
    t.replace_range(tok.0..tok.0 + 3, "1.x");
    let p = write_broken(dir.path(), "garbage.aneos", &t);
    let pos = format!("line {}, column {}", tok.2, tok.3);
    expect_err(&p, TableErrorKind::Number, &["garbage.aneos", &pos, "as a number"]);

    // SESAME: truncated, wrong NWDS, wrong ND; a NaN in the EXT partner
    let stext = std::fs::read_to_string(vendored(MANEOS_DUNITE_STD)).unwrap();
    let sl: Vec<&str> = stext.lines().collect();
    let kept = sl.len() - 3;
    let found = sl[6..kept].iter().map(|l| l.split_whitespace().count()).sum::<usize>();
    let p = write_broken(dir.path(), "cut.NEW-SESAME-STD.TXT", &sl[..kept].join("\n"));
    let pos = format!("cut.NEW-SESAME-STD.TXT: line {kept}");
    let found = format!("found {found} values");
    expect_err(&p, TableErrorKind::Truncated, &[&pos, "truncated", "NWDS = 21782", &found]);
    let t = stext.replacen("NWDS =    21782", "NWDS =    21781", 1);
    let p = write_broken(dir.path(), "nwds.NEW-SESAME-STD.TXT", &t);
    let pos = format!("nwds.NEW-SESAME-STD.TXT: line {}", sl.len());
    expect_err(&p, TableErrorKind::Count, &[&pos, "wrong counts", "NWDS = 21781", "found 21782"]);
    let t = stext.replacen("  1.20000000E+02  6.00000000E+01", "  1.19000000E+02  6.00000000E+01", 1);
    let p = write_broken(dir.path(), "nd.NEW-SESAME-STD.TXT", &t);
    expect_err(&p, TableErrorKind::Count, &["nd.NEW-SESAME-STD.TXT: line 7, column 3", "ND = 119", "NWDS = 21782"]);
    let p = write_broken(dir.path(), "y.NEW-SESAME-STD.TXT", &stext);
    let etext = std::fs::read_to_string(vendored(MANEOS_DUNITE_EXT)).unwrap();
    let espans = token_spans(&etext, 6);
    let tok = espans[2 + 120 + 60 + 7200 + 5]; // c_s of node (0, 5)
    let mut t = etext.clone();
    t.replace_range(tok.0..tok.1, &format!("{:>w$}", "nan", w = tok.1 - tok.0));
    write_broken(dir.path(), "y.NEW-SESAME-EXT.TXT", &t);
    let pos = format!("y.NEW-SESAME-EXT.TXT line {}, column {}", tok.2, tok.3 + (tok.1 - tok.0) - 3);
    expect_err(&p, TableErrorKind::NonFinite, &["y.NEW-SESAME-STD.TXT", &pos, "cs is NaN"]);

    // mstab: truncated and NaN
    let d = read_table(&vendored(MANEOS_DUNITE)).unwrap();
    let m = dir.path().join("m.mstab");
    write_table(&d, &m, TableFormat::Ours).unwrap();
    let mtext = std::fs::read_to_string(&m).unwrap();
    let ml: Vec<&str> = mtext.lines().collect();
    let p = write_broken(dir.path(), "cut.mstab", &ml[..ml.len() - 30].join("\n"));
    expect_err(&p, TableErrorKind::Truncated, &["cut.mstab", "truncated", "section `[cs]`"]);
    let p = write_broken(dir.path(), "nan.mstab", &mtext.replacen("\n[e]\n", "\n[e]\nNaN ", 1).replacen("\n[cs]", " \n[cs]", 1));
    expect_err(&p, TableErrorKind::Count, &["nan.mstab", "one too many"]);
    let mut d2 = d.clone();
    d2.e[5] = f64::NAN;
    let p = dir.path().join("nan2.mstab");
    std::fs::write(&p, formats::ours::to_string(&d2)).unwrap();
    expect_err(&p, TableErrorKind::NonFinite, &["nan2.mstab: line", "node (iT=0, iRho=5)", "e is NaN"]);
    // writers refuse broken data too
    let err = write_table(&d2, &dir.path().join("w.aneos"), TableFormat::Antab).unwrap_err();
    assert_eq!(err.kind, TableErrorKind::NonFinite);

    // an EXT file on its own
    let err = sesame::read_sesame(&vendored(MANEOS_DUNITE_EXT), None).unwrap_err();
    println!("{err}");
    assert!(err.to_string().contains("dunite_.NEW-SESAME-EXT.TXT: this is a NEW-SESAME-EXT table"), "{err}");

    // not a table at all
    let p = write_broken(dir.path(), "junk.txt", "hello\n1 2 3\n");
    expect_err(&p, TableErrorKind::Format, &["junk.txt: line 1", "unrecognised table format"]);
}

// ---------------------------------------------------------------------------------
// Principal Hugoniot vs the M-ANEOS listing
// ---------------------------------------------------------------------------------

struct AneosHug {
    rho: f64,
    t: f64,
    p_gpa: f64,
    e: f64,
    us: f64,
    up: f64,
}

fn parse_aneos_hugoniot(path: &Path) -> Vec<AneosHug> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let start = lines.iter().position(|l| l.trim() == "HUGONIOT").expect("no HUGONIOT section");
    let num = |s: &str| s.replace(['D', 'd'], "E").parse::<f64>().ok();
    let mut out = Vec::new();
    for l in &lines[start + 1..] {
        let f: Vec<&str> = l.split_whitespace().collect();
        match f.first().and_then(|s| num(s)) {
            Some(_) if f.len() >= 8 => {
                let v: Vec<f64> = f[..8].iter().map(|s| num(s).unwrap()).collect();
                out.push(AneosHug { rho: v[0], t: v[1], p_gpa: v[2], e: v[4], us: v[6], up: v[7] });
            }
            _ if !out.is_empty() => break,
            _ => {}
        }
    }
    out
}

#[test]
fn principal_hugoniot_matches_aneos_listing() {
    for (antab, listing, rho0, max_p_err) in [(MANEOS_DUNITE, "dunite_.ANEOS.OUTPUT", 3320.0, 0.01), (MANEOS_SERP, "serpentine_.ANEOS.OUTPUT", 2500.0, 0.01)] {
        let aneos = parse_aneos_hugoniot(&vendored(listing));
        assert!(aneos.len() > 30, "{listing}: {} Hugoniot rows", aneos.len());
        assert_eq!((aneos[0].rho, aneos[0].t), (rho0, 298.0));
        let t = TableEos::from_file(&vendored(antab)).unwrap();
        let dens: Vec<f64> = aneos[1..].iter().map(|h| h.rho).collect();
        let ours = t.hugoniot(rho0, 298.0, &dens);
        let e0_aneos = aneos[0].e;
        let e0_ours = t.state_rt(rho0, 298.0).1;
        println!("{antab} vs {listing}: initial E: table {e0_ours:.6e}, ANEOS {e0_aneos:.6e} J/kg; P0 table {:.4e} Pa", t.state_rt(rho0, 298.0).0);
        println!(
            "  {:>8} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7} {:>7}",
            "rho", "P_aneos", "P_table", "dP %", "T_aneos", "T_table", "dT %", "dUs %", "dup %", "dE %"
        );
        let (mut worst_p, mut worst_t, mut worst_us, mut n_cmp) = (0.0f64, 0.0f64, 0.0f64, 0);
        for a in &aneos[1..] {
            let Some(h) = ours.iter().find(|h| h.density == a.rho) else {
                println!("  {:>8.1} {:>9.3} (outside the table: T_aneos = {:.0} K)", a.rho, a.p_gpa, a.t);
                continue;
            };
            let dp = (h.pressure * 1e-9 - a.p_gpa) / a.p_gpa;
            let dt = (h.temperature - a.t) / a.t;
            let dus = (h.us * 1e-3 - a.us) / a.us;
            let dup = (h.up * 1e-3 - a.up) / a.up;
            let de = ((h.energy - e0_ours) - (a.e - e0_aneos)) / (a.e - e0_aneos);
            println!(
                "  {:>8.1} {:>9.3} {:>9.3} {:>8.2} {:>8.0} {:>8.0} {:>8.2} {:>7.2} {:>7.2} {:>7.2}",
                a.rho,
                a.p_gpa,
                h.pressure * 1e-9,
                100.0 * dp,
                a.t,
                h.temperature,
                100.0 * dt,
                100.0 * dus,
                100.0 * dup,
                100.0 * de
            );
            if a.p_gpa >= 5.0 && a.p_gpa <= 300.0 {
                worst_p = worst_p.max(dp.abs());
                worst_t = worst_t.max(dt.abs());
                worst_us = worst_us.max(dus.abs());
                n_cmp += 1;
            }
        }
        println!("  {antab}: 5-300 GPa, {n_cmp} points: max |dP| {:.2} %, |dT| {:.2} %, |dUs| {:.2} %", 100.0 * worst_p, 100.0 * worst_t, 100.0 * worst_us);
        assert!(n_cmp > 20);
        assert!(worst_p < max_p_err, "{antab}: Hugoniot pressure off by {:.2} %", 100.0 * worst_p);
        assert!(worst_t < 0.02 && worst_us < 0.01, "{antab}: T {worst_t}, Us {worst_us}");
    }
}
