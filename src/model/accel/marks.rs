//! The crossing of a speed or distance mark, as a run reports it
//! ([`super::AccelRun::time_to_speed`], [`super::AccelRun::time_to_distance`]).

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
