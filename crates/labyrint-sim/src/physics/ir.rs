//! The Sharp IR units as their data sheets describe them (GP2D120 at the sides, GP2Y0A21 in
//! front): each unit is free-running, measures once every 38.3 +- 9.6 ms at a period of its
//! own, and holds its output voltage until the next measurement ends. Sampled every
//! `T_s` = 20 ms, a frame often repeats the last measurement and every reading lags by up to
//! one period; the four side units update at different moments, so `dx_v = x_v1 - x_v2`
//! jumps when only one of them does. The emitter's spot has a width: a unit reads the
//! intensity-weighted mean of [`BEAM_RAYS`] rays across the beam, so a wall edge is seen over
//! several millimetres, not at a point.
//!
//! [`IrTiming::Ideal`] is the model before this one (a fresh reading at every sample, one
//! ray), kept to measure what the data-sheet model costs (docs/physics.md).

use super::faults::FaultState;
use super::world::ray_panel;
use labyrint_core::control::sensor::T_S_MS;
use labyrint_maze::{Maze, Rng};

/// How the IR units are timed and shaped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IrTiming {
    /// As the data sheets say: free-running units, held outputs, a beam with a width.
    #[default]
    DataSheet,
    /// An exact reading of one ray at every sample (the earlier, idealised model).
    Ideal,
}

impl IrTiming {
    /// The name on the command line: `datasheet` or `ideal`.
    pub const fn name(self) -> &'static str {
        match self {
            IrTiming::DataSheet => "datasheet",
            IrTiming::Ideal => "ideal",
        }
    }

    /// The samples (of `T_s`) by which a unit's reading may lag the world beyond the
    /// sampling itself: the longest period, rounded up (0 for ideal readings).
    pub fn lag_samples(self) -> u64 {
        match self {
            IrTiming::DataSheet => {
                ((PERIOD_S + PERIOD_SPREAD_S) * 1000.0 / T_S_MS as f64).ceil() as u64
            }
            IrTiming::Ideal => 0,
        }
    }

    /// The timing with this name.
    pub fn from_name(name: &str) -> Option<IrTiming> {
        [IrTiming::DataSheet, IrTiming::Ideal]
            .into_iter()
            .find(|t| t.name() == name)
    }
}

/// Mean measurement period of a unit, s (GP2D120 and GP2Y0A21 data sheets: 38.3 ms).
pub const PERIOD_S: f64 = 0.0383;
/// Spread of the period between units, s (the data sheets' +- 9.6 ms); a unit's own period
/// is drawn uniformly within it.
pub const PERIOD_SPREAD_S: f64 = 0.0096;
/// Rays across the beam.
pub const BEAM_RAYS: usize = 3;
/// Half-width of the beam, rad: the outer rays' angle from the axis. The units' spot is some
/// 2 cm wide at 20 cm (the side sensors' wall distance is 4-20 cm), about 3 degrees either side.
pub const BEAM_HALF_RAD: f64 = 0.05;

/// One unit's measurement: the distance it reads, m, along `a` from `(x, y)` within `range`,
/// with the faults that act on the light (panels that read far, a unit that is off).
pub(crate) fn measure(
    maze: &Maze,
    ray: (f64, f64, f64),
    i: usize,
    t: f64,
    range: f64,
    timing: IrTiming,
    faults: &FaultState,
) -> f64 {
    if faults.ir_off(i, t) {
        return range;
    }
    beam(maze, ray, range, timing, |p| faults.panel_factor(p))
}

/// The distance a unit's beam reads, m, along `a` from `(x, y)` within `range`, each panel
/// read `factor(panel)` times as far as it is: the intensity-weighted mean of the rays that
/// meet a panel (one ray for [`IrTiming::Ideal`]), `range` if none does.
pub(crate) fn beam(
    maze: &Maze,
    (x, y, a): (f64, f64, f64),
    range: f64,
    timing: IrTiming,
    factor: impl Fn((isize, isize, u8)) -> f64,
) -> f64 {
    let ray = |a: f64| {
        let (d, panel) = ray_panel(maze, x, y, a, range);
        panel.map(|p| (d * factor(p)).min(range))
    };
    if timing == IrTiming::Ideal {
        return ray(a).unwrap_or(range);
    }
    // The spot's centroid: each ray's return weighted by its intensity (inverse square);
    // a ray that meets nothing in range returns no light.
    let (mut sum, mut weight) = (0.0, 0.0);
    for k in 0..BEAM_RAYS {
        let off = BEAM_HALF_RAD * (2.0 * k as f64 / (BEAM_RAYS - 1) as f64 - 1.0);
        if let Some(d) = ray(a + off) {
            let w = 1.0 / (d * d).max(1e-4);
            sum += w * d;
            weight += w;
        }
    }
    if weight > 0.0 {
        sum / weight
    } else {
        range
    }
}

/// The five units' clocks and held outputs (four sides, then the front).
#[derive(Clone, Debug)]
pub(crate) struct IrUnits {
    timing: IrTiming,
    period_s: [f64; 5],
    next_s: [f64; 5],
    /// Each unit's last measured distance, m (its output voltage follows from it).
    held_m: [f64; 5],
    /// The multiplicative noise drawn with that measurement.
    gain: [f64; 5],
    /// Measurements made, per unit.
    pub(crate) measurements: [u64; 5],
}

impl IrUnits {
    /// Five units with their own periods and phases, drawn from `seed`.
    pub(crate) fn new(timing: IrTiming, seed: u64) -> IrUnits {
        let mut rng = Rng::new(seed ^ 0x5348_4152_5020_4952);
        let mut period_s = [PERIOD_S; 5];
        let mut next_s = [0.0; 5];
        for i in 0..5 {
            period_s[i] = PERIOD_S + PERIOD_SPREAD_S * (2.0 * rng.unit() - 1.0);
            next_s[i] = period_s[i] * rng.unit();
        }
        IrUnits {
            timing,
            period_s,
            next_s,
            held_m: [f64::NAN; 5],
            gain: [1.0; 5],
            measurements: [0; 5],
        }
    }

    /// Unit `i` measured `d_m` with noise draw `gain`: its output holds them.
    fn take(&mut self, i: usize, d_m: f64, gain: f64) {
        self.held_m[i] = d_m;
        self.gain[i] = gain;
        self.measurements[i] += 1;
    }

    /// The timing model.
    pub(crate) fn timing(&self) -> IrTiming {
        self.timing
    }

    /// The units whose measurement ends by `t` measure now, from the body as it is.
    /// `measure(i)` gives unit `i`'s distance, `draw()` a standard normal draw for its noise.
    pub(crate) fn update(
        &mut self,
        t: f64,
        mut measure: impl FnMut(usize) -> f64,
        mut draw: impl FnMut() -> f64,
    ) {
        for i in 0..5 {
            if self.held_m[i].is_nan()
                || (self.timing == IrTiming::DataSheet && t >= self.next_s[i])
            {
                self.take(i, measure(i), draw());
                while self.next_s[i] <= t {
                    self.next_s[i] += self.period_s[i];
                }
            }
        }
    }

    /// Unit `i`'s output: the distance it last measured and that measurement's noise draw.
    /// With [`IrTiming::Ideal`], measured afresh on every call.
    pub(crate) fn output(
        &mut self,
        i: usize,
        measure: impl FnOnce() -> f64,
        draw: impl FnOnce() -> f64,
    ) -> (f64, f64) {
        if self.timing == IrTiming::Ideal || self.held_m[i].is_nan() {
            self.take(i, measure(), draw());
        }
        (self.held_m[i], self.gain[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_hold_their_outputs_at_their_own_periods() {
        let mut u = IrUnits::new(IrTiming::DataSheet, 7);
        for p in u.period_s {
            assert!((PERIOD_S - PERIOD_SPREAD_S..=PERIOD_S + PERIOD_SPREAD_S).contains(&p));
        }
        // 10 s of 1 ms steps: each unit measures once per its period.
        let mut t = 0.0;
        let mut calls = 0.0;
        for _ in 0..10_000 {
            t += 0.001;
            u.update(
                t,
                |_| {
                    calls += 1.0;
                    0.1
                },
                || 0.0,
            );
        }
        for i in 0..5 {
            let expected = 10.0 / u.period_s[i];
            assert!(
                (u.measurements[i] as f64 - expected).abs() <= 2.0,
                "{i}: {:?}",
                u.measurements
            );
        }
        assert!(calls > 0.0);
        // Ideal: a fresh measurement at every output.
        let mut ideal = IrUnits::new(IrTiming::Ideal, 7);
        let mut n = 0;
        for _ in 0..3 {
            ideal.output(
                0,
                || {
                    n += 1;
                    0.1
                },
                || 0.0,
            );
        }
        assert_eq!(n, 3);
    }
}
