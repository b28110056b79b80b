//! The sweep of the torque split: one slip run per front share, the shares
//! run in parallel on all cores, the results in the order of the shares.

use super::{AccelError, AccelOptions, SlipOptions};
use crate::model::accel::Outcome;
use crate::model::road::Road;
use crate::model::vehicle::Vehicle;

/// One run of a split sweep: the front torque share and the time and speed
/// at the end mark (`None` where the run did not reach it or could not
/// start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitPoint {
    /// Front share of the drive torque.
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
    /// One point per share, in the order of the shares.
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
        debug_assert!(
            opts.distance_limit.is_some() || opts.to.is_some(),
            "a split sweep needs an end mark: a distance limit or an end speed"
        );
        let point = |share: f64| -> Result<SplitPoint, AccelError> {
            let so = SlipOptions {
                front_share: Some(share),
                ..*slip
            };
            let run = match self.accelerate_slip(road, opts, &so) {
                Ok(r) => r,
                Err(AccelError::CannotMoveOff { .. }) | Err(AccelError::NoAcceleration { .. }) => {
                    return Ok(SplitPoint {
                        front_share: share,
                        time: None,
                        speed: None,
                        outcome: None,
                    });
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
            Ok(SplitPoint {
                front_share: share,
                time,
                speed,
                outcome: Some(run.outcome),
            })
        };
        // The runs are independent and of unequal length: a thread per
        // core, each taking the next share not yet taken; the points are put
        // back in the order of the shares, and the first error in that order
        // is the sweep's.
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .clamp(1, shares.len().max(1));
        let next = std::sync::atomic::AtomicUsize::new(0);
        let mut results: Vec<Option<Result<SplitPoint, AccelError>>> = vec![None; shares.len()];
        std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|_| {
                    let (point, next) = (&point, &next);
                    scope.spawn(move || {
                        let mut done = Vec::new();
                        loop {
                            let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            let Some(&share) = shares.get(i) else {
                                return done;
                            };
                            done.push((i, point(share)));
                        }
                    })
                })
                .collect();
            for h in handles {
                for (i, r) in h.join().expect("a split-sweep run panicked") {
                    results[i] = Some(r);
                }
            }
        });
        let points = results
            .into_iter()
            .map(|r| r.expect("every share is run"))
            .collect::<Result<Vec<_>, _>>()?;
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
