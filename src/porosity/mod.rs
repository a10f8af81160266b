//! Sub-grid porosity models. Pores are far below the grid scale (PHYSICS.md §3), so
//! porosity is a continuum property of a material: its distension α = ρ_s/ρ ≥ 1
//! (ρ_s the solid-matrix density, ρ the bulk density) evolves with the accumulated
//! volumetric strain ε_v = ln(V/V_0) (negative in compression).
//!
//! * [`epsilon_alpha`]: the ε–α compaction model of Wünnemann, Collins & Melosh
//!   (2006, Icarus 180:514) with the elastic regime of Collins, Melosh & Wünnemann
//!   (2011, IJIE 38:434), as in iSALE.

pub mod epsilon_alpha;

pub use epsilon_alpha::EpsAlpha;
