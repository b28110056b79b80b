//! The core work of each command through the library's public API, without
//! process start or output: reading a vehicle file and the model's answers.
//! Whole invocations, output included, are in `benches/process.rs`.
//! `cargo bench --bench core`

use divan::{black_box, Bencher};
use vperf::model::accel::AccelOptions;
use vperf::model::braking::BrakeOptions;
use vperf::model::slip::SlipOptions;
use vperf::model::{Road, Vehicle};

fn main() {
    divan::main();
}

/// A bundled example, read as `vperf` reads it.
fn example(name: &str) -> Vehicle {
    let ex = vperf::examples::find(name).expect("bundled example");
    vperf::vehicle::parse(ex.text, name, None, &[]).expect("valid example")
}

const VEHICLES: [&str; 2] = ["generic-car", "truck-40t"];

/// Reading and checking the vehicle file: the work of `vperf check`.
#[divan::bench(args = VEHICLES)]
fn parse(b: Bencher, name: &str) {
    let text = vperf::examples::find(name).expect("bundled example").text;
    b.bench(|| vperf::vehicle::parse(black_box(text), name, None, &[]));
}

#[divan::bench(args = VEHICLES)]
fn topspeed_all_gears(b: Bencher, name: &str) {
    let v = example(name);
    let road = Road::level(1.0);
    b.bench(|| black_box(&v).top_speeds(black_box(&road)));
}

/// The tractive-force diagram's numbers on a 1 km/h grid: engine force per
/// gear, adhesion limit and resistance at each speed.
#[divan::bench(args = VEHICLES)]
fn traction_grid(b: Bencher, name: &str) {
    let v = example(name);
    let road = Road::level(1.0);
    let gears = v.transmission.gears();
    let end = v.gear_speed_range(gears - 1).1;
    b.bench(|| {
        let mut sum = 0.0;
        let mut speed = 0.0;
        while speed <= end {
            for g in 0..gears {
                sum += v.engine_force(g, speed).unwrap_or(0.0);
            }
            sum += v.adhesion_limit(speed, &road) + v.resistance(speed, &road).total();
            speed += 1.0 / 3.6;
        }
        black_box(sum)
    });
}

/// Gradeability: the steepest grade of each gear and the start grade.
#[divan::bench(args = VEHICLES)]
fn grade_all_gears(b: Bencher, name: &str) {
    let v = example(name);
    let road = Road::level(1.0);
    b.bench(|| {
        let gears: Vec<_> = (0..v.transmission.gears())
            .map(|g| v.max_gradeability_in_gear(g, &road))
            .collect();
        (gears, v.start_gradeability(&road))
    });
}

#[divan::bench(args = VEHICLES)]
fn accel_to_top_speed(b: Bencher, name: &str) {
    let v = example(name);
    let road = Road::level(1.0);
    let opts = AccelOptions::default();
    b.bench(|| black_box(&v).accelerate(black_box(&road), &opts));
}

/// The tyre-slip run over 100 m (the golden `accel-slip` case).
#[divan::bench(args = VEHICLES, sample_count = 20)]
fn accel_slip_100m(b: Bencher, name: &str) {
    let v = example(name);
    let road = Road::level(1.0);
    let opts = AccelOptions {
        distance_limit: Some(100.0),
        ..AccelOptions::default()
    };
    let slip = SlipOptions::default();
    b.bench(|| black_box(&v).accelerate_slip(black_box(&road), &opts, &slip));
}

/// A stop from 100 km/h with the lock-up analysis.
#[divan::bench(args = VEHICLES)]
fn brake_from_100(b: Bencher, name: &str) {
    let v = example(name);
    let road = Road::level(0.9);
    let opts = BrakeOptions {
        from: 100.0 / 3.6,
        ..BrakeOptions::default()
    };
    b.bench(|| black_box(&v).brake(black_box(&road), &opts));
}
