//! `mesoshock study resolution`: accuracy against cost (METHOD.md §6).

use clap::Args;

/// Arguments of `mesoshock study resolution`.
#[derive(Args, Debug)]
pub struct ResolutionArgs {}

/// Runs `mesoshock study resolution`; returns the exit code.
pub fn main(_args: ResolutionArgs) -> i32 {
    eprintln!("error: `mesoshock study resolution` is not built yet");
    crate::error::EXIT_INPUT
}
