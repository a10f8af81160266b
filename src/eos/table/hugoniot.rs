//! The table's own principal Hugoniot, solved on the bilinear surface, so that a
//! point is exact for the table as the solver sees it (`eos info` prints it).

use super::TableEos;

/// One state on a principal Hugoniot from (ρ₀, T₀, P₀). One type for both solvers
/// of `eos`, this one and the analytic model's (`eos::build`), so that a table can
/// be compared with the model it was made from point by point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HugoniotPoint {
    /// Density (kg/m³).
    pub rho: f64,
    /// Temperature (K).
    pub t: f64,
    /// Pressure (Pa).
    pub p: f64,
    /// Specific internal energy (J/kg).
    pub e: f64,
    /// Shock velocity U_s = V₀ √((P − P₀)/(V₀ − V)) (m/s).
    pub us: f64,
    /// Particle velocity u_p = √((P − P₀)(V₀ − V)) (m/s).
    pub up: f64,
}

impl TableEos {
    /// One Hugoniot point at density `rho` > ρ0 from the initial state (ρ0, E0, P0):
    /// the lowest-T root of E − E0 − ½(P + P0)(1/ρ0 − 1/ρ) on the interpolated isochore
    /// (piecewise linear in T, so the root is exact on the bilinear surface).
    fn hugoniot_at(&self, rho0: f64, e0: f64, p0: f64, rho: f64) -> Option<HugoniotPoint> {
        let d = &self.inner.data;
        if !(rho > rho0) || rho > d.rho[d.rho.len() - 1] || rho < d.rho[0] {
            return None;
        }
        let (k, w, _) = Self::locate(&d.rho, rho);
        let dv = 1.0 / rho0 - 1.0 / rho;
        let nt = d.temp.len();
        let nr = d.rho.len();
        let n = &self.inner.nodes;
        let f = |j: usize| {
            let e = (1.0 - w) * n[j * nr + k].e + w * n[j * nr + k + 1].e;
            let p = (1.0 - w) * n[j * nr + k].p + w * n[j * nr + k + 1].p;
            e - e0 - 0.5 * (p + p0) * dv
        };
        let mut a = f(0);
        for j in 0..nt - 1 {
            let b = f(j + 1);
            if (a <= 0.0 && b > 0.0) || a == 0.0 {
                let wt = if a != b { (a / (a - b)).clamp(0.0, 1.0) } else { 0.0 };
                let (p, e, _) = self.bilinear(k, w, j, wt);
                let t = self.temp_at(j, wt);
                let dp = (p - p0).max(0.0);
                let us = (dp / (rho0 * (1.0 - rho0 / rho))).sqrt();
                let up = us * (1.0 - rho0 / rho);
                return Some(HugoniotPoint { rho, t, p, e, us, up });
            }
            a = b;
        }
        None
    }

    /// Principal Hugoniot from (ρ0, T0) at the given densities. The initial state
    /// (E0, P0) is the table's bilinear value at (ρ0, T0). A density equal to ρ0 gives
    /// the initial point (Us = c_s there, up = 0); densities below ρ0, outside the
    /// table, or whose Hugoniot temperature lies above the T grid are left out (match
    /// points by `rho`).
    pub fn hugoniot(&self, rho0: f64, t0: f64, densities: &[f64]) -> Vec<HugoniotPoint> {
        let d = &self.inner.data;
        let (k, w, _) = Self::locate(&d.rho, rho0);
        let (j, wt, _) = Self::locate(&d.temp, t0);
        let (p0, e0, c0) = self.bilinear(k, w, j, wt);
        densities
            .iter()
            .filter_map(
                |&rho| {
                    if rho == rho0 { Some(HugoniotPoint { rho, t: t0, p: p0, e: e0, us: c0, up: 0.0 }) } else { self.hugoniot_at(rho0, e0, p0, rho) }
                },
            )
            .collect()
    }

    /// `n` Hugoniot points evenly spaced in density from ρ0 (exclusive) to the density
    /// where the Hugoniot pressure reaches `p_max` (or leaves the table).
    pub fn principal_hugoniot(&self, rho0: f64, t0: f64, p_max: f64, n: usize) -> Vec<HugoniotPoint> {
        let d = &self.inner.data;
        let (k, w, _) = Self::locate(&d.rho, rho0);
        let (j, wt, _) = Self::locate(&d.temp, t0);
        let (p0, e0, _) = self.bilinear(k, w, j, wt);
        let ph = |r: f64| self.hugoniot_at(rho0, e0, p0, r).map(|h| h.p);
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
            let lhs = q.e - e0;
            let rhs = 0.5 * (q.p + p0) * (1.0 / 2000.0 - 1.0 / q.rho);
            assert!((lhs - rhs).abs() < 1e-9 * lhs.abs());
            assert!((q.p - p0 - 2000.0 * q.us * q.up).abs() < 1e-9 * q.p);
        }
        assert!(t.info().contains("principal Hugoniot"));
    }
}
