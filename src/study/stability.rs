//! `mesoshock study stability`: the hard-case stability matrix.

use clap::Args;

/// Arguments of `mesoshock study stability`.
#[derive(Args, Debug)]
pub struct StabilityArgs {}

/// Runs `mesoshock study stability`; returns the exit code.
pub fn main(_args: StabilityArgs) -> i32 {
    eprintln!("error: `mesoshock study stability` is not built yet");
    crate::error::EXIT_INPUT
}
