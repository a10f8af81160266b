//! Problem set-up: a validated scene becomes a grid, an EOS and an initial state.
//! Set-ups are separate from the solver: nothing here runs a cycle.

use crate::bvals::Boundaries;
use crate::config::{EosSpec, Interface, MixedCellClosure, Scene, StateSpec, SweepAxis, TracerMethod};
use crate::eos::{Eos, EquationOfState, IdealGas, MieGruneisen, StiffenedGas, Tillotson, tillotson::TillotsonParams};
use crate::grid::Grid;
use crate::hydro::materials::MaterialState;
use crate::hydro::{Direction, Params, Solver};
use crate::state::State;
use crate::tracers::{Motion, Tracers};

/// The grid a scene asks for.
pub fn grid(scene: &Scene) -> Grid {
    let [nx, ny] = scene.grid.cells;
    Grid {
        nx: nx as usize,
        ny: ny as usize,
        dx: scene.grid.size[0] / nx as f64,
        dy: scene.grid.size[1] / ny as f64,
        x0: scene.grid.origin[0],
        y0: scene.grid.origin[1],
        window: None,
    }
}

/// The EOS of a material spec; tables resolve against `base_dir` (they were
/// loaded and checked when the scene was read).
pub fn eos(spec: &EosSpec, base_dir: &std::path::Path) -> Eos {
    match *spec {
        EosSpec::Table { ref table } => Eos::Table(crate::eos::library::load(table, base_dir).expect("table checked when the scene was read")),
        EosSpec::IdealGas { gamma, cv } => Eos::IdealGas(IdealGas::new(gamma, cv)),
        EosSpec::StiffenedGas { gamma, p_inf, rho_ref, cv } => Eos::StiffenedGas(StiffenedGas::new(gamma, p_inf, rho_ref, cv)),
        EosSpec::Tillotson { rho0, a, b, bulk_a, bulk_b, e0, alpha, beta, e_iv, e_cv, cv, t0 } => {
            Eos::Tillotson(Tillotson::new(TillotsonParams { rho0, a, b, bulk_a, bulk_b, e0, alpha, beta, e_iv, e_cv }, cv, t0))
        }
        EosSpec::MieGruneisen { rho0, c0, s, gamma0, cv, t0 } => Eos::MieGruneisen(MieGruneisen::new(rho0, c0, s, gamma0, cv, t0)),
    }
}

/// Solver parameters of a scene.
pub fn params(scene: &Scene) -> Params {
    let t = &scene.time;
    let n = &scene.numerics;
    Params {
        cfl: t.cfl,
        growth: t.growth,
        dt_initial: t.dt_initial,
        dt_max: t.dt_max.unwrap_or(t.end),
        dt_min: t.dt_min,
        dt_min_relative: t.dt_min_relative,
        viscosity_linear: n.viscosity_linear,
        viscosity_quadratic: n.viscosity_quadratic,
        hourglass: n.hourglass,
        first_sweep: match n.first_sweep {
            SweepAxis::X => Direction::X,
            SweepAxis::Y => Direction::Y,
        },
        remap_ke_fix: n.remap_ke_fix,
        viscosity_bulk_sound: n.viscosity_sound_speed == crate::config::ViscositySoundSpeed::Bulk,
        skip_quiescent: n.skip_quiescent,
    }
}

/// Point state of a non-void spec: (ρ, e, u, v). `alpha0` is the material's initial
/// distension (1 if non-porous): a porous material's pressure P = P_s(α0 ρ, e)/α0.
fn point_state(spec: &StateSpec, eos: &Eos, alpha0: f64, x: f64, y: f64) -> (f64, f64, f64, f64) {
    let rho = spec.density.unwrap_or_else(|| eos.reference_density() / alpha0);
    let e = match (spec.internal_energy, spec.pressure) {
        (Some(e), _) => e,
        (None, Some(p)) => eos.energy_from_pressure(alpha0 * rho, alpha0 * p),
        (None, None) => unreachable!("validated: pressure or internal_energy"),
    };
    let (u, v) = match &spec.radial_velocity {
        Some(r) => {
            let (dx, dy) = (x - r.centre[0], y - r.centre[1]);
            let len = (dx * dx + dy * dy).sqrt();
            if len > 0.0 { (r.speed * dx / len, r.speed * dy / len) } else { (0.0, 0.0) }
        }
        None => (spec.velocity[0], spec.velocity[1]),
    };
    (rho, e, u, v)
}

/// Whether (x, y) lies in region `r`.
fn inside(r: &crate::config::RegionSpec, x: f64, y: f64) -> bool {
    if let Some(rc) = &r.rect {
        x >= rc.x[0] && x <= rc.x[1] && y >= rc.y[0] && y <= rc.y[1]
    } else if let Some(h) = &r.half_plane {
        h.normal[0] * x + h.normal[1] * y <= h.offset
    } else if let Some(d) = &r.disk {
        (x - d.centre[0]).powi(2) + (y - d.centre[1]).powi(2) <= d.radius * d.radius
    } else {
        false
    }
}

/// The regions that may contain a point, by bucket of a uniform grid over the
/// domain (compressed rows: bucket b holds `list[start[b]..start[b + 1]]`, region
/// indices ascending). A region is listed in every bucket its bounding box touches
/// (a half-plane in all), with coordinates clamped into the grid, so that a point's
/// clamped bucket lists every region containing it: scanning that list from the end
/// finds the same last containing region as scanning all regions, in O(regions per
/// bucket) instead of O(regions).
struct RegionIndex {
    x0: f64,
    y0: f64,
    bw: f64,
    bh: f64,
    nbx: usize,
    nby: usize,
    start: Vec<usize>,
    list: Vec<u32>,
}

/// Cells per bucket side: fine enough that a bucket meets few chondrules, coarse
/// enough that the index stays far smaller than the grid.
const BUCKET_CELLS: usize = 4;

impl RegionIndex {
    fn new(scene: &Scene, g: &Grid) -> Self {
        let nbx = g.nx.div_ceil(BUCKET_CELLS).max(1);
        let nby = g.ny.div_ceil(BUCKET_CELLS).max(1);
        let (bw, bh) = (g.dx * g.nx as f64 / nbx as f64, g.dy * g.ny as f64 / nby as f64);
        let mut idx = Self { x0: g.x0, y0: g.y0, bw, bh, nbx, nby, start: vec![0; nbx * nby + 1], list: Vec::new() };
        let ranges: Vec<[usize; 4]> = scene
            .initial
            .regions
            .iter()
            .map(|r| {
                let bbox = if let Some(rc) = &r.rect {
                    Some([rc.x[0], rc.x[1], rc.y[0], rc.y[1]])
                } else {
                    r.disk.as_ref().map(|d| [d.centre[0] - d.radius, d.centre[0] + d.radius, d.centre[1] - d.radius, d.centre[1] + d.radius])
                };
                match bbox {
                    Some([xa, xb, ya, yb]) => {
                        let (i0, j0) = idx.bucket(xa, ya);
                        let (i1, j1) = idx.bucket(xb, yb);
                        [i0, i1, j0, j1]
                    }
                    None => [0, nbx - 1, 0, nby - 1],
                }
            })
            .collect();
        for r in &ranges {
            for j in r[2]..=r[3] {
                for i in r[0]..=r[1] {
                    idx.start[j * nbx + i + 1] += 1;
                }
            }
        }
        for b in 0..nbx * nby {
            idx.start[b + 1] += idx.start[b];
        }
        let mut fill = idx.start.clone();
        idx.list = vec![0; idx.start[nbx * nby]];
        for (k, r) in ranges.iter().enumerate() {
            for j in r[2]..=r[3] {
                for i in r[0]..=r[1] {
                    let b = j * nbx + i;
                    idx.list[fill[b]] = k as u32;
                    fill[b] += 1;
                }
            }
        }
        idx
    }

    /// Clamped bucket of a point; monotone in each coordinate.
    fn bucket(&self, x: f64, y: f64) -> (usize, usize) {
        let clamp = |t: f64, n: usize| if t.is_nan() || t <= 0.0 { 0 } else { (t as usize).min(n - 1) };
        (clamp(((x - self.x0) / self.bw).floor(), self.nbx), clamp(((y - self.y0) / self.bh).floor(), self.nby))
    }

    fn candidates(&self, x: f64, y: f64) -> &[u32] {
        let (i, j) = self.bucket(x, y);
        let b = j * self.nbx + i;
        &self.list[self.start[b]..self.start[b + 1]]
    }
}

/// The spec that owns point (x, y): the last region containing it, else the background.
fn spec_at<'a>(scene: &'a Scene, index: &RegionIndex, x: f64, y: f64) -> &'a StateSpec {
    for &k in index.candidates(x, y).iter().rev() {
        let r = &scene.initial.regions[k as usize];
        if inside(r, x, y) {
            return &r.state;
        }
    }
    &scene.initial.background
}

/// Material index of a spec (None: void).
fn material_index(scene: &Scene, spec: &StateSpec) -> Option<usize> {
    scene.materials.iter().position(|m| m.name == spec.material)
}

/// Initial distension of each material (1 for non-porous ones).
fn initial_distension(scene: &Scene) -> Vec<f64> {
    scene.materials.iter().map(|m| m.porosity.as_ref().map_or(1.0, |p| 1.0 / (1.0 - p.porosity))).collect()
}

/// The ε–α model of a material spec.
pub fn porosity_model(spec: &crate::config::PorositySpec) -> crate::porosity::EpsAlpha {
    crate::porosity::EpsAlpha::try_from(crate::porosity::EpsAlphaSpec {
        porosity: spec.porosity,
        eps_e: spec.eps_e,
        kappa: spec.kappa,
        alpha_x: spec.alpha_x,
        chi: spec.chi,
    })
    .expect("validated")
}

/// Sub-sampled sums of the points of a rectangle: per material (count, Σρ, Σρe),
/// and the momentum Σρu, Σρv.
struct Samples {
    count: Vec<f64>,
    mass: Vec<f64>,
    energy: Vec<f64>,
    mom: (f64, f64),
}

fn sample(scene: &Scene, index: &RegionIndex, eos: &[Eos], alpha0: &[f64], g: &Grid, n: usize, x0: f64, y0: f64) -> Samples {
    let nm = eos.len();
    let mut out = Samples { count: vec![0.0; nm], mass: vec![0.0; nm], energy: vec![0.0; nm], mom: (0.0, 0.0) };
    for b in 0..n {
        for a in 0..n {
            let x = x0 + (a as f64 + 0.5) / n as f64 * g.dx;
            let y = y0 + (b as f64 + 0.5) / n as f64 * g.dy;
            let spec = spec_at(scene, index, x, y);
            let Some(m) = material_index(scene, spec) else { continue };
            let (rho, e, u, v) = point_state(spec, &eos[m], alpha0[m], x, y);
            out.count[m] += 1.0;
            out.mass[m] += rho;
            out.energy[m] += rho * e;
            out.mom.0 += rho * u;
            out.mom.1 += rho * v;
        }
    }
    out
}

/// Initial state: regions averaged into cells by `n × n` sub-samples (mass and
/// internal energy of each material conserved per cell), node velocities the
/// mass-weighted mean over the node's dual cell (momentum consistent with the cell
/// masses), then deposits. With several materials or void, the per-material fields
/// are filled too.
pub fn initial_state(scene: &Scene, g: &Grid, eos: &[Eos]) -> (State, Option<MaterialState>) {
    let mut st = State::new(g.clone());
    let n = scene.numerics.init_subsamples as usize;
    let cnt = (n * n) as f64;
    let multi = scene.is_multi_material();
    let alpha0 = initial_distension(scene);
    let index = RegionIndex::new(scene, g);
    let mut mats = multi.then(|| {
        let names = scene.materials.iter().map(|m| m.name.clone()).collect();
        let pmin = scene.materials.iter().map(|m| m.min_pressure).collect();
        let closure = crate::hydro::materials::MixedCellModel {
            plic: scene.numerics.interface == Interface::Plic,
            relax_iterations: match scene.numerics.mixed_cell_closure {
                MixedCellClosure::EqualStrain => 0,
                MixedCellClosure::PressureRelaxation => 3,
            },
            cell_work: scene.numerics.mixed_cell_work == crate::config::MixedCellWork::Cell,
        };
        let mut ms = MaterialState::new(g, names, eos.to_vec(), pmin, closure);
        for (m, spec) in scene.materials.iter().enumerate() {
            if let Some(ps) = &spec.porosity {
                let theta = if scene.numerics.compaction_thermal_strain { crate::porosity::thermal_expansion(&eos[m]) } else { 0.0 };
                ms.set_porous(g, m, porosity_model(ps), theta);
            }
        }
        let n = &scene.numerics;
        let history = crate::hydro::compaction::CompactionHistory {
            cell_strain: n.compaction_strain == crate::config::CompactionStrain::Cell,
            local_slope: n.compaction_step == crate::config::CompactionStep::LocalSlope,
            gates: n.compaction_gates,
        };
        ms.set_compaction_history(g, history);
        if history.cell_strain && n.compaction_thermal_strain {
            // The cell's strain is shared: every solid's thermal expansion comes out of it.
            for m in 0..eos.len() {
                ms.set_thermal_expansion(m, crate::porosity::thermal_expansion(&eos[m]));
            }
        }
        let strength: Vec<_> = scene.materials.iter().map(|m| m.strength.as_ref().map(|s| crate::config::strength_params(s).expect("validated"))).collect();
        if strength.iter().any(Option::is_some) {
            ms.set_strength(crate::hydro::strength_stage::StressState::new(g, strength));
        }
        ms
    });
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let sm = sample(scene, &index, eos, &alpha0, g, n, g.xn(i), g.yn(j));
            let k = g.c(i, j);
            let (mass, energy): (f64, f64) = (sm.mass.iter().sum(), sm.energy.iter().sum());
            st.density0[k] = mass / cnt;
            st.energy0[k] = if mass > 0.0 { energy / mass } else { 0.0 };
            if let Some(ms) = mats.as_mut() {
                let ms = ms.level0_mut();
                for m in 0..eos.len() {
                    if sm.count[m] > 0.0 {
                        ms.vf[m][k] = sm.count[m] / cnt;
                        ms.rho[m][k] = sm.mass[m] / sm.count[m];
                        ms.e[m][k] = sm.energy[m] / sm.mass[m];
                    } else {
                        // Absent: keep a reference state so that a later arrival has
                        // sensible neighbours to read.
                        ms.rho[m][k] = eos[m].reference_density();
                    }
                }
            }
        }
    }
    for j in 0..=g.ny as isize {
        for i in 0..=g.nx as isize {
            let sm = sample(scene, &index, eos, &alpha0, g, n, g.xn(i) - 0.5 * g.dx, g.yn(j) - 0.5 * g.dy);
            let mass: f64 = sm.mass.iter().sum();
            let k = g.n(i, j);
            if mass > 0.0 {
                st.xvel0[k] = sm.mom.0 / mass;
                st.yvel0[k] = sm.mom.1 / mass;
            }
        }
    }
    for dep in &scene.initial.energy_deposits {
        deposit(&mut st, mats.as_mut(), g, dep);
    }
    (st, mats)
}

fn deposit(st: &mut State, mut mats: Option<&mut MaterialState>, g: &Grid, dep: &crate::config::EnergyDeposit) {
    let mut cells = Vec::new();
    let mut nearest = ((0isize, 0isize), f64::INFINITY);
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let r2 = (g.xc(i) - dep.centre[0]).powi(2) + (g.yc(j) - dep.centre[1]).powi(2);
            if r2 <= dep.radius * dep.radius {
                cells.push((i, j));
            }
            if r2 < nearest.1 {
                nearest = ((i, j), r2);
            }
        }
    }
    if cells.is_empty() {
        cells.push(nearest.0);
    }
    let mass: f64 = cells.iter().map(|&(i, j)| st.density0[g.c(i, j)] * g.cell_volume()).sum();
    for (i, j) in cells {
        let k = g.c(i, j);
        st.energy0[k] += dep.energy / mass;
        if let Some(ms) = mats.as_deref_mut() {
            for e in ms.level0_mut().e.iter_mut() {
                e[k] += dep.energy / mass;
            }
        }
    }
}

/// The solver for a scene, ready to run.
pub fn solver(scene: &Scene) -> Solver {
    let g = grid(scene);
    let eos: Vec<Eos> = scene.materials.iter().map(|m| eos(&m.eos, &scene.base_dir)).collect();
    let (state, mats) = initial_state(scene, &g, &eos);
    let mut solver = Solver::new(state, eos[0].clone(), mats, Boundaries::from_scene(&scene.boundary), params(scene));
    if let Some(spec) = &scene.tracers {
        let motion = match spec.method {
            TracerMethod::Material => Motion::Material,
            TracerMethod::Velocity => Motion::Velocity,
        };
        let mats = solver.materials.as_ref().expect("a scene with tracers runs the per-material path");
        let plates = scene.mesoscale.as_ref().map(|m| m.plates.clone()).unwrap_or_default();
        let plate_of = |x: f64, _y: f64| plates.iter().position(|p| x >= p.x[0] && x < p.x[1]).map_or(0, |n| n as u8 + 1);
        let mut tracers = Tracers::place(&g, mats, spec.spacing, motion, plate_of);
        tracers.record = match spec.record {
            crate::config::TracerRecord::Material => crate::tracers::Record::Material,
            crate::config::TracerRecord::Cell => crate::tracers::Record::Cell,
        };
        tracers.record_viscosity = spec.record_viscosity;
        solver.set_tracers(tracers);
    }
    solver
}

/// Model times of snapshots: 0, the listed times, the interval multiples, and the end.
pub fn output_times(scene: &Scene) -> Vec<f64> {
    let end = scene.time.end;
    let mut t = vec![0.0, end];
    t.extend(scene.output.times.iter().copied());
    if let Some(dt) = scene.output.interval {
        let n = (end / dt).floor() as u64;
        t.extend((1..=n).map(|k| k as f64 * dt).filter(|&x| x < end));
    }
    t.sort_by(f64::total_cmp);
    t.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * end);
    t
}

/// Names of the tracer plate indices of a scene: "none" (0), then its plates.
pub fn plate_names(scene: &Scene) -> Vec<&'static str> {
    let mut names = vec!["none"];
    if let Some(m) = &scene.mesoscale {
        names.extend(m.plates.iter().map(|p| p.name));
    }
    names
}

/// The derived set-up of a scene, as `mesoshock check` prints it.
pub fn describe(scene: &Scene, file: &str) -> String {
    use std::fmt::Write;
    let g = grid(scene);
    let mut solver = solver(scene);
    let (dt, cell) = solver.stable_dt();
    let mut o = String::new();
    let _ = writeln!(o, "scene      {file}{}", if scene.title.is_empty() { String::new() } else { format!(" — {}", scene.title) });
    let _ = writeln!(o, "grid       {} × {} = {} cells, Δx = {:.4e} m, Δy = {:.4e} m", g.nx, g.ny, g.cells(), g.dx, g.dy);
    let _ = writeln!(o, "domain     x ∈ [{:.4e}, {:.4e}] m, y ∈ [{:.4e}, {:.4e}] m", g.x0, g.xn(g.nx as isize), g.y0, g.yn(g.ny as isize));
    for m in &scene.materials {
        let model = eos(&m.eos, &scene.base_dir);
        let extra = match (&m.eos, &model) {
            (EosSpec::Table { table }, crate::eos::Eos::Table(t)) => format!(" {table}: {} ρ × {} T nodes", t.data().rho.len(), t.data().temp.len()),
            _ => String::new(),
        };
        let _ = writeln!(o, "material   {} ({}{extra}){}", m.name, model.kind(), m.min_pressure.map_or(String::new(), |p| format!(", fails below {p:.3e} Pa")));
    }
    let b = &scene.boundary;
    let _ = writeln!(o, "boundaries x_low {:?}, x_high {:?}, y_low {:?}, y_high {:?}", b.x_low.0, b.x_high.0, b.y_low.0, b.y_high.0);
    let _ = writeln!(o, "regions    {} over the background, {} energy deposit(s)", scene.initial.regions.len(), scene.initial.energy_deposits.len());
    let est = if dt.is_finite() && dt > 0.0 {
        format!("≈ {:.0} cycles at this rate", (scene.time.end / dt).ceil())
    } else {
        "no finite CFL limit in the initial state".into()
    };
    let _ = writeln!(
        o,
        "time       end {:.4e} s, CFL {}, growth ≤ {}×; initial stable Δt {:.4e} s (cell {:?}), {est}",
        scene.time.end, scene.time.cfl, scene.time.growth, dt, cell
    );
    let times = output_times(scene);
    let _ =
        writeln!(o, "output     {} snapshots (t = 0 … {:.4e} s), diagnostics every {} cycle(s)", times.len(), scene.time.end, scene.output.diagnostics_every);
    let bytes = solver.memory_bytes() as f64;
    let _ = writeln!(o, "memory     ≈ {:.1} MB of state and scratch ({:.0} bytes per cell)", bytes / 1e6, bytes / g.cells() as f64);
    let names: Vec<&str> = solver.stages().iter().map(|s| s.name()).collect();
    let _ = writeln!(o, "stages     {}", names.join(" → "));
    if let Some(m) = &scene.mesoscale {
        describe_mesoscale(&mut o, m, &g);
    }
    o
}

/// The derived values of a planar-impact mesoscale scene.
fn describe_mesoscale(o: &mut String, m: &crate::config::Mesoscale, g: &Grid) {
    use std::fmt::Write;
    let _ = writeln!(o, "mesoscale  planar impact at {} m/s along +x, seed {}, tracers \"{}\"", m.velocity, m.seed, m.tracers.method);
    if m.frame_velocity != 0.0 {
        let _ = writeln!(
            o,
            "frame      the target moves at {} m/s and the flyer at {} m/s in the grid (impact.frame)",
            m.frame_velocity,
            m.velocity + m.frame_velocity
        );
    }
    for p in &m.plates {
        let n = m.disks.iter().filter(|d| m.plates[d.plate].name == p.name).count();
        let _ = writeln!(
            o,
            "plate      {:<6} x ∈ [{:.4e}, {:.4e}] m, thickness {:.4e} m ({}), {n} chondrules ({} replaced by smaller ones for lack of room), matrix abundance {:.4}",
            p.name,
            p.x[0],
            p.x[1],
            p.thickness(),
            if p.derived { "derived" } else { "given" },
            p.replaced,
            p.matrix_abundance
        );
    }
    let (d_lo, d_hi) = m.disks.iter().fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(2.0 * d.radius), b.max(2.0 * d.radius)));
    let _ = writeln!(o, "chondrules {} in all, diameters {:.4e} … {:.4e} m; width (period along y) {:.4e} m", m.disks.len(), d_lo, d_hi, m.width);
    let _ = writeln!(
        o,
        "abundance  matrix A_mi requested {:.4}, achieved {:.4} in the sample; φ_mi {:.4}, φ_bi = A_mi φ_mi = {:.4}",
        m.matrix_abundance_requested, m.matrix_abundance, m.matrix_porosity, m.bulk_porosity
    );
    let _ = writeln!(o, "resolution {:.3} cells per mean radius, cell size {:.4e} m, {} × {} = {} cells", m.cppr, m.cell_size, g.nx, g.ny, g.cells());
    let _ = writeln!(o, "waves      estimated shock speed U = {:.4e} m/s, Lagrangian release speed c_L = {:.4e} m/s", m.shock_speed, m.release_speed);
    let t = m.timeline();
    let _ = writeln!(
        o,
        "timeline   shock into the sample {:.3e} s, out of it {:.3e} s; the flyer's rear release reaches the sample's far side {:.3e} s: shock duration there {:.3e} s (the least in the sample)",
        t.shock_in, t.shock_out, t.release_out, t.duration_out
    );
    let _ = writeln!(
        o,
        "end time   {:.4e} s ({})",
        m.end_time,
        if m.end_time_auto {
            format!("auto: {} (L_f/U + (L_f + L_c + L_s)/c_L), the flyer's rear release past the sample", crate::scenes::planar_impact::SPEED_MARGIN)
        } else {
            "given".into()
        }
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The last region containing (x, y) by testing every region: what the bucketed
    /// lookup must reproduce.
    fn spec_at_all<'a>(scene: &'a Scene, x: f64, y: f64) -> &'a StateSpec {
        scene.initial.regions.iter().rev().find(|r| inside(r, x, y)).map_or(&scene.initial.background, |r| &r.state)
    }

    /// Every sub-sample point initial_state visits (cells and node dual cells) gets the
    /// same region from the index as from the full scan, so initial states are
    /// unchanged bit for bit.
    fn assert_index_matches(scene: &Scene) {
        let g = grid(scene);
        let index = RegionIndex::new(scene, &g);
        let n = scene.numerics.init_subsamples as usize;
        let mut checked = 0;
        for j in 0..=g.ny as isize {
            for i in 0..=g.nx as isize {
                for (x0, y0) in [(g.xn(i), g.yn(j)), (g.xn(i) - 0.5 * g.dx, g.yn(j) - 0.5 * g.dy)] {
                    for b in 0..n {
                        for a in 0..n {
                            let x = x0 + (a as f64 + 0.5) / n as f64 * g.dx;
                            let y = y0 + (b as f64 + 0.5) / n as f64 * g.dy;
                            assert!(std::ptr::eq(spec_at(scene, &index, x, y), spec_at_all(scene, x, y)), "({x}, {y})");
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert!(checked > 0);
    }

    #[test]
    fn bucketed_region_lookup_matches_the_full_scan() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
        let mut files: Vec<_> = std::fs::read_dir(dir.join("verification")).unwrap().map(|e| e.unwrap().path()).collect();
        files.push(dir.join("planar_dunite_serpentine.toml"));
        files.sort();
        for f in &files {
            let (mut scene, _) = crate::scenes::load_scene(f, &[]).unwrap();
            // Coarser grids keep the test fast; the lookup does not depend on the size.
            let [nx, ny] = scene.grid.cells;
            scene.grid.cells = [nx.min(120), ny.min(120)];
            assert_index_matches(&scene);
        }
        let (scene, _) = crate::scenes::load_scene(&dir.join("reference.toml"), &["resolution.cppr=3".into()]).unwrap();
        assert!(scene.initial.regions.len() > 50);
        assert_index_matches(&scene);
    }
}
