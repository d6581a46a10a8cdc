//! Run log: OpenFOAM-style lines on standard output, plus a progress line (simulated time,
//! steps/s, ETA) on standard error when it is a terminal.

use std::io::{IsTerminal, Write};
use std::time::Instant;

/// The log of a run.
pub struct RunLog {
    start: Instant,
    quiet: bool,
    progress: bool,
}

impl RunLog {
    /// A log printing to stdout (nothing when `quiet`).
    pub fn new(quiet: bool) -> Self {
        RunLog {
            start: Instant::now(),
            quiet,
            progress: std::io::stderr().is_terminal(),
        }
    }
    /// One line.
    pub fn line(&mut self, s: &str) {
        if !self.quiet {
            println!("{s}");
        }
    }
    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
    /// `ExecutionTime = … s  ClockTime = … s` and the progress line.
    pub fn end_step(&mut self, t: f64, t0: f64, t_end: f64, steps: usize) {
        let el = self.elapsed();
        self.line(&format!(
            "ExecutionTime = {:.2} s  ClockTime = {:.0} s\n",
            el,
            el.round()
        ));
        if self.progress && !self.quiet {
            let rate = steps as f64 / el.max(1e-9);
            let frac = ((t - t0) / (t_end - t0).max(1e-300)).clamp(0.0, 1.0);
            let eta = if frac > 0.0 {
                el * (1.0 - frac) / frac
            } else {
                0.0
            };
            eprint!(
                "\r[granfoam] t = {t:.6} / {t_end}  {:.1} steps/s  ETA {:.0} s   ",
                rate, eta
            );
            let _ = std::io::stderr().flush();
        }
    }
}
