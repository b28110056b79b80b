//! The core work of each command, without process start or I/O.
//! `cargo bench --bench core`

use divan::{black_box, Bencher};
use vperf::model::fixtures::generic_car;
use vperf::model::Road;
use vperf::units::UnitSystem;

fn main() {
    divan::main();
}

#[divan::bench]
fn topspeed_all_gears(b: Bencher) {
    let v = generic_car();
    let road = Road::level(1.0);
    b.bench(|| black_box(&v).top_speeds(black_box(&road)));
}

#[divan::bench]
fn traction_table(b: Bencher) {
    let v = generic_car();
    let road = Road::level(1.0);
    b.bench(|| {
        vperf::cmd::traction::build(
            black_box(&v),
            &road,
            &[0.0, 0.05, 0.12],
            1.0,
            UnitSystem::Si,
        )
    });
}

/// The traction table written as CSV (the exporter alone, to a sink).
#[divan::bench]
fn traction_csv(b: Bencher) {
    let v = generic_car();
    let road = Road::level(1.0);
    let result =
        vperf::cmd::traction::build(&v, &road, &[0.0, 0.05, 0.12], 1.0, UnitSystem::Si).unwrap();
    b.bench(|| {
        vperf::output::table::write_csv(black_box(&result), UnitSystem::Si, std::io::sink())
    });
}

#[divan::bench]
fn grade_table(b: Bencher) {
    let v = generic_car();
    let road = Road::level(1.0);
    b.bench(|| vperf::cmd::grade::build(black_box(&v), &road, 1.0, UnitSystem::Si));
}

#[divan::bench]
fn accel_to_top_speed(b: Bencher) {
    let v = generic_car();
    let road = Road::level(1.0);
    let opts = vperf::model::accel::AccelOptions::default();
    b.bench(|| black_box(&v).accelerate(black_box(&road), &opts));
}

#[divan::bench]
fn accel_report(b: Bencher) {
    let v = generic_car();
    let road = Road::level(1.0);
    let plan = vperf::cmd::accel::Plan::new(UnitSystem::Si);
    b.bench(|| vperf::cmd::accel::build(black_box(&v), &road, &plan, UnitSystem::Si));
}

/// The accel time series written as CSV and as JSON (the exporters alone,
/// to a sink).
#[divan::bench(args = ["csv", "json"])]
fn accel_output(b: Bencher, format: &str) {
    let v = generic_car();
    let road = Road::level(1.0);
    let plan = vperf::cmd::accel::Plan::new(UnitSystem::Si);
    let result = vperf::cmd::accel::build(&v, &road, &plan, UnitSystem::Si).unwrap();
    let u = UnitSystem::Si;
    b.bench(|| match format {
        "csv" => vperf::output::table::write_csv(black_box(&result), u, std::io::sink()),
        _ => vperf::output::table::write_json(black_box(&result), u, std::io::sink()),
    });
}
