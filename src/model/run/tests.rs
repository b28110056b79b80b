//! The engine's rules, each checked on both models (docs/model.md §11, §12).

use super::*;
use crate::model::fixtures::generic_car;
use crate::model::slip::SlipOptions;

fn qs(v: &Vehicle, road: &Road, o: &AccelOptions) -> AccelRun {
    v.accelerate(road, o).expect("the quasi-static run starts")
}

fn slip(v: &Vehicle, road: &Road, o: &AccelOptions) -> SlipRun {
    v.accelerate_slip(road, o, &SlipOptions::default())
        .expect("the slip run starts")
}

use crate::model::accel::AccelRun;
use crate::model::slip::SlipRun;

/// The drive-phase samples of a run as `(time, speed, accel)`.
fn drive_rows<M: Dynamics>(r: &Trajectory<M>) -> Vec<(f64, f64, f64)> {
    r.samples
        .iter()
        .map(|s| s.base())
        .filter(|b| b.phase != Phase::Shift)
        .map(|b| (b.time, b.speed, b.accel))
        .collect()
}

#[test]
fn both_models_engage_the_first_higher_gear_that_runs_after_a_long_downhill_shift() {
    // A 15 s shift on a 15 % downhill: the car leaves 1st at its rev limit
    // (15.7 m/s) and gains about (W sin θ − F_r − F_a)/(γ m) ≈ 1 m/s² · 15 s
    // while coasting, past 2nd's 26.0 m/s (93.7 km/h) rev limit: both runs
    // go on in 3rd, neither ends "stalled".
    let mut car = generic_car();
    car.transmission.shift_time = 15.0;
    let road = Road::level(1.0).with_grade(-0.15);
    let o = AccelOptions {
        to: Some(120.0 / 3.6),
        ..AccelOptions::default()
    };
    let a = qs(&car, &road, &o);
    let b = slip(&car, &road, &o);
    for (name, outcome, shifts) in [
        ("quasi-static", a.outcome, &a.shifts),
        ("slip", b.outcome, &b.shifts),
    ] {
        assert_eq!(outcome, Outcome::ReachedSpeed, "{name}");
        let first = shifts[0];
        assert_eq!(
            (first.from_gear, first.to_gear),
            (0, 2),
            "{name}: {shifts:?}"
        );
        assert_eq!(first.reason, ShiftReason::RevLimit, "{name}");
    }
    // The engine is in gear 3 (index 2) right after the shift in both.
    for gear_after in [
        a.samples
            .iter()
            .find(|s| s.time > 15.0 && s.phase == Phase::Drive)
            .map(|s| s.gear),
        b.samples
            .iter()
            .find(|s| s.base.time > 15.0 && s.base.phase == Phase::Drive)
            .map(|s| s.base.gear),
    ] {
        assert_eq!(gear_after, Some(2));
    }
}

#[test]
fn both_models_stall_at_rest_and_never_report_a_negative_speed() {
    // On 30 % the coasting car loses W (f cos θ + sin θ) / (γ m) ≈ 2.8 m/s²,
    // more than the speed of the first shift in a 15 s shift: both runs stop
    // during the shift. The vehicle does not roll back: the last speed is
    // exactly 0 and no state in between is below it.
    let mut car = generic_car();
    car.transmission.shift_time = 15.0;
    let road = Road::level(1.0).with_grade(0.30);
    let o = AccelOptions::default();
    let a = qs(&car, &road, &o);
    let b = slip(&car, &road, &o);
    for (name, outcome, end, duration, shifts) in [
        (
            "quasi-static",
            a.outcome,
            a.end().speed,
            a.duration(),
            &a.shifts,
        ),
        (
            "slip",
            b.outcome,
            b.end().base.speed,
            b.duration(),
            &b.shifts,
        ),
    ] {
        assert_eq!(outcome, Outcome::Stalled, "{name}");
        assert_eq!(end, 0.0, "{name}");
        // Stopped inside the first shift.
        assert_eq!(shifts.len(), 1, "{name}");
        assert!(duration < shifts[0].time + 15.0, "{name}: {duration}");
    }
    for k in 0..=2000 {
        let t = a.duration() * k as f64 / 2000.0;
        assert!(
            a.at_time(t).is_some_and(|s| s.speed >= 0.0),
            "quasi-static at {t}"
        );
        let t = b.duration() * k as f64 / 2000.0;
        assert!(
            b.at_time(t).is_some_and(|s| s.base.speed >= 0.0),
            "slip at {t}"
        );
    }
    assert!(a.samples.iter().all(|s| s.speed >= 0.0));
    assert!(b.samples.iter().all(|s| s.base.speed >= 0.0));
}

#[test]
fn both_models_take_max_accel_from_their_samples_by_one_rule() {
    // One rule: the best sample outside shifts, no refinement between
    // samples. For the generic car it is the launch from rest, by hand
    // (docs/model.md §11): (5766.8 N − 164.8 N) / (1.4435 · 1400 kg) =
    // 2.772 m/s²; a ten times finer step finds no higher acceleration.
    let car = generic_car();
    let road = Road::level(1.0);
    let o = AccelOptions {
        distance_limit: Some(100.0),
        ..AccelOptions::default()
    };
    let a = qs(&car, &road, &o);
    let b = slip(&car, &road, &o);
    let best =
        |rows: Vec<(f64, f64, f64)>| rows.iter().map(|r| r.2).fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(a.max_accel, best(drive_rows(&a)));
    assert_eq!(b.max_accel, best(drive_rows(&b)));
    assert!((a.max_accel - 2.772).abs() < 1e-3, "{}", a.max_accel);
    assert_eq!(a.max_accel, a.start().accel);
    let fine = qs(
        &car,
        &road,
        &AccelOptions {
            dt: o.dt / 10.0,
            ..o
        },
    );
    assert!((fine.max_accel - a.max_accel).abs() <= 1e-12 * a.max_accel);
}
