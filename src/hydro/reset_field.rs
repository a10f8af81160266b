//! Stage `reset_field`: the end of the cycle. The level-1 state becomes the
//! current one (the arrays swap, nothing is copied) and the clock advances.

impl super::Solver {
    /// Reads nothing. Swaps levels 0 and 1 of the cell, node and per-material state;
    /// advances time and cycle by the step.
    pub(super) fn stage_reset_field(&mut self, cx: &super::CycleContext) {
        if let Some(m) = self.materials.as_mut() {
            m.reset();
        }
        let s = &mut self.state;
        std::mem::swap(&mut s.density0, &mut s.density1);
        std::mem::swap(&mut s.energy0, &mut s.energy1);
        std::mem::swap(&mut s.xvel0, &mut s.xvel1);
        std::mem::swap(&mut s.yvel0, &mut s.yvel1);
        s.time += cx.dt;
        s.dt = cx.dt;
        s.cycle += 1;
    }
}
