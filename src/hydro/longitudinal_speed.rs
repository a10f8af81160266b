//! Stage `longitudinal_speed`: with strength the time step takes the longitudinal
//! speed c_L² = c² + 4G/(3ρ), with each material's own G and ρ from the current
//! state (a modulus kept from the last stress update could meet the density of a
//! cell the material has just left); in a mixed cell the Voigt mean of the
//! longitudinal moduli over the cell's mass, as for c (`partial_pressure`).

use super::{kernel, materials};

impl super::Solver {
    /// Reads f⁰, ρ⁰ and c of every material and the cell's c. Writes the cell's c
    /// (raised to c_L) with its halos.
    pub(super) fn stage_longitudinal_speed(&mut self) {
        let m = self.materials.as_ref().expect("strength runs with per-material state");
        let params = &m.stress.as_ref().expect("strength").params;
        let g = &self.state.grid;
        kernel::par_rows(g, [&mut self.state.soundspeed], (0, g.nx as isize - 1), (0, g.ny as isize - 1), |r, [c_cell]| {
            let (vf, rho, c) = (r.at_each(&m.vf0, 0), r.at_each(&m.rho0, 0), r.at_each(&m.c, 0));
            for start in (0..r.n).step_by(materials::BLOCK) {
                let len = materials::BLOCK.min(r.n - start);
                longitudinal_speed(params, (&vf, &rho, &c), start, &mut c_cell[start..][..len]);
            }
        });
        self.bc.fill_cells(&self.state.grid, &mut self.state.soundspeed);
    }
}

/// Raises the sound speeds `c_cell` of a block of cells (from `start` in the row
/// windows `(vf, rho, c)` of every material) to the longitudinal speed c_L² = c² +
/// 4G/(3ρ), G from each material's Poisson ratio in `params` (none: no strength);
/// with several materials the Voigt mean Σ f(ρc² + 4G/3) / Σ fρ. Material by
/// material, summing in material order (absent ones add 0.0), so the loops vectorise.
fn longitudinal_speed(params: &[Option<crate::strength::StrengthParams>], (vf, rho, c): (&[&[f64]], &[&[f64]], &[&[f64]]), start: usize, c_cell: &mut [f64]) {
    let len = c_cell.len();
    let (mut modulus, mut mass, mut present, mut single) = ([0.0; materials::BLOCK], [0.0; materials::BLOCK], [0u8; materials::BLOCK], [0.0; materials::BLOCK]);
    // All of one length (no bounds checks) and with selects (no conditional loads),
    // so that the loops vectorise.
    let (modulus, mass, present, single) = (&mut modulus[..len], &mut mass[..len], &mut present[..len], &mut single[..len]);
    for (n, p) in params.iter().enumerate() {
        let (strong, poisson) = (p.is_some(), p.as_ref().map_or(0.0, |p| p.poisson));
        let (f, rho, c) = (&vf[n][start..][..len], &rho[n][start..][..len], &c[n][start..][..len]);
        for i in 0..len {
            let on = !(f[i] <= materials::F_EPS) & !(rho[i] <= 0.0);
            let cm = c[i];
            let shear = if strong { crate::strength::shear_modulus(rho[i] * cm * cm, poisson) } else { 0.0 };
            modulus[i] += kernel::pick(on, f[i] * (rho[i] * cm * cm + 4.0 * shear / 3.0), 0.0);
            mass[i] += kernel::pick(on, f[i] * rho[i], 0.0);
            present[i] += u8::from(on);
            single[i] = kernel::pick(on, (cm * cm + 4.0 * shear / (3.0 * rho[i])).sqrt(), single[i]);
        }
    }
    for i in 0..len {
        let longitudinal = match present[i] {
            0 => 0.0,
            1 => single[i],
            _ => (modulus[i] / mass[i]).sqrt(),
        };
        c_cell[i] = c_cell[i].max(longitudinal);
    }
}
