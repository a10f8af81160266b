//! Several materials in one grid (docs/physics.md §2): per-material volume fraction,
//! density and specific internal energy in every cell, void as a massless phase
//! (its fraction is what the materials leave, 1 − Σ f_m), per-material pressure and
//! sound speed from each material's own EOS, and the mixed-cell closure of the
//! Lagrangian step.
//!
//! Closure (`mixed_pdv`): the cell's volume change goes to its materials at equal
//! volumetric strain (iSALE/SALEc default, §2.3a). Where the cell holds void, a
//! compression first closes the void (gaps close before rock is squeezed) and an
//! expansion goes to the materials while their partial pressure is positive, else
//! into the void. Each material's energy changes by −(P_m + q) ΔV_m, so it stays on
//! its own isentrope. In void-free cells this is exactly compatible with the nodal
//! forces (which use the partial pressure Σ f_m P_m); in cells with void the
//! difference is the work of the void phase and shows in the reported energy drift.
//!
//! Tension (`insert_void`): a material with a minimum pressure P_min that falls below
//! it is compacted at constant mass and specific energy until P_m = P_min; the
//! volume it gives up becomes void (SALEc `calculate_state_correct`). This is how
//! spall and free surfaces open space in the grid.

use super::kernel::{par_rows, pick};
use crate::eos::table::TableHint;
use crate::eos::{Eos, EquationOfState};
use crate::grid::Grid;
use crate::porosity::EpsAlpha;

/// Volume fraction below which a material counts as absent.
pub const F_EPS: f64 = 1e-12;

/// Volume fraction below which a material's own state in a cell is not reported: the
/// per-material output fields hold NaN there and tracers record nothing. A sliver's
/// density and pressure under the mixed-cell closure are not a state of the material
/// (a chondrule sliver can read thousands of GPa), though the sliver itself is kept
/// and conserved.
pub const ABSENT_FRACTION: f64 = 1e-6;

/// How mixed cells share a step among their materials (scene keys
/// `numerics.interface`, `numerics.mixed_cell_closure`, `numerics.mixed_cell_work`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MixedCellModel {
    /// Youngs PLIC (true) or donor-cell fractions (false) for mixed donors.
    pub plic: bool,
    /// Pressure-relaxation iterations after the equal-strain step (0 = off).
    pub relax_iterations: u32,
    /// Every material of a void-free mixed cell does its P dV work against the cell's
    /// partial pressure instead of its own (SALEc-2D's choice; for comparison).
    pub cell_work: bool,
}

impl Default for MixedCellModel {
    fn default() -> Self {
        Self { plic: true, relax_iterations: 0, cell_work: false }
    }
}

/// The ε–α compaction model of each material (None: non-porous) and the thermal
/// volumetric expansion per unit specific energy, Γ₀/c₀² (kg/J), of each porous
/// material's solid at its reference state: the part Γ₀Δe/c₀² of a step's volumetric
/// strain that is the solid's thermal expansion, not pore collapse, is left out of the
/// strain that drives compaction (0: no correction).
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct PorosityModels {
    pub(super) models: Vec<Option<EpsAlpha>>,
    pub(super) thermal_expansion: Vec<f64>,
    /// How the compaction history is carried (`hydro::compaction`).
    pub(super) history: super::compaction::CompactionHistory,
}

/// Working arrays of the remap, rebuilt every sweep: nothing here carries physics
/// from one cycle to the next except the last sweeps' volume fluxes, which the
/// material-flux tracers of the same cycle move with.
#[derive(serde::Serialize, serde::Deserialize)]
pub(super) struct Scratch {
    /// Arrays of cell shape (per call).
    pub(super) tmp: [Vec<f64>; 5],
    /// PLIC half-planes of each phase (materials, then void) in mixed cells.
    pub(super) planes: Vec<Vec<super::interface::HalfPlane>>,
    /// Mixed-cell flags of the current sweep (1 = more than one phase present).
    pub(super) mixed: Vec<u8>,
    /// Per-material face volume fluxes (m² per unit depth) of the last x sweep
    /// (`[0]`) and y sweep (`[1]`), positive along +x / +y: what the
    /// material-flux tracers move with.
    pub(super) vflux: [Vec<Vec<f64>>; 2],
    /// Per-material mass (kg/m) and energy (J/m) face fluxes of the current sweep.
    pub(super) mflux: Vec<Vec<f64>>,
    pub(super) eflux: Vec<Vec<f64>>,
}

/// The materials of a multi-material grid: their state in every cell, owned by the
/// solver (other layers read it through accessors, and the scene set-up writes the
/// initial level through [`MaterialState::level0_mut`]); the closure models that
/// act on it (mixed cells, porosity, strength); and the remap's scratch.
///
/// Per-material fields exist at the start of the cycle (`0`) and during the step (`1`).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct MaterialState {
    pub(super) names: Vec<String>,
    /// Not in a checkpoint: rebuilt from the scene, whose hash the checkpoint holds.
    #[serde(skip)]
    pub(super) eos: Vec<Eos>,
    /// Minimum (most tensile) pressure of each material (Pa), if it can fail.
    pub(super) min_pressure: Vec<Option<f64>>,
    pub(super) vf0: Vec<Vec<f64>>,
    pub(super) rho0: Vec<Vec<f64>>,
    pub(super) e0: Vec<Vec<f64>>,
    pub(super) vf1: Vec<Vec<f64>>,
    pub(super) rho1: Vec<Vec<f64>>,
    pub(super) e1: Vec<Vec<f64>>,
    /// Per-material pressure (Pa) and sound speed (m/s).
    pub(super) p: Vec<Vec<f64>>,
    pub(super) c: Vec<Vec<f64>>,
    /// Per-material temperature (K) of level `0`, from the same EOS lookup as `p` and
    /// `c`; kept only when something reads it (strength, tracers), else left at zero.
    pub(super) t: Vec<Vec<f64>>,
    /// Tracers read `t` (set by the solver when tracers are attached).
    pub(super) temperature_for_tracers: bool,
    /// Distension α = ρ_s/ρ of porous materials at both levels (empty arrays for
    /// non-porous materials).
    pub(super) alpha0: Vec<Vec<f64>>,
    pub(super) alpha1: Vec<Vec<f64>>,
    /// Volumetric strain ε_v = ln(V/V₀) ≤ 0 in compression (dimensionless) of porous
    /// materials at both levels, the history variable of the ε–α model.
    pub(super) epsv0: Vec<Vec<f64>>,
    pub(super) epsv1: Vec<Vec<f64>>,
    /// The per-cell compaction strain shared by all materials at both levels, when
    /// the compaction history carries one (`hydro::compaction`); else empty.
    pub(super) cell_strain0: Vec<f64>,
    pub(super) cell_strain1: Vec<f64>,
    /// The remap's working arrays for the cell strain (`hydro::compaction`).
    pub(super) cell_scratch: [Vec<f64>; 2],
    /// Tension events (void insertions) so far.
    pub(super) void_insertions: u64,
    pub(super) closure: MixedCellModel,
    pub(super) porosity: PorosityModels,
    /// Cell deviatoric stress, damage and plastic strain, when a material has strength.
    pub(super) stress: Option<super::strength_stage::StressState>,
    pub(super) scratch: Scratch,
}

/// Mutable views of one level of the per-material fields, for writing an initial
/// state (scene set-up, seeded test states). Halos are the writer's to refill.
pub struct LevelMut<'a> {
    pub vf: &'a mut [Vec<f64>],
    pub rho: &'a mut [Vec<f64>],
    pub e: &'a mut [Vec<f64>],
}

impl MaterialState {
    /// Zeroed per-material arrays on `g`.
    pub fn new(g: &Grid, names: Vec<String>, eos: Vec<Eos>, min_pressure: Vec<Option<f64>>, closure: MixedCellModel) -> Self {
        let m = names.len();
        let z = || (0..m).map(|_| vec![0.0; g.len()]).collect::<Vec<_>>();
        Self {
            names,
            eos,
            min_pressure,
            vf0: z(),
            rho0: z(),
            e0: z(),
            vf1: z(),
            rho1: z(),
            e1: z(),
            p: z(),
            c: z(),
            t: z(),
            temperature_for_tracers: false,
            alpha0: vec![Vec::new(); m],
            alpha1: vec![Vec::new(); m],
            epsv0: vec![Vec::new(); m],
            epsv1: vec![Vec::new(); m],
            cell_strain0: Vec::new(),
            cell_strain1: Vec::new(),
            cell_scratch: [Vec::new(), Vec::new()],
            void_insertions: 0,
            closure,
            porosity: PorosityModels { models: vec![None; m], thermal_expansion: vec![0.0; m], history: Default::default() },
            stress: None,
            scratch: Scratch {
                tmp: [vec![0.0; g.len()], vec![0.0; g.len()], vec![0.0; g.len()], vec![0.0; g.len()], vec![0.0; g.len()]],
                planes: (0..=m).map(|_| vec![super::interface::HalfPlane { nx: 0.0, ny: 0.0, d: 0.0 }; g.len()]).collect(),
                mixed: vec![0; g.len()],
                vflux: [z(), z()],
                mflux: z(),
                eflux: z(),
            },
        }
    }

    /// The materials' names, in material order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The equation of state of each material.
    pub fn equations_of_state(&self) -> &[Eos] {
        &self.eos
    }

    /// The equations of state, to replace a material's (own table copies, a restored run).
    pub fn equations_of_state_mut(&mut self) -> &mut [Eos] {
        &mut self.eos
    }

    /// Takes the equations of state of `fresh`, the same materials built from the
    /// scene (a checkpoint holds no tables, only their hash).
    pub fn restore_equations_of_state(&mut self, fresh: MaterialState) {
        self.eos = fresh.eos;
    }

    /// Whether material `m` is porous (ε–α).
    pub fn is_porous(&self, m: usize) -> bool {
        self.porosity.models[m].is_some()
    }

    /// Volume fraction of material `m` in every cell (level 0, halos included).
    pub fn volume_fraction(&self, m: usize) -> &[f64] {
        &self.vf0[m]
    }

    /// Density (kg/m³) of material `m` in every cell (level 0); meaningless where absent.
    pub fn density(&self, m: usize) -> &[f64] {
        &self.rho0[m]
    }

    /// Specific internal energy (J/kg) of material `m` in every cell (level 0).
    pub fn specific_energy(&self, m: usize) -> &[f64] {
        &self.e0[m]
    }

    /// Pressure (Pa) of material `m` in every cell, from the last EOS evaluation.
    pub fn pressure(&self, m: usize) -> &[f64] {
        &self.p[m]
    }

    /// Sound speed (m/s) of material `m` in every cell, from the last EOS evaluation.
    pub fn sound_speed(&self, m: usize) -> &[f64] {
        &self.c[m]
    }

    /// Temperature (K) of material `m` in every cell, from the last level-0 EOS
    /// evaluation; zero unless strength or tracers need it.
    pub fn temperature(&self, m: usize) -> &[f64] {
        &self.t[m]
    }

    /// Distension α of material `m` in every cell (level 0); empty if non-porous.
    pub fn distension_field(&self, m: usize) -> &[f64] {
        &self.alpha0[m]
    }

    /// Volumetric strain ε_v of the ε–α model of material `m` in every cell (level 0);
    /// empty if non-porous.
    pub fn volumetric_strain(&self, m: usize) -> &[f64] {
        &self.epsv0[m]
    }

    /// The level-0 fields to write an initial state into.
    pub fn level0_mut(&mut self) -> LevelMut<'_> {
        LevelMut { vf: &mut self.vf0, rho: &mut self.rho0, e: &mut self.e0 }
    }

    /// The step's level-1 fields, to drive one stage on its own (a test that feeds
    /// the `compaction` stage a strain history); the cycle writes them itself.
    pub fn level1_mut(&mut self) -> LevelMut<'_> {
        LevelMut { vf: &mut self.vf1, rho: &mut self.rho1, e: &mut self.e1 }
    }

    /// The strength model's stress state, if any material has strength.
    pub fn stress(&self) -> Option<&super::strength_stage::StressState> {
        self.stress.as_ref()
    }

    /// Gives the materials strength (deviatoric stress, damage, plastic strain).
    pub fn set_strength(&mut self, stress: super::strength_stage::StressState) {
        self.stress = Some(stress);
    }

    /// Tension failures (void insertions) so far.
    pub fn void_insertions(&self) -> u64 {
        self.void_insertions
    }

    pub fn count(&self) -> usize {
        self.names.len()
    }

    /// Bytes held by the per-material fields, fluxes, interface planes and scratch.
    pub fn memory_bytes(&self) -> usize {
        let f = |v: &[Vec<f64>]| v.iter().map(|a| a.capacity() * 8).sum::<usize>();
        let per_material = [&self.vf0, &self.rho0, &self.e0, &self.vf1, &self.rho1, &self.e1, &self.p, &self.c, &self.t]
            .iter()
            .chain([&self.scratch.vflux[0], &self.scratch.vflux[1], &self.scratch.mflux, &self.scratch.eflux].iter())
            .chain([&self.alpha0, &self.alpha1, &self.epsv0, &self.epsv1].iter())
            .map(|v| f(v))
            .sum::<usize>();
        let planes = self.scratch.planes.iter().map(|p| p.capacity() * std::mem::size_of::<super::interface::HalfPlane>()).sum::<usize>();
        let cell_strain =
            [&self.cell_strain0, &self.cell_strain1, &self.cell_scratch[0], &self.cell_scratch[1]].iter().map(|a| a.capacity() * 8).sum::<usize>();
        per_material + planes + cell_strain + f(&self.scratch.tmp) + self.scratch.mixed.capacity() + self.stress.as_ref().map_or(0, |s| s.memory_bytes())
    }

    /// Makes material `m` porous with the ε–α model; α starts at α0, ε_v at 0.
    /// `thermal_expansion` is its solid's Γ₀/c₀² (kg/J), or 0 to drive compaction with
    /// the whole volumetric strain ([`PorosityModels`]).
    pub fn set_porous(&mut self, g: &Grid, m: usize, model: EpsAlpha, thermal_expansion: f64) {
        self.alpha0[m] = vec![model.alpha0; g.len()];
        self.alpha1[m] = vec![model.alpha0; g.len()];
        self.epsv0[m] = vec![0.0; g.len()];
        self.epsv1[m] = vec![0.0; g.len()];
        self.porosity.models[m] = Some(model);
        self.porosity.thermal_expansion[m] = thermal_expansion;
    }

    /// Distension α of material `m` in cell `k` (level 0; 1 if non-porous).
    pub fn distension(&self, m: usize, k: usize) -> f64 {
        self.alpha0[m].get(k).copied().unwrap_or(1.0)
    }

    /// Pressure P = P_s(αρ, e)/α (Pa) of material `m` in cell `k` (level 0).
    pub fn material_pressure(&self, m: usize, k: usize) -> f64 {
        porous_state(&self.eos[m], self.porosity.models[m].as_ref(), self.rho0[m][k], self.e0[m][k], self.distension(m, k)).0
    }

    /// Temperature (K) of material `m` in cell `k` (level 0): that of its solid at
    /// ρ_s = αρ for a porous material (docs/physics.md §3.5).
    pub fn material_temperature(&self, m: usize, k: usize) -> f64 {
        use crate::eos::EquationOfState;
        self.eos[m].temperature(self.distension(m, k) * self.rho0[m][k], self.e0[m][k])
    }

    /// Whether any material is porous (the `compaction` stage runs).
    pub fn any_porous(&self) -> bool {
        self.porosity.models.iter().any(Option::is_some)
    }

    /// Per-material P, c (level `0` fields) and the cell's partial pressure
    /// Σ f_m P_m and sound speed max_m c_m (over present materials).
    pub fn eos(&mut self, g: &Grid, p_cell: &mut [f64], c_cell: &mut [f64]) {
        let with_t = self.needs_temperature();
        for m in 0..self.count() {
            let (vf, rho, e, eos, alpha) = (&self.vf0[m], &self.rho0[m], &self.e0[m], &self.eos[m], &self.alpha0[m]);
            let ea = self.porosity.models[m].as_ref();
            let fields = (&vf[..], &rho[..], &e[..], &alpha[..]);
            if with_t {
                crate::with_eos!(eos, model => present_rows(g, fields, [&mut self.p[m], &mut self.c[m], &mut self.t[m]], |rho, e, alpha, hint| {
                    porous_state_t(model, ea, rho, e, alpha, hint).into()
                }));
            } else {
                crate::with_eos!(eos, model => present_rows(g, fields, [&mut self.p[m], &mut self.c[m]], |rho, e, alpha, hint| {
                    porous_state_hinted(model, ea, rho, e, alpha, hint).into()
                }));
            }
        }
        self.cell_pressure(g, false, p_cell, c_cell);
    }

    /// Whether level-0 temperatures are kept (strength softening or tracers read them).
    pub fn needs_temperature(&self) -> bool {
        self.stress.is_some() || self.temperature_for_tracers
    }

    /// Tension cut-off by void insertion; returns how many cells failed, and for each
    /// failure that changed a cell its material, index and level-0 fraction and
    /// density before (the level is changed in place).
    pub fn insert_void(&mut self, g: &Grid) -> (u64, Vec<(usize, usize, f64, f64)>) {
        use rayon::prelude::*;
        let mut events = 0;
        let mut before = Vec::new();
        let with_t = self.needs_temperature();
        for m in 0..self.count() {
            let fixed = self.min_pressure[m];
            let stress = self.stress.as_ref();
            if fixed.is_none() && stress.is_none_or(|s| s.params[m].is_none()) {
                continue;
            }
            // A stated limit, else the strength model's tension cut-off at the cell's damage.
            let pmin_at = |k: usize| fixed.or_else(|| stress.and_then(|s| s.min_pressure(m, k))).unwrap_or(f64::NEG_INFINITY);
            let (vf, rho, e, p, eos) = (&self.vf0[m], &self.rho0[m], &self.e0[m], &self.p[m], &self.eos[m]);
            let (ea, alpha) = (self.porosity.models[m].as_ref(), &self.alpha0[m]);
            // Rows in parallel, collected in row order: the same list for any thread count.
            let (ir, jr) = g.clip((0, g.nx as isize - 1), (0, g.ny as isize - 1));
            let n = (ir.1 - ir.0 + 1).max(0) as usize;
            let failed: Vec<(usize, [f64; 4])> = (jr.0..=jr.1)
                .into_par_iter()
                .flat_map_iter(|j| {
                    // Every limit is ≤ 0 (a stated one by validation, the strength
                    // model's by construction), so a cell in compression needs none:
                    // a scan of the row's windows finds the few in tension.
                    let start = g.c(ir.0, j);
                    let (vf_row, p_row) = (&vf[start..][..n], &p[start..][..n]);
                    (0..n).filter(move |&i| !(vf_row[i] <= F_EPS || p_row[i] >= 0.0)).map(move |i| start + i)
                })
                .filter_map(|k| {
                    let pmin = pmin_at(k);
                    if p[k] >= pmin {
                        return None;
                    }
                    let a = alpha.get(k).copied().unwrap_or(1.0);
                    let rho_new = relax_to_pressure(eos, ea, a, rho[k], e[k], pmin);
                    let t = if with_t { eos.temperature(a * rho_new, e[k]) } else { 0.0 };
                    Some((k, [vf[k] * rho[k] / rho_new, rho_new, pmin, t]))
                })
                .collect();
            events += failed.len() as u64;
            // A cell held at its limit fails again every cycle without changing (the
            // same density from the same state).
            before.extend(
                failed
                    .iter()
                    .filter(|(k, [f, r, ..])| f.to_bits() != vf[*k].to_bits() || r.to_bits() != rho[*k].to_bits())
                    .map(|&(k, _)| (m, k, vf[k], rho[k])),
            );
            for (k, [f, r, pmin, t]) in failed {
                self.vf0[m][k] = f;
                self.rho0[m][k] = r;
                self.p[m][k] = pmin;
                if with_t {
                    self.t[m][k] = t;
                }
            }
        }
        self.void_insertions += events;
        (events, before)
    }

    /// Recomputes the cell's partial pressure and sound speed from per-material values.
    pub fn cell_pressure(&self, g: &Grid, level1: bool, p_cell: &mut [f64], c_cell: &mut [f64]) {
        let (vf, rho) = if level1 { (&self.vf1, &self.rho1) } else { (&self.vf0, &self.rho0) };
        let (p, c, nm) = (&self.p, &self.c, self.count());
        par_rows(g, [p_cell, c_cell], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [p_cell, c_cell]| {
            let (vf, rho, p, c) = (r.at_each(vf, 0), r.at_each(rho, 0), r.at_each(p, 0), r.at_each(c, 0));
            for start in (0..r.n).step_by(BLOCK) {
                let len = BLOCK.min(r.n - start);
                partial_pressure(&vf[..nm], &rho, &p, &c, start, &mut p_cell[start..][..len], &mut c_cell[start..][..len]);
            }
        });
    }

    /// Mixed-cell Lagrangian update (module docs): from level `0` and the cell volume
    /// change `dv` (m² per unit depth) to level `1`, with fractions relative to the
    /// Lagrangian cell volume V + ΔV. `p_m` are the pressures used for the work.
    /// `work` (J/m per cell, e.g. of anti-hourglass forces) is shared as the same
    /// specific heat by the cell's materials (`rho_cell`: the mean density).
    /// `p_cell` is the cells' partial pressure of the same level as `p_m`: with
    /// [`MixedCellModel::cell_work`] every material of a void-free cell works against it.
    #[allow(clippy::too_many_arguments)]
    pub fn mixed_pdv(&mut self, g: &Grid, dv: &[f64], q: &[f64], work: Option<&[f64]>, rho_cell: &[f64], p_cell: &[f64]) {
        let vol = g.cell_volume();
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        let nm = self.count();
        for m in 0..nm {
            let (vf0, p_all) = (&self.vf0, &self.p);
            let (rho, e, p, c) = (&self.rho0[m][..], &self.e0[m][..], &self.p[m][..], &self.c[m][..]);
            let p_work_src = if self.closure.cell_work { p_cell } else { p };
            par_rows(g, [&mut self.rho1[m], &mut self.e1[m], &mut self.vf1[m]], all.0, all.1, |r, [rho_new, e_new, vf_new]| {
                let fr = r.at_each(vf0, 0);
                let (own, rho, e, p, c, dv, q) = (fr[m], r.at(rho, 0), r.at(e, 0), r.at(p, 0), r.at(c, 0), r.at(dv, 0), r.at(q, 0));
                let p_work = r.at(p_work_src, 0);
                let heat = work.map(|w| (r.at(w, 0), r.at(rho_cell, 0)));
                for start in (0..r.n).step_by(BLOCK) {
                    let len = BLOCK.min(r.n - start);
                    let (fsum, mut heat_of) = (fraction_sum(&fr[..nm], start, len), [0.0; BLOCK]);
                    if let Some((w, rho_cell)) = heat {
                        let (w, rho_cell, heat_of) = (&w[start..][..len], &rho_cell[start..][..len], &mut heat_of[..len]);
                        for i in 0..len {
                            heat_of[i] = pick(rho_cell[i] > 0.0, w[i] / (rho_cell[i] * vol), 0.0);
                        }
                    }
                    // Every cell as if it held no void (selected, so the loop vectorises) ...
                    for i in 0..len {
                        let k = start + i;
                        let (vm, dvk) = (own[k] * vol, dv[k]);
                        let vnew = (vm + own[k] / fsum[i] * dvk).max(0.5 * vm);
                        let dvm = vnew - vm;
                        let present = (rho[k] * vm / vnew, e[k] + heat_of[i] - (p_work[k] + q[k]) * dvm / (rho[k] * vm), vnew / (vol + dvk));
                        (rho_new[k], e_new[k], vf_new[k]) = if vm <= F_EPS * vol { (rho[k], e[k], vm / (vol + dvk)) } else { present };
                    }
                    // ... then the cells that hold the material and void.
                    if !fsum[..len].iter().fold(false, |any, &f| any | (1.0 - f > 1e-9)) {
                        continue;
                    }
                    for i in 0..len {
                        let k = start + i;
                        let (vm, dvk) = (own[k] * vol, dv[k]);
                        if vm <= F_EPS * vol || 1.0 - fsum[i] <= 1e-9 {
                            continue;
                        }
                        let release = || release_volume(vm, p[k], rho[k], c[k]);
                        let pm = || (0..nm).fold(-0.0, |a, n| a + fr[n][k] * p_all[n][r.start + k]);
                        let vnew = (vm + void_cell_share(own[k], fsum[i], vol, dvk, pm, release)).max(0.5 * vm);
                        let dvm = vnew - vm;
                        let p_work = if dvk > 0.0 && dvm > 0.0 { release_work_pressure(p[k], rho[k], c[k], dvm / vm) } else { p[k] };
                        (rho_new[k], e_new[k], vf_new[k]) = (rho[k] * vm / vnew, e[k] + heat_of[i] - (p_work + q[k]) * dvm / (rho[k] * vm), vnew / (vol + dvk));
                    }
                }
            });
        }
    }

    /// Per-material P, c at level `1` (after the predictor).
    pub fn eos_level1(&mut self, g: &Grid) {
        for m in 0..self.count() {
            let (vf, rho, e, eos, alpha) = (&self.vf1[m], &self.rho1[m], &self.e1[m], &self.eos[m], &self.alpha0[m]);
            let ea = self.porosity.models[m].as_ref();
            crate::with_eos!(eos, model => present_rows(g, (vf, rho, e, alpha), [&mut self.p[m], &mut self.c[m]], |rho, e, alpha, hint| {
                porous_state_hinted(model, ea, rho, e, alpha, hint).into()
            }));
        }
    }

    /// Cell mean density and specific energy from level-`1` materials.
    pub fn means_level1(&self, g: &Grid, rho_cell: &mut [f64], e_cell: &mut [f64]) {
        let (vf, rho, e) = (&self.vf1, &self.rho1, &self.e1);
        let nm = self.count();
        par_rows(g, [rho_cell, e_cell], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [rho_cell, e_cell]| {
            // Material by material, summing in material order as a per-cell loop
            // would, so that the loops vectorise: rho_cell holds the mass, e_cell
            // the energy until the last loop.
            rho_cell.fill(0.0);
            e_cell.fill(0.0);
            for n in 0..nm {
                let (vf, rho, e) = (r.at(&vf[n], 0), r.at(&rho[n], 0), r.at(&e[n], 0));
                for i in 0..r.n {
                    let mass = vf[i] * rho[i];
                    rho_cell[i] += mass;
                    e_cell[i] += mass * e[i];
                }
            }
            for i in 0..r.n {
                e_cell[i] = if rho_cell[i] > 0.0 { e_cell[i] / rho_cell[i] } else { 0.0 };
            }
        });
    }

    /// The cell's level-1 density and energy from its materials', and the halos of
    /// the materials' f¹, ρ¹, e¹ (the callers fill the cell's).
    pub fn finish_level1(&mut self, g: &Grid, bc: &crate::bvals::Boundaries, rho_cell: &mut [f64], e_cell: &mut [f64]) {
        self.means_level1(g, rho_cell, e_cell);
        for a in self.vf1.iter_mut().chain(self.rho1.iter_mut()).chain(self.e1.iter_mut()) {
            bc.fill_cells(g, a);
        }
    }

    /// Pressure relaxation of void-free mixed cells (docs/physics.md §2.3 (b)), on level `1`:
    /// materials exchange volume δ_m = f_m (P_m − P*)/K_m, K_m = ρ_m c_m², with
    /// P* = Σ(f_m P_m/K_m)/Σ(f_m/K_m), so Σ δ_m = 0, and each does the work −P* δ_m
    /// (total energy unchanged). The step is scaled down where it would more than
    /// halve a material's volume. Linearised, so iterated.
    pub fn relax_pressures(&mut self, g: &Grid) {
        let nm = self.count();
        if self.closure.relax_iterations == 0 || nm < 2 {
            return;
        }
        let mut delta = vec![0.0; nm];
        let (ir, jr) = g.clip((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        for j in jr.0..=jr.1 {
            for i in ir.0..=ir.1 {
                let k = g.c(i, j);
                let present = (0..nm).filter(|&m| self.vf1[m][k] > F_EPS).count();
                let fsum: f64 = (0..nm).map(|m| self.vf1[m][k]).sum();
                if present < 2 || fsum < 1.0 - 1e-9 {
                    continue;
                }
                for _ in 0..self.closure.relax_iterations {
                    let (mut num, mut den) = (0.0, 0.0);
                    for m in 0..nm {
                        let f = self.vf1[m][k];
                        if f > F_EPS {
                            let kk = (self.rho1[m][k] * self.c[m][k] * self.c[m][k]).max(1e-30);
                            num += f * self.p[m][k] / kk;
                            den += f / kk;
                        }
                    }
                    let pstar = num / den;
                    let mut scale: f64 = 1.0;
                    for m in 0..nm {
                        let f = self.vf1[m][k];
                        delta[m] = if f > F_EPS { f * (self.p[m][k] - pstar) / (self.rho1[m][k] * self.c[m][k] * self.c[m][k]).max(1e-30) } else { 0.0 };
                        if delta[m] < -0.5 * f {
                            scale = scale.min(-0.5 * f / delta[m]);
                        }
                    }
                    for m in 0..nm {
                        let f = self.vf1[m][k];
                        if f <= F_EPS {
                            continue;
                        }
                        let d = scale * delta[m];
                        let fnew = f + d;
                        self.e1[m][k] -= pstar * d / (self.rho1[m][k] * f);
                        self.rho1[m][k] *= f / fnew;
                        self.vf1[m][k] = fnew;
                        let alpha = self.alpha0[m].get(k).copied().unwrap_or(1.0);
                        let (p, c) = porous_state(&self.eos[m], self.porosity.models[m].as_ref(), self.rho1[m][k], self.e1[m][k], alpha);
                        self.p[m][k] = p;
                        self.c[m][k] = c;
                    }
                }
            }
        }
    }

    /// Stage `compaction` (ε–α, docs/physics.md §3.4): each porous material's volumetric
    /// strain this step, Δε_v = ln(ρ⁰/ρ¹) of its bulk density, moves its distension
    /// along the history-robust ε–α curve; the pressure follows
    /// as P = P_s(αρ, e)/α and the heat of crushing comes from the P dV work already
    /// in e (§3.6). The solid's thermal strain θ (e¹ − e⁰), θ = Γ₀/c₀², is taken out
    /// of Δε_v first unless θ = 0 (`numerics.compaction_thermal_strain`, §3.4).
    pub fn compaction(&mut self, g: &Grid) {
        let all = ((0, g.nx as isize - 1), (0, g.ny as isize - 1));
        for m in 0..self.count() {
            let Some(ea) = self.porosity.models[m].clone() else { continue };
            let (vf, r0, r1, a0, e0) = (&self.vf1[m], &self.rho0[m], &self.rho1[m], &self.alpha0[m], &self.epsv0[m]);
            let theta = self.porosity.thermal_expansion.get(m).copied().unwrap_or(0.0);
            let (u0, u1) = (&self.e0[m], &self.e1[m]);
            par_rows(g, [&mut self.alpha1[m], &mut self.epsv1[m]], all.0, all.1, |r, [a1, e1]| {
                let (vf, r0, r1, a0, e0) = (r.at(vf, 0), r.at(r0, 0), r.at(r1, 0), r.at(a0, 0), r.at(e0, 0));
                let (u0, u1) = (r.at(u0, 0), r.at(u1, 0));
                for c in 0..r.n {
                    (a1[c], e1[c]) = if vf[c] <= F_EPS || r1[c] <= 0.0 || r0[c] <= 0.0 {
                        (a0[c], e0[c])
                    } else if theta == 0.0 {
                        let d_eps = (r0[c] / r1[c]).ln();
                        (ea.update(a0[c], e0[c], d_eps), e0[c] + d_eps)
                    } else {
                        let d_eps = (r0[c] / r1[c]).ln() - theta * (u1[c] - u0[c]);
                        (ea.update(a0[c], e0[c], d_eps), e0[c] + d_eps)
                    };
                }
            });
        }
    }

    /// Swaps levels after the remap.
    pub fn reset(&mut self) {
        std::mem::swap(&mut self.alpha0, &mut self.alpha1);
        std::mem::swap(&mut self.epsv0, &mut self.epsv1);
        std::mem::swap(&mut self.cell_strain0, &mut self.cell_strain1);
        std::mem::swap(&mut self.vf0, &mut self.vf1);
        std::mem::swap(&mut self.rho0, &mut self.rho1);
        std::mem::swap(&mut self.e0, &mut self.e1);
    }
}

/// `outs ← state(ρ, e, α, hint)` over the interior cells where a material of
/// fractions, densities, energies and distensions `(vf, rho, e, alpha)` is present,
/// zeros elsewhere; α = 1 where `alpha` is empty (a non-porous material). One table
/// search hint per row, so results do not depend on the thread count.
fn present_rows<const N: usize>(
    g: &Grid,
    (vf, rho, e, alpha): (&[f64], &[f64], &[f64], &[f64]),
    outs: [&mut [f64]; N],
    state: impl Fn(f64, f64, f64, &mut TableHint) -> [f64; N] + Sync,
) {
    par_rows(g, outs, (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, mut outs| {
        let (vf, rho, e) = (r.at(vf, 0), r.at(rho, 0), r.at(e, 0));
        let alpha = (!alpha.is_empty()).then(|| r.at(alpha, 0));
        let mut hint = TableHint::default();
        for c in 0..r.n {
            let v = if vf[c] > F_EPS { state(rho[c], e[c], alpha.map_or(1.0, |a| a[c]), &mut hint) } else { [0.0; N] };
            for (o, x) in outs.iter_mut().zip(v) {
                o[c] = x;
            }
        }
    });
}

/// Pressure and sound speed of a material of bulk density `rho` and distension
/// `alpha`: P = P_s(αρ, e)/α, c = c_s(αρ, e)·[1 + (χ−1)(α−1)/(α0−1)] (docs/physics.md §3.5,
/// Carroll & Holt 1972); the solid EOS alone for non-porous materials.
#[inline(always)]
pub fn porous_state<E: EquationOfState>(eos: &E, ea: Option<&EpsAlpha>, rho: f64, e: f64, alpha: f64) -> (f64, f64) {
    match ea {
        None => eos.pressure_sound(rho, e),
        Some(model) => {
            let (ps, cs) = eos.pressure_sound(alpha * rho, e);
            (ps / alpha, cs * model.sound_factor(alpha))
        }
    }
}

/// As [`porous_state`], with the temperature (K) of the solid at ρ_s = αρ from the
/// same lookup (docs/physics.md §3.5).
#[inline(always)]
pub fn porous_state_t<E: EquationOfState>(eos: &E, ea: Option<&EpsAlpha>, rho: f64, e: f64, alpha: f64, hint: &mut TableHint) -> (f64, f64, f64) {
    match ea {
        None => eos.pressure_sound_temperature_hinted(rho, e, hint),
        Some(model) => {
            let (ps, cs, t) = eos.pressure_sound_temperature_hinted(alpha * rho, e, hint);
            (ps / alpha, cs * model.sound_factor(alpha), t)
        }
    }
}

/// [`porous_state`] with a table search hint (same results).
#[inline(always)]
fn porous_state_hinted<E: EquationOfState>(eos: &E, ea: Option<&EpsAlpha>, rho: f64, e: f64, alpha: f64, hint: &mut TableHint) -> (f64, f64) {
    match ea {
        None => eos.pressure_sound_hinted(rho, e, hint),
        Some(model) => {
            let (ps, cs) = eos.pressure_sound_hinted(alpha * rho, e, hint);
            (ps / alpha, cs * model.sound_factor(alpha))
        }
    }
}

/// The cell's partial pressure Σ f_m P_m and its sound speed. With one material
/// present that material's c; in a mixed cell the sound speed of the equal-strain
/// closure (`mixed_pdv`), whose stiffness is the Voigt mean: c² = Σ f_m ρ_m c_m² /
/// Σ f_m ρ_m. Not max_m c_m: a sliver of 1e-11 of a chondrule squeezed with the
/// porous matrix it sits in reaches TPa and c ≈ 20 km/s, and the maximum let it set
/// the time step of the whole grid (a third of the matrix's) although it carries no
/// signal across the cell.
#[inline(always)]
fn partial_pressure(vf: &[&[f64]], rho: &[&[f64]], p: &[&[f64]], c: &[&[f64]], start: usize, p_cell: &mut [f64], c_cell: &mut [f64]) {
    // Material by material over a block of cells, summing in material order as a
    // per-cell loop would (adding 0.0 for an absent material leaves a sum that
    // starts at +0.0 unchanged), so that the loops vectorise.
    let len = p_cell.len();
    // `single`: the sound speed of the last material present, the cell's when only
    // one is. All of one length, so that the loops carry no bounds checks, and with
    // selects (`pick`) instead of conditional loads: either stops the vectoriser.
    let (mut stiffness, mut mass, mut present, mut single) = ([0.0; BLOCK], [0.0; BLOCK], [0u8; BLOCK], [0.0; BLOCK]);
    let (stiffness, mass, present, single, c_cell) = (&mut stiffness[..len], &mut mass[..len], &mut present[..len], &mut single[..len], &mut c_cell[..len]);
    p_cell.fill(0.0);
    for m in 0..vf.len() {
        let (f, rho, p, c) = (&vf[m][start..][..len], &rho[m][start..][..len], &p[m][start..][..len], &c[m][start..][..len]);
        for k in 0..len {
            let on = f[k] > F_EPS;
            p_cell[k] += pick(on, f[k] * p[k], 0.0);
            stiffness[k] += pick(on, f[k] * rho[k] * c[k] * c[k], 0.0);
            mass[k] += pick(on, f[k] * rho[k], 0.0);
            present[k] += u8::from(on);
            single[k] = pick(on, c[k], single[k]);
        }
    }
    for k in 0..len {
        c_cell[k] = match present[k] {
            0 => 0.0,
            1 => single[k],
            _ if mass[k] > 0.0 => (stiffness[k] / mass[k]).sqrt(),
            _ => c[..vf.len()].iter().map(|cm| cm[start + k]).fold(0.0, f64::max),
        };
    }
}

/// Cells per block of the material-by-material loops.
pub(crate) const BLOCK: usize = 64;

/// Σ_m f_m over the block of `len` cells from `start` of the row windows `vf` of
/// every material, summed in material order from −0.0 (as `Iterator::sum` does).
#[inline(always)]
pub(crate) fn fraction_sum(vf: &[&[f64]], start: usize, len: usize) -> [f64; BLOCK] {
    let mut fsum = [-0.0; BLOCK];
    for f in vf {
        let f = &f[start..][..len];
        for i in 0..len {
            fsum[i] += f[i];
        }
    }
    fsum
}

/// The growth in volume (m² per m) that brings a material of volume `vm`, pressure
/// `p`, density `rho` and sound speed `c` to zero pressure, to first order
/// (ΔV/V = P/(ρc²)); unbounded when there is no sound speed to go by. An expanding
/// cell that holds void grows a material only by this much, the rest opens void: a
/// material is not stretched to fill empty space (a chondrule sliver in a spalling
/// cell otherwise took all of the cell's growth, 10⁵ times its volume, and came out
/// with zero density and a large negative energy).
#[inline]
fn release_volume(vm: f64, p: f64, rho: f64, c: f64) -> f64 {
    let k = rho * c * c;
    if k > 0.0 { vm * (p.max(0.0) / k).min(MAX_RELEASE_STRAIN) } else { f64::INFINITY }
}

/// Largest growth ΔV/V of a material into void in one step. The release estimate
/// P/(ρc²) is a linearisation about the current state; on a flat stretch of the
/// isentrope it is far off: a dunite sliver on the solid–solid transition plateau
/// (4872 kg/m³, 69 GPa, c = 821 m/s) got ΔV/V = 21 in one step, did its work at
/// tens of GPa over it and came out at −1.4·10⁸ J/kg (stability case abundance0.9,
/// full size). Limited, the release takes several steps, each from its own state.
const MAX_RELEASE_STRAIN: f64 = 0.1;

/// Mean pressure (Pa) of a material of pressure `p`, density `rho` and sound speed
/// `c` over a growth by the volumetric strain `strain` = ΔV/V into void: the
/// trapezoid P − ½ρc²·ΔV/V on the same linear release path as [`release_volume`],
/// between P and P/2 since the growth is at most the release volume. The start
/// pressure alone is right only for small steps: a chondrule sliver at 54 GPa in a
/// cell turning to void released 20 % of its volume in one step, lost twice its
/// stored elastic energy and came out at −4.6·10⁵ J/kg, below the cold curve.
#[inline]
fn release_work_pressure(p: f64, rho: f64, c: f64, strain: f64) -> f64 {
    p - 0.5 * rho * c * c * strain
}

/// Volume change of a material of fraction `f` in a cell with void (fractions
/// summing to `fsum` < 1) under the closure of the module docs: a compression first
/// closes the void, an expansion goes to the materials while their partial pressure
/// `pm()` is positive, at most `release()` (see [`release_volume`]). Both are
/// closures since only one branch needs each.
#[inline]
fn void_cell_share(f: f64, fsum: f64, vol: f64, dv: f64, pm: impl Fn() -> f64, release: impl Fn() -> f64) -> f64 {
    let fvoid = 1.0 - fsum;
    if dv < 0.0 {
        let rest = dv + (-dv).min(fvoid * vol);
        f / fsum * rest
    } else if pm() > 0.0 {
        (f / fsum * dv).min(release())
    } else {
        0.0
    }
}

/// Density at which the material reaches pressure `pmin` at specific energy `e`,
/// starting from `rho` where P < pmin (bisection on a doubling bracket).
fn relax_to_pressure(eos: &Eos, ea: Option<&EpsAlpha>, alpha: f64, rho: f64, e: f64, pmin: f64) -> f64 {
    let p = |r: f64| porous_state(eos, ea, r, e, alpha).0;
    let (mut lo, mut hi) = (rho, rho);
    for _ in 0..60 {
        hi *= 1.1;
        if p(hi) >= pmin {
            break;
        }
        lo = hi;
    }
    crate::roots::bisect(lo, hi, 60, crate::roots::never, |r| p(r) < pmin).1
}
