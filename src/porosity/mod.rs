//! Sub-grid porosity models. Pores are far below the grid scale (docs/physics.md §3), so
//! porosity is a continuum property of a material: its distension α = ρ_s/ρ ≥ 1
//! (ρ_s the solid-matrix density, ρ the bulk density) evolves with the accumulated
//! volumetric strain ε_v = ln(V/V_0) (negative in compression).
//!
//! * [`epsilon_alpha`]: the ε–α compaction model of Wünnemann, Collins & Melosh
//!   (2006, Icarus 180:514) with the elastic regime of Collins, Melosh & Wünnemann
//!   (2011, IJIE 38:434), as in iSALE.
//! * [`thermal_expansion`]: the solid's thermal strain per unit energy, which the
//!   compaction strain leaves out (Wünnemann et al. 2006): the volumetric strain
//!   that crushes pores is the bulk strain less the grains' own thermal expansion
//!   Γ₀Δe/c₀², so heating a porous material on its crush curve closes pores
//!   instead of raising the pressure of grains that cannot expand.

pub mod epsilon_alpha;

pub use epsilon_alpha::{EpsAlpha, EpsAlphaSpec};

use crate::eos::Eos;

/// Thermal volumetric expansion per unit specific energy Γ₀/c₀² (kg/J) of a solid
/// EOS at its reference density and 10⁵ Pa: Γ₀ = (∂P/∂e)_ρ/ρ by a central
/// difference over ±10 kJ/kg (about ±10 K), c₀ its sound speed there. The volumetric
/// thermal strain of a heating by Δe at constant pressure is β ΔT = Γ Δe/c_T² (from
/// Γ = β K_T/(ρ c_v)); the isentropic c stands for the isothermal c_T, which it
/// exceeds by 1–3 % in rock. It is the part of a porous material's strain that is not pore
/// collapse.
pub fn thermal_expansion(eos: &Eos) -> f64 {
    use crate::eos::EquationOfState;
    let rho = eos.reference_density();
    let e = eos.energy_from_pressure(rho, 1e5);
    let de = 1e4;
    let gamma = (eos.pressure_sound(rho, e + de).0 - eos.pressure_sound(rho, e - de).0) / (2.0 * de * rho);
    let c = eos.pressure_sound(rho, e).1;
    if gamma.is_finite() && c > 0.0 { gamma / (c * c) } else { 0.0 }
}
