//! Stages `window` and `activity`: a cycle skips the cells where nothing can
//! change (`numerics.skip_quiescent`, docs/physics.md §1.9), with results identical
//! to the bit to an update of the whole grid.
//!
//! A cell is *quiet* when none of its carried state (ρ, e, per material f, ρ, e, α,
//! ε_v, the stress, damage and plastic strain) changed in the last cycle, bit for
//! bit, and its corner nodes are at rest. What a cycle does to a cell depends only on
//! the state within the cycle's stencil reach of it, so a quiet cell farther than
//! that reach from every cell that is not quiet stays as it is; and since its nodes
//! are at rest every flux and force through it is zero whatever the step, so it
//! stays so the next cycle too. The cycle therefore updates only the box `exact`:
//! the cells that are not quiet, widened by [`REACH`] (clipped to the domain, the
//! whole axis along a periodic one).
//!
//! The loops of the cycle run over `cells`, `exact` widened by a further [`RING`].
//! The ring's cells read, at the ring's outer edge, derived fields (pressures,
//! fluxes, interface planes) left there by an earlier cycle, not this one's; an error
//! from there moves inward by at most a stencil per stage, so the ring, deeper than
//! the whole cycle's reach, keeps it out of `exact`. The ring's carried state is
//! then put back as it was when the cycle began (stage `activity`): those cells are
//! quiet, so that is what an update of the whole grid leaves there.

use crate::grid::{Cells, Grid, Window};

/// Cells by which a quiet cell must be away from one that is not, to be sure to stay
/// quiet this cycle: more than the cycle's stencils reach along an axis, added over
/// its stages (±1 cell or node for most, ±3 for a remap sweep along its direction:
/// about twenty). The busy box of the shipped scenes grows by under half a cell per
/// cycle; `tests/quiescent.rs` fails with no margin at all.
pub const REACH: isize = 32;

/// Depth of the ring around `exact` that the cycle also computes, to hold off what
/// its outer edge reads from earlier cycles (see the module docs).
pub const RING: isize = 32;

/// What the stages `window` and `activity` hand from one cycle to the next.
#[derive(Default)]
pub struct Activity {
    /// The window of the next cycle; None: the whole grid (the first cycle, or after
    /// anything changed the state from outside the cycle).
    next: Option<Window>,
    /// The window of the cycle running, None: the whole grid.
    current: Option<Window>,
    /// The one-level carried fields (stress, damage, plastic strain) as the cycle
    /// began, over its window (whole padded arrays, so that indices are those of the
    /// fields); the two-level ones are in level 1 after the swap.
    snapshot: Vec<Vec<f64>>,
    /// Cell-updates the cycles so far computed (window cells, ring included), and
    /// those a whole-grid update would have.
    computed: u64,
    offered: u64,
}

impl Activity {
    /// The window of the cycle running (None: the whole grid).
    pub fn current(&self) -> Option<Window> {
        self.current
    }

    /// The share of cell-updates skipped so far (0 to 1).
    pub fn skipped_share(&self) -> f64 {
        if self.offered == 0 { 0.0 } else { 1.0 - self.computed as f64 / self.offered as f64 }
    }

    /// Forgets what was learnt: the next cycle updates the whole grid.
    pub fn reset(&mut self) {
        self.next = None;
    }
}

/// The part of the padded arrays a window covers: its cells and the nodes around
/// them, as inclusive ranges.
fn covered(g: &Grid, w: Option<Window>) -> Cells {
    match w {
        None => ((0, g.nx as isize), (0, g.ny as isize)),
        Some(w) if w.is_empty() => ((0, -1), (0, -1)),
        Some(w) => {
            let ((i0, i1), (j0, j1)) = w.cells;
            ((i0, i1 + 1), (j0, j1 + 1))
        }
    }
}

/// Copies `from` into `to` over the inclusive box `(ir, jr)` of the padded layout.
fn copy_box(g: &Grid, from: &[f64], to: &mut [f64], (ir, jr): Cells) {
    if ir.1 < ir.0 || jr.1 < jr.0 {
        return;
    }
    let n = (ir.1 - ir.0 + 1) as usize;
    for j in jr.0..=jr.1 {
        let s = g.idx(ir.0, j);
        to[s..s + n].copy_from_slice(&from[s..s + n]);
    }
}

/// Widens the span of changed indices of a row to hold `k`.
fn widen(span: &mut Option<(usize, usize)>, k: Option<usize>) {
    if let Some(k) = k {
        *span = Some(span.map_or((k, k), |(a, b)| (a.min(k), b.max(k))));
    }
}

/// The indices of a row of `n` that lie outside `span`: `0..left` and `right..n`
/// (the whole row when there is no span yet, scanned from both ends).
fn outside(span: Option<(usize, usize)>, n: usize) -> (usize, usize) {
    span.map_or((n, 0), |(a, b)| (a, b + 1))
}

/// The parts of the box `all` outside the box `inner` (which it contains): the rows
/// below and above `inner`, and the two side strips along its rows.
fn ring(all: Cells, inner: Cells) -> [Cells; 4] {
    let ((a0, a1), (b0, b1)) = all;
    let ((i0, i1), (j0, j1)) = inner;
    if i1 < i0 || j1 < j0 {
        let none = ((0, -1), (0, -1));
        return [all, none, none, none];
    }
    [((a0, a1), (b0, j0 - 1)), ((a0, a1), (j1 + 1, b1)), ((a0, i0 - 1), (j0, j1)), ((i1 + 1, a1), (j0, j1))]
}

/// The window around the cells `busy` (inclusive box; None: no cell is busy) on a
/// grid whose axes are periodic as `periodic` says.
fn window_around(g: &Grid, busy: Option<Cells>, periodic: [bool; 2]) -> Option<Window> {
    let n = [g.nx as isize, g.ny as isize];
    let Some(busy) = busy else {
        let empty = ((0, -1), (0, -1));
        return Some(Window { cells: empty, exact: empty });
    };
    let widen = |(lo, hi): (isize, isize), by: isize, axis: usize| {
        if periodic[axis] { (0, n[axis] - 1) } else { ((lo - by).max(0), (hi + by).min(n[axis] - 1)) }
    };
    let exact = (widen(busy.0, REACH, 0), widen(busy.1, REACH, 1));
    let cells = (widen(busy.0, REACH + RING, 0), widen(busy.1, REACH + RING, 1));
    if cells == ((0, n[0] - 1), (0, n[1] - 1)) {
        return None;
    }
    Some(Window { cells, exact })
}

/// A carried field: its live values and, if it has two levels, the other one (the
/// values the cycle began with, once stage `reset_field` has swapped them).
type Carried<'a> = (&'a mut Vec<f64>, Option<&'a Vec<f64>>);

impl super::Solver {
    /// The carried fields of the state, cell and node ones alike, each with its
    /// level 1 where it has one; the one-level ones (stress, damage, plastic strain)
    /// last.
    fn carried_fields(&mut self) -> Vec<Carried<'_>> {
        let s = &mut self.state;
        let mut out: Vec<Carried<'_>> =
            vec![(&mut s.density0, Some(&s.density1)), (&mut s.energy0, Some(&s.energy1)), (&mut s.xvel0, Some(&s.xvel1)), (&mut s.yvel0, Some(&s.yvel1))];
        if let Some(m) = self.materials.as_mut() {
            for (a, b) in [(&mut m.vf0, &m.vf1), (&mut m.rho0, &m.rho1), (&mut m.e0, &m.e1), (&mut m.alpha0, &m.alpha1), (&mut m.epsv0, &m.epsv1)] {
                out.extend(a.iter_mut().zip(b.iter()).filter(|(a, _)| !a.is_empty()).map(|(a, b)| (a, Some(b))));
            }
            if !m.cell_strain0.is_empty() {
                out.push((&mut m.cell_strain0, Some(&m.cell_strain1)));
            }
            if let Some(t) = m.stress.as_mut() {
                out.extend(t.fields_mut().into_iter().map(|f| (f, None)));
            }
        }
        out
    }

    /// Stage `window`. Reads the carried state. Chooses the cells this cycle
    /// updates (from what the last one found moving) and keeps the one-level carried
    /// fields there as they are, for stage `activity` (the two-level ones keep
    /// themselves: level 1 holds them after the swap).
    pub(super) fn stage_window(&mut self) {
        let mut act = self.activity.take().unwrap_or_default();
        act.current = act.next;
        let g = self.state.grid.clone();
        let region = covered(&g, act.current);
        let one_level: Vec<&mut Vec<f64>> = self.carried_fields().into_iter().filter(|(_, other)| other.is_none()).map(|(f, _)| f).collect();
        act.snapshot.resize_with(one_level.len(), Vec::new);
        for (keep, field) in act.snapshot.iter_mut().zip(one_level) {
            keep.resize(field.len(), 0.0);
            copy_box(&g, field, keep, region);
        }
        self.state.grid.window = act.current;
        act.offered += g.cells() as u64;
        act.computed += match act.current {
            None => g.cells() as u64,
            Some(w) if w.is_empty() => 0,
            Some(w) => ((w.cells.0.1 - w.cells.0.0 + 1) * (w.cells.1.1 - w.cells.1.0 + 1)) as u64,
        };
        self.void_inserted.clear();
        self.activity = Some(act);
    }

    /// Stage `activity`. Reads the carried state, level 1 and the copy stage `window`
    /// kept. Puts the ring back as it was; finds the cells of the exact part that
    /// changed (or failed in tension: void insertion changes level 0 in place) or
    /// whose nodes move, and from them the next cycle's window.
    pub(super) fn stage_activity(&mut self) {
        let mut act = self.activity.take().expect("stage window runs first");
        let g = self.state.grid.clone();
        let current = act.current;
        let exact = covered(&g, current.map(|w| Window { cells: w.exact, exact: w.exact }));
        // Level 1 is the level 0 the cycle began with, but for the cells where void
        // insertion changed it in place: their values before go back into it.
        if let Some(m) = self.materials.as_mut() {
            for &(n, k, vf, rho) in &self.void_inserted {
                (m.vf1[n][k], m.rho1[n][k]) = (vf, rho);
            }
        }
        let mut busy: Option<Cells> = None;
        let mut mark = |(i0, i1): (isize, isize), j: isize| {
            // Index (i, j) of a node is a corner of cells (i − 1 … i, j − 1 … j).
            let (i0, i1, j0, j1) = ((i0 - 1).max(0), i1.min(g.nx as isize - 1), (j - 1).max(0), j.min(g.ny as isize - 1));
            busy = Some(match busy {
                None => ((i0, i1), (j0, j1)),
                Some(((a, b), (c, d))) => ((a.min(i0), b.max(i1)), (c.min(j0), d.max(j1))),
            });
        };
        let periodic = [self.bc.x_low == crate::config::BoundaryKind::Periodic, self.bc.y_low == crate::config::BoundaryKind::Periodic];
        let snapshot = &act.snapshot;
        let mut kept = snapshot.iter();
        let mut fields: Vec<(&mut Vec<f64>, &Vec<f64>)> =
            self.carried_fields().into_iter().map(|(f, other)| (f, other.unwrap_or_else(|| kept.next().expect("a kept copy per one-level field")))).collect();
        if let Some(w) = current {
            for (field, old) in fields.iter_mut() {
                for part in ring(covered(&g, Some(w)), exact) {
                    copy_box(&g, old, field, part);
                }
            }
        }
        let (ir, jr) = exact;
        let n = (ir.1 - ir.0 + 1).max(0) as usize;
        for j in jr.0..=jr.1 {
            let s = g.idx(ir.0, j);
            let mut span: Option<(usize, usize)> = None;
            for (n_field, (field, keep)) in fields.iter().enumerate() {
                let (old, new) = (&keep[s..s + n], &field[s..s + n]);
                // Only what lies outside the span found so far can widen it.
                let differs = |k: &usize| old[*k].to_bits() != new[*k].to_bits();
                let (left, right) = outside(span, n);
                let first = (0..left).find(differs);
                // With no span yet, a row without a change from the left has none at all.
                let last = if span.is_none() && first.is_none() { None } else { (right..n).rev().find(differs) };
                widen(&mut span, first);
                widen(&mut span, last);
                if n_field == 2 || n_field == 3 {
                    // Node velocities: at rest means zero.
                    let moving = |k: &usize| new[*k] != 0.0;
                    let (left, right) = outside(span, n);
                    let first = (0..left).find(moving);
                    let last = if span.is_none() && first.is_none() { None } else { (right..n).rev().find(moving) };
                    widen(&mut span, first);
                    widen(&mut span, last);
                }
            }
            if let Some((a, b)) = span {
                mark((ir.0 + a as isize, ir.0 + b as isize), j);
            }
        }
        act.next = window_around(&g, busy, periodic);
        self.activity = Some(act);
    }

    /// The share of cell-updates the cycles so far skipped as quiet (0 without
    /// `skip_quiescent`).
    pub fn skipped_share(&self) -> f64 {
        self.activity.as_ref().map_or(0.0, Activity::skipped_share)
    }

    /// The exact part of the running cycle's window (None: the whole grid).
    pub(super) fn exact_window(&self) -> Option<Cells> {
        self.activity.as_ref().and_then(Activity::current).map(|w| w.exact)
    }
}
