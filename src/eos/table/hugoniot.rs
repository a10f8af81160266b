//! The table's own principal Hugoniot, solved on the bilinear surface, so that a
//! point is exact for the table as the solver sees it (`eos info` prints it).

use super::TableEos;
use crate::eos::hugoniot::{HugoniotPoint, Unshocked, on_isochore};

impl TableEos {
    /// One Hugoniot point at density `rho` > ρ0 from `from`, on the interpolated
    /// isochore (linear in T between nodes, so the root, bisected in T, is that of the
    /// bilinear surface to the last digit); the lowest-T root.
    fn hugoniot_at(&self, from: Unshocked, rho: f64) -> Option<HugoniotPoint> {
        let d = &self.inner.data;
        if rho > d.rho[d.rho.len() - 1] || rho < d.rho[0] {
            return None;
        }
        let (k, w, _) = self.locate_rho(rho);
        let state = |t: f64| {
            let (j, wt, _) = self.locate_temp(t);
            let (p, e, _) = self.bilinear(k, w, j, wt);
            (p, e, self.temp_at(j, wt))
        };
        on_isochore(from, rho, &d.temp, state)
    }

    /// Principal Hugoniot from (ρ0, T0) at the given densities. The initial state
    /// (E0, P0) is the table's bilinear value at (ρ0, T0). A density equal to ρ0 gives
    /// the initial point (Us = c_s there, up = 0); densities below ρ0, outside the
    /// table, or whose Hugoniot temperature lies above the T grid are left out (match
    /// points by `density`).
    pub fn hugoniot(&self, rho0: f64, t0: f64, densities: &[f64]) -> Vec<HugoniotPoint> {
        let (k, w, _) = self.locate_rho(rho0);
        let (j, wt, _) = self.locate_temp(t0);
        let (p0, e0, c0) = self.bilinear(k, w, j, wt);
        let from = Unshocked { density: rho0, energy: e0, pressure: p0 };
        densities
            .iter()
            .filter_map(|&rho| if rho == rho0 { Some(HugoniotPoint { us: c0, ..from.point(rho, p0, e0, t0) }) } else { self.hugoniot_at(from, rho) })
            .collect()
    }

    /// `n` Hugoniot points evenly spaced in density from ρ0 (exclusive) to the density
    /// where the Hugoniot pressure reaches `p_max` (or leaves the table).
    pub fn principal_hugoniot(&self, rho0: f64, t0: f64, p_max: f64, n: usize) -> Vec<HugoniotPoint> {
        let d = &self.inner.data;
        let (k, w, _) = self.locate_rho(rho0);
        let (j, wt, _) = self.locate_temp(t0);
        let (p0, e0, _) = self.bilinear(k, w, j, wt);
        let from = Unshocked { density: rho0, energy: e0, pressure: p0 };
        let ph = |r: f64| self.hugoniot_at(from, r).map(|h| h.pressure);
        let mut lo = rho0;
        let mut rho_max = None;
        for &r in d.rho.iter().filter(|&&r| r > rho0) {
            match ph(r) {
                Some(p) if p >= p_max => {
                    let below = |mid: f64| matches!(ph(mid), Some(p) if p < p_max);
                    rho_max = Some(crate::roots::bisect(lo, r, 60, crate::roots::never, below).1);
                    break;
                }
                Some(_) => lo = r,
                None => {
                    rho_max = Some(lo);
                    break;
                }
            }
        }
        let rho_max = rho_max.unwrap_or(lo);
        if !(rho_max > rho0) || n == 0 {
            return Vec::new();
        }
        let dens: Vec<f64> = (1..=n).map(|i| rho0 + (rho_max - rho0) * i as f64 / n as f64).collect();
        self.hugoniot(rho0, t0, &dens)
    }
}

#[cfg(test)]
mod tests {
    use super::super::TableEos;
    use super::super::test_tables::synthetic;

    #[test]
    fn hugoniot_satisfies_rankine_hugoniot() {
        let t = TableEos::new(synthetic(20, 12), "syn").unwrap();
        let h = t.hugoniot(2000.0, 300.0, &[2000.0, 2100.0, 2400.0, 2800.0]);
        assert_eq!(h.len(), 4);
        let (p0, e0, _) = t.state_rt(2000.0, 300.0);
        for q in &h[1..] {
            let lhs = q.energy - e0;
            let rhs = 0.5 * (q.pressure + p0) * (1.0 / 2000.0 - 1.0 / q.density);
            assert!((lhs - rhs).abs() < 1e-9 * lhs.abs());
            assert!((q.pressure - p0 - 2000.0 * q.us * q.up).abs() < 1e-9 * q.pressure);
        }
        assert!(t.info().contains("principal Hugoniot"));
    }
}
