//! The fewest parallel pipelines `p` that shade every frame of a stream within a frame's
//! budget of cycles (`proof simulate --pipelines auto`): Table 5's `p`, found by simulation
//! rather than by the formula.

use crate::frame::{simulate, Report, SimConfig};
use crate::TimingError;
use proof_fixed::profile::Timing;
use proof_stream::Stream;

/// The fewest pipelines for which every frame takes at most `budget` cycles under `base`
/// (its `pipelines` ignored), and whether that many meet it. `single` is the stream's report
/// on one pipeline. It assumes that more pipelines never make a frame slower: from the
/// perfectly balanced share of one pipeline's cycles it doubles until the frame fits, then
/// bisects. `false` when even one pipeline per pixel (at most `most_pipelines`) does not fit.
pub fn fewest_pipelines(
    stream: &Stream,
    timing: &Timing,
    base: &SimConfig,
    single: &Report,
    budget: f64,
    most_pipelines: usize,
) -> Result<(usize, bool), TimingError> {
    let worst = single.frames.iter().map(|f| f.cycles).max().unwrap_or(0) as f64;
    let most = single
        .frames
        .iter()
        .map(|f| f.pixels)
        .max()
        .unwrap_or(1)
        .clamp(1, most_pipelines as u64) as usize;
    let fits = |p: usize| -> Result<bool, TimingError> {
        let r = simulate(
            stream,
            timing,
            &SimConfig {
                pipelines: p,
                ..*base
            },
        )?;
        Ok(r.frames.iter().all(|f| f.cycles as f64 <= budget))
    };
    // 1. The balanced share; 2. doubling until it fits; 3. bisecting between.
    let mut lo = ((worst / budget).ceil() as usize).clamp(1, most);
    if fits(lo)? {
        return Ok((lo, true));
    }
    let mut hi = lo;
    loop {
        if hi >= most {
            return Ok((most, fits(most)?));
        }
        hi = (hi * 2).min(most);
        if fits(hi)? {
            break;
        }
        lo = hi;
    }
    // lo does not fit, hi does.
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if fits(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok((hi, true))
}
