//! The graphical 1/a method (Wong, ch. 3; docs/model.md §11): `t = ∫ dv / a(v)`, the
//! area under the curve of `1/a` against speed for the best gear at each
//! speed, and `s = ∫ v dv / a(v)`. With no shift time and the optimal
//! strategy it gives the same times as the run in time.

use super::Vehicle;
use crate::model::numeric::GAUSS_LEGENDRE_5;
use crate::model::road::Road;

/// One speed of the 1/a table.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseAccelRow {
    /// m/s
    pub speed: f64,
    /// Acceleration per gear (0-based index), m/s²; `None` where the gear
    /// cannot run at this speed.
    pub accel: Vec<Option<f64>>,
    /// `1/a` per gear, s²/m; `None` where the gear cannot run or `a ≤ 0`.
    pub inverse: Vec<Option<f64>>,
    /// Gear of the highest acceleration (the lower gear wins a tie).
    pub best_gear: Option<usize>,
    /// The envelope: the highest acceleration over the gears, m/s².
    pub best_accel: Option<f64>,
    /// `1/a` of the envelope, s²/m; `None` where it is not positive.
    pub best_inverse: Option<f64>,
}

/// Time and distance of an integral over speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elapsed {
    /// s
    pub time: f64,
    /// m
    pub distance: f64,
}

/// Panels of the composite Gauss–Legendre rule in
/// [`Vehicle::inverse_accel_integral`] over the whole interval. Pieces are cut
/// at the ends of the gears' ranges and the corners of the torque curves; the
/// gear crossovers left inside panels are corners of the envelope, each
/// costing `O(panel²)`, far below 1e-6 s.
const PANELS: usize = 400;

fn positive_inverse(a: f64) -> Option<f64> {
    (a > 0.0).then(|| 1.0 / a)
}

impl Vehicle {
    /// Full-throttle acceleration in `gear` (0-based) at speed `v` (m/s),
    /// `a = (min(F_e, F_max) − F_a − F_r − F_g) / (γ m)`; `None` where the
    /// gear cannot run. An engine's first gear runs from rest: below the
    /// launch speed the clutch slips with the engine at the launch speed.
    pub fn acceleration_in_gear(&self, gear: usize, v: f64, road: &Road) -> Option<f64> {
        self.gear_runs(gear, v)
            .then(|| self.gear_state(gear, v, road).accel)
    }

    /// The gear of the highest acceleration at `v` and that acceleration
    /// (the lower gear wins a tie); `None` if no gear can run.
    pub fn best_acceleration(&self, v: f64, road: &Road) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for g in 0..self.transmission.gears() {
            if let Some(a) = self.acceleration_in_gear(g, v, road) {
                if best.is_none() || best.is_some_and(|(_, b)| a > b) {
                    best = Some((g, a));
                }
            }
        }
        best
    }

    /// The 1/a table on the speed grid `speeds` (m/s).
    pub fn inverse_accel_table(&self, road: &Road, speeds: &[f64]) -> Vec<InverseAccelRow> {
        speeds
            .iter()
            .map(|&v| {
                let accel: Vec<Option<f64>> = (0..self.transmission.gears())
                    .map(|g| self.acceleration_in_gear(g, v, road))
                    .collect();
                let inverse = accel.iter().map(|a| a.and_then(positive_inverse)).collect();
                let best = self.best_acceleration(v, road);
                InverseAccelRow {
                    speed: v,
                    accel,
                    inverse,
                    best_gear: best.map(|b| b.0),
                    best_accel: best.map(|b| b.1),
                    best_inverse: best.and_then(|b| positive_inverse(b.1)),
                }
            })
            .collect()
    }

    /// Time and distance from `from` to `to` (m/s) by the 1/a method over the
    /// best-gear envelope: `t = ∫ dv / a_env`, `s = ∫ v dv / a_env`, no shift
    /// time. `None` if the envelope is not positive somewhere on the way or
    /// the speeds are not `0 ≤ from ≤ to`.
    pub fn inverse_accel_integral(&self, road: &Road, from: f64, to: f64) -> Option<Elapsed> {
        if !(from >= 0.0 && to >= from && to.is_finite()) {
            return None;
        }
        // Split at every speed where a gear starts or stops running (the
        // envelope may jump there) and at the corners of the torque curves,
        // so each panel holds a smooth piece but for the gear crossovers
        // (corners of the envelope, second-order errors only).
        let mut cuts = vec![from, to];
        for g in 0..self.transmission.gears() {
            let (lo, hi) = self.gear_speed_range(g);
            cuts.extend([lo, hi]);
            cuts.extend(self.breakpoints(g));
        }
        cuts.retain(|c| c.is_finite() && *c >= from && *c <= to);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let (mut time, mut distance) = (0.0, 0.0);
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let panels = ((PANELS as f64 * (b - a) / (to - from)).ceil() as usize).max(1);
            let dv = (b - a) / panels as f64;
            for k in 0..panels {
                let mid = a + (k as f64 + 0.5) * dv;
                for &(node, weight) in &GAUSS_LEGENDRE_5 {
                    let v = mid + 0.5 * dv * node;
                    let inv = positive_inverse(self.best_acceleration(v, road)?.1)?;
                    time += 0.5 * dv * weight * inv;
                    distance += 0.5 * dv * weight * v * inv;
                }
            }
        }
        Some(Elapsed { time, distance })
    }
}
