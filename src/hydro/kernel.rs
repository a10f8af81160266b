//! Row-parallel loops shared by the stages. Each writes one or two padded arrays
//! over an inclusive (i, j) range; rows go to rayon, so every value is computed by
//! exactly one thread and results do not depend on the thread count.

use crate::grid::{GHOST, Grid};
use rayon::prelude::*;

/// Inclusive index range.
pub type Span = (isize, isize);

const G: isize = GHOST as isize;

/// Padded column indices of an inclusive cell range (a half-open range, which the
/// compiler unrolls and vectorises better than `a..=b`).
#[inline(always)]
fn cols(ir: Span) -> std::ops::Range<usize> {
    (ir.0 + G) as usize..(ir.1 + G + 1) as usize
}

/// `out[idx] = f(idx, i, j)` over `ir × jr`.
pub fn par_fill(g: &Grid, out: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> f64 + Sync) {
    let s = g.stride();
    out.par_chunks_mut(s).enumerate().for_each(|(r, row)| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            let i = k as isize - G;
            row[k] = f(base + k, i, j);
        }
    });
}

/// `(a[idx], b[idx]) = f(idx, i, j)` over `ir × jr`.
pub fn par_fill2(g: &Grid, a: &mut [f64], b: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> (f64, f64) + Sync) {
    let s = g.stride();
    a.par_chunks_mut(s).zip(b.par_chunks_mut(s)).enumerate().for_each(|(r, (ra, rb))| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            let i = k as isize - G;
            let (x, y) = f(base + k, i, j);
            ra[k] = x;
            rb[k] = y;
        }
    });
}

/// `(a, b, c)[idx] = f(idx, i, j)` over `ir × jr`, three arrays in one pass (no
/// allocation, unlike [`par_fill_n`]).
pub fn par_fill3(g: &Grid, a: &mut [f64], b: &mut [f64], c: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> (f64, f64, f64) + Sync) {
    let s = g.stride();
    a.par_chunks_mut(s).zip(b.par_chunks_mut(s)).zip(c.par_chunks_mut(s)).enumerate().for_each(|(r, ((ra, rb), rc))| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            let i = k as isize - G;
            let (x, y, z) = f(base + k, i, j);
            ra[k] = x;
            rb[k] = y;
            rc[k] = z;
        }
    });
}

/// As [`par_fill3`], four arrays in one pass.
#[allow(clippy::too_many_arguments)]
pub fn par_fill4(g: &Grid, a: &mut [f64], b: &mut [f64], c: &mut [f64], d: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize) -> [f64; 4] + Sync) {
    let s = g.stride();
    a.par_chunks_mut(s).zip(b.par_chunks_mut(s)).zip(c.par_chunks_mut(s).zip(d.par_chunks_mut(s))).enumerate().for_each(|(r, ((ra, rb), (rc, rd)))| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            [ra[k], rb[k], rc[k], rd[k]] = f(base + k);
        }
    });
}

/// `(a[idx], b[idx]) = f(idx, a[idx])` over `ir × jr`: updates `a` in place and
/// records a second value per cell in the same pass.
pub fn par_update2(g: &Grid, a: &mut [f64], b: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, f64) -> (f64, f64) + Sync) {
    let s = g.stride();
    a.par_chunks_mut(s).zip(b.par_chunks_mut(s)).enumerate().for_each(|(r, (ra, rb))| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            let (x, y) = f(base + k, ra[k]);
            ra[k] = x;
            rb[k] = y;
        }
    });
}

/// `outs[n][idx] = f(idx, hint)[n]` over `ir × jr`, with a per-row search hint handed to `f`
/// (each row starts from the default hint, so results do not depend on threads).
pub fn par_fill_hinted<const N: usize>(
    g: &Grid,
    outs: [&mut [f64]; N],
    ir: Span,
    jr: Span,
    f: impl Fn(usize, &mut crate::eos::table::TableHint) -> [f64; N] + Sync + Send,
) {
    let s = g.stride();
    let rows = g.rows();
    let mut iters = outs.map(|a| a.chunks_mut(s));
    let mut table: Vec<[&mut [f64]; N]> = Vec::with_capacity(rows);
    for _ in 0..rows {
        table.push(std::array::from_fn(|n| iters[n].next().expect("padded rows")));
    }
    table.into_par_iter().enumerate().for_each(|(r, row)| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        let mut hint = crate::eos::table::TableHint::default();
        for k in cols(ir) {
            let v = f(base + k, &mut hint);
            for n in 0..N {
                row[n][k] = v[n];
            }
        }
    });
}

/// `out[idx] = f(idx, out[idx])` over `ir × jr` (in-place update).
pub fn par_update(g: &Grid, out: &mut [f64], ir: Span, jr: Span, f: impl Fn(usize, f64) -> f64 + Sync) {
    let s = g.stride();
    out.par_chunks_mut(s).enumerate().for_each(|(r, row)| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            row[k] = f(base + k, row[k]);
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

/// Monotonised-central limited slope (van Leer 1977) of a donor value between its
/// upwind and downwind neighbours, in units of one cell difference.
#[inline(always)]
pub fn mc_slope(up: f64, donor: f64, down: f64) -> f64 {
    let a = donor - up;
    let b = down - donor;
    if a * b <= 0.0 {
        return 0.0;
    }
    let m = (2.0 * a.abs()).min(2.0 * b.abs()).min(0.5 * (a + b).abs());
    m.copysign(b)
}

/// Superbee limited slope (Roe 1985): the most compressive TVD limiter. Used for the
/// density of the cell remap, where it keeps contacts sharp; smooth fields use MC.
#[inline(always)]
pub fn superbee_slope(up: f64, donor: f64, down: f64) -> f64 {
    let a = donor - up;
    let b = down - donor;
    if a * b <= 0.0 {
        return 0.0;
    }
    let (x, y) = (a.abs(), b.abs());
    (2.0 * x).min(y).max(x.min(2.0 * y)).copysign(b)
}

/// `outs[n][idx] = f(idx, i, j)[n]` over `ir × jr`, for N arrays at once.
pub fn par_fill_n<const N: usize>(g: &Grid, outs: [&mut [f64]; N], ir: Span, jr: Span, f: impl Fn(usize, isize, isize) -> [f64; N] + Sync + Send) {
    let s = g.stride();
    let mut iters: Vec<std::slice::ChunksMut<'_, f64>> = outs.into_iter().map(|a| a.chunks_mut(s)).collect();
    let rows: Vec<Vec<&mut [f64]>> = (0..g.rows()).map(|_| iters.iter_mut().map(|it| it.next().expect("padded rows")).collect()).collect();
    rows.into_par_iter().enumerate().for_each(|(r, mut row)| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        let base = r * s;
        for k in cols(ir) {
            let i = k as isize - G;
            let v = f(base + k, i, j);
            for n in 0..N {
                row[n][k] = v[n];
            }
        }
    });
}
