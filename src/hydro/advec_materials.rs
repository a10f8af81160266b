//! Stage `advec_materials`: one directional sweep of the multi-material remap.
//! Each material's share of a face's volume flux comes from its PLIC half-plane
//! inside the donor strip next to the face (`interface`); pure donors give their one
//! material the whole flux (the fast path). Mass and energy of a material move with
//! its own volume flux, at its own density and energy: second-order (superbee) where
//! upwind, donor and downwind cells are all pure in that material, first-order donor
//! values next to interfaces, which keeps each material's density bounded.

use super::advec_cell::{extents, spans, sweep_volumes, upwind_cells};
use super::interface::{HalfPlane, youngs_normal};
use super::kernel::{MAX_PHASES, commit, par_row_chunks, par_rows, pick, superbee_slope};
use super::materials::{BLOCK, F_EPS, MaterialState};
use super::{Direction, Workspace};
use crate::grid::{GHOST, Grid};

/// A cell counts as pure in a material above this fraction.
const PURE: f64 = 1.0 - 1e-9;

/// Fraction of phase `n` (materials, then void at index M) in cell `k`.
#[inline(always)]
fn phase_fraction(vf: &[Vec<f64>], n: usize, k: usize) -> f64 {
    if n < vf.len() { vf[n][k] } else { (1.0 - vf.iter().map(|v| v[k]).sum::<f64>()).max(0.0) }
}

/// Youngs reconstruction of every phase in every mixed cell.
fn reconstruct(g: &Grid, mats: &mut MaterialState) {
    let s = g.stride();
    let gi = GHOST as isize;
    let (ir, jr) = g.clip((-gi + 1, g.nx as isize + gi - 2), (-gi + 1, g.ny as isize + gi - 2));
    let vf = &mats.vf1;
    let phases = vf.len() + 1;
    let aspect = g.dy / g.dx;
    par_row_chunks(&mut mats.scratch.mixed, s, &|r, row| {
        let j = Grid::row_of(r);
        if j < jr.0 || j > jr.1 {
            return;
        }
        // The row of every material's fractions, and the void as what they leave.
        let mut w: [&[f64]; MAX_PHASES] = [&[]; MAX_PHASES];
        for (n, v) in vf.iter().enumerate() {
            w[n] = &v[r * s..(r + 1) * s];
        }
        let w = &w[..phases - 1];
        // In blocks, material by material, so that the counting loops vectorise.
        let (first, last) = ((ir.0 + gi) as usize, (ir.1 + gi) as usize);
        for start in (first..=last).step_by(BLOCK) {
            let len = BLOCK.min(last + 1 - start);
            let (mut present, mut total) = ([0u8; BLOCK], [0.0; BLOCK]);
            for f in w.iter().map(|w| &w[start..][..len]) {
                for c in 0..len {
                    present[c] += u8::from(f[c] > F_EPS);
                    total[c] += f[c];
                }
            }
            for c in 0..len {
                let with_void = present[c] + u8::from((1.0 - total[c]).max(0.0) > F_EPS);
                row[start + c] = u8::from(with_void > 1);
            }
        }
    });
    let mixed = &mats.scratch.mixed;
    for (n, planes) in mats.scratch.planes.iter_mut().enumerate() {
        par_row_chunks(planes, s, &|r, row| {
            let j = Grid::row_of(r);
            if j < jr.0 || j > jr.1 {
                return;
            }
            for i in mixed_in_row(&mixed[r * s..(r + 1) * s], (ir.0 + gi) as usize, (ir.1 + gi) as usize) {
                let i = i as isize - gi;
                let k = g.idx(i, j);
                let f = phase_fraction(vf, n, k);
                let mut block = [[0.0; 3]; 3];
                for (r3, dj) in (-1..=1).enumerate() {
                    for (c3, di) in (-1..=1).enumerate() {
                        block[r3][c3] = phase_fraction(vf, n, (k as isize + dj * s as isize + di) as usize);
                    }
                }
                let (nx, ny) = youngs_normal(block, g.dx, g.dy).unwrap_or((1.0, 0.0));
                row[(i + gi) as usize] = HalfPlane::fit(nx, ny, aspect, f);
            }
        });
    }
}

/// Columns `first..=last` of a row of mixed-cell flags that are set, found eight
/// flags at a time (mixed cells are few: the interfaces).
fn mixed_in_row(row: &[u8], first: usize, last: usize) -> impl Iterator<Item = usize> + '_ {
    let row = &row[first..=last];
    row.chunks(8)
        .enumerate()
        .filter(|(_, c)| c.iter().fold(0u8, |a, &b| a | b) != 0)
        .flat_map(move |(n, c)| c.iter().enumerate().filter(|(_, f)| **f != 0).map(move |(i, _)| first + n * 8 + i))
}

/// Shares of every phase (materials, then void) in a face flux out of donor `k`
/// through a strip of width `w` (fraction of the cell) at its high (`high`) or low
/// side. Shares come from the PLIC half-planes (or the donor fractions), and are
/// then capped by what each phase has in the donor, the excess going to phases with
/// room left ("water filling"), so that Σ shares = 1 and no phase gives more than it
/// has: the donor's material volumes then always sum to its volume.
#[inline]
fn face_shares(mats: &MaterialState, dir: Direction, k: usize, w: f64, high: bool) -> [f64; MAX_PHASES] {
    let phases = mats.vf1.len() + 1;
    let mut share = [0.0; MAX_PHASES];
    let mut cap = [0.0; MAX_PHASES];
    let mut total = 0.0;
    let (lo, hi) = if high { (1.0 - w, 1.0) } else { (0.0, w) };
    for n in 0..phases {
        let f = phase_fraction(&mats.vf1, n, k);
        if f <= F_EPS {
            continue;
        }
        cap[n] = f / w;
        share[n] = if !mats.closure.plic {
            f
        } else if f >= PURE {
            1.0
        } else {
            let p = &mats.scratch.planes[n][k];
            match dir {
                Direction::X => p.area_in(lo, hi, 0.0, 1.0),
                Direction::Y => p.area_in(0.0, 1.0, lo, hi),
            }
        };
        total += share[n];
    }
    if total <= 0.0 {
        // Each phase is reconstructed on its own, so in a cell next to a third phase
        // the half-planes need not tile the cell, and none may reach the strip. The
        // face's volume still leaves the donor, so it must take matter with it:
        // fall back to the donor's fractions. (Returning no shares kept the matter
        // while the cell shrank, and the fractions summed to 1 + w.)
        for n in 0..phases {
            share[n] = if cap[n] > 0.0 { phase_fraction(&mats.vf1, n, k) } else { 0.0 };
            total += share[n];
        }
        if total <= 0.0 {
            return share;
        }
    }
    for n in 0..phases {
        share[n] /= total;
    }
    // Cap and redistribute (at most `phases` rounds).
    for _ in 0..phases {
        let mut excess = 0.0;
        let mut room = 0.0;
        for n in 0..phases {
            if share[n] > cap[n] {
                excess += share[n] - cap[n];
                share[n] = cap[n];
            } else {
                room += cap[n] - share[n];
            }
        }
        if excess <= 0.0 || room <= 0.0 {
            break;
        }
        for n in 0..phases {
            if share[n] < cap[n] {
                share[n] += excess * (cap[n] - share[n]) / room;
            }
        }
    }
    share
}

/// One sweep of all materials; leaves the total mass flux in `ws.mass_flux` and the
/// cell means in `rho_cell`, `e_cell` (post-sweep).
pub fn advec_materials(g: &Grid, dir: Direction, first: bool, mats: &mut MaterialState, ws: &mut Workspace, rho_cell: &mut [f64], e_cell: &mut [f64]) {
    let d = dir.offset(g);
    let (na, nc) = extents(g, dir);
    let nm = mats.count();
    sweep_volumes(g, dir, first, ws);
    if mats.closure.plic {
        reconstruct(g, mats);
    }
    let along_flux = match dir {
        Direction::X => &ws.vol_flux_x,
        Direction::Y => &ws.vol_flux_y,
    };
    let pre = &ws.pre_vol;
    let (fr, jr) = spans(dir, (-1, na + 1), (-1, nc));

    let di = dir as usize;
    for m in 0..nm {
        let mut vflux = std::mem::take(&mut mats.scratch.vflux[di][m]);
        let mut mflux = std::mem::take(&mut mats.scratch.mflux[m]);
        let mut eflux = std::mem::take(&mut mats.scratch.eflux[m]);
        {
            let mats_ref = &*mats;
            let (vf, rho, e) = (&mats_ref.vf1[m][..], &mats_ref.rho1[m][..], &mats_ref.e1[m][..]);
            let vf_all = &mats_ref.vf1;
            par_rows(g, [&mut vflux, &mut mflux, &mut eflux], fr, jr, |r, [vm_out, mass_out, en_out]| {
                let flux = r.at(along_flux, 0);
                let (pre_m1, pre_0) = (r.at(pre, -d), r.at(pre, 0));
                let (vf, rho, e) = (r.face_stencil(vf, d), r.face_stencil(rho, d), r.face_stencil(e, d));
                let (all_m1, all_0) = (r.at_each(vf_all, -d), r.at_each(vf_all, 0));
                for c in 0..r.n {
                    let f = flux[c];
                    let fwd = f > 0.0;
                    let (fd, fu, fw) = upwind_cells(fwd, vf[0][c], vf[1][c], vf[2][c], vf[3][c]);
                    if fd <= F_EPS || f == 0.0 {
                        (vm_out[c], mass_out[c], en_out[c]) = (0.0, 0.0, 0.0);
                        continue;
                    }
                    let pre_d = if fwd { pre_m1[c] } else { pre_0[c] };
                    let w = (f.abs() / pre_d).min(1.0);
                    // The whole flux only when no other material is in the donor: a trace
                    // below 1 − PURE of another one still takes its own share, and the
                    // shares of one face must sum to 1 (they summed to 1 + 1e-9, and the
                    // receiving cell's fractions above 1).
                    let donor_all = if fwd { &all_m1 } else { &all_0 };
                    let alone = fd >= PURE && (0..nm).all(|n| n == m || donor_all[n][c] <= F_EPS);
                    let dn = if fwd { r.start + c - d as usize } else { r.start + c };
                    let share = if alone { 1.0 } else { face_shares(mats_ref, dir, dn, w, fwd)[m] };
                    let vm = f * share;
                    let smooth = fd >= PURE && fu >= PURE && fw >= PURE;
                    let (rho_d, rho_u, rho_w) = upwind_cells(fwd, rho[0][c], rho[1][c], rho[2][c], rho[3][c]);
                    let rho_f = if smooth { rho_d + 0.5 * (1.0 - w) * superbee_slope(rho_u, rho_d, rho_w) } else { rho_d };
                    let mass = vm * rho_f;
                    let mm = rho_d * fd * pre_d;
                    let sm = if mm > 0.0 { (mass.abs() / mm).min(1.0) } else { 0.0 };
                    let (e_d, e_u, e_w) = upwind_cells(fwd, e[0][c], e[1][c], e[2][c], e[3][c]);
                    let e_f = if smooth { e_d + 0.5 * (1.0 - sm) * superbee_slope(e_u, e_d, e_w) } else { e_d };
                    (vm_out[c], mass_out[c], en_out[c]) = (vm, mass, mass * e_f);
                }
            });
        }
        mats.scratch.vflux[di][m] = vflux;
        mats.scratch.mflux[m] = mflux;
        mats.scratch.eflux[m] = eflux;
    }
    {
        let mf = &mats.scratch.mflux;
        par_rows(g, [&mut ws.mass_flux], fr, jr, |r, [out]| {
            let mf = r.at_each(mf, 0);
            for c in 0..r.n {
                out[c] = mf[..nm].iter().map(|a| a[c]).sum();
            }
        });
    }

    // Per-material update of volume, mass and energy on interior cells.
    let post = &ws.post_vol;
    let (ir, jr2) = spans(dir, (0, na - 1), (0, nc - 1));
    for m in 0..nm {
        let porous = mats.is_porous(m);
        if porous {
            // W of every cell the update reads (its own and the donors one cell
            // along), once: three `exp` per cell otherwise.
            let (rho, ev) = (&mats.rho1[m], &mats.epsv1[m]);
            let (wr, wj) = spans(dir, (-1, na), (0, nc - 1));
            par_rows(g, [&mut ws.cell_a], wr, wj, |r, [w]| {
                let (rho, ev) = (r.at(rho, 0), r.at(ev, 0));
                for c in 0..r.n {
                    w[c] = rho[c] * ev[c].exp();
                }
            });
        }
        let [t0, t1, t2, t3, t4] = &mut mats.scratch.tmp;
        let (vf, rho, e) = (&mats.vf1[m][..], &mats.rho1[m][..], &mats.e1[m][..]);
        let (fv, fm, fe) = (&mats.scratch.vflux[di][m][..], &mats.scratch.mflux[m][..], &mats.scratch.eflux[m][..]);
        let (a, ev, w) = (&mats.alpha1[m][..], &mats.epsv1[m][..], &ws.cell_a[..]);
        let outs = [&mut t0[..], &mut t1[..], &mut t2[..], &mut t3[..], &mut t4[..], &mut *rho_cell, &mut *e_cell];
        let (first_m, last_m) = (m == 0, m + 1 == nm);
        par_rows(g, outs, ir, jr2, |r, [vf_new, rho_new, e_new, a_new, ev_new, mass_cell, e_cell]| {
            let (vf, rho, e, pre, post) = (r.at(vf, 0), r.at(rho, 0), r.at(e, 0), r.at(pre, 0), r.at(post, 0));
            let (fv_in, fv_out, fm_in, fm_out, fe_in, fe_out) = (r.at(fv, 0), r.at(fv, d), r.at(fm, 0), r.at(fm, d), r.at(fe, 0), r.at(fe, d));
            for c in 0..r.n {
                let v_pre = vf[c] * pre[c];
                let m_pre = rho[c] * v_pre;
                let v = v_pre + fv_in[c] - fv_out[c];
                let mass = m_pre + fm_in[c] - fm_out[c];
                let en = e[c] * m_pre + fe_in[c] - fe_out[c];
                // Only a round-off negative remainder is dropped; tiny fractions are
                // kept (they are inert: the EOS skips fractions below F_EPS), so
                // volume and mass are conserved to round-off.
                (vf_new[c], rho_new[c], e_new[c]) = if v <= 0.0 || mass <= 0.0 { (0.0, rho[c], e[c]) } else { (v / post[c], mass / v, en / mass) };
            }
            // The cell means over the materials, summed in material order as they
            // are updated (as `MaterialState::means_level1` does after the sweep):
            // the mass and energy first, the specific energy after the last one.
            for c in 0..r.n {
                let mass = vf_new[c] * rho_new[c];
                (mass_cell[c], e_cell[c]) = if first_m { (0.0 + mass, 0.0 + mass * e_new[c]) } else { (mass_cell[c] + mass, e_cell[c] + mass * e_new[c]) };
            }
            if last_m {
                for c in 0..r.n {
                    e_cell[c] = if mass_cell[c] > 0.0 { e_cell[c] / mass_cell[c] } else { 0.0 };
                }
            }
            if !porous {
                return;
            }
            // Distension and volumetric strain move with the material at donor values,
            // in the forms that mix exactly: the solid volume fraction 1/α by volume
            // (it conserves the matrix volume, so α stays within [1, α0]), and the
            // reference density W = ρ e^{ε_v} by volume. For a Lagrangian parcel W is
            // its initial bulk density ρ00, so mixing parcels of one ρ00 keeps
            // ε_v = ln(ρ00/ρ) consistent with the advected density; mixing ε_v itself
            // would not, and the matrix behind a shock would keep a spurious solid
            // compression. A mixture of two states on the (concave) master curve lies
            // on its less compacted side; `EpsAlpha::update` returns it to the curve
            // at the next compression.
            // Two passes: the arithmetic, with selects so that it vectorises, leaves
            // W/ρ where it is defined (then > 0) and −1 where ε_v stays; the
            // logarithms (library calls) follow.
            let (a, ev, w) = ([r.at(a, -d), r.at(a, 0), r.at(a, d)], r.at(ev, 0), [r.at(w, -d), r.at(w, 0), r.at(w, d)]);
            for c in 0..r.n {
                let v_pre = vf[c] * pre[c];
                let v = v_pre + fv_in[c] - fv_out[c];
                let (from_behind, to_ahead) = (fv_in[c] > 0.0, fv_out[c] > 0.0);
                let donors = |x: [&[f64]; 3]| (pick(from_behind, x[0][c], x[1][c]), pick(to_ahead, x[1][c], x[2][c]));
                let ((a_in, a_out), (w_in, w_out)) = (donors(a), donors(w));
                let solid = (v_pre / a[1][c] + fv_in[c] / a_in - fv_out[c] / a_out) / v;
                let w_mixed = (w[1][c] * v_pre + fv_in[c] * w_in - fv_out[c] * w_out) / v;
                let empty = v <= 0.0;
                let (alpha, w_new) = (pick(empty, a[1][c], (1.0 / solid).max(1.0)), pick(empty, w[1][c], w_mixed));
                a_new[c] = alpha;
                ev_new[c] = pick((rho_new[c] > 0.0) & (w_new > 0.0), w_new / rho_new[c], -1.0);
            }
            for c in 0..r.n {
                ev_new[c] = if ev_new[c] < 0.0 { ev[c] } else { ev_new[c].ln() };
            }
        });
        commit(g, &mut mats.vf1[m], t0, ir, jr2);
        commit(g, &mut mats.rho1[m], t1, ir, jr2);
        commit(g, &mut mats.e1[m], t2, ir, jr2);
        if porous {
            commit(g, &mut mats.alpha1[m], t3, ir, jr2);
            commit(g, &mut mats.epsv1[m], t4, ir, jr2);
        }
    }
}
