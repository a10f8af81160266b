//! Stage `compaction`: the ε–α update of every porous material's distension from the
//! Lagrangian step's strain (docs/physics.md §3.4), and the compaction history it
//! reads: one volumetric strain per material (the default) or one per cell shared by
//! all materials, with the options of [`CompactionHistory`] (docs/physics.md §3.10).
//!
//! The per-cell strain is a cell field like the density: a sparse mixed-cell layout
//! keeps it dense, beside the cell's mass and momentum, and keeps α only per material
//! present.

use super::kernel::{commit, par_rows, pick};
use super::materials::{F_EPS, MaterialState};
use crate::grid::Grid;

/// Speed (m/s) below which a cell counts as at rest for the motion gate (SALEc-2D's
/// default `avel`, 10⁻⁴ m/s).
pub const AT_REST_SPEED: f64 = 1e-4;

/// How the compaction history is carried (scene keys `numerics.compaction_strain`,
/// `numerics.compaction_step`, `numerics.compaction_gates`). The default is
/// mesoshock's own model; all three on is the iSALE-like one (docs/physics.md §3.10).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CompactionHistory {
    /// One compaction strain per cell, shared by every material (chondrules
    /// included) and remapped as the matter's reference density
    /// ([`MaterialState::advect_cell_strain`]), instead of one per porous material.
    pub cell_strain: bool,
    /// A state on the less compacted side of the master curve compacts from its
    /// present α along the local slope ([`crate::porosity::EpsAlpha::update_along_local_slope`])
    /// instead of returning to the curve.
    pub local_slope: bool,
    /// Compaction only where the cell's pressure is positive and the cell moves
    /// faster than [`AT_REST_SPEED`]; the strain still accumulates elsewhere.
    pub gates: bool,
}

/// What the gates of [`CompactionHistory::gates`] read: the cell pressure (Pa) of
/// the step's predictor and the level-0 node velocities (m/s).
pub struct GateFields<'a> {
    pub pressure: &'a [f64],
    pub xvel: &'a [f64],
    pub yvel: &'a [f64],
}

impl MaterialState {
    /// The compaction history's options; a per-cell strain field starts at 0.
    pub fn set_compaction_history(&mut self, g: &Grid, history: CompactionHistory) {
        self.porosity.history = history;
        let n = if history.cell_strain { g.len() } else { 0 };
        self.cell_strain0 = vec![0.0; n];
        self.cell_strain1 = vec![0.0; n];
        self.cell_scratch = [vec![0.0; n], vec![0.0; n]];
    }

    /// The per-cell compaction strain (level 0; empty unless `cell_strain`).
    pub fn cell_compaction_strain(&self) -> &[f64] {
        &self.cell_strain0
    }

    /// The solid's thermal expansion Γ₀/c₀² (kg/J) of material `m`, taken out of the
    /// strain that drives compaction; a per-cell strain takes it out of every
    /// material's share, porous or not.
    pub fn set_thermal_expansion(&mut self, m: usize, theta: f64) {
        self.porosity.thermal_expansion[m] = theta;
    }

    /// The compaction update of the options in [`CompactionHistory`]; the default
    /// options run [`MaterialState::compaction`] unchanged.
    pub fn compaction_with_history(&mut self, g: &Grid, gates: Option<GateFields<'_>>) {
        let history = self.porosity.history;
        if history == CompactionHistory::default() {
            return self.compaction(g);
        }
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        if history.cell_strain {
            self.cell_strain_increment(g);
        }
        let [d_cell, open, spare, _, _] = &mut self.scratch.tmp;
        let open = gate_openings(g, history.gates.then_some(gates).flatten(), open);
        let d_cell: &[f64] = d_cell;
        for m in 0..self.porosity.models.len() {
            let Some(ea) = self.porosity.models[m] else { continue };
            let step = |a: f64, eps: f64, d: f64| if history.local_slope { ea.update_along_local_slope(a, eps, d) } else { ea.update(a, eps, d) };
            let (vf, r0, r1, a0) = (&self.vf1[m], &self.rho0[m], &self.rho1[m], &self.alpha0[m]);
            let theta = self.porosity.thermal_expansion[m];
            let (u0, u1) = (&self.e0[m], &self.e1[m]);
            // The strain the step reads: the cell's, or the material's own.
            let (eps0, own) = if history.cell_strain { (&self.cell_strain0, false) } else { (&self.epsv0[m], true) };
            let outs: [&mut [f64]; 2] = if own { [&mut self.alpha1[m], &mut self.epsv1[m]] } else { [&mut self.alpha1[m], &mut spare[..]] };
            par_rows(g, outs, all.0, all.1, |r, [a1, e1]| {
                let (vf, r0, r1, a0, eps0, open) = (r.at(vf, 0), r.at(r0, 0), r.at(r1, 0), r.at(a0, 0), r.at(eps0, 0), open.map(|o| r.at(o, 0)));
                let (u0, u1, d_cell) = (r.at(u0, 0), r.at(u1, 0), r.at(d_cell, 0));
                for c in 0..r.n {
                    let present = vf[c] > F_EPS && r1[c] > 0.0 && r0[c] > 0.0;
                    let d_eps = if !present {
                        0.0
                    } else if own {
                        (r0[c] / r1[c]).ln() - theta * (u1[c] - u0[c])
                    } else {
                        d_cell[c]
                    };
                    let gated_off = open.is_some_and(|o| o[c] == 0.0);
                    a1[c] = if present && !gated_off { step(a0[c], eps0[c], d_eps) } else { a0[c] };
                    e1[c] = eps0[c] + d_eps;
                }
            });
        }
        if history.cell_strain {
            let eps0 = &self.cell_strain0;
            par_rows(g, [&mut self.cell_strain1], all.0, all.1, |r, [e1]| {
                let (eps0, d) = (r.at(eps0, 0), r.at(d_cell, 0));
                for c in 0..r.n {
                    e1[c] = eps0[c] + d[c];
                }
            });
        }
    }

    /// The cell's compaction strain increment into `scratch.tmp[0]`: the volumetric
    /// strain of the matter in the cell, ln(ΣV¹_m/ΣV⁰_m) with V_m = M_m/ρ_m (the
    /// void's share of the cell's volume change left out), less the solids' thermal
    /// expansion Σ f_m θ_m Δe_m/Σ f_m (SALEc-2D's volume-fraction weighting); 0 where
    /// the cell holds no matter.
    fn cell_strain_increment(&mut self, g: &Grid) {
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        let nm = self.count();
        let (vf, r0, r1, u0, u1, theta) = (&self.vf0, &self.rho0, &self.rho1, &self.e0, &self.e1, &self.porosity.thermal_expansion);
        par_rows(g, [&mut self.scratch.tmp[0]], all.0, all.1, |r, [d]| {
            for c in 0..r.n {
                let (mut f_sum, mut v_ratio, mut thermal) = (0.0, 0.0, 0.0);
                for m in 0..nm {
                    let k = r.start + c;
                    let f = vf[m][k];
                    if f > F_EPS && r0[m][k] > 0.0 && r1[m][k] > 0.0 {
                        f_sum += f;
                        v_ratio += f * r0[m][k] / r1[m][k];
                        thermal += f * theta[m] * (u1[m][k] - u0[m][k]);
                    }
                }
                d[c] = if f_sum > 0.0 { (v_ratio / f_sum).ln() - thermal / f_sum } else { 0.0 };
            }
        });
    }

    /// Before a remap sweep: the matter's reference density W = ρ_matter e^{ε} and
    /// its volume fraction Σ f_m of every cell the sweep reads (ρ_matter = Σ f_m ρ_m /
    /// Σ f_m), into the cell strain's scratch, from the level-1 state.
    pub fn cell_strain_before_sweep(&mut self, g: &Grid, dir: super::Direction) {
        if self.cell_strain1.is_empty() {
            return;
        }
        let nm = self.count();
        let (vf, rho, eps) = (&self.vf1, &self.rho1, &self.cell_strain1);
        let (na, nc) = super::advec_cell::extents(g, dir);
        let (ir, jr) = super::advec_cell::spans(dir, (-1, na), (0, nc - 1));
        let [w, f_matter] = &mut self.cell_scratch;
        par_rows(g, [&mut w[..], &mut f_matter[..]], ir, jr, |r, [w, f_matter]| {
            let eps = r.at(eps, 0);
            for c in 0..r.n {
                let k = r.start + c;
                let (mut f, mut mass) = (0.0, 0.0);
                for m in 0..nm {
                    let fm = vf[m][k];
                    if fm > F_EPS {
                        f += fm;
                        mass += fm * rho[m][k];
                    }
                }
                (w[c], f_matter[c]) = if f > 0.0 { (mass / f * eps[c].exp(), f) } else { (0.0, 0.0) };
            }
        });
    }

    /// One remap sweep of the per-cell compaction strain, after the materials' sweep:
    /// the matter's reference density W (from [`MaterialState::cell_strain_before_sweep`])
    /// moves by the matter's volume fluxes (Σ_m of the materials') at donor values, and
    /// ε = ln(W/ρ_matter) with the matter's new density, as §3.9 does per material. For
    /// a Lagrangian parcel W is its initial density, so the strain stays consistent
    /// with the remapped density; in a pure cell this is the material's own strain.
    /// An emptied cell keeps 0.
    pub fn advect_cell_strain(&mut self, g: &Grid, dir: super::Direction, pre: &[f64], post: &[f64], rho_cell: &[f64]) {
        if self.cell_strain1.is_empty() {
            return;
        }
        let d = dir.offset(g);
        let di = match dir {
            super::Direction::X => 0,
            super::Direction::Y => 1,
        };
        let (na, nc) = super::advec_cell::extents(g, dir);
        let (ir, jr) = super::advec_cell::spans(dir, (0, na - 1), (0, nc - 1));
        let fluxes = &self.scratch.vflux[di];
        let [w, f_matter] = &self.cell_scratch;
        let eps = &self.cell_strain1;
        par_rows(g, [&mut self.scratch.tmp[0]], ir, jr, |r, [out]| {
            let (pre, post, rho, f_matter, eps) = (r.at(pre, 0), r.at(post, 0), r.at(rho_cell, 0), r.at(f_matter, 0), r.at(eps, 0));
            let w = [r.at(w, -d), r.at(w, 0), r.at(w, d)];
            for c in 0..r.n {
                let k = r.start + c;
                let (f_in, f_out) = fluxes.iter().fold((0.0, 0.0), |(a, b), fv| (a + fv[k], b + fv[(k as isize + d) as usize]));
                let v_pre = f_matter[c] * pre[c];
                let v = v_pre + f_in - f_out;
                let w_in = pick(f_in > 0.0, w[0][c], w[1][c]);
                let w_out = pick(f_out > 0.0, w[1][c], w[2][c]);
                let w_new = (w[1][c] * v_pre + f_in * w_in - f_out * w_out) / v;
                let mass = rho[c] * post[c];
                out[c] = if v > 0.0 && mass > 0.0 && w_new > 0.0 {
                    (w_new * v / mass).ln()
                } else if mass > 0.0 {
                    eps[c]
                } else {
                    0.0
                };
            }
        });
        commit(g, &mut self.cell_strain1, &mut self.scratch.tmp[0], ir, jr);
    }
}

/// 1 where the gates let a cell compact, 0 where not, into `out`; None (every cell
/// open) without gates. Cell speed: the mean of its four nodes' velocities.
fn gate_openings<'a>(g: &Grid, gates: Option<GateFields<'_>>, out: &'a mut Vec<f64>) -> Option<&'a [f64]> {
    let gates = gates?;
    let s = g.stride() as isize;
    let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
    par_rows(g, [&mut out[..]], all.0, all.1, |r, [o]| {
        let p = r.at(gates.pressure, 0);
        let (u, v) = (
            [r.at(gates.xvel, 0), r.at(gates.xvel, 1), r.at(gates.xvel, s), r.at(gates.xvel, s + 1)],
            [r.at(gates.yvel, 0), r.at(gates.yvel, 1), r.at(gates.yvel, s), r.at(gates.yvel, s + 1)],
        );
        for c in 0..r.n {
            let (uc, vc) = (0.25 * (u[0][c] + u[1][c] + u[2][c] + u[3][c]), 0.25 * (v[0][c] + v[1][c] + v[2][c] + v[3][c]));
            o[c] = f64::from(u8::from(p[c] > 0.0 && uc * uc + vc * vc > AT_REST_SPEED * AT_REST_SPEED));
        }
    });
    Some(&out[..])
}

impl super::Solver {
    /// Reads the porous materials' f¹, ρ⁰, ρ¹, e⁰, e¹, α⁰, ε_v⁰ (or the cell's
    /// strain and every material's f⁰, ρ⁰, ρ¹, e⁰, e¹), and for the gates the cell
    /// pressure and the level-0 node velocities. Writes their α¹ and ε_v¹ (or the
    /// cell's strain) with their halos.
    pub(super) fn stage_compaction(&mut self) {
        let s = &self.state;
        let g = &s.grid;
        let mats = self.materials.as_mut().expect("compaction runs with per-material state");
        mats.compaction_with_history(g, Some(GateFields { pressure: &s.pressure, xvel: &s.xvel0, yvel: &s.yvel0 }));
        for a in mats.alpha1.iter_mut().chain(mats.epsv1.iter_mut()).filter(|a| !a.is_empty()) {
            self.bc.fill_cells(g, a);
        }
        if !mats.cell_strain1.is_empty() {
            self.bc.fill_cells(g, &mut mats.cell_strain1);
        }
    }
}
