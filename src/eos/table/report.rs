//! What a table says about itself: its reference state, the density consistent with
//! it, and the human-readable summary of `mesoshock eos info`.

use super::{EnergyDefect, TableEos};

impl TableEos {
    /// The table's stated reference state (T_ref, ρ_ref, P_ref).
    pub fn reference(&self) -> (f64, f64, f64) {
        let d = &self.inner.data;
        (d.t_ref, d.rho_ref, d.p_ref)
    }

    /// Density at which the bilinear table gives P = P_ref on the T_ref isotherm, the
    /// crossing nearest the stated ρ_ref (the table-consistent reference density, as
    /// SALEc's `ANEOSInitStateRef` re-derives it). `None` if the isotherm never crosses.
    pub fn consistent_reference_density(&self) -> Option<f64> {
        let d = &self.inner.data;
        let (j, wt, _) = self.locate_temp(d.t_ref);
        let nr = d.rho.len();
        let n = &self.inner.nodes;
        let p_at = |k: usize| (1.0 - wt) * n[j * nr + k].p + wt * n[(j + 1) * nr + k].p;
        let mut best: Option<f64> = None;
        for k in 0..nr - 1 {
            let (a, b) = (p_at(k) - d.p_ref, p_at(k + 1) - d.p_ref);
            if (a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0) {
                let w = if a != b { a / (a - b) } else { 0.0 };
                let r = d.rho[k] + w * (d.rho[k + 1] - d.rho[k]);
                if best.is_none_or(|x| (r - d.rho_ref).abs() < (x - d.rho_ref).abs()) {
                    best = Some(r);
                }
            }
        }
        best
    }

    /// Human-readable summary: source, grid sizes and ranges, reference state, tension
    /// and E(T) defects, and a principal Hugoniot (10 points up to 100 GPa).
    pub fn info(&self) -> String {
        use std::fmt::Write;
        let d = &self.inner.data;
        let (nr, nt) = (d.rho.len(), d.temp.len());
        let range = |a: &[f64]| {
            let lo = a.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = a.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        };
        let mut s = String::new();
        let _ = writeln!(s, "table: {}", self.inner.source);
        for line in &d.description {
            let _ = writeln!(s, "  | {line}");
        }
        let _ = writeln!(s, "grid: {nr} densities x {nt} temperatures (density the inner index)");
        let _ = writeln!(s, "  rho  {:.6e} .. {:.6e} kg/m^3", d.rho[0], d.rho[nr - 1]);
        let _ = writeln!(s, "  T    {:.6e} .. {:.6e} K", d.temp[0], d.temp[nt - 1]);
        let (plo, phi) = range(&d.p);
        let tension = d.p.iter().filter(|&&p| p < 0.0).count();
        let _ = writeln!(s, "  P    {plo:.6e} .. {phi:.6e} Pa ({tension} nodes in tension, P < 0)");
        let (elo, ehi) = range(&d.e);
        let _ = writeln!(s, "  E    {elo:.6e} .. {ehi:.6e} J/kg");
        let (clo, chi) = range(&d.cs);
        let _ = writeln!(s, "  c_s  {clo:.6e} .. {chi:.6e} m/s (lookups floor it at {} m/s)", self.c_min);
        let _ = writeln!(s, "  entropy: {}", if d.s.is_some() { "tabulated" } else { "not tabulated" });
        let _ = writeln!(s, "reference (stated): T = {} K, rho = {} kg/m^3, P = {:e} Pa", d.t_ref, d.rho_ref, d.p_ref);
        let (k, w, _) = self.locate_rho(d.rho_ref);
        let (j, wt, _) = self.locate_temp(d.t_ref);
        let (p0, e0, c0) = self.bilinear(k, w, j, wt);
        let _ = writeln!(s, "  table at that point (bilinear): P = {p0:.6e} Pa, E = {e0:.6e} J/kg, c_s = {c0:.6e} m/s");
        match self.consistent_reference_density() {
            Some(r) => {
                let _ = writeln!(s, "  density with P = P_ref on the T_ref isotherm: {r:.6e} kg/m^3");
            }
            None => {
                let _ = writeln!(s, "  the T_ref isotherm never reaches P_ref");
            }
        }
        let defects = &self.inner.defects;
        let _ = writeln!(s, "E(T) non-monotone intervals (accepted; inversion takes the highest-T crossing): {}", defects.len());
        // grouped by T interval
        let mut js: Vec<usize> = defects.iter().map(|x| x.i_temp).collect();
        js.sort_unstable();
        js.dedup();
        for j in js {
            let on: Vec<&EnergyDefect> = defects.iter().filter(|x| x.i_temp == j).collect();
            let (rlo, rhi) = (on.iter().map(|x| x.rho).fold(f64::INFINITY, f64::min), on.iter().map(|x| x.rho).fold(0.0, f64::max));
            let drop = on.iter().map(|x| x.e_lo - x.e_hi).fold(0.0, f64::max);
            let _ = writeln!(
                s,
                "  T {:.6e} -> {:.6e} K: {} isochore(s), rho {:.6e} .. {:.6e} kg/m^3, largest E drop {:.4e} J/kg",
                d.temp[j],
                d.temp[j + 1],
                on.len(),
                rlo,
                rhi,
                drop
            );
        }
        let hug = self.principal_hugoniot(d.rho_ref, d.t_ref, 100e9, 10);
        let _ = writeln!(s, "principal Hugoniot from (rho_ref, T_ref), P0 = {p0:.4e} Pa, E0 = {e0:.6e} J/kg:");
        let _ = writeln!(s, "  {:>12} {:>10} {:>10} {:>10} {:>10}", "rho kg/m^3", "T K", "P GPa", "up km/s", "Us km/s");
        for h in &hug {
            let _ = writeln!(s, "  {:>12.2} {:>10.1} {:>10.3} {:>10.4} {:>10.4}", h.density, h.temperature, h.pressure * 1e-9, h.up * 1e-3, h.us * 1e-3);
        }
        let c = self.clamps();
        let _ = writeln!(s, "clamps so far: {c}");
        s
    }
}
