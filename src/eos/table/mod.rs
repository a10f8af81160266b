//! ANEOS-style tabular equation of state on a (ρ, T) grid (docs/physics.md §5.1).
//!
//! OWNER: the tabular-EOS work (readers, lookups, inversion, clamps). The data
//! layout ([`TableData`]) is the contract shared with `eos::build` (the generator) and
//! the format readers/writers in `eos::formats`.
//!
//! By concern:
//! * `data`: the layout, errors and validation (the rules for accepting a table and
//!   its zero nodes are documented there);
//! * `lookup`: interpolation, the (ρ, e) lookups and their hints, the inversions from
//!   energy and from pressure, what happens outside the table and how it is counted,
//!   the sound-speed floor;
//! * `hugoniot`: the table's own principal Hugoniot;
//! * `report`: the reference state and the `info` summary;
//! * here: the [`TableEos`] type, its constructors and accessors, and the
//!   [`EquationOfState`] implementation the solver calls.
//!
//! A [`TableEos`] holds two `Arc`s: the validated table with its lookup structures,
//! which never changes and is shared by everyone who loaded it, and the clamp
//! counters, shared by the clones made within one run but not between loads (see
//! `lookup`, "Outside the table").

// NaN-rejecting comparisons (`!(x > 0.0)`) are intended throughout.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod data;
mod hugoniot;
mod index;
mod lookup;
mod report;

use std::path::Path;
use std::sync::Arc;

use super::EquationOfState;

pub use crate::eos::hugoniot::HugoniotPoint;
pub use data::{EnergyDefect, Locator, Quantity, TableData, TableError, TableErrorKind, no_locator, validate_physics, validate_structure};
use lookup::ClampCounters;
pub use lookup::{ClampCounts, TableHint, TableState};

/// Default floor of the sound speed returned by [`TableEos::state`] (m/s).
pub const DEFAULT_SOUND_FLOOR: f64 = 1.0;

#[derive(Clone, Copy, Debug)]
struct Node {
    e: f64,
    p: f64,
    c: f64,
}

#[derive(Debug)]
struct Inner {
    data: TableData,
    source: String,
    nodes: Vec<Node>,
    /// Per ρ interval k: lowest T index above which E increases strictly on both
    /// isochores k and k+1.
    mono_from: Vec<u32>,
    /// Start cells of the searches on the ρ and T axes.
    rho_index: index::AxisIndex,
    temp_index: index::AxisIndex,
    defects: Vec<EnergyDefect>,
}

/// Tabular EOS on a (ρ, T) grid; cheap to clone. Clones share the table and the clamp
/// counters; [`TableEos::with_fresh_clamps`] shares only the table.
#[derive(Clone, Debug)]
pub struct TableEos {
    inner: Arc<Inner>,
    counters: Arc<ClampCounters>,
    c_min: f64,
}

impl TableEos {
    /// Validates `data` ([`validate_structure`], then the physical checks of
    /// [`validate_physics`]) and builds the lookup structures. `source` names the table in
    /// errors and in [`TableEos::info`] (normally the file name).
    pub fn new(data: TableData, source: &str) -> Result<Self, TableError> {
        Self::new_located(data, source, &no_locator)
    }

    /// As [`TableEos::new`], with file positions for error messages.
    pub fn new_located(data: TableData, source: &str, locate: Locator) -> Result<Self, TableError> {
        validate_structure(&data, source, locate)?;
        let defects = validate_physics(&data, source, locate)?;
        let (nr, nt) = (data.rho.len(), data.temp.len());
        let nodes: Vec<Node> = (0..nr * nt).map(|i| Node { e: data.e[i], p: data.p[i], c: data.cs[i] }).collect();
        let col_mono: Vec<usize> = (0..nr)
            .map(|k| {
                let mut j0 = nt - 1;
                while j0 > 0 && data.e[j0 * nr + k] > data.e[(j0 - 1) * nr + k] {
                    j0 -= 1;
                }
                j0
            })
            .collect();
        let mono_from = (0..nr - 1).map(|k| col_mono[k].max(col_mono[k + 1]) as u32).collect();
        let (rho_index, temp_index) = (index::AxisIndex::new(&data.rho), index::AxisIndex::new(&data.temp));
        Ok(Self {
            inner: Arc::new(Inner { data, source: source.to_string(), nodes, mono_from, rho_index, temp_index, defects }),
            counters: Arc::default(),
            c_min: DEFAULT_SOUND_FLOOR,
        })
    }

    /// Reads a table of any known format ([`crate::eos::formats::read_table`]) and
    /// validates it, with file positions in errors.
    pub fn from_file(path: &Path) -> Result<Self, TableError> {
        let located = crate::eos::formats::read_located(path)?;
        let name = crate::eos::formats::file_name(path);
        Self::new_located(located.data, &name, &|q, i| located.map.locate(q, i))
    }

    /// The same table with another sound-speed floor (m/s).
    pub fn with_sound_floor(mut self, c_min: f64) -> Self {
        self.c_min = c_min;
        self
    }

    pub fn sound_floor(&self) -> f64 {
        self.c_min
    }

    pub fn data(&self) -> &TableData {
        &self.inner.data
    }

    pub fn source(&self) -> &str {
        &self.inner.source
    }

    /// Accepted non-monotonicities of E(T) (see `data`, "Validation").
    pub fn energy_defects(&self) -> &[EnergyDefect] {
        &self.inner.defects
    }
}

impl EquationOfState for TableEos {
    fn pressure_sound(&self, rho: f64, e: f64) -> (f64, f64) {
        TableEos::pressure_sound(self, rho, e)
    }
    fn temperature(&self, rho: f64, e: f64) -> f64 {
        TableEos::temperature(self, rho, e)
    }
    fn pressure_sound_temperature(&self, rho: f64, e: f64) -> (f64, f64, f64) {
        let s = TableEos::state(self, rho, e);
        (s.p, s.c, s.t)
    }
    #[inline]
    fn pressure_sound_temperature_hinted(&self, rho: f64, e: f64, hint: &mut TableHint) -> (f64, f64, f64) {
        let s = self.state_with_hint(rho, e, hint);
        (s.p, s.c, s.t)
    }
    #[inline]
    fn pressure_sound_hinted(&self, rho: f64, e: f64, hint: &mut TableHint) -> (f64, f64) {
        let s = self.state_with_hint(rho, e, hint);
        (s.p, s.c)
    }
    /// Inverts P along the isochore (bracketing over T, highest-T crossing), then
    /// returns the bilinear E there. Clamps counted (see `lookup`, "Outside the table").
    fn energy_from_pressure(&self, rho: f64, p: f64) -> f64 {
        if rho.is_nan() || p.is_nan() {
            return f64::NAN;
        }
        let (k, w, cr) = self.locate_rho(rho);
        let (j, wt, cp) = self.t_from_pressure(k, w, p);
        self.count_rho(cr);
        self.count_e(cp);
        self.bilinear(k, w, j, wt).1
    }
    /// The stated reference density of the table (file header / 201 record).
    fn reference_density(&self) -> f64 {
        self.inner.data.rho_ref
    }
}

/// The analytic test table shared by the unit tests of the submodules.
#[cfg(test)]
mod test_tables {
    use super::TableData;

    /// A smooth analytic table: E = cv T + a (ρ − ρ0)², P = b (ρ − ρ0) + g ρ cv T.
    pub(super) fn synthetic(nr: usize, nt: usize) -> TableData {
        let rho: Vec<f64> = (0..nr).map(|k| 1000.0 + 250.0 * k as f64 + (k * k) as f64).collect();
        let temp: Vec<f64> = (0..nt).map(|j| 100.0 * 1.3f64.powi(j as i32)).collect();
        synthetic_on(rho, temp)
    }

    /// The analytic table of [`synthetic`] on the given nodes.
    pub(super) fn synthetic_on(rho: Vec<f64>, temp: Vec<f64>) -> TableData {
        let (mut p, mut e, mut cs) = (vec![], vec![], vec![]);
        for &t in &temp {
            for &r in &rho {
                e.push(1000.0 * t + 0.3 * (r - 2000.0).powi(2));
                p.push(4e6 * (r - 2000.0) + 0.5 * r * 1000.0 * t);
                cs.push(3000.0 + r * 0.1 + t * 0.01);
            }
        }
        TableData { description: vec!["synthetic".into()], rho, temp, p, e, cs, s: None, t_ref: 300.0, rho_ref: 2000.0, p_ref: 1e5 }
    }
}
