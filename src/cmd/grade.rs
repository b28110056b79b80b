//! `vperf grade`: gradeability per gear on a speed grid, the best grade and
//! the start-ability from rest (docs/model.md §7).

use super::{emit, load_vehicle, road, speed_grid};
use crate::cli::GradeArgs;
use crate::diagram;
use crate::model::{Road, Vehicle};
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::{Quantity, UnitSystem};
use crate::Result;
use serde_json::Value;

pub fn run(args: &GradeArgs) -> Result<()> {
    let c = &args.common;
    if c.road.grade.is_some() {
        crate::usage!(
            "--grade: the grade command finds the steepest grade itself; leave --grade out"
        );
    }
    let loaded = load_vehicle(&c.vehicle, &c.out)?;
    let road = road(&c.road, c.out.units);
    let report = build(
        &loaded.vehicle,
        &road,
        super::step(&args.step, c.out.units),
        c.out.units,
    )?;
    let cond = super::conditions(&c.road, &road, c.out.units);
    let plot = || diagram::grade::figure(&report, &cond);
    emit(&report, &c.out, &loaded.stem, Some(&plot))
}

pub fn build(v: &Vehicle, road: &Road, step: f64, units: UnitSystem) -> Result<Report> {
    let gears = v.transmission.gears();
    let grid = speed_grid(step, v.gear_speed_range(gears - 1).1, units)?;
    let mut columns = vec![Column::new("speed", Quantity::Speed)];
    columns.extend((1..=gears).map(|g| Column::new(format!("gear{g}"), Quantity::Grade)));
    columns.push(Column::new("max_grade", Quantity::Grade));
    let mut table = Table::new(columns);
    for &speed in &grid {
        let mut row = Vec::with_capacity(gears + 2);
        row.push(Cell::Num(speed));
        let mut best: Option<f64> = None;
        for g in 0..gears {
            let grade = v.gradeability(g, speed, road).map(|x| x.grade);
            if let Some(x) = grade {
                best = Some(best.map_or(x, |b| b.max(x)));
            }
            row.push(grade.into());
        }
        row.push(best.into());
        table.push(row);
    }

    let per_gear: Vec<_> = (0..gears)
        .filter_map(|g| v.max_gradeability_in_gear(g, road))
        .collect();
    let best = per_gear.iter().copied().fold(
        None,
        |b: Option<crate::model::performance::GearMaxGrade>, g| match b {
            Some(b) if b.grade >= g.grade => Some(b),
            _ => Some(g),
        },
    );
    let start = v.start_gradeability(road);
    let mut s = Summary::new(units);
    s.num("max_grade", Quantity::Grade, best.map(|b| b.grade))
        .value("gear", best.map_or(Value::Null, |b| (b.gear + 1).into()))
        .num("speed", Quantity::Speed, best.map(|b| b.speed))
        .value(
            "limited_by",
            best.map_or(Value::Null, |b| b.limited_by.name().into()),
        )
        .num("start_grade", Quantity::Grade, start.map(|x| x.grade))
        .value(
            "start_limited_by",
            start.map_or(Value::Null, |x| x.limited_by.name().into()),
        );
    let list: Vec<Value> = per_gear
        .iter()
        .map(|g| {
            let mut o = s.object();
            o.value("gear", (g.gear + 1).into())
                .num("max_grade", Quantity::Grade, Some(g.grade))
                .num("speed", Quantity::Speed, Some(g.speed))
                .num("engine", Quantity::Rpm, Some(g.engine_rpm))
                .value("limited_by", g.limited_by.name().into());
            o.into_value()
        })
        .collect();
    s.value("gears", Value::Array(list));
    Ok(Report {
        vehicle: v.name.clone(),
        command: "grade",
        units,
        summary: s.into_value(),
        table,
    })
}
