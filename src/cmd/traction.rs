//! `vperf traction`: the tractive-force diagram as a table (docs/model.md §3–§5).
//!
//! Rows on a speed grid from 0 to the top gear's end: engine-limited force
//! per gear, the best-gear envelope, the adhesion limit, the force available
//! at the road, and the resistance on each of `--grades`.

use super::{emit, grade_label, grades, load_vehicle, road, speed_grid};
use crate::cli::TractionArgs;
use crate::diagram;
use crate::model::Vehicle;
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::{Quantity, UnitSystem};
use crate::Result;

pub fn run(args: &TractionArgs) -> Result<()> {
    let c = &args.common;
    let loaded = load_vehicle(&c.vehicle, &c.out)?;
    let road = road(&c.road, c.out.units);
    let grades = grades("--grades", &args.grades)?;
    let report = build(
        &loaded.vehicle,
        &road,
        &grades,
        super::step(&args.step, c.out.units),
        c.out.units,
    )?;
    let cond = super::conditions(&c.road, &road, c.out.units);
    let plot = || diagram::traction::figure(&report, &loaded.vehicle, &road, &grades, &cond);
    emit(&report, &c.out, &loaded.stem, Some(&plot))
}

/// The report of the traction command.
pub fn build(
    v: &Vehicle,
    road: &crate::model::Road,
    grades: &[f64],
    step: f64,
    units: UnitSystem,
) -> Result<Report> {
    let gears = v.transmission.gears();
    let top_end = v.gear_speed_range(gears - 1).1;
    let grid = speed_grid(step, top_end, units)?;

    let mut columns = vec![Column::new("speed", Quantity::Speed)];
    columns.extend((1..=gears).map(|g| Column::new(format!("gear{g}"), Quantity::Force)));
    columns.push(Column::new("envelope", Quantity::Force));
    columns.push(Column::new("adhesion_limit", Quantity::Force));
    columns.push(Column::new("available", Quantity::Force));
    columns.extend(
        grades
            .iter()
            .map(|&g| Column::new(format!("resistance_{}pct", grade_label(g)), Quantity::Force)),
    );
    let mut table = Table::new(columns);

    let mut max_force: f64 = 0.0;
    for &speed in &grid {
        let mut row: Vec<Cell> = Vec::with_capacity(table.columns.len());
        row.push(Cell::Num(speed));
        let mut envelope: Option<f64> = None;
        for g in 0..gears {
            let f = v.engine_force(g, speed);
            if let Some(f) = f {
                envelope = Some(envelope.map_or(f, |e| e.max(f)));
            }
            row.push(f.into());
        }
        let limit = v.adhesion_limit(speed, road);
        let available = envelope.map(|e| e.min(limit));
        if let Some(a) = available {
            max_force = max_force.max(a);
        }
        row.push(envelope.into());
        row.push(limit.into());
        row.push(available.into());
        for &g in grades {
            row.push(v.resistance(speed, &road.with_grade(g)).total().into());
        }
        table.push(row);
    }

    let mut s = Summary::new(units);
    let top = v.top_speed(road);
    s.num("top_speed", Quantity::Speed, top.map(|t| t.speed))
        .value(
            "top_speed_gear",
            top.map(|t| (t.gear + 1).into())
                .unwrap_or(serde_json::Value::Null),
        )
        .num("max_available", Quantity::Force, Some(max_force))
        .num(
            "adhesion_limit_at_rest",
            Quantity::Force,
            Some(v.adhesion_limit(0.0, road)),
        )
        .value("drive", v.transmission.drive.name().into())
        .value("gears", gears.into());
    Ok(Report {
        vehicle: v.name.clone(),
        command: "traction",
        units,
        summary: s.into_value(),
        table,
    })
}
