//! The time model of a mission at cell level, in integer milliseconds.
//!
//! The robot drives runs of straight cells from rest to rest with a trapezoidal speed profile
//! (an acceleration up to a cruise speed, a deceleration to rest), stops, turns on the spot by
//! 90 or 180 degrees, and waits for the package to be loaded by hand at the start. A run of
//! `n` cells covers `d = 0.4 n` m and takes `d / v + v / a` when it is long enough to reach
//! the cruise speed `v` (`d >= v^2 / a`), else `2 sqrt(d / a)`.
//!
//! On a known route (returning, delivering, going home) the straights are run at the run
//! speed and braked at the braking rate: with acceleration `a` and braking `b`, a run reaching
//! `v` takes `d / v + v / 2a + v / 2b`, else `v_p / a + v_p / b` at its peak `v_p =
//! sqrt(2 d a b / (a + b))`.
//!
//! [`TimeModel::CAREFUL`] is a 2015 course robot driven carefully: cruise 0.30 m/s,
//! acceleration 0.60 m/s^2, a 90-degree turn 0.9 s, 180 degrees 1.6 s, 0.15 s to settle at
//! each stop, 10 s to load the package. The defaults ([`TimeModel::DEFAULT`]) are the
//! built-in robot's: the same exploring, its known routes at 0.54 m/s with arcs at 0.30
//! m/s. The physics simulator is calibrated against both; [`TimeModel::for_robot`] takes a
//! robot's speeds and accelerations instead.

/// Cell side in millimetres (SPEC 2).
pub const CELL_MM: u32 = 400;

/// Durations of the elementary motions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TimeModel {
    /// Cruise speed, mm/s.
    pub cruise_mm_s: u32,
    /// Acceleration and deceleration, mm/s^2.
    pub accel_mm_s2: u32,
    /// A 90-degree turn on the spot, ms.
    pub turn90_ms: u32,
    /// A 180-degree turn on the spot, ms.
    pub turn180_ms: u32,
    /// Settling at each stop (end of a run), ms.
    pub stop_ms: u32,
    /// Loading the package by hand at the start, ms.
    pub load_ms: u32,
    /// Cruise speed on a known route (the run speed), mm/s.
    pub run_mm_s: u32,
    /// Braking at the end of a run on a known route, mm/s^2.
    pub brake_mm_s2: u32,
    /// The speed of the quarter turns in motion on known routes (`control::robot::arc`),
    /// mm/s; 0: none, every turn on the spot.
    pub arc_mm_s: u32,
}

impl Default for TimeModel {
    fn default() -> Self {
        TimeModel::DEFAULT
    }
}

impl TimeModel {
    /// The documented defaults: the built-in robot's (robots/default.toml), exploring at
    /// 300 mm/s with the turns on the spot, its known routes run at 540 mm/s, braked at 900
    /// mm/s^2 commanded (600 effective, see [`TimeModel::for_robot`]), and their quarter turns
    /// driven as arcs at the exploring speed (`Params::arc_speed_mm_s`). [`TimeModel::CAREFUL`]
    /// is the same robot with every turn on the spot and its known routes at the exploring
    /// speed.
    pub const DEFAULT: TimeModel = TimeModel {
        run_mm_s: 540,
        arc_mm_s: 300,
        ..TimeModel::CAREFUL
    };

    /// The seed's careful robot: cruise 300 mm/s everywhere, every turn a stop and a turn on
    /// the spot (the built-in robot before its known routes were run fast and in arcs).
    pub const CAREFUL: TimeModel = TimeModel {
        cruise_mm_s: 300,
        accel_mm_s2: 600,
        turn90_ms: 900,
        turn180_ms: 1600,
        stop_ms: 150,
        load_ms: 10_000,
        run_mm_s: 300,
        brake_mm_s2: 600,
        arc_mm_s: 0,
    };

    /// The model of a robot driving at `speed` exploring and `run_speed` on known routes,
    /// accelerating at `accel` and braking runs on known routes at `brake` (mm/s, mm/s^2; a
    /// robot's `Params`): the default's turns, stops and loading. Braking counts at its
    /// effective rate, as the default's calibration found it: the robot brakes along a root
    /// curve at `brake` and creeps the last millimetres onto the centre, which the physics
    /// measured as braking at 600 mm/s^2 where 900 were commanded, so `brake` counts two
    /// thirds.
    pub fn for_robot(speed: u32, run_speed: u32, accel: u32, brake: u32) -> TimeModel {
        TimeModel {
            cruise_mm_s: speed,
            accel_mm_s2: accel,
            run_mm_s: run_speed.max(speed),
            brake_mm_s2: (brake as u64 * 600 / 900).max(1) as u32,
            ..TimeModel::CAREFUL
        }
    }

    /// The same with the quarter turns of known routes driven as arcs at `arc_mm_s` (0:
    /// none): a run on a route that ends in one is braked to the arc's speed half a cell
    /// before the turn cell's centre, the quarter circle of half a cell takes its length at
    /// that speed, and the next run starts from it half a cell past the centre, without a
    /// stop.
    pub const fn with_arcs(self, arc_mm_s: u32) -> TimeModel {
        TimeModel { arc_mm_s, ..self }
    }

    /// A run of `cells` straight cells from rest to rest, ms (the stop not included).
    pub fn run_ms(&self, cells: u32) -> u32 {
        trapezoid_ms(cells, self.cruise_mm_s, self.accel_mm_s2, self.accel_mm_s2)
    }

    /// A run of `cells` on a known route, from rest to rest: at the run speed, braked at the
    /// braking rate, ms.
    pub fn route_run_ms(&self, cells: u32) -> u32 {
        trapezoid_ms(cells, self.run_mm_s, self.accel_mm_s2, self.brake_mm_s2)
    }

    /// A turn of `quarter_turns` (1 or 2; 3 counts as 1 the other way), ms.
    pub fn turn_ms(&self, quarter_turns: u8) -> u32 {
        match quarter_turns & 3 {
            0 => 0,
            2 => self.turn180_ms,
            _ => self.turn90_ms,
        }
    }

    /// Mean time of one cell in a long straight run, ms: what a route's length costs per cell.
    pub fn cell_ms(&self) -> u32 {
        CELL_MM * 1000 / self.cruise_mm_s.max(1)
    }
}

/// `d` mm from `v0` to `v1`, ms: accelerating at `a` up to `v`, braking at `b` (mm/s,
/// mm/s^2; `v0`, `v1` at most `v`). Reaching `v`, the two ramps and the cruise between;
/// else the peak `vp`, `vp^2 = (2 a b d + b v0^2 + a v1^2) / (a + b)`, and the two ramps.
fn segment_ms(d: u32, v0: u32, v1: u32, v: u32, a: u32, b: u32) -> u32 {
    let (d, v, a, b) = (d as u64, v.max(1) as u64, a.max(1) as u64, b.max(1) as u64);
    let (v0, v1) = ((v0 as u64).min(v), (v1 as u64).min(v));
    // The ramps' lengths, mm x 2ab (no fraction lost): (v^2 - v0^2) b + (v^2 - v1^2) a.
    let ramps = (v * v - v0 * v0) * b + (v * v - v1 * v1) * a;
    if 2 * a * b * d >= ramps {
        let cruise_ms = (2 * a * b * d - ramps) * 1000 / (2 * a * b * v);
        ((v - v0) * 1000 / a + (v - v1) * 1000 / b + cruise_ms) as u32
    } else {
        let vp = isqrt((2 * a * b * d + b * v0 * v0 + a * v1 * v1) / (a + b)).max(v0.max(v1));
        ((vp - v0) * 1000 / a + (vp - v1) * 1000 / b) as u32
    }
}

/// `cells` from rest to rest, ms: accelerating at `a` up to `v`, braking at `b` (mm/s,
/// mm/s^2). With `d` to go, a run reaching `v` (`2 d a b >= v^2 (a + b)`) takes `d / v + v
/// (a + b) / 2ab`, else `sqrt(2 d (a + b) / ab)`; each in one division, so that `a = b`
/// gives the symmetric trapezoid exactly (`d / v + v / a`).
fn trapezoid_ms(cells: u32, v: u32, a: u32, b: u32) -> u32 {
    let d = (CELL_MM * cells) as u64;
    let (v, a, b) = (v.max(1) as u64, a.max(1) as u64, b.max(1) as u64);
    if d == 0 {
        0
    } else if 2 * d * a * b >= v * v * (a + b) {
        (d * 1000 / v + v * 1000 * (a + b) / (2 * a * b)) as u32
    } else {
        isqrt(2 * d * (a + b) * 1_000_000 / (a * b)) as u32
    }
}

/// The digit-by-digit root (two bits of `n` a step, no division) in the width of `$t`.
macro_rules! digit_root {
    ($t:ty, $n:expr) => {{
        let n: $t = $n;
        let mut bit: $t = 1 << (<$t>::BITS - 2);
        while bit > n {
            bit >>= 2;
        }
        let (mut rem, mut root): ($t, $t) = (n, 0);
        while bit != 0 {
            if rem >= root + bit {
                rem -= root + bit;
                root = (root >> 1) + bit;
            } else {
                root >>= 1;
            }
            bit >>= 2;
        }
        root
    }};
}

/// Integer square root: the largest `r` with `r * r <= n`.
///
/// Digit by digit (two bits of `n` a step), without a division: the chip has no divider, and
/// the 64-bit division Newton's method needs is a 2.8 KB library routine in its flash and
/// thousands of cycles a step.
pub fn isqrt(n: u64) -> u64 {
    digit_root!(u64, n)
}

/// [`isqrt`] in 32 bits, out of line: the robot's braking curves (`2 a d` stays under 2^32)
/// take one a tick, and 64-bit shifts and compares cost the chip twice the code and cycles.
#[inline(never)]
pub fn isqrt_u32(n: u32) -> u32 {
    digit_root!(u32, n)
}

/// Adds up the time of a sequence of motions: straight cells are merged into runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    run: u32,
    /// The run under way is on a known route ([`Tally::forward_on_route`]).
    on_route: bool,
    /// The run under way began out of an arc, half a cell past its first centre, at the
    /// arc's speed.
    from_arc: bool,
    /// Time so far, ms (a run still being driven counts once it ends).
    pub ms: u64,
    /// Cells driven.
    pub cells: u32,
    /// 90-degree turns.
    pub turns90: u32,
    /// 180-degree turns.
    pub turns180: u32,
    /// Stops (ends of runs).
    pub stops: u32,
}

impl Tally {
    /// One straight cell.
    pub fn forward(&mut self) {
        self.run += 1;
        self.cells += 1;
    }

    /// One straight cell on a known route: its run is timed at the run speed
    /// ([`TimeModel::route_run_ms`]).
    pub fn forward_on_route(&mut self) {
        self.forward();
        self.on_route = true;
    }

    /// A turn of `quarter_turns` on the spot (ends the run first); on a known route, a
    /// quarter turn after a run is an arc in motion where the model has them
    /// ([`TimeModel::with_arcs`]).
    pub fn turn(&mut self, model: &TimeModel, quarter_turns: u8) {
        let quarter = quarter_turns & 1 == 1;
        // Out of an arc, the next turn cell's centre is `400 run - 200` mm on: one cell on
        // (an S-bend), the arc's exit is 200 mm from it, past where the robot decides for an
        // arc (`control::robot::arc::ARC_READ_MM`, 240 mm before the centre), and the robot
        // stops and turns on the spot (seen on `tsea56-034`, twice a route).
        let room = !self.from_arc || self.run >= 2;
        if quarter && self.on_route && self.run > 0 && room && model.arc_mm_s > 0 {
            let v_arc = model.arc_mm_s.min(model.run_mm_s.max(1));
            let half = CELL_MM / 2;
            let (d, v0) = self.run_start(model);
            self.ms += segment_ms(
                (CELL_MM * self.run).saturating_sub(half + d),
                v0,
                v_arc,
                model.run_mm_s,
                model.accel_mm_s2,
                model.brake_mm_s2,
            ) as u64;
            // The quarter circle of half a cell: pi / 2 x 200 mm.
            self.ms += (314_159 / v_arc.max(1)) as u64;
            self.turns90 += 1;
            self.run = 0;
            self.from_arc = true;
            return;
        }
        self.stop(model);
        match quarter_turns & 3 {
            0 => {}
            2 => self.turns180 += 1,
            _ => self.turns90 += 1,
        }
        self.ms += model.turn_ms(quarter_turns) as u64;
    }

    /// Where the run under way began, mm past its first centre, and its speed there.
    fn run_start(&self, model: &TimeModel) -> (u32, u32) {
        if self.from_arc {
            (CELL_MM / 2, model.arc_mm_s.min(model.run_mm_s))
        } else {
            (0, 0)
        }
    }

    /// Ends the current run, if any, and settles.
    pub fn stop(&mut self, model: &TimeModel) {
        if self.run > 0 {
            let run = if self.from_arc {
                let (d, v0) = self.run_start(model);
                segment_ms(
                    (CELL_MM * self.run).saturating_sub(d),
                    v0,
                    0,
                    model.run_mm_s,
                    model.accel_mm_s2,
                    model.brake_mm_s2,
                )
            } else if self.on_route {
                model.route_run_ms(self.run)
            } else {
                model.run_ms(self.run)
            };
            self.ms += (run + model.stop_ms) as u64;
            self.stops += 1;
            self.run = 0;
            self.on_route = false;
            self.from_arc = false;
        }
    }

    /// Waits `ms` at rest (ends the run first).
    pub fn wait(&mut self, model: &TimeModel, ms: u32) {
        self.stop(model);
        self.ms += ms as u64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_between_speeds_is_its_ramps_and_its_cruise() {
        // From rest to rest it is the trapezoid.
        assert_eq!(
            segment_ms(800, 0, 0, 300, 600, 600),
            trapezoid_ms(2, 300, 600, 600)
        );
        assert_eq!(
            segment_ms(800, 0, 0, 540, 600, 400),
            trapezoid_ms(2, 540, 600, 400)
        );
        // At the cruise speed throughout: d / v.
        assert_eq!(segment_ms(600, 300, 300, 300, 600, 600), 2000);
        // 600 mm from rest to 300 mm/s at 600 mm/s^2: 0.5 s over 75 mm, 525 mm at 300.
        assert_eq!(segment_ms(600, 0, 300, 300, 600, 600), 2250);
        // Too short to reach the cruise: the peak's ramps only (100 mm from 300 to 300 at
        // 600: a peak of sqrt(300^2 + 600 x 100) = 387).
        assert_eq!(segment_ms(100, 300, 300, 540, 600, 600), 290);
    }

    #[test]
    fn quarter_turns_on_a_route_are_arcs_where_the_model_has_them() {
        // Two cells, a quarter turn, two cells, a stop: on the spot ...
        let spot = TimeModel::CAREFUL;
        let drive = |m: &TimeModel| {
            let mut t = Tally::default();
            t.forward_on_route();
            t.forward_on_route();
            t.turn(m, 1);
            t.forward_on_route();
            t.forward_on_route();
            t.stop(m);
            t
        };
        let s = drive(&spot);
        assert_eq!(s.ms, 2 * (spot.route_run_ms(2) + spot.stop_ms) as u64 + 900);
        // ... and in an arc at 300 mm/s: 600 mm up to the arc's speed (2.25 s), the quarter
        // circle (1.047 s), 600 mm from it to rest (2.25 s), one stop.
        let arc = spot.with_arcs(300);
        let a = drive(&arc);
        assert_eq!(a.ms, 2250 + 1047 + 2250 + 150);
        assert_eq!((a.turns90, a.stops), (1, 1));
        // Exploring (not on a route), or from rest, a turn stays on the spot.
        let mut t = Tally::default();
        t.forward();
        t.turn(&arc, 1);
        assert_eq!(t.stops, 1);
        let mut t = Tally::default();
        t.turn(&arc, 1);
        assert_eq!(t.ms, 900);
    }

    #[test]
    fn an_s_bend_after_an_arc_is_a_stop_and_a_turn_on_the_spot() {
        // Two cells, an arc, one cell, a quarter turn, two cells: the arc's exit is 200 mm
        // from the next turn cell's centre, too late to decide for an arc there (240 mm).
        let arc = TimeModel::CAREFUL.with_arcs(300);
        let bend = |second_run: u32| {
            let mut t = Tally::default();
            t.forward_on_route();
            t.forward_on_route();
            t.turn(&arc, 1);
            for _ in 0..second_run {
                t.forward_on_route();
            }
            t.turn(&arc, 1);
            t.forward_on_route();
            t.forward_on_route();
            t.stop(&arc);
            t
        };
        let s = bend(1);
        assert_eq!(
            (s.turns90, s.stops),
            (2, 2),
            "one arc, then a stop and a spot turn"
        );
        // 600 mm to the arc's speed, the quarter circle, 200 mm from its exit at 300 mm/s to
        // rest on the centre, the stop, a turn on the spot, then two cells from rest.
        let brake = segment_ms(200, 300, 0, 300, arc.accel_mm_s2, arc.brake_mm_s2) as u64;
        assert_eq!(
            s.ms,
            2250 + 1047 + brake + 150 + 900 + (arc.route_run_ms(2) + arc.stop_ms) as u64
        );
        // Two cells on: the exit is 600 mm from the centre, and the second turn is an arc.
        let t = bend(2);
        assert_eq!((t.turns90, t.stops), (2, 1));
    }

    #[test]
    fn isqrt_is_the_floor_of_the_root() {
        let mut n = 1u64;
        for k in 0..200_000u64 {
            let r = isqrt(k);
            assert!(r * r <= k && (r + 1) * (r + 1) > k, "{k}: {r}");
            let m = n
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            n = m;
            let big = m >> 2;
            let r = isqrt(big);
            assert!(r * r <= big && (r + 1).checked_mul(r + 1).is_none_or(|s| s > big));
        }
        assert_eq!(isqrt(u64::MAX), u32::MAX as u64);
    }

    #[test]
    fn isqrt_u32_is_isqrt() {
        let mut n = 7u32;
        for k in (0..100_000u32).chain([u32::MAX, u32::MAX - 1, 1 << 30, (1 << 30) - 1]) {
            assert_eq!(isqrt_u32(k) as u64, isqrt(k as u64), "{k}");
            n = n.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            assert_eq!(isqrt_u32(n) as u64, isqrt(n as u64), "{n}");
        }
    }

    #[test]
    fn runs_follow_the_trapezoid() {
        let m = TimeModel::CAREFUL;
        // v^2/a = 150 mm: every run of a cell or more reaches cruise speed.
        assert_eq!(m.run_ms(1), 400 * 1000 / 300 + 300 * 1000 / 600);
        assert_eq!(m.run_ms(10), 13333 + 500);
        let slow = TimeModel {
            accel_mm_s2: 100,
            ..m
        };
        // 400 mm at 100 mm/s^2 never reaches 300 mm/s: 2 sqrt(4) s = 4 s.
        assert_eq!(slow.run_ms(1), 4000);
        assert!(m.run_ms(2) < 2 * m.run_ms(1));
    }

    #[test]
    fn a_route_run_is_the_trapezoid_at_the_run_speed() {
        let m = TimeModel::CAREFUL;
        // At the exploring speed, and braking as it accelerates: the same as a run.
        for n in 1..20 {
            assert_eq!(m.route_run_ms(n), m.run_ms(n), "{n}");
        }
        let fast = TimeModel::for_robot(300, 450, 600, 900);
        assert_eq!((fast.run_mm_s, fast.brake_mm_s2), (450, 600));
        // v^2 / a = 337.5 mm: four cells reach 450 mm/s, 1600 / 450 + 0.375 + 0.375 s.
        assert_eq!(fast.route_run_ms(4), 1600 * 1000 / 450 + 375 + 375);
        assert!(fast.route_run_ms(4) < m.route_run_ms(4));
        // One cell too: the ramps up and down take 2 v^2 / 2a = 337.5 mm of its 400.
        assert_eq!(fast.route_run_ms(1), 400 * 1000 / 450 + 375 + 375);
        let slow = TimeModel {
            accel_mm_s2: 100,
            brake_mm_s2: 100,
            run_mm_s: 450,
            ..m
        };
        // 400 mm at 100 mm/s^2 up and down: the peak 200 mm/s, 2 + 2 s.
        assert_eq!(slow.route_run_ms(1), 4000);
    }

    #[test]
    fn tally_merges_runs() {
        let m = TimeModel::CAREFUL;
        let mut t = Tally::default();
        for _ in 0..3 {
            t.forward();
        }
        t.turn(&m, 1);
        t.forward();
        t.stop(&m);
        t.stop(&m);
        assert_eq!(t.stops, 2);
        assert_eq!(t.turns90, 1);
        let want = m.run_ms(3) + m.stop_ms + m.turn90_ms + m.run_ms(1) + m.stop_ms;
        assert_eq!(t.ms, want as u64);
        assert_eq!(isqrt(99), 9);
        assert_eq!(isqrt(100), 10);
    }
}
