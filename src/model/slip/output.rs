//! What a slip run reports: the state at any time, the table at a fixed
//! output interval, the crossing of speed and distance marks, and the sweep
//! of the torque split.
//!
//! Between two samples `x`, `v`, `ω_f` and `ω_r` are cubic Hermite
//! interpolants with their derivatives (`v`, `v̇`, `ω̇_f`, `ω̇_r`); the forces
//! and slips of an output row are then the model's own values at that state.

use super::{AccelError, AccelOptions, Mode, SlipOptions, SlipRun, SlipSample, State};
use crate::model::accel::{resample_with, DistanceMark, Outcome, SpeedMark};
use crate::model::numeric::bisect;
use crate::model::road::Road;
use crate::model::vehicle::Vehicle;

fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, h: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1
}

/// The integrated state at time `t` between samples `a` and `b`.
fn interpolate(a: &SlipSample, b: &SlipSample, t: f64) -> State {
    let h = b.base.time - a.base.time;
    let s = if h > 0.0 {
        ((t - a.base.time) / h).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (pa, pb) = (&a.base, &b.base);
    State {
        t,
        x: hermite(pa.distance, pa.speed, pb.distance, pb.speed, h, s),
        v: hermite(pa.speed, pa.accel, pb.speed, pb.accel, h, s).max(0.0),
        wf: hermite(
            a.wheel_speed_front,
            a.wheel_accel_front,
            b.wheel_speed_front,
            b.wheel_accel_front,
            h,
            s,
        ),
        wr: hermite(
            a.wheel_speed_rear,
            a.wheel_accel_rear,
            b.wheel_speed_rear,
            b.wheel_accel_rear,
            h,
            s,
        ),
    }
}

impl SlipRun {
    pub fn start(&self) -> &SlipSample {
        &self.samples[0]
    }
    pub fn end(&self) -> &SlipSample {
        &self.samples[self.samples.len() - 1]
    }
    /// Duration of the run, s.
    pub fn duration(&self) -> f64 {
        self.end().base.time
    }

    fn state_in(&self, i: usize, t: f64) -> SlipSample {
        let (a, b) = (&self.samples[i], &self.samples[i + 1]);
        let s = interpolate(a, b, t);
        self.model.sample_at(Mode::of_sample(&a.base), &s)
    }

    /// The state at time `t` (s), `None` outside `[0, duration]`; at the
    /// instant of a change of the driveline, the state after it.
    pub fn at_time(&self, t: f64) -> Option<SlipSample> {
        let p = self.samples.partition_point(|s| s.base.time <= t);
        if p == 0 {
            return None;
        }
        let prev = &self.samples[p - 1];
        if prev.base.time == t {
            return Some(*prev);
        }
        if p == self.samples.len() {
            return None;
        }
        Some(self.state_in(p - 1, t))
    }

    /// The run at `t = 0, every, 2·every, …` up to its end.
    pub fn resample(&self, every: f64) -> Result<Vec<SlipSample>, AccelError> {
        resample_with(
            self.duration(),
            every,
            |t| self.at_time(t),
            *self.end(),
            |row, t| row.base.time = t,
        )
    }

    /// Time and distance at which the run first reaches each speed (m/s).
    pub fn time_to_speed(&self, marks: &[f64]) -> Vec<SpeedMark> {
        marks
            .iter()
            .map(|&mark| {
                let hit = self
                    .crossing(mark, |s| s.v)
                    .map(|(i, t)| (t, self.state_at_crossing(i, t).base.distance));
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
                    .crossing(mark, |s| s.x)
                    .map(|(i, t)| (t, self.state_at_crossing(i, t).base.speed));
                DistanceMark {
                    distance: mark,
                    time: hit.map(|h| h.0),
                    speed: hit.map(|h| h.1),
                }
            })
            .collect()
    }

    fn state_at_crossing(&self, i: usize, t: f64) -> SlipSample {
        if i + 1 < self.samples.len() && self.samples[i].base.time < t {
            self.state_in(i, t)
        } else {
            self.samples[i]
        }
    }

    /// First time the quantity `q` of the interpolated state reaches `mark`.
    fn crossing(&self, mark: f64, q: impl Fn(&State) -> f64) -> Option<(usize, f64)> {
        if !mark.is_finite() {
            return None;
        }
        let at = |s: &SlipSample| {
            q(&State {
                t: s.base.time,
                x: s.base.distance,
                v: s.base.speed,
                wf: s.wheel_speed_front,
                wr: s.wheel_speed_rear,
            })
        };
        let j = self.samples.iter().position(|s| at(s) >= mark)?;
        if j == 0 {
            return (at(&self.samples[0]) == mark).then_some((0, 0.0));
        }
        let (a, b) = (&self.samples[j - 1], &self.samples[j]);
        let t = if at(b) == mark || a.base.time >= b.base.time {
            b.base.time
        } else {
            bisect(
                |t| q(&interpolate(a, b, t)) - mark,
                a.base.time,
                b.base.time,
            )
        };
        Some((j - 1, t))
    }
}

/// One run of a split sweep: the front torque share and the time and speed
/// at the end mark (`None` where the run did not reach it or could not
/// start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitPoint {
    pub front_share: f64,
    /// s
    pub time: Option<f64>,
    /// m/s
    pub speed: Option<f64>,
    /// Why the run ended; `None` if it could not start.
    pub outcome: Option<Outcome>,
}

/// The runs of a sweep and the fastest one.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitSweep {
    pub points: Vec<SplitPoint>,
    /// Index of the shortest time (the first of equal times).
    pub best: Option<usize>,
}

impl SplitSweep {
    /// The front share of the fastest run.
    pub fn best_front_share(&self) -> Option<f64> {
        self.best.map(|i| self.points[i].front_share)
    }
}

/// The shares `start, start + step, …` up to `end` (within a rounding
/// error), each in [0, 1]: the grid of `--split-sweep start:end:step`.
pub fn share_grid(start: f64, end: f64, step: f64) -> Result<Vec<f64>, AccelError> {
    let bad = |name, value, expected| {
        Err(AccelError::InvalidOption {
            name,
            value,
            expected,
        })
    };
    if !(0.0..=1.0).contains(&start) {
        return bad("split_sweep.start", start, "a front share in [0, 1]");
    }
    if !((0.0..=1.0).contains(&end) && end >= start) {
        return bad("split_sweep.end", end, "a front share in [start, 1]");
    }
    if !(step.is_finite() && step > 0.0 && (end - start) / step <= 10_000.0) {
        return bad(
            "split_sweep.step",
            step,
            "a step above 0 giving at most 10 000 runs",
        );
    }
    let n = ((end - start) / step + 1e-9).floor() as usize;
    // Multiply rather than accumulate, so 0:1:0.05 gives 0.35, not 0.35000000000000003.
    Ok((0..=n)
        .map(|k| ((start + step * k as f64) * 1e12).round() / 1e12)
        .map(|s| s.min(1.0))
        .collect())
}

impl Vehicle {
    /// One slip run per front torque share, each timed at the end mark of
    /// `opts`: the distance limit if set, else the end speed `to` (one of
    /// the two is required). A share whose run cannot start (the grade is
    /// too steep for that split) gives a point without a time.
    pub fn split_sweep(
        &self,
        road: &Road,
        opts: &AccelOptions,
        slip: &SlipOptions,
        shares: &[f64],
    ) -> Result<SplitSweep, AccelError> {
        if opts.distance_limit.is_none() && opts.to.is_none() {
            return Err(AccelError::InvalidOption {
                name: "split_sweep",
                value: f64::NAN,
                expected: "an end mark: a distance limit or an end speed",
            });
        }
        let mut points = Vec::with_capacity(shares.len());
        for &share in shares {
            let so = SlipOptions {
                front_share: Some(share),
                ..*slip
            };
            let run = match self.accelerate_slip(road, opts, &so) {
                Ok(r) => r,
                Err(AccelError::CannotMoveOff { .. }) | Err(AccelError::NoAcceleration { .. }) => {
                    points.push(SplitPoint {
                        front_share: share,
                        time: None,
                        speed: None,
                        outcome: None,
                    });
                    continue;
                }
                Err(e) => return Err(e),
            };
            let (time, speed) = match opts.distance_limit {
                Some(d) => {
                    let m = run.time_to_distance(&[d])[0];
                    (m.time, m.speed)
                }
                None => {
                    let to = opts.to.unwrap_or(f64::NAN);
                    let m = run.time_to_speed(&[to])[0];
                    (m.time, m.time.map(|_| to))
                }
            };
            points.push(SplitPoint {
                front_share: share,
                time,
                speed,
                outcome: Some(run.outcome),
            });
        }
        let mut best: Option<usize> = None;
        for (i, p) in points.iter().enumerate() {
            if let Some(t) = p.time {
                if best.is_none_or(|b| points[b].time.is_some_and(|bt| t < bt)) {
                    best = Some(i);
                }
            }
        }
        Ok(SplitSweep { points, best })
    }
}
