//! Row-parallel loops shared by the stages. Each writes padded arrays over an
//! inclusive (i, j) range; rows go to rayon, so every value is computed by exactly
//! one thread and results do not depend on the thread count. The hot stages use
//! [`par_rows`] directly and read their stencils as row windows; the `par_fill`
//! family wraps it for per-point closures.

use crate::grid::{GHOST, Grid};
use rayon::prelude::*;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Most phases (materials plus void) a scene may have.
pub const MAX_PHASES: usize = 8;

/// Inclusive index range.
pub type Span = (isize, isize);

const G: isize = GHOST as isize;

/// One row's stretch of an `ir × jr` range: the padded index of its first point,
/// its length and its row. A kernel reads its stencil as windows of the inputs
/// ([`Row::at`]), all of length `n`, so the compiler drops the bounds checks and
/// can vectorise the loop over the row.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub start: usize,
    pub n: usize,
    pub j: isize,
    pub i0: isize,
}

impl Row {
    /// The row's window of `a`, shifted by the stencil offset `off` (±1 along x,
    /// ±stride along y).
    #[inline(always)]
    pub fn at<'a>(&self, a: &'a [f64], off: isize) -> &'a [f64] {
        &a[(self.start as isize + off) as usize..][..self.n]
    }

    /// Windows of the four cells around each face of a row of faces along the sweep
    /// offset `d` (`w_m2, w_m1 | w_0, w_1`), for [`super::advec_cell::upwind_cells`].
    #[inline(always)]
    pub fn face_stencil<'a>(&self, a: &'a [f64], d: isize) -> [&'a [f64]; 4] {
        [self.at(a, -2 * d), self.at(a, -d), self.at(a, 0), self.at(a, d)]
    }

    /// The row's windows of every material's array `a[m]`, shifted by `off`; entries
    /// past the material count are empty. `a` has at most [`MAX_PHASES`] entries.
    #[inline(always)]
    pub fn at_each<'a>(&self, a: &'a [Vec<f64>], off: isize) -> [&'a [f64]; MAX_PHASES] {
        let mut w: [&[f64]; MAX_PHASES] = [&[]; MAX_PHASES];
        for (w, v) in w.iter_mut().zip(a) {
            *w = self.at(v, off);
        }
        w
    }

    /// Windows of the four nodes of each cell of a row of cells: (ll, lr, ul, ur);
    /// `s` is the row stride.
    #[inline(always)]
    pub fn cell_corners<'a>(&self, a: &'a [f64], s: isize) -> [&'a [f64]; 4] {
        [self.at(a, 0), self.at(a, 1), self.at(a, s), self.at(a, s + 1)]
    }

    /// Windows of the four cells around each node of a row of nodes: (sw, se, nw, ne).
    #[inline(always)]
    pub fn node_cells<'a>(&self, a: &'a [f64], s: isize) -> [&'a [f64]; 4] {
        [self.at(a, -s - 1), self.at(a, -s), self.at(a, -1), self.at(a, 0)]
    }
}

/// `if take_a { a } else { b }`, as a bit mask. For a plain `if` between two loaded
/// values LLVM selects the address instead and then loads each vector lane on its
/// own; the mask keeps both loads whole and selects with one vector blend. The
/// result is the same value, bit for bit.
#[inline(always)]
pub fn pick(take_a: bool, a: f64, b: f64) -> f64 {
    let mask = u64::from(take_a).wrapping_neg();
    f64::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

/// Value `c` of four windows (as returned by [`Row::cell_corners`]).
#[inline(always)]
pub fn at4(w: &[&[f64]; 4], c: usize) -> [f64; 4] {
    [w[0][c], w[1][c], w[2][c], w[3][c]]
}

/// The outputs' base pointers, shared with the row tasks.
struct RowPtrs<const N: usize>([*mut f64; N]);
// SAFETY: every task writes only its own row's window (see `par_rows`).
unsafe impl<const N: usize> Sync for RowPtrs<N> {}

/// Runs `f(row, windows)` for every row of `ir × jr` in parallel, with each
/// output's window of that row. Rows go to rayon in parts ([`for_each_row`]); every value is written by
/// exactly one task, so results do not depend on the thread count.
pub fn par_rows<const N: usize>(g: &Grid, outs: [&mut [f64]; N], ir: Span, jr: Span, f: impl Fn(Row, [&mut [f64]; N]) + Sync) {
    let (ir, jr) = g.clip(ir, jr);
    if ir.1 < ir.0 || jr.1 < jr.0 {
        return;
    }
    let n = (ir.1 - ir.0 + 1) as usize;
    assert!(ir.0 >= -G && ir.1 + G < g.stride() as isize && jr.0 >= -G && jr.1 + G < g.rows() as isize, "kernel range {ir:?} × {jr:?} outside the padded grid");
    let end = g.idx(ir.1, jr.1) + 1;
    assert!(outs.iter().all(|o| o.len() >= end), "kernel output shorter than the padded grid");
    let ptrs = RowPtrs(outs.map(|o| o.as_mut_ptr()));
    let ptrs = &ptrs;
    for_each_row(jr, &|j| {
        let start = g.idx(ir.0, j);
        // SAFETY: the outputs are exclusive borrows held for the whole call and
        // distinct from each other (the borrow checker sees N separate `&mut`).
        // The window [start, start + n) lies inside row j of the padded layout
        // (range checked above) and inside each output (length checked above), so
        // windows of different rows never overlap and no two tasks share a value.
        let windows = ptrs.0.map(|p| unsafe { std::slice::from_raw_parts_mut(p.add(start), n) });
        f(Row { start, n, j, i0: ir.0 }, windows)
    });
}

/// Makes `fresh`, which a kernel has just written over `ir × jr` (spans for the whole
/// grid, as given to [`par_rows`]), the live array: a swap when the cycle updates the
/// whole grid. With a window the live array must keep its values where the cycle does
/// not go (a swap alone would bring in whatever the scratch array held there): the
/// window's part is copied in, or, when the window is most of the grid, the arrays
/// swap and the part outside the window is copied back; the same values either way.
pub fn commit(g: &Grid, live: &mut Vec<f64>, fresh: &mut Vec<f64>, ir: Span, jr: Span) {
    if g.window.is_none() {
        std::mem::swap(live, fresh);
        return;
    }
    let (ir, jr) = g.clip(ir, jr);
    if ir.1 < ir.0 || jr.1 < jr.0 {
        return;
    }
    let n = (ir.1 - ir.0 + 1) as usize;
    let inside = n * (jr.1 - jr.0 + 1) as usize;
    if 2 * inside < live.len() {
        for j in jr.0..=jr.1 {
            let start = g.idx(ir.0, j);
            live[start..start + n].copy_from_slice(&fresh[start..start + n]);
        }
        return;
    }
    std::mem::swap(live, fresh);
    let (first, last) = (g.idx(ir.0, jr.0), g.idx(ir.1, jr.1));
    live[..first].copy_from_slice(&fresh[..first]);
    live[last + 1..].copy_from_slice(&fresh[last + 1..]);
    for j in jr.0..jr.1 {
        // Between the window's part of row j and that of row j + 1.
        let (a, b) = (g.idx(ir.1, j) + 1, g.idx(ir.0, j + 1));
        live[a..b].copy_from_slice(&fresh[a..b]);
    }
}

/// Parts per thread that [`for_each_row`] cuts a range of rows into: two, so that a
/// worker that started late (the cores are shared) leaves a whole part to the other.
const PARTS_PER_THREAD: usize = 8;

/// Runs `f(j)` for every row `j` of `jr` on the current rayon pool: the rows are cut
/// into [`PARTS_PER_THREAD`] × threads contiguous parts handed out by a tree of
/// `rayon::join`s. Rayon's parallel range splits adaptively into many more tasks;
/// for the cycle's short loops (a few thousand cells) that cost about 4 µs per loop
/// on 2 threads, against under 1 µs for one join per part.
pub fn for_each_row(jr: Span, f: &(impl Fn(isize) + Sync)) {
    split_rows(jr.0, jr.1, PARTS_PER_THREAD * rayon::current_num_threads(), f);
}

fn split_rows(j0: isize, j1: isize, parts: usize, f: &(impl Fn(isize) + Sync)) {
    if parts <= 1 || j1 <= j0 {
        (j0..=j1).for_each(f);
        return;
    }
    let left = parts / 2;
    let mid = j0 + (j1 - j0 + 1) * left as isize / parts as isize;
    rayon::join(|| split_rows(j0, mid - 1, left, f), || split_rows(mid, j1, parts - left, f));
}

/// Runs `f(r, row)` for every row `row` (length `stride`, padded row index `r`) of
/// `rows`, in parallel as [`for_each_row`] does; for arrays of other types than f64.
pub fn par_row_chunks<T: Send>(rows: &mut [T], stride: usize, f: &(impl Fn(usize, &mut [T]) + Sync)) {
    split_chunks(rows, 0, stride, PARTS_PER_THREAD * rayon::current_num_threads(), f);
}

fn split_chunks<T: Send>(rows: &mut [T], first: usize, stride: usize, parts: usize, f: &(impl Fn(usize, &mut [T]) + Sync)) {
    let n = rows.len() / stride;
    if parts <= 1 || n <= 1 {
        for (r, row) in rows.chunks_mut(stride).enumerate() {
            f(first + r, row);
        }
        return;
    }
    let left = parts / 2;
    let mid = n * left / parts;
    let (a, b) = rows.split_at_mut(mid * stride);
    rayon::join(|| split_chunks(a, first, stride, left, f), || split_chunks(b, first + mid, stride, parts - left, f));
}

/// Runs `op` on the current rayon pool while its other workers poll for work
/// instead of going to sleep between the cycle's parallel loops.
///
/// Rayon parks a worker that has found nothing to do for a few tens of µs, and
/// waking it costs about 50 µs on this kind of virtual machine, longer than many of
/// the cycle's loops take; the serial stretches between loops (ghost fills, the
/// time-step choice, output) are just long enough to park it, dozens of times per
/// cycle. Polling workers spin, then yield to the OS between polls, as OpenMP
/// runtimes do under an active wait policy. Results do not change: which thread
/// runs a row never affects the values.
///
/// When the cores are shared (more runnable threads than cores, e.g. two runs of
/// two threads on two cores), a poller would take CPU time from the threads doing
/// the work. A yield that takes longer than [`CONTENDED_YIELD`] shows that another
/// thread was waiting for the core: the pollers then stop, and `op` may restart them
/// through [`ActiveWorkers::keep_polling`] after [`CONTENDED_PAUSE`].
pub fn with_active_workers<R: Send>(op: impl FnOnce(&ActiveWorkers) -> R + Send) -> R {
    let shared = Pollers { done: AtomicBool::new(false), alive: AtomicUsize::new(0), contended_at: Mutex::new(None) };
    let helpers = rayon::current_num_threads().saturating_sub(1);
    let caller = rayon::current_thread_index();
    rayon::scope(|scope| {
        let workers = ActiveWorkers { scope, shared: &shared, helpers, caller };
        workers.keep_polling();
        let result = op(&workers);
        shared.done.store(true, Ordering::Release);
        result
    })
}

/// A yield to the OS that takes longer than this ran another thread first: the
/// cores are shared.
pub const CONTENDED_YIELD: Duration = Duration::from_micros(200);
/// How long pollers stay off after they found the cores shared.
pub const CONTENDED_PAUSE: Duration = Duration::from_secs(2);

/// Polls an idle worker makes with a spin hint before it starts yielding to the OS.
const SPINS: u32 = 4096;

/// State shared by the pollers of [`with_active_workers`].
struct Pollers {
    done: AtomicBool,
    alive: AtomicUsize,
    contended_at: Mutex<Option<Instant>>,
}

/// The handle `op` gets from [`with_active_workers`].
pub struct ActiveWorkers<'a, 's> {
    scope: &'a rayon::Scope<'s>,
    shared: &'s Pollers,
    helpers: usize,
    caller: Option<usize>,
}

impl ActiveWorkers<'_, '_> {
    /// Restarts pollers that have stopped (cores found shared, at least
    /// [`CONTENDED_PAUSE`] ago); cheap enough to call once per cycle.
    pub fn keep_polling(&self) {
        let shared = self.shared;
        if shared.alive.load(Ordering::Acquire) >= self.helpers {
            return;
        }
        let mut contended = shared.contended_at.lock().unwrap_or_else(|e| e.into_inner());
        if contended.is_some_and(|t| t.elapsed() < CONTENDED_PAUSE) {
            return;
        }
        *contended = None;
        while shared.alive.load(Ordering::Acquire) < self.helpers {
            shared.alive.fetch_add(1, Ordering::AcqRel);
            let caller = self.caller;
            self.scope.spawn(move |_| {
                poll_for_work(shared, caller);
                shared.alive.fetch_sub(1, Ordering::AcqRel);
            });
        }
    }
}

/// A poller of [`with_active_workers`]: runs stolen jobs until `done`, or until a
/// yield shows the cores shared. A poller picked up by the thread running `op`
/// itself (while it waits inside a loop) returns at once, since it would otherwise
/// spin on a flag only `op` can set.
fn poll_for_work(shared: &Pollers, caller: Option<usize>) {
    if rayon::current_thread_index() == caller {
        return;
    }
    let mut idle = 0u32;
    while !shared.done.load(Ordering::Acquire) {
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => idle = 0,
            Some(rayon::Yield::Idle) if idle < SPINS => {
                idle += 1;
                std::hint::spin_loop();
            }
            Some(rayon::Yield::Idle) => {
                let t = Instant::now();
                std::thread::yield_now();
                if t.elapsed() > CONTENDED_YIELD {
                    *shared.contended_at.lock().unwrap_or_else(|e| e.into_inner()) = Some(Instant::now());
                    return;
                }
            }
            None => return,
        }
    }
}

/// `out[idx] = f(idx, i, j)` over `ir × jr`.
pub fn par_fill(g: &Grid, out: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> f64 + Sync) {
    par_rows(g, [out], ir, jr, |r, [o]| {
        for c in 0..r.n {
            o[c] = f(r.start + c, r.i0 + c as isize, r.j);
        }
    });
}

/// `(a[idx], b[idx]) = f(idx, i, j)` over `ir × jr`.
pub fn par_fill2(g: &Grid, a: &mut [f64], b: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> (f64, f64) + Sync) {
    par_rows(g, [a, b], ir, jr, |r, [a, b]| {
        for c in 0..r.n {
            (a[c], b[c]) = f(r.start + c, r.i0 + c as isize, r.j);
        }
    });
}

/// `out[idx] = f(idx, out[idx])` over `ir × jr` (in-place update).
pub fn par_update(g: &Grid, out: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, f64) -> f64 + Sync) {
    par_rows(g, [out], ir, jr, |r, [o]| {
        for c in 0..r.n {
            o[c] = f(r.start + c, o[c]);
        }
    });
}

/// Sum over rows of per-row sums, in row order, so the result is the same bits for
/// any thread count. `f(idx, i, j)` returns `N` summands.
pub fn ordered_sum<const N: usize>(g: &Grid, ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> [f64; N] + Sync) -> [f64; N] {
    let rows: Vec<[f64; N]> = (jr.0..=jr.1)
        .into_par_iter()
        .map(|j| {
            let mut acc = [0.0; N];
            for i in ir.0..=ir.1 {
                let v = f(g.idx(i, j), i, j);
                for n in 0..N {
                    acc[n] += v[n];
                }
            }
            acc
        })
        .collect();
    let mut total = [0.0; N];
    for r in rows {
        for n in 0..N {
            total[n] += r[n];
        }
    }
    total
}

/// The smaller of two non-negative limiter candidates: one compare-and-select
/// (`minsd`), where `f64::min` adds NaN handling the limiters do not need (their
/// arguments are magnitudes of finite differences; a NaN state is caught by the
/// time step).
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// The larger of two non-negative limiter candidates (see [`min`]).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// Monotonised-central limited slope (van Leer 1977) of a donor value between its
/// upwind and downwind neighbours, in units of one cell difference.
#[inline(always)]
pub fn mc_slope(up: f64, donor: f64, down: f64) -> f64 {
    let a = donor - up;
    let b = down - donor;
    // Computed on both sides of the extremum test and selected, so that a row
    // loop calling this has no data-dependent branch and can be vectorised.
    let m = min(min(2.0 * a.abs(), 2.0 * b.abs()), 0.5 * (a + b).abs());
    if a * b <= 0.0 { 0.0 } else { m.copysign(b) }
}

/// Superbee limited slope (Roe 1985): the most compressive TVD limiter. Used for the
/// density of the cell remap, where it keeps contacts sharp; smooth fields use MC.
#[inline(always)]
pub fn superbee_slope(up: f64, donor: f64, down: f64) -> f64 {
    let a = donor - up;
    let b = down - donor;
    let (x, y) = (a.abs(), b.abs());
    let m = max(min(2.0 * x, y), min(x, 2.0 * y)).copysign(b);
    if a * b <= 0.0 { 0.0 } else { m }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row is visited exactly once, whatever the thread count and however the
    /// range divides into parts (empty, one row, fewer rows than parts, uneven).
    #[test]
    fn rows_are_split_into_parts_covering_each_row_once() {
        use std::sync::atomic::AtomicU32;
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            for (j0, j1) in [(0, -1), (5, 5), (-2, 3), (0, 63), (-2, 960)] {
                let n = (j1 - j0 + 1).max(0) as usize;
                let seen: Vec<AtomicU32> = (0..n).map(|_| AtomicU32::new(0)).collect();
                pool.install(|| for_each_row((j0, j1), &|j| _ = seen[(j - j0) as usize].fetch_add(1, Ordering::Relaxed)));
                assert!(seen.iter().all(|c| c.load(Ordering::Relaxed) == 1), "{threads} threads, rows {j0}..={j1}");
                let stride = 7;
                let mut rows = vec![0usize; n * stride];
                pool.install(|| par_row_chunks(&mut rows, stride, &|r, row| row.iter_mut().for_each(|x| *x += r + 1)));
                assert!(rows.chunks(stride).enumerate().all(|(r, row)| row.iter().all(|&x| x == r + 1)), "{threads} threads, {n} chunks");
            }
        }
    }

    /// Parallel loops inside `with_active_workers` give the serial result on 1 and
    /// 2 threads, with pollers restarted every iteration and nested joins inside the
    /// loops, and the call returns (no poller is left spinning on its flag).
    #[test]
    fn active_workers_run_loops_and_return() {
        let serial: Vec<u64> = (0..200u64).map(|r| (0..5000u64).map(|i| i * i % (r + 7)).sum()).collect();
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let sums = pool.install(|| {
                with_active_workers(|workers| {
                    (0..200u64)
                        .map(|r| {
                            workers.keep_polling();
                            let (a, b) = rayon::join(
                                || (0..2500u64).into_par_iter().map(|i| i * i % (r + 7)).sum::<u64>(),
                                || (2500..5000u64).into_par_iter().map(|i| i * i % (r + 7)).sum::<u64>(),
                            );
                            a + b
                        })
                        .collect::<Vec<_>>()
                })
            });
            assert_eq!(sums, serial, "{threads} threads");
        }
    }
}
