//! `vperf ssd [VEHICLE]`: AASHTO stopping sight distance per design speed
//! (docs/model.md §10): Green Book Table 3-1 on the level, eq. 3-3 on each of
//! `--grades`, and with a vehicle its own braking on the chosen surface.

use super::{emit, grade_label, grade_list, load_vehicle, road};
use crate::cli::SsdArgs;
use crate::diagram;
use crate::model::ssd::{self, SsdParams, SsdUnits};
use crate::model::{Road, Vehicle};
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::{self, Kind};
use crate::units::{Quantity, UnitSystem, FOOT, MILE};
use crate::{Error, Result};

pub fn run(args: &SsdArgs) -> Result<()> {
    let u = args.out.units;
    let loaded = match &args.vehicle {
        Some(arg) => Some(load_vehicle(arg, &args.out)?),
        None => None,
    };
    let road = road(&args.road, u)?;
    let params = params(args, u)?;
    let speeds = match &args.speeds {
        Some(s) => speed_list(s)?,
        None => params.default_speeds(),
    };
    let grades = if args.grades.trim().is_empty() {
        Vec::new()
    } else {
        grade_list("--grades", &args.grades)?
    };
    let vehicle = loaded.as_ref().map(|l| &l.vehicle);
    let report = build(vehicle, &road, &params, &speeds, &grades, u);
    let stem = loaded.as_ref().map_or("aashto", |l| l.stem.as_str());
    let cond = vehicle.map(|_| super::conditions(&args.road, &road, u));
    let plot = || diagram::ssd::figure(&report, &params, &grades, cond.as_ref());
    emit(&report, &args.out, stem, Some(&plot))
}

/// AASHTO's parameters in the units of the table.
fn params(args: &SsdArgs, u: UnitSystem) -> Result<SsdParams> {
    let mut p = match u {
        UnitSystem::Si => SsdParams::metric(),
        UnitSystem::Us => SsdParams::us(),
    };
    p.reaction_time = units::parse_quantity(&args.reaction_time, Kind::Time)
        .map_err(|e| Error::Usage(format!("--reaction-time: {e}")))?;
    if let Some(d) = &args.decel {
        let bare = d.trim().parse::<f64>().ok();
        p.decel = match (bare, u) {
            (Some(x), _) => x,
            (None, _) => {
                let si = units::parse_quantity(d, Kind::Acceleration)
                    .map_err(|e| Error::Usage(format!("--decel: {e}")))?;
                if u == UnitSystem::Us {
                    si / FOOT
                } else {
                    si
                }
            }
        };
    }
    if !(p.reaction_time >= 0.0 && p.reaction_time.is_finite()) {
        crate::usage!(
            "--reaction-time: expected a time of zero or more, found {}",
            args.reaction_time
        );
    }
    if !(p.decel > 0.0 && p.decel.is_finite()) {
        crate::usage!(
            "--decel: expected a positive deceleration, found {}",
            args.decel.as_deref().unwrap_or("")
        );
    }
    Ok(p)
}

/// `30,50,80` or `20..130:10` (the end included when the step lands on it).
pub fn speed_list(s: &str) -> Result<Vec<f64>> {
    let bad = || {
        Error::Usage(format!(
            "--speeds: expected a list such as 30,50,80 or a range such as 20..130:10, found `{s}`"
        ))
    };
    let speeds: Vec<f64> = if let Some((range, step)) = s.split_once(':') {
        let (a, b) = range.split_once("..").ok_or_else(bad)?;
        let (a, b, step): (f64, f64, f64) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
            step.trim().parse().map_err(|_| bad())?,
        );
        if !(step > 0.0 && b >= a && (b - a) / step <= 10_000.0) {
            return Err(bad().into());
        }
        let n = ((b - a) / step + 1e-9).floor() as usize;
        (0..=n).map(|k| a + step * k as f64).collect()
    } else {
        s.split(',')
            .map(|x| x.trim().parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?
    };
    if speeds.is_empty() || speeds.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(bad().into());
    }
    Ok(speeds)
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
