//! Dynamic axle loads of the two-axle rigid body (docs/model.md §4).

use super::road::Road;
use super::vehicle::Vehicle;

/// Normal loads on the front and rear axle, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleLoads {
    /// Front axle load, N.
    pub front: f64,
    /// Rear axle load, N.
    pub rear: f64,
}

impl Vehicle {
    /// Axle loads with drag `f_aero` (N, acting at `aero_height`) and vehicle
    /// acceleration `a` (m/s², positive forward), moments about the contact
    /// patches:
    /// `W_f = (W (l_r cos θ − h sin θ) − F_a h_a − m a h) / L`,
    /// `W_r = (W (l_f cos θ + h sin θ) + F_a h_a + m a h) / L`.
    /// Load transfer uses the translational mass `m`.
    pub fn axle_loads(&self, road: &Road, f_aero: f64, a: f64) -> AxleLoads {
        let b = &self.body;
        let (s, c) = road.sin_cos();
        let w = self.weight();
        let (h, ha, l) = (b.cg_height, b.aero_height, b.wheelbase);
        let pitch = f_aero * ha + b.mass * a * h;
        AxleLoads {
            front: (w * (b.l_r() * c - h * s) - pitch) / l,
            rear: (w * (b.l_f() * c + h * s) + pitch) / l,
        }
    }
}
