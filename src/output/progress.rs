//! Progress on stderr, only when stderr is a terminal (and not `--quiet`).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A progress bar over model time, or nothing.
pub struct Progress {
    bar: Option<ProgressBar>,
    t_end: f64,
}

const TICKS: u64 = 10_000;

impl Progress {
    /// Shows a bar when `enabled` and stderr is a terminal.
    pub fn new(enabled: bool, t_end: f64) -> Self {
        let bar = (enabled && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr_with_hz(5));
            b.set_style(ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}").expect("valid template"));
            b.enable_steady_tick(Duration::from_millis(500));
            b
        });
        Self { bar, t_end }
    }

    /// Updates cycle, model time and time step.
    pub fn update(&self, cycle: u64, time: f64, dt: f64) {
        if let Some(b) = &self.bar {
            b.set_position(((time / self.t_end).clamp(0.0, 1.0) * TICKS as f64) as u64);
            b.set_message(format!("cycle {cycle}  t = {time:.4e} s  dt = {dt:.3e} s"));
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
