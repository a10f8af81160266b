//! The initial solid state of the planar-impact materials (see the `# Initial state`
//! section of `scenes/planar_impact.rs`).

/// Initial temperature of every material (K).
pub const T_INITIAL: f64 = 300.0;

/// Solid density ρ_300 with P(ρ_300, 300 K) = P_ref, and e(ρ_300, 300 K) (module
/// docs); the table's reference density if the isotherm does not cross P_ref within
/// ±10 % of it.
pub fn initial_solid(t: &crate::eos::table::TableEos) -> (f64, f64) {
    let (_, rho_ref, p_ref) = t.reference();
    let f = |rho: f64| t.state_rt(rho, T_INITIAL).0 - p_ref;
    let (lo, hi) = (0.9 * rho_ref, 1.1 * rho_ref);
    let rho = if f(lo) < 0.0 && f(hi) > 0.0 {
        let (lo, hi) = crate::roots::bisect(lo, hi, 100, crate::roots::never, |rho| f(rho) < 0.0);
        0.5 * (lo + hi)
    } else {
        rho_ref
    };
    (rho, t.state_rt(rho, T_INITIAL).1)
}
