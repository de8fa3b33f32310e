//! One pipeline of `2(P+R)+1` shading processors, cycle by cycle (section 3.2, Table 4).
//!
//! Every command that costs cycles travels through the processors in stream order. Processor
//! `i` starts command `k` when it has arrived (it left processor `i-1`, plus the hand-over
//! cycles into `i`) and `i` has handed its previous command on; it is then busy for the
//! command's cycles. It may hand the command on when the link to `i+1` has room: with buffer
//! depth `b` up to `b` commands wait between two processors, so command `k` may leave `i` once
//! `i+1` has handed on command `k-b-1`. Depth 0 is the systolic hand-over (a finished processor
//! stalls until the next one takes its command); the last processor never stalls (the filter
//! stage takes what it is given).
//!
//! The simulation is event-exact with no event queue: for a FIFO line the times obey
//!
//! ```text
//! start[i][k]  = max(leave[i-1][k] + handover[i], leave[i][k-1])
//! finish[i][k] = start[i][k] + cycles[i][k]
//! leave[i][k]  = max(finish[i][k], leave[i+1][k-b-1])        (i < n-1; = finish for the last)
//! ```
//!
//! so each command is one pass over the processors, keeping the last `b+1` leave times of each.

/// How the stream reaches the first processor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feed {
    /// Every command is waiting at time 0: the pipeline runs as fast as it can (frame cycles).
    Saturated,
    /// Command `k` of a pipeline is there at `k · interval` cycles.
    Objects(u64),
    /// The commands of pixel `n` of a pipeline are there at `n · interval` cycles (pixels dealt
    /// at the due rate).
    Pixels(u64),
    /// As `Objects`, with the interval the pipeline's beat (its slowest processor per surface):
    /// the pipeline is fed exactly as fast as it can take surfaces, as Table 5 assumes.
    Beat,
}

/// What one processor did during a run: `busy + stalled + idle` = the run's cycles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ProcessorStats {
    /// Cycles computing (Table 4's cycles of the commands it served).
    pub busy: u64,
    /// Cycles holding a finished command the next processor could not take yet.
    pub stalled: u64,
    /// Cycles with nothing to do (waiting for input, before the first and after the last).
    pub idle: u64,
}

/// The timing of one pipeline (the golden `proof_shading::Pipeline` says what it computes, this
/// when): its state between two commands.
#[derive(Debug, Clone)]
pub struct TimedPipeline {
    n: usize,
    /// `b + 1`: the commands between leaving processor `i` and leaving processor `i+1`.
    depth: usize,
    /// `leave[i][k mod depth]`: when processor `i` handed on each of its last `depth` commands.
    leave: Vec<u64>,
    handover: Vec<u64>,
    busy: Vec<u64>,
    stalled: Vec<u64>,
    /// Commands pushed so far.
    count: u64,
    /// When the last command left the last processor.
    out: u64,
}

impl TimedPipeline {
    /// An empty pipeline of `handover.len()` processors at time 0, with `buffer_depth`
    /// commands of room between two processors.
    pub fn new(handover: &[u32], buffer_depth: usize) -> TimedPipeline {
        let n = handover.len();
        let depth = buffer_depth + 1;
        TimedPipeline {
            n,
            depth,
            leave: vec![0; n * depth],
            handover: handover.iter().map(|&h| h as u64).collect(),
            busy: vec![0; n],
            stalled: vec![0; n],
            count: 0,
            out: 0,
        }
    }

    /// Processors of the pipeline.
    pub fn processors(&self) -> usize {
        self.n
    }

    /// Commands pushed so far.
    pub fn commands(&self) -> u64 {
        self.count
    }

    /// Pass one command through every processor. `cycles[i]` is its cost in processor `i`;
    /// `available` is when it reaches the pipeline. Returns when processor 0 started it and
    /// when it left the last processor.
    #[inline]
    // The loop reads processor i's and i+1's rows of several arrays: an index says that best.
    #[allow(clippy::needless_range_loop)]
    pub fn push(&mut self, cycles: &[u32], available: u64) -> (u64, u64) {
        let (n, d) = (self.n, self.depth);
        assert_eq!(cycles.len(), n, "a command's cycles name every processor");
        if d == 1 {
            return self.push_systolic(cycles, available);
        }
        // Ring positions of command k (overwriting k-d = k-b-1) and of command k-1.
        let cur = (self.count % d as u64) as usize;
        let prev = if cur == 0 { d - 1 } else { cur - 1 };
        let mut arrive = available;
        let mut first_start = 0;
        let mut leave = 0;
        for i in 0..n {
            let row = i * d;
            // Start when the command is here and the previous one has been handed on.
            let start = arrive.max(self.leave[row + prev]);
            if i == 0 {
                first_start = start;
            }
            let finish = start + cycles[i] as u64;
            // Hand on once the next processor has handed on command k-b-1 (room in the link).
            leave = if i + 1 < n {
                finish.max(self.leave[row + d + cur])
            } else {
                finish
            };
            self.busy[i] += cycles[i] as u64;
            self.stalled[i] += leave - finish;
            self.leave[row + cur] = leave;
            if i + 1 < n {
                arrive = leave + self.handover[i + 1];
            }
        }
        self.count += 1;
        self.out = leave;
        (first_start, leave)
    }

    /// [`TimedPipeline::push`] for depth 0 (the systolic hand-over), where `leave[i]` holds just the
    /// previous command's time: the same recurrences, without ring indexing.
    #[inline]
    #[allow(clippy::needless_range_loop)]
    fn push_systolic(&mut self, cycles: &[u32], available: u64) -> (u64, u64) {
        let n = self.n;
        let (leave, handover) = (&mut self.leave[..n], &self.handover[..n]);
        let (busy, stalled, cycles) = (&mut self.busy[..n], &mut self.stalled[..n], &cycles[..n]);
        let mut arrive = available;
        let mut first_start = 0;
        let mut out = 0;
        for i in 0..n {
            let start = arrive.max(leave[i]);
            if i == 0 {
                first_start = start;
            }
            let c = cycles[i] as u64;
            let finish = start + c;
            // leave[i + 1] still holds the next processor's previous command.
            out = if i + 1 < n {
                finish.max(leave[i + 1])
            } else {
                finish
            };
            busy[i] += c;
            stalled[i] += out - finish;
            leave[i] = out;
            if i + 1 < n {
                arrive = out + handover[i + 1];
            }
        }
        self.count += 1;
        self.out = out;
        (first_start, out)
    }

    /// When the last command left the last processor: the run's cycles.
    pub fn finish(&self) -> u64 {
        self.out
    }

    /// Busy, stalled and idle cycles of each processor over `0..finish()`.
    pub fn stats(&self) -> Vec<ProcessorStats> {
        (0..self.n)
            .map(|i| ProcessorStats {
                busy: self.busy[i],
                stalled: self.stalled[i],
                idle: self.out.saturating_sub(self.busy[i] + self.stalled[i]),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three processors of 4, 6 and 7 cycles, one hand-over cycle into the second (R = 1).
    fn simple_r1(depth: usize) -> TimedPipeline {
        TimedPipeline::new(&[0, 1, 0], depth)
    }

    #[test]
    fn one_command_takes_the_sum_of_cycles_and_hand_overs() {
        let mut p = simple_r1(0);
        // 4 + (1 + 6) + 7 = 18 = 14R + 4 for R = 1.
        assert_eq!(p.push(&[4, 6, 7], 0), (0, 18));
    }

    #[test]
    fn systolic_hand_over_worked_by_hand() {
        let mut p = simple_r1(0);
        // Command 0: p0 0..4, p1 5..11, p2 11..18.
        assert_eq!(p.push(&[4, 6, 7], 0), (0, 18));
        // Command 1: p0 4..8, stalls until p1 hands command 0 on at 11; p1 12..18; p2 18..25.
        assert_eq!(p.push(&[4, 6, 7], 0), (4, 25));
        // Command 2: p0 11..15, stalls to 18; p1 19..25; p2 25..32: one per 7 cycles.
        assert_eq!(p.push(&[4, 6, 7], 0), (11, 32));
        let s = p.stats();
        assert_eq!(
            s[0],
            ProcessorStats {
                busy: 12,
                stalled: 3 + 3,
                idle: 32 - 12 - 6
            }
        );
        assert_eq!(
            s[1],
            ProcessorStats {
                busy: 18,
                stalled: 0,
                idle: 32 - 18
            }
        );
        assert_eq!(
            s[2],
            ProcessorStats {
                busy: 21,
                stalled: 0,
                idle: 11
            }
        );
    }

    #[test]
    fn a_buffer_lets_the_first_processor_run_ahead() {
        // Depth 2 between processors: p0 never stalls on three commands.
        let mut p = simple_r1(2);
        assert_eq!(p.push(&[4, 6, 7], 0), (0, 18));
        assert_eq!(p.push(&[4, 6, 7], 0), (4, 25));
        assert_eq!(p.push(&[4, 6, 7], 0), (8, 32));
        assert_eq!(p.stats()[0].stalled, 0);
    }

    #[test]
    fn a_slow_processor_behind_a_fast_one_with_no_buffer() {
        // 2 then 10 cycles, no hand-over: p0 holds each command until p1 takes it.
        let mut p = TimedPipeline::new(&[0, 0], 0);
        assert_eq!(p.push(&[2, 10], 0), (0, 12));
        assert_eq!(p.push(&[2, 10], 0), (2, 22)); // p0 2..4, waits to 12; p1 12..22
        assert_eq!(p.push(&[2, 10], 0), (12, 32)); // p0 12..14, waits to 22; p1 22..32
        assert_eq!(
            p.stats()[0],
            ProcessorStats {
                busy: 6,
                stalled: 8 + 8,
                idle: 32 - 22
            }
        );
    }

    #[test]
    fn a_buffer_shortens_a_frame_whose_bottleneck_moves() {
        // Two processors; A = (1, 5) cycles, B = (5, 1); the stream A A B B.
        let stream = [[1, 5], [1, 5], [5, 1], [5, 1]];
        // Depth 0: A0 p0 0..1, p1 1..6; A1 p0 1..2 waits to 6, p1 6..11; B2 p0 6..11, p1 11..12;
        // B3 p0 11..16, p1 16..17.
        let mut p = TimedPipeline::new(&[0, 0], 0);
        let out: Vec<u64> = stream.iter().map(|c| p.push(c, 0).1).collect();
        assert_eq!(out, vec![6, 11, 12, 17]);
        // Depth 1: A1 waits in the buffer, so p0 goes on: B2 p0 2..7, p1 11..12; B3 p0 7..12,
        // p1 12..13.
        let mut p = TimedPipeline::new(&[0, 0], 1);
        let out: Vec<u64> = stream.iter().map(|c| p.push(c, 0).1).collect();
        assert_eq!(out, vec![6, 11, 12, 13]);
    }

    #[test]
    fn late_commands_leave_the_pipeline_idle() {
        let mut p = simple_r1(0);
        assert_eq!(p.push(&[4, 6, 7], 100), (100, 118));
        assert_eq!(
            p.stats()[2],
            ProcessorStats {
                busy: 7,
                stalled: 0,
                idle: 111
            }
        );
    }
}
