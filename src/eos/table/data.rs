//! The table's data layout, its errors, and the checks every table must pass.
//!
//! [`TableData`] is the contract shared with `eos::build` (the generator) and the
//! format readers/writers in `eos::formats`; the readers run [`validate_structure`]
//! with file positions, so that an error names the line of the file.
//!
//! # Validation
//!
//! [`validate_structure`] (also run by every reader, with file positions) rejects wrong
//! counts, NaN/inf and non-increasing grids. [`TableEos::new`](super::TableEos::new)
//! adds the physical checks ([`validate_physics`]): density and temperature nodes must
//! be non-negative (see "Zero nodes"), the reference density positive, c_s
//! non-negative, and
//! each isochore must be *essentially* increasing in E: an isochore is rejected when its
//! energy at the highest T is not strictly the largest on it, or when more than half of
//! its T intervals do not increase. Smaller non-monotonicities (as in the real ANEOS
//! tables) are accepted, listed by [`TableEos::energy_defects`](super::TableEos::energy_defects)
//! and reported by [`TableEos::info`](super::TableEos::info).
//!
//! # Zero nodes
//!
//! SESAME tables (the pyKO water table, Stewart-group tables) often start their grids at
//! ρ = 0 and T = 0 K. Such nodes are kept as ordinary interpolation nodes: every lookup
//! (`lookup`, `hugoniot`) is linear in ρ and in T (weights, bracket searches, the
//! Hugoniot), and nothing
//! takes a logarithm of a node value or divides by a node density, so a 0 node only
//! bounds the first cell. Densities between 0 and the first positive node interpolate
//! linearly towards the ρ = 0 values, which is what the table says there; cells at or
//! above the first positive node see exactly the same four nodes as in the table
//! without the 0 node, so their lookups are unchanged bit for bit. The one quantity that
//! divides by a node density, the sound speed computed from a STD-only SESAME table,
//! uses the isothermal derivative at ρ = 0 (`formats::sesame`). The reference density
//! must still be positive (the Hugoniot and the porosity models divide by it).

use std::fmt;

/// A (ρ, T) table in SI units: density (kg/m³) the fast (inner) index,
/// temperature (K) the slow (outer) index; values at node `(iT, iD)` sit at
/// `iT * rho.len() + iD`.
#[derive(Clone, Debug, PartialEq)]
pub struct TableData {
    /// Free-text description (first comment lines of a file; includes, for our own
    /// tables, the exact command that made them).
    pub description: Vec<String>,
    /// Density nodes (kg/m³), strictly increasing.
    pub rho: Vec<f64>,
    /// Temperature nodes (K), strictly increasing.
    pub temp: Vec<f64>,
    /// Pressure (Pa).
    pub p: Vec<f64>,
    /// Specific internal energy (J/kg).
    pub e: Vec<f64>,
    /// Sound speed (m/s).
    pub cs: Vec<f64>,
    /// Specific entropy (J/kg/K), where the source has it.
    pub s: Option<Vec<f64>>,
    /// Reference state: temperature (K), density (kg/m³), pressure (Pa).
    pub t_ref: f64,
    pub rho_ref: f64,
    pub p_ref: f64,
}

impl TableData {
    /// Flat index of node (`i_temp`, `i_rho`).
    #[inline]
    pub fn index(&self, i_temp: usize, i_rho: usize) -> usize {
        i_temp * self.rho.len() + i_rho
    }

    /// A copy without the density nodes ≤ `rho_min` (e.g. to compare a table with and
    /// without its ρ = 0 node). The reference state is kept.
    pub fn without_density_nodes_below(&self, rho_min: f64) -> TableData {
        let keep: Vec<usize> = (0..self.rho.len()).filter(|&k| self.rho[k] > rho_min).collect();
        let nr = self.rho.len();
        let pick = |a: &Vec<f64>| -> Vec<f64> {
            let mut out = Vec::with_capacity(keep.len() * self.temp.len());
            for j in 0..self.temp.len() {
                out.extend(keep.iter().map(|&k| a[j * nr + k]));
            }
            out
        };
        let mut description = self.description.clone();
        description.push(format!("density nodes <= {rho_min:e} kg/m^3 removed ({} of {nr})", nr - keep.len()));
        TableData {
            description,
            rho: keep.iter().map(|&k| self.rho[k]).collect(),
            temp: self.temp.clone(),
            p: pick(&self.p),
            e: pick(&self.e),
            cs: pick(&self.cs),
            s: self.s.as_ref().map(pick),
            t_ref: self.t_ref,
            rho_ref: self.rho_ref,
            p_ref: self.p_ref,
        }
    }
}

// ---------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------

/// What went wrong, for callers that want to branch on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableErrorKind {
    /// The file could not be read.
    Io,
    /// Not a table of a known layout, or a malformed header line.
    Format,
    /// A token is not a number.
    Number,
    /// The file ends before the counts in its header are satisfied.
    Truncated,
    /// Counts disagree (header vs data, array lengths, extra data).
    Count,
    /// A grid is not strictly increasing.
    NonMonotone,
    /// A value is NaN or infinite.
    NonFinite,
    /// A density node ≤ 0, a negative temperature node or sound speed, a bad reference.
    NonPositive,
    /// An isochore whose energy clearly does not increase with temperature.
    Energy,
}

/// A table that could not be read or validated. `Display` gives
/// `SOURCE: POSITION: REASON` (e.g.
/// `dunite_.aneos: line 21, column 23: cannot read "1.2x" as a number`).
#[derive(Clone, Debug, PartialEq)]
pub struct TableError {
    /// The file name (or the caller's name for an in-memory table).
    pub source: String,
    /// Line/column, token index, or array and index, when known.
    pub position: Option<String>,
    pub kind: TableErrorKind,
    pub reason: String,
}

impl TableError {
    pub fn new(source: &str, position: Option<String>, kind: TableErrorKind, reason: impl Into<String>) -> Self {
        Self { source: source.to_string(), position, kind, reason: reason.into() }
    }
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.position {
            Some(p) => write!(f, "{}: {}: {}", self.source, p, self.reason),
            None => write!(f, "{}: {}", self.source, self.reason),
        }
    }
}

impl std::error::Error for TableError {}

/// The arrays of a [`TableData`], for error positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Rho,
    Temp,
    Pressure,
    Energy,
    Sound,
    Entropy,
    /// Reference state: index 0 = t_ref, 1 = rho_ref, 2 = p_ref.
    Reference,
}

impl Quantity {
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Rho => "rho",
            Quantity::Temp => "temp",
            Quantity::Pressure => "p",
            Quantity::Energy => "e",
            Quantity::Sound => "cs",
            Quantity::Entropy => "s",
            Quantity::Reference => "reference",
        }
    }
}

/// Maps an (array, flat index) to a position in the source file, if known.
pub type Locator<'a> = &'a dyn Fn(Quantity, usize) -> Option<String>;

/// No file positions (in-memory tables).
pub fn no_locator(_: Quantity, _: usize) -> Option<String> {
    None
}

fn position(q: Quantity, i: usize, nr: usize, locate: Locator) -> String {
    let what = match q {
        Quantity::Rho | Quantity::Temp => format!("array {}, index {}", q.name(), i),
        Quantity::Reference => format!("reference state, {}", ["t_ref", "rho_ref", "p_ref"][i.min(2)]),
        _ => format!("array {}, node (iT={}, iRho={})", q.name(), i / nr.max(1), i % nr.max(1)),
    };
    match locate(q, i) {
        Some(loc) => format!("{loc} ({what})"),
        None => what,
    }
}

/// Structural checks every reader runs: at least 2 × 2 nodes, array lengths equal to
/// n_rho·n_temp, every value finite, both grids strictly increasing.
pub fn validate_structure(data: &TableData, source: &str, locate: Locator) -> Result<(), TableError> {
    let (nr, nt) = (data.rho.len(), data.temp.len());
    if nr < 2 || nt < 2 {
        return Err(TableError::new(
            source,
            None,
            TableErrorKind::Count,
            format!("a table needs at least 2 densities and 2 temperatures, found {nr} and {nt}"),
        ));
    }
    let n = nr * nt;
    let mut arrays: Vec<(Quantity, &Vec<f64>)> = vec![(Quantity::Pressure, &data.p), (Quantity::Energy, &data.e), (Quantity::Sound, &data.cs)];
    if let Some(s) = &data.s {
        arrays.push((Quantity::Entropy, s));
    }
    for (q, a) in &arrays {
        if a.len() != n {
            return Err(TableError::new(
                source,
                Some(format!("array {}", q.name())),
                TableErrorKind::Count,
                format!("wrong count: {} values, expected n_rho·n_temp = {nr}·{nt} = {n}", a.len()),
            ));
        }
    }
    for (q, grid) in [(Quantity::Rho, &data.rho), (Quantity::Temp, &data.temp)] {
        for (i, &v) in grid.iter().enumerate() {
            if !v.is_finite() {
                return Err(TableError::new(source, Some(position(q, i, nr, locate)), TableErrorKind::NonFinite, format!("{} grid value is {v}", q.name())));
            }
        }
        for i in 1..grid.len() {
            if !(grid[i] > grid[i - 1]) {
                return Err(TableError::new(
                    source,
                    Some(position(q, i, nr, locate)),
                    TableErrorKind::NonMonotone,
                    format!(
                        "{} grid not strictly increasing: {}[{}] = {:e} follows {}[{}] = {:e}",
                        q.name(),
                        q.name(),
                        i,
                        grid[i],
                        q.name(),
                        i - 1,
                        grid[i - 1]
                    ),
                ));
            }
        }
    }
    for (q, a) in &arrays {
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(TableError::new(
                source,
                Some(position(*q, i, nr, locate)),
                TableErrorKind::NonFinite,
                format!("{} is {} at rho = {:e} kg/m^3, T = {:e} K", q.name(), a[i], data.rho[i % nr], data.temp[i / nr]),
            ));
        }
    }
    for (i, v) in [data.t_ref, data.rho_ref, data.p_ref].into_iter().enumerate() {
        if !v.is_finite() {
            return Err(TableError::new(
                source,
                Some(position(Quantity::Reference, i, nr, locate)),
                TableErrorKind::NonFinite,
                format!("reference value is {v}"),
            ));
        }
    }
    Ok(())
}

/// One T interval of one isochore where E does not increase: E(i_temp + 1) ≤ E(i_temp).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyDefect {
    pub i_rho: usize,
    pub i_temp: usize,
    pub rho: f64,
    pub t_lo: f64,
    pub t_hi: f64,
    pub e_lo: f64,
    pub e_hi: f64,
}

/// Physical checks of [`TableEos::new`] (after [`validate_structure`]); returns the
/// accepted energy defects.
pub fn validate_physics(data: &TableData, source: &str, locate: Locator) -> Result<Vec<EnergyDefect>, TableError> {
    let (nr, nt) = (data.rho.len(), data.temp.len());
    // A first node of exactly 0 is allowed (see the module documentation, "Zero
    // nodes"); the grid is strictly increasing, so every later node is positive.
    if !(data.rho[0] >= 0.0) {
        return Err(TableError::new(
            source,
            Some(position(Quantity::Rho, 0, nr, locate)),
            TableErrorKind::NonPositive,
            format!("density nodes must be >= 0 kg/m^3 (the first may be 0), rho[0] = {:e} kg/m^3", data.rho[0]),
        ));
    }
    if !(data.temp[0] >= 0.0) {
        return Err(TableError::new(
            source,
            Some(position(Quantity::Temp, 0, nr, locate)),
            TableErrorKind::NonPositive,
            format!("temperature nodes must be >= 0 K, temp[0] = {:e}", data.temp[0]),
        ));
    }
    if let Some(i) = data.cs.iter().position(|&c| c < 0.0) {
        return Err(TableError::new(
            source,
            Some(position(Quantity::Sound, i, nr, locate)),
            TableErrorKind::NonPositive,
            format!("negative sound speed {:e} m/s", data.cs[i]),
        ));
    }
    if !(data.rho_ref > 0.0) || !(data.t_ref >= 0.0) {
        return Err(TableError::new(
            source,
            Some(position(Quantity::Reference, if data.rho_ref > 0.0 { 0 } else { 1 }, nr, locate)),
            TableErrorKind::NonPositive,
            format!("reference state T = {:e} K, rho = {:e} kg/m^3 must be >= 0 and > 0", data.t_ref, data.rho_ref),
        ));
    }
    let mut defects = Vec::new();
    for k in 0..nr {
        let e = |j: usize| data.e[j * nr + k];
        let top = e(nt - 1);
        if let Some(j) = (0..nt - 1).find(|&j| !(e(j) < top)) {
            return Err(TableError::new(
                source,
                Some(position(Quantity::Energy, j * nr + k, nr, locate)),
                TableErrorKind::Energy,
                format!(
                    "E not increasing with T along the isochore rho[{k}] = {:e} kg/m^3: E = {:e} J/kg at T = {:e} K \
                     is not below E = {:e} J/kg at the highest T = {:e} K",
                    data.rho[k],
                    e(j),
                    data.temp[j],
                    top,
                    data.temp[nt - 1]
                ),
            ));
        }
        let mut bad = 0usize;
        for j in 0..nt - 1 {
            if !(e(j + 1) > e(j)) {
                bad += 1;
                defects.push(EnergyDefect { i_rho: k, i_temp: j, rho: data.rho[k], t_lo: data.temp[j], t_hi: data.temp[j + 1], e_lo: e(j), e_hi: e(j + 1) });
            }
        }
        if 2 * bad > nt - 1 {
            let first = defects.iter().find(|d| d.i_rho == k).unwrap();
            return Err(TableError::new(
                source,
                Some(position(Quantity::Energy, first.i_temp * nr + k, nr, locate)),
                TableErrorKind::Energy,
                format!(
                    "E not increasing with T along the isochore rho[{k}] = {:e} kg/m^3 in {bad} of {} T intervals \
                     (first: E = {:e} -> {:e} J/kg from T = {:e} to {:e} K)",
                    data.rho[k],
                    nt - 1,
                    first.e_lo,
                    first.e_hi,
                    first.t_lo,
                    first.t_hi
                ),
            ));
        }
    }
    Ok(defects)
}

#[cfg(test)]
mod tests {
    use super::super::TableEos;
    use super::super::test_tables::synthetic;
    use super::*;

    #[test]
    fn rejects_broken_tables() {
        let mut d = synthetic(4, 6);
        d.rho.swap(1, 2);
        let err = TableEos::new(d, "swap.tab").unwrap_err();
        assert_eq!(err.kind, TableErrorKind::NonMonotone);
        assert!(err.to_string().starts_with("swap.tab: array rho, index 2"), "{err}");
        let mut d = synthetic(4, 6);
        d.p[7] = f64::NAN;
        let err = TableEos::new(d, "nan.tab").unwrap_err();
        assert_eq!(err.kind, TableErrorKind::NonFinite);
        assert!(err.to_string().contains("node (iT=1, iRho=3)"), "{err}");
        let mut d = synthetic(4, 6);
        let nr = d.rho.len();
        for j in 0..d.temp.len() {
            d.e[j * nr + 2] = -(j as f64);
        }
        let err = TableEos::new(d, "rev.tab").unwrap_err();
        assert_eq!(err.kind, TableErrorKind::Energy);
        assert!(err.to_string().contains("rho[2]"), "{err}");
        let mut d = synthetic(4, 6);
        d.rho[0] = -1.0;
        let err = TableEos::new(d, "neg").unwrap_err();
        assert_eq!(err.kind, TableErrorKind::NonPositive);
        assert!(err.to_string().contains("rho[0] = -1e0"), "{err}");
        let mut d = synthetic(4, 6);
        d.temp[0] = -1.0;
        assert_eq!(TableEos::new(d, "negT").unwrap_err().kind, TableErrorKind::NonPositive);
        let mut d = synthetic(4, 6);
        d.cs.pop();
        assert_eq!(TableEos::new(d, "short").unwrap_err().kind, TableErrorKind::Count);
    }
}
