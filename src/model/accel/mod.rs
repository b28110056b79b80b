//! The full-throttle acceleration run (SPEC §3 `accel`, §4.6).
//!
//! One governing equation, as in the course notes:
//! `γ m a = min(F_e, F_max) − F_a − F_r − F_g`, with γ the mass factor of the
//! engaged gear ([`Vehicle::mass_factor`]), `F_e` the engine force,
//! `F_max` the adhesion limit with load transfer ([`Vehicle::adhesion_limit`])
//! and the resistances of [`Vehicle::resistance`].
//!
//! - [`Vehicle::accelerate`] integrates the run in time and returns an
//!   [`AccelRun`]: the internal samples, the [`ShiftEvent`]s, why it ended
//!   ([`Outcome`]) and the highest acceleration.
//! - [`AccelRun::resample`], [`AccelRun::time_to_speed`] and
//!   [`AccelRun::time_to_distance`] give the table at a fixed output interval
//!   and the crossing times of speed and distance marks.
//! - [`Vehicle::inverse_accel_table`] and [`Vehicle::inverse_accel_integral`]
//!   are the graphical 1/a method: the area under `1/a(v)` of the best gear is
//!   the acceleration time.
//!
//! Integration: the classical fourth-order Runge–Kutta method in time with a
//! fixed step `dt`. Everything that changes the right-hand side or ends the
//! run (a shift, the rev limit, the end of the clutch slip, a corner of the
//! torque curve, the adhesion limit starting or stopping to bind, the end
//! speed, distance or time) is an event located inside the step by bisection
//! on the step fraction, each trial being a true RK4 step of that length, so a
//! step never straddles a kink or a discontinuity and the method keeps its
//! order. Time events (a time limit, the end of a shift) shorten the step to
//! land on them exactly.
//!
//! Gears are 0-based indices throughout the core (first gear is 0), as in
//! [`super::performance`]; a display adds one.

use super::adhesion::Limit;
use super::numeric::maximise;
use super::powertrain::{rpm_to_rad_s, MotorMap, PowerUnit};
use super::road::Road;
use super::vehicle::Vehicle;
use std::fmt;

mod inverse;
mod output;
#[cfg(test)]
mod tests;

pub use inverse::{Elapsed, InverseAccelRow};
pub(crate) use output::resample_with;
pub use output::{DistanceMark, SpeedMark};

/// Default integration step, s. RK4 with every kink handled as an event is
/// far inside the SPEC §4.6 convergence requirement at this step (time to
/// 100 km/h changes by less than 1e-6 relative at a ten times finer step; see
/// the tests), and the run stays a few thousand samples long.
pub const DEFAULT_DT: f64 = 0.05;
/// Smallest and largest accepted integration step, s. The lower bound keeps a
/// run that goes to [`MAX_TIME`] to a few million steps.
pub const MIN_DT: f64 = 1e-4;
pub const MAX_DT: f64 = 1.0;
/// The run without an end speed stops when the acceleration falls below this
/// (SPEC §3 `accel`: top speed reached), m/s².
pub const MIN_ACCEL: f64 = 0.01;
/// Guard on the simulated time, s: a run that is still going here ends with
/// [`Outcome::TimeCap`] (also the upper bound of any `time_limit`).
pub const MAX_TIME: f64 = 600.0;
/// Default output interval of the time series, s (SPEC §3 `--every`).
pub const DEFAULT_EVERY: f64 = 0.1;
/// Most rows [`AccelRun::resample`] produces.
pub const MAX_ROWS: usize = 1_000_000;
/// The quarter mile, m.
pub const QUARTER_MILE: f64 = 402.336;
/// SPEC §3 `time_to_distance` marks: 100 m, the quarter mile, 1000 m.
pub const DEFAULT_DISTANCE_MARKS: [f64; 3] = [100.0, QUARTER_MILE, 1000.0];

/// Bisection halvings of the step fraction when locating an event: 2⁻⁶⁰ of a
/// step is below the f64 resolution of the simulated time.
const EVENT_HALVINGS: usize = 60;

/// The state just past the first event inside a step that fired at its
/// end: bisection on the step fraction `f` (each trial a true step of
/// `f h` from the step's start, `step(f)`), `full` when only the full step
/// fires. Shared by the quasi-static and the tyre-slip runs.
pub(crate) fn first_event<S>(step: impl Fn(f64) -> S, fires: impl Fn(&S) -> bool, full: S) -> S {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..EVENT_HALVINGS {
        let mid = 0.5 * (lo + hi);
        if fires(&step(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    if hi == 1.0 {
        full
    } else {
        step(hi)
    }
}

/// Up-shift strategy (SPEC §4.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shift {
    /// Move up as soon as the next gear gives a higher acceleration, or at
    /// the rev limit.
    #[default]
    Optimal,
    /// Move up at the rev limit only.
    Redline,
}

impl Shift {
    pub fn name(&self) -> &'static str {
        match self {
            Shift::Optimal => "optimal",
            Shift::Redline => "redline",
        }
    }
    /// The strategy of a name (case-insensitive), as `--shift` spells it.
    pub fn from_name(name: &str) -> Option<Shift> {
        [Shift::Optimal, Shift::Redline]
            .into_iter()
            .find(|s| s.name().eq_ignore_ascii_case(name))
    }
}

/// What to run. SI units: m/s, m, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelOptions {
    /// Start speed, m/s (default 0).
    pub from: f64,
    /// End speed, m/s; `None` runs to the top speed (acceleration below
    /// [`MIN_ACCEL`]) or the rev limit of the last usable gear.
    pub to: Option<f64>,
    /// End after this time, s (the run never goes past [`MAX_TIME`]).
    pub time_limit: Option<f64>,
    /// End after this distance, m.
    pub distance_limit: Option<f64>,
    pub shift: Shift,
    /// Hold this gear (0-based) for the whole run, no shifts (elasticity
    /// runs such as 80–120 km/h in 4th).
    pub hold_gear: Option<usize>,
    /// Integration step, s, in [[`MIN_DT`], [`MAX_DT`]].
    pub dt: f64,
}

impl Default for AccelOptions {
    fn default() -> Self {
        AccelOptions {
            from: 0.0,
            to: None,
            time_limit: None,
            distance_limit: None,
            shift: Shift::Optimal,
            hold_gear: None,
            dt: DEFAULT_DT,
        }
    }
}

impl AccelOptions {
    pub(crate) fn validate(&self) -> Result<(), AccelError> {
        let bad = |name, value, expected| {
            Err(AccelError::InvalidOption {
                name,
                value,
                expected,
            })
        };
        if !(self.from.is_finite() && self.from >= 0.0) {
            return bad("from", self.from, "a finite speed of 0 or more");
        }
        if let Some(to) = self.to {
            if !(to.is_finite() && to > self.from) {
                return bad("to", to, "a finite speed above the start speed");
            }
        }
        if let Some(t) = self.time_limit {
            if !(t.is_finite() && t > 0.0) {
                return bad("time_limit", t, "a finite time above 0");
            }
        }
        if let Some(d) = self.distance_limit {
            if !(d.is_finite() && d > 0.0) {
                return bad("distance_limit", d, "a finite distance above 0");
            }
        }
        if !(self.dt >= MIN_DT && self.dt <= MAX_DT) {
            return bad("dt", self.dt, "a step between 1e-4 s and 1 s");
        }
        Ok(())
    }
}

/// What the driveline is doing at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// First gear, the clutch slipping with the engine at its launch speed.
    Launch,
    /// In gear, full throttle.
    Drive,
    /// Changing gear: no tractive force, the vehicle coasts.
    Shift,
}

impl Phase {
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Launch => "launch",
            Phase::Drive => "drive",
            Phase::Shift => "shift",
        }
    }
}

/// The state of the run at one instant. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelSample {
    /// s
    pub time: f64,
    /// m/s
    pub speed: f64,
    /// m
    pub distance: f64,
    /// Engaged gear, 0-based; during a shift the gear being engaged.
    pub gear: usize,
    pub phase: Phase,
    /// Engine speed, rpm: the launch speed while the clutch slips; during a
    /// shift the speed the engaging gear imposes.
    pub engine_rpm: f64,
    /// m/s²
    pub accel: f64,
    /// Tractive force reaching the road, `min(F_e, F_max)`, N (0 in a shift).
    pub traction: f64,
    /// `F_a + F_r + F_g`, N.
    pub resistance: f64,
    /// Which limit binds the traction; `None` during a shift.
    pub limited_by: Option<Limit>,
}

/// Why a gear change happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShiftReason {
    /// The next gear gives a higher acceleration.
    Optimal,
    /// The engine reached its rev limit.
    RevLimit,
}

impl ShiftReason {
    pub fn name(&self) -> &'static str {
        match self {
            ShiftReason::Optimal => "optimal",
            ShiftReason::RevLimit => "rev_limit",
        }
    }
}

/// One up-shift, at the instant it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShiftEvent {
    /// 0-based.
    pub from_gear: usize,
    /// 0-based.
    pub to_gear: usize,
    /// m/s
    pub speed: f64,
    /// s
    pub time: f64,
    /// Engine speed in the gear being left, rpm.
    pub engine_rpm: f64,
    pub reason: ShiftReason,
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The end speed `to` was reached.
    ReachedSpeed,
    /// The acceleration fell below [`MIN_ACCEL`]: top speed (in the gear the
    /// strategy left the vehicle in).
    TopSpeed,
    /// The rev limit of the last usable gear (top gear, the held gear, or a
    /// gear whose next one cannot run at that speed).
    RevLimit,
    /// The `time_limit` was reached.
    TimeLimit,
    /// The `distance_limit` was reached.
    DistanceLimit,
    /// The guard on simulated time ([`MAX_TIME`]) or on the number of steps.
    TimeCap,
    /// The vehicle stopped while coasting through a shift, or the engaged
    /// gear cannot run at the speed the shift ended at.
    Stalled,
}

impl Outcome {
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::ReachedSpeed => "reached_speed",
            Outcome::TopSpeed => "top_speed",
            Outcome::RevLimit => "rev_limit",
            Outcome::TimeLimit => "time_limit",
            Outcome::DistanceLimit => "distance_limit",
            Outcome::TimeCap => "time_cap",
            Outcome::Stalled => "stalled",
        }
    }
}

/// Why a run could not start.
#[derive(Debug, Clone, PartialEq)]
pub enum AccelError {
    /// An option is out of range.
    InvalidOption {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// `hold_gear` names a gear the transmission does not have.
    NoSuchGear { gear: usize, gears: usize },
    /// The held gear's engine speed at the start speed is outside its range.
    HeldGearOutOfRange {
        gear: usize,
        speed: f64,
        engine_rpm: f64,
    },
    /// No gear can run at the start speed.
    NoGear { speed: f64 },
    /// From rest, the launch cannot overcome the resistance on this road.
    CannotMoveOff { grade: f64 },
    /// At the start speed the acceleration is already below [`MIN_ACCEL`].
    NoAcceleration { speed: f64, gear: usize },
    /// The vehicle data give no finite acceleration (e.g. zero mass).
    InvalidVehicle,
    /// The state became NaN or infinite during the run (extreme drag,
    /// rolling resistance or wind).
    NonFinite { time: f64 },
}

impl fmt::Display for AccelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kmh = |v: f64| v * 3.6;
        match *self {
            AccelError::InvalidOption { name, value, expected } => {
                write!(f, "acceleration option `{name}` is {value}; expected {expected}")
            }
            AccelError::NoSuchGear { gear, gears } => {
                write!(f, "gear {} does not exist: the transmission has {gears} gears", gear + 1)
            }
            AccelError::HeldGearOutOfRange { gear, speed, engine_rpm } => write!(
                f,
                "gear {} cannot run at the start speed {:.1} km/h: the engine would turn {engine_rpm:.0} rpm, \
                 outside its usable range",
                gear + 1,
                kmh(speed)
            ),
            AccelError::NoGear { speed } => {
                write!(f, "no gear can run at the start speed {:.1} km/h", kmh(speed))
            }
            AccelError::CannotMoveOff { grade } => write!(
                f,
                "the vehicle cannot move off from rest on a {:.1} % grade on this surface",
                grade * 100.0
            ),
            AccelError::NoAcceleration { speed, gear } => write!(
                f,
                "the vehicle cannot accelerate from {:.1} km/h in gear {} (at or above its top speed on this road)",
                kmh(speed),
                gear + 1
            ),
            AccelError::InvalidVehicle => {
                write!(f, "the vehicle and road give no finite acceleration (check mass, tyre radius, drag and wind for extreme values)")
            }
            AccelError::NonFinite { time } => write!(
                f,
                "the motion became non-finite at t = {time:.3} s (check the drag, rolling resistance and wind for extreme values)"
            ),
        }
    }
}

impl std::error::Error for AccelError {}

/// A finished run: the internal samples in time order, the shifts, why it
/// ended, and the highest acceleration. At a shift two samples share the
/// same time, the one before and the one after the change; elsewhere the
/// state between samples is smooth.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelRun {
    /// Never empty; the first is the start, the last the end.
    pub samples: Vec<AccelSample>,
    pub shifts: Vec<ShiftEvent>,
    pub outcome: Outcome,
    /// Highest acceleration of the run, m/s².
    pub max_accel: f64,
    /// The model, for the exact quantities at resampled states.
    vehicle: Vehicle,
    road: Road,
}

/// Forces and engine speed of one gear at one speed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GearState {
    pub(crate) phase: Phase,
    pub(crate) rpm: f64,
    pub(crate) traction: f64,
    pub(crate) limit: Limit,
    pub(crate) resistance: f64,
    pub(crate) accel: f64,
}

/// What the driveline does over one integration interval.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Drive(usize),
    /// Coasting into gear `to` until time `until`.
    Shift {
        to: usize,
        until: f64,
    },
}

impl Mode {
    fn gear(&self) -> usize {
        match *self {
            Mode::Drive(g) | Mode::Shift { to: g, .. } => g,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    t: f64,
    x: f64,
    v: f64,
}

/// What happens at a state.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Action {
    End(Outcome),
    Shift { to: usize, reason: ShiftReason },
    Engage(usize),
}

impl Vehicle {
    /// Speed at which first gear's engine speed reaches the launch speed,
    /// m/s; below it the clutch slips. `None` for a motor (no clutch).
    pub(crate) fn slip_end_speed(&self) -> Option<f64> {
        match &self.power {
            PowerUnit::Engine(e) => Some(self.speed_at_rpm(0, e.launch_speed)),
            PowerUnit::Motor(_) => None,
        }
    }

    /// Whether `gear` can drive at `v`: its engine speed inside the usable
    /// range, or, for an engine's first gear, the clutch slipping below it.
    pub(crate) fn gear_runs(&self, gear: usize, v: f64) -> bool {
        if gear >= self.transmission.gears() || v.is_nan() || v < 0.0 {
            return false;
        }
        let (lo, hi) = self.gear_speed_range(gear);
        let lo = if gear == 0 && !self.power.is_motor() {
            0.0
        } else {
            lo
        };
        v >= lo && v <= hi
    }

    /// Forces in `gear` at `v`. Outside the gear's range the torque is held
    /// at the range's end (a continuous extension for the integrator's
    /// intermediate stages; events stop the run at the range's end).
    pub(crate) fn gear_state(&self, gear: usize, v: f64, road: &Road) -> GearState {
        let (phase, rpm, torque) = match (&self.power, self.slip_end_speed()) {
            // SPEC §4.6: the clutch slips with the engine at its launch speed
            // until first gear's engine speed reaches it.
            (PowerUnit::Engine(e), Some(v_slip)) if gear == 0 && v < v_slip => {
                (Phase::Launch, e.launch_speed, self.power.launch_torque())
            }
            _ => {
                let rpm = self
                    .rpm_at_speed(gear, v)
                    .max(self.power.min_speed())
                    .min(self.power.max_speed());
                (Phase::Drive, rpm, self.power.torque(rpm).unwrap_or(0.0))
            }
        };
        let fe = self.wheel_force_from_torque(gear, torque);
        let fmax = self.adhesion_limit(v, road);
        let (traction, limit) = if fe <= fmax {
            (fe, Limit::Engine)
        } else {
            (fmax, Limit::Adhesion)
        };
        let resistance = self.resistance(v, road).total();
        let accel = (traction - resistance) / (self.mass_factor(gear) * self.body.mass);
        GearState {
            phase,
            rpm,
            traction,
            limit,
            resistance,
            accel,
        }
    }

    /// Coasting during a shift into `gear`: no tractive force. The mass
    /// factor is the engaging gear's (the engine is declutched, and the new
    /// gear's factor carries the smaller engine term).
    fn coast_state(&self, gear: usize, v: f64, road: &Road) -> GearState {
        let resistance = self.resistance(v, road).total();
        GearState {
            phase: Phase::Shift,
            rpm: self.rpm_at_speed(gear, v),
            traction: 0.0,
            limit: Limit::Engine,
            resistance,
            accel: -resistance / (self.mass_factor(gear) * self.body.mass),
        }
    }

    fn mode_state(&self, mode: Mode, v: f64, road: &Road) -> GearState {
        match mode {
            Mode::Drive(g) => self.gear_state(g, v, road),
            Mode::Shift { to, .. } => self.coast_state(to, v, road),
        }
    }

    fn sample_at(&self, mode: Mode, s: &State, road: &Road) -> AccelSample {
        let gs = self.mode_state(mode, s.v, road);
        AccelSample {
            time: s.t,
            speed: s.v,
            distance: s.x,
            gear: mode.gear(),
            phase: gs.phase,
            engine_rpm: gs.rpm,
            accel: gs.accel,
            traction: gs.traction,
            resistance: gs.resistance,
            limited_by: if gs.phase == Phase::Shift {
                None
            } else {
                Some(gs.limit)
            },
        }
    }

    /// Speeds in `gear` where the right-hand side has a corner: the torque
    /// curve's points, a motor's base speed, the end of the clutch slip.
    fn breakpoints(&self, gear: usize) -> Vec<f64> {
        let mut rpm: Vec<f64> = match &self.power {
            PowerUnit::Engine(e) => {
                let mut r = e.curve.rpm.clone();
                if gear == 0 {
                    r.push(e.launch_speed);
                }
                r
            }
            PowerUnit::Motor(m) => match &m.map {
                MotorMap::TorquePower {
                    peak_torque,
                    peak_power,
                } if *peak_torque > 0.0 => {
                    vec![peak_power / peak_torque / rpm_to_rad_s(1.0)]
                }
                MotorMap::TorquePower { .. } => Vec::new(),
                MotorMap::Curve(c) => c.rpm.clone(),
            },
        };
        rpm.retain(|n| n.is_finite());
        rpm.into_iter()
            .map(|n| self.speed_at_rpm(gear, n))
            .collect()
    }

    /// The gear a run starts in (0-based): the held gear if it can run at
    /// `opts.from`, else the gear of highest acceleration there; an error
    /// when none can run, or the vehicle cannot accelerate at the start.
    /// Shared by the quasi-static and the tyre-slip runs.
    pub(crate) fn starting_gear(
        &self,
        road: &Road,
        opts: &AccelOptions,
    ) -> Result<usize, AccelError> {
        let gears = self.transmission.gears();
        let v0 = opts.from;
        let g0 = match opts.hold_gear {
            Some(g) if g >= gears => return Err(AccelError::NoSuchGear { gear: g, gears }),
            Some(g) if !self.gear_runs(g, v0) => {
                return Err(AccelError::HeldGearOutOfRange {
                    gear: g,
                    speed: v0,
                    engine_rpm: self.rpm_at_speed(g, v0),
                })
            }
            Some(g) => g,
            None => {
                self.best_acceleration(v0, road)
                    .ok_or(AccelError::NoGear { speed: v0 })?
                    .0
            }
        };
        let a0 = self.gear_state(g0, v0, road).accel;
        if !(a0.is_finite() && self.tyres.rolling_radius > 0.0 && self.body.mass > 0.0) {
            return Err(AccelError::InvalidVehicle);
        }
        if a0 < MIN_ACCEL {
            return Err(if v0 == 0.0 {
                AccelError::CannotMoveOff { grade: road.grade }
            } else {
                AccelError::NoAcceleration {
                    speed: v0,
                    gear: g0,
                }
            });
        }
        Ok(g0)
    }

    /// Full-throttle run on `road` (SPEC §3 `accel`, §4.6). Starts at
    /// `opts.from` in the held gear or in the gear of highest acceleration
    /// at that speed (from rest: an engine's first gear with the clutch
    /// slipping; a motor from 0 rpm), shifts up by `opts.shift` (no shifts
    /// with a held gear), and ends as [`Outcome`] says.
    pub fn accelerate(&self, road: &Road, opts: &AccelOptions) -> Result<AccelRun, AccelError> {
        opts.validate()?;
        let g0 = self.starting_gear(road, opts)?;
        let gears = self.transmission.gears();
        let sim = Sim {
            vehicle: self,
            road,
            opts,
            shift_time: if self.transmission.shift_time > 0.0 {
                self.transmission.shift_time
            } else {
                0.0
            },
            breakpoints: (0..gears).map(|g| self.breakpoints(g)).collect(),
        };
        let run = sim.run(g0);
        // A run whose numbers overflow is an error, never NaN in a table.
        if let Some(bad) = run
            .samples
            .iter()
            .find(|s| !(s.speed.is_finite() && s.distance.is_finite() && s.accel.is_finite()))
        {
            return Err(AccelError::NonFinite { time: bad.time });
        }
        Ok(run)
    }
}

/// One run in progress.
struct Sim<'a> {
    vehicle: &'a Vehicle,
    road: &'a Road,
    opts: &'a AccelOptions,
    shift_time: f64,
    breakpoints: Vec<Vec<f64>>,
}

impl Sim<'_> {
    fn accel(&self, mode: Mode, v: f64) -> f64 {
        self.vehicle.mode_state(mode, v, self.road).accel
    }

    /// One classical RK4 step of length `h` of `x' = v`, `v' = a(v)`.
    fn rk4(&self, mode: Mode, s: &State, h: f64) -> State {
        let k1 = self.accel(mode, s.v);
        let v2 = s.v + 0.5 * h * k1;
        let k2 = self.accel(mode, v2);
        let v3 = s.v + 0.5 * h * k2;
        let k3 = self.accel(mode, v3);
        let v4 = s.v + h * k3;
        let k4 = self.accel(mode, v4);
        State {
            t: s.t + h,
            x: s.x + h / 6.0 * (s.v + 2.0 * v2 + 2.0 * v3 + v4),
            v: s.v + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4),
        }
    }

    /// Which smooth piece of the right-hand side a state is on: how many
    /// corners of the gear lie below its speed, and whether adhesion binds.
    fn side(&self, mode: Mode, s: &State) -> (usize, bool) {
        match mode {
            Mode::Drive(g) => {
                let below = self.breakpoints[g].iter().filter(|&&b| b < s.v).count();
                (
                    below,
                    self.vehicle.gear_state(g, s.v, self.road).limit == Limit::Adhesion,
                )
            }
            Mode::Shift { .. } => (0, false),
        }
    }

    /// The event that fires at state `s`, if any, highest priority first.
    fn condition(&self, mode: Mode, s: &State) -> Option<Action> {
        let o = self.opts;
        let veh = self.vehicle;
        if o.to.is_some_and(|to| s.v >= to) {
            return Some(Action::End(Outcome::ReachedSpeed));
        }
        if o.distance_limit.is_some_and(|d| s.x >= d) {
            return Some(Action::End(Outcome::DistanceLimit));
        }
        if o.time_limit.is_some_and(|t| s.t >= t) {
            return Some(Action::End(Outcome::TimeLimit));
        }
        if s.t >= MAX_TIME {
            return Some(Action::End(Outcome::TimeCap));
        }
        match mode {
            Mode::Shift { to, until } => {
                if s.v <= 0.0 {
                    Some(Action::End(Outcome::Stalled))
                } else if s.t >= until {
                    Some(Action::Engage(to))
                } else {
                    None
                }
            }
            Mode::Drive(g) => {
                let next = g + 1;
                let may_shift = o.hold_gear.is_none() && veh.gear_runs(next, s.v);
                if s.v >= veh.gear_speed_range(g).1 {
                    return Some(if may_shift {
                        Action::Shift {
                            to: next,
                            reason: ShiftReason::RevLimit,
                        }
                    } else {
                        Action::End(Outcome::RevLimit)
                    });
                }
                let here = veh.gear_state(g, s.v, self.road).accel;
                if may_shift
                    && o.shift == Shift::Optimal
                    && veh.gear_state(next, s.v, self.road).accel > here
                {
                    return Some(Action::Shift {
                        to: next,
                        reason: ShiftReason::Optimal,
                    });
                }
                if here < MIN_ACCEL {
                    return Some(Action::End(Outcome::TopSpeed));
                }
                None
            }
        }
    }

    /// Advance from `s0` by at most `h`, stopping at the first event inside
    /// the step. `land` is the exact time the full step is meant to reach.
    fn advance(&self, mode: Mode, s0: &State, h: f64, land: Option<f64>) -> State {
        let side0 = self.side(mode, s0);
        let fires = |s: &State| self.condition(mode, s).is_some() || self.side(mode, s) != side0;
        let full = self.rk4(mode, s0, h);
        let landed = State {
            t: land.unwrap_or(full.t),
            ..full
        };
        if !fires(&full) {
            return landed;
        }
        // The smallest step fraction at which an event has fired; the state
        // returned is just past the event, so the event's condition holds
        // there and the next step starts on the new smooth piece.
        first_event(|f| self.rk4(mode, s0, f * h), fires, landed)
    }

    fn run(&self, g0: usize) -> AccelRun {
        let veh = self.vehicle;
        let dt = self.opts.dt;
        let mut mode = Mode::Drive(g0);
        let mut s = State {
            t: 0.0,
            x: 0.0,
            v: self.opts.from,
        };
        let mut samples = vec![veh.sample_at(mode, &s, self.road)];
        let mut shifts = Vec::new();
        // Every step advances time or changes mode (up-shifts only, so at
        // most one per gear); this bound is a guard, never the normal end.
        let max_iterations = (MAX_TIME / dt) as usize * 4 + 10_000;
        let mut outcome = Outcome::TimeCap;
        for _ in 0..max_iterations {
            if let Some(action) = self.condition(mode, &s) {
                match action {
                    Action::End(o) => {
                        outcome = o;
                        break;
                    }
                    Action::Shift { to, reason } => {
                        let from = mode.gear();
                        shifts.push(ShiftEvent {
                            from_gear: from,
                            to_gear: to,
                            speed: s.v,
                            time: s.t,
                            engine_rpm: veh.gear_state(from, s.v, self.road).rpm,
                            reason,
                        });
                        mode = if self.shift_time > 0.0 {
                            Mode::Shift {
                                to,
                                until: s.t + self.shift_time,
                            }
                        } else {
                            Mode::Drive(to)
                        };
                    }
                    Action::Engage(to) => {
                        // Coasting downhill through a long shift can carry the
                        // speed past the new gear's rev limit: engage the first
                        // higher gear that runs (up-shifts only, as elsewhere).
                        let Some(g) =
                            (to..veh.transmission.gears()).find(|&g| veh.gear_runs(g, s.v))
                        else {
                            outcome = Outcome::Stalled;
                            break;
                        };
                        if let Some(last) = shifts.last_mut() {
                            last.to_gear = g;
                        }
                        mode = Mode::Drive(g);
                    }
                }
                samples.push(veh.sample_at(mode, &s, self.road));
                continue;
            }
            let mut boundary = MAX_TIME;
            if let Some(t) = self.opts.time_limit {
                boundary = boundary.min(t);
            }
            if let Mode::Shift { until, .. } = mode {
                boundary = boundary.min(until);
            }
            let (h, land) = if boundary - s.t <= dt {
                (boundary - s.t, Some(boundary))
            } else {
                (dt, None)
            };
            s = self.advance(mode, &s, h, land);
            samples.push(veh.sample_at(mode, &s, self.road));
        }
        let max_accel = self.max_accel(&samples);
        AccelRun {
            samples,
            shifts,
            outcome,
            max_accel,
            vehicle: veh.clone(),
            road: *self.road,
        }
    }

    /// Highest acceleration: the best sample, refined between its
    /// neighbours in the same gear (the peak of a torque curve can fall
    /// between samples).
    fn max_accel(&self, samples: &[AccelSample]) -> f64 {
        let drive = |s: &AccelSample| s.phase != Phase::Shift;
        let mut best: Option<usize> = None;
        for (i, s) in samples.iter().enumerate() {
            if drive(s) && best.is_none_or(|b| s.accel > samples[b].accel) {
                best = Some(i);
            }
        }
        let Some(i) = best else {
            return samples.first().map_or(0.0, |s| s.accel);
        };
        let g = samples[i].gear;
        let same = |j: usize| {
            samples
                .get(j)
                .filter(|s| drive(s) && s.gear == g)
                .map(|s| s.speed)
        };
        let lo = i.checked_sub(1).and_then(same).unwrap_or(samples[i].speed);
        let hi = same(i + 1).unwrap_or(samples[i].speed);
        if hi <= lo {
            return samples[i].accel;
        }
        let (_, a) = maximise(
            |v| self.vehicle.gear_state(g, v, self.road).accel,
            lo,
            hi,
            8,
        );
        a.max(samples[i].accel)
    }
}
