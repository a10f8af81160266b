//! `mesoshock equilibrate`: 1D chondrule–matrix heat conduction (METHOD.md §6).

use clap::Args;

/// Arguments of `mesoshock equilibrate`.
#[derive(Args, Debug)]
pub struct EquilibrateArgs {}

/// Runs `mesoshock equilibrate`; returns the exit code.
pub fn main(_args: EquilibrateArgs) -> i32 {
    eprintln!("error: `mesoshock equilibrate` is not built yet");
    crate::error::EXIT_INPUT
}
