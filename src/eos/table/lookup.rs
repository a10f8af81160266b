//! Lookups in the table: bilinear interpolation, the (ρ, e) → (P, c_s, T) lookup (with
//! and without a search hint), the inversions from energy and from pressure, and the
//! clamp counters.
//!
//! # Interpolation
//!
//! Everything is **bilinear in (ρ, T)** on the cell that contains the point, with
//! weights `w_ρ = (ρ − ρ_k)/(ρ_{k+1} − ρ_k)` and `w_T = (T − T_j)/(T_{j+1} − T_j)`, and the
//! form `(1 − w) a + w b` so that node values are reproduced bit for bit. Bilinear
//! interpolation is continuous across cell edges, and along any isochore or isotherm it
//! is piecewise linear, so it is monotone wherever the node data are (it creates no
//! new extrema). E, P and c_s are interpolated as they are (SALEc interpolates ρE
//! instead; that is a different, equally valid choice).
//!
//! # Inversion (ρ, e) → T
//!
//! The ρ bracket is found by binary search. On that bracket the energy is linear in ρ,
//! so the interpolated isochore E(T) = (1 − w_ρ) E(ρ_k, T) + w_ρ E(ρ_{k+1}, T) is
//! piecewise linear in T; the cell where it crosses `e` is found and, inside that
//! cell, the bilinear surface is solved exactly: `w_T = (e − E_j)/(E_{j+1} − E_j)`.
//! Hence `state_rt(ρ, temperature(ρ, e)).e == e` up to rounding.
//!
//! Real ANEOS tables have isochores on which E does not increase with T everywhere
//! (two-phase dips near 2000 K; in M-ANEOS tables made with a negative Debye
//! temperature, E *decreases* from 1 K to 40 K on every isochore). The inversion is
//! robust to that: for each ρ interval the lowest T index `j_m` above which both
//! isochores increase strictly is precomputed. If `e ≥ E(j_m)` the crossing is found by
//! bisection on the monotone upper part; otherwise the cells below `j_m` are scanned
//! downwards. Either way the result is the **highest-T crossing**, which makes T(e)
//! continuous wherever a continuous choice exists (a non-monotone E(T) forces a jump
//! somewhere; with this rule it sits at the bottom of a dip).
//!
//! # Outside the table (clamps: counted, never silent)
//!
//! * ρ below the first (above the last) density node: the nearest node density is
//!   used; counted as `rho_low` (`rho_high`).
//! * e below every energy of the interpolated isochore: T is the temperature of the
//!   lowest energy on it (the lowest T node when the isochore is monotone); counted as
//!   `e_low`. e above the energy at the highest T node: T = highest T node; `e_high`.
//! * `state_rt` with T outside the T grid: T is clamped to the grid and counted as
//!   `e_low` / `e_high` (the same edges of the table).
//! * `energy_from_pressure` with a pressure outside the isochore's range counts
//!   `e_low` / `e_high` and returns the energy at the bounding temperature.
//!
//! The counters are `AtomicU64`s with `Relaxed` ordering, so lookups from rayon threads
//! count safely. They sit behind their own `Arc`, apart from the shared, immutable
//! table: clones of a [`TableEos`] share them (the solver clones one material's EOS
//! into several places, and all of them count for that material), while
//! [`TableEos::with_fresh_clamps`] gives the same table with counters of its own
//! (`eos::library::load` does this on every load, so that two runs in one process do
//! not count each other's clamps). [`TableEos::clamps`] reads them and
//! [`TableEos::reset_clamps`] zeroes them. NaN inputs give NaN outputs and are not
//! counted.
//!
//! # Sound speed
//!
//! `pressure_sound` and `state` return `max(c_interp, c_min)` with
//! [`DEFAULT_SOUND_FLOOR`](super::DEFAULT_SOUND_FLOOR) = 1 m/s unless changed with
//! [`TableEos::with_sound_floor`] (ANEOS tables themselves floor c_s at 1e-12 m/s in
//! the cold vapour). `state_rt` returns the raw interpolated table value.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::TableEos;
use super::index::AxisIndex;

/// Relative distance below (above) the lowest (highest) energy of an isochore that is
/// taken as rounding of the interpolation, not counted as a clamp.
const ROUNDING: f64 = 8.0 * f64::EPSILON;

/// Result of [`TableEos::state`]: pressure (Pa), floored sound speed (m/s), temperature (K).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableState {
    pub p: f64,
    pub c: f64,
    pub t: f64,
}

/// The (ρ, T) cell of a previous lookup, for [`TableEos::state_with_hint`]. Any value is
/// safe (a wrong or stale hint only costs the full search).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TableHint {
    pub k: u32,
    pub j: u32,
}

/// Clamp counts by kind (see the module documentation for what each one means).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClampCounts {
    pub rho_low: u64,
    pub rho_high: u64,
    pub e_low: u64,
    pub e_high: u64,
}

impl ClampCounts {
    pub fn total(&self) -> u64 {
        self.rho_low + self.rho_high + self.e_low + self.e_high
    }
}

impl fmt::Display for ClampCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "rho_low {}, rho_high {}, e_low {}, e_high {}", self.rho_low, self.rho_high, self.e_low, self.e_high)
    }
}

/// Counters in their own cache line, so counting does not slow the read-only table.
#[repr(align(64))]
#[derive(Debug, Default)]
pub(super) struct ClampCounters {
    rho_low: AtomicU64,
    rho_high: AtomicU64,
    e_low: AtomicU64,
    e_high: AtomicU64,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Clamp {
    None,
    Low,
    High,
}

impl TableEos {
    /// Clamp counts so far (all clones share them; a fresh load has its own).
    pub fn clamps(&self) -> ClampCounts {
        let c = &self.counters;
        ClampCounts {
            rho_low: c.rho_low.load(Ordering::Relaxed),
            rho_high: c.rho_high.load(Ordering::Relaxed),
            e_low: c.e_low.load(Ordering::Relaxed),
            e_high: c.e_high.load(Ordering::Relaxed),
        }
    }

    pub fn reset_clamps(&self) {
        let c = &self.counters;
        for a in [&c.rho_low, &c.rho_high, &c.e_low, &c.e_high] {
            a.store(0, Ordering::Relaxed);
        }
    }

    #[inline]
    pub(super) fn count_rho(&self, c: Clamp) {
        match c {
            Clamp::None => {}
            Clamp::Low => {
                self.counters.rho_low.fetch_add(1, Ordering::Relaxed);
            }
            Clamp::High => {
                self.counters.rho_high.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    #[inline]
    pub(super) fn count_e(&self, c: Clamp) {
        match c {
            Clamp::None => {}
            Clamp::Low => {
                self.counters.e_low.fetch_add(1, Ordering::Relaxed);
            }
            Clamp::High => {
                self.counters.e_high.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    /// The same table (shared, not copied) with clamp counters of its own, starting at
    /// zero; clones of the result share those.
    pub fn with_fresh_clamps(&self) -> Self {
        Self { inner: Arc::clone(&self.inner), counters: Arc::default(), c_min: self.c_min }
    }

    /// Whether `self` and `other` count into the same clamp counters (clones of one
    /// load), so that a sum over several handles counts each set once.
    pub fn shares_clamps_with(&self, other: &TableEos) -> bool {
        Arc::ptr_eq(&self.counters, &other.counters)
    }

    /// Cell and weight in a strictly increasing grid, clamped to its ends; the cell from
    /// the axis' precomputed index (the cell a binary search finds, see `index`).
    #[inline(always)]
    fn locate(grid: &[f64], index: &AxisIndex, x: f64) -> (usize, f64, Clamp) {
        let n = grid.len();
        if x < grid[0] {
            return (0, 0.0, Clamp::Low);
        }
        if x > grid[n - 1] {
            return (n - 2, 1.0, Clamp::High);
        }
        let k = index.cell(grid, x);
        let w = if x == grid[k + 1] { 1.0 } else { (x - grid[k]) / (grid[k + 1] - grid[k]) };
        (k, w, Clamp::None)
    }

    /// [`Self::locate`] on the density axis.
    #[inline(always)]
    pub(super) fn locate_rho(&self, rho: f64) -> (usize, f64, Clamp) {
        Self::locate(&self.inner.data.rho, &self.inner.rho_index, rho)
    }

    /// [`Self::locate`] on the temperature axis.
    #[inline(always)]
    pub(super) fn locate_temp(&self, t: f64) -> (usize, f64, Clamp) {
        Self::locate(&self.inner.data.temp, &self.inner.temp_index, t)
    }

    /// Energy of the isochore interpolated at weight `w` in ρ interval `k`, T node `j`.
    #[inline(always)]
    fn row_e(&self, k: usize, w: f64, j: usize) -> f64 {
        let nr = self.inner.data.rho.len();
        let n = &self.inner.nodes;
        (1.0 - w) * n[j * nr + k].e + w * n[j * nr + k + 1].e
    }

    /// T cell `j` and weight `w_T` where the interpolated isochore (k, w) reaches `e`
    /// (highest-T crossing), with the clamp kind.
    #[inline]
    fn find_t(&self, k: usize, w: f64, e: f64) -> (usize, f64, Clamp) {
        let nt = self.inner.data.temp.len();
        let e_top = self.row_e(k, w, nt - 1);
        if e > e_top {
            // within rounding of the top energy: the top node, not a clamp
            let c = if e - e_top > ROUNDING * e_top.abs() { Clamp::High } else { Clamp::None };
            return (nt - 2, 1.0, c);
        }
        let jm = self.inner.mono_from[k] as usize;
        let e_m = self.row_e(k, w, jm);
        if e >= e_m {
            if jm >= nt - 1 {
                // e == e_top with jm = nt - 1
                return (nt - 2, 1.0, Clamp::None);
            }
            // Branch-free bisection (fixed trip count for a given jm): the last j in
            // [jm, nt - 2] with E(j) <= e; E(jm) <= e <= E(nt - 1) holds.
            let mut lo = jm;
            let mut size = nt - 1 - jm;
            while size > 1 {
                let half = size / 2;
                let mid = lo + half;
                lo = if self.row_e(k, w, mid) <= e { mid } else { lo };
                size -= half;
            }
            return self.on_monotone_cell(k, w, lo, e);
        }
        // Non-monotone lower part: scan downwards for the highest cell containing e.
        let mut best_j = jm;
        let mut best_e = e_m;
        let mut b = e_m;
        for j in (0..jm).rev() {
            let a = self.row_e(k, w, j);
            if (a <= e && e <= b) || (b <= e && e <= a) {
                let wt = if a != b { ((e - a) / (b - a)).clamp(0.0, 1.0) } else { 1.0 };
                return (j, wt, Clamp::None);
            }
            if a < best_e {
                best_e = a;
                best_j = j;
            }
            b = a;
        }
        // within rounding of the lowest energy (e.g. on a flat segment): not a clamp
        let c = if best_e - e > ROUNDING * best_e.abs().max(e_m.abs()) { Clamp::Low } else { Clamp::None };
        if best_j >= nt - 1 { (nt - 2, 1.0, c) } else { (best_j, 0.0, c) }
    }

    /// [`Self::find_t`], walking from T cell `j0` (a previous lookup's) instead of
    /// bisecting when `e` lies on the monotone upper part of the isochore. There the
    /// interpolated E(j) does not decrease (a sum of non-negative multiples of two
    /// increasing rows), so the cell, the last j in [j_m, n_T − 2] with E(j) ≤ e, is
    /// the same whichever way it is found, and so is its weight.
    #[inline]
    fn find_t_from(&self, k: usize, w: f64, e: f64, j0: usize) -> (usize, f64, Clamp) {
        let nt = self.inner.data.temp.len();
        let jm = self.inner.mono_from[k] as usize;
        if jm + 1 < nt && self.row_e(k, w, jm) <= e && e <= self.row_e(k, w, nt - 1) {
            let mut j = j0.clamp(jm, nt - 2);
            while j > jm && self.row_e(k, w, j) > e {
                j -= 1;
            }
            while j + 2 < nt && self.row_e(k, w, j + 1) <= e {
                j += 1;
            }
            return self.on_monotone_cell(k, w, j, e);
        }
        self.find_t(k, w, e)
    }

    /// T cell `j` of the monotone part of the isochore (k, w) that holds `e`, with its
    /// weight (the cell's upper node where the isochore is flat over it).
    #[inline(always)]
    fn on_monotone_cell(&self, k: usize, w: f64, j: usize, e: f64) -> (usize, f64, Clamp) {
        let (a, b) = (self.row_e(k, w, j), self.row_e(k, w, j + 1));
        let wt = if b > a { ((e - a) / (b - a)).clamp(0.0, 1.0) } else { 1.0 };
        (j, wt, Clamp::None)
    }

    #[inline(always)]
    pub(super) fn bilinear(&self, k: usize, w: f64, j: usize, wt: f64) -> (f64, f64, f64) {
        let nr = self.inner.data.rho.len();
        let n = &self.inner.nodes;
        let (a, b, c, d) = (n[j * nr + k], n[j * nr + k + 1], n[(j + 1) * nr + k], n[(j + 1) * nr + k + 1]);
        let (w0, t0) = (1.0 - w, 1.0 - wt);
        let lo = |x: f64, y: f64| w0 * x + w * y;
        let e = t0 * lo(a.e, b.e) + wt * lo(c.e, d.e);
        let p = t0 * lo(a.p, b.p) + wt * lo(c.p, d.p);
        let cs = t0 * lo(a.c, b.c) + wt * lo(c.c, d.c);
        (p, e, cs)
    }

    #[inline(always)]
    pub(super) fn temp_at(&self, j: usize, wt: f64) -> f64 {
        let t = &self.inner.data.temp;
        (1.0 - wt) * t[j] + wt * t[j + 1]
    }

    /// Pressure (Pa), specific internal energy (J/kg) and sound speed (m/s, not floored)
    /// at (ρ, T), bilinear; exact at nodes. Out-of-grid ρ and T are clamped and counted.
    pub fn state_rt(&self, rho: f64, t: f64) -> (f64, f64, f64) {
        if rho.is_nan() || t.is_nan() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        let (k, w, cr) = self.locate_rho(rho);
        let (j, wt, ct) = self.locate_temp(t);
        self.count_rho(cr);
        self.count_e(ct);
        self.bilinear(k, w, j, wt)
    }

    /// Pressure, floored sound speed and temperature at (ρ, e), inverting T once.
    #[inline]
    pub fn state(&self, rho: f64, e: f64) -> TableState {
        if rho.is_nan() || e.is_nan() {
            return TableState { p: f64::NAN, c: f64::NAN, t: f64::NAN };
        }
        let (k, w, cr) = self.locate_rho(rho);
        let (j, wt, ce) = self.find_t(k, w, e);
        self.count_rho(cr);
        self.count_e(ce);
        let (p, _, c) = self.bilinear(k, w, j, wt);
        TableState { p, c: if c > self.c_min { c } else { self.c_min }, t: self.temp_at(j, wt) }
    }

    /// As [`TableEos::state`], starting from the cell of the previous lookup kept in
    /// `hint` (e.g. one hint per grid row in a kernel). The hint is only used when it
    /// provably is the cell the searches would find (ρ_k ≤ ρ < ρ_{k+1}, and e in
    /// [E_j, E_{j+1}) on the monotone part of the isochore), so the result is bit for bit
    /// that of `state`; otherwise the full search runs and the hint is updated.
    #[inline]
    pub fn state_with_hint(&self, rho: f64, e: f64, hint: &mut TableHint) -> TableState {
        let d = &self.inner.data;
        let (k, j) = (hint.k as usize, hint.j as usize);
        let (nr, nt) = (d.rho.len(), d.temp.len());
        if k + 1 < nr && j + 1 < nt {
            let (r0, r1) = (d.rho[k], d.rho[k + 1]);
            let inside_rho = r0 <= rho && (rho < r1 || (k + 2 == nr && rho == r1));
            if inside_rho && j >= self.inner.mono_from[k] as usize {
                let w = if rho == r1 { 1.0 } else { (rho - r0) / (r1 - r0) };
                let a = self.row_e(k, w, j);
                let b = self.row_e(k, w, j + 1);
                if a <= e && (e < b || (j + 2 == nt && e == b)) && b > a {
                    let wt = ((e - a) / (b - a)).clamp(0.0, 1.0);
                    let (p, _, c) = self.bilinear(k, w, j, wt);
                    return TableState { p, c: if c > self.c_min { c } else { self.c_min }, t: self.temp_at(j, wt) };
                }
            }
        }
        if rho.is_nan() || e.is_nan() {
            return TableState { p: f64::NAN, c: f64::NAN, t: f64::NAN };
        }
        let (k, w, cr) = self.locate_rho(rho);
        let (j, wt, ce) = self.find_t_from(k, w, e, hint.j as usize);
        self.count_rho(cr);
        self.count_e(ce);
        *hint = TableHint { k: k as u32, j: j as u32 };
        let (p, _, c) = self.bilinear(k, w, j, wt);
        TableState { p, c: if c > self.c_min { c } else { self.c_min }, t: self.temp_at(j, wt) }
    }

    /// Temperature (K) at (ρ, e): see the module documentation for the inversion rule.
    pub fn temperature(&self, rho: f64, e: f64) -> f64 {
        self.state(rho, e).t
    }

    /// Pressure (Pa) and floored sound speed (m/s) at (ρ, e).
    pub fn pressure_sound(&self, rho: f64, e: f64) -> (f64, f64) {
        let s = self.state(rho, e);
        (s.p, s.c)
    }

    /// Temperature at which the isochore through `rho` has pressure `p` (highest-T
    /// crossing; clamps as for energies), uncounted.
    pub(super) fn t_from_pressure(&self, k: usize, w: f64, p: f64) -> (usize, f64, Clamp) {
        let nr = self.inner.data.rho.len();
        let nt = self.inner.data.temp.len();
        let n = &self.inner.nodes;
        let row_p = |j: usize| (1.0 - w) * n[j * nr + k].p + w * n[j * nr + k + 1].p;
        let mut b = row_p(nt - 1);
        if p > b {
            // above the top unless a lower node is higher still (then search it)
            let max = (0..nt).map(row_p).fold(f64::NEG_INFINITY, f64::max);
            if p > max {
                return (nt - 2, 1.0, Clamp::High);
            }
        }
        let (mut best_j, mut best_p) = (nt - 1, b);
        for j in (0..nt - 1).rev() {
            let a = row_p(j);
            if (a <= p && p <= b) || (b <= p && p <= a) {
                let wt = if a != b { ((p - a) / (b - a)).clamp(0.0, 1.0) } else { 1.0 };
                return (j, wt, Clamp::None);
            }
            if a < best_p {
                best_p = a;
                best_j = j;
            }
            b = a;
        }
        if best_j >= nt - 1 { (nt - 2, 1.0, Clamp::Low) } else { (best_j, 0.0, Clamp::Low) }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_tables::{synthetic, synthetic_on};
    use super::super::{EquationOfState, TableData};
    use super::*;

    #[test]
    fn nodes_exact_and_inversion_consistent() {
        let d = synthetic(12, 9);
        let t = TableEos::new(d.clone(), "syn").unwrap();
        for j in 0..d.temp.len() {
            for k in 0..d.rho.len() {
                let i = d.index(j, k);
                let (p, e, c) = t.state_rt(d.rho[k], d.temp[j]);
                assert_eq!((p, e, c), (d.p[i], d.e[i], d.cs[i]));
                assert_eq!(t.temperature(d.rho[k], d.e[i]), d.temp[j]);
            }
        }
        for i in 0..200 {
            let r = 1000.0 + 2800.0 * ((i as f64 * 0.618).fract());
            let tt = 100.0 + 700.0 * ((i as f64 * 0.377).fract());
            let (_, e, _) = t.state_rt(r, tt);
            let t2 = t.temperature(r, e);
            assert!((t2 - tt).abs() <= 1e-9 * tt, "{r} {tt} {t2}");
            let (_, e2, _) = t.state_rt(r, t2);
            assert!((e2 - e).abs() <= 1e-12 * e.abs());
        }
        assert_eq!(t.clamps().total(), 0);
    }

    #[test]
    fn clamps_counted_and_reset() {
        let t = TableEos::new(synthetic(5, 5), "syn").unwrap();
        let c2 = t.clone();
        let _ = t.state(1.0, 4.5e5);
        let _ = c2.state(1e9, 2e5);
        let _ = t.state(2000.0, -1e30);
        let _ = t.state(2000.0, 1e30);
        let _ = t.state_rt(2000.0, 1e9);
        assert_eq!(t.clamps(), ClampCounts { rho_low: 1, rho_high: 1, e_low: 1, e_high: 2 });
        t.reset_clamps();
        assert_eq!(c2.clamps().total(), 0);
        let s = t.state(2000.0, -1e30);
        assert_eq!(s.t, 100.0);
    }

    #[test]
    fn fresh_clamps_share_the_table_not_the_counters() {
        let t = TableEos::new(synthetic(5, 5), "syn").unwrap().with_sound_floor(7.0);
        let _ = t.state(1.0, 4.5e5);
        let f = t.with_fresh_clamps();
        assert!(std::ptr::eq(t.data(), f.data()) && f.sound_floor() == 7.0);
        assert!(!f.shares_clamps_with(&t) && f.clone().shares_clamps_with(&f));
        assert_eq!(f.clamps().total(), 0);
        let _ = f.clone().state(1e9, 2e5);
        assert_eq!(f.clamps(), ClampCounts { rho_high: 1, ..ClampCounts::default() });
        assert_eq!(t.clamps(), ClampCounts { rho_low: 1, ..ClampCounts::default() });
    }

    #[test]
    fn non_monotone_rows_use_highest_crossing() {
        let mut d = synthetic(4, 8);
        let nr = d.rho.len();
        // dip on every isochore between T nodes 1 and 2 (E(2) < E(1))
        for k in 0..nr {
            d.e[2 * nr + k] = d.e[nr + k] - 10_000.0;
        }
        let t = TableEos::new(d.clone(), "dip").unwrap();
        assert_eq!(t.energy_defects().len(), nr);
        let k = 1;
        let e = 0.5 * (d.e[nr + k] + d.e[2 * nr + k]); // inside the dip's range
        let temp = t.temperature(d.rho[k], e);
        assert!(temp > d.temp[2], "{temp}");
        let (_, e2, _) = t.state_rt(d.rho[k], temp);
        assert!((e2 - e).abs() < 1e-9 * e.abs());
        // below everything: T of the lowest energy
        let lowest = t.temperature(d.rho[k], -1e12);
        assert_eq!(lowest, d.temp[0]);
        // energy_from_pressure inverts pressure
        let p = 0.5 * (d.p[3 * nr + k] + d.p[4 * nr + k]);
        let e3 = t.energy_from_pressure(d.rho[k], p);
        assert!((t.pressure_sound(d.rho[k], e3).0 - p).abs() < 1e-9 * p.abs());
    }

    #[test]
    fn any_hint_gives_the_searched_state_to_the_bit() {
        // A dip on every isochore (E(2) < E(1)) and a zero node in front of both axes,
        // so that walks from a hint meet the non-monotone part and the index's edge.
        let mut d = synthetic_with_zero_nodes(14, 12);
        let nr = d.rho.len();
        for k in 0..nr {
            d.e[3 * nr + k] = d.e[2 * nr + k] - 10_000.0;
        }
        let t = TableEos::new(d.clone(), "dip").unwrap();
        let (nt, top) = (d.temp.len(), d.rho[nr - 1]);
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..50_000 {
            let rho = 1.1 * top * next();
            let temp = d.temp[nt - 1] * 1.05 * next();
            let (_, e, _) = t.state_rt(rho, temp);
            let e = if next() < 0.05 { e * (1.0 + 1e-15) } else { e };
            let expected = t.state(rho, e);
            let mut hint = TableHint { k: (next() * (nr + 2) as f64) as u32, j: (next() * (nt + 2) as f64) as u32 };
            let got = t.state_with_hint(rho, e, &mut hint);
            assert!(got == expected || (got.p.is_nan() && expected.p.is_nan()), "rho {rho} e {e}: {got:?} vs {expected:?}");
            // and once more from the hint the lookup left
            assert_eq!(t.state_with_hint(rho, e, &mut hint), got);
        }
    }

    /// `synthetic` with a ρ = 0 and a T = 0 node in front.
    fn synthetic_with_zero_nodes(nr: usize, nt: usize) -> TableData {
        let d = synthetic(nr, nt);
        let rho: Vec<f64> = std::iter::once(0.0).chain(d.rho.iter().copied()).collect();
        let temp: Vec<f64> = std::iter::once(0.0).chain(d.temp.iter().copied()).collect();
        synthetic_on(rho, temp)
    }

    #[test]
    fn zero_first_nodes_are_ordinary_nodes() {
        let (plain, zero) = (synthetic(6, 5), synthetic_with_zero_nodes(6, 5));
        let a = TableEos::new(plain.clone(), "plain").unwrap();
        let b = TableEos::new(zero.clone(), "zero").unwrap();
        // Above the first positive nodes both tables use the same cells: identical bits.
        for i in 0..300 {
            let r = plain.rho[0] + (plain.rho[5] - plain.rho[0]) * ((i as f64 * 0.618).fract());
            let t = plain.temp[0] + (plain.temp[4] - plain.temp[0]) * ((i as f64 * 0.377).fract());
            assert_eq!(a.state_rt(r, t), b.state_rt(r, t), "rho {r}, T {t}");
            let e = a.state_rt(r, t).1;
            assert_eq!(a.state(r, e), b.state(r, e), "rho {r}, e {e}");
        }
        assert_eq!(b.clamps().total(), 0);
        // Between 0 and the first positive node: linear towards the zero node, no clamp.
        let (r1, t1) = (plain.rho[0], plain.temp[0]);
        let (p_mid, e_mid, _) = b.state_rt(0.5 * r1, 0.5 * t1);
        let at = |r: f64, t: f64| (4e6 * (r - 2000.0) + 0.5 * r * 1000.0 * t, 1000.0 * t + 0.3 * (r - 2000.0).powi(2));
        let corners = [at(0.0, 0.0), at(r1, 0.0), at(0.0, t1), at(r1, t1)];
        let avg = |f: fn(&(f64, f64)) -> f64| corners.iter().map(f).sum::<f64>() / 4.0;
        assert!((p_mid - avg(|c| c.0)).abs() <= 1e-12 * p_mid.abs());
        assert!((e_mid - avg(|c| c.1)).abs() <= 1e-12 * e_mid.abs());
        assert_eq!(b.state_rt(0.0, 0.0), (zero.p[0], zero.e[0], zero.cs[0]));
        assert_eq!(b.clamps().total(), 0);
        assert_eq!(a.state_rt(0.5 * r1, t1).0, a.state_rt(r1, t1).0);
        assert_eq!(a.clamps().rho_low, 1);
        assert!(b.info().contains("rho  0.000000e0"), "{}", b.info());
    }
}
