//! Stage `compaction`: the ε–α update of every porous material's distension and
//! volumetric strain from the Lagrangian step's strain (`MaterialState::compaction`).

impl super::Solver {
    /// Reads the porous materials' f¹, ρ⁰, ρ¹, e⁰, e¹, α⁰, ε_v⁰. Writes their α¹ and
    /// ε_v¹ with their halos.
    pub(super) fn stage_compaction(&mut self) {
        let g = &self.state.grid;
        let mats = self.materials.as_mut().expect("compaction runs with per-material state");
        mats.compaction(g);
        for a in mats.alpha1.iter_mut().chain(mats.epsv1.iter_mut()).filter(|a| !a.is_empty()) {
            self.bc.fill_cells(g, a);
        }
    }
}
