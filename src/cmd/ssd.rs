//! `vperf ssd [VEHICLE]`: AASHTO stopping sight distance per design speed
//! (docs/model.md §10): Green Book Table 3-1 on the level, eq. 3-3 on each of
//! `--grades`, and with a vehicle its own braking on the chosen surface.

use super::{emit, grade_label, grades, load_vehicle, road};
use crate::cli::SsdArgs;
use crate::diagram;
use crate::model::ssd::{self, SsdParams, SsdUnits};
use crate::model::{Road, Vehicle};
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::{Quantity, UnitSystem, MILE};
use crate::Result;

pub fn run(args: &SsdArgs) -> Result<()> {
    let u = args.out.units;
    let loaded = match &args.vehicle {
        Some(arg) => Some(load_vehicle(arg, &args.out)?),
        None => None,
    };
    let road = road(&args.road, u);
    let params = params(args, u);
    // Design speeds are in the table's units, km/h or mph.
    let speeds = match &args.speeds {
        Some(list) => list.display(u),
        None => params.default_speeds(),
    };
    let grades = grades("--grades", &args.grades)?;
    let vehicle = loaded.as_ref().map(|l| &l.vehicle);
    let report = build(vehicle, &road, &params, &speeds, &grades, u);
    let stem = loaded.as_ref().map_or("aashto", |l| l.stem.as_str());
    let cond = vehicle.map(|_| super::conditions(&args.road, &road, u));
    let plot = || diagram::ssd::figure(&report, &params, &grades, cond.as_ref());
    emit(&report, &args.out, stem, Some(&plot))
}

/// AASHTO's parameters in the units of the table (a deceleration in m/s²,
/// or ft/s² with `--units us`), with `--reaction-time` and `--decel`.
fn params(args: &SsdArgs, u: UnitSystem) -> SsdParams {
    let mut p = match u {
        UnitSystem::Si => SsdParams::metric(),
        UnitSystem::Us => SsdParams::us(),
    };
    p.reaction_time = args.reaction_time;
    if let Some(d) = &args.decel {
        p.decel = d.display(u);
    }
    p
}

pub fn build(
    vehicle: Option<&Vehicle>,
    road: &Road,
    p: &SsdParams,
    speeds: &[f64],
    grades: &[f64],
    u: UnitSystem,
) -> Report {
    let to_mps = match p.units {
        SsdUnits::Metric => 1.0 / 3.6,
        SsdUnits::Us => MILE / 3600.0,
    };
    let mut columns = vec![
        Column::display("speed", Quantity::Speed, 1),
        Column::display("reaction_distance", Quantity::Distance, 1),
        Column::display("braking_distance", Quantity::Distance, 1),
        Column::display("ssd", Quantity::Distance, 1),
        Column::display("design_ssd", Quantity::Distance, 0),
    ];
    columns.extend(
        grades
            .iter()
            .map(|&g| Column::display(format!("ssd_{}pct", grade_label(g)), Quantity::Distance, 1)),
    );
    if vehicle.is_some() {
        columns.push(Column::new("vehicle_braking", Quantity::Distance));
        columns.push(Column::new("vehicle_ssd", Quantity::Distance));
    }
    let mut table = Table::new(columns);
    for &speed in speeds {
        let mut row: Vec<Cell> = match ssd::ssd_level(speed, p) {
            Some(r) => vec![
                Cell::Num(speed),
                Cell::Num(r.reaction_distance),
                Cell::Num(r.braking_distance),
                Cell::Num(r.ssd),
                Cell::Num(r.design_ssd),
            ],
            None => vec![
                Cell::Num(speed),
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
            ],
        };
        row.extend(
            grades
                .iter()
                .map(|&g| Cell::from(ssd::ssd_on_grade(speed, g, p))),
        );
        if let Some(v) = vehicle {
            let v_mps = speed * to_mps;
            match ssd::vehicle_ssd(v, road, v_mps, p.reaction_time) {
                Ok(total) => {
                    row.push(Cell::Num(total - v_mps * p.reaction_time));
                    row.push(Cell::Num(total));
                }
                Err(_) => row.extend([Cell::Empty, Cell::Empty]),
            }
        }
        table.push(row);
    }
    let mut s = Summary::new(u);
    s.value("method", "AASHTO Green Book eq. 3-2 / 3-3".into())
        .num("reaction_time", Quantity::Time, Some(p.reaction_time))
        .value(&Quantity::Accel.name("decel", u), p.decel.into())
        .value(
            "grades_pct",
            grades.iter().map(|g| g * 100.0).collect::<Vec<_>>().into(),
        );
    let name = vehicle.map_or_else(|| "AASHTO design".to_string(), |v| v.name.clone());
    Report {
        vehicle: name,
        command: "ssd",
        units: u,
        summary: s.into_value(),
        table,
    }
}
