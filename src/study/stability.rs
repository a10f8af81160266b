//! `mesoshock study stability`: the hard-case stability matrix (issue 7, item 3).
//!
//! Each case is a small chondrule/matrix scene that must run to its end time sound:
//! [`inspect`] checks the state after every cycle, and [`run_case`] fails the case at
//! the first violation, naming the cycle, the cell, the material and the value. The
//! checks and their stated tolerances:
//!
//! * every per-material field (fraction, density, energy, distension), every cell
//!   mean, node velocity and deviatoric stress is finite;
//! * each material present in a cell (fraction > [`F_EPS`]) has ρ_m > 0 and
//!   e_m ≥ e_floor,m, the lowest specific energy its table holds (the cold curve at
//!   the lowest temperature node) less [`ENERGY_SLACK`]: below it the EOS can only
//!   clamp, so such a state is outside the material model;
//! * volume fractions lie in [−[`FRACTION_TOL`], 1 + [`FRACTION_TOL`]] and sum to at
//!   most 1 + [`FRACTION_TOL`] (the rest is void);
//! * the time step stays above [`DT_FLOOR_RATIO`] × the first cycle's step (the last
//!   step, clipped to land on the end time, is not counted);
//! * mass balance: |M(t) − M(0) + M_out(t)| / M(0) ≤ [`MASS_TOL_PER_CYCLE`] × cycles,
//!   with M_out the mass the remap carried out through the domain's boundary faces
//!   ([`crate::hydro::Solver::mass_outflow`]);
//! * total energy drift (E(t) − E(0))/E(0) is reported; only a gross drift beyond
//!   [`ENERGY_GROSS`] fails, and only while less than [`OUTFLOW_GATE`] of the mass
//!   has flowed out (the remap's kinetic-energy loss is returned as heat, but the
//!   work of the void phase in mixed cells and the energy and boundary work of
//!   outflow are not balanced).
//!
//! Reported per case: cells, cycles, wall time, mass drift, energy drift, least
//! Δt/Δt₀, least solid-density ratio α ρ_m / ρ_ref,m, least e_m − e_floor,m, EOS
//! table clamps (each case gets its own counters) and tension failures (void
//! insertions).
//!
//! Cases are planar-impact scenes (README "Planar-impact mesoscale scenes") with
//! `--set` overrides, and hand-built scenes for special geometry: chondrule chains
//! at 20 % matrix, chondrules cut by the periodic and outflow sides, a thin flyer
//! separating from a thin plate, slivers of 10⁻⁶ volume fraction, a chondrule hit
//! by a tilted flyer. `Size::Small` versions run in `cargo test`; `Size::Full`
//! doubles the resolution and the end time and enlarges the planar plates.

use crate::config::{Scene, SceneError};
use crate::eos::{Eos, EquationOfState};
use crate::hydro::Solver;
use crate::hydro::materials::F_EPS;
use crate::scenes::parse_scene;
use clap::{Args, ValueEnum};
use std::fmt::Write as _;
use std::time::Instant;

/// Volume-fraction round-off allowed outside [0, 1] and in Σ f_m above 1.
pub const FRACTION_TOL: f64 = 1e-9;
/// Specific energy (J/kg) a material may sit below its table's lowest energy.
pub const ENERGY_SLACK: f64 = 1.0;
/// Least allowed Δt over the first cycle's Δt.
pub const DT_FLOOR_RATIO: f64 = 1e-4;
/// Allowed relative mass imbalance per cycle (round-off of the face-flux sums).
pub const MASS_TOL_PER_CYCLE: f64 = 1e-13;
/// Relative total-energy drift beyond which a case fails as grossly wrong, checked
/// while less than [`OUTFLOW_GATE`] of the initial mass has left the domain.
pub const ENERGY_GROSS: f64 = 0.1;
/// Share of the initial mass that may flow out before the energy balance (which
/// does not count the energy and boundary work of outflow) is only reported.
pub const OUTFLOW_GATE: f64 = 1e-3;

/// Size of the matrix: the `cargo test` versions or the larger study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Size {
    Small,
    Full,
}

/// Arguments of `mesoshock study stability`.
#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// Matrix size: `small` (the versions `cargo test` runs) or `full`.
    #[arg(long, value_enum, default_value = "full")]
    pub size: Size,
    /// Run only this case (repeatable); `--list` shows the names.
    #[arg(long = "case", value_name = "NAME")]
    pub cases: Vec<String>,
    /// Cases run at the same time, one thread each (1: one case at a time on all
    /// threads).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Print the case names and what each covers, and exit.
    #[arg(long)]
    pub list: bool,
}

/// How a case's scene is made.
#[derive(Clone, Debug)]
enum Build {
    /// The planar-impact base scene of this size with these `--set` overrides.
    Planar(Vec<String>),
    /// A hand-built scene text.
    Text(String),
}

/// One case of the matrix.
#[derive(Clone, Debug)]
pub struct Case {
    pub name: &'static str,
    /// What the case covers.
    pub what: &'static str,
    build: Build,
    size: Size,
    /// Volume fraction of the slivers seeded at every interface before the run.
    slivers: Option<f64>,
}

/// Outcome of one case.
#[derive(Clone, Debug, Default)]
pub struct CaseReport {
    pub name: String,
    pub cells: usize,
    pub cycles: u64,
    pub model_time: f64,
    pub wall_seconds: f64,
    /// (M(t) − M(0) + M_out(t)) / M(0), the worst over the cycles.
    pub mass_drift: f64,
    /// Mass carried out through the boundaries at the end, over M(0).
    pub mass_outflow: f64,
    /// (E(t) − E(0)) / E(0) at the end.
    pub energy_drift: f64,
    /// Least Δt over the first Δt.
    pub min_dt_ratio: f64,
    /// Least α ρ_m / ρ_ref,m over present materials.
    pub min_density_ratio: f64,
    /// Least e_m − e_floor,m (J/kg) over present materials.
    pub min_energy_margin: f64,
    /// Largest excursion of a fraction below 0, above 1, or of Σ f_m above 1.
    pub fraction_excess: f64,
    pub eos_clamps: u64,
    pub tension_failures: u64,
    /// Why the case failed, if it did.
    pub failure: Option<String>,
}

impl CaseReport {
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// Extremes of one state, from [`inspect`].
#[derive(Clone, Copy, Debug)]
pub struct Extremes {
    pub min_density_ratio: f64,
    pub min_energy_margin: f64,
    pub fraction_excess: f64,
}

/// Per-material bounds the state is checked against.
#[derive(Clone, Debug)]
pub struct Floors {
    /// e_floor,m (J/kg): the table's lowest energy less [`ENERGY_SLACK`].
    pub energy: Vec<f64>,
    /// ρ_ref,m (kg/m³), the normaliser of the density ratio.
    pub density: Vec<f64>,
}

impl Floors {
    /// Bounds for the materials of `s` (analytic EOSs: e ≥ −∞).
    pub fn of(s: &Solver) -> Self {
        let m = s.materials.as_ref().expect("stability cases have per-material state");
        let energy = m
            .equations_of_state()
            .iter()
            .map(|e| match e {
                Eos::Table(t) => t.data().e.iter().copied().fold(f64::INFINITY, f64::min) - ENERGY_SLACK,
                _ => f64::NEG_INFINITY,
            })
            .collect();
        let density = m.equations_of_state().iter().map(|e| e.reference_density()).collect();
        Self { energy, density }
    }
}

/// Checks the current (level-0) state of `s` (module docs); the first violation
/// is an error naming the cell, the material and the value.
pub fn inspect(s: &Solver, floors: &Floors) -> Result<Extremes, String> {
    let m = s.materials.as_ref().expect("stability cases have per-material state");
    let st = &s.state;
    let g = &st.grid;
    let mut ext = Extremes { min_density_ratio: f64::INFINITY, min_energy_margin: f64::INFINITY, fraction_excess: 0.0 };
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.c(i, j);
            let at = || format!("cell ({i}, {j})");
            if !(st.density0[k].is_finite() && st.energy0[k].is_finite()) {
                return Err(format!("{}: cell mean density {} kg/m³, energy {} J/kg", at(), st.density0[k], st.energy0[k]));
            }
            let mut sum = 0.0;
            for n in 0..m.count() {
                let (f, rho, e) = (m.volume_fraction(n)[k], m.density(n)[k], m.specific_energy(n)[k]);
                let name = &m.names()[n];
                if !f.is_finite() {
                    return Err(format!("{}: {name} volume fraction {f}", at()));
                }
                if f < -FRACTION_TOL || f > 1.0 + FRACTION_TOL {
                    return Err(format!("{}: {name} volume fraction {f:e} outside [0, 1] (tolerance {FRACTION_TOL:e})", at()));
                }
                ext.fraction_excess = ext.fraction_excess.max(-f).max(f - 1.0);
                sum += f;
                if f <= F_EPS {
                    continue;
                }
                let alpha = m.distension(n, k);
                if !(rho.is_finite() && e.is_finite() && alpha.is_finite()) {
                    return Err(format!("{}: {name} (fraction {f:e}) density {rho} kg/m³, energy {e} J/kg, distension {alpha}", at()));
                }
                if rho <= 0.0 {
                    return Err(format!("{}: {name} (fraction {f:e}) density {rho:e} kg/m³ is not positive", at()));
                }
                if e < floors.energy[n] {
                    return Err(format!(
                        "{}: {name} (fraction {f:e}) specific energy {e:.6e} J/kg below its table's lowest energy {:.6e} J/kg",
                        at(),
                        floors.energy[n] + ENERGY_SLACK
                    ));
                }
                ext.min_density_ratio = ext.min_density_ratio.min(alpha * rho / floors.density[n]);
                ext.min_energy_margin = ext.min_energy_margin.min(e - floors.energy[n] - ENERGY_SLACK);
            }
            if sum > 1.0 + FRACTION_TOL {
                return Err(format!("{}: volume fractions sum to 1 + {:e} (tolerance {FRACTION_TOL:e})", at(), sum - 1.0));
            }
            ext.fraction_excess = ext.fraction_excess.max(sum - 1.0);
            if let Some(t) = m.stress() {
                for (what, a) in [("s_xx", &t.sxx), ("s_yy", &t.syy), ("s_xy", &t.sxy), ("s_zz", &t.szz), ("damage", &t.damage)] {
                    if !a[k].is_finite() {
                        return Err(format!("{}: deviatoric stress {what} = {}", at(), a[k]));
                    }
                }
            }
        }
    }
    for j in 0..=g.ny as isize {
        for i in 0..=g.nx as isize {
            let k = g.n(i, j);
            if !(st.xvel0[k].is_finite() && st.yvel0[k].is_finite()) {
                return Err(format!("node ({i}, {j}): velocity ({}, {}) m/s", st.xvel0[k], st.yvel0[k]));
            }
        }
    }
    Ok(ext)
}

/// Geometry and run length of one size.
struct Dims {
    /// Cells per mean chondrule radius (planar cases) and per reference radius
    /// [`R_REF`] (hand-built cases).
    cppr: f64,
    /// Model time (s).
    end: f64,
    /// Planar plates: sample width, flyer, cover, sample and buffer thickness (m).
    width: f64,
    plates: [f64; 4],
}

/// Reference radius (m) for the cell size of hand-built scenes: the mean chondrule
/// radius of the default diameter range [0.3, 1] mm.
const R_REF: f64 = 0.325e-3;

fn dims(size: Size) -> Dims {
    match size {
        Size::Small => Dims { cppr: 4.0, end: 1.0e-6, width: 2.0e-3, plates: [1.5e-3, 1.0e-3, 1.5e-3, 1.0e-3] },
        Size::Full => Dims { cppr: 8.0, end: 2.0e-6, width: 3.0e-3, plates: [3.0e-3, 2.0e-3, 3.0e-3, 2.0e-3] },
    }
}

/// The planar-impact base scene of a size: the reference mixture (A_mi 0.7, φ_mi
/// 0.7, dunite, 2 km/s) in short plates and a narrow sample.
fn planar_base(d: &Dims) -> String {
    let [f, c, s, b] = d.plates;
    format!(
        "title = \"stability\"\nseed = 1\n[impact]\nvelocity = 2000.0\n[sample]\nmatrix_abundance = 0.7\nwidth = {w:e}\nthickness = {s:e}\n\
         [matrix]\nmaterial = \"dunite\"\nporosity = 0.7\n[flyer]\nthickness = {f:e}\n[cover]\nthickness = {c:e}\n[buffer]\nthickness = {b:e}\n\
         [resolution]\ncppr = {r}\n[time]\nend = {t:e}\n",
        w = d.width,
        r = d.cppr,
        t = d.end
    )
}

/// Initial solid density (kg/m³) and specific energy (J/kg) of a shipped table at
/// 300 K and its reference pressure, as the planar scenes use.
fn solid_300(table: &str) -> (f64, f64) {
    let t = crate::eos::library::load(table, std::path::Path::new(".")).expect("shipped table");
    crate::scenes::initial_solid(&t)
}

/// A hand-built two-material scene: porous dunite matrix (φ given, matrix
/// strength) and dunite chondrules (chondrule strength), void background, tracers.
struct Hand {
    title: &'static str,
    cells: [u64; 2],
    size: [f64; 2],
    origin: [f64; 2],
    /// y sides: "periodic" or "free_slip"; x sides are outflow.
    y_sides: &'static str,
    end: f64,
    porosity: f64,
    regions: Vec<String>,
}

impl Hand {
    fn text(&self) -> String {
        let mut t = String::new();
        let _ = write!(
            t,
            "title = \"{}\"\n[grid]\ncells = [{}, {}]\nsize = [{:e}, {:e}]\norigin = [{:e}, {:e}]\n[time]\nend = {:e}\n\
             [boundary]\nx_low = \"outflow\"\nx_high = \"outflow\"\ny_low = \"{y}\"\ny_high = \"{y}\"\n\
             [[materials]]\nname = \"matrix\"\neos = {{ type = \"table\", table = \"dunite\" }}\nporosity = {{ porosity = {} }}\n\
             strength = {{ preset = \"matrix\", melt_temperature = 1373.0 }}\n\
             [[materials]]\nname = \"chondrule\"\neos = {{ type = \"table\", table = \"dunite\" }}\nstrength = {{ preset = \"chondrule\" }}\n\
             [initial.background]\nmaterial = \"void\"\n[tracers]\nmethod = \"material\"\n",
            self.title,
            self.cells[0],
            self.cells[1],
            self.size[0],
            self.size[1],
            self.origin[0],
            self.origin[1],
            self.end,
            self.porosity,
            y = self.y_sides
        );
        for r in &self.regions {
            t.push_str("[[initial.regions]]\n");
            t.push_str(r);
        }
        t
    }
}

/// Region state of the matrix (porosity φ) or a chondrule at 300 K moving at `v`.
fn state(material: &str, porosity: f64, v: [f64; 2]) -> String {
    let (rho, e) = solid_300("dunite");
    let rho = if material == "matrix" { rho * (1.0 - porosity) } else { rho };
    format!("state = {{ material = \"{material}\", density = {rho:e}, internal_energy = {e:e}, velocity = [{:e}, {:e}] }}\n", v[0], v[1])
}

fn rect(x: [f64; 2], y: [f64; 2], st: &str) -> String {
    format!("rect = {{ x = [{:e}, {:e}], y = [{:e}, {:e}] }}\n{st}", x[0], x[1], y[0], y[1])
}

fn disk(c: [f64; 2], r: f64, st: &str) -> String {
    format!("disk = {{ centre = [{:e}, {:e}], radius = {r:e} }}\n{st}", c[0], c[1])
}

fn half_plane(n: [f64; 2], offset: f64, st: &str) -> String {
    format!("half_plane = {{ normal = [{:e}, {:e}], offset = {offset:e} }}\n{st}", n[0], n[1])
}

fn void_state() -> String {
    "state = { material = \"void\" }\n".into()
}

/// Cells of size `h` covering `len`, at least one.
fn cells_over(len: f64, h: f64) -> u64 {
    (len / h).round().max(1.0) as u64
}

/// 20 % matrix: a square lattice of chondrules of radius r = 0.505 s (s the
/// spacing), which overlap their neighbours slightly and so form chains along x
/// and y (stress bridges); the union covers 79.9 % of the area. Flyer and target
/// are the same lattice, the flyer at 2 km/s; periodic y with four rows.
fn lattice(d: &Dims) -> String {
    let r = 0.25e-3;
    let s = r / 0.505;
    let h = R_REF / d.cppr;
    let (width, l_f, l_t) = (4.0 * s, 4.0 * s, 8.0 * s);
    let phi = 0.7;
    let void = 8.0 * h;
    let nx = cells_over(l_f + l_t + void, h);
    let ny = cells_over(width, h);
    let x0 = -l_f - void;
    let mut regions = vec![
        rect([-l_f, 0.0], [-width, 2.0 * width], &state("matrix", phi, [2000.0, 0.0])),
        rect([0.0, l_t], [-width, 2.0 * width], &state("matrix", phi, [0.0; 2])),
    ];
    for row in 0..4 {
        let y = (row as f64 + 0.5) * s;
        for col in 0..4 {
            regions.push(disk([-(col as f64 + 0.5) * s, y], r, &state("chondrule", 0.0, [2000.0, 0.0])));
        }
        for col in 0..8 {
            regions.push(disk([(col as f64 + 0.5) * s, y], r, &state("chondrule", 0.0, [0.0; 2])));
        }
    }
    Hand {
        title: "stability: 20 % matrix, chondrule chains",
        cells: [nx, ny],
        size: [nx as f64 * h, width],
        origin: [x0, 0.0],
        y_sides: "periodic",
        end: d.end,
        porosity: phi,
        regions,
    }
    .text()
}

/// Chondrules cut by the domain sides: two cut by the periodic y sides (painted on
/// both sides), one cut by the outflow x_high side, in a matrix target struck by a
/// matrix flyer at 2 km/s.
fn cut_sides(d: &Dims) -> String {
    let h = R_REF / d.cppr;
    let (width, l_f, l_t, phi) = (1.5e-3, 1.0e-3, 2.0e-3, 0.7);
    let void = 8.0 * h;
    let nx = cells_over(l_f + l_t + void, h);
    let x_hi = -l_f - void + nx as f64 * h;
    let ny = cells_over(width, h);
    let c = |v: f64| state("chondrule", 0.0, [v, 0.0]);
    let mut regions = vec![
        rect([-l_f, 0.0], [-width, 2.0 * width], &state("matrix", phi, [2000.0, 0.0])),
        rect([0.0, x_hi], [-width, 2.0 * width], &state("matrix", phi, [0.0; 2])),
    ];
    for shift in [-width, 0.0, width] {
        regions.push(disk([0.6e-3, shift], 0.3e-3, &c(0.0)));
        regions.push(disk([1.3e-3, 0.2e-3 + shift], 0.35e-3, &c(0.0)));
        regions.push(disk([-0.5e-3, 0.1e-3 + shift], 0.3e-3, &c(2000.0)));
    }
    regions.push(disk([x_hi, 0.75e-3], 0.3e-3, &c(0.0)));
    Hand {
        title: "stability: chondrules cut by the domain sides",
        cells: [nx, ny],
        size: [nx as f64 * h, width],
        origin: [-l_f - void, 0.0],
        y_sides: "periodic",
        end: d.end,
        porosity: phi,
        regions,
    }
    .text()
}

/// Thin plates and a flyer separating from its target: a 0.25 mm dunite flyer at
/// 1 km/s strikes a 0.75 mm dunite plate holding two porous matrix inclusions, with
/// void behind both. The release from the flyer's rear meets the one from the
/// plate's free rear in tension: the plate spalls, and the flyer, stopped, is left
/// behind as the plate moves on, so void opens between them.
fn separation(d: &Dims) -> String {
    let h = 0.5 * R_REF / d.cppr;
    let (width, l_f, l_t, phi) = (0.6e-3, 0.25e-3, 0.75e-3, 0.5);
    let (gap_lo, gap_hi) = (8.0 * h, 0.6e-3);
    let nx = cells_over(gap_lo + l_f + l_t + gap_hi, h);
    let ny = cells_over(width, h);
    let regions = vec![
        rect([-l_f, 0.0], [-width, 2.0 * width], &state("chondrule", 0.0, [1000.0, 0.0])),
        rect([0.0, l_t], [-width, 2.0 * width], &state("chondrule", 0.0, [0.0; 2])),
        disk([0.3e-3, 0.2e-3], 0.1e-3, &state("matrix", phi, [0.0; 2])),
        disk([0.55e-3, 0.45e-3], 0.08e-3, &state("matrix", phi, [0.0; 2])),
    ];
    Hand {
        title: "stability: thin flyer separating from a thin plate",
        cells: [nx, ny],
        size: [nx as f64 * h, width],
        origin: [-l_f - gap_lo, 0.0],
        y_sides: "periodic",
        end: d.end,
        porosity: phi,
        regions,
    }
    .text()
}

/// One chondrule of radius 0.3 mm in a matrix target struck by a matrix flyer at
/// 2 km/s (the scene of the sliver case, before the slivers are seeded).
fn single_chondrule(d: &Dims) -> String {
    let h = R_REF / d.cppr;
    let (width, l_f, l_t, phi) = (1.2e-3, 0.8e-3, 1.6e-3, 0.7);
    let void = 8.0 * h;
    let nx = cells_over(l_f + l_t + void, h);
    let ny = cells_over(width, h);
    let regions = vec![
        rect([-l_f, 0.0], [-width, 2.0 * width], &state("matrix", phi, [2000.0, 0.0])),
        rect([0.0, 2.0 * l_t], [-width, 2.0 * width], &state("matrix", phi, [0.0; 2])),
        disk([0.6e-3, 0.5 * width], 0.3e-3, &state("chondrule", 0.0, [0.0; 2])),
    ];
    Hand {
        title: "stability: one chondrule with 1e-6 slivers",
        cells: [nx, ny],
        size: [nx as f64 * h, width],
        origin: [-l_f - void, 0.0],
        y_sides: "periodic",
        end: d.end,
        porosity: phi,
        regions,
    }
    .text()
}

/// A chondrule hit at an angle: a matrix flyer at 2 km/s along +x whose front face
/// is tilted by 30° strikes the flat face of a matrix target holding a chondrule
/// near it; the contact sweeps along the face and the shock reaches the chondrule
/// obliquely. Free-slip y sides (a tilted plate is not periodic).
fn oblique(d: &Dims) -> String {
    let h = R_REF / d.cppr;
    let (width, l_f, l_t, phi) = (1.2e-3, 0.8e-3, 1.6e-3, 0.7);
    let theta = 30f64.to_radians();
    let n = [theta.cos(), theta.sin()];
    // The tilted front x cos θ + y sin θ = 0 reaches x = −W tan θ at y = W.
    let reach = width * theta.tan();
    let void = 8.0 * h;
    let x0 = -l_f - reach - void;
    let nx = cells_over(l_t - x0, h);
    let ny = cells_over(width, h);
    let regions = vec![
        half_plane(n, 0.0, &state("matrix", phi, [2000.0, 0.0])),
        half_plane(n, -l_f * theta.cos(), &void_state()),
        rect([0.0, 2.0 * l_t], [-width, 2.0 * width], &state("matrix", phi, [0.0; 2])),
        disk([0.45e-3, 0.55 * width], 0.3e-3, &state("chondrule", 0.0, [0.0; 2])),
    ];
    Hand {
        title: "stability: chondrule hit by a tilted flyer",
        cells: [nx, ny],
        size: [nx as f64 * h, width],
        origin: [x0, 0.0],
        y_sides: "free_slip",
        end: d.end,
        porosity: phi,
        regions,
    }
    .text()
}

/// The cases of the matrix at one size.
pub fn cases(size: Size) -> Vec<Case> {
    let d = dims(size);
    let planar = |name, what, sets: &[&str]| Case { name, what, build: Build::Planar(sets.iter().map(|s| s.to_string()).collect()), size, slivers: None };
    let hand = |name, what, text: String, slivers| Case { name, what, build: Build::Text(text), size, slivers };
    // The fine case is narrower and shorter in the small matrix to stay a few seconds.
    let fine: &[&str] = if size == Size::Small { &["resolution.cppr=8", "sample.width=1.2e-3", "time.end=0.6e-6"] } else { &["resolution.cppr=12"] };
    vec![
        planar("reference", "the reference mixture (A_mi 0.7, φ_mi 0.7, dunite) at 2 km/s", &[]),
        planar("v0.1", "impact at 0.1 km/s", &["impact.velocity=100"]),
        planar("v6", "impact at 6 km/s", &["impact.velocity=6000"]),
        planar("phi0.3", "matrix porosity 0.3", &["matrix.porosity=0.3"]),
        planar("phi0.9", "matrix porosity 0.9", &["matrix.porosity=0.9"]),
        planar("abundance0.9", "matrix abundance 90 %", &["sample.matrix_abundance=0.9"]),
        hand("abundance0.2", "matrix abundance 20 %: overlapping chondrule chains along x and y", lattice(&d), None),
        planar("serpentine", "serpentine matrix at 2 km/s", &["matrix.material=serpentine"]),
        planar("serpentine-v6", "serpentine matrix at 6 km/s", &["matrix.material=serpentine", "impact.velocity=6000"]),
        hand("cut-sides", "chondrules cut by the periodic y sides and by the outflow x side", cut_sides(&d), None),
        hand("separation", "thin flyer and thin plate: spall, flyer left behind, void opening", separation(&d), None),
        hand("slivers", "volume fractions of 1e-6 seeded on every interface", single_chondrule(&d), Some(1e-6)),
        hand("oblique", "a chondrule hit by a flyer tilted by 30°", oblique(&d), None),
        planar("coarse", "the coarsest resolution, 2.5 cppr", &["resolution.cppr=2.5"]),
        planar("fine", "a fine resolution (8 cppr small, 12 full)", fine),
    ]
}

/// The scene of a case.
pub fn scene(case: &Case) -> Result<Scene, SceneError> {
    let file = format!("stability case {}", case.name);
    match &case.build {
        Build::Planar(sets) => parse_scene(&planar_base(&dims(case.size)), &file, sets),
        Build::Text(text) => parse_scene(text, &file, &[]),
    }
}

/// Gives every table material its own table copy, so that the clamps counted
/// belong to this case alone (clones of one table share their counters).
fn own_tables(s: &mut Solver) {
    let m = s.materials.as_mut().expect("per-material state");
    for e in m.equations_of_state_mut() {
        if let Eos::Table(t) = e {
            let fresh = crate::eos::table::TableEos::new(t.data().clone(), t.source()).expect("a table that loaded once validates again");
            *e = Eos::Table(fresh.with_sound_floor(t.sound_floor()));
        }
    }
}

fn clamps(s: &Solver) -> u64 {
    s.materials.as_ref().map_or(0, |m| m.equations_of_state().iter().filter_map(|e| e.clamps()).map(|c| c.total()).sum())
}

/// Seeds a sliver of volume fraction `f` of the neighbouring phase into every cell
/// next to an interface: a chondrule sliver into each matrix cell beside a chondrule,
/// a matrix sliver into each chondrule cell beside matrix, and a void sliver into
/// each matter cell beside void (taking its volume, and so mass, from the cell's
/// largest material). The slivers take the 300 K state of their material; halos are
/// refilled.
pub fn seed_slivers(s: &mut Solver, f: f64) {
    let g = s.state.grid.clone();
    let m = s.materials.as_mut().expect("per-material state");
    let nm = m.count();
    let (rho_s, e_s) = solid_300("dunite");
    let alpha: Vec<Vec<f64>> = (0..nm).map(|n| (0..g.len()).map(|k| m.distension(n, k)).collect()).collect();
    let level0 = m.level0_mut();
    let (vf, rho, e) = (level0.vf, level0.rho, level0.e);
    let pure: Vec<Vec<bool>> = (0..=nm).map(|n| (0..g.len()).map(|k| phase(vf, n, k) > F_EPS).collect()).collect();
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let k = g.c(i, j);
            let neighbours = [g.c(i - 1, j), g.c(i + 1, j), g.c(i, j - 1), g.c(i, j + 1)];
            let main = (0..nm).max_by(|&a, &b| vf[a][k].total_cmp(&vf[b][k])).expect("materials");
            if vf[main][k] < 1.0 - 1e-12 {
                continue; // already mixed
            }
            let Some(other) = (0..=nm).find(|&n| n != main && neighbours.iter().any(|&kn| pure[n][kn])) else { continue };
            vf[main][k] -= f;
            if other < nm {
                vf[other][k] = f;
                rho[other][k] = rho_s / alpha[other][k];
                e[other][k] = e_s;
            }
            let (mass, energy) = (0..nm).fold((0.0, 0.0), |(ms, en), n| {
                let mn = vf[n][k] * rho[n][k];
                (ms + mn, en + mn * e[n][k])
            });
            s.state.density0[k] = mass;
            s.state.energy0[k] = energy / mass;
        }
    }
    for a in vf.iter_mut().chain(rho.iter_mut()).chain(e.iter_mut()) {
        s.bc.fill_cells(&g, a);
    }
    s.bc.fill_cells(&g, &mut s.state.density0);
    s.bc.fill_cells(&g, &mut s.state.energy0);
    s.state_changed();
}

/// Fraction of phase `n` (materials, then void) in cell `k`.
fn phase(vf: &[Vec<f64>], n: usize, k: usize) -> f64 {
    if n < vf.len() { vf[n][k] } else { 1.0 - vf.iter().map(|v| v[k]).sum::<f64>() }
}

/// Runs one case to its end time with the checks of the module docs after every
/// cycle; the report says how far it got and why it failed, if it did.
pub fn run_case(case: &Case) -> CaseReport {
    let wall = Instant::now();
    let mut r = CaseReport {
        name: case.name.into(),
        min_dt_ratio: f64::INFINITY,
        min_density_ratio: f64::INFINITY,
        min_energy_margin: f64::INFINITY,
        ..Default::default()
    };
    let sc = match scene(case) {
        Ok(sc) => sc,
        Err(e) => {
            r.failure = Some(format!("scene: {e}"));
            return r;
        }
    };
    let mut s = crate::setup::solver(&sc);
    own_tables(&mut s);
    if let Some(f) = case.slivers {
        seed_slivers(&mut s, f);
    }
    r.cells = s.state.grid.cells();
    let floors = Floors::of(&s);
    let t_end = sc.time.end;
    let initial = s.totals();
    let mut dt0 = None;
    let check = |s: &Solver, r: &mut CaseReport| -> Result<(), String> {
        let ext = inspect(s, &floors)?;
        r.min_density_ratio = r.min_density_ratio.min(ext.min_density_ratio);
        r.min_energy_margin = r.min_energy_margin.min(ext.min_energy_margin);
        r.fraction_excess = r.fraction_excess.max(ext.fraction_excess);
        let now = s.totals();
        let drift = (now.mass - initial.mass + s.mass_outflow) / initial.mass;
        if drift.abs() > r.mass_drift.abs() {
            r.mass_drift = drift;
        }
        let allowed = MASS_TOL_PER_CYCLE * s.state.cycle.max(1) as f64;
        if drift.abs() > allowed {
            return Err(format!("mass imbalance {drift:.3e} of the initial mass exceeds {allowed:.1e} (outflow {:.3e})", s.mass_outflow / initial.mass));
        }
        r.energy_drift = (now.total_energy() - initial.total_energy()) / initial.total_energy();
        if r.energy_drift.abs() > ENERGY_GROSS && s.mass_outflow.abs() <= OUTFLOW_GATE * initial.mass {
            return Err(format!("total energy drift {:.3e} exceeds the gross bound {ENERGY_GROSS}", r.energy_drift));
        }
        Ok(())
    };
    let mut outcome = check(&s, &mut r).map_err(|e| format!("initial state: {e}"));
    while outcome.is_ok() && s.state.time < t_end {
        outcome = match s.cycle(t_end, false) {
            Err(e) => Err(e.to_string()),
            Ok(info) => {
                let first = *dt0.get_or_insert(info.dt);
                if s.state.time < t_end {
                    r.min_dt_ratio = r.min_dt_ratio.min(info.dt / first);
                }
                if info.dt < DT_FLOOR_RATIO * first && s.state.time < t_end {
                    Err(format!("time step {:.3e} s fell below {DT_FLOOR_RATIO:e} × the first step {first:.3e} s at cell {:?}", info.dt, info.limiting_cell))
                } else {
                    check(&s, &mut r)
                }
            }
        }
        .map_err(|e| format!("cycle {}, t = {:.4e} s: {e}", s.state.cycle, s.state.time));
    }
    r.cycles = s.state.cycle;
    r.model_time = s.state.time;
    r.mass_outflow = s.mass_outflow / initial.mass;
    r.eos_clamps = clamps(&s);
    r.tension_failures = s.materials.as_ref().map_or(0, |m| m.void_insertions());
    r.wall_seconds = wall.elapsed().as_secs_f64();
    r.failure = outcome.err();
    r
}

/// The pass/fail table, with a last row of the worst value of each column.
pub fn table(reports: &[CaseReport]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{:<14} {:>7} {:>6} {:>7} {:>10} {:>9} {:>10} {:>9} {:>8} {:>10} {:>9} {:>7} {:>7}  result",
        "case", "cells", "cycles", "wall s", "mass", "outflow", "energy", "dt/dt0", "ρ/ρref", "e−floor", "f excess", "clamps", "tension"
    );
    let row = |t: &mut String, r: &CaseReport, result: &str| {
        let _ = writeln!(
            t,
            "{:<14} {:>7} {:>6} {:>7.1} {:>10.2e} {:>9.2e} {:>10.2e} {:>9.2e} {:>8.4} {:>10.3e} {:>9.1e} {:>7} {:>7}  {result}",
            r.name,
            r.cells,
            r.cycles,
            r.wall_seconds,
            r.mass_drift,
            r.mass_outflow,
            r.energy_drift,
            r.min_dt_ratio,
            r.min_density_ratio,
            r.min_energy_margin,
            r.fraction_excess,
            r.eos_clamps,
            r.tension_failures
        );
    };
    for r in reports {
        row(&mut t, r, if r.passed() { "pass" } else { "FAIL" });
    }
    let worst = CaseReport {
        name: "worst".into(),
        cells: reports.iter().map(|r| r.cells).max().unwrap_or(0),
        cycles: reports.iter().map(|r| r.cycles).max().unwrap_or(0),
        wall_seconds: reports.iter().map(|r| r.wall_seconds).fold(0.0, f64::max),
        mass_drift: reports.iter().map(|r| r.mass_drift).max_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0),
        mass_outflow: reports.iter().map(|r| r.mass_outflow).max_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0),
        energy_drift: reports.iter().map(|r| r.energy_drift).max_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0),
        min_dt_ratio: reports.iter().map(|r| r.min_dt_ratio).fold(f64::INFINITY, f64::min),
        min_density_ratio: reports.iter().map(|r| r.min_density_ratio).fold(f64::INFINITY, f64::min),
        min_energy_margin: reports.iter().map(|r| r.min_energy_margin).fold(f64::INFINITY, f64::min),
        fraction_excess: reports.iter().map(|r| r.fraction_excess).fold(0.0, f64::max),
        eos_clamps: reports.iter().map(|r| r.eos_clamps).max().unwrap_or(0),
        tension_failures: reports.iter().map(|r| r.tension_failures).max().unwrap_or(0),
        ..Default::default()
    };
    let failed = reports.iter().filter(|r| !r.passed()).count();
    row(&mut t, &worst, &format!("{} of {} passed", reports.len() - failed, reports.len()));
    for r in reports.iter().filter(|r| !r.passed()) {
        let _ = writeln!(t, "FAIL {}: {}", r.name, r.failure.as_deref().unwrap_or(""));
    }
    t
}

/// Runs `cases` with `jobs` at a time (each then on one thread); reports in order.
pub fn run_all(cases: &[Case], jobs: usize, progress: bool) -> Vec<CaseReport> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(vec![None; cases.len()]);
    let worker = || {
        loop {
            let n = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            let Some(case) = cases.get(n) else { break };
            let r = if jobs > 1 {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("thread pool");
                pool.install(|| run_case(case))
            } else {
                run_case(case)
            };
            if progress {
                eprintln!("mesoshock: {} {} ({} cycles, {:.1} s)", r.name, if r.passed() { "passed" } else { "FAILED" }, r.cycles, r.wall_seconds);
            }
            done.lock().expect("reports")[n] = Some(r);
        }
    };
    std::thread::scope(|sc| {
        for _ in 0..jobs.max(1) {
            sc.spawn(worker);
        }
    });
    done.into_inner().expect("reports").into_iter().map(|r| r.expect("every case ran")).collect()
}

/// Runs `mesoshock study stability`; returns the exit code: 0 all passed, 1 a case
/// failed, 2 bad arguments.
pub fn main(args: StabilityArgs) -> i32 {
    use std::io::IsTerminal;
    let all = cases(args.size);
    if args.list {
        for c in &all {
            println!("{:<14} {}", c.name, c.what);
        }
        return crate::error::EXIT_OK;
    }
    if args.jobs == 0 {
        eprintln!("error: --jobs: value 0 must be at least 1");
        return crate::error::EXIT_INPUT;
    }
    let names: Vec<&str> = all.iter().map(|c| c.name).collect();
    if let Some(bad) = args.cases.iter().find(|n| !names.contains(&n.as_str())) {
        eprintln!("error: --case: no case named \"{bad}\"; the cases are {}", names.join(", "));
        return crate::error::EXIT_INPUT;
    }
    let chosen: Vec<Case> = all.into_iter().filter(|c| args.cases.is_empty() || args.cases.iter().any(|n| n == c.name)).collect();
    let reports = run_all(&chosen, args.jobs, std::io::stderr().is_terminal());
    print!("{}", table(&reports));
    if reports.iter().all(CaseReport::passed) { crate::error::EXIT_OK } else { crate::error::EXIT_RUN_FAILED }
}
