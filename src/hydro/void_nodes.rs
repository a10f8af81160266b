//! Stage `void_nodes`: the velocity of nodes that hold (almost) no mass.
//!
//! A node's velocity is its momentum over its mass. Where spall or a separating
//! flyer opens void, the remap leaves traces of material in the emptied cells, and
//! the nodes between them hold 10⁻¹⁵ of a normal node's mass. For such a node both
//! routes to its velocity are round-off over almost nothing: the corner forces of a
//! neighbour's small partial pressure accelerate it by F/M (a 0.3 Pa trace gave
//! 10⁴ m/s per step), and the momentum remap's cancelling through-fluxes leave a
//! remainder of the order of their rounding error. Its velocity then grew to
//! 10⁷ m/s, its kinetic-energy "loss" came back to the traces as 10⁸–10¹³ J/kg of
//! heat, and the time step, set by those nodes, collapsed (the reference scene at
//! 20 cppr at 3.70 µs).
//!
//! A node below [`VOID_NODE_FRACTION`] of the mass a node of the scene's least
//! dense initial matter would have is treated as void: it takes the mass-weighted
//! mean velocity of its four neighbours that hold mass (rest if none), so the
//! traces around it move with the matter next to them, and its kinetic-energy
//! balance is not returned as heat (`advec_mom`). The momentum this changes is at
//! most that node mass times a velocity difference, and shows in the reported drift.

use super::kernel::par_rows;
use crate::grid::Grid;

/// A node is void below this fraction of the mass a node of the scene's least dense
/// initial matter holds (ρ_min · Δx · Δy).
pub const VOID_NODE_FRACTION: f64 = 1e-6;

/// The void-node mass threshold (kg/m) of a scene whose least dense initial cell
/// (of any material) has density `rho_min` (kg/m³).
pub fn void_node_mass(g: &Grid, rho_min: f64) -> f64 {
    VOID_NODE_FRACTION * rho_min * g.cell_volume()
}

/// Node masses (kg/m) from the cell densities, a quarter of each of the four
/// cells' mass, on the interior nodes and the ring of halo nodes around them
/// (into `mass`).
pub fn node_masses(g: &Grid, rho: &[f64], mass: &mut [f64]) {
    let (s, q) = (g.stride() as isize, 0.25 * g.cell_volume());
    par_rows(g, [mass], (-1, g.nx as isize + 1), (-1, g.ny as isize + 1), |r, [m]| {
        let c = r.node_cells(rho, s);
        for k in 0..r.n {
            m[k] = q * ((c[0][k] + c[1][k]) + (c[2][k] + c[3][k]));
        }
    });
}

/// Replaces the velocity of every void node (mass below `m_void`, from `mass` as
/// filled by [`node_masses`]) by the mass-weighted mean of its non-void
/// neighbours', writing all nodes into `u_out`, `v_out`; the caller swaps them in
/// and refills the node halos.
#[allow(clippy::too_many_arguments)]
pub fn void_node_velocities(g: &Grid, m_void: f64, mass: &[f64], u: &[f64], v: &[f64], u_out: &mut [f64], v_out: &mut [f64]) {
    let s = g.stride() as isize;
    par_rows(g, [u_out, v_out], (0, g.nx as isize), (0, g.ny as isize), |r, [uo, vo]| {
        let (m0, u0, v0) = (r.at(mass, 0), r.at(u, 0), r.at(v, 0));
        let (mn, un, vn) = (nb_windows(&r, mass, s), nb_windows(&r, u, s), nb_windows(&r, v, s));
        // Every node's own velocity first (a plain copy), then the few void nodes.
        uo.copy_from_slice(u0);
        vo.copy_from_slice(v0);
        for k in 0..r.n {
            if m0[k] >= m_void {
                continue;
            }
            let (mut w, mut pu, mut pv) = (0.0, 0.0, 0.0);
            for n in 0..4 {
                let mk = mn[n][k];
                if mk >= m_void {
                    w += mk;
                    pu += mk * un[n][k];
                    pv += mk * vn[n][k];
                }
            }
            (uo[k], vo[k]) = if w > 0.0 { (pu / w, pv / w) } else { (0.0, 0.0) };
        }
    });
}

/// Windows of the four neighbours (−x, +x, −y, +y) of each node of a row.
#[inline(always)]
fn nb_windows<'a>(r: &super::kernel::Row, a: &'a [f64], s: isize) -> [&'a [f64]; 4] {
    [r.at(a, -1), r.at(a, 1), r.at(a, -s), r.at(a, s)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 4 × 4 cells of 1 mm; the left two columns hold matter, the right two a trace.
    fn half_void() -> (Grid, Vec<f64>) {
        let g = Grid { nx: 4, ny: 4, dx: 1e-3, dy: 1e-3, x0: 0.0, y0: 0.0, window: None };
        let mut rho = vec![0.0; g.len()];
        for j in -3..7isize {
            for i in -3..7isize {
                rho[g.c(i, j)] = if i < 2 { 1000.0 } else { 1e-12 };
            }
        }
        (g, rho)
    }

    #[test]
    fn a_void_node_takes_its_massive_neighbours_velocity() {
        let (g, rho) = half_void();
        let m_void = void_node_mass(&g, 1000.0);
        let mut mass = vec![0.0; g.len()];
        node_masses(&g, &rho, &mut mass);
        // Node (1, 1) holds four full quarters, node (3, 1) four trace quarters.
        assert!((mass[g.n(1, 1)] - 1000.0 * 1e-6).abs() < 1e-18);
        assert!(mass[g.n(3, 1)] < m_void);
        let (mut u, mut v) = (vec![0.0; g.len()], vec![0.0; g.len()]);
        for j in -1..6isize {
            for i in -1..6isize {
                let k = g.n(i, j);
                (u[k], v[k]) = if mass[k] >= m_void { (100.0 + i as f64, -50.0) } else { (1e7, -1e7) };
            }
        }
        let (mut uo, mut vo) = (vec![f64::NAN; g.len()], vec![f64::NAN; g.len()]);
        void_node_velocities(&g, m_void, &mass, &u, &v, &mut uo, &mut vo);
        for j in 0..=4isize {
            // Nodes with mass keep their velocity to the bit.
            for i in 0..=2isize {
                let k = g.n(i, j);
                assert_eq!((uo[k].to_bits(), vo[k].to_bits()), (u[k].to_bits(), v[k].to_bits()), "node ({i}, {j})");
            }
            // Node 3 borders node 2 (half mass, u = 102) only: it takes its velocity.
            let k = g.n(3, j);
            assert!((uo[k] - 102.0).abs() < 1e-12 && (vo[k] + 50.0).abs() < 1e-12, "node (3, {j}): {} {}", uo[k], vo[k]);
            // Node 4 has no neighbour with mass: at rest, not at 1e7 m/s.
            let k = g.n(4, j);
            assert_eq!((uo[k], vo[k]), (0.0, 0.0), "node (4, {j})");
        }
    }

    #[test]
    fn the_threshold_scales_with_the_least_dense_matter() {
        let g = Grid { nx: 2, ny: 2, dx: 2e-6, dy: 5e-6, x0: 0.0, y0: 0.0, window: None };
        let m = void_node_mass(&g, 1000.0);
        assert!((m / 1e-14 - 1.0).abs() < 1e-15, "{m}");
    }
}

impl super::Solver {
    /// Stage `void_nodes`. Reads the cell densities (ρ⁰ after the Lagrangian step,
    /// the remapped ρ¹ after a momentum sweep) and u¹. Writes u¹ of the void nodes,
    /// with the wall conditions and the halos.
    pub(super) fn stage_void_nodes(&mut self, pass: super::Pass) {
        let s = &mut self.state;
        let rho = match pass {
            super::Pass::Lagrangian => &s.density0,
            super::Pass::Remap => &s.density1,
        };
        let (g, ws, m_void) = (&s.grid, &mut self.ws, self.void_node_mass);
        node_masses(g, rho, &mut ws.node_mass_post);
        void_node_velocities(g, m_void, &ws.node_mass_post, &s.xvel1, &s.yvel1, &mut ws.node_u, &mut ws.node_v);
        let nodes = ((0, g.nx as isize), (0, g.ny as isize));
        super::kernel::commit(g, &mut s.xvel1, &mut ws.node_u, nodes.0, nodes.1);
        super::kernel::commit(g, &mut s.yvel1, &mut ws.node_v, nodes.0, nodes.1);
        super::node_boundaries(g, &self.bc, &mut s.xvel1, &mut s.yvel1);
    }
}
