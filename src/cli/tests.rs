//! The command line as a whole: each option's value parser reached through
//! clap, and the one-line messages of rejected values.

use super::*;
use crate::units::Amount;

fn parse(args: &[&str]) -> Result<Cli, String> {
    let mut all = vec!["vperf"];
    all.extend_from_slice(args);
    Cli::try_parse_from(all).map_err(|e| one_line(&e).unwrap_or_else(|| e.to_string()))
}

/// The arguments of `vperf ssd ARGS`.
fn ssd(args: &[&str]) -> SsdArgs {
    let mut all = vec!["ssd"];
    all.extend_from_slice(args);
    match parse(&all).unwrap().command {
        Command::Ssd(s) => s,
        _ => unreachable!(),
    }
}

#[test]
fn rejected_values_are_one_sentence_naming_the_option() {
    let e = parse(&["traction", "generic-car", "--step", "-1"]).unwrap_err();
    assert_eq!(
        e,
        "invalid value '-1' for '--step <V>': expected a positive speed step"
    );
    let e = parse(&["traction", "generic-car", "--surface", "lava"]).unwrap_err();
    assert_eq!(
        e,
        "invalid value 'lava' for '--surface <NAME>'; expected one of dry, wet, snow, ice"
    );
    let e = parse(&["traction", "generic-car", "--surface", "wett"]).unwrap_err();
    assert!(e.ends_with("(a similar value exists: 'wet')"), "{e}");
    // Not a value error: clap's own message.
    let e = Cli::try_parse_from(["vperf", "traction", "generic-car", "--nope"]).unwrap_err();
    assert!(one_line(&e).is_none());
}

#[test]
fn speeds_follow_the_unit_system_when_bare() {
    let Command::Brake(b) = parse(&["brake", "generic-car", "--units", "us", "--from", "60"])
        .unwrap()
        .command
    else {
        unreachable!()
    };
    assert_eq!(b.from.amount, Amount::Bare(60.0));
    // 60 mph = 26.8224 m/s; the default --to 0 is 0 in either system
    assert!((b.from.si(UnitSystem::Us) - 26.8224).abs() < 1e-12);
    assert_eq!(b.to.si(UnitSystem::Us), 0.0);
    // the default 100km/h has its unit
    let Command::Brake(b) = parse(&["brake", "generic-car"]).unwrap().command else {
        unreachable!()
    };
    assert!((b.from.si(UnitSystem::Us) - 100.0 / 3.6).abs() < 1e-12);
    assert_eq!(b.reaction_time, 1.0);
    let Command::Brake(b) = parse(&["brake", "generic-car", "--reaction-time", "1500ms"])
        .unwrap()
        .command
    else {
        unreachable!()
    };
    assert_eq!(b.reaction_time, 1.5);
    for bad in [
        &["--from", "0"][..],
        &["--from", "fast"],
        &["--reaction-time", "-1"],
        &["--build-up-time", "-0.1"],
        &["--braking-efficiency", "0"],
        &["--braking-efficiency", "1.2"],
        &["--step", "0"],
    ] {
        let mut a = vec!["brake", "generic-car"];
        a.extend_from_slice(bad);
        let e = parse(&a).unwrap_err();
        assert!(e.contains(&format!("for '{} ", bad[0])), "{e}");
    }
}

#[test]
fn the_road_options() {
    let Command::Topspeed(t) = parse(&[
        "topspeed",
        "generic-car",
        "--units",
        "us",
        "--wind",
        "-10",
        "--grade",
        "2deg",
        "--mu",
        "0.8",
    ])
    .unwrap()
    .command
    else {
        unreachable!()
    };
    let r = &t.common.road;
    // a bare wind with --units us is mph: -10 mph = -4.4704 m/s; tan 2° = 0.0349208
    assert!((r.wind.unwrap().si(UnitSystem::Us) + 4.4704).abs() < 1e-12);
    assert!((r.grade.unwrap().si(UnitSystem::Us) - 0.03492076949174773).abs() < 1e-15);
    assert_eq!(r.mu, Some(0.8));
    for bad in [
        &["--mu", "0"][..],
        &["--mu", "2.5"],
        &["--grade", "90deg"],
        &["--grade", "5kg"],
        &["--wind", "10furlongs"],
        &["--surface", "WET", "--mu", "0.5"],
    ] {
        let mut a = vec!["topspeed", "generic-car"];
        a.extend_from_slice(bad);
        assert!(parse(&a).is_err(), "{bad:?}");
    }
    // surface names are not case-sensitive
    let Command::Topspeed(t) = parse(&["topspeed", "generic-car", "--surface", "WET"])
        .unwrap()
        .command
    else {
        unreachable!()
    };
    assert_eq!(t.common.road.surface, Some(SurfaceName::Wet));
}

#[test]
fn lists_ranges_and_the_old_range_form() {
    let s = ssd(&["--speeds", "20..60:20", "--grades", "-6:6:6"]);
    assert_eq!(
        s.speeds.unwrap().display(UnitSystem::Si),
        vec![20.0, 40.0, 60.0]
    );
    assert_eq!(s.grades.si(UnitSystem::Si), vec![-0.06, 0.0, 0.06]);
    let s = ssd(&["--grades", ""]);
    assert!(s.grades.is_empty());
    for bad in [
        &["ssd", "--speeds", "130:20:10"][..],
        &["ssd", "--speeds", ""],
        &["ssd", "--speeds", "0,50"],
        &["traction", "generic-car", "--grades", ""],
        &["traction", "generic-car", "--grades", "1,,2"],
        &["ssd", "--decel", "0"],
        &["ssd", "--reaction-time", "-2"],
        &["tyre", "--step", "0"],
        &["tyre", "--step", "1.5"],
        &["tyre", "--mf", "1,2,3"],
        &["tyre", "--fit", "data.csv", "--slope", "-5"],
        &["diff", "a.csv", "b.csv", "--rel", "-1"],
        &["diff", "a.csv", "b.csv", "--abs", "nan"],
        &["check", "generic-car", "--set", "body.mass"],
        &["traction", "generic-car", "--plot-size", "10"],
    ] {
        let e = parse(bad).unwrap_err();
        assert!(e.starts_with("invalid value"), "{bad:?}: {e}");
    }
}

#[test]
fn a_bare_ssd_deceleration_is_in_the_table_units() {
    let s = ssd(&["--units", "us", "--decel", "11.2"]);
    assert_eq!(s.decel.unwrap().display(UnitSystem::Us), 11.2);
    let s = ssd(&["--units", "us", "--decel", "3.41376m/s^2"]);
    // 3.41376 m/s² = 11.2 ft/s²
    assert!((s.decel.unwrap().display(UnitSystem::Us) - 11.2).abs() < 1e-12);
}

#[test]
fn clap_definition_is_consistent() {
    use clap::CommandFactory;
    Cli::command().debug_assert();
}
