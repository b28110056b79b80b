//! What a run reports: the state at any time, the table at a fixed output
//! interval, and the crossing of speed and distance marks.
//!
//! Between two samples the state is the cubic Hermite interpolant of the
//! integrated solution (`v` with its derivative `a`, `x` with its derivative
//! `v`), fourth-order like the RK4 steps it joins; the other quantities
//! (engine speed, forces, acceleration) are then evaluated from the model at
//! that state, so each output row is the model's own value, not an
//! interpolated one.

use super::{AccelError, AccelRun, AccelSample, Mode, Phase, State, MAX_ROWS};
use crate::model::numeric::bisect;

/// Crossing of a speed mark.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedMark {
    /// m/s
    pub speed: f64,
    /// s; `None` if the run never reached the mark (or started above it).
    pub time: Option<f64>,
    /// m
    pub distance: Option<f64>,
}

/// Crossing of a distance mark.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceMark {
    /// m
    pub distance: f64,
    /// s; `None` if the run ended before the mark.
    pub time: Option<f64>,
    /// m/s
    pub speed: Option<f64>,
}

/// Cubic Hermite basis on `s ∈ [0, 1]`: value and scaled-slope weights at
/// both ends.
fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, h: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1
}

/// `(x, v)` at time `t` inside the interval from `a` to `b` (`a.time < b.time`).
fn interpolate(a: &AccelSample, b: &AccelSample, t: f64) -> (f64, f64) {
    let h = b.time - a.time;
    let s = ((t - a.time) / h).clamp(0.0, 1.0);
    let x = hermite(a.distance, a.speed, b.distance, b.speed, h, s);
    let v = hermite(a.speed, a.accel, b.speed, b.accel, h, s);
    (x, v)
}

/// Rows at `t = 0, every, 2·every, …` up to `end` from `at(t)` (the end
/// state `last` where `at` has none, e.g. a last time within a rounding
/// error of the end), each stamped with its exact time. Shared by the
/// quasi-static and the tyre-slip runs.
pub(crate) fn resample_with<S: Copy>(
    end: f64,
    every: f64,
    at: impl Fn(f64) -> Option<S>,
    last: S,
    stamp: impl Fn(&mut S, f64),
) -> Result<Vec<S>, AccelError> {
    let n = end / every;
    if !(every > 0.0 && every.is_finite() && n < MAX_ROWS as f64) {
        return Err(AccelError::InvalidOption {
            name: "every",
            value: every,
            expected: "an output interval above 0 giving at most a million rows",
        });
    }
    let rows = (n + 1e-9).floor() as usize + 1;
    Ok((0..rows)
        .map(|k| {
            let t = k as f64 * every;
            let mut row = at(t.min(end)).unwrap_or(last);
            stamp(&mut row, t);
            row
        })
        .collect())
}

impl AccelRun {
    /// The first sample (the start).
    pub fn start(&self) -> &AccelSample {
        &self.samples[0]
    }
    /// The last sample (the end of the run).
    pub fn end(&self) -> &AccelSample {
        &self.samples[self.samples.len() - 1]
    }
    /// Duration of the run, s.
    pub fn duration(&self) -> f64 {
        self.end().time
    }

    /// The state in the interval starting at sample `i`, at time `t`.
    fn state_in(&self, i: usize, t: f64) -> AccelSample {
        let (a, b) = (&self.samples[i], &self.samples[i + 1]);
        let (x, v) = interpolate(a, b, t);
        let mode = if a.phase == Phase::Shift {
            Mode::Shift {
                to: a.gear,
                until: f64::INFINITY,
            }
        } else {
            Mode::Drive(a.gear)
        };
        self.vehicle.sample_at(mode, &State { t, x, v }, &self.road)
    }

    /// The state at time `t` (s), `None` outside `[0, duration]`. At the
    /// instant of a shift, the state after it begins.
    pub fn at_time(&self, t: f64) -> Option<AccelSample> {
        // First sample later than t; the one before it is the last at or
        // before t (after a shift's change when two share the time).
        let p = self.samples.partition_point(|s| s.time <= t);
        if p == 0 {
            return None;
        }
        let prev = &self.samples[p - 1];
        if prev.time == t {
            return Some(*prev);
        }
        if p == self.samples.len() {
            return None;
        }
        Some(self.state_in(p - 1, t))
    }

    /// The run at `t = 0, every, 2·every, …` up to its end (a last time
    /// within a rounding error of the end gives the end state).
    pub fn resample(&self, every: f64) -> Result<Vec<AccelSample>, AccelError> {
        resample_with(
            self.duration(),
            every,
            |t| self.at_time(t),
            *self.end(),
            |row, t| row.time = t,
        )
    }

    /// Time and distance at which the run first reaches each speed (m/s).
    /// A mark below the start speed was never crossed (`None`); the start
    /// speed itself is reached at `t = 0`.
    pub fn time_to_speed(&self, marks: &[f64]) -> Vec<SpeedMark> {
        marks
            .iter()
            .map(|&mark| {
                let hit = self
                    .crossing(mark, |s| s.speed)
                    .map(|(i, t)| (t, self.state_at_crossing(i, t).distance));
                SpeedMark {
                    speed: mark,
                    time: hit.map(|h| h.0),
                    distance: hit.map(|h| h.1),
                }
            })
            .collect()
    }

    /// Time and speed at which the run first covers each distance (m).
    pub fn time_to_distance(&self, marks: &[f64]) -> Vec<DistanceMark> {
        marks
            .iter()
            .map(|&mark| {
                let hit = self
                    .crossing(mark, |s| s.distance)
                    .map(|(i, t)| (t, self.state_at_crossing(i, t).speed));
                DistanceMark {
                    distance: mark,
                    time: hit.map(|h| h.0),
                    speed: hit.map(|h| h.1),
                }
            })
            .collect()
    }

    fn state_at_crossing(&self, i: usize, t: f64) -> AccelSample {
        if i + 1 < self.samples.len() && self.samples[i].time < t {
            self.state_in(i, t)
        } else {
            self.samples[i]
        }
    }

    /// First time the quantity `q` reaches `mark`: `(interval start, time)`.
    fn crossing(&self, mark: f64, q: impl Fn(&AccelSample) -> f64) -> Option<(usize, f64)> {
        if !mark.is_finite() {
            return None;
        }
        let j = self.samples.iter().position(|s| q(s) >= mark)?;
        if j == 0 {
            return (q(&self.samples[0]) == mark).then_some((0, 0.0));
        }
        let (a, b) = (&self.samples[j - 1], &self.samples[j]);
        // q(a) < mark ≤ q(b), so the samples are distinct in time.
        let f = |t: f64| {
            let (x, v) = interpolate(a, b, t);
            let s = AccelSample {
                distance: x,
                speed: v,
                ..*a
            };
            q(&s) - mark
        };
        let t = if q(b) == mark {
            b.time
        } else {
            bisect(f, a.time, b.time)
        };
        Some((j - 1, t))
    }
}
