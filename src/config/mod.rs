//! Scene files: typed, SI-unit TOML descriptions of a run.
//!
//! A scene is read as TOML, scalar `--set key.path=value` overrides are applied to
//! the parsed table, and the result is deserialised into [`Scene`] with unknown keys
//! refused (`deny_unknown_fields`), then checked by [`validate`]. Every error names
//! the file, the key path, the offending value and what is allowed.

mod boundary;
pub mod impact;
mod load;
mod overrides;
mod validate;

pub use boundary::{BoundaryKind, BoundarySpec};
pub use impact::{Inclusion, Mesoscale, Plate};
pub use load::{SceneError, SceneSpec, blame_overrides, finish, parse_scene, parse_spec, read_scene_text};
pub(crate) use load::{line_col, with_suggestion};
pub use overrides::apply_override;

use serde::Deserialize;

/// A scene option spelled as a string in the file: a serde enum with those
/// spellings, whose unknown values serde refuses with the key path, the value and
/// the allowed spellings. `Debug` and `Display` print the spelling, as the options'
/// former `String`s did, so a checkpoint's scene hash (taken over `Debug`) is
/// unchanged.
macro_rules! option_enum {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $variant:ident = $spelling:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Default, Deserialize, PartialEq, Eq)]
        pub enum $name {
            $($(#[$vm])* #[serde(rename = $spelling)] $variant),+
        }

        impl $name {
            /// The spelling in a scene file.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Self::$variant => $spelling),+
                }
            }
        }

        impl std::fmt::Debug for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                std::fmt::Debug::fmt(self.as_str(), f)
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

option_enum! {
    /// `tracers.method` (see [`TracerSpec::method`]).
    TracerMethod {
        #[default]
        Material = "material",
        Velocity = "velocity",
    }
}

option_enum! {
    /// `numerics.first_sweep` (see [`Numerics::first_sweep`]).
    SweepAxis {
        #[default]
        X = "x",
        Y = "y",
    }
}

option_enum! {
    /// `numerics.interface` (see [`Numerics::interface`]).
    Interface {
        #[default]
        Plic = "plic",
        DonorCell = "donor_cell",
    }
}

option_enum! {
    /// `numerics.mixed_cell_closure` (see [`Numerics::mixed_cell_closure`]).
    MixedCellClosure {
        #[default]
        EqualStrain = "equal_strain",
        PressureRelaxation = "pressure_relaxation",
    }
}

/// A whole scene. All quantities SI: m, kg, s, Pa, J/kg, K.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Directory the scene was read from (relative table paths resolve against it).
    #[serde(skip)]
    pub base_dir: std::path::PathBuf,
    /// Free-text title, stored in the output.
    #[serde(default)]
    pub title: String,
    pub grid: GridSpec,
    pub time: TimeSpec,
    #[serde(default)]
    pub numerics: Numerics,
    #[serde(default)]
    pub boundary: Boundaries,
    pub materials: Vec<MaterialSpec>,
    pub initial: InitialSpec,
    #[serde(default)]
    pub output: OutputSpec,
    /// Lagrangian tracers (none unless asked for).
    #[serde(default)]
    pub tracers: Option<TracerSpec>,
    /// What a planar-impact mesoscale scene (top-level `[impact]` table) derived:
    /// plates, chondrules, abundances; None for an ordinary scene.
    #[serde(skip)]
    pub mesoscale: Option<Mesoscale>,
}

impl Scene {
    /// Whether the scene needs the per-material machinery: several materials, void,
    /// tracers, or a porous or strong material (whose history variables live per
    /// material).
    pub fn is_multi_material(&self) -> bool {
        let void = |st: &StateSpec| st.material == VOID;
        self.materials.len() > 1
            || self.tracers.is_some()
            || self.materials.iter().any(|m| m.porosity.is_some() || m.strength.is_some())
            || void(&self.initial.background)
            || self.initial.regions.iter().any(|r| void(&r.state))
    }
}

/// Lagrangian tracers (docs/method.md §4): `[tracers]` in a scene, `tracers.*` in a
/// planar-impact scene (where they are on by default).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TracerSpec {
    /// `"material"` (material-flux motion, docs/method.md §4.2; the default) or
    /// `"velocity"` (bilinear node velocity).
    #[serde(default)]
    pub method: TracerMethod,
    /// Lattice spacing [sx, sy] (m); default one tracer per cell, at its centre.
    #[serde(default)]
    pub spacing: Option<[f64; 2]>,
    /// Histories are sampled every this many cycles (and at every snapshot); peaks
    /// are taken every cycle regardless.
    #[serde(default = "default_sample_every")]
    pub sample_every: u64,
    /// What the tracers record: `"material"` (their own material's P and T, the
    /// default) or `"cell"` (the cell's partial pressure and volume-fraction mean
    /// temperature, as iSALE-like codes record them).
    #[serde(default)]
    pub record: TracerRecord,
    /// Add the artificial viscosity q to the recorded pressure.
    #[serde(default)]
    pub record_viscosity: bool,
}

/// `tracers.record` (see [`TracerSpec::record`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TracerRecord {
    #[default]
    Material,
    Cell,
}

impl Default for TracerSpec {
    fn default() -> Self {
        Self { method: TracerMethod::Material, spacing: None, sample_every: default_sample_every(), record: TracerRecord::Material, record_viscosity: false }
    }
}

fn default_sample_every() -> u64 {
    50
}

/// The fixed Eulerian grid.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Cells along x and y.
    pub cells: [u64; 2],
    /// Domain extent along x and y (m).
    pub size: [f64; 2],
    /// Lower-left corner (m).
    #[serde(default)]
    pub origin: [f64; 2],
}

/// Time control. `End` is what `end` may be: seconds in a scene, seconds or
/// `"auto"` ([`impact::EndTime`]) in a planar-impact scene.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec<End = f64> {
    /// Model end time (s).
    pub end: End,
    /// Courant number of the CFL condition (0, 1).
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Largest allowed ratio dt_new/dt_old.
    #[serde(default = "default_growth")]
    pub growth: f64,
    /// First time step (s); default: the CFL estimate times 0.1.
    pub dt_initial: Option<f64>,
    /// Largest time step (s).
    pub dt_max: Option<f64>,
    /// Smallest tolerated time step (s); the run stops with an error below it.
    #[serde(default = "default_dt_floor")]
    pub dt_min: f64,
    /// Smallest tolerated time step relative to the run's first step: a step below
    /// `dt_min_relative` × Δt₀ stops the run with an error (a collapsing step is
    /// a failing state, not something to spin on for hours).
    #[serde(default = "default_dt_floor_relative")]
    pub dt_min_relative: f64,
    /// End the run after this many cycles even if `end` is not reached (a normal,
    /// complete end, e.g. for benchmarks; the final state is written).
    pub max_cycles: Option<u64>,
}

impl<End> TimeSpec<End> {
    /// The same control with another end.
    pub fn with_end<To>(&self, end: To) -> TimeSpec<To> {
        TimeSpec {
            end,
            cfl: self.cfl,
            growth: self.growth,
            dt_initial: self.dt_initial,
            dt_max: self.dt_max,
            dt_min: self.dt_min,
            dt_min_relative: self.dt_min_relative,
            max_cycles: self.max_cycles,
        }
    }
}

fn default_cfl() -> f64 {
    0.4
}
fn default_growth() -> f64 {
    1.1
}
fn default_dt_floor() -> f64 {
    1e-30
}
fn default_dt_floor_relative() -> f64 {
    1e-4
}

/// Numerical parameters of the hydro scheme (docs/physics.md §1).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Linear artificial viscosity coefficient c1 (iSALE `AVIS`).
    #[serde(default = "default_avis")]
    pub viscosity_linear: f64,
    /// Quadratic artificial viscosity coefficient c2 (iSALE `AVIS2`).
    #[serde(default = "default_avis2")]
    pub viscosity_quadratic: f64,
    /// Anti-hourglass (Flanagan–Belytschko viscosity) coefficient; 0 switches the stage off.
    #[serde(default)]
    pub hourglass: f64,
    /// Sub-samples per cell and axis used to average initial regions into cells.
    #[serde(default = "default_subsamples")]
    pub init_subsamples: u32,
    /// Axis of the first remap sweep on the first cycle, `"x"` or `"y"`; the order
    /// alternates every cycle. Swap it when transposing a scene.
    #[serde(default)]
    pub first_sweep: SweepAxis,
    /// Return the kinetic energy the momentum remap dissipates to the cells as
    /// internal energy (DeBar fix), so the remap conserves total energy.
    #[serde(default = "yes")]
    pub remap_ke_fix: bool,
    /// Material fluxes out of mixed cells: `"plic"` (Youngs interface
    /// reconstruction, sharp) or `"donor_cell"` (donor volume fractions, diffusive;
    /// for comparison).
    #[serde(default)]
    pub interface: Interface,
    /// Mixed-cell closure: `"equal_strain"` (every material of a cell takes the same
    /// volumetric strain) or `"pressure_relaxation"` (then relaxed towards a common
    /// pressure, docs/physics.md §2.3 (b)).
    #[serde(default)]
    pub mixed_cell_closure: MixedCellClosure,
    /// Which pressure the materials of a void-free mixed cell work against in the
    /// Lagrangian step: `"material"` (each its own, the default) or `"cell"` (the
    /// cell's partial pressure, as SALEc-2D does).
    #[serde(default)]
    pub mixed_cell_work: MixedCellWork,
    /// Leave the solid's thermal expansion Γ₀Δe/c₀² out of the volumetric strain
    /// that drives ε–α compaction (Wünnemann et al. 2006; SALEc-2D); the default.
    /// `false` keeps it in (the pores then close only by bulk strain, and the
    /// heating of shocked pores stiffens the material instead).
    #[serde(default = "yes")]
    pub compaction_thermal_strain: bool,
    /// The volumetric strain that carries the ε–α compaction history:
    /// `"material"` (one per porous material, the default) or `"cell"` (one per
    /// cell, shared by all materials and remapped mass-weighted over them, as in
    /// iSALE and SALEc-2D; docs/physics.md §3.10).
    #[serde(default)]
    pub compaction_strain: CompactionStrain,
    /// How a state on the less compacted side of the ε–α curve (made by the remap's
    /// mixing) compacts: `"curve"` (it returns to the curve at its next
    /// compression, the default) or `"local_slope"` (from its present distension
    /// along the local slope, as iSALE's explicit step does; docs/physics.md §3.10).
    #[serde(default)]
    pub compaction_step: CompactionStep,
    /// Compact only where the cell's pressure is positive and the cell moves
    /// (faster than 10⁻⁴ m/s), as SALEc-2D does (docs/physics.md §3.10).
    #[serde(default)]
    pub compaction_gates: bool,
    /// Sound speed of the linear artificial viscosity where materials have
    /// strength: `"bulk"` (the EOS sound speed, as SALEc-2D; the default) or
    /// `"longitudinal"` (that of the time step, c² + 4G/3ρ). q spreads the
    /// compressive (plastic) shock, which travels at the bulk speed; the elastic
    /// precursor at the longitudinal speed carries at most the yield stress.
    #[serde(default)]
    pub viscosity_sound_speed: ViscositySoundSpeed,
    /// Skip the cells where nothing can change this cycle (the target at rest ahead
    /// of the shock, empty space): a cycle updates only a box around what moves or
    /// changed, with results identical to the bit (docs/physics.md §1.9). `false`
    /// updates every cell, for comparison.
    #[serde(default = "yes")]
    pub skip_quiescent: bool,
}

/// `numerics.viscosity_sound_speed` (see [`Numerics::viscosity_sound_speed`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ViscositySoundSpeed {
    Longitudinal,
    #[default]
    Bulk,
}

/// `numerics.compaction_strain` (see [`Numerics::compaction_strain`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CompactionStrain {
    #[default]
    Material,
    Cell,
}

/// `numerics.compaction_step` (see [`Numerics::compaction_step`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CompactionStep {
    #[default]
    Curve,
    LocalSlope,
}

/// `numerics.mixed_cell_work` (see [`Numerics::mixed_cell_work`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MixedCellWork {
    #[default]
    Material,
    Cell,
}

fn yes() -> bool {
    true
}

fn default_avis() -> f64 {
    0.24
}
fn default_avis2() -> f64 {
    1.2
}
fn default_subsamples() -> u32 {
    4
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            viscosity_linear: default_avis(),
            viscosity_quadratic: default_avis2(),
            hourglass: 0.0,
            init_subsamples: default_subsamples(),
            first_sweep: SweepAxis::X,
            remap_ke_fix: true,
            interface: Interface::Plic,
            mixed_cell_closure: MixedCellClosure::EqualStrain,
            mixed_cell_work: MixedCellWork::Material,
            compaction_thermal_strain: true,
            compaction_strain: CompactionStrain::Material,
            compaction_step: CompactionStep::Curve,
            compaction_gates: false,
            viscosity_sound_speed: ViscositySoundSpeed::Bulk,
            skip_quiescent: true,
        }
    }
}

/// Boundary condition on each side of the domain.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Boundaries {
    #[serde(default)]
    pub x_low: BoundarySpec,
    #[serde(default)]
    pub x_high: BoundarySpec,
    #[serde(default)]
    pub y_low: BoundarySpec,
    #[serde(default)]
    pub y_high: BoundarySpec,
}

/// A material: a name and its equation of state.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub name: String,
    pub eos: EosSpec,
    /// Most tensile pressure the material sustains (Pa, ≤ 0); below it, void opens
    /// (spall). Omit for a material that never fails in tension (or, with
    /// `strength`, to take the strength model's tension cut-off).
    pub min_pressure: Option<f64>,
    /// ε–α porous compaction (docs/physics.md §3); omit for a non-porous material.
    pub porosity: Option<PorositySpec>,
    /// Collins et al. (2004) rock strength (docs/physics.md §4); omit for a fluid.
    pub strength: Option<StrengthSpec>,
}

/// ε–α parameters (iSALE names in brackets).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PorositySpec {
    /// Initial porosity φ0 ∈ [0, 1) [ALPHA0 = 1/(1 − φ0)].
    pub porosity: f64,
    /// Exponential compaction rate κ [KAPPA].
    #[serde(default = "default_kappa")]
    pub kappa: f64,
    /// Volumetric strain at the onset of plastic compaction ε_e < 0 [EPSE0].
    #[serde(default = "default_eps_e")]
    pub eps_e: f64,
    /// Distension at the exponential → power-law transition α_x [ALPHAX].
    #[serde(default = "one")]
    pub alpha_x: f64,
    /// Ratio of porous to solid elastic sound speed χ [CHI].
    #[serde(default = "one")]
    pub chi: f64,
}

fn default_kappa() -> f64 {
    0.98
}
fn default_eps_e() -> f64 {
    -1e-5
}

/// Collins et al. (2004) strength parameters; Y in the √J2 sense (iSALE names in
/// brackets). Omitted keys take the paper's matrix values, or with
/// `preset = "chondrule"` its chondrule values (docs/method.md §2).
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct StrengthSpec {
    /// `"chondrule"` or `"matrix"` (the default): the base parameter set.
    pub preset: Option<String>,
    /// Intact cohesion Y0 (Pa) [YINT0].
    pub cohesion: Option<f64>,
    /// Intact friction coefficient μ_i [FRICINT].
    pub friction: Option<f64>,
    /// Intact strength limit Y_m (Pa) [YLIMINT].
    pub strength_limit: Option<f64>,
    /// Damaged cohesion Y_d0 (Pa) [YDAM0].
    pub damaged_cohesion: Option<f64>,
    /// Damaged friction coefficient μ_d [FRICDAM].
    pub damaged_friction: Option<f64>,
    /// Damaged strength limit Y_dm (Pa) [YLIMDAM].
    pub damaged_limit: Option<f64>,
    /// Poisson ratio ν [POIS].
    pub poisson: Option<f64>,
    /// Melt temperature at zero pressure T_m0 (K) [TMELT0].
    pub melt_temperature: Option<f64>,
    /// Simon constant a (Pa) [ASIMON].
    pub simon_a: Option<f64>,
    /// Simon exponent c [CSIMON].
    pub simon_c: Option<f64>,
    /// Ohnaka thermal-softening parameter ξ [TFRAC].
    pub softening_xi: Option<f64>,
}

/// The reserved material name of empty space.
pub const VOID: &str = "void";

/// Equation-of-state parameters, selected by `type`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum EosSpec {
    /// P = (γ−1)ρe; `cv` in J/kg/K.
    IdealGas {
        gamma: f64,
        #[serde(default = "default_cv_gas")]
        cv: f64,
    },
    /// P = (γ−1)ρe − γP∞; `p_inf` in Pa, `rho_ref` kg/m³, `cv` J/kg/K.
    StiffenedGas {
        gamma: f64,
        p_inf: f64,
        #[serde(default = "one")]
        rho_ref: f64,
        #[serde(default = "default_cv_liquid")]
        cv: f64,
    },
    /// Tillotson; SI units (A, B in Pa; E0, E_iv, E_cv in J/kg).
    Tillotson {
        rho0: f64,
        a: f64,
        b: f64,
        bulk_a: f64,
        bulk_b: f64,
        e0: f64,
        alpha: f64,
        beta: f64,
        e_iv: f64,
        e_cv: f64,
        cv: f64,
        #[serde(default = "default_t0")]
        t0: f64,
    },
    /// Mie–Grüneisen with linear Us–up reference: ρ0 (kg/m³), C0 (m/s), s, Γ0, c_v (J/kg/K), T0 (K).
    MieGruneisen {
        rho0: f64,
        c0: f64,
        s: f64,
        gamma0: f64,
        cv: f64,
        #[serde(default = "default_t0")]
        t0: f64,
    },
    /// ANEOS-style table: a shipped table by name (`"dunite"`, `"serpentine"`) or a
    /// file (iSALE `#ANTAB` `.aneos`, SESAME 301 text, or our `#MSTAB`), relative to
    /// the scene file.
    Table { table: String },
}

fn default_cv_gas() -> f64 {
    718.0
}
fn default_cv_liquid() -> f64 {
    4186.0
}
fn default_t0() -> f64 {
    298.0
}
fn one() -> f64 {
    1.0
}

/// The initial state: a background filling the domain, then regions painted over it
/// in file order (a later region takes precedence where regions overlap).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Background state.
    pub background: StateSpec,
    /// Regions painted over the background, later ones on top.
    #[serde(default)]
    pub regions: Vec<RegionSpec>,
    /// Energy deposits (blast sources), added after the regions.
    #[serde(default)]
    pub energy_deposits: Vec<EnergyDeposit>,
}

/// Thermodynamic state and velocity of a region; give `pressure` or `internal_energy`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StateSpec {
    /// Material name (one of `[[materials]]`), or `"void"` (empty space: no other keys).
    pub material: String,
    /// Bulk density (kg/m³). For a porous material it may be omitted: then the
    /// solid reference density over the initial distension, ρ_s0/α0.
    #[serde(default)]
    pub density: Option<f64>,
    /// Pressure (Pa).
    pub pressure: Option<f64>,
    /// Specific internal energy (J/kg).
    pub internal_energy: Option<f64>,
    /// Uniform velocity (m/s).
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Radial velocity field u = speed · (x − centre)/|x − centre| (m/s), e.g. Noh's
    /// implosion with a negative speed; replaces `velocity` when set.
    pub radial_velocity: Option<RadialVelocity>,
}

/// A radial velocity field.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RadialVelocity {
    /// Centre (m).
    pub centre: [f64; 2],
    /// Radial speed (m/s); negative points inwards.
    pub speed: f64,
}

/// A region: exactly one shape and the state inside it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Axis-aligned rectangle.
    pub rect: Option<Rect>,
    /// Half-plane n·x ≤ offset.
    pub half_plane: Option<HalfPlane>,
    /// Disk.
    pub disk: Option<Disk>,
    /// State inside the shape.
    pub state: StateSpec,
}

/// Rectangle `x[0] ≤ x ≤ x[1]`, `y[0] ≤ y ≤ y[1]` (m).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

/// Half-plane of points with `normal · x ≤ offset` (normal need not be unit; m).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HalfPlane {
    pub normal: [f64; 2],
    pub offset: f64,
}

/// Disk of `radius` about `centre` (m).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Disk {
    pub centre: [f64; 2],
    pub radius: f64,
}

/// Energy added as internal energy to the cells whose centres lie within `radius`
/// of `centre`, shared in proportion to mass; if none, to the nearest cell.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnergyDeposit {
    /// Energy per unit depth (J/m) deposited inside the domain.
    pub energy: f64,
    /// Centre (m).
    pub centre: [f64; 2],
    /// Radius (m); 0 selects the single nearest cell.
    #[serde(default)]
    pub radius: f64,
}

/// What the run writes.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Model times (s) of field snapshots; the initial state and the end are always written.
    #[serde(default)]
    pub times: Vec<f64>,
    /// Write a snapshot every this many seconds of model time, in addition to `times`.
    pub interval: Option<f64>,
    /// Record conservation diagnostics every this many cycles (1 = every cycle).
    #[serde(default = "one_u64")]
    pub diagnostics_every: u64,
    /// Cell fields drawn as PNG images at every snapshot, `OUT_<field>_<NNNNNN>.png`
    /// beside the HDF5 file `OUT.h5` (names as the snapshot datasets, e.g.
    /// `"pressure"`, `"porosity"`, `"vfrac_matrix"`).
    #[serde(default)]
    pub png: Vec<String>,
    /// Planar-impact scenes only: this many snapshots, evenly spaced while the shock
    /// front is expected inside the sample (from the scene's shock-speed estimate),
    /// for the bulk shock pressure `analyze` reads from the fields; those after the
    /// end time are left out.
    #[serde(default)]
    pub crossing_snapshots: u32,
}

fn one_u64() -> u64 {
    1
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self { times: Vec::new(), interval: None, diagnostics_every: 1, png: Vec::new(), crossing_snapshots: 0 }
    }
}

pub use validate::{MAX_CELLS, strength_params, validate};
