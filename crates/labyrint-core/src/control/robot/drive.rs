//! The driving states (SPEC 4.1-4.3): `drive_and_map`, `drive_forward`, `step_forward` and
//! `stop`, rolling from one cell centre toward the next.
//!
//! 70 mm before the next centre ([`DECIDE_BEFORE_MM`]) the robot reads the walls of that
//! cell and the corridor ahead ([`observe`]), hands them to the mission and gets the next
//! motion; a further cell forward keeps it rolling, anything else brakes it to a stop on the
//! centre. In corridors the PD law centres the robot; a wall edge from the junction detector
//! switches to `step_forward` (centring off, the gyro holds the heading the walls last gave)
//! and back on the far side.

use super::arc::{ARC_LATE_MM, ARC_READ_MM, ARC_R_MM};
use super::io::{duty_for, forward, speed_for, stopped};
use super::recentre::OFF_CENTRE_MM;
use super::tracking::Tracking;
use super::{MotorCommand, Robot, State, Telemetry, DECIDE_BEFORE_MM};
use crate::control::checks::{blind, unsure_sides};
use crate::control::pd::{apply, pd, Gains, WALL_MM};
use crate::control::sensor::{SensorFrame, SIDE_MAX_MM, T_S_MS};
use crate::mapping::cell::Turn;
use crate::mapping::mission::{Motion, Task};
use crate::mapping::observe::Observation;
use crate::mapping::time::{isqrt_u32, CELL_MM};
use core::task::Poll;

/// Turning slower than this, mrad/s, the walls' angle may correct the heading held.
const SLOW_TURN_MRAD_S: i32 = 200;

/// A side whose both readings are under this, mm, is near enough for the clearance guard.
const GUARD_MM: i32 = 60;

/// A side down to one sensor that reads no wall is believed open once it has read so over
/// this much travel, mm (longer than a second at cruise speed: a sensor that goes blind for
/// a moment reads no wall too), ...
pub const LONE_OPEN_MM: i32 = 320;
/// ... or when its reading turned to no wall within this of the cell's boundary, where a
/// real opening begins, mm.
pub const LONE_EDGE_MM: i32 = 60;
/// Where the side sensors stand along the body, in half spacings (front sensors ahead of
/// the centre).
const SENSOR_AHEAD: [i32; 4] = [1, -1, -1, 1];

/// The largest steering trim, duty steps (a 30 % mismatch at the cruise duty of some 130).
const TRIM_MAX_DUTY: i32 = 40;

/// How far a pair's difference `x_1 - x_2` may stray from what the gyro's heading against
/// the corridor gives (`d * theta`), mm: 20 mm is 0.17 rad (ten degrees), several times
/// what the walls and the gyro disagree by in a straight corridor.
pub const PAIR_TOLERANCE_MM: i32 = 20;

/// A pair reading within this of parallel heads square along its wall, mm (0.1 rad).
const SQUARE_PAIR_MM: i32 = 12;
/// The gyro within this of the held heading heads square along the corridor, mrad.
const SQUARE_MRAD: i32 = 100;

/// The speed allowed `to_end` mm before the end of a straight, mm/s: `run` until braking at
/// `brake` must begin, `sqrt(2 brake to_end)` after (computed only then: `v_ref` squared
/// against `2 brake to_end` first, a multiplication where the root costs the chip some
/// hundreds of cycles). In `u32` (at most 2 x 5000 mm/s^2 x 102 m, and 3000 mm/s squared):
/// 64-bit products cost the chip's flash a library routine.
#[inline(never)] // out of line on the chip: see `control::robot`
pub(super) fn run_limit(run: i32, brake: i32, to_end: i32, v_end: i32, v_ref: i32) -> i32 {
    // (Without arcs, the firmware's build, no straight ends at a speed.)
    let v_end = if cfg!(feature = "arcs") {
        v_end.clamp(0, run.max(0)) as u32
    } else {
        0
    };
    let room = v_end * v_end + 2 * brake.max(0) as u32 * to_end.max(0) as u32;
    let v = (v_ref.max(0) + 40).min(run).max(0) as u32;
    if v * v <= room {
        run
    } else {
        (isqrt_u32(room) as i32).clamp(40.max(v_end as i32), run.max(40))
    }
}

/// The PD gains at `v_ref` above the exploring speed `speed` (the gains' tuning): `K_P`
/// times `speed / v_ref`.
///
/// The law steers on the lateral error `e_x` and the angle `e_theta`, and the angle turns
/// into lateral speed times `v`: the loop's stiffness grows with `v`, its damping does not
/// (at 1.5 times the speed the damping ratio falls to 0.82 of its value). At 450 mm/s with
/// the gains of 300 the centring after a junction overshot (a 19-degree swerve into the start
/// cell, a re-centring into the wall) and the swerves made the junction detector miss 12 to
/// 17 edges (docs/physics.md); `K_P` scaled by the speed keeps the loop as it was tuned. At
/// the exploring speed and below, the gains as they are, without the division (the chip's
/// step has no cycles to spare for it while exploring; on known routes it has).
pub(super) fn scheduled(g: Gains, speed: i32, v_ref: i32) -> Gains {
    if v_ref <= speed || speed <= 0 {
        g
    } else {
        Gains {
            k_p: (g.k_p as i32 * speed / v_ref) as i16,
            ..g
        }
    }
}

impl Robot {
    pub(super) fn drive_state(&self) -> State {
        if self.mission.task() == Task::Explore {
            State::DriveAndMap
        } else {
            State::DriveForward
        }
    }

    /// `drive_and_map`, `drive_forward`, `step_forward` and `stop`: rolling toward the next
    /// centre.
    pub(super) fn drive(
        &mut self,
        f: &SensorFrame,
        tele: &mut Telemetry,
    ) -> (MotorCommand, MotorCommand) {
        let p = self.params;
        let cell = CELL_MM as i32;
        let (jl, jr) = self.junction.update(f.side_mm, p.junction_mm_s);
        tele.junction = (jl.is_some(), jr.is_some());
        // A wall edge stands on the boundary halfway to the next centre.
        for e in [jl, jr].into_iter().flatten() {
            let taken = self.track.wall_edge(e, cell, self.params.geometry());
            if cfg!(feature = "arcs") && taken {
                self.anchored |= super::ALONG;
            }
        }
        // The wall ahead puts the robot farther along, if the odometry lags; not past the
        // reading point of a cell not read yet.
        let max_s = if self.decided {
            cell
        } else {
            cell - DECIDE_BEFORE_MM
        };
        // (The range first: the heading's test costs cycles the chip's step has not got.)
        if Tracking::front_wall_range(f.front_mm) && self.square_on(f.side_mm) {
            self.track.front_wall(f.front_mm, cell, max_s * 1000);
        } else {
            self.track.front_wall_forget();
        }
        let s = self.track.s_mm();
        self.lone_open_track(f.side_mm);
        if cfg!(feature = "arcs") && self.follow && self.planning.is_some() {
            // An arc's follow-up decision, not in by the arc's end.
            self.arc_follow();
            if self.state == State::Failed {
                return (stopped(), stopped());
            }
        }
        // Read the next cell and decide, 70 mm before its centre (where an arc may follow,
        // before the arc's start); a decision the mission left pending goes on, one part a
        // tick.
        let arc_read = self.arc_may_follow();
        let read_at = if arc_read {
            cell - ARC_READ_MM
        } else {
            cell - DECIDE_BEFORE_MM
        };
        let poll = if !self.decided
            && s >= read_at
            && self.state != State::Stop
            && (!cfg!(feature = "arcs") || self.planning.is_none())
        {
            self.decided = true;
            if cfg!(feature = "arcs") {
                self.arc_read = arc_read;
            }
            self.cell_reached();
            let (bl, br) = self.unseen_sides();
            let (al, ar) = self.askew_pairs(f.side_mm);
            let (ol, or) = self.lone_open_doubtful(f.side_mm, s);
            let (sl, sr) = unsure_sides(&self.faulty, f);
            // Before the arc's start the two sensors of a side face different cells: the
            // sides are not read there.
            let mut obs = observe(
                f,
                if arc_read { cell - s } else { DECIDE_BEFORE_MM },
                (
                    arc_read || bl || al || ol || sl,
                    arc_read || br || ar || or || sr,
                ),
            );
            if self.anchor.knocked {
                // Knocked since the last centre: the robot may stand askew, its front sensor
                // reading a side wall ahead; it says nothing.
                ahead_unseen(&mut obs);
            }
            if self.mission.contradicts(&obs) {
                // Seen on the move, it contradicts the map: stop on the centre and look
                // again there (`decide`), before the map changes.
                self.state = State::Stop;
                None
            } else {
                self.planning = Some(obs);
                Some(self.mission.begin(&obs))
            }
        } else if self.planning.is_some() && !(cfg!(feature = "arcs") && self.follow) {
            Some(self.mission.resume())
        } else {
            None
        };
        if let (Some(Poll::Ready(r)), Some(obs)) = (poll, self.planning) {
            self.planning = None;
            let arc_read = cfg!(feature = "arcs") && core::mem::take(&mut self.arc_read);
            match r {
                Ok(Motion::Forward) => {
                    tele.decision = Some((obs, Motion::Forward));
                    // Decided before the centre of its cell: the straight from there.
                    self.run_end = self.mission.straight();
                }
                Ok(m @ Motion::Turn(t @ (Turn::Left | Turn::Right)))
                    if arc_read
                        && s <= cell - ARC_R_MM + ARC_LATE_MM
                        && !self.anchor.knocked
                        && !self.tight(f) =>
                {
                    // A quarter turn where the arc can still begin: in motion.
                    tele.decision = Some((obs, m));
                    self.arc = Some(t);
                }
                Ok(m) => {
                    tele.decision = Some((obs, m));
                    self.pending = Some(m);
                    // Decided early (an arc might have followed): the brake to the centre
                    // begins where it always does, 70 mm before it.
                    if !arc_read || s >= cell - DECIDE_BEFORE_MM {
                        self.state = State::Stop;
                    }
                }
                Err(e) => {
                    self.fail(e);
                    return (stopped(), stopped());
                }
            }
        }
        if cfg!(feature = "arcs")
            && self.pending.is_some()
            && self.state != State::Stop
            && self.track.s_mm() >= cell - DECIDE_BEFORE_MM
        {
            self.state = State::Stop;
        }
        // The arc's start: half a cell before the turn cell's centre, by the odometry or by
        // a wall ahead (the centre 200 mm from it), whichever comes first.
        if let (true, Some(t)) = (cfg!(feature = "arcs"), self.arc) {
            let mut to_centre = cell - self.track.s_mm();
            if f.front_mm < 450 {
                to_centre = to_centre.min(f.front_mm as i32 - cell / 2);
            }
            if to_centre <= ARC_R_MM {
                self.state = self.begin_arc(t, to_centre);
                return self.arc();
            }
        }
        // Past the centre while rolling on: the next segment.
        if s >= cell && self.state != State::Stop && self.planning.is_none() {
            self.track.s_um -= cell * 1000;
            self.decided = false;
            self.run_end = self.run_end.saturating_sub(1);
        }
        // Speed profile: accelerate to cruise, or brake to rest on the centre: for a stop, and
        // while a decision is pending (it may be one). On a known route the cruise is the run
        // speed and the brake is for where the straight ends; a decision pending there with
        // straight cells left will be a cell forward, and does not brake.
        // Where an arc may end the straight, it is braked to the arc's speed for the arc's
        // start (a stop on the centre brakes on from there).
        let on_route = self.mission.task() != Task::Explore;
        let mut v_max = if on_route {
            let (to_end, v_end) = if arc_read || (cfg!(feature = "arcs") && self.arc.is_some()) {
                (cell - ARC_R_MM - self.track.s_mm(), p.arc_speed_mm_s())
            } else {
                (cell - self.track.s_mm() + self.run_end as i32 * cell, 0)
            };
            run_limit(
                self.run_speed_held(),
                p.brake_mm_s2 as i32,
                to_end,
                v_end,
                self.v_ref_mm_s,
            )
        } else {
            p.speed_mm_s as i32
        };
        if self.state == State::Stop || (self.planning.is_some() && self.run_end == 0) {
            let mut to_go = cell - self.track.s_mm();
            if f.front_mm < 450 {
                // A wall ahead: the centre is 200 mm from it.
                to_go = to_go.min(f.front_mm as i32 - cell / 2);
            }
            if to_go <= 2 || (self.v_ref_mm_s == 0 && to_go < 20) {
                if self.planning.is_some() {
                    // On the centre and still deciding: wait there.
                    self.v_ref_mm_s = 0;
                    return (stopped(), stopped());
                }
                return self.arrive(f);
            }
            let brake = isqrt_u32(2 * p.brake_mm_s2 * to_go.max(0) as u32) as i32;
            v_max = v_max.min(brake.max(40));
        }
        if self.anchor.knocked {
            // Knocked since its last centre: its heading and line in doubt until the walls
            // have spoken, the robot creeps (`anchor::KNOCKED_SPEED_DIVISOR`).
            v_max = v_max.min(p.speed_mm_s as i32 / super::anchor::KNOCKED_SPEED_DIVISOR);
        }
        let step = (p.accel_mm_s2 as i32 * T_S_MS as i32 / 1000).max(1);
        self.v_ref_mm_s = (self.v_ref_mm_s + step).min(v_max);
        let v = duty_for(&p, self.v_ref_mm_s);
        self.reanchor(f.side_mm);
        self.lone_anchor(f.side_mm, self.v_ref_mm_s);
        let gains = scheduled(p.gains, p.speed_mm_s as i32, self.v_ref_mm_s);
        let mut terms = pd(v, self.plausible_walls(f.side_mm), gains, p.geometry());
        // A side whose pair lost a sensor (the checks put the partner's reading in its
        // place) measures distance but no angle: the angle then comes from the other pair if
        // it sees a wall, else from the gyro against the corridor's heading.
        let whole = |a: usize, b: usize| !self.faulty[a] && !self.faulty[b];
        let (lw, rw) = terms.walls;
        let angle_ok = (!lw || whole(0, 1)) && (!rw || whole(2, 3));
        if !angle_ok {
            let [v1, v2, h1, h2] = f.side_mm.map(|x| x as i32);
            let e_theta = if lw && whole(0, 1) {
                2 * (v1 - v2)
            } else if rw && whole(2, 3) {
                2 * (h1 - h2)
            } else {
                p.geometry().two_d_mm() * (self.yaw_goal_mrad - self.track.yaw_mrad) / 1000
            };
            terms = terms.with_angle(e_theta, gains);
        }
        let walls_angle = angle_ok || (lw && whole(0, 1)) || (rw && whole(2, 3));
        tele.pd = terms;
        let wall_beside = terms.walls.0 || terms.walls.1;
        if cfg!(feature = "arcs") && wall_beside {
            self.anchored |= super::ACROSS;
        }
        let u = if wall_beside && self.state != State::StepForward {
            // The walls give the corridor's direction: e_theta = -2 d theta, so the corridor
            // lies at yaw + e_theta / 2d. Follow it slowly: this is the heading the gyro holds
            // through the next junction and the base of the next turn. Only on steady walls
            // (next to an edge one sensor of a pair reads half the gap), and only while the robot turns slowly: the IR readings are some 40 ms old (a
            // sample of the outlier check, half a measurement period), so at 1 rad/s the walls'
            // angle lags the gyro's by 40 mrad; under 0.2 rad/s, by 8 at most.
            let slow = self.track.rate_mrad_s(f).abs() < SLOW_TURN_MRAD_S;
            if walls_angle && slow && self.quiet >= 3 && terms.e_theta.abs() < 40 {
                let corridor = self.track.yaw_mrad + terms.e_theta * 1000 / p.geometry().two_d_mm();
                self.yaw_goal_mrad += (corridor - self.yaw_goal_mrad) / 8;
            }
            terms.u
        } else {
            self.heading_hold(self.yaw_goal_mrad, v)
        };
        // State changes on junction edges: centring off in junctions, back on after.
        if self.state != State::Stop {
            let any_edge = jl.is_some() || jr.is_some();
            self.quiet = if any_edge {
                0
            } else {
                self.quiet.saturating_add(1)
            };
            self.state = match self.state {
                State::DriveAndMap | State::DriveForward if any_edge => State::StepForward,
                // On the far side: no edge for a few samples and a whole wall beside us.
                State::StepForward if self.quiet >= 3 && wall_beside => self.drive_state(),
                other => other,
            };
        }
        let u = self.trimmed(u, v);
        let u = self.clearance_guard(f.side_mm, u, v);
        let (l, r) = apply(v, u);
        (forward(l), forward(r))
    }

    /// `u` with the steering trim added, and the trim learnt: the motors' mismatch needs a
    /// steady steering effort to drive straight, which a P law (the gyro's heading hold) only
    /// gives with a steady heading error (1.9 degrees at +-10 % mismatch), enough to drift
    /// 40 mm sideways across an open room. The trim integrates what the law asks for while
    /// cruising straight (a 256th of it a sample, in duty steps: learnt at the cruise duty,
    /// where nearly all the driving is; no division, the chip's step is tight), so that the
    /// law's own effort averages to nothing.
    fn trimmed(&mut self, u: i32, v: u8) -> i32 {
        let v = v as i32;
        let cruising = self.v_ref_mm_s >= self.params.speed_mm_s as i32 && self.planning.is_none();
        if cruising && self.state != State::Stop {
            let max = TRIM_MAX_DUTY << 8;
            self.trim_acc = (self.trim_acc + u).clamp(-max, max);
        }
        // Above the exploring speed the steering keeps the authority it had there, half the
        // exploring duty, not half of a larger one (the swerves of [`scheduled`]'s note).
        let lim = if self.v_ref_mm_s > self.params.speed_mm_s as i32 {
            (v / 2).min(duty_for(&self.params, self.params.speed_mm_s as i32) as i32 / 2)
        } else {
            v / 2
        };
        (u + (self.trim_acc >> 8)).clamp(-lim, lim)
    }

    /// The run speed the motors can give with the steering trim learnt, mm/s: its duty and
    /// the trim's size within 255 (beyond it the weaker motor is at full duty and the trim
    /// cannot hold the robot straight), never below the exploring speed. A motor that lost a
    /// quarter of its torque (`motor-weak` at `severe`) needs a trim the duty at 540 mm/s has
    /// no room for: the robot steered into the walls on the long straights and stalled there
    /// (11 of 180 runs with arcs and a run speed of 540; docs/reliability.md). Where the
    /// motors can follow it changes nothing (a margin of 8 or 24 steps for the PD law, tried
    /// too, slowed the clean runs and missed more junction edges).
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn run_speed_held(&self) -> i32 {
        let p = &self.params;
        // The duty the weaker motor has left, and the speed it gives (the feed-forward's
        // line, inverted; a first form that tested the run speed's own duty first took 412 B
        // of the chip's flash and put the firmware with the arcs 6 B over its budget).
        let room = (255 - (self.trim_acc >> 8).abs()).clamp(0, 255) as u8;
        let v = speed_for(p, room);
        // (Not `clamp`: a link may set the exploring speed above the run speed.)
        (p.run_speed_mm_s as i32).min(v.max(p.speed_mm_s as i32))
    }

    /// Near a wall (placed against the start square's edge, or knocked there), a turn of the
    /// body swings a corner into it: turned by `theta` from the wall, a corner 125 mm from
    /// the centre comes `125 sin theta` nearer, so a body `d` mm from the wall may turn at
    /// most `d / 125` rad off its direction either way. The steering is held to that (the
    /// gyro holding the limit instead of the PD law's wish); as the robot rolls at that angle
    /// it moves away and the limit grows. A reading of 38 mm (the sensor's near end) counts
    /// as a body 3 mm off.
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn clearance_guard(&self, side_mm: [u16; 4], u: i32, v: u8) -> i32 {
        let near = |a: usize, b: usize| {
            let (x1, x2) = (side_mm[a] as i32, side_mm[b] as i32);
            (x1 < GUARD_MM && x2 < GUARD_MM && !self.faulty[a] && !self.faulty[b])
                .then(|| ((x1 + x2) / 2 - 35).max(0))
        };
        let d = match (near(0, 1), near(2, 3)) {
            (Some(l), Some(r)) => l.min(r),
            (Some(x), None) | (None, Some(x)) => x,
            (None, None) => return u,
        };
        // mrad: d / 125 rad (a shift, no division on the chip: 8 = 1000 / 125).
        let max = d << 3;
        let theta = self.track.yaw_mrad - self.yaw_goal_mrad;
        // u > 0 turns the nose left (the right wheel faster), raising the yaw.
        if theta >= max && u > 0 {
            self.heading_hold(self.yaw_goal_mrad + max, v).min(u)
        } else if theta <= -max && u < 0 {
            self.heading_hold(self.yaw_goal_mrad - max, v).max(u)
        } else {
            u
        }
    }

    /// The side readings the PD law may use: a pair whose angle the gyro does not bear out
    /// (by more than [`PAIR_TOLERANCE_MM`] against the corridor's heading) is not looking at
    /// one straight wall but at a wall edge half in its beam or a wall's end face; its side
    /// counts as no wall this sample, so the other side or the gyro steers. A pair with a
    /// faulty sensor has no angle to compare (the checks copied the partner's reading): its
    /// side counts as no wall while the working sensor's reading is on the move.
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn plausible_walls(&self, side_mm: [u16; 4]) -> [u16; 4] {
        let mut out = side_mm;
        for (a, b) in [(0, 1), (2, 3)] {
            if self.lone_unsettled(a / 2) || self.pair_askew(side_mm, a, b) {
                out[a] = SIDE_MAX_MM;
                out[b] = SIDE_MAX_MM;
            }
        }
        out
    }

    /// The gyro holding `target`, mrad: the steering, within half of `v` (`u > 0` turns the
    /// nose left).
    pub(super) fn heading_hold(&self, target: i32, v: u8) -> i32 {
        let err = self.track.yaw_mrad - target;
        (-(self.params.heading_gain * err) / 1000).clamp(-(v as i32) / 2, v as i32 / 2)
    }

    /// Whether the robot heads square along the corridor, so that its front sensor reads the
    /// wall across it ([`Tracking::front_wall`]), not a side wall from an angle: not knocked
    /// since its last centre, each pair that sees a wall reading within
    /// [`SQUARE_PAIR_MM`] of parallel, and the gyro within [`SQUARE_MRAD`] of the held
    /// heading. (Knocked 20 degrees, the front sensor read a side wall 400 mm off, and the
    /// robot took itself a cell ahead.)
    fn square_on(&self, side_mm: [u16; 4]) -> bool {
        let parallel = |a: usize, b: usize| {
            let (x1, x2) = (side_mm[a], side_mm[b]);
            self.faulty[a]
                || self.faulty[b]
                || x1 >= WALL_MM
                || x2 >= WALL_MM
                || (x1 as i32 - x2 as i32).abs() <= SQUARE_PAIR_MM
        };
        !self.anchor.knocked
            && parallel(0, 1)
            && parallel(2, 3)
            && (self.track.yaw_mrad - self.yaw_goal_mrad).abs() <= SQUARE_MRAD
    }

    /// What a pair's `x_1 - x_2` is at the held heading against the corridor's: `d theta`,
    /// mm (120 mm times mrad / 1000, as 123 / 1024: no division on the chip).
    pub(super) fn held_pair_diff_mm(&self) -> i32 {
        ((self.yaw_goal_mrad - self.track.yaw_mrad) * 123) >> 10
    }

    /// Whether pair `a`, `b` (both working, both seeing a wall) reads an angle the held
    /// heading does not bear out, by more than [`PAIR_TOLERANCE_MM`].
    fn pair_askew(&self, side_mm: [u16; 4], a: usize, b: usize) -> bool {
        let (x1, x2) = (side_mm[a], side_mm[b]);
        x1 < WALL_MM
            && x2 < WALL_MM
            && !self.faulty[a]
            && !self.faulty[b]
            && ((x1 as i32 - x2 as i32) - self.held_pair_diff_mm()).abs() > PAIR_TOLERANCE_MM
    }

    /// The sides the map must not learn from now: blind ones (both sensors faulty), both
    /// after a knock (until the next rest on a centre), and a side down to one sensor whose
    /// reading is on the move (a wall's end face through the
    /// beam reads a wall that is not there; with its partner's reading there is no second
    /// opinion).
    fn unseen_sides(&self) -> (bool, bool) {
        let (mut l, mut r) = blind(&self.faulty);
        l |= self.lone_unsettled(0);
        r |= self.lone_unsettled(1);
        // After a knock, until the robot stands on a centre again, its pose is in doubt: a
        // wall seen askew may be the neighbour's.
        let doubt = self.anchor.knocked;
        (l || doubt, r || doubt)
    }

    /// The lone sensor of each side (the other faulty), if it has one.
    pub(super) fn lone_sensor(&self, k: usize) -> Option<usize> {
        let (a, b) = (2 * k, 2 * k + 1);
        match (self.faulty[a], self.faulty[b]) {
            (true, false) => Some(b),
            (false, true) => Some(a),
            _ => None,
        }
    }

    /// One sample of the travel over which each side's lone sensor has read no wall (um:
    /// mm/s times ms, no division on the chip).
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn lone_open_track(&mut self, side_mm: [u16; 4]) {
        if self.faulty == [false; 4] {
            self.lone_open_um = [0; 2];
            return;
        }
        let ds_um = self.v_ref_mm_s.clamp(0, 2_000) * T_S_MS as i32;
        for k in 0..2 {
            self.lone_open_um[k] = match self.lone_sensor(k) {
                Some(i) if side_mm[i] >= WALL_MM => self.lone_open_um[k].saturating_add(ds_um),
                _ => 0,
            };
        }
    }

    /// The sides (left, right) down to one sensor that reads no wall at the reading point
    /// `s_mm` but not yet believably: neither over [`LONE_OPEN_MM`] of travel nor since an
    /// edge at the cell's boundary ([`LONE_EDGE_MM`]). One sensor gone blind for a moment
    /// reads an opening where there is a wall; that side is not mapped.
    #[inline(never)] // out of line on the chip: see `control::robot`
    fn lone_open_doubtful(&self, side_mm: [u16; 4], s_mm: i32) -> (bool, bool) {
        let doubt = |k: usize| {
            let Some(i) = self.lone_sensor(k) else {
                return false;
            };
            let open = self.lone_open_um[k] / 1000;
            // Where the sensor stood when its reading turned, from the last centre: the
            // next cell's boundary is at half a cell.
            let turned_at = s_mm + SENSOR_AHEAD[i] * self.params.geometry().half_d_mm() - open;
            side_mm[i] >= WALL_MM
                && open < LONE_OPEN_MM
                && (turned_at - CELL_MM as i32 / 2).abs() > LONE_EDGE_MM
        };
        (doubt(0), doubt(1))
    }

    /// The sides (left, right) whose pair sees a wall at an angle the held heading does not
    /// bear out (by [`PAIR_TOLERANCE_MM`]): read where the next cell's walls are read, both
    /// sensors of a pair face that cell, so the robot is askew of where it thinks (a knock
    /// the gyro did not see) or one reading is wrong; that side is not mapped.
    fn askew_pairs(&self, side_mm: [u16; 4]) -> (bool, bool) {
        (
            self.pair_askew(side_mm, 0, 1),
            self.pair_askew(side_mm, 2, 3),
        )
    }

    /// Whether side `k` (0 left, 1 right) is down to one sensor whose reading is not at its
    /// steady level.
    fn lone_unsettled(&self, k: usize) -> bool {
        self.lone_sensor(k)
            .is_some_and(|i| !self.junction.settled(i))
    }

    /// On the centre: carry out the pending motion.
    fn arrive(&mut self, f: &SensorFrame) -> (MotorCommand, MotorCommand) {
        self.v_ref_mm_s = 0;
        self.track.s_um = 0;
        self.decided = false;
        self.state = match self.pending.take() {
            Some(m @ Motion::Turn(_)) if self.tight(f) => {
                // Rolled in beside a wall (drifted off the line in the open, or knocked):
                // too near it to turn; ease off it first.
                self.anchor.knocked = false;
                match self.ease_off_then(f, Some(m)) {
                    Some(s) => s,
                    None => self.start_motion(m),
                }
            }
            Some(m @ Motion::Turn(_))
                if core::mem::take(&mut self.anchor.knocked)
                    || (f.front_mm as i32) < CELL_MM as i32 / 2 - OFF_CENTRE_MM =>
            {
                // A turn on the spot after a knock, or past the centre by the wall ahead (a
                // robot that began off its start cell's centre along the corridor, and met no
                // wall edge since to put it right, brakes for the wrong centre): from the
                // centre (the knock may have left the robot off it).
                match self.recentre_before(f, m, true) {
                    Some(s) => s,
                    None => self.start_motion(m),
                }
            }
            Some(m) => {
                self.anchor.knocked = false;
                self.start_motion(m)
            }
            None => {
                self.rolled = true;
                State::Decide
            }
        };
        (stopped(), stopped())
    }
}

/// `obs` learns nothing ahead: the front sensor may be looking at a side wall (the robot
/// askew).
pub(super) fn ahead_unseen(obs: &mut Observation) {
    obs.ahead_open = 0;
    obs.ahead_blocked = false;
}

/// The cell-level observation from a (checked) frame, the robot's centre `offset` mm before
/// the centre of the cell it reads; `blind` the sides the sensor checks could not see.
pub fn observe(f: &SensorFrame, offset_mm: i32, blind: (bool, bool)) -> Observation {
    // The front sensor of each pair (x_v1 left, x_h2 right) decides: at the reading point it
    // is the one nearer the cell's centre (the rear one is 130 mm before it, near the edge).
    let [v1, _, _, h2] = f.side_mm;
    let d = f.front_mm as i32;
    // A wall farther than the next cell's is not mapped (see `crate::mapping::observe`).
    let (ahead_open, ahead_blocked) = if d < 400 + offset_mm {
        (0, true)
    } else {
        (1, false)
    };
    Observation {
        left_blocked: v1 < WALL_MM,
        right_blocked: h2 < WALL_MM,
        ahead_open,
        ahead_blocked,
        on_goal: f.on_goal,
        blind,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn above_the_exploring_speed_k_p_is_scaled_by_the_speed() {
        let g = Gains { k_p: 320, k_d: 600 };
        assert_eq!(scheduled(g, 300, 300), g);
        assert_eq!(scheduled(g, 300, 120), g);
        assert_eq!(scheduled(g, 300, 450), Gains { k_p: 213, k_d: 600 });
        assert_eq!(scheduled(g, 0, 450), g);
    }

    #[test]
    fn a_straight_is_run_until_its_braking_curve_and_braked_along_it() {
        // 450 mm/s, braking at 900 mm/s^2: the curve allows 450 from 112.5 mm before the end.
        assert_eq!(run_limit(450, 900, 1200, 0, 450), 450);
        assert_eq!(run_limit(450, 900, 200, 0, 300), 450);
        // On the curve: sqrt(2 x 900 x 50) = 300.
        assert_eq!(run_limit(450, 900, 50, 0, 450), 300);
        assert_eq!(run_limit(450, 900, 50, 0, 300), 300);
        // Near the end, a crawl, never a stop short of it.
        assert_eq!(run_limit(450, 900, 0, 0, 100), 40);
        assert_eq!(run_limit(450, 900, -5, 0, 100), 40);
        // Accelerating toward the curve stops short of it (a margin of 40 mm/s).
        assert_eq!(run_limit(450, 900, 60, 0, 300), 328);
        // Braked to an arc's 300 mm/s: sqrt(300^2 + 2 x 900 x 50) = 424; at the arc's
        // start, and past it, the arc's speed, not a crawl.
        assert_eq!(run_limit(540, 900, 50, 300, 540), 424);
        assert_eq!(run_limit(540, 900, 0, 300, 540), 300);
        assert_eq!(run_limit(540, 900, -30, 300, 540), 300);
        assert_eq!(run_limit(540, 900, 500, 300, 300), 540);
    }

    #[test]
    fn the_clearance_guard_keeps_a_body_against_a_wall_from_turning_into_it() {
        use crate::control::robot::Params;
        use crate::{Mission, StopRule, Strategy};
        let mut r = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        // Against the left wall (readings of 40 mm: a body 5 mm off it, 40 mrad allowed),
        // the nose 60 mrad right of the corridor.
        let against = [40, 40, 300, 300];
        r.track.yaw_mrad = -60;
        // Turning further right is held back: the gyro turns it back toward the limit.
        assert!(r.clearance_guard(against, -30, 120) > 0);
        // Turning back toward the corridor is left alone.
        assert_eq!(r.clearance_guard(against, 30, 120), 30);
        // Within the limit, or away from the walls, the PD law steers as it will.
        r.track.yaw_mrad = -20;
        assert_eq!(r.clearance_guard(against, -30, 120), -30);
        r.track.yaw_mrad = -60;
        assert_eq!(r.clearance_guard([100; 4], -30, 120), -30);
    }

    #[test]
    fn the_run_speed_is_held_to_what_the_trimmed_motors_can_give() {
        use crate::control::robot::Params;
        use crate::{Mission, StopRule, Strategy};
        let p = Params {
            run_speed_mm_s: 540,
            ..Params::default()
        };
        let mut r = Robot::new(Mission::new(Strategy::Best, StopRule::Proven), p);
        // 540 mm/s is duty 231.5: with a trim of up to 23 steps either way the weaker motor
        // still has room, and the run speed stands; at 24, 538 mm/s.
        assert_eq!(duty_for(&p, 540), 231);
        r.trim_acc = 24 << 8;
        assert_eq!(r.run_speed_held(), 538);
        for trim in [0, 23, -23] {
            r.trim_acc = trim << 8;
            assert_eq!(r.run_speed_held(), 540, "trim {trim}");
        }
        // A trim of 40 leaves 215 (less the dead band, 195 of its 235 steps): 497 mm/s.
        r.trim_acc = -40 << 8;
        let v = r.run_speed_held();
        assert_eq!(v, 497);
        assert!(duty_for(&p, v) as i32 + 40 <= 255, "{v}");
        // Never below the exploring speed, and never above the run speed.
        r.params.speed_mm_s = 520;
        assert_eq!(r.run_speed_held(), 520);
        r.params.speed_mm_s = 600;
        assert_eq!(r.run_speed_held(), 540);
    }

    #[test]
    fn observation_thresholds() {
        let mut f = SensorFrame {
            side_mm: [100; 4],
            front_mm: 210,
            ..SensorFrame::default()
        };
        let o = observe(&f, 0, (false, false));
        assert_eq!((o.ahead_open, o.ahead_blocked), (0, true));
        f.front_mm = 600;
        assert_eq!(observe(&f, 0, (false, false)).ahead_open, 1);
        f.front_mm = 420;
        let o = observe(&f, DECIDE_BEFORE_MM, (false, false));
        assert_eq!(
            (o.ahead_open, o.ahead_blocked),
            (0, true),
            "the wall ahead, from before the centre"
        );
        f.front_mm = 800;
        let o = observe(&f, DECIDE_BEFORE_MM, (false, false));
        assert_eq!((o.ahead_open, o.ahead_blocked), (1, false));
        f.side_mm = [300, 300, 100, 100];
        let o = observe(&f, 0, (false, false));
        assert!(!o.left_blocked && o.right_blocked);
    }

    #[test]
    fn a_lone_sensor_reading_no_wall_is_believed_only_when_it_may_be() {
        use crate::control::robot::Params;
        use crate::{Mission, StopRule, Strategy};
        let mut r = Robot::new(
            Mission::new(Strategy::Best, StopRule::Proven),
            Params::default(),
        );
        r.v_ref_mm_s = 300;
        // The right front sensor faulty: the rear one (60 mm behind the centre) is alone.
        r.faulty = [false, false, false, true];
        let open = [100, 100, 300, 300];
        let s = CELL_MM as i32 - DECIDE_BEFORE_MM;
        // It turned to no wall 150 mm ago, the robot 180 mm from the last centre (the
        // sensor at 120): mid-cell, where no wall ends. Not believed.
        r.lone_open_um = [0, 150_000];
        assert_eq!(r.lone_open_doubtful(open, s), (false, true));
        // At the boundary (turned 70 mm ago: the sensor stood at 200): believed.
        r.lone_open_um = [0, 70_000];
        assert_eq!(r.lone_open_doubtful(open, s), (false, false));
        // Over a long way: believed, wherever it began.
        r.lone_open_um = [0, LONE_OPEN_MM * 1000];
        assert_eq!(r.lone_open_doubtful(open, s), (false, false));
        // A wall read, or both sensors working: nothing in doubt.
        r.lone_open_um = [0, 100_000];
        assert_eq!(r.lone_open_doubtful([100; 4], s), (false, false));
        r.faulty = [false; 4];
        assert_eq!(r.lone_open_doubtful(open, s), (false, false));
        // The travel is counted while the lone sensor reads no wall, and forgotten at a wall.
        r.faulty = [false, false, false, true];
        r.lone_open_um = [0, 0];
        for _ in 0..10 {
            r.lone_open_track(open);
        }
        assert_eq!(r.lone_open_um, [0, 60_000]);
        r.lone_open_track([100; 4]);
        assert_eq!(r.lone_open_um, [0, 0]);
    }
}
