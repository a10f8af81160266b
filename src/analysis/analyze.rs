//! `mesoshock analyze`: a run file reduced to the paper's numbers (METHOD.md §5).

use clap::Args;

/// Arguments of `mesoshock analyze`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {}

/// Runs `mesoshock analyze`; returns the exit code.
pub fn main(_args: AnalyzeArgs) -> i32 {
    eprintln!("error: `mesoshock analyze` is not built yet");
    crate::error::EXIT_INPUT
}
