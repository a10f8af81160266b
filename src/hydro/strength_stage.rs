//! Stage `strength`: the deviatoric stress of every cell (docs/physics.md §4), shared by
//! the materials of a mixed cell as in iSALE. From the velocity gradient of u⁰ the
//! stress takes a Jaumann hypoelastic trial step in plane strain (s_zz kept), and
//! returns radially to the yield surface. The cell's shear modulus and yield
//! strength are volume-fraction averages over its materials (fluids and void count
//! as zero strength, so strength vanishes at free surfaces); damage and plastic
//! strain grow with the material of the cell's largest strong fraction. The stress
//! power s:ε̇ of the step goes to heat in `pdv_correct` (all of it, as in iSALE), and
//! the nodal forces take −(P + q) I + s.

use super::kernel::{at4, commit, par_rows, pick};
use super::materials::{F_EPS, MaterialState};
use crate::grid::Grid;
use crate::strength::{self, Deviator, ReturnResult, SofteningFloor, StrengthParams};

/// Cell stress state (level 0) and scratch for the remap.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct StressState {
    pub sxx: Vec<f64>,
    pub syy: Vec<f64>,
    pub sxy: Vec<f64>,
    pub szz: Vec<f64>,
    /// Damage D ∈ [0, 1].
    pub damage: Vec<f64>,
    /// Accumulated plastic strain (the strength module's equivalent measure).
    pub plastic: Vec<f64>,
    /// Strength parameters per material (None: no strength).
    pub params: Vec<Option<StrengthParams>>,
    tmp: [Vec<f64>; 6],
}

/// Cell-centred velocity gradient [∂u/∂x, ∂v/∂y, ∂u/∂y, ∂v/∂x] (1/s) from the
/// velocities at the cell's nodes (ll, lr, ul, ur): differences of the two node pairs
/// on opposite faces, averaged.
#[inline(always)]
fn velocity_gradient(g: &Grid, [ull, ulr, uul, uur]: [f64; 4], [vll, vlr, vul, vur]: [f64; 4]) -> [f64; 4] {
    [
        0.5 * ((ulr + uur) - (ull + uul)) / g.dx,
        0.5 * ((vul + vur) - (vll + vlr)) / g.dy,
        0.5 * ((uul + uur) - (ull + ulr)) / g.dy,
        0.5 * ((vlr + vur) - (vll + vul)) / g.dx,
    ]
}

impl StressState {
    /// Bytes held by the stress, damage and plastic-strain fields and their scratch.
    pub fn memory_bytes(&self) -> usize {
        [&self.sxx, &self.syy, &self.sxy, &self.szz, &self.damage, &self.plastic].into_iter().chain(self.tmp.iter()).map(|a| a.capacity() * 8).sum()
    }

    pub fn new(g: &Grid, params: Vec<Option<StrengthParams>>) -> Self {
        let z = || vec![0.0; g.len()];
        Self { sxx: z(), syy: z(), sxy: z(), szz: z(), damage: z(), plastic: z(), params, tmp: [z(), z(), z(), z(), z(), z()] }
    }

    /// The trial-and-return update over interior cells with the velocities `u`, `v`.
    pub fn update(&mut self, g: &Grid, dt: f64, mats: &MaterialState, u: &[f64], v: &[f64]) {
        let s = g.stride();
        let params = &self.params;
        let (sxx, syy, sxy, szz, dmg, pl) = (&self.sxx, &self.syy, &self.sxy, &self.szz, &self.damage, &self.plastic);
        let [t0, t1, t2, t3, t4, t5] = &mut self.tmp;
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        let floors: Vec<Option<SofteningFloor>> = params.iter().map(|p| p.as_ref().map(SofteningFloor::new)).collect();
        par_rows(g, [&mut *t0, &mut *t1, &mut *t2, &mut *t3, &mut *t4, &mut *t5], all.0, all.1, |r, [o_xx, o_yy, o_xy, o_zz, o_dmg, o_pl]| {
            let (uc, vc) = (r.cell_corners(u, s as isize), r.cell_corners(v, s as isize));
            let (vf, rho, c, pm, tm) = (r.at_each(&mats.vf0, 0), r.at_each(&mats.rho0, 0), r.at_each(&mats.c, 0), r.at_each(&mats.p, 0), r.at_each(&mats.t, 0));
            let (sxx, syy, sxy, szz, dmg, pl) = (r.at(sxx, 0), r.at(syy, 0), r.at(sxy, 0), r.at(szz, 0), r.at(dmg, 0), r.at(pl, 0));
            for i in 0..r.n {
                // The materials with strength present in the cell.
                let strong = || {
                    params.iter().zip(&floors).enumerate().filter_map(move |(m, (p, floor))| {
                        let (p, floor) = (p.as_ref()?, floor.as_ref()?);
                        let f = vf[m][i];
                        if f <= F_EPS { None } else { Some((m, f, p, floor)) }
                    })
                };
                let [dudx, dvdy, dudy, dvdx] = velocity_gradient(g, at4(&uc, i), at4(&vc, i));
                let rate = [dudx, dvdy, 0.5 * (dudy + dvdx)];
                let spin = 0.5 * (dudy - dvdx);
                // Volume-fraction averages over the materials with strength; the yield
                // strength first only as a lower bound from the cold strength and the
                // temperature (`SofteningFloor`).
                let (mut g_cell, mut y_floor, mut best) = (0.0, 0.0, (0.0, usize::MAX));
                for (m, f, p, floor) in strong() {
                    let bulk = rho[m][i] * c[m][i] * c[m][i];
                    g_cell += f * strength::shear_modulus(bulk, p.poisson);
                    // From the level-0 EOS of this cycle (`MaterialState::eos`), at ρ_s = αρ.
                    y_floor += f * strength::cold_yield(pm[m][i], dmg[i], p) * floor.at(tm[m][i]);
                    if f > best.0 {
                        best = (f, m);
                    }
                }
                if best.1 == usize::MAX {
                    (o_xx[i], o_yy[i], o_xy[i], o_zz[i], o_dmg[i], o_pl[i]) = (0.0, 0.0, 0.0, 0.0, dmg[i], pl[i]);
                    continue;
                }
                let s0 = Deviator { xx: sxx[i], yy: syy[i], xy: sxy[i], zz: szz[i] };
                let trial = strength::trial_stress(s0, rate, spin, g_cell, dt);
                // Inside the floor the return keeps the trial stress whatever Y is.
                let ret = if trial.j2() <= y_floor * y_floor {
                    ReturnResult::elastic(trial)
                } else {
                    let y_cell = strong().fold(0.0, |y, (m, f, p, _)| y + f * strength::yield_strength(pm[m][i], dmg[i], tm[m][i], p));
                    strength::radial_return(trial, y_cell, g_cell)
                };
                let p_cell = pm[best.1][i];
                let d_new = (dmg[i] + strength::damage_increment(ret.plastic_strain, p_cell, params[best.1].as_ref().expect("strong"))).clamp(0.0, 1.0);
                let st = ret.stress;
                (o_xx[i], o_yy[i], o_xy[i], o_zz[i], o_dmg[i], o_pl[i]) = (st.xx, st.yy, st.xy, st.zz, d_new, pl[i] + ret.plastic_strain);
            }
        });
        for (live, fresh) in
            [&mut self.sxx, &mut self.syy, &mut self.sxy, &mut self.szz, &mut self.damage, &mut self.plastic].into_iter().zip([t0, t1, t2, t3, t4, t5])
        {
            commit(g, live, fresh, all.0, all.1);
        }
    }

    /// Stress power over the step, s : ε̇(ū) V Δt (J/m per cell), with ū the
    /// time-centred velocity, the same that the corner forces work against.
    pub fn work(&self, g: &Grid, dt: f64, u0: &[f64], v0: &[f64], u1: &[f64], v1: &[f64], out: &mut [f64]) {
        let s = g.stride() as isize;
        let vol = g.cell_volume();
        let (sxx, syy, sxy) = (&self.sxx, &self.syy, &self.sxy);
        par_rows(g, [out], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [out]| {
            let (u0, u1, v0, v1) = (r.cell_corners(u0, s), r.cell_corners(u1, s), r.cell_corners(v0, s), r.cell_corners(v1, s));
            let (sxx, syy, sxy) = (r.at(sxx, 0), r.at(syy, 0), r.at(sxy, 0));
            for c in 0..r.n {
                // Corners (ll, lr, ul, ur) of the time-centred velocity.
                let u = std::array::from_fn(|n| 0.5 * (u0[n][c] + u1[n][c]));
                let v = std::array::from_fn(|n| 0.5 * (v0[n][c] + v1[n][c]));
                let [dudx, dvdy, dudy, dvdx] = velocity_gradient(g, u, v);
                out[c] = (sxx[c] * dudx + syy[c] * dvdy + sxy[c] * (dudy + dvdx)) * vol * dt;
            }
        });
    }

    /// Remap of the cell stress, damage and plastic strain with the sweep's total
    /// mass flux (donor values): specific quantities carried by mass.
    pub fn advect(&mut self, g: &Grid, d: isize, mass_flux: &[f64], rho_post: &[f64], post: &[f64]) {
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        let [t0, t1, t2, t3, t4, t5] = &mut self.tmp;
        {
            let q = [&self.sxx, &self.syy, &self.sxy, &self.damage, &self.plastic];
            // Row windows and selected (not branched-to) donor values: the loops
            // have no data-dependent jumps and vectorise, divisions included.
            par_rows(g, [&mut *t0, &mut *t1, &mut *t2, &mut *t3, &mut *t4], all.0, all.1, |r, outs| {
                let (rho, vol, f_in, f_out) = (r.at(rho_post, 0), r.at(post, 0), r.at(mass_flux, 0), r.at(mass_flux, d));
                for (a, out) in q.iter().zip(outs) {
                    let (a_up, a_0, a_dn) = (r.at(a, -d), r.at(a, 0), r.at(a, d));
                    for c in 0..r.n {
                        let m_post = rho[c] * vol[c];
                        let m_pre = m_post - (f_in[c] - f_out[c]);
                        let donor_in = pick(f_in[c] > 0.0, a_up[c], a_0[c]);
                        let donor_out = pick(f_out[c] > 0.0, a_0[c], a_dn[c]);
                        let value = (a_0[c] * m_pre + f_in[c] * donor_in - f_out[c] * donor_out) / m_post;
                        // An emptied cell keeps nothing.
                        out[c] = if m_post <= 0.0 { 0.0 } else { value };
                    }
                }
            });
            let (xx, yy) = (&t0[..], &t1[..]);
            par_rows(g, [&mut *t3, &mut *t5], all.0, all.1, |r, [dmg, zz]| {
                let (xx, yy) = (r.at(xx, 0), r.at(yy, 0));
                for c in 0..r.n {
                    dmg[c] = dmg[c].clamp(0.0, 1.0);
                    // Deviatoric: traceless after the remap (−(0 + 0) = −0.0 in an
                    // emptied cell).
                    zz[c] = -(xx[c] + yy[c]);
                }
            });
        }
        for (live, fresh) in
            [&mut self.sxx, &mut self.syy, &mut self.sxy, &mut self.damage, &mut self.plastic, &mut self.szz].into_iter().zip([t0, t1, t2, t3, t4, t5])
        {
            commit(g, live, fresh, all.0, all.1);
        }
    }

    /// Every cell field the cycle carries (stress, damage, plastic strain), for the
    /// ghost-cell fills after each stage that writes them.
    pub fn fields_mut(&mut self) -> [&mut Vec<f64>; 6] {
        [&mut self.sxx, &mut self.syy, &mut self.sxy, &mut self.szz, &mut self.damage, &mut self.plastic]
    }

    /// Tension cut-off of material `m` in cell `k` from its strength (docs/physics.md §4.6).
    pub fn min_pressure(&self, m: usize, k: usize) -> Option<f64> {
        self.params[m].as_ref().map(|p| strength::tension_cutoff(self.damage[k], p))
    }
}

#[cfg(test)]
mod tests {
    use crate::hydro::Solver;
    use crate::scenes::parse_scene;

    /// A strong flyer whose back face is an outflow boundary: matter enters the grid
    /// there from the ghost cells, so the remap reads the ghosts of every stress field.
    fn inflow_column() -> Solver {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/bench/planar_porous.toml")).expect("bench scene");
        let scene = parse_scene(&text, "planar_porous.toml", &["grid.cells=[84, 4]".into()]).expect("scene");
        crate::setup::solver(&scene)
    }

    /// The interior stress, damage, plastic strain and density after `cycles` cycles.
    fn fields_after(mut s: Solver, cycles: usize) -> Vec<Vec<f64>> {
        for _ in 0..cycles {
            s.cycle(f64::INFINITY, false).expect("stable");
        }
        let g = s.state.grid.clone();
        let t = s.materials.as_ref().and_then(|m| m.stress.as_ref()).expect("strength");
        [&t.sxx, &t.syy, &t.sxy, &t.szz, &t.damage, &t.plastic, &s.state.density0].iter().map(|a| g.interior_cells(a)).collect()
    }

    #[test]
    fn results_do_not_depend_on_what_the_scratch_arrays_hold() {
        let clean = fields_after(inflow_column(), 60);
        let mut scrambled = inflow_column();
        let t = scrambled.materials.as_mut().and_then(|m| m.stress.as_mut()).expect("strength");
        for a in t.tmp.iter_mut() {
            a.fill(0.37);
        }
        let stale = fields_after(scrambled, 60);
        let damage_max = clean[4].iter().copied().fold(0.0, f64::max);
        assert!(damage_max > 0.0, "the column must damage, or the test shows nothing");
        for (n, (a, b)) in clean.iter().zip(&stale).enumerate() {
            assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "field {n} depends on the scratch contents");
        }
    }
}

impl super::Solver {
    /// Stage `strength`. Reads u⁰ and the materials' level-0 state. Writes the
    /// deviatoric stress, damage and plastic strain with their halos.
    pub(super) fn stage_strength(&mut self, cx: &super::CycleContext) {
        let m = self.materials.as_mut().expect("strength runs with per-material state");
        let mut st = m.stress.take().expect("strength");
        let g = &self.state.grid;
        st.update(g, cx.dt, m, &self.state.xvel0, &self.state.yvel0);
        // Damage and plastic strain too: the update writes interior cells into
        // scratch arrays, whose ghost cells hold whatever field they held before,
        // and the remap reads the ghosts as inflow donors.
        for a in st.fields_mut() {
            self.bc.fill_cells(g, a);
        }
        m.stress = Some(st);
    }
}
