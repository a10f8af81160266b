//! The SALE-type Lagrangian-remap solver. A cycle is the list of named stages that
//! [`stage_list`] builds once from the scene, so that a scene pays only for the
//! physics it uses, and [`Solver::cycle`] runs exactly that list, one call per stage
//! ([`Solver::run_stage`]). A reference mesoscale scene runs
//!
//! ```text
//! eos → void_insertion → viscosity → longitudinal_speed → timestep → strength
//!     → pdv_predict → accelerate → void_nodes → flux_calc → pdv_correct → compaction
//!     → advec_materials → advec_mom → void_nodes → advec_materials → advec_mom
//!     → void_nodes → reset_field → tracers
//! ```
//! and a single-material gas `eos → viscosity → timestep → pdv_predict → accelerate →
//! flux_calc → pdv_correct → advec_cell → advec_mom → advec_cell → advec_mom →
//! reset_field`. Each stage lives in the file of its kernels, does one physical
//! thing, says what it reads and writes, and fills the halos of what it writes.

mod accelerate;
mod activity;
mod advec_cell;
mod advec_materials;
mod advec_mom;
pub mod compaction;
pub mod diagnostics;
mod eos_update;
mod flux_calc;
mod hourglass;
pub mod interface;
pub mod kernel;
mod longitudinal_speed;
pub mod materials;
mod pdv;
mod relax_pressures;
mod reset_field;
pub mod strength_stage;
mod timestep;
mod tracer_stage;
mod viscosity;
mod void_insertion;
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
    /// Every cell's stable step of the last time it was computed (`skip_quiescent`).
    #[serde(skip)]
    pub dt_limit: Vec<f64>,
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
            dt_limit: Vec::new(),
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
    /// Update only the cells where something can change (stages `window` and
    /// `activity`); the results are the same to the bit.
    #[serde(default)]
    pub skip_quiescent: bool,
}

/// Which of a cycle's two remap sweeps (their directions alternate from cycle to
/// cycle, see [`Params::first_sweep`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Sweep {
    First,
    Second,
}

/// Where in the cycle `void_nodes` runs: after the Lagrangian node update (node
/// masses of ρ⁰) or after a momentum sweep (node masses of the remapped ρ¹).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Pass {
    Lagrangian,
    Remap,
}

/// The stages a cycle can contain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Stage {
    Window,
    Eos,
    VoidInsertion,
    Viscosity,
    LongitudinalSpeed,
    Timestep,
    Strength,
    PdvPredict,
    Hourglass,
    Accelerate,
    VoidNodes(Pass),
    FluxCalc,
    PdvCorrect,
    RelaxPressures,
    Compaction,
    AdvecCell(Sweep),
    AdvecMaterials(Sweep),
    AdvecMom(Sweep),
    ResetField,
    Activity,
    Tracers,
}

impl Stage {
    /// Every stage's name, in the order of [`Stage::kind`].
    pub const NAMES: [&'static str; 21] = [
        "window",
        "eos",
        "void_insertion",
        "viscosity",
        "longitudinal_speed",
        "timestep",
        "strength",
        "pdv_predict",
        "hourglass",
        "accelerate",
        "void_nodes",
        "flux_calc",
        "pdv_correct",
        "relax_pressures",
        "compaction",
        "advec_cell",
        "advec_materials",
        "advec_mom",
        "reset_field",
        "activity",
        "tracers",
    ];

    /// The stage's index in [`Stage::NAMES`] (the sweep or pass aside).
    pub fn kind(self) -> usize {
        match self {
            Stage::Window => 0,
            Stage::Eos => 1,
            Stage::VoidInsertion => 2,
            Stage::Viscosity => 3,
            Stage::LongitudinalSpeed => 4,
            Stage::Timestep => 5,
            Stage::Strength => 6,
            Stage::PdvPredict => 7,
            Stage::Hourglass => 8,
            Stage::Accelerate => 9,
            Stage::VoidNodes(_) => 10,
            Stage::FluxCalc => 11,
            Stage::PdvCorrect => 12,
            Stage::RelaxPressures => 13,
            Stage::Compaction => 14,
            Stage::AdvecCell(_) => 15,
            Stage::AdvecMaterials(_) => 16,
            Stage::AdvecMom(_) => 17,
            Stage::ResetField => 18,
            Stage::Activity => 19,
            Stage::Tracers => 20,
        }
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self.kind()]
    }
}

/// The stages a cycle with these parameters runs, in order: only what the scene
/// needs. `mats` is the per-material state (several materials or void), `void_nodes`
/// whether nodes can empty (a node-mass threshold exists).
pub fn stage_list(params: &Params, mats: Option<&MaterialState>, void_nodes: bool) -> Vec<Stage> {
    let strength = mats.is_some_and(|m| m.stress.is_some());
    let viscous = params.viscosity_linear > 0.0 || params.viscosity_quadratic > 0.0;
    let mut stages = if params.skip_quiescent { vec![Stage::Window, Stage::Eos] } else { vec![Stage::Eos] };
    if mats.is_some_and(|m| m.min_pressure.iter().any(Option::is_some)) || strength {
        stages.push(Stage::VoidInsertion);
    }
    // q takes the bulk sound speed (before the longitudinal one replaces it), or
    // the time step's longitudinal one (after).
    if viscous && params.viscosity_bulk_sound {
        stages.push(Stage::Viscosity);
    }
    if strength {
        stages.push(Stage::LongitudinalSpeed);
    }
    if viscous && !params.viscosity_bulk_sound {
        stages.push(Stage::Viscosity);
    }
    stages.push(Stage::Timestep);
    if strength {
        stages.push(Stage::Strength);
    }
    stages.push(Stage::PdvPredict);
    if params.hourglass > 0.0 {
        stages.push(Stage::Hourglass);
    }
    stages.push(Stage::Accelerate);
    if void_nodes {
        stages.push(Stage::VoidNodes(Pass::Lagrangian));
    }
    stages.extend([Stage::FluxCalc, Stage::PdvCorrect]);
    if mats.is_some_and(|m| m.closure.relax_iterations > 0) {
        stages.push(Stage::RelaxPressures);
    }
    if mats.is_some_and(MaterialState::any_porous) {
        stages.push(Stage::Compaction);
    }
    for sweep in [Sweep::First, Sweep::Second] {
        stages.push(if mats.is_some() { Stage::AdvecMaterials(sweep) } else { Stage::AdvecCell(sweep) });
        stages.push(Stage::AdvecMom(sweep));
        if void_nodes {
            stages.push(Stage::VoidNodes(Pass::Remap));
        }
    }
    stages.push(Stage::ResetField);
    if params.skip_quiescent {
        stages.push(Stage::Activity);
    }
    stages
}

/// What the stages of one cycle hand on to each other.
pub(crate) struct CycleContext {
    /// The cycle ends no later than this model time (s).
    t_stop: f64,
    /// Measure the remap's kinetic-energy loss.
    diagnose: bool,
    /// The step (s), chosen by stage `timestep`.
    dt: f64,
    /// The cell that limited the step.
    limiting_cell: (isize, isize),
    /// Directions of the first and the second remap sweep.
    sweeps: [Direction; 2],
    /// Node kinetic energy (J/m) before the remap, when diagnosing.
    ke_before: Option<f64>,
}

impl CycleContext {
    fn direction(&self, sweep: Sweep) -> Direction {
        self.sweeps[sweep as usize]
    }
}

/// Wall conditions and halos of the node velocities `u`, `v`.
fn node_boundaries(g: &Grid, bc: &Boundaries, u: &mut [f64], v: &mut [f64]) {
    bc.enforce_walls(g, u, v);
    bc.fill_nodes(g, u, Component::X);
    bc.fill_nodes(g, v, Component::Y);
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
    /// The totals of the state the cycle left, if diagnostics were taken (the loss
    /// above needs them, and the caller need not sum the grid again).
    pub totals: Option<Totals>,
}

/// Owns the state and advances it.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Solver {
    pub state: State,
    pub ws: Workspace,
    /// Not in a checkpoint: rebuilt from the scene, whose hash the checkpoint holds.
    #[serde(skip, default = "crate::eos::Eos::unrestored")]
    pub eos: Eos,
    /// Per-material fields, present when the scene has several materials or void.
    pub materials: Option<MaterialState>,
    pub bc: Boundaries,
    pub params: Params,
    /// Lagrangian tracers, when the scene asks for them (stage `tracers`).
    pub tracers: Option<crate::tracers::Tracers>,
    /// Not in a checkpoint: rebuilt from the scene (see `checkpoint::read`).
    #[serde(skip)]
    stages: Vec<Stage>,
    /// How often each kind of stage ([`Stage::kind`]) has been entered.
    #[serde(skip)]
    entered: [u64; Stage::NAMES.len()],
    /// Wall time spent in each kind of stage (s), over the same span as `entered`.
    #[serde(skip)]
    stage_seconds: [f64; Stage::NAMES.len()],
    /// Wall time spent in equation-of-state evaluations and in whole cycles (s),
    /// for the profile of where a cycle's time goes.
    pub eos_seconds: f64,
    /// The per-material level-0 EOS fields are those of the current state (computed
    /// at the end of the last cycle for the tracers); the next stage `eos` uses them.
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
    /// What stage `activity` learnt of where the grid is quiet (`skip_quiescent`);
    /// not in a checkpoint: a restored run's first cycle updates the whole grid.
    #[serde(skip)]
    activity: Option<activity::Activity>,
    /// Where stage `void_insertion` changed level 0 in place this cycle: material,
    /// cell index, and the fraction and density before, which stage `activity` puts
    /// into level 1 so that level 1 holds the state the cycle began with.
    #[serde(skip)]
    void_inserted: Vec<(usize, usize, f64, f64)>,
}

impl Solver {
    /// Builds the stage list from the parameters and fills all halos.
    pub fn new(mut state: State, eos: Eos, mut materials: Option<MaterialState>, bc: Boundaries, params: Params) -> Self {
        let ws = Workspace::new(&state.grid, params.hourglass > 0.0);
        let g = state.grid.clone();
        bc.fill_cells(&g, &mut state.density0);
        bc.fill_cells(&g, &mut state.energy0);
        if let Some(m) = materials.as_mut() {
            for a in m.vf0.iter_mut().chain(m.rho0.iter_mut()).chain(m.e0.iter_mut()) {
                bc.fill_cells(&g, a);
            }
            for a in m.alpha0.iter_mut().chain(m.epsv0.iter_mut()).chain(std::iter::once(&mut m.cell_strain0)).filter(|a| !a.is_empty()) {
                bc.fill_cells(&g, a);
            }
        }
        bc.enforce_walls(&g, &mut state.xvel0, &mut state.yvel0);
        bc.fill_nodes(&g, &mut state.xvel0, Component::X);
        bc.fill_nodes(&g, &mut state.yvel0, Component::Y);
        let void_node_mass = if materials.is_some() { void_nodes::void_node_mass(&g, least_density(&g, &state.density0)) } else { 0.0 };
        let stages = stage_list(&params, materials.as_ref(), void_node_mass > 0.0);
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
            entered: [0; Stage::NAMES.len()],
            stage_seconds: [0.0; Stage::NAMES.len()],
            activity: None,
            void_inserted: Vec::new(),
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

    /// Takes the stage list of `fresh`, the same scene's solver built anew (a
    /// checkpoint holds the state, not the list the scene implies).
    pub fn restore_stages(&mut self, fresh: &Solver) {
        self.stages = fresh.stages.clone();
    }

    /// The stages of a cycle, in the order [`Solver::cycle`] runs them.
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
        for n in 0..self.stages.len() {
            match self.stages[n] {
                Stage::Viscosity => self.stage_viscosity(),
                Stage::LongitudinalSpeed => self.stage_longitudinal_speed(),
                _ => {}
            }
        }
        self.eos_fresh = false;
        self.cfl_limit()
    }

    /// Advances one cycle, not past `t_stop`: runs the stage list. `diagnose` asks
    /// for the remap's kinetic-energy loss this cycle.
    pub fn cycle(&mut self, t_stop: f64, diagnose: bool) -> Result<CycleInfo, SolverError> {
        let t0 = std::time::Instant::now();
        let odd = self.state.cycle % 2 == 0; // cycle counts from 0: the first cycle is "odd"
        let first = match (self.params.first_sweep, odd) {
            (Direction::X, true) | (Direction::Y, false) => Direction::X,
            _ => Direction::Y,
        };
        let second = if first == Direction::X { Direction::Y } else { Direction::X };
        let mut cx = CycleContext { t_stop, diagnose, dt: 0.0, limiting_cell: (0, 0), sweeps: [first, second], ke_before: None };
        let mut result = Ok(());
        for n in 0..self.stages.len() {
            result = self.run_stage(self.stages[n], &mut cx);
            if result.is_err() {
                break;
            }
        }
        self.state.grid.window = None;
        if result.is_err() {
            self.activity = None;
        }
        self.cycle_seconds += t0.elapsed().as_secs_f64();
        result?;
        let totals = cx.ke_before.map(|_| self.totals());
        let remap_ke_loss = cx.ke_before.zip(totals).map(|(k, t)| k - t.kinetic_energy);
        Ok(CycleInfo { dt: cx.dt, limiting_cell: cx.limiting_cell, remap_ke_loss, totals })
    }

    /// Runs one stage of the cycle: the only way into a stage. Counts and times it
    /// (two clock reads per stage, far below a stage's cost on any grid worth timing).
    fn run_stage(&mut self, stage: Stage, cx: &mut CycleContext) -> Result<(), SolverError> {
        let start = std::time::Instant::now();
        let result = self.dispatch(stage, cx);
        self.entered[stage.kind()] += 1;
        self.stage_seconds[stage.kind()] += start.elapsed().as_secs_f64();
        result
    }

    fn dispatch(&mut self, stage: Stage, cx: &mut CycleContext) -> Result<(), SolverError> {
        match stage {
            Stage::Window => self.stage_window(),
            Stage::Eos => self.stage_eos(),
            Stage::VoidInsertion => self.stage_void_insertion(),
            Stage::Viscosity => self.stage_viscosity(),
            Stage::LongitudinalSpeed => self.stage_longitudinal_speed(),
            Stage::Timestep => return self.stage_timestep(cx),
            Stage::Strength => self.stage_strength(cx),
            Stage::PdvPredict => self.stage_pdv_predict(cx),
            Stage::Hourglass => self.stage_hourglass(),
            Stage::Accelerate => self.stage_accelerate(cx),
            Stage::VoidNodes(pass) => self.stage_void_nodes(pass),
            Stage::FluxCalc => self.stage_flux_calc(cx),
            Stage::PdvCorrect => self.stage_pdv_correct(cx),
            Stage::RelaxPressures => self.stage_relax_pressures(),
            Stage::Compaction => self.stage_compaction(),
            Stage::AdvecCell(sweep) | Stage::AdvecMaterials(sweep) => {
                if sweep == Sweep::First && cx.diagnose {
                    // Only where nodes can move: elsewhere every term is +0.
                    let s = &self.state;
                    cx.ke_before = Some(diagnostics::node_kinetic_energy(&s.grid, &s.density0, &s.xvel1, &s.yvel1, self.exact_window()));
                }
                self.stage_advec_cells(cx.direction(sweep), sweep == Sweep::First);
            }
            Stage::AdvecMom(sweep) => self.stage_advec_mom(cx.direction(sweep)),
            Stage::ResetField => self.stage_reset_field(cx),
            Stage::Activity => self.stage_activity(),
            Stage::Tracers => self.stage_tracers(cx),
        }
        Ok(())
    }

    /// Tells the solver that its state was changed from outside the cycle (a test or a
    /// study seeding a state): the derived fields and what stage `activity` learnt of
    /// where the grid is quiet no longer hold.
    pub fn state_changed(&mut self) {
        self.eos_fresh = false;
        if let Some(a) = self.activity.as_mut() {
            a.reset();
        }
    }

    /// How often each stage (by name) has been entered since the solver was built.
    pub fn stage_entries(&self) -> impl Iterator<Item = (&'static str, u64)> + '_ {
        Stage::NAMES.iter().copied().zip(self.entered.iter().copied())
    }

    /// Where the cycles' time went since the solver was built: per kind of stage
    /// that ran, its name, how often it was entered and its wall time (s), in the
    /// order of [`Stage::NAMES`].
    pub fn stage_times(&self) -> Vec<(&'static str, u64, f64)> {
        (0..Stage::NAMES.len()).filter(|&k| self.entered[k] > 0).map(|k| (Stage::NAMES[k], self.entered[k], self.stage_seconds[k])).collect()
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
            material_flux: [&m.scratch.vflux[0], &m.scratch.vflux[1]],
            dt,
            periodic: [self.bc.x_low == crate::config::BoundaryKind::Periodic, self.bc.y_low == crate::config::BoundaryKind::Periodic],
        })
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
