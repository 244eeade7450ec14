//! Scoring against ground truth: the lateral offset from the corridor's centre line and the
//! heading error in straight corridors, and every wall edge a side sensor passes (the true
//! junction edges), matched against the edges the control module detected.
//!
//! None of it reaches the control module: it is what the bench and the tests judge it by.

use super::body::Body;
use super::ir::{beam, IrTiming};
use super::world::{blocked, cell_at, CELL_M};
use super::PhysicsRun;
use labyrint_core::State;
use labyrint_maze::Maze;

/// A detection within this many samples of a true edge on its side matches it (and up to
/// the IR units' lag more after it, [`IrTiming::lag_samples`]).
const MATCH_SAMPLES: u64 = 3;

/// The ground truth gathered over a run.
#[derive(Default)]
pub(crate) struct Scoring {
    lateral_sq: f64,
    heading_sq: f64,
    lateral_n: u64,
    max_lateral_m: f64,
    /// Where the current straight run began.
    straight_since: (f64, f64),
    /// The sample the current arc began at.
    arc_since: u64,
    edges: Edges,
}

/// Driving along a corridor (not stopping, turning or standing).
fn driving(s: State) -> bool {
    matches!(
        s,
        State::DriveAndMap | State::DriveForward | State::StepForward
    )
}

/// Rolling straight along a corridor, braking to a centre included: the junction detector
/// runs in all of these, so the wall edges its side sensors pass are scored in all of them
/// (an edge passed just before the brake is detected in it, a sample or more later).
fn rolling(s: State) -> bool {
    driving(s) || s == State::Stop
}

/// In a turn in motion.
fn arcing(s: State) -> bool {
    matches!(s, State::ArcLeft | State::ArcRight)
}

impl Scoring {
    /// A run starting with the body here, its IR units timed and shaped by `timing`: the
    /// truth follows their beam, and a detection may come up to [`IrTiming::lag_samples`]
    /// after its edge beyond the 3 every detection is allowed (see [`Edges::score`]).
    pub(crate) fn new(body: &Body, timing: IrTiming) -> Scoring {
        Scoring {
            straight_since: (body.x, body.y),
            edges: Edges {
                timing,
                ..Edges::default()
            },
            ..Scoring::default()
        }
    }

    /// One sample: the control module is in `state` (it was in `last_state`), and detected
    /// these junction edges (left, right).
    pub(crate) fn sample(
        &mut self,
        maze: &Maze,
        body: &Body,
        state: State,
        last_state: State,
        sample: u64,
        junction: (bool, bool),
    ) {
        if !driving(state) || state != last_state && !driving(last_state) {
            self.straight_since = (body.x, body.y);
        }
        if arcing(state) && !arcing(last_state) {
            self.arc_since = sample;
        }
        if rolling(state) {
            self.edges.sample(maze, body, sample, junction, true);
        } else if arcing(state)
            && sample - self.arc_since < MATCH_SAMPLES + self.edges.timing.lag_samples()
        {
            // An arc begins as its inner front sensor passes the opening's edge, and the
            // detector (reporting over the arc's first 40 mm) shows that edge up to a period
            // later: its detections in the arc's first samples are scored, and the edges its
            // sensors pass there may bear them out, but none of those is asked of it (the
            // detector is not for arcs).
            self.edges.sample(maze, body, sample, junction, false);
        } else {
            self.edges.pause();
        }
        if !driving(state) {
            return;
        }
        let axis = (body.a / std::f64::consts::FRAC_PI_2).round() * std::f64::consts::FRAC_PI_2;
        let (row, col) = cell_at(body.x, body.y);
        let (cx, cy) = (col as f64 * CELL_M + 0.2, -(row as f64 * CELL_M + 0.2));
        let (ux, uy) = (axis.cos(), axis.sin());
        let lateral = -(body.x - cx) * uy + (body.y - cy) * ux;
        let side = |s: f64| blocked(maze, cx - uy * s * CELL_M, cy + ux * s * CELL_M);
        // Straight corridors only, after their first cell (the PD needs one to take over
        // from a turn, a junction or a room).
        if !(side(1.0) && side(-1.0)) {
            self.straight_since = (body.x, body.y);
        }
        let (sx, sy) = self.straight_since;
        let moved = ((body.x - sx).powi(2) + (body.y - sy).powi(2)).sqrt();
        if moved > CELL_M && state != State::StepForward {
            self.lateral_sq += lateral * lateral;
            self.heading_sq += (body.a - axis).powi(2);
            self.lateral_n += 1;
            self.max_lateral_m = self.max_lateral_m.max(lateral.abs());
        }
    }

    /// The figures into the run's result.
    pub(crate) fn finish(&self, out: &mut PhysicsRun) {
        out.max_lateral_m = self.max_lateral_m;
        out.lateral_samples = self.lateral_n;
        if self.lateral_n > 0 {
            out.rms_lateral_m = (self.lateral_sq / self.lateral_n as f64).sqrt();
            out.rms_heading_rad = (self.heading_sq / self.lateral_n as f64).sqrt();
        }
        let (tr, det, fa, mi) = self.edges.score();
        (
            out.junctions_true,
            out.junctions_detected,
            out.junctions_false,
            out.junctions_missed,
        ) = (tr, det, fa, mi);
    }
}

/// True wall edges passed by the side sensors, and the detector's events, for scoring.
#[derive(Default)]
struct Edges {
    /// Last wall state seen by each side sensor (true: wall within 0.2 m beside it).
    last: Option<[bool; 4]>,
    /// Samples at which a true edge was passed, per side (left, right).
    truth: [Vec<u64>; 2],
    /// The same in an arc's first samples: a detection near one is no false edge, and none
    /// is missed if no detection comes.
    unasked: [Vec<u64>; 2],
    /// Samples at which the detector fired, per side.
    detected: [Vec<u64>; 2],
    /// The IR model, whose beam the truth follows.
    timing: IrTiming,
}

impl Edges {
    /// Not driving straight: the next sample starts afresh.
    fn pause(&mut self) {
        self.last = None;
    }

    /// One sample's truth and detections; `asked`: the truth's edges must be detected.
    fn sample(&mut self, maze: &Maze, body: &Body, sample: u64, det: (bool, bool), asked: bool) {
        // Ground truth: does each sensor's beam, as it is now, read a wall within the robot's
        // wall threshold (200 mm)? Along the sensor's own beam, so that a robot at an angle
        // (placed askew, or knocked) passes an edge where its sensor does, not where a point
        // beside it would; without noise, faults or the unit's timing (the detector is
        // allowed its lag, see `score`), so that the figure is the detector's.
        let timing = self.timing;
        let sensors = body.model.side_sensors();
        let walls: [bool; 4] = std::array::from_fn(|i| {
            let (fx, fy, dir) = sensors[i];
            let (sx, sy) = body.world_point(fx, fy);
            beam(maze, (sx, sy, body.a + dir), 0.3, timing, |_| 1.0) < 0.2
        });
        if let Some(last) = self.last {
            for (i, side) in [(0usize, 0usize), (1, 0), (2, 1), (3, 1)] {
                if walls[i] != last[i] {
                    if asked {
                        self.truth[side].push(sample);
                    } else {
                        self.unasked[side].push(sample);
                    }
                }
            }
        }
        self.last = Some(walls);
        // One edge may push the rate over the threshold two samples running: one event.
        for (side, fired) in [(0, det.0), (1, det.1)] {
            let v = &mut self.detected[side];
            if fired && v.last().is_none_or(|&l| sample > l + 2) {
                v.push(sample);
            }
        }
    }

    /// (true, detected, false, missed): a detection within 3 samples of a true edge on the
    /// same side matches it, or up to [`IrTiming::lag_samples`] more after it. The truth is the sample
    /// at which a sensor's axis passed the edge; a free-running IR unit measures up to one
    /// period (47.9 ms, 3 samples) later, and the checks' median passes the change a sample
    /// after the frame that brought it.
    fn score(&self) -> (u32, u32, u32, u32) {
        // Samples a detection may lag its edge beyond 3: the IR units' measurement delay.
        let lag = self.timing.lag_samples();
        let near = |d: u64, t: u64| {
            d.abs_diff(t) <= MATCH_SAMPLES || (d > t && d - t <= MATCH_SAMPLES + lag)
        };
        let mut fa = 0;
        let mut mi = 0;
        for side in 0..2 {
            fa += self.detected[side]
                .iter()
                .filter(|&&d| {
                    !self.truth[side]
                        .iter()
                        .chain(&self.unasked[side])
                        .any(|&t| near(d, t))
                })
                .count();
            mi += self.truth[side]
                .iter()
                .filter(|&&t| !self.detected[side].iter().any(|&d| near(d, t)))
                .count();
        }
        let tr = self.truth[0].len() + self.truth[1].len();
        let det = self.detected[0].len() + self.detected[1].len();
        (tr as u32, det as u32, fa as u32, mi as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A detection in an arc's first samples matches the edge passed just before the arc,
    /// or one passed in them; an edge passed in them and never detected is not missed; a
    /// detection there near no edge at all is invented.
    #[test]
    fn an_arc_s_first_samples_score_detections_and_ask_for_no_edge() {
        let mut e = Edges {
            timing: IrTiming::DataSheet,
            ..Edges::default()
        };
        // Before the arc (asked): an edge at 100 on the left; the arc begins at 102.
        e.truth[0].push(100);
        // In the arc's first samples (not asked): one on the right at 103, never detected,
        // and one on the left at 120.
        e.unasked[1].push(103);
        e.unasked[0].push(120);
        // Detected: the edge of 100 at 105 (in the arc, within the IR units' lag), that of
        // 120 at 122, and one near no edge at 140.
        e.detected[0].extend([105, 122, 140]);
        assert_eq!(e.score(), (1, 3, 1, 0));
        // Without the detection in the arc, the edge before it is missed.
        e.detected[0] = vec![122, 140];
        assert_eq!(e.score(), (1, 2, 1, 1));
    }
}
