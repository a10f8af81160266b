//! Tests of `eos::build` (our analytic solid-EOS tables) against themselves
//! (thermodynamic consistency) and against the real ANEOS output for the same decks
//! (vendored under `data/maneos/`, read in place; data/SOURCES.md; docs/data.md §5,
//! §1.1, §1.5). The parser check on the iSALE `dunite_.aneos`, which stays outside the
//! repository, is `reference_data_antab_parser_reads_the_documented_spot_values`: ignored
//! by default, run with `MESOSHOCK_REFERENCE_DATA=/path/to/reference/data cargo test --release
//! --test eos_build reference_data_ -- --ignored`.
//!
//! Run with `cargo test --release --test eos_build -- --nocapture` to see the measured
//! numbers. The small parsers below are written here on purpose (the crate's readers are
//! developed separately) and follow docs/data.md §1.1 (`#ANTAB`, including the Fortran
//! exponent without `E`, `.454278442155-101`) and §1.5 (`ANEOS.OUTPUT`, `D` exponents).

use std::path::Path;
use std::time::Instant;

use mesoshock::eos::build::{Grid, SolidModel, SolidParams, build_table, default_grid, material};
use mesoshock::eos::table::TableData;

// ---------------------------------------------------------------------------------
// Reference data access and parsers
// ---------------------------------------------------------------------------------

#[path = "support/refdata.rs"]
mod refdata;
use refdata::{reference, vendored};

fn read_data(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read reference file {}: {e}", path.display()))
}

/// A Fortran real: `1.2D+03`, `.124E+04`, or with the exponent letter dropped for
/// 3-digit exponents, `.454278442155-101`.
fn parse_real(tok: &str) -> Option<f64> {
    let t = tok.replace(['D', 'd'], "E");
    if let Ok(v) = t.parse::<f64>() {
        return Some(v);
    }
    let b = t.as_bytes();
    let pos = (1..b.len()).rev().find(|&i| (b[i] == b'+' || b[i] == b'-') && (b[i - 1].is_ascii_digit() || b[i - 1] == b'.'))?;
    format!("{}E{}", &t[..pos], &t[pos..]).parse().ok()
}

/// An iSALE `#ANTAB` table (docs/data.md §1.1), SI units.
struct Antab {
    temp: Vec<f64>,
    rho: Vec<f64>,
    /// (E, P, cs) at `it * rho.len() + id`.
    e: Vec<f64>,
    p: Vec<f64>,
    cs: Vec<f64>,
    reference: [f64; 3],
}

fn parse_antab(text: &str, name: &str) -> Antab {
    assert!(text.starts_with("#ANTAB"), "{name}: not an #ANTAB file");
    let body: String = text.lines().skip(3).collect::<Vec<_>>().join(" ");
    let toks: Vec<&str> = body.split_whitespace().collect();
    let num = |i: usize| parse_real(toks[i]).unwrap_or_else(|| panic!("{name}: token {i} `{}` is not a number", toks[i]));
    let nt = num(0) as usize;
    let nd = num(1) as usize;
    let expected = 2 + 3 + nt + 3 * nt * nd + nd;
    assert_eq!(toks.len(), expected, "{name}: {} numbers after the header, expected {expected}", toks.len());
    let reference = [num(2), num(3), num(4)];
    let temp: Vec<f64> = (0..nt).map(|i| num(5 + i)).collect();
    let base = 5 + nt;
    let (mut e, mut p, mut cs) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..nt * nd {
        e.push(num(base + 3 * k));
        p.push(num(base + 3 * k + 1));
        cs.push(num(base + 3 * k + 2));
    }
    let rho: Vec<f64> = (0..nd).map(|i| num(base + 3 * nt * nd + i)).collect();
    Antab { temp, rho, e, p, cs, reference }
}

/// One row of the HUGONIOT block of an `ANEOS.OUTPUT` listing (docs/data.md §1.5).
#[derive(Clone, Copy, Debug)]
struct AneosHugoniotRow {
    rho: f64,
    t: f64,
    p: f64,
    e: f64,
    us: f64,
    initial: bool,
}

fn parse_hugoniot(text: &str, name: &str) -> Vec<AneosHugoniotRow> {
    let mut lines = text.lines().skip_while(|l| l.trim() != "HUGONIOT");
    assert!(lines.next().is_some(), "{name}: no HUGONIOT section");
    let mut rows = Vec::new();
    for line in lines {
        let f: Vec<&str> = line.split_whitespace().collect();
        let vals: Vec<f64> = f.iter().take(9).filter_map(|t| parse_real(t)).collect();
        if vals.len() == 9 && f.len() >= 10 {
            rows.push(AneosHugoniotRow { rho: vals[0], t: vals[1], p: vals[2] * 1e9, e: vals[4], us: vals[6] * 1e3, initial: line.contains("INITIAL") });
        } else if !rows.is_empty() {
            break; // end of the block
        }
    }
    assert!(rows.len() > 10, "{name}: only {} Hugoniot rows parsed", rows.len());
    rows
}

// ---------------------------------------------------------------------------------
// Table helpers
// ---------------------------------------------------------------------------------

/// Index k with xs[k] ≤ x ≤ xs[k+1] (clamped to the grid) and the weight of xs[k+1].
fn bracket(xs: &[f64], x: f64) -> (usize, f64) {
    let k = xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1) - 1;
    let w = ((x - xs[k]) / (xs[k + 1] - xs[k])).clamp(0.0, 1.0);
    (k, w)
}

/// Bilinear (ρ, T) interpolation of a node array of `t` (density inner index).
fn bilinear(t: &TableData, a: &[f64], rho: f64, temp: f64) -> f64 {
    let nr = t.rho.len();
    let (k, wr) = bracket(&t.rho, rho);
    let (j, wt) = bracket(&t.temp, temp);
    let v = |jj: usize, kk: usize| a[jj * nr + kk];
    let lo = (1.0 - wr) * v(j, k) + wr * v(j, k + 1);
    let hi = (1.0 - wr) * v(j + 1, k) + wr * v(j + 1, k + 1);
    (1.0 - wt) * lo + wt * hi
}

fn node(t: &TableData, rho: f64, temp: f64) -> Option<usize> {
    let k = t.rho.iter().position(|&r| r == rho)?;
    let j = t.temp.iter().position(|&x| x == temp)?;
    Some(j * t.rho.len() + k)
}

/// Derivative at the middle of three unequally spaced points.
fn d3(x: [f64; 3], f: [f64; 3]) -> f64 {
    let (h1, h2) = (x[1] - x[0], x[2] - x[1]);
    -h2 / (h1 * (h1 + h2)) * f[0] + (h2 - h1) / (h1 * h2) * f[1] + h1 / (h2 * (h1 + h2)) * f[2]
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

fn params(name: &str) -> SolidParams {
    material(name).unwrap_or_else(|| panic!("material {name} missing"))
}

fn timed_default_table(p: &SolidParams) -> (TableData, f64) {
    let grid = default_grid(p);
    let start = Instant::now();
    let t = build_table(p, &grid);
    (t, start.elapsed().as_secs_f64())
}

// ---------------------------------------------------------------------------------
// 1. Thermodynamic consistency of the generated tables
// ---------------------------------------------------------------------------------

#[test]
fn generated_tables_are_thermodynamically_consistent() {
    for name in ["dunite", "serpentine"] {
        let p = params(name);
        let (t, secs) = timed_default_table(&p);
        let model = SolidModel::new(&p).unwrap();
        // where the cold curve is not smooth: the plateau corners (slope jumps) and
        // rho00 (curvature jumps); the node spacing's truncation error peaks there
        let mut kinks = model.kinks();
        kinks.push(model.cold_reference_density());
        let (nr, nt) = (t.rho.len(), t.temp.len());
        println!("{name}: default grid {nr} rho x {nt} T built in {:.2} ms", secs * 1e3);

        // Maxwell relation (∂E/∂V)_T = T (∂P/∂T)_V − P at interior nodes, by
        // three-point differences on the (unequal) node spacing. Relative residual
        // |lhs − rhs| / max(|lhs|, |rhs|, |P|, |T ∂P/∂T|) where that scale is at least
        // 0.1 GPa (as for the ANEOS comparison); the absolute residual (Pa) elsewhere,
        // i.e. near the P = 0 crossing at low T and at low densities. These residuals are
        // the truncation error of the node spacing, not of the model (checked next): the
        // largest sit at 80–160 K, where the ANEOS temperature nodes 80, 160, 200 K are
        // coarse for the Debye T dependence, next to rho0, where P is small.
        let mut rel = Vec::new();
        let (mut rel_max, mut rel_at, mut abs_max, mut abs_at) = (0.0f64, (0.0, 0.0), 0.0f64, (0.0, 0.0));
        let (mut kink_max, mut kink_abs) = (0.0f64, 0.0f64);
        for j in 1..nt - 1 {
            for k in 1..nr - 1 {
                let at = |jj: usize, kk: usize| jj * nr + kk;
                let (rho, temp) = (t.rho[k], t.temp[j]);
                let de_drho = d3([t.rho[k - 1], rho, t.rho[k + 1]], [t.e[at(j, k - 1)], t.e[at(j, k)], t.e[at(j, k + 1)]]);
                let dp_dt = d3([t.temp[j - 1], temp, t.temp[j + 1]], [t.p[at(j - 1, k)], t.p[at(j, k)], t.p[at(j + 1, k)]]);
                let lhs = -rho * rho * de_drho; // (∂E/∂V)_T with V = 1/ρ
                let rhs = temp * dp_dt - t.p[at(j, k)];
                let scale = lhs.abs().max(rhs.abs()).max((temp * dp_dt).abs()).max(t.p[at(j, k)].abs());
                let diff = (lhs - rhs).abs();
                let straddles = kinks.iter().any(|&x| x > t.rho[k - 1] && x < t.rho[k + 1]);
                if straddles {
                    if scale >= 1e8 {
                        kink_max = kink_max.max(diff / scale);
                    } else {
                        kink_abs = kink_abs.max(diff);
                    }
                } else if scale >= 1e8 {
                    let r = diff / scale;
                    rel.push(r);
                    if r > rel_max {
                        rel_max = r;
                        rel_at = (rho, temp);
                    }
                } else if diff > abs_max {
                    abs_max = diff;
                    abs_at = (rho, temp);
                }
            }
        }
        let n_rel = rel.len();
        let med = median(&mut rel);
        println!(
            "{name}: Maxwell residual of the table (3-point differences, interior nodes, stencils clear of rho00 and \
             the plateau corners {kinks:.1?}): {n_rel} nodes with scale >= 0.1 GPa: median {med:.2e}, max {rel_max:.2e} \
             (rho {:.1}, T {:.1}); other nodes: max {abs_max:.2e} Pa (rho {:.4e}, T {:.1}); stencils across the \
             kinks: max {kink_max:.2e} relative, {kink_abs:.2e} Pa",
            rel_at.0, rel_at.1, abs_at.0, abs_at.1
        );
        assert!(med < 1e-3, "{name}: median Maxwell residual {med}");
        assert!(rel_max < 5e-2, "{name}: Maxwell residual {rel_max}");
        assert!(abs_max < 2e7, "{name}: Maxwell residual {abs_max} Pa");
        assert!(kink_max < 0.1, "{name}: Maxwell residual {kink_max} next to a kink");

        // The same relation from the model at every table node, with a small centred
        // step in ρ (δρ = 1e-6 ρ) and the model's analytic (∂P/∂T)_ρ: this separates the
        // model's consistency from the truncation error of the node spacing above, which
        // is largest next to ρ₀₀, where the cold curve's curvature jumps.
        let mut worst_model = 0.0f64;
        for &temp in &t.temp {
            for &rho in &t.rho {
                let s = model.state(rho, temp);
                let h = 1e-6 * rho;
                let de_drho = (model.state(rho + h, temp).e - model.state(rho - h, temp).e) / (2.0 * h);
                let lhs = -rho * rho * de_drho;
                let rhs = temp * s.dp_dt - s.p;
                let scale = lhs.abs().max(rhs.abs()).max(s.p.abs()).max(1.0);
                worst_model = worst_model.max((lhs - rhs).abs() / scale);
            }
        }
        println!("{name}: Maxwell residual from the model itself (delta rho = 1e-6 rho) at all nodes: max {worst_model:.2e}");
        assert!(worst_model < 1e-4, "{name}: model Maxwell residual {worst_model}");

        // E strictly increasing with T on every isochore; c_s > 0 and finite everywhere.
        for k in 0..nr {
            for j in 0..nt - 1 {
                let (a, b) = (t.e[j * nr + k], t.e[(j + 1) * nr + k]);
                assert!(b > a, "{name}: E not increasing at rho {}, T {} -> {}: {a} -> {b}", t.rho[k], t.temp[j], t.temp[j + 1]);
            }
        }
        assert!(t.cs.iter().all(|&c| c.is_finite() && c > 0.0), "{name}: non-positive sound speed");
        assert!(t.p.iter().chain(&t.e).all(|v| v.is_finite()));
        let cmin = t.cs.iter().cloned().fold(f64::INFINITY, f64::min);
        let floored = t.cs.iter().filter(|&&c| c <= mesoshock::eos::build::SOUND_SPEED_FLOOR).count();
        println!("{name}: c_s min {cmin:.3e} m/s; {floored} of {} nodes at the floor", t.cs.len());

        // Reference state: the (ρ0, T0) node and the interpolated value.
        let i = node(&t, p.rho0, p.t0).expect("rho0 and T0 are nodes of the default grid");
        assert!(t.p[i].abs() < 1e7, "{name}: P(rho0, T0) = {}", t.p[i]);
        let pi = bilinear(&t, &t.p, p.rho0, p.t0);
        assert!(pi.abs() < 1e7, "{name}: interpolated P(rho0, T0) = {pi}");
        // On the plain ANEOS layout (no node at rho0) the interpolated value is what a
        // reader of an ANEOS-layout table would see.
        let ta = build_table(&p, &Grid::aneos());
        let pa = bilinear(&ta, &ta.p, p.rho0, p.t0);
        println!("{name}: P(rho0, T0) = {:.3e} Pa at the node; bilinear on the plain ANEOS layout {:.3e} Pa", t.p[i], pa);

        // Expanded states on the coldest isotherm: one tension minimum below rho0, P
        // rising monotonically from it towards 0 as rho -> 0 (values within 1 kPa of 0,
        // where the tiny thermal pressure competes, are skipped), and E falling with rho
        // towards the cold reference density (rising towards the cohesive energy as rho -> 0).
        let below: Vec<usize> = (0..nr).filter(|&k| t.rho[k] < p.rho0).collect();
        let pc: Vec<f64> = below.iter().map(|&k| t.p[k]).filter(|v| v.abs() > 1e3).collect();
        let turns = pc.windows(3).filter(|w| (w[1] - w[0]).signum() != (w[2] - w[1]).signum()).count();
        assert_eq!(turns, 1, "{name}: the 1 K isotherm below rho0 should have exactly one extremum");
        assert!(below.windows(2).all(|w| t.e[w[1]] < t.e[w[0]]), "{name}: cold energy not monotone below rho0");
        assert!((t.e[0] - p.cohesive_energy).abs() < 1e-3 * p.cohesive_energy, "{name}: E(1e-3 kg/m3, 1 K) = {}", t.e[0]);

        // Low densities: bounded, P -> 0 and E -> cohesive energy + thermal as rho -> 0.
        for j in 0..nt {
            let p0 = t.p[j * nr];
            assert!(p0.abs() < 1e6, "{name}: P at rho = {} kg/m3, T = {} K is {p0}", t.rho[0], t.temp[j]);
        }
    }
}

// ---------------------------------------------------------------------------------
// 2. Our tables against the ANEOS tables made from the same decks
// ---------------------------------------------------------------------------------

struct Comparison {
    n_p: usize,
    n_all: usize,
    dp_median: f64,
    dp_max: f64,
    dp_max_at: (f64, f64),
    de_median: f64,
    de_max: f64,
    dc_median: f64,
}

fn compare_with_aneos(name: &str, file: &str) -> Comparison {
    let a = parse_antab(&read_data(&vendored(file)), file);
    let p = params(name);
    assert_eq!(a.reference[1], p.rho0, "{file}: reference density");
    let (t, _) = timed_default_table(&p);
    let nd = a.rho.len();
    let (mut dp, mut de, mut dc) = (Vec::new(), Vec::new(), Vec::new());
    let (mut dp_max, mut dp_max_at) = (0.0f64, (0.0, 0.0));
    for (j, &temp) in a.temp.iter().enumerate() {
        if !(300.0..=3000.0).contains(&temp) {
            continue;
        }
        for (k, &rho) in a.rho.iter().enumerate() {
            if !(3300.0..=6000.0).contains(&rho) {
                continue;
            }
            let i = j * nd + k;
            let (pa, ea, ca) = (a.p[i], a.e[i], a.cs[i]);
            let (po, eo, co) = (bilinear(&t, &t.p, rho, temp), bilinear(&t, &t.e, rho, temp), bilinear(&t, &t.cs, rho, temp));
            // |P| < 0.1 GPa (near the zero crossing at rho0 and low T) is left out of the
            // relative P statistic: a few MPa of absolute difference there would dominate it.
            if pa.abs() >= 1e8 {
                let r = (po - pa).abs() / pa.abs();
                if r > dp_max {
                    dp_max = r;
                    dp_max_at = (rho, temp);
                }
                dp.push(r);
            }
            de.push((eo - ea).abs() / ea.abs());
            dc.push((co - ca).abs() / ca.abs());
        }
    }
    Comparison {
        n_p: dp.len(),
        n_all: de.len(),
        dp_median: median(&mut dp),
        dp_max,
        dp_max_at,
        de_median: median(&mut de.clone()),
        de_max: de.iter().cloned().fold(0.0, f64::max),
        dc_median: median(&mut dc),
    }
}

fn report(name: &str, c: &Comparison) {
    println!(
        "{name} vs ANEOS, 3300-6000 kg/m3, 300-3000 K ({} nodes, {} with |P| >= 0.1 GPa): |dP/P| median {:.2e}, max {:.2e} \
         at rho {:.1}, T {:.1}; |dE/E| median {:.2e}, max {:.2e}; |dcs/cs| median {:.2e}",
        c.n_all, c.n_p, c.dp_median, c.dp_max, c.dp_max_at.0, c.dp_max_at.1, c.de_median, c.de_max, c.dc_median
    );
}

#[test]
fn dunite_table_matches_aneos_in_compressed_states() {
    let c = compare_with_aneos("dunite", "dunite_.aneos");
    report("dunite", &c);
    assert!(c.n_p > 400, "too few comparison nodes: {}", c.n_p);
    assert!(c.dp_median < 0.03, "median |dP/P| = {}", c.dp_median);
}

#[test]
fn serpentine_table_matches_aneos_in_compressed_states() {
    let c = compare_with_aneos("serpentine", "serpentine_.aneos");
    report("serpentine", &c);
    assert!(c.n_p > 400, "too few comparison nodes: {}", c.n_p);
    assert!(c.dp_median < 0.03, "median |dP/P| = {}", c.dp_median);
}

// ---------------------------------------------------------------------------------
// 3. Principal Hugoniots against the ANEOS listings
// ---------------------------------------------------------------------------------

/// Hugoniot pressure at `rho` from the table itself: along the isochore (linear in ρ
/// between nodes) find the T interval where E − E₀ − ½(P + P₀)(V₀ − V) changes sign and
/// interpolate linearly in T.
fn table_hugoniot_pressure(t: &TableData, p: &SolidParams, rho: f64) -> Option<f64> {
    let nr = t.rho.len();
    let i0 = node(t, p.rho0, p.t0)?;
    let (e0, p0) = (t.e[i0], p.p0);
    let (k, w) = bracket(&t.rho, rho);
    let dv = 1.0 / p.rho0 - 1.0 / rho;
    let at = |a: &[f64], j: usize| (1.0 - w) * a[j * nr + k] + w * a[j * nr + k + 1];
    let f = |j: usize| at(&t.e, j) - e0 - 0.5 * (at(&t.p, j) + p0) * dv;
    (0..t.temp.len() - 1).find(|&j| f(j) <= 0.0 && f(j + 1) > 0.0).map(|j| {
        let s = f(j) / (f(j) - f(j + 1));
        (1.0 - s) * at(&t.p, j) + s * at(&t.p, j + 1)
    })
}

fn check_hugoniot(name: &str, file: &str, limit: f64) {
    let rows = parse_hugoniot(&read_data(&vendored(file)), file);
    let p = params(name);
    let first = rows[0];
    assert!(first.initial && (first.rho - p.rho0).abs() < 1e-6 * p.rho0, "{file}: initial row {first:?}");
    let model = SolidModel::new(&p).unwrap();
    let (t, _) = timed_default_table(&p);
    let (mut worst, mut worst_row, mut worst_table, mut worst_t, mut worst_us) = (0.0f64, first, 0.0f64, 0.0f64, 0.0f64);
    let mut n = 0;
    for r in rows.iter().filter(|r| !r.initial && r.p <= 40e9) {
        let h = model.hugoniot(r.rho).unwrap_or_else(|| panic!("{name}: no Hugoniot state at {}", r.rho));
        let d = (h.pressure - r.p) / r.p;
        if d.abs() > worst.abs() {
            worst = d;
            worst_row = *r;
        }
        let pt = table_hugoniot_pressure(&t, &p, r.rho).expect("Hugoniot state inside the table");
        let dt = (pt - r.p) / r.p;
        if dt.abs() > worst_table.abs() {
            worst_table = dt;
        }
        worst_t = worst_t.max((h.temperature - r.t).abs());
        worst_us = worst_us.max((h.us - r.us).abs() / r.us);
        // the energy jump E − E₀ (the two models' E₀ differ: C_v, see the module docs)
        let (jump, jump_aneos) = (h.energy - model.reference_energy(), r.e - first.e);
        assert!((jump - jump_aneos).abs() < limit * jump_aneos, "{name}: E - E0 at {}: {jump} vs {jump_aneos}", r.rho);
        n += 1;
    }
    println!(
        "{name} principal Hugoniot vs ANEOS listing, {n} states up to 40 GPa: worst dP/P {worst:+.2e} at rho {:.1} \
         (ANEOS {:.3} GPa); from the table {worst_table:+.2e}; worst |dT| {worst_t:.1} K, worst |dUs/Us| {worst_us:.2e}",
        worst_row.rho,
        worst_row.p / 1e9
    );
    assert!(n >= 15, "{name}: only {n} Hugoniot states below 40 GPa");
    assert!(worst.abs() < limit, "{name}: Hugoniot pressure off by {worst} at rho {}", worst_row.rho);
    assert!(worst_table.abs() < limit, "{name}: table Hugoniot pressure off by {worst_table}");
}

#[test]
fn dunite_hugoniot_matches_aneos() {
    check_hugoniot("dunite", "dunite_.ANEOS.OUTPUT", 0.03);
}

#[test]
fn serpentine_hugoniot_matches_aneos() {
    check_hugoniot("serpentine", "serpentine_.ANEOS.OUTPUT", 0.05);
}

// ---------------------------------------------------------------------------------
// 4. The parsers themselves, on the spot values docs/data.md §1.1 quotes
// ---------------------------------------------------------------------------------

#[test]
fn antab_parser_reads_fortran_reals_and_the_maneos_table() {
    assert_eq!(parse_real(".454278442155-101"), Some(0.454278442155e-101));
    assert_eq!(parse_real("1.2759D+05"), Some(1.2759e5));
    assert_eq!(parse_real("-.267262114439E+10"), Some(-0.267262114439e10));
    // spot values of the vendored M-ANEOS dunite table (as eos_tables.rs reads them)
    let a = parse_antab(&read_data(&vendored("dunite_.aneos")), "dunite_.aneos");
    let nd = a.rho.len();
    assert_eq!((a.temp.len(), nd), (60, 120));
    assert_eq!(a.reference, [298.0, 3320.0, 1e5]);
    assert_eq!((a.e[0], a.p[0], a.cs[0]), (-1.21522454, 9.99999968e-22, 1e-12));
    let i = 9 * nd + 66;
    assert_eq!((a.e[i], a.p[i], a.cs[i]), (1.36921142e5, 1.02343455e9, 6.63798461e3));
    assert_eq!(a.rho[65], 3.23878612e3);
}

#[test]
#[ignore = "needs MESOSHOCK_REFERENCE_DATA (see data/SOURCES.md)"]
fn reference_data_antab_parser_reads_the_documented_spot_values() {
    let a = parse_antab(&read_data(&reference("isale-dellen-eos/eos/dunite_.aneos")), "isale dunite_.aneos");
    let nd = a.rho.len();
    assert_eq!((a.temp.len(), nd), (60, 120));
    assert_eq!(a.reference, [300.0, 3320.0, 1e5]);
    assert!((a.e[0] - 1240.6736051).abs() < 1e-6 && (a.p[0] - 4.54278442155e-102).abs() < 1e-113 && a.cs[0] == 1e-12);
    let i = 9 * nd + 66;
    assert!((a.e[i] - 369969.150844).abs() < 1e-5 && (a.p[i] - 1026132768.01).abs() < 1e-1);
    assert!((a.rho[119] - 31647.7699757).abs() < 1e-6);
}
