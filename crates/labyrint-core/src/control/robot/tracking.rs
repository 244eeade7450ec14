//! Cell tracking and odometry: where the robot is along its way from one cell centre to the
//! next, and which way it faces.
//!
//! `s`, the distance past the centre of the cell the robot last stood in, comes from the
//! mean of the two wheel encoders; the yaw from the gyro, less the bias measured at rest
//! before the start. A wall edge the junction detector reports stands on a cell boundary,
//! halfway between two centres, and so corrects `s` ([`Tracking::wall_edge`]).

use crate::control::junction::Edge;
use crate::control::sensor::{SensorFrame, D_MM, IR_PERIOD_MS, T_S_MS, UM_PER_TICK};

/// How long ago a detected wall edge was passed, on average, ms: one sample of the outlier check
/// filter and half a measurement period of the IR unit.
const EDGE_LAG_MS: i32 = (T_S_MS + IR_PERIOD_MS / 2) as i32;
/// `EDGE_LAG_MS` in samples, times 64, rounded.
const EDGE_LAG_Q6: i32 = (EDGE_LAG_MS * 64 + T_S_MS as i32 / 2) / T_S_MS as i32;

/// Side sensors sit this far before and behind the robot's centre, mm.
pub(super) const HALF_D: i32 = D_MM as i32 / 2;

/// Odometry and the gyro's heading, integrated step by step.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Tracking {
    /// Distance past the last cell centre, um.
    pub(super) s_um: i32,
    last_enc: Option<(u16, u16)>,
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

impl Tracking {
    /// One frame's encoders and gyro: `s` and the yaw advanced. Returns the yaw rate less
    /// the gyro's bias, mrad/s, and the forward travel since the last frame, um.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn update(&mut self, f: &SensorFrame) -> (i32, i32) {
        // Odometry: distance along the track from the encoders' mean.
        let (dl, dr) = match self.last_enc.replace((f.enc_left, f.enc_right)) {
            Some((l, r)) => (
                f.enc_left.wrapping_sub(l) as i16 as i32,
                f.enc_right.wrapping_sub(r) as i16 as i32,
            ),
            None => (0, 0),
        };
        let ds = (dl + dr) * UM_PER_TICK as i32 / 2;
        // Saturating: a robot pushed about for ever, or a garbage encoder, never overflows.
        self.s_um = self.s_um.saturating_add(ds);
        self.last_ds_um = ds;
        let um = UM_PER_TICK as i32;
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

    /// A wall edge seen by the front or rear sensor of a pair: it stands on the boundary
    /// halfway to the next centre (`cell_mm / 2`), so `s` is corrected when it is near there
    /// (to where the robot was a sample ago, when the edge was passed, and the travel since):
    /// within 60 mm at once, within 150 mm when the next edge agrees.
    #[inline(never)] // out of line on the chip: see `control::robot`
    pub(super) fn wall_edge(&mut self, e: Edge, cell_mm: i32) {
        // The edge was passed one sample (the checks' outlier filter) and half an IR
        // measurement period (the unit's held output) before the sample its reading left its
        // level, and that was `ramp` samples ago: the robot has gone on by that time's travel
        // since, at the last sample's speed. All in um, without a division (the chip's step
        // is tight): `EDGE_LAG_MS / T_S_MS` = 39 / 20 as 125 / 64.
        let ds = self.last_ds_um;
        let since_um = ds * e.ramp as i32 + ((ds * EDGE_LAG_Q6) >> 6);
        let s_um = self.s_um - since_um;
        let half_d_um = HALF_D * 1000;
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            t.update(&gyro(12 + (k % 2) as i16));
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

    #[test]
    fn an_edge_near_where_odometry_puts_it_corrects_s_at_once() {
        let mut t = at_front_edge(40);
        t.wall_edge(edge(true), 400);
        assert_eq!(t.s_um, (200 - HALF_D) * 1000);
    }

    #[test]
    fn a_far_correction_waits_for_the_rear_sensor_of_the_pair() {
        let mut t = at_front_edge(100);
        t.wall_edge(edge(true), 400);
        assert_eq!(
            t.s_um,
            (200 - HALF_D + 100) * 1000,
            "one edge is not trusted that far"
        );
        // 120 mm on, the rear sensor passes the same edge, still 100 mm ahead.
        t.s_um += 2 * HALF_D * 1000;
        t.wall_edge(edge(false), 400);
        assert_eq!(t.s_um, (200 + HALF_D) * 1000);
    }

    #[test]
    fn a_glitch_twice_at_one_sensor_does_not_move_s() {
        // A glitch: an edge in, an edge out, at the same sensor.
        let mut t = at_front_edge(-110);
        let before = t.s_um;
        t.wall_edge(edge(true), 400);
        t.wall_edge(edge(true), 400);
        assert_eq!(t.s_um, before);
        // Nor beyond the far limit, whatever agrees.
        let mut t = at_front_edge(170);
        let before = t.s_um;
        t.wall_edge(edge(true), 400);
        t.s_um += 2 * HALF_D * 1000;
        t.wall_edge(edge(false), 400);
        assert_eq!(t.s_um, before + 2 * HALF_D * 1000);
    }
}
