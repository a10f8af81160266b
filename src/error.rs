//! Exit codes that scripts can rely on.

/// Success.
pub const EXIT_OK: i32 = 0;
/// The run started but failed part-way; its output is kept, marked incomplete.
pub const EXIT_RUN_FAILED: i32 = 1;
/// Bad input: a scene, option, file or path that cannot be used. Nothing was run.
pub const EXIT_INPUT: i32 = 2;
/// Stopped by SIGINT (Ctrl-C); output kept, marked incomplete (128 + 2).
pub const EXIT_SIGINT: i32 = 130;
/// Stopped by SIGTERM; output kept, marked incomplete (128 + 15).
pub const EXIT_SIGTERM: i32 = 143;
