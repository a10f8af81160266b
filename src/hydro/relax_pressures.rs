//! Stage `relax_pressures` (`numerics.mixed_cell_closure = "pressure_relaxation"`):
//! the materials of a void-free mixed cell exchange volume towards a common
//! pressure after the Lagrangian step (`MaterialState::relax_pressures`).

impl super::Solver {
    /// Reads the materials' level-1 state. Writes their f¹, ρ¹, e¹, P and c, and the
    /// cell's ρ¹, e¹, with their halos.
    pub(super) fn stage_relax_pressures(&mut self) {
        let (s, bc) = (&mut self.state, &self.bc);
        let g = &s.grid;
        let mats = self.materials.as_mut().expect("pressure relaxation runs with per-material state");
        mats.eos_level1(g);
        mats.relax_pressures(g);
        mats.finish_level1(g, bc, &mut s.density1, &mut s.energy1);
        bc.fill_cells(g, &mut s.density1);
        bc.fill_cells(g, &mut s.energy1);
    }
}
