//! `mesoshock sweep`: parameter sweeps and seed ensembles.

use clap::Args;

/// Arguments of `mesoshock sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {}

/// Runs `mesoshock sweep`; returns the exit code.
pub fn main(_args: SweepArgs) -> i32 {
    eprintln!("error: `mesoshock sweep` is not built yet");
    crate::error::EXIT_INPUT
}
