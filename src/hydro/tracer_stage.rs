//! Stage `tracers`: after the remap, the tracers move with the step's node
//! velocities and fluxes and record what their cell holds.

impl super::Solver {
    /// Reads the new state, the step's flow (u before and after, the volume and
    /// material fluxes) and the materials' EOS. Writes the tracers; the level-0 EOS
    /// the tracers observe is the one the next cycle begins with, so it is computed
    /// here once and left fresh for stage `eos`.
    pub(super) fn stage_tracers(&mut self, cx: &super::CycleContext) {
        let Some(mut t) = self.tracers.take() else { return };
        if self.materials.is_some() {
            // The EOS reads no tracer and the move no pressure: the EOS can come
            // first, and each tracer then moves and observes in one pass.
            self.material_eos();
            self.eos_fresh = true;
        }
        if t.record_viscosity {
            // The q of the state the tracers observe (the next cycle's, before its
            // longitudinal sound speed): the same formula as stage `viscosity`.
            let (s, p) = (&self.state, &self.params);
            super::viscosity::viscosity(
                &s.grid,
                p.viscosity_linear,
                p.viscosity_quadratic,
                &s.density0,
                &s.soundspeed,
                &s.xvel0,
                &s.yvel0,
                &mut self.ws.cell_b,
            );
        }
        if let (Some(flow), Some(m)) = (self.tracer_flow(cx.dt), self.materials.as_ref()) {
            let q = t.record_viscosity.then_some(&self.ws.cell_b[..]);
            t.advance_cached(&self.state.grid, &flow, m, self.state.time, &self.state.pressure, q, self.exact_window());
        }
        self.tracers = Some(t);
    }
}
