//! Stage `void_insertion`: a material in tension below its limit (a stated minimum
//! pressure, or the strength model's tension cut-off at the cell's damage) fails,
//! and void opens in the cell (`MaterialState::insert_void`).

impl super::Solver {
    /// Reads the level-0 EOS of the materials. Writes, where a material fails, its
    /// f⁰, ρ⁰ and P, and the cell's P and c, with their halos.
    pub(super) fn stage_void_insertion(&mut self) {
        let t0 = std::time::Instant::now();
        let s = &mut self.state;
        let m = self.materials.as_mut().expect("void insertion runs with per-material state");
        let (events, before) = m.insert_void(&s.grid);
        self.void_inserted = before;
        if events > 0 {
            m.cell_pressure(&s.grid, false, &mut s.pressure, &mut s.soundspeed);
            for a in m.vf0.iter_mut().chain(m.rho0.iter_mut()) {
                self.bc.fill_cells(&s.grid, a);
            }
            self.bc.fill_cells(&s.grid, &mut s.pressure);
            self.bc.fill_cells(&s.grid, &mut s.soundspeed);
        }
        self.eos_seconds += t0.elapsed().as_secs_f64();
    }
}
