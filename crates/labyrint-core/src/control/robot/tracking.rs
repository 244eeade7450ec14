//! Cell tracking and odometry: where the robot is along its way from one cell centre to the
//! next, and which way it faces.
//!
//! `s`, the distance past the centre of the cell the robot last stood in, comes from the
//! mean of the two wheel encoders; the yaw from the gyro, less the bias measured at rest
//! before the start. A wall edge the junction detector reports stands on a cell boundary,
//! halfway between two centres, and so corrects `s` ([`Tracking::wall_edge`]).

use crate::control::junction::Edge;
use crate::control::sensor::{Geometry, SensorFrame, IR_PERIOD_MS, T_S_MS};

/// How long ago a detected wall edge was passed, on average, ms: one sample of the outlier check
/// filter and half a measurement period of the IR unit.
const EDGE_LAG_MS: i32 = (T_S_MS + IR_PERIOD_MS / 2) as i32;
/// `EDGE_LAG_MS` in samples, times 64, rounded.
const EDGE_LAG_Q6: i32 = (EDGE_LAG_MS * 64 + T_S_MS as i32 / 2) / T_S_MS as i32;

/// Odometry and the gyro's heading, integrated step by step.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Tracking {
    /// Distance past the last cell centre, um.
    pub(super) s_um: i32,
    last_enc: Option<(u16, u16)>,
    /// The last frame's gyro rate, mrad/s.
    last_gyro: Option<i16>,
    /// Yaw since the start, urad (so that no fraction of a step is lost) and mrad.
    yaw_urad: i32,
    pub(super) yaw_mrad: i32,
    bias_sum: i32,
    bias_n: i32,
    /// The gyro's bias, 1/64 mrad/s: the frame's rate comes in whole mrad/s, and a bias
    /// truncated to them left up to 1 mrad/s (3.4 degrees a minute) in the yaw; the mean of
    /// many noisy samples is finer than that.
    bias_q6: i32,
    /// Ticks since the last frame that brought none.
    missed: u8,
    /// Forward travel in the last frame, um.
    last_ds_um: i32,
    /// Each wheel's travel in the last frame, counted positive, um.
    last_wheels_um: (i32, i32),
    /// A front sensor's wall edge whose correction was too big to take from one edge, um,
    /// waiting for the rear sensor of its pair to pass the same edge.
    pending: Option<(i32, Edge)>,
    /// The wall ahead's last say on `s` ([`Tracking::front_wall`]): how far ahead of the
    /// odometry it put the robot, um, and in how many samples in a row it agreed.
    front_fix: (i32, u8),
}

/// A wall edge corrects `s` at once within this of where the odometry puts it, um ...
const EDGE_WINDOW_UM: i32 = 60_000;
/// ... and up to this when the rear sensor of the pair, passing the same edge 120 mm later,
/// asks for the same correction within [`EDGE_AGREE_UM`]: wheels that slipped put `s`
/// farther ahead than one edge is trusted with, and beyond the window no edge would ever
/// bring it back. (A glitch gives an edge at one sensor, often two in a row; never the same
/// edge at both sensors of a pair.)
const EDGE_FAR_UM: i32 = 150_000;
const EDGE_AGREE_UM: i32 = 20_000;

/// The wall ahead corrects `s` from this near ...
const FRONT_FIX_MIN_MM: i32 = 100;
/// ... to this far, mm: the GP2Y0A21 reads a wall within a few millimetres there (10 to
/// 80 cm is its range, the error growing with the distance).
const FRONT_FIX_MAX_MM: i32 = 450;
/// ... when it puts the robot more than this ahead of the odometry ...
const FRONT_FIX_DEAD_UM: i32 = 15_000;
/// ... and less than this (beyond, the boundary it reads is not the one it seems) ...
const FRONT_FIX_WINDOW_UM: i32 = 195_000;
/// ... in this many samples in a row that agree within [`FRONT_FIX_AGREE_UM`] (a garbage
/// sample does not).
const FRONT_FIX_STEADY: u8 = 3;
const FRONT_FIX_AGREE_UM: i32 = 15_000;

impl Tracking {
    /// One frame's encoders and gyro: `s` and the yaw advanced. Returns the yaw rate less
    /// the gyro's bias, mrad/s, and the forward travel since the last frame, um.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn update(&mut self, f: &SensorFrame, geo: Geometry) -> (i32, i32) {
        // Odometry: distance along the track from the encoders' mean.
        let (dl, dr) = match self.last_enc.replace((f.enc_left, f.enc_right)) {
            Some((l, r)) => (
                f.enc_left.wrapping_sub(l) as i16 as i32,
                f.enc_right.wrapping_sub(r) as i16 as i32,
            ),
            None => (0, 0),
        };
        self.last_gyro = Some(f.gyro_mrad_s);
        let um = super::io::geometry(geo).um_per_tick as i32;
        let ds = (dl + dr) * um / 2;
        // Saturating: a robot pushed about for ever, or a garbage encoder, never overflows.
        self.s_um = self.s_um.saturating_add(ds);
        self.last_ds_um = ds;
        self.last_wheels_um = (dl.abs() * um, dr.abs() * um);
        let rate_q6 = ((f.gyro_mrad_s as i32) << 6) - self.bias_q6;
        let rate = rate_q6 >> 6;
        // Integrate in microradians (mrad/s x ms), so no fraction of a step is lost; over the
        // ticks that brought no frame too (the encoders count on by themselves).
        let ticks = 1 + core::mem::take(&mut self.missed) as i32;
        let step_urad = (rate_q6 * T_S_MS as i32) >> 6;
        self.yaw_urad = self.yaw_urad.saturating_add(step_urad * ticks);
        self.yaw_mrad = self.yaw_urad / 1000;
        (rate, ds)
    }

    /// Whether each wheel's travel from the last frame to `f` is at most `per_tick_um` for
    /// each tick since (lost frames too), at `um` per encoder tick.
    pub(super) fn encoders_plausible(&self, f: &SensorFrame, per_tick_um: i32, um: i32) -> bool {
        let Some((l, r)) = self.last_enc else {
            return true;
        };
        let most = per_tick_um.saturating_mul(1 + self.missed as i32);
        let dl = f.enc_left.wrapping_sub(l) as i16 as i32;
        let dr = f.enc_right.wrapping_sub(r) as i16 as i32;
        dl.abs().saturating_mul(um) <= most && dr.abs().saturating_mul(um) <= most
    }

    /// How much the gyro's rate in `f` differs from the last frame's, mrad/s (`None` before
    /// the first frame).
    pub(super) fn rate_step(&self, f: &SensorFrame) -> Option<i32> {
        self.last_gyro.map(|g| f.gyro_mrad_s as i32 - g as i32)
    }

    /// The encoders counted afresh from the next frame (no travel from the last).
    pub(super) fn recount(&mut self) {
        self.last_enc = None;
    }

    /// A tick without a frame.
    pub(super) fn frame_missed(&mut self) {
        self.missed = self.missed.saturating_add(1).min(50);
    }

    /// The yaw rate in `f`, less the gyro's bias, mrad/s.
    pub(super) fn rate_mrad_s(&self, f: &SensorFrame) -> i32 {
        (((f.gyro_mrad_s as i32) << 6) - self.bias_q6) >> 6
    }

    /// At rest before the start: one more sample of the gyro's bias.
    pub(super) fn sample_bias(&mut self, gyro_mrad_s: i16) {
        // A running mean over the last some 1000 samples (20 s), so that a robot left idle
        // for hours neither overflows the sum nor keeps a bias long gone.
        if self.bias_n >= 1000 {
            self.bias_sum -= self.bias_sum / self.bias_n;
            self.bias_n -= 1;
        }
        self.bias_sum += gyro_mrad_s as i32;
        self.bias_n += 1;
    }

    /// How many samples the bias is the mean of.
    pub(super) fn bias_samples(&self) -> i32 {
        self.bias_n
    }

    /// Standing still (the wheels have not turned for a few ticks) on the way: one more
    /// sample of the bias, and the bias taken afresh from the running mean, the yaw kept
    /// (a zero-velocity update). The idle calibration before the start may have been short.
    pub(super) fn still(&mut self, gyro_mrad_s: i16) {
        self.sample_bias(gyro_mrad_s);
        self.take_bias();
    }

    fn take_bias(&mut self) {
        if self.bias_n > 0 {
            // At most 1000 samples of at most 32,768: times 64 still within i32 (saturating
            // all the same; no 64-bit division on the chip).
            self.bias_q6 = self.bias_sum.saturating_mul(64) / self.bias_n;
        }
    }

    /// The start: the bias measured so far is taken, the yaw counts from here.
    pub(super) fn start(&mut self) {
        self.take_bias();
        self.yaw_urad = 0;
        self.yaw_mrad = 0;
    }

    /// Each wheel's travel in the last frame, counted positive, um.
    pub(super) fn wheels_um(&self) -> (i32, i32) {
        self.last_wheels_um
    }

    /// Distance past the last cell centre, mm.
    pub(super) fn s_mm(&self) -> i32 {
        self.s_um / 1000
    }

    /// The wall ahead, `front_mm` from the robot's centre (checked), while driving forward: its
    /// face stands on a cell boundary, 200 mm past a centre, so it says where the robot is
    /// along the corridor. Where it puts the robot farther along than the odometry does (the
    /// odometry counted from a centre the robot missed: it drifted across open floor before a
    /// turn, or was knocked), `s` moves on by a quarter of the difference a sample, and never
    /// past `max_um` (the reading point of a cell not yet read). Never back: a dark or shiny
    /// panel reads far, and a far reading would hold the robot back into the wall; a near
    /// one brakes it early at worst, as the wall ahead does when it stops.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn front_wall(&mut self, front_mm: u16, cell_mm: i32, max_um: i32) {
        let d = front_mm as i32;
        let ds = self.last_ds_um;
        if !(FRONT_FIX_MIN_MM..=FRONT_FIX_MAX_MM).contains(&d) || ds <= 0 {
            self.front_fix = (0, 0);
            return;
        }
        // The reading is some 40 ms old (see `wall_edge`): the robot is nearer by that travel.
        let lag_um = (ds * EDGE_LAG_Q6) >> 6;
        // The face on the boundary past the next centre, or past the one just passed.
        let past_next = (cell_mm * 3 / 2 - d) * 1000 + lag_um;
        let past_last = past_next - cell_mm * 1000;
        let ahead_next = past_next - self.s_um;
        let ahead_last = past_last - self.s_um;
        let ahead = if ahead_last.abs() < ahead_next.abs() {
            ahead_last
        } else {
            ahead_next
        };
        if !(FRONT_FIX_DEAD_UM..FRONT_FIX_WINDOW_UM).contains(&ahead) {
            self.front_fix = (0, 0);
            return;
        }
        let (last, n) = self.front_fix;
        let n = if n > 0 && (ahead - last).abs() < FRONT_FIX_AGREE_UM {
            n.saturating_add(1)
        } else {
            1
        };
        let mut step = 0;
        if n >= FRONT_FIX_STEADY {
            step = (ahead / 4).min(max_um - self.s_um).max(0);
            self.s_um += step;
        }
        self.front_fix = (ahead - step, n);
    }

    /// Whether a front reading is within the range the wall ahead corrects `s` from.
    pub(super) fn front_wall_range(front_mm: u16) -> bool {
        (FRONT_FIX_MIN_MM..=FRONT_FIX_MAX_MM).contains(&(front_mm as i32))
    }

    /// The wall ahead's say on `s` is not taken this sample (the robot heads askew).
    pub(super) fn front_wall_forget(&mut self) {
        self.front_fix = (0, 0);
    }

    /// A wall edge seen by the front or rear sensor of a pair: it stands on the boundary
    /// halfway to the next centre (`cell_mm / 2`), so `s` is corrected when it is near there
    /// (to where the robot was a sample ago, when the edge was passed, and the travel since):
    /// within 60 mm at once, within 150 mm when the next edge agrees. Returns whether it
    /// was taken.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn wall_edge(&mut self, e: Edge, cell_mm: i32, geo: Geometry) -> bool {
        // The edge was passed one sample (the checks' outlier filter) and half an IR
        // measurement period (the unit's held output) before the sample its reading left its
        // level, and that was `ramp` samples ago: the robot has gone on by that time's travel
        // since, at the last sample's speed. All in um, without a division (the chip's step
        // is tight): `EDGE_LAG_MS / T_S_MS` = 39 / 20 as 125 / 64.
        let ds = self.last_ds_um;
        let since_um = ds * e.ramp as i32 + ((ds * EDGE_LAG_Q6) >> 6);
        let s_um = self.s_um - since_um;
        let half_d_um = super::io::geometry(geo).half_d_mm() * 1000;
        let at_um = if e.front {
            s_um + half_d_um
        } else {
            s_um - half_d_um
        };
        let error_um = at_um - cell_mm * 500;
        let take = if error_um.abs() < EDGE_WINDOW_UM {
            true
        } else if error_um.abs() < EDGE_FAR_UM {
            // Taken when the rear sensor agrees with the front one; a front sensor's edge is
            // remembered for it.
            let agreed = self.pending.is_some_and(|(p, pe)| {
                !e.front
                    && pe.left == e.left
                    && pe.wall_begins == e.wall_begins
                    && (p - error_um).abs() < EDGE_AGREE_UM
            });
            self.pending = (e.front && !agreed).then_some((error_um, e));
            agreed
        } else {
            false
        };
        if take {
            let corrected_um = if e.front {
                cell_mm * 500 - half_d_um
            } else {
                cell_mm * 500 + half_d_um
            };
            self.s_um = corrected_um + since_um;
        }
        take
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HALF_D: i32 = Geometry::DEFAULT.half_d_mm();

    fn edge(front: bool) -> Edge {
        Edge {
            left: true,
            front,
            wall_begins: false,
            ramp: 0,
        }
    }

    /// Odometry `ahead_mm` ahead of the truth when the front sensor passes the boundary at
    /// 200 mm (the centre then 60 mm before it), standing still (no lag to allow for).
    fn at_front_edge(ahead_mm: i32) -> Tracking {
        Tracking {
            s_um: (200 - HALF_D + ahead_mm) * 1000,
            ..Tracking::default()
        }
    }

    fn gyro(rate: i16) -> SensorFrame {
        SensorFrame {
            gyro_mrad_s: rate,
            ..SensorFrame::default()
        }
    }

    #[test]
    fn a_bias_between_whole_mrad_per_s_leaves_no_drift() {
        // The gyro's bias is 12.5 mrad/s: its readings, at rest, 12 and 13 in turn.
        let mut t = Tracking::default();
        for k in 0..50 {
            t.sample_bias(12 + (k % 2) as i16);
        }
        t.start();
        for k in 0..3000 {
            t.update(&gyro(12 + (k % 2) as i16), Geometry::DEFAULT);
        }
        // A minute at rest: under 5 mrad (a bias in whole mrad/s drifted 30).
        assert!(t.yaw_mrad.abs() < 5, "{} mrad", t.yaw_mrad);
    }

    #[test]
    fn standing_still_on_the_way_corrects_a_short_calibration() {
        // Calibrated on 10 samples that read 10 mrad/s; the bias is 20.
        let mut t = Tracking::default();
        for _ in 0..10 {
            t.sample_bias(10);
        }
        t.start();
        assert_eq!(t.rate_mrad_s(&gyro(20)), 10);
        for _ in 0..500 {
            t.still(20);
        }
        assert_eq!(t.rate_mrad_s(&gyro(20)), 0);
    }

    /// Driving at 6 mm a sample toward a wall the odometry puts 150 mm farther than it is:
    /// the truth `s` starts at `true_um`, the odometry at `odo_um`; each sample the front
    /// reads `read(true s)`. Returns the odometry's `s` less the truth's after `n` samples.
    fn toward_wall(odo_um: i32, true_um: i32, n: i32, read: impl Fn(i32, i32) -> u16) -> i32 {
        let mut t = Tracking {
            s_um: odo_um,
            last_ds_um: 6_000,
            ..Tracking::default()
        };
        let mut truth = true_um;
        for k in 0..n {
            t.s_um += 6_000;
            truth += 6_000;
            // The wall on the boundary past the next centre: 600 mm from the last centre.
            t.front_wall(read(600 - truth / 1000, k), 400, 400_000);
        }
        t.s_um - truth
    }

    #[test]
    fn the_wall_ahead_brings_a_lagging_odometry_on_and_never_back() {
        // 120 mm behind: within some 20 samples, within the dead band.
        let err = toward_wall(100_000, 220_000, 20, |d, _| d as u16);
        assert!(err.abs() <= 16_000, "{err} um off");
        // 80 mm ahead of the truth (or a dark panel that reads far): left alone.
        let err = toward_wall(300_000, 220_000, 20, |d, _| d as u16);
        assert_eq!(err, 80_000);
        // Garbage every other sample never agrees with itself three times: left alone.
        let err = toward_wall(100_000, 220_000, 20, |d, k| {
            if k % 2 == 0 {
                150
            } else {
                d as u16 + 90
            }
        });
        assert_eq!(err, -120_000);
        // Never past the reading point it is given.
        let mut t = Tracking {
            s_um: 200_000,
            last_ds_um: 6_000,
            ..Tracking::default()
        };
        for _ in 0..20 {
            t.front_wall(300, 400, 250_000);
        }
        assert_eq!(t.s_um, 250_000);
    }

    #[test]
    fn an_edge_near_where_odometry_puts_it_corrects_s_at_once() {
        let mut t = at_front_edge(40);
        assert!(t.wall_edge(edge(true), 400, Geometry::DEFAULT));
        assert_eq!(t.s_um, (200 - HALF_D) * 1000);
    }

    #[test]
    fn a_far_correction_waits_for_the_rear_sensor_of_the_pair() {
        let mut t = at_front_edge(100);
        assert!(!t.wall_edge(edge(true), 400, Geometry::DEFAULT));
        assert_eq!(
            t.s_um,
            (200 - HALF_D + 100) * 1000,
            "one edge is not trusted that far"
        );
        // 120 mm on, the rear sensor passes the same edge, still 100 mm ahead.
        t.s_um += 2 * HALF_D * 1000;
        assert!(t.wall_edge(edge(false), 400, Geometry::DEFAULT));
        assert_eq!(t.s_um, (200 + HALF_D) * 1000);
    }

    #[test]
    fn a_glitch_twice_at_one_sensor_does_not_move_s() {
        // A glitch: an edge in, an edge out, at the same sensor.
        let mut t = at_front_edge(-110);
        let before = t.s_um;
        t.wall_edge(edge(true), 400, Geometry::DEFAULT);
        t.wall_edge(edge(true), 400, Geometry::DEFAULT);
        assert_eq!(t.s_um, before);
        // Nor beyond the far limit, whatever agrees.
        let mut t = at_front_edge(170);
        let before = t.s_um;
        t.wall_edge(edge(true), 400, Geometry::DEFAULT);
        t.s_um += 2 * HALF_D * 1000;
        t.wall_edge(edge(false), 400, Geometry::DEFAULT);
        assert_eq!(t.s_um, before + 2 * HALF_D * 1000);
    }
}
