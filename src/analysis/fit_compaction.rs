//! `mesoshock fit compaction`: ε–α parameters of the homogenised mixture (METHOD.md §6).

use clap::Args;

/// Arguments of `mesoshock fit compaction`.
#[derive(Args, Debug)]
pub struct FitCompactionArgs {}

/// Runs `mesoshock fit compaction`; returns the exit code.
pub fn main(_args: FitCompactionArgs) -> i32 {
    eprintln!("error: `mesoshock fit compaction` is not built yet");
    crate::error::EXIT_INPUT
}
