//! Smooth turns (`arc_left`, `arc_right`): a quarter turn driven in motion on a known route,
//! along a quarter circle of [`ARC_R_MM`] (half a cell) from the boundary before the turn
//! cell's centre to the boundary after it, instead of a stop on the centre, a turn on the
//! spot and a start.
//!
//! Where it is used: on a known route (returning, delivering, going home) at the end of a
//! straight, when the route turns left or right there ([`Params::arc_turns`]). The decision
//! for the turn cell is taken earlier than usual, [`ARC_READ_MM`] before its centre (the
//! sides are not read there: both sensors of a side face different cells), and the straight
//! is braked to the arc's speed for the arc's start. A dead end, the route's ends (drop,
//! load, done) and a robot knocked since its last centre or beside a wall keep the stop and
//! the turn on the spot.
//!
//! In the arc the centring is off, and the junction detector only reports, for its first
//! [`ARC_REPORT_MM`]: the arc begins as the inner front sensor passes the edge of the
//! opening it turns into, and a free-running IR unit shows that edge up to a period later
//! (as an edge before a stop shows while the robot brakes); nothing is done with it, the
//! detector is reset at the arc's end. The outer wheel runs at
//! `v (1 + b / 2R)`, the inner at `v (1 - b / 2R)` (`b` the wheel track), and the gyro holds
//! the heading to the arc's, `travel / R`, from the encoders. The arc ends once the quarter
//! is driven and the gyro is within [`ARC_DONE_MRAD`] of the new corridor's heading (the
//! heading the walls last gave plus a quarter); the robot is then on the boundary after the
//! turn cell, [`ARC_R_MM`] past its centre in the new direction, and the walls and their
//! edges take over the centring and the cell tracking again.
//!
//! The mission's decision for the turn cell's next motion (a cell forward along the new
//! corridor) is taken during the arc, from an observation that reads nothing (the robot is
//! not where that cell's walls are read).

use super::io::{duty_for, forward, MotorCommand, Params};
use super::{Robot, State, Telemetry, QUARTER_MRAD};
use crate::control::sensor::SensorFrame;
use crate::mapping::cell::Turn;
use crate::mapping::mission::{Motion, Task};
use crate::mapping::observe::Observation;
use core::task::Poll;

/// The arc's radius, mm: half a cell, so that the robot's centre runs from the boundary
/// before the turn cell's centre to the one after it. The body's outer corner sweeps 325 mm
/// from the inner post (the outer walls are 400 mm from it), its inner side 100 mm.
pub const ARC_R_MM: i32 = 200;

/// The quarter circle's length, um (`pi / 2 x 200 mm`).
pub const ARC_QUARTER_UM: i32 = 314_159;

/// Where the decision for a turn cell is taken when an arc may follow, mm before its
/// centre: the arc's start, and the 40 mm a decision takes at the arc's speed (a route's
/// fill is a call of its own: two ticks at least).
pub const ARC_READ_MM: i32 = ARC_R_MM + 40;

/// A decision for an arc that comes in later than this past the arc's start, mm, is carried
/// out by a stop and a turn on the spot instead.
pub const ARC_LATE_MM: i32 = 10;

/// The arc is done once the gyro is within this of the new corridor's heading, mrad.
pub const ARC_DONE_MRAD: i32 = 30;

/// Samples after an arc in which the junction detector reports no edge: the IR units still
/// hold readings taken in the arc (one measurement period, 38 ms, and the checks' sample).
pub const ARC_HOLD_SAMPLES: u8 = 3;
/// The junction detector reports (telemetry only) over the arc's first this many mm: 40
/// mm, 6 samples at the arc's 300 mm/s, is the IR units' longest period (47.9 ms) and the
/// checks' median sample after an edge passed as the arc began.
pub const ARC_REPORT_MM: i32 = 40;

/// Past the quarter by this, mm, the arc ends whatever the gyro says (the heading hold then
/// goes on in the corridor).
pub const ARC_OVERRUN_MM: i32 = 60;

impl Params {
    /// The speed an arc is driven at, mm/s: the exploring speed, or less where the outer
    /// wheel (`1 + b / 2R` times as fast) would pass 9/10 of the motors' top speed (the rest
    /// is the heading hold's).
    pub fn arc_speed_mm_s(&self) -> i32 {
        let top = self.full_speed_mm_s as i32 * 9 / 10;
        let b = self.geometry().track_mm as i32;
        let limit = top * 2 * ARC_R_MM / (2 * ARC_R_MM + b).max(1);
        (self.speed_mm_s as i32).min(limit).max(40)
    }
}

/// An observation that tells the map nothing: taken where the robot does not stand to read
/// a cell (in an arc).
pub(super) const fn unseen() -> Observation {
    Observation {
        left_blocked: false,
        right_blocked: false,
        ahead_open: 0,
        ahead_blocked: false,
        on_goal: false,
        blind: (true, true),
    }
}

impl Robot {
    /// Whether the straight under way may end in an arc: arcs on, a known route, its last
    /// cell, not knocked since the last centre, the position along the corridor set since
    /// the last arc (a wall edge, or a start from rest) and across it by a wall beside the
    /// robot since its last start or arc (`anchored`), and every side sensor working (with
    /// one down the corridor's heading, the arc's base, is less sure: a stuck sensor left
    /// one 10 degrees off, and the arc ended in the wall).
    pub(super) fn arc_may_follow(&self) -> bool {
        cfg!(feature = "arcs")
            && self.params.arc_turns
            && self.mission.task() != Task::Explore
            && self.run_end == 0
            && !self.anchor.knocked
            && self.anchored == super::ALONG | super::ACROSS
            && self.faulty == [false; 4]
    }

    /// Starts the arc `t` (left or right) `to_centre` mm before the turn cell's centre (the
    /// arc beginning at [`ARC_R_MM`]), and the mission's decision for the turn cell.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn begin_arc(&mut self, t: Turn, to_centre: i32) -> State {
        self.arc = None;
        // The wheels' duties by the feed-forward: `v (1 +- b / 2R)`.
        let p = &self.params;
        let v = p.arc_speed_mm_s();
        let diff = v * p.geometry().track_mm as i32 / (2 * ARC_R_MM);
        self.arc_duty = (duty_for(p, v + diff), duty_for(p, (v - diff).max(0)));
        // The steering trim, learnt on the straights at their duty (the run speed's on a
        // route), at the arc's: the motors' mismatch is a gain, its trim in proportion to the
        // duty (at a run speed of 540 the trim of the straights turned the left arcs 50 mm
        // wide).
        let run = duty_for(p, p.run_speed_mm_s as i32).max(1) as i32;
        self.arc_trim = ((self.trim_acc >> 8) * duty_for(p, v) as i32 / run) as i16;
        self.v_ref_mm_s = v;
        self.turn_start_mrad = self.yaw_goal_mrad;
        self.turn_target_mrad = self.yaw_goal_mrad + super::turn::quarters(t) * QUARTER_MRAD;
        // The travel since the arc's start.
        self.track.s_um = (ARC_R_MM - to_centre).max(0) * 1000;
        self.track.front_wall_forget();
        // (The junction detector reports over the arc's first `ARC_REPORT_MM`; its end
        // resets it.)
        let obs = unseen();
        self.planning = Some(obs);
        self.follow = true;
        self.mission.begin_decision(&obs);
        if t == Turn::Left {
            State::ArcLeft
        } else {
            State::ArcRight
        }
    }

    /// One part of the follow-up decision, and its answer if it is in: a cell forward (the
    /// new corridor's straight, counted from the turn cell), or a failure.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn arc_follow(&mut self) {
        let Poll::Ready(r) = self.mission.resume() else {
            return;
        };
        self.planning = None;
        self.follow = false;
        match r {
            // From the turn cell: the straight ends `straight` cells on, one of them this
            // segment's.
            Ok(Motion::Forward) => self.run_end = self.mission.straight().saturating_sub(1),
            Ok(_) => self.fail(crate::Failure::Route(
                crate::mapping::route::RouteError::Broken(self.mission.pose().0),
            )),
            Err(e) => self.fail(e),
        }
    }

    /// `arc_left`, `arc_right`: one tick of the arc.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn arc(&mut self) -> (MotorCommand, MotorCommand) {
        if self.planning.is_some() {
            self.arc_follow();
            if self.state == State::Failed {
                return (super::io::stopped(), super::io::stopped());
            }
        }
        let left = self.state == State::ArcLeft;
        let travel = self.track.s_um.max(0);
        // The heading the arc has reached, from the travel: um over mm is mrad, and 41 / 8192
        // is 1 / 200 within 0.1 % (no division on the chip).
        let swept = ((travel * 41) >> 13).min(QUARTER_MRAD);
        let theta_ref = self.turn_start_mrad + if left { swept } else { -swept };
        let err = self.track.yaw_mrad - self.turn_target_mrad;
        if travel >= ARC_QUARTER_UM
            && (err.abs() < ARC_DONE_MRAD || travel >= ARC_QUARTER_UM + ARC_OVERRUN_MM * 1000)
        {
            return self.end_arc(travel);
        }
        // Outer and inner wheels (the duties [`Robot::begin_arc`] set) while the quarter
        // lasts, then straight (their mean: the feed-forward is linear in the speed). The
        // wheels lag their duties by the motors' time constant, and so does the turn rate:
        // the quarter's duties end that much travel early (mm/s times ms is um), and the rate
        // dying away turns the rest. Held to the end, the turn went on for some 110 mrad past
        // the quarter at 380 mm/s, the arc ran on to its overrun, and the rear sensors passed
        // the next boundary's wall edges while the detector was still held: 431 edges missed
        // over 195 runs exploring at 400 mm/s (docs/physics.md).
        let lead = self.v_ref_mm_s * self.params.geometry().motor_tau_ms as i32;
        let (outer, inner) = self.arc_duty;
        let (outer, inner) = if travel < ARC_QUARTER_UM - lead {
            (outer, inner)
        } else {
            let mean = ((outer as u16 + inner as u16) / 2) as u8;
            (mean, mean)
        };
        let (l, r) = if left { (inner, outer) } else { (outer, inner) };
        // The gyro holds the arc's heading (u > 0 turns the nose left), twice as stiff as
        // the heading hold of a straight (the hold's law at twice the error), on top of the
        // steering trim scaled to the arc's duty ([`Robot::begin_arc`]).
        let u = self.heading_hold(2 * theta_ref - self.track.yaw_mrad, inner.max(outer) / 2)
            + self.arc_trim as i32;
        let l = (l as i32 - u).clamp(0, 255) as u8;
        let r = (r as i32 + u).clamp(0, 255) as u8;
        (forward(l), forward(r))
    }

    /// In the arc, before [`Robot::arc`]: the junction detector's report over the arc's first
    /// [`ARC_REPORT_MM`] (telemetry only).
    pub(super) fn arc_report(&mut self, f: &SensorFrame, tele: &mut Telemetry) {
        if self.track.s_um < ARC_REPORT_MM * 1000 {
            let (l, r) = self.junction.update(f.side_mm, self.params.junction_mm_s);
            tele.junction = (l.is_some(), r.is_some());
        }
    }

    /// The arc is done: on the boundary after the turn cell, along the new corridor.
    fn end_arc(&mut self, travel: i32) -> (MotorCommand, MotorCommand) {
        self.yaw_goal_mrad = self.turn_target_mrad;
        self.track.s_um = ARC_R_MM * 1000 + (travel - ARC_QUARTER_UM).max(0);
        self.decided = false;
        self.anchored = 0;
        self.quiet = 0;
        self.lone_open_um = [0; 2];
        self.junction.reset_holding(ARC_HOLD_SAMPLES);
        self.anchor.drive_begins();
        self.state = self.drive_state();
        let v = duty_for(&self.params, self.v_ref_mm_s);
        (forward(v), forward(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::robot::inputs_of;
    use crate::{Mission, StopRule, Strategy};

    /// In an arc's first [`ARC_REPORT_MM`] the junction detector reports an edge (the
    /// opening's, passed as the arc began), and nothing is made of it; later in the arc it
    /// reports nothing.
    #[test]
    fn the_detector_reports_over_an_arc_s_first_40_mm_only() {
        let mut r = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        r.state = State::ArcLeft;
        r.track.s_um = 0;
        // 10 ticks a sample: 5.2 mm.
        let mut enc = 1000;
        let mut step = |r: &mut Robot, side| {
            enc += 10;
            r.step(&inputs_of(side, 0, (enc, enc))).telemetry.junction
        };
        for _ in 0..3 {
            assert_eq!(step(&mut r, [100; 4]), (false, false));
        }
        // The front-left sensor past the wall's end (the checks pass it once confirmed).
        let seen = [
            step(&mut r, [300, 100, 100, 100]),
            step(&mut r, [300, 100, 100, 100]),
        ];
        assert!(seen.contains(&(true, false)), "{seen:?}");
        assert_eq!(r.state, State::ArcLeft);
        while r.track.s_um < ARC_REPORT_MM * 1000 {
            step(&mut r, [300, 100, 100, 100]);
        }
        for _ in 0..3 {
            assert_eq!(step(&mut r, [300, 300, 100, 100]), (false, false));
        }
    }

    #[test]
    fn the_arc_speed_keeps_the_outer_wheel_within_the_motors() {
        let mut p = Params::default();
        // 300 mm/s: the outer wheel at 300 x 285 / 200 = 427 mm/s, under 540.
        assert_eq!(p.arc_speed_mm_s(), 300);
        // 500 mm/s exploring: the outer wheel would run 712; held to 540 x 400 / 570.
        p.speed_mm_s = 500;
        assert_eq!(p.arc_speed_mm_s(), 378);
    }
}
