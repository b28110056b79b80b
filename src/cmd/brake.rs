//! `vperf brake`: a stop on the chosen surface and grade (docs/model.md §9):
//! lock-up, braking efficiency, deceleration, braking and stopping
//! distance, and rows on a speed grid; `--curves` writes the brake-force
//! distribution table behind the classic diagram instead.

use super::{emit, load_vehicle, road, speed_grid};
use crate::cli::BrakeArgs;
use crate::diagram;
use crate::model::braking::{BrakeOptions, BrakeResult};
use crate::model::{Road, Vehicle};
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::{Quantity, UnitSystem};
use crate::{Error, Result};
use serde_json::Value;

/// Rows of the brake-force distribution table.
const CURVE_STEPS: usize = 50;

pub fn run(args: &BrakeArgs) -> Result<()> {
    let c = &args.common;
    let loaded = load_vehicle(&c.vehicle, &c.out)?;
    let road = road(&c.road, c.out.units);
    let opts = options(args, c.out.units)?;
    let v = &loaded.vehicle;
    let report = if args.curves {
        curves(v, &road, &opts, c.out.units)?
    } else {
        let r = build(
            v,
            &road,
            &opts,
            super::step(&args.step, c.out.units),
            c.out.units,
        )?;
        if r.summary["braking_distance_m"].is_null() && r.summary["braking_distance_ft"].is_null() {
            eprintln!("vperf: note: {} cannot stop on this road: the brakes cannot hold the downhill grade", v.name);
        }
        r
    };
    let cond = super::conditions(&c.road, &road, c.out.units);
    let plot = || diagram::brake::figure(&report, v, &road, &opts, args.curves, &cond);
    emit(&report, &c.out, &loaded.stem, Some(&plot))
}

/// The stop's options from the command line, checked.
pub fn options(args: &BrakeArgs, u: UnitSystem) -> Result<BrakeOptions> {
    // Each value is checked when read; what is left is how they go together.
    let (from, to) = (args.from.si(u), args.to.si(u));
    if to >= from {
        crate::usage!(
            "--from/--to: expected 0 <= to < from, found from {} and to {} {}",
            args.from.display(u),
            args.to.display(u),
            Quantity::Speed.label(u)
        );
    }
    Ok(BrakeOptions {
        from,
        to,
        reaction_time: args.reaction_time,
        build_up_time: args.build_up_time,
        braking_efficiency: args.braking_efficiency,
    })
}

fn summary(v: &Vehicle, r: Option<&BrakeResult>, opts: &BrakeOptions, u: UnitSystem) -> Summary {
    let mut s = Summary::new(u);
    s.num("from_speed", Quantity::Speed, Some(opts.from))
        .num("to_speed", Quantity::Speed, Some(opts.to))
        .num("max_decel", Quantity::Accel, r.map(|r| r.max_decel))
        .value(
            "locks_first",
            r.map_or(Value::Null, |r| r.locks_first.name().into()),
        )
        .value(
            "braking_efficiency",
            r.map_or(Value::Null, |r| r.braking_efficiency.into()),
        )
        .num("front_load", Quantity::Force, r.map(|r| r.front_load))
        .num("rear_load", Quantity::Force, r.map(|r| r.rear_load))
        .value(
            "ideal_front_share",
            r.map_or(Value::Null, |r| r.ideal_front_share.into()),
        )
        .value(
            "front_share",
            v.brakes.front_share.map_or(Value::Null, Value::from),
        )
        .num(
            "braking_distance",
            Quantity::Distance,
            r.map(|r| r.braking_distance),
        )
        .num("braking_time", Quantity::Time, r.map(|r| r.braking_time))
        .num("reaction_time", Quantity::Time, Some(opts.reaction_time))
        .num("build_up_time", Quantity::Time, Some(opts.build_up_time))
        .num(
            "stopping_distance",
            Quantity::Distance,
            r.map(|r| r.stopping_distance),
        );
    s
}

/// The stop's summary and the speed-grid rows.
pub fn build(
    v: &Vehicle,
    road: &Road,
    opts: &BrakeOptions,
    step: f64,
    u: UnitSystem,
) -> Result<Report> {
    let result = v.brake(road, opts).ok();
    let grid = speed_grid(step, opts.from, u)?;
    let mut table = Table::new(vec![
        Column::new("speed", Quantity::Speed),
        Column::new("braking_distance", Quantity::Distance),
        Column::new("braking_time", Quantity::Time),
        Column::new("stopping_distance", Quantity::Distance),
    ]);
    // A stop that cannot end (a downhill too steep) leaves its cells empty.
    let rows = v.brake_rows(road, opts, &grid).unwrap_or_default();
    for (i, &speed) in grid.iter().enumerate() {
        let row = rows.get(i);
        table.push(vec![
            Cell::Num(speed),
            row.and_then(|r| r.braking_distance).into(),
            row.and_then(|r| r.braking_time).into(),
            row.and_then(|r| r.stopping_distance).into(),
        ]);
    }
    let s = summary(v, result.as_ref(), opts, u);
    Ok(Report {
        vehicle: v.name.clone(),
        command: "brake",
        units: u,
        summary: s.into_value(),
        table,
    })
}

/// The brake-force distribution table: adhesion used from 0 to μ.
pub fn curves(v: &Vehicle, road: &Road, opts: &BrakeOptions, u: UnitSystem) -> Result<Report> {
    let d = v
        .brake_force_diagram(road, opts.from, road.mu, CURVE_STEPS)
        .map_err(|e| Error::Usage(e.to_string()))?;
    let mut table = Table::new(vec![
        Column::plain("adhesion_used", 4),
        Column::new("decel", Quantity::Accel),
        Column::new("ideal_front", Quantity::Force),
        Column::new("ideal_rear", Quantity::Force),
        Column::new("installed_front", Quantity::Force),
        Column::new("installed_rear", Quantity::Force),
        Column::new("front_lockup_front", Quantity::Force),
        Column::new("rear_lockup_rear", Quantity::Force),
    ]);
    for r in &d.rows {
        table.push(vec![
            Cell::Num(r.adhesion),
            Cell::Num(r.decel),
            Cell::Num(r.ideal_front),
            Cell::Num(r.ideal_rear),
            r.installed_front.into(),
            r.installed_rear.into(),
            r.front_lock_front.into(),
            Cell::Num(r.rear_lock_rear),
        ]);
    }
    let result = v.brake(road, opts).ok();
    let mut s = summary(v, result.as_ref(), opts, u);
    s.num(
        "lockup_front_force",
        Quantity::Force,
        Some(d.lock_up.front_brake_force),
    )
    .num(
        "lockup_rear_force",
        Quantity::Force,
        Some(d.lock_up.rear_brake_force),
    )
    .num("lockup_decel", Quantity::Accel, Some(d.lock_up.decel));
    Ok(Report {
        vehicle: v.name.clone(),
        command: "brake",
        units: u,
        summary: s.into_value(),
        table,
    })
}
