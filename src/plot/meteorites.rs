//! `mesoshock plot meteorites`: final bulk porosity against final matrix fraction (METHOD.md §6).

use clap::Args;

/// Arguments of `mesoshock plot meteorites`.
#[derive(Args, Debug)]
pub struct MeteoritesArgs {}

/// Runs `mesoshock plot meteorites`; returns the exit code.
pub fn main(_args: MeteoritesArgs) -> i32 {
    eprintln!("error: `mesoshock plot meteorites` is not built yet");
    crate::error::EXIT_INPUT
}
