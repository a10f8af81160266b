//! The schema of a planar-impact mesoscale scene (a scene file with a top-level
//! `[impact]` table, docs/method.md §3), and the record of what its expansion
//! derived. The expansion itself is a problem generator, in `scenes/planar_impact.rs`,
//! which also says how omitted thicknesses and the automatic end time are derived.

use super::{Numerics, OutputSpec, PorositySpec, StrengthSpec, TimeSpec, TracerSpec};
use serde::{Deserialize, Deserializer};

/// A planar-impact mesoscale scene as written (SI: m, m/s, s).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlanarImpactSpec {
    #[serde(default)]
    pub title: String,
    /// Seed of the chondrule layout (same seed, same layout).
    #[serde(default = "one_u64")]
    pub seed: u64,
    pub impact: ImpactSpec,
    pub sample: SampleSpec,
    #[serde(default)]
    pub matrix: MatrixSpec,
    #[serde(default)]
    pub chondrules: ChondruleSpec,
    #[serde(default)]
    pub resolution: ResolutionSpec,
    #[serde(default)]
    pub flyer: PlateSpec,
    #[serde(default)]
    pub cover: PlateSpec,
    #[serde(default)]
    pub buffer: PlateSpec,
    #[serde(default)]
    /// `end` may be `"auto"` (the default) here.
    pub time: TimeSpec<EndTime>,
    #[serde(default)]
    pub tracers: TracerSpec,
    #[serde(default)]
    pub numerics: Numerics,
    #[serde(default)]
    pub output: OutputSpec,
}

fn one_u64() -> u64 {
    1
}

/// The impact.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ImpactSpec {
    /// Flyer velocity v_i along +x (m/s).
    pub velocity: f64,
    /// The frame of the grid: `"target"` (the target at rest, as the paper's runs) or
    /// `"symmetric"` (flyer at +v_i/2, target at −v_i/2: the impact plane stays near
    /// x = 0 and both shocks sweep the grid; a check of the frame's effect).
    #[serde(default)]
    pub frame: ImpactFrame,
}

/// `impact.frame`: the velocity added to every plate.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ImpactFrame {
    #[default]
    Target,
    Symmetric,
}

impl ImpactFrame {
    /// The velocity (m/s) added to every plate for an impact at `v`.
    pub fn velocity(self, v: f64) -> f64 {
        match self {
            ImpactFrame::Target => 0.0,
            ImpactFrame::Symmetric => -0.5 * v,
        }
    }
}

/// The sample plate, whose statistics count.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SampleSpec {
    /// Matrix abundance A_mi = matrix area / total area (fraction, 0–1), honoured in
    /// every plate.
    pub matrix_abundance: f64,
    /// Thickness along x (m); default 4 largest diameters (`SAMPLE_DIAMETERS`).
    pub thickness: Option<f64>,
    /// Extent along y, the period of the layout (m).
    pub width: f64,
    /// Wanted shock duration (s) at the sample's far side, where it is shortest:
    /// sizes the flyer (see the module docs). Not with `flyer.thickness`.
    pub shock_duration: Option<f64>,
}

/// The matrix: a porous solid (ε–α, docs/method.md §2 defaults) with matrix strength.
/// The ε–α keys are those of a material's [`PorositySpec`], flat in `[matrix]` beside
/// `material` (serde cannot flatten a struct that refuses unknown keys), with their
/// defaults, and [`porosity_spec`](Self::porosity_spec) gathers them.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MatrixSpec {
    /// Solid EOS table: a shipped table's name (`"dunite"`, `"serpentine"`) or a
    /// table file (iSALE ANEOS, SESAME, ours), relative to the scene file.
    #[serde(default = "dunite")]
    pub material: String,
    /// Initial matrix porosity φ_mi (fraction).
    #[serde(default = "default_porosity")]
    pub porosity: f64,
    /// ε–α compaction rate κ.
    #[serde(default = "super::default_kappa")]
    pub kappa: f64,
    /// Volumetric strain at the onset of plastic compaction ε_e (< 0).
    #[serde(default = "super::default_eps_e")]
    pub eps_e: f64,
    /// Distension at the exponential → power-law transition α_x.
    #[serde(default = "super::one")]
    pub alpha_x: f64,
    /// Porous/solid elastic sound-speed ratio χ.
    #[serde(default = "super::one")]
    pub chi: f64,
    /// Strength overrides of the `matrix` preset (the melt temperature defaults to
    /// 1098 K for serpentine, 1373 K for dunite).
    pub strength: Option<StrengthSpec>,
}

impl Default for MatrixSpec {
    fn default() -> Self {
        Self {
            material: dunite(),
            porosity: default_porosity(),
            kappa: super::default_kappa(),
            eps_e: super::default_eps_e(),
            alpha_x: 1.0,
            chi: 1.0,
            strength: None,
        }
    }
}

impl MatrixSpec {
    /// The matrix's ε–α parameters at its initial porosity.
    pub fn porosity_spec(&self) -> PorositySpec {
        PorositySpec { porosity: self.porosity, kappa: self.kappa, eps_e: self.eps_e, alpha_x: self.alpha_x, chi: self.chi }
    }
}

fn dunite() -> String {
    "dunite".into()
}
fn default_porosity() -> f64 {
    0.7
}

/// The chondrules: non-porous disks with chondrule strength.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ChondruleSpec {
    /// Diameter range [d_min, d_max] (m) of the uniform distribution.
    #[serde(default = "default_diameter")]
    pub diameter: [f64; 2],
    /// Solid EOS table: a shipped table's name or a table file, as `matrix.material`.
    #[serde(default = "dunite")]
    pub material: String,
    /// Strength overrides of the `chondrule` preset.
    pub strength: Option<StrengthSpec>,
}

impl Default for ChondruleSpec {
    fn default() -> Self {
        Self { diameter: default_diameter(), material: dunite(), strength: None }
    }
}

fn default_diameter() -> [f64; 2] {
    [0.3e-3, 1.0e-3]
}

/// Grid resolution: give at most one of the two (default 10 cppr, `DEFAULT_CPPR`).
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ResolutionSpec {
    /// Cells per mean chondrule radius; cell size = mean radius / cppr.
    pub cppr: Option<f64>,
    /// Cell size (m); cppr = mean radius / cell size.
    pub cell_size: Option<f64>,
}

/// A plate whose thickness may be derived.
#[derive(Clone, Debug, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct PlateSpec {
    /// Thickness along x (m); derived when omitted (see the module docs).
    pub thickness: Option<f64>,
}

/// End time of a mesoscale run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EndTime {
    /// The estimate of the module docs.
    Auto,
    /// Seconds.
    Seconds(f64),
}

// Read through `deserialize_option` so that an omitted `time.end` is `Auto` (serde
// hands a missing field to it as none): the one [`TimeSpec`] then serves ordinary
// scenes, where `end` is required, and planar-impact ones alike.
impl<'de> Deserialize<'de> for EndTime {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = EndTime;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a time in seconds or the string \"auto\"")
            }
            fn visit_none<E: serde::de::Error>(self) -> Result<EndTime, E> {
                Ok(EndTime::Auto)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<EndTime, D::Error> {
                d.deserialize_any(self)
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<EndTime, E> {
                Ok(EndTime::Seconds(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<EndTime, E> {
                Ok(EndTime::Seconds(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<EndTime, E> {
                Ok(EndTime::Seconds(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<EndTime, E> {
                if v == "auto" { Ok(EndTime::Auto) } else { Err(E::custom(format!("value \"{v}\": give a time in seconds or \"auto\""))) }
            }
        }
        d.deserialize_option(V)
    }
}

impl Default for TimeSpec<EndTime> {
    fn default() -> Self {
        TimeSpec {
            end: EndTime::Auto,
            cfl: super::default_cfl(),
            growth: super::default_growth(),
            dt_initial: None,
            dt_max: None,
            dt_min: super::default_dt_floor(),
            dt_min_relative: super::default_dt_floor_relative(),
            max_cycles: None,
        }
    }
}

/// One plate of the stack.
#[derive(Clone, Debug, PartialEq)]
pub struct Plate {
    /// `flyer`, `cover`, `sample` or `buffer`.
    pub name: &'static str,
    /// Extent along x (m).
    pub x: [f64; 2],
    /// Whether the thickness was derived rather than given.
    pub derived: bool,
    /// Achieved matrix abundance of the plate (fraction).
    pub matrix_abundance: f64,
    /// Drawn chondrules that found no room and were replaced by smaller ones.
    pub replaced: usize,
}

impl Plate {
    pub fn thickness(&self) -> f64 {
        self.x[1] - self.x[0]
    }
}

/// A chondrule: centre (m; 0 ≤ y < W), radius (m), index of its plate in
/// [`Mesoscale::plates`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inclusion {
    pub centre: [f64; 2],
    pub radius: f64,
    pub plate: usize,
}

/// What a mesoscale scene derived, kept on the [`Scene`](super::Scene).
#[derive(Clone, Debug, PartialEq)]
pub struct Mesoscale {
    /// Flyer, cover, sample, buffer, in this order.
    pub plates: Vec<Plate>,
    /// Period along y (m).
    pub width: f64,
    /// The chondrules (each once; periodic copies are only in the scene's regions).
    pub disks: Vec<Inclusion>,
    /// Requested matrix abundance A_mi (fraction).
    pub matrix_abundance_requested: f64,
    /// Achieved matrix abundance of the sample plate (fraction).
    pub matrix_abundance: f64,
    /// Initial matrix porosity φ_mi.
    pub matrix_porosity: f64,
    /// Initial bulk porosity of the sample φ_bi = A_mi φ_mi (achieved A_mi).
    pub bulk_porosity: f64,
    /// Cells per mean radius and cell size Δx (m); Δy = W/n_y may differ from Δx by
    /// the rounding of W to whole cells.
    pub cppr: f64,
    pub cell_size: f64,
    /// Impact velocity (m/s).
    pub velocity: f64,
    /// Velocity of the target at rest in the grid's frame (m/s; 0 in the target's
    /// frame, −v/2 in the symmetric one): the flyer moves at v plus it.
    pub frame_velocity: f64,
    /// Estimated shock speed U and Lagrangian release speed c_L (m/s).
    pub shock_speed: f64,
    pub release_speed: f64,
    /// End time (s) and whether it was estimated (`"auto"`).
    pub end_time: f64,
    pub end_time_auto: bool,
    pub tracers: TracerSpec,
    pub seed: u64,
}

impl Mesoscale {
    /// The plate called `name`.
    pub fn plate(&self, name: &str) -> Option<&Plate> {
        self.plates.iter().find(|p| p.name == name)
    }
}

/// Whether a parsed scene table describes a planar-impact mesoscale scene.
pub fn is_mesoscale(table: &toml::Table) -> bool {
    table.contains_key("impact")
}
