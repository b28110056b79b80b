//! `vperf topspeed`: top speed per gear and of the vehicle (docs/model.md §6).

use super::{emit, load_vehicle, road};
use crate::cli::TopspeedArgs;
use crate::diagram;
use crate::model::{Road, Vehicle};
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::{Quantity, UnitSystem};
use crate::Result;
use serde_json::Value;

pub fn run(args: &TopspeedArgs) -> Result<()> {
    let c = &args.common;
    let loaded = load_vehicle(&c.vehicle, &c.out)?;
    let road = road(&c.road, c.out.units);
    let report = build(&loaded.vehicle, &road, c.out.units);
    if report.summary["gear"].is_null() {
        eprintln!(
            "vperf: note: {} cannot hold any speed on this road in any gear",
            loaded.vehicle.name
        );
    }
    let cond = super::conditions(&c.road, &road, c.out.units);
    let plot = || diagram::topspeed::figure(&report, &loaded.vehicle, &road, &cond);
    emit(&report, &c.out, &loaded.stem, Some(&plot))
}

pub fn build(v: &Vehicle, road: &Road, units: UnitSystem) -> Report {
    let mut table = Table::new(vec![
        Column::plain("gear", 0),
        Column::new("top_speed", Quantity::Speed),
        Column::new("engine", Quantity::Rpm),
        Column::plain("limited_by", 0),
    ]);
    for (g, top) in v.top_speeds(road).into_iter().enumerate() {
        table.push(match top {
            Some(t) => {
                vec![
                    Cell::Int(g as i64 + 1),
                    Cell::Num(t.speed),
                    Cell::Num(t.engine_rpm),
                    t.limited_by.name().into(),
                ]
            }
            None => vec![
                Cell::Int(g as i64 + 1),
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
            ],
        });
    }
    let top = v.top_speed(road);
    let mut s = Summary::new(units);
    s.num("top_speed", Quantity::Speed, top.map(|t| t.speed))
        .value("gear", top.map_or(Value::Null, |t| (t.gear + 1).into()))
        .num("engine", Quantity::Rpm, top.map(|t| t.engine_rpm))
        .value(
            "limited_by",
            top.map_or(Value::Null, |t| t.limited_by.name().into()),
        )
        .num(
            "power_required",
            Quantity::Power,
            top.map(|t| v.resistance(t.speed, road).total() * t.speed),
        );
    Report {
        vehicle: v.name.clone(),
        command: "topspeed",
        units,
        summary: s.into_value(),
        table,
    }
}
