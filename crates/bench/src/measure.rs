//! Timing: a warm-up, then several timed runs, reported by their median (a figure robust to the
//! other processes of a shared 2-core machine, which the mean is not).

use crate::peer::median;
use std::time::Instant;

/// The times of the timed runs of one measurement, in seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct RunTimes {
    pub seconds: Vec<f64>,
}

impl RunTimes {
    pub fn median(&self) -> f64 {
        median(&self.seconds)
    }
    /// `work` units per second at the median time.
    pub fn rate(&self, work: f64) -> f64 {
        work / self.median()
    }
}

/// Run `f` `warmup` times untimed, then `runs` times timed.
pub fn time_runs<T>(warmup: u32, runs: u32, mut f: impl FnMut() -> T) -> RunTimes {
    for _ in 0..warmup {
        std::hint::black_box(f());
    }
    let seconds = (0..runs)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .collect();
    RunTimes { seconds }
}

/// The 1-minute load average (from /proc/loadavg), printed beside timings: other processes on
/// a 2-core machine slow every figure, ours and the peer's alike.
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The CPU's model name (`/proc/cpuinfo`), for the figures' record.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name") || l.starts_with("CPU part"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_counted_and_warmup_untimed() {
        let mut calls = 0;
        let t = time_runs(2, 5, || calls += 1);
        assert_eq!(calls, 7);
        assert_eq!(t.seconds.len(), 5);
        assert!(t.median() >= 0.0);
    }
}
