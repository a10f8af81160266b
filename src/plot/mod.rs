//! Charts as PNG files.

pub mod meteorites;
