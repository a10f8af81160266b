//! `mesoshock study shock-duration`: results against shock duration (METHOD.md §6).

use clap::Args;

/// Arguments of `mesoshock study shock-duration`.
#[derive(Args, Debug)]
pub struct ShockDurationArgs {}

/// Runs `mesoshock study shock-duration`; returns the exit code.
pub fn main(_args: ShockDurationArgs) -> i32 {
    eprintln!("error: `mesoshock study shock-duration` is not built yet");
    crate::error::EXIT_INPUT
}
