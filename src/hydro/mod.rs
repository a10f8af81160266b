//! The SALE-type Lagrangian-remap solver. A cycle is a short list of named stages,
//! built once from the scene so that a scene pays only for the physics it uses:
//!
//! ```text
//! eos → viscosity → timestep → pdv_predict → eos(predicted) → [hourglass] → accelerate
//!     → [void_nodes] → flux_calc → pdv_correct → advec_cell(x|y) → advec_mom(x|y)
//!     → [void_nodes] → advec_cell(y|x) → advec_mom(y|x) → [void_nodes] → reset_field
//!     → [diagnostics]
//! ```
//! (with per-material state, `advec_materials` takes the place of `advec_cell`, and
//! `void_nodes` gives nodes that hold almost no mass their neighbours' velocity).
//! Each stage lives in its own file and does one physical thing.

mod accelerate;
mod advec_cell;
mod advec_materials;
mod advec_mom;
pub mod diagnostics;
mod eos_update;
mod flux_calc;
mod hourglass;
pub mod interface;
pub mod kernel;
pub mod materials;
mod pdv;
pub mod strength_stage;
mod timestep;
mod viscosity;
pub mod void_nodes;

pub use diagnostics::Totals;

use crate::bvals::{Boundaries, Component};
use crate::eos::Eos;
use crate::grid::Grid;
use crate::state::State;
use materials::MaterialState;

/// Sweep direction of the split remap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Direction {
    X,
    Y,
}

impl Direction {
    /// Flat index offset of the next cell along this direction.
    pub fn offset(self, g: &Grid) -> isize {
        match self {
            Direction::X => 1,
            Direction::Y => g.stride() as isize,
        }
    }
}

/// Scratch arrays owned by the solver, allocated once (no allocation in the cycle).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Workspace {
    pub vol_flux_x: Vec<f64>,
    pub vol_flux_y: Vec<f64>,
    pub mass_flux: Vec<f64>,
    pub ener_flux: Vec<f64>,
    pub pre_vol: Vec<f64>,
    pub post_vol: Vec<f64>,
    pub cell_a: Vec<f64>,
    pub cell_b: Vec<f64>,
    pub node_mass_post: Vec<f64>,
    /// Face values of u and v on the dual faces of the momentum sweep.
    pub face_u: Vec<f64>,
    pub face_v: Vec<f64>,
    pub node_u: Vec<f64>,
    pub node_v: Vec<f64>,
    pub kh_x: Vec<f64>,
    pub kh_y: Vec<f64>,
    pub hg_work: Vec<f64>,
    pub ke_loss: Vec<f64>,
    /// Specific heat (J/kg) the DeBar fix added to each cell in the last sweep.
    pub heat: Vec<f64>,
}

impl Workspace {
    /// Number of padded arrays the workspace holds (for the bytes-per-cell report).
    pub const ARRAYS: usize = 18;

    pub fn new(g: &Grid, hourglass: bool) -> Self {
        let n = g.len();
        let z = || vec![0.0; n];
        let opt = || if hourglass { vec![0.0; n] } else { Vec::new() };
        Self {
            vol_flux_x: z(),
            vol_flux_y: z(),
            mass_flux: z(),
            ener_flux: z(),
            pre_vol: z(),
            post_vol: z(),
            cell_a: z(),
            cell_b: z(),
            node_mass_post: z(),
            face_u: z(),
            face_v: z(),
            node_u: z(),
            node_v: z(),
            kh_x: opt(),
            kh_y: opt(),
            hg_work: opt(),
            ke_loss: z(),
            heat: z(),
        }
    }
}

/// Numerical parameters of the cycle.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Params {
    /// Courant number.
    pub cfl: f64,
    /// Largest dt_new/dt_old.
    pub growth: f64,
    /// First time step (s), if given.
    pub dt_initial: Option<f64>,
    /// Largest time step (s).
    pub dt_max: f64,
    /// Time step floor (s): below it the run stops with an error.
    pub dt_min: f64,
    /// Time step floor relative to the first step the run took.
    #[serde(default)]
    pub dt_min_relative: f64,
    /// Linear viscosity coefficient c1.
    pub viscosity_linear: f64,
    /// Quadratic viscosity coefficient c2.
    pub viscosity_quadratic: f64,
    /// Anti-hourglass coefficient (0 = off).
    pub hourglass: f64,
    /// Direction of the first remap sweep on odd cycles (alternates each cycle).
    pub first_sweep: Direction,
    /// Return the kinetic energy the momentum remap dissipates to the cells as heat.
    pub remap_ke_fix: bool,
    /// The artificial viscosity takes the bulk (EOS) sound speed, as iSALE-like codes
    /// do; false: the longitudinal speed of the time step where there is strength.
    #[serde(default)]
    pub viscosity_bulk_sound: bool,
}

/// The stages a cycle can contain, in cycle order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Stage {
    Eos,
    Viscosity,
    Timestep,
    PdvPredict,
    Hourglass,
    Accelerate,
    FluxCalc,
    PdvCorrect,
    AdvecCell,
    AdvecMaterials,
    AdvecMom,
    ResetField,
    VoidInsertion,
    Compaction,
    Strength,
    Tracers,
    VoidNodes,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Eos => "eos",
            Stage::Viscosity => "viscosity",
            Stage::Timestep => "timestep",
            Stage::PdvPredict => "pdv_predict",
            Stage::Hourglass => "hourglass",
            Stage::Accelerate => "accelerate",
            Stage::FluxCalc => "flux_calc",
            Stage::PdvCorrect => "pdv_correct",
            Stage::AdvecCell => "advec_cell",
            Stage::AdvecMaterials => "advec_materials",
            Stage::VoidInsertion => "void_insertion",
            Stage::Compaction => "compaction",
            Stage::Strength => "strength",
            Stage::AdvecMom => "advec_mom",
            Stage::ResetField => "reset_field",
            Stage::Tracers => "tracers",
            Stage::VoidNodes => "void_nodes",
        }
    }
}

/// Stages `accelerate` and `flux_calc`, shared by both Lagrangian steps: node
/// velocities from the corner forces (with the deviatoric stress `dev` where the
/// scene has strength), wall conditions and node halos, the face volume fluxes, and
/// the anti-hourglass work when that stage runs.
#[allow(clippy::too_many_arguments)]
fn advance_nodes(
    g: &Grid,
    bc: &Boundaries,
    dt: f64,
    hourglass: bool,
    void_mass: f64,
    dev: Option<(&[f64], &[f64], &[f64])>,
    s: &mut State,
    ws: &mut Workspace,
) {
    let kh = hourglass.then(|| (&ws.kh_x[..], &ws.kh_y[..]));
    accelerate::accelerate_deviatoric(g, dt, &s.density0, &s.pressure, &s.viscosity, kh, dev, &s.xvel0, &s.yvel0, &mut s.xvel1, &mut s.yvel1);
    node_boundaries(g, bc, &mut s.xvel1, &mut s.yvel1);
    if void_mass > 0.0 {
        // With the halos of this step's velocities: a void node on the boundary
        // takes its neighbours' across it.
        void_nodes(g, void_mass, &s.density0, &mut s.xvel1, &mut s.yvel1, ws);
        node_boundaries(g, bc, &mut s.xvel1, &mut s.yvel1);
    }
    flux_calc::flux_calc(g, dt, &s.xvel0, &s.yvel0, &s.xvel1, &s.yvel1, &mut ws.vol_flux_x, &mut ws.vol_flux_y);
    if hourglass {
        hourglass::hourglass_work(g, dt, &ws.kh_x, &ws.kh_y, &s.xvel0, &s.yvel0, &s.xvel1, &s.yvel1, &mut ws.hg_work);
    }
}

/// Wall conditions and halos of the node velocities `u`, `v`.
fn node_boundaries(g: &Grid, bc: &Boundaries, u: &mut [f64], v: &mut [f64]) {
    bc.enforce_walls(g, u, v);
    bc.fill_nodes(g, u, Component::X);
    bc.fill_nodes(g, v, Component::Y);
}

/// Stage `void_nodes` (module `void_nodes`): nodes below `void_mass` take their
/// neighbours' velocity; `rho` are the cell densities the node masses come from.
fn void_nodes(g: &Grid, void_mass: f64, rho: &[f64], u: &mut Vec<f64>, v: &mut Vec<f64>, ws: &mut Workspace) {
    void_nodes::node_masses(g, rho, &mut ws.node_mass_post);
    void_nodes::void_node_velocities(g, void_mass, &ws.node_mass_post, u, v, &mut ws.node_u, &mut ws.node_v);
    std::mem::swap(u, &mut ws.node_u);
    std::mem::swap(v, &mut ws.node_v);
}

/// The stages a cycle with these parameters runs: only what the scene needs.
/// Single-material scenes without void skip all interface work.
pub fn stage_list(params: &Params, mats: Option<&MaterialState>) -> Vec<Stage> {
    let mut stages = vec![Stage::Eos];
    if mats.is_some_and(|m| m.min_pressure.iter().any(Option::is_some) || m.stress.is_some()) {
        stages.push(Stage::VoidInsertion);
    }
    if params.viscosity_linear > 0.0 || params.viscosity_quadratic > 0.0 {
        stages.push(Stage::Viscosity);
    }
    stages.push(Stage::Timestep);
    if mats.is_some_and(|m| m.stress.is_some()) {
        stages.push(Stage::Strength);
    }
    stages.push(Stage::PdvPredict);
    if params.hourglass > 0.0 {
        stages.push(Stage::Hourglass);
    }
    let advect = if mats.is_some() { Stage::AdvecMaterials } else { Stage::AdvecCell };
    stages.push(Stage::Accelerate);
    if mats.is_some() {
        stages.push(Stage::VoidNodes);
    }
    stages.extend([Stage::FluxCalc, Stage::PdvCorrect]);
    if mats.is_some_and(MaterialState::any_porous) {
        stages.push(Stage::Compaction);
    }
    stages.extend([advect, Stage::AdvecMom, Stage::ResetField]);
    stages
}

/// Raises the sound speeds `c_cell` of a block of cells (from `start` in the row
/// windows `(vf, rho, c)` of every material) to the longitudinal speed c_L² = c² +
/// 4G/(3ρ), G from each material's Poisson ratio in `params` (none: no strength);
/// with several materials the Voigt mean Σ f(ρc² + 4G/3) / Σ fρ. Material by
/// material, summing in material order (absent ones add 0.0), so the loops vectorise.
fn longitudinal_speed(params: &[Option<crate::strength::StrengthParams>], (vf, rho, c): (&[&[f64]], &[&[f64]], &[&[f64]]), start: usize, c_cell: &mut [f64]) {
    let len = c_cell.len();
    let (mut modulus, mut mass, mut present, mut single) = ([0.0; materials::BLOCK], [0.0; materials::BLOCK], [0u8; materials::BLOCK], [0.0; materials::BLOCK]);
    // All of one length (no bounds checks) and with selects (no conditional loads),
    // so that the loops vectorise.
    let (modulus, mass, present, single) = (&mut modulus[..len], &mut mass[..len], &mut present[..len], &mut single[..len]);
    for (n, p) in params.iter().enumerate() {
        let (strong, poisson) = (p.is_some(), p.as_ref().map_or(0.0, |p| p.poisson));
        let (f, rho, c) = (&vf[n][start..][..len], &rho[n][start..][..len], &c[n][start..][..len]);
        for i in 0..len {
            let on = !(f[i] <= materials::F_EPS) & !(rho[i] <= 0.0);
            let cm = c[i];
            let shear = if strong { crate::strength::shear_modulus(rho[i] * cm * cm, poisson) } else { 0.0 };
            modulus[i] += kernel::pick(on, f[i] * (rho[i] * cm * cm + 4.0 * shear / 3.0), 0.0);
            mass[i] += kernel::pick(on, f[i] * rho[i], 0.0);
            present[i] += u8::from(on);
            single[i] = kernel::pick(on, (cm * cm + 4.0 * shear / (3.0 * rho[i])).sqrt(), single[i]);
        }
    }
    for i in 0..len {
        let longitudinal = match present[i] {
            0 => 0.0,
            1 => single[i],
            _ => (modulus[i] / mass[i]).sqrt(),
        };
        c_cell[i] = c_cell[i].max(longitudinal);
    }
}

/// The least positive density (kg/m³) of the interior cells; 0 if all are empty.
fn least_density(g: &Grid, rho: &[f64]) -> f64 {
    let mut least = f64::INFINITY;
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let r = rho[g.c(i, j)];
            if r > 0.0 && r < least {
                least = r;
            }
        }
    }
    if least.is_finite() { least } else { 0.0 }
}

/// Why a cycle could not be completed.
#[derive(Debug, Clone, PartialEq)]
pub enum SolverError {
    /// The time step fell below the floor (s), at the named cell.
    TimestepCollapse { dt: f64, floor: f64, first_dt: Option<f64>, cell: (isize, isize), time: f64, cycle: u64 },
    /// A non-finite state was found (NaN or infinity) near the named cell.
    NonFinite { cell: (isize, isize), time: f64, cycle: u64 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            SolverError::TimestepCollapse { dt, floor, first_dt, cell, time, cycle } => {
                let first = first_dt.map_or(String::new(), |d| format!(", the larger of time.dt_min and time.dt_min_relative × the first step {d:.3e} s"));
                write!(f, "time step {dt:.3e} s fell below the floor {floor:.3e} s{first} at cell {cell:?} (cycle {cycle}, t = {time:.6e} s)")
            }
            SolverError::NonFinite { cell, time, cycle } => {
                write!(f, "non-finite state (NaN or infinity) at cell {cell:?} (cycle {cycle}, t = {time:.6e} s)")
            }
        }
    }
}

impl std::error::Error for SolverError {}

/// What one cycle did.
#[derive(Clone, Copy, Debug)]
pub struct CycleInfo {
    pub dt: f64,
    /// The cell that limited the time step.
    pub limiting_cell: (isize, isize),
    /// Kinetic energy (J/m) the remap removed this cycle, if diagnostics were taken.
    pub remap_ke_loss: Option<f64>,
}

/// Owns the state and advances it.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Solver {
    pub state: State,
    pub ws: Workspace,
    /// Not in a checkpoint: rebuilt from the scene, whose hash the checkpoint holds.
    #[serde(skip, default = "crate::checkpoint::unrestored_eos")]
    pub eos: Eos,
    /// Per-material fields, present when the scene has several materials or void.
    pub materials: Option<MaterialState>,
    pub bc: Boundaries,
    pub params: Params,
    /// Lagrangian tracers, when the scene asks for them (stage `tracers`).
    pub tracers: Option<crate::tracers::Tracers>,
    stages: Vec<Stage>,
    /// Wall time spent in equation-of-state evaluations and in whole cycles (s),
    /// for the profile of where a cycle's time goes.
    pub eos_seconds: f64,
    /// The per-material level-0 EOS fields are those of the current state (computed
    /// at the end of the last cycle for the tracers); the next `stage_eos` uses them.
    /// Anything that changes the level-0 state from outside must leave it false.
    pub eos_fresh: bool,
    pub cycle_seconds: f64,
    /// Mass (kg/m) the remap has carried out through the domain's boundary faces
    /// since the start (negative for inflow), so that a mass balance can tell
    /// outflow from drift.
    pub mass_outflow: f64,
    /// The first time step the run took (s), the reference of the relative floor.
    #[serde(default)]
    pub first_dt: Option<f64>,
    /// Nodes below this mass (kg/m) are void (stage `void_nodes`); 0 without
    /// per-material state, where no void can open. Not in a checkpoint: it comes
    /// from the scene's initial state, which a restart sets up afresh.
    #[serde(skip)]
    pub void_node_mass: f64,
}

impl Solver {
    /// Builds the stage list from the parameters and fills all halos.
    pub fn new(mut state: State, eos: Eos, mut materials: Option<MaterialState>, bc: Boundaries, params: Params) -> Self {
        let stages = stage_list(&params, materials.as_ref());
        let ws = Workspace::new(&state.grid, params.hourglass > 0.0);
        let g = state.grid.clone();
        bc.fill_cells(&g, &mut state.density0);
        bc.fill_cells(&g, &mut state.energy0);
        if let Some(m) = materials.as_mut() {
            for a in m.vf0.iter_mut().chain(m.rho0.iter_mut()).chain(m.e0.iter_mut()) {
                bc.fill_cells(&g, a);
            }
            for a in m.alpha0.iter_mut().chain(m.epsv0.iter_mut()).filter(|a| !a.is_empty()) {
                bc.fill_cells(&g, a);
            }
        }
        bc.enforce_walls(&g, &mut state.xvel0, &mut state.yvel0);
        bc.fill_nodes(&g, &mut state.xvel0, Component::X);
        bc.fill_nodes(&g, &mut state.yvel0, Component::Y);
        let void_node_mass = if materials.is_some() { void_nodes::void_node_mass(&g, least_density(&g, &state.density0)) } else { 0.0 };
        Self {
            state,
            ws,
            eos,
            materials,
            bc,
            params,
            tracers: None,
            stages,
            eos_seconds: 0.0,
            eos_fresh: false,
            cycle_seconds: 0.0,
            mass_outflow: 0.0,
            first_dt: None,
            void_node_mass,
        }
    }

    /// Bytes held by the solver's fields, workspace, per-material state and tracers
    /// (the tables, shared and small, not counted).
    pub fn memory_bytes(&self) -> usize {
        let cells = (12 + Workspace::ARRAYS) * 8 * self.state.grid.len();
        cells + self.materials.as_ref().map_or(0, |m| m.memory_bytes()) + self.tracers.as_ref().map_or(0, |t| t.memory_bytes())
    }

    /// Adds tracers (they need the per-material state); the `tracers` stage joins
    /// the cycle after `reset_field`.
    pub fn set_tracers(&mut self, tracers: crate::tracers::Tracers) {
        assert!(self.materials.is_some(), "tracers follow materials: the scene runs the per-material path");
        self.tracers = Some(tracers);
        if let Some(m) = self.materials.as_mut() {
            m.temperature_for_tracers = true;
        }
        if !self.stages.contains(&Stage::Tracers) {
            self.stages.push(Stage::Tracers);
        }
    }

    /// The stages of a cycle, in order.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// Conserved totals of the current state.
    pub fn totals(&self) -> Totals {
        let s = &self.state;
        diagnostics::totals(&s.grid, &s.density0, &s.energy0, &s.xvel0, &s.yvel0)
    }

    /// The stable time step of the current state (before growth caps), and its cell.
    /// It evaluates the derived fields (EOS, q, the longitudinal sound speed) as the
    /// first stages of a cycle would, but opens no void, and leaves the next cycle to
    /// evaluate them afresh: the state and the results of the run are unchanged.
    pub fn stable_dt(&mut self) -> (f64, (isize, isize)) {
        self.evaluate_eos();
        let limit = self.limit_from_derived();
        self.eos_fresh = false;
        limit
    }

    /// Stages `eos` to `timestep` of a cycle: the derived fields, with void opened
    /// where a material fails, and the stable step from them.
    fn timestep_limit(&mut self) -> (f64, (isize, isize)) {
        self.stage_eos();
        self.limit_from_derived()
    }

    /// q, the longitudinal sound speed and the CFL limit, from the level-0 EOS.
    fn limit_from_derived(&mut self) -> (f64, (isize, isize)) {
        if self.params.viscosity_bulk_sound {
            // q with the bulk sound speed, before the time step's longitudinal one.
            self.stage_viscosity();
        }
        if let Some(m) = self.materials.as_ref().filter(|m| m.stress.is_some()) {
            // With strength the time step takes the longitudinal speed c_L² = c² +
            // 4G/(3ρ) with each material's own G and ρ from the current state (a
            // modulus kept from the last stress update could meet the density of a
            // cell the material has just left); in a mixed cell the Voigt mean of the
            // longitudinal moduli over the cell's mass, as for c (`partial_pressure`).
            let g = &self.state.grid;
            let params = &m.stress.as_ref().expect("strength").params;
            kernel::par_rows(g, [&mut self.state.soundspeed], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [c_cell]| {
                let (vf, rho, c) = (r.at_each(&m.vf0, 0), r.at_each(&m.rho0, 0), r.at_each(&m.c, 0));
                for start in (0..r.n).step_by(materials::BLOCK) {
                    let len = materials::BLOCK.min(r.n - start);
                    longitudinal_speed(params, (&vf, &rho, &c), start, &mut c_cell[start..][..len]);
                }
            });
        }
        if !self.params.viscosity_bulk_sound {
            self.stage_viscosity();
        }
        let s = &self.state;
        let (p, g) = (&self.params, &s.grid);
        timestep::cfl_limit(g, p.cfl, p.viscosity_linear, p.viscosity_quadratic, &s.soundspeed, &s.xvel0, &s.yvel0)
    }

    /// Stage `viscosity`: q from the current state's density, sound speed and node
    /// velocities, cut where the cell holds void.
    fn stage_viscosity(&mut self) {
        let s = &mut self.state;
        let p = &self.params;
        let g = &s.grid;
        if self.stages.contains(&Stage::Viscosity) {
            viscosity::viscosity(g, p.viscosity_linear, p.viscosity_quadratic, &s.density0, &s.soundspeed, &s.xvel0, &s.yvel0, &mut s.viscosity);
            if let Some(m) = &self.materials {
                // No artificial viscosity where the cell holds void (SALEc): a free
                // surface or a closing gap is not a shock.
                let nm = m.count();
                kernel::par_rows(g, [&mut s.viscosity], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [q]| {
                    let vf = r.at_each(&m.vf0, 0);
                    for start in (0..r.n).step_by(materials::BLOCK) {
                        let len = materials::BLOCK.min(r.n - start);
                        let fsum = materials::fraction_sum(&vf[..nm], start, len);
                        let q = &mut q[start..][..len];
                        for i in 0..len {
                            q[i] = if (1.0 - fsum[i]).max(0.0) > 1e-9 { 0.0 } else { q[i] };
                        }
                    }
                });
            }
        }
    }

    /// Per-material level-0 EOS (P, c and, when read, T) and the cell's partial
    /// pressure and sound speed.
    fn material_eos(&mut self) {
        let t0 = std::time::Instant::now();
        let s = &mut self.state;
        if let Some(m) = self.materials.as_mut() {
            m.eos(&s.grid, &mut s.pressure, &mut s.soundspeed);
        }
        self.eos_seconds += t0.elapsed().as_secs_f64();
    }

    fn stage_eos(&mut self) {
        if self.materials.is_some() && !std::mem::take(&mut self.eos_fresh) {
            self.material_eos();
        }
        let t0 = std::time::Instant::now();
        let s = &mut self.state;
        match self.materials.as_mut() {
            None => eos_update::eos_update(&s.grid, &self.eos, &s.density0, &s.energy0, &mut s.pressure, &mut s.soundspeed),
            Some(m) => {
                if self.stages.contains(&Stage::VoidInsertion) && m.insert_void(&s.grid) > 0 {
                    m.cell_pressure(&s.grid, false, &mut s.pressure, &mut s.soundspeed);
                    for a in m.vf0.iter_mut().chain(m.rho0.iter_mut()) {
                        self.bc.fill_cells(&s.grid, a);
                    }
                }
            }
        }
        self.bc.fill_cells(&s.grid, &mut s.pressure);
        self.bc.fill_cells(&s.grid, &mut s.soundspeed);
        self.eos_seconds += t0.elapsed().as_secs_f64();
    }

    /// Chooses Δt: CFL limit, growth cap, dt_max, and the clip to `t_stop`.
    fn choose_dt(&self, limit: f64, t_stop: f64) -> f64 {
        let s = &self.state;
        let p = &self.params;
        let mut dt = limit.min(p.dt_max);
        dt = if s.cycle == 0 { p.dt_initial.map_or(dt, |d| d.min(dt)) } else { dt.min(p.growth * s.dt) };
        let remaining = t_stop - s.time;
        // Land exactly on t_stop, without leaving a sliver step behind.
        if dt >= remaining {
            remaining
        } else if dt > 0.5 * remaining {
            0.5 * remaining
        } else {
            dt
        }
    }

    /// The smallest time step the run tolerates (s): `dt_min`, or the relative
    /// floor once the first step is known, whichever is larger.
    pub fn dt_floor(&self) -> f64 {
        self.first_dt.map_or(self.params.dt_min, |d| self.params.dt_min.max(self.params.dt_min_relative * d))
    }

    /// Advances one cycle, not past `t_stop`. `diagnose` asks for the remap's
    /// kinetic-energy loss this cycle.
    pub fn cycle(&mut self, t_stop: f64, diagnose: bool) -> Result<CycleInfo, SolverError> {
        let t0 = std::time::Instant::now();
        let result = self.cycle_inner(t_stop, diagnose);
        self.cycle_seconds += t0.elapsed().as_secs_f64();
        result
    }

    fn cycle_inner(&mut self, t_stop: f64, diagnose: bool) -> Result<CycleInfo, SolverError> {
        let (limit, cell) = self.timestep_limit();
        if !limit.is_finite() && limit != f64::INFINITY || limit.is_nan() {
            return Err(SolverError::NonFinite { cell, time: self.state.time, cycle: self.state.cycle });
        }
        let dt = self.choose_dt(limit, t_stop);
        if !dt.is_finite() {
            return Err(SolverError::NonFinite { cell, time: self.state.time, cycle: self.state.cycle });
        }
        if self.first_dt.is_none() {
            // The reference of the relative floor: the first step, unclipped by t_stop.
            self.first_dt = Some(self.choose_dt(limit, f64::INFINITY));
        }
        let floor = self.dt_floor();
        if dt < floor && dt < t_stop - self.state.time {
            return Err(SolverError::TimestepCollapse { dt, floor, first_dt: self.first_dt, cell, time: self.state.time, cycle: self.state.cycle });
        }
        if let Some(m) = self.materials.as_mut() {
            if let Some(mut st) = m.stress.take() {
                let g = self.state.grid.clone();
                st.update(&g, dt, m, &self.state.xvel0, &self.state.yvel0);
                // Damage and plastic strain too: the update writes interior cells
                // into scratch arrays, whose ghost cells hold whatever field they
                // held before, and the remap reads the ghosts as inflow donors.
                for a in st.fields_mut() {
                    self.bc.fill_cells(&g, a);
                }
                m.stress = Some(st);
            }
        }
        if self.materials.is_some() {
            self.lagrangian_step_materials(dt);
        } else {
            self.lagrangian_step(dt);
        }
        let ke_before = diagnose.then(|| {
            let s = &self.state;
            diagnostics::node_totals(&s.grid, &s.density0, &s.xvel1, &s.yvel1).2
        });
        self.remap();
        self.reset_field(dt);
        self.move_tracers(dt);
        let remap_ke_loss = ke_before.map(|k| k - self.totals().kinetic_energy);
        Ok(CycleInfo { dt, limiting_cell: cell, remap_ke_loss })
    }

    /// Stage `tracers`: after the remap, with the step's node velocities and fluxes.
    /// The tracers observe the state the next cycle starts from, so the level-0
    /// EOS that cycle would begin with is computed here instead (`eos_fresh`), once.
    fn move_tracers(&mut self, dt: f64) {
        let Some(mut t) = self.tracers.take() else { return };
        if self.materials.is_some() {
            // The EOS reads no tracer and the move no pressure: the EOS can come
            // first, and each tracer then moves and observes in one pass.
            self.material_eos();
            self.eos_fresh = true;
        }
        if t.record_viscosity {
            // The q of the state the tracers observe (the next cycle's, before its
            // longitudinal sound speed): the same formula as stage `viscosity`.
            let (s, p) = (&self.state, &self.params);
            viscosity::viscosity(&s.grid, p.viscosity_linear, p.viscosity_quadratic, &s.density0, &s.soundspeed, &s.xvel0, &s.yvel0, &mut self.ws.cell_b);
        }
        if let (Some(flow), Some(m)) = (self.tracer_flow(dt), self.materials.as_ref()) {
            let q = t.record_viscosity.then_some(&self.ws.cell_b[..]);
            t.advance_cached(&self.state.grid, &flow, m, self.state.time, &self.state.pressure, q);
        }
        self.tracers = Some(t);
    }

    /// What the cycle just completed (of step `dt`) leaves for moving tracers: the
    /// old node velocities (level 1 after the swap), the new ones, and the remap's
    /// face fluxes in total and per material. None without per-material state.
    /// Public so that a study can move further tracer sets through the same flow.
    pub fn tracer_flow(&self, dt: f64) -> Option<crate::tracers::Flow<'_>> {
        let m = self.materials.as_ref()?;
        let s = &self.state;
        Some(crate::tracers::Flow {
            u_old: &s.xvel1,
            v_old: &s.yvel1,
            u_new: &s.xvel0,
            v_new: &s.yvel0,
            flux_x: &self.ws.vol_flux_x,
            flux_y: &self.ws.vol_flux_y,
            material_flux: [&m.vflux[0], &m.vflux[1]],
            dt,
            periodic: [self.bc.x_low == crate::config::BoundaryKind::Periodic, self.bc.y_low == crate::config::BoundaryKind::Periodic],
        })
    }

    fn lagrangian_step(&mut self, dt: f64) {
        let p = self.params.clone();
        let hourglass = self.stages.contains(&Stage::Hourglass);
        let s = &mut self.state;
        let g = s.grid.clone();
        let bc = self.bc;
        let ws = &mut self.ws;

        pdv::pdv_predict(&g, dt, &s.density0, &s.energy0, &s.pressure, &s.viscosity, &s.xvel0, &s.yvel0, &mut s.density1, &mut s.energy1);
        let t_eos = std::time::Instant::now();
        eos_update::eos_update(&g, &self.eos, &s.density1, &s.energy1, &mut s.pressure, &mut s.soundspeed);
        self.eos_seconds += t_eos.elapsed().as_secs_f64();
        bc.fill_cells(&g, &mut s.pressure);
        bc.fill_cells(&g, &mut s.viscosity);
        if hourglass {
            bc.fill_cells(&g, &mut s.soundspeed);
            hourglass::hourglass_modes(&g, p.hourglass, &s.density0, &s.soundspeed, &s.xvel0, &s.yvel0, &mut ws.kh_x, &mut ws.kh_y);
        }
        advance_nodes(&g, &bc, dt, hourglass, 0.0, None, s, ws);
        let work = hourglass.then_some(&ws.hg_work[..]);
        pdv::pdv_correct(&g, &s.density0, &s.energy0, &s.pressure, &s.viscosity, &ws.vol_flux_x, &ws.vol_flux_y, work, &mut s.density1, &mut s.energy1);
        bc.fill_cells(&g, &mut s.density1);
        bc.fill_cells(&g, &mut s.energy1);
    }

    /// The Lagrangian step with per-material closure (`materials.rs`): the predictor
    /// and corrector volume changes go to the materials, whose own pressures give the
    /// cell's partial pressure for the forces.
    fn lagrangian_step_materials(&mut self, dt: f64) {
        let p = self.params.clone();
        let hourglass = self.stages.contains(&Stage::Hourglass);
        let s = &mut self.state;
        let g = s.grid.clone();
        let bc = self.bc;
        let ws = &mut self.ws;
        let mats = self.materials.as_mut().expect("multi-material step");
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));

        // Predictor: half-step volume change from u⁰.
        {
            let (u, v) = (&s.xvel0, &s.yvel0);
            pdv::predicted_volume_changes(&g, dt, u, v, &mut ws.cell_a);
        }
        mats.mixed_pdv(&g, &ws.cell_a, &s.viscosity, None, &s.density0, &s.pressure);
        let t_eos = std::time::Instant::now();
        mats.eos_level1(&g);
        self.eos_seconds += t_eos.elapsed().as_secs_f64();
        mats.cell_pressure(&g, true, &mut s.pressure, &mut s.soundspeed);
        bc.fill_cells(&g, &mut s.pressure);
        bc.fill_cells(&g, &mut s.viscosity);
        bc.fill_cells(&g, &mut s.soundspeed);
        if hourglass {
            hourglass::hourglass_modes(&g, p.hourglass, &s.density0, &s.soundspeed, &s.xvel0, &s.yvel0, &mut ws.kh_x, &mut ws.kh_y);
        }
        let dev = mats.stress.as_ref().map(|t| (&t.sxx[..], &t.syy[..], &t.sxy[..]));
        advance_nodes(&g, &bc, dt, hourglass, self.void_node_mass, dev, s, ws);
        if let Some(t) = mats.stress.as_ref() {
            t.work(&g, dt, &s.xvel0, &s.yvel0, &s.xvel1, &s.yvel1, &mut ws.heat);
            if hourglass {
                let hg = &ws.hg_work;
                kernel::par_update(&g, &mut ws.heat, all.0, all.1, |k, w| w + hg[k]);
            }
        }
        {
            let (fx, fy) = (&ws.vol_flux_x, &ws.vol_flux_y);
            pdv::flux_volume_changes(&g, fx, fy, &mut ws.cell_a);
        }
        let work = if mats.stress.is_some() { Some(&ws.heat[..]) } else { hourglass.then_some(&ws.hg_work[..]) };
        mats.mixed_pdv(&g, &ws.cell_a, &s.viscosity, work, &s.density0, &s.pressure);
        if mats.relax_iterations > 0 {
            mats.eos_level1(&g);
            mats.relax_pressures(&g);
        }
        if mats.any_porous() {
            mats.compaction(&g);
        }
        mats.means_level1(&g, &mut s.density1, &mut s.energy1);
        for a in mats.vf1.iter_mut().chain(mats.rho1.iter_mut()).chain(mats.e1.iter_mut()) {
            bc.fill_cells(&g, a);
        }
        for a in mats.alpha1.iter_mut().chain(mats.epsv1.iter_mut()).filter(|a| !a.is_empty()) {
            bc.fill_cells(&g, a);
        }
        bc.fill_cells(&g, &mut s.density1);
        bc.fill_cells(&g, &mut s.energy1);
    }

    fn remap(&mut self) {
        let odd = self.state.cycle % 2 == 0; // cycle counts from 0: the first cycle is "odd"
        let first = match (self.params.first_sweep, odd) {
            (Direction::X, true) | (Direction::Y, false) => Direction::X,
            _ => Direction::Y,
        };
        let second = if first == Direction::X { Direction::Y } else { Direction::X };
        for (dir, is_first) in [(first, true), (second, false)] {
            self.sweep(dir, is_first);
        }
    }

    fn sweep(&mut self, dir: Direction, first: bool) {
        let s = &mut self.state;
        let g = s.grid.clone();
        match self.materials.as_mut() {
            None => advec_cell::advec_cell(&g, dir, first, &mut s.density1, &mut s.energy1, &mut self.ws),
            Some(m) => {
                advec_materials::advec_materials(&g, dir, first, m, &mut self.ws, &mut s.density1, &mut s.energy1);
                for a in m.vf1.iter_mut().chain(m.rho1.iter_mut()).chain(m.e1.iter_mut()) {
                    self.bc.fill_cells(&g, a);
                }
                for a in m.alpha1.iter_mut().chain(m.epsv1.iter_mut()).filter(|a| !a.is_empty()) {
                    self.bc.fill_cells(&g, a);
                }
                if let Some(t) = m.stress.as_mut() {
                    t.advect(&g, dir.offset(&g), &self.ws.mass_flux, &s.density1, &self.ws.post_vol);
                    for a in t.fields_mut() {
                        self.bc.fill_cells(&g, a);
                    }
                }
            }
        }
        self.mass_outflow += diagnostics::boundary_mass_outflow(&g, dir, &self.ws.mass_flux);
        self.bc.fill_cells(&g, &mut s.density1);
        self.bc.fill_cells(&g, &mut s.energy1);
        let ke_fix = match (self.params.remap_ke_fix, self.materials.is_some()) {
            (false, _) => advec_mom::KeFix::Off,
            (true, false) => advec_mom::KeFix::Heat,
            (true, true) => advec_mom::KeFix::HeatAndRecord,
        };
        advec_mom::advec_mom(&g, dir, ke_fix, self.void_node_mass, &s.density1, &mut s.energy1, &mut s.xvel1, &mut s.yvel1, &mut self.ws);
        if self.void_node_mass > 0.0 {
            node_boundaries(&g, &self.bc, &mut s.xvel1, &mut s.yvel1);
            void_nodes(&g, self.void_node_mass, &s.density1, &mut s.xvel1, &mut s.yvel1, &mut self.ws);
        }
        if self.params.remap_ke_fix {
            if let Some(m) = self.materials.as_mut() {
                // The same specific heat for every material of the cell.
                let heat = &self.ws.heat;
                for (e, vf) in m.e1.iter_mut().zip(&m.vf1) {
                    kernel::par_rows(&g, [e], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [e]| {
                        let (vf, heat) = (r.at(vf, 0), r.at(heat, 0));
                        for c in 0..r.n {
                            e[c] = if vf[c] > 0.0 { e[c] + heat[c] } else { e[c] };
                        }
                    });
                    self.bc.fill_cells(&g, e);
                }
            }
            self.bc.fill_cells(&g, &mut s.energy1);
        }
        self.bc.enforce_walls(&g, &mut s.xvel1, &mut s.yvel1);
        self.bc.fill_nodes(&g, &mut s.xvel1, Component::X);
        self.bc.fill_nodes(&g, &mut s.yvel1, Component::Y);
    }

    fn reset_field(&mut self, dt: f64) {
        if let Some(m) = self.materials.as_mut() {
            m.reset();
        }
        let s = &mut self.state;
        std::mem::swap(&mut s.density0, &mut s.density1);
        std::mem::swap(&mut s.energy0, &mut s.energy1);
        std::mem::swap(&mut s.xvel0, &mut s.xvel1);
        std::mem::swap(&mut s.yvel0, &mut s.yvel1);
        s.time += dt;
        s.dt = dt;
        s.cycle += 1;
    }

    /// Runs cycles until model time `t_end` (diagnostics off); returns cycles run.
    pub fn run_until(&mut self, t_end: f64) -> Result<u64, SolverError> {
        let start = self.state.cycle;
        while self.state.time < t_end {
            self.cycle(t_end, false)?;
        }
        Ok(self.state.cycle - start)
    }

    /// Temperature (K) of every interior cell, row-major (ny, nx).
    pub fn temperature(&self) -> Vec<f64> {
        use crate::eos::EquationOfState;
        let s = &self.state;
        let g = &s.grid;
        let mut out = Vec::with_capacity(g.cells());
        for j in 0..g.ny as isize {
            for i in 0..g.nx as isize {
                let k = g.c(i, j);
                out.push(self.eos.temperature(s.density0[k], s.energy0[k]));
            }
        }
        out
    }

    /// Pressure of the current (ρ⁰, e⁰), interior cells row-major. It evaluates the
    /// equation of state into the derived fields (which the next cycle then reuses)
    /// and changes nothing of the state: a run's results do not depend on when, or
    /// how often, it is observed.
    pub fn pressure(&mut self) -> Vec<f64> {
        self.evaluate_eos();
        self.state.grid.interior_cells(&self.state.pressure)
    }

    /// The level-0 equation of state into the cell's (and each material's) pressure
    /// and sound speed, with their halos; no void opens here (stage `eos` does that).
    fn evaluate_eos(&mut self) {
        if self.materials.is_some() {
            if !self.eos_fresh {
                self.material_eos();
                self.eos_fresh = true;
            }
        } else {
            let t0 = std::time::Instant::now();
            let s = &mut self.state;
            eos_update::eos_update(&s.grid, &self.eos, &s.density0, &s.energy0, &mut s.pressure, &mut s.soundspeed);
            self.eos_seconds += t0.elapsed().as_secs_f64();
        }
        self.bc.fill_cells(&self.state.grid, &mut self.state.pressure);
        self.bc.fill_cells(&self.state.grid, &mut self.state.soundspeed);
    }
}
