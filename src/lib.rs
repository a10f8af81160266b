//! mesoshock: a 2D plane-strain Eulerian shock hydrocode of the SALE lineage.
//!
//! A *scene* (TOML, SI units) is read into a typed [`config::Scene`] (a problem
//! generator's schema, such as a planar impact, is first expanded by [`scenes`]), turned by
//! [`setup`] into an initial [`state::State`] on a fixed grid, and advanced by the
//! [`hydro::Solver`], whose cycle is a short list of named stages (CloverLeaf style),
//! each in its own file under `hydro/`. Writers in [`output`] observe the run.

pub mod analysis;
pub mod bvals;
pub mod checkpoint;
pub mod cli;
pub mod config;
pub mod eos;
pub mod error;
pub mod grid;
pub mod hydro;
pub mod output;
pub mod plot;
pub mod porosity;
pub mod roots;
pub mod run;
pub mod scenes;
pub mod setup;
pub mod state;
pub mod strength;
pub mod study;
pub mod sweep;
pub mod tracers;
