//! The power diagram (`vperf topspeed`, docs/diagrams.md): power available at the road per
//! gear, `P = F v` with `F = min(F_e, F_max)` over each gear's speed range,
//! and the power required to overcome the resistance, `R(v) v`, on the level
//! and on the run's grade. The top speed is where the best gear's curve
//! meets the required power of the run's road.
//!
//! The topspeed table has one row per gear, not the curves, so they are
//! computed here from the vehicle with the core.

use super::{axis, round_up, title, trimmed, unit, Conditions, REFERENCE_GREY};
use crate::cmd::topspeed::TopspeedResult;
use crate::model::{Road, Vehicle};
use crate::output::plot::{Chart, Figure, Series, Style};
use crate::units::Quantity;

/// Points per gear curve and per power-required curve.
const SAMPLES: usize = 240;

/// The figure of a `topspeed` result on `road`.
pub fn figure(r: &TopspeedResult, v: &Vehicle, road: &Road, c: &Conditions) -> Figure {
    let u = c.units;
    let speed = |x: f64| Quantity::Speed.convert(x, u);
    let power = |x: f64| Quantity::Power.convert(x, u);
    let mut chart = Chart::new(
        title("Power available and required", &r.vehicle),
        axis("speed", Quantity::Speed, u),
        axis("power", Quantity::Power, u),
    );
    chart.subtitle = c.describe();

    let gears = v.transmission.gears();
    let mut v_end: f64 = 0.0;
    let mut p_max: f64 = 0.0;
    for g in 0..gears {
        let (lo, hi) = v.gear_speed_range(g);
        v_end = v_end.max(hi);
        let pts: Vec<(f64, f64)> = (0..=SAMPLES)
            .map(|i| {
                let s = lo + (hi - lo) * i as f64 / SAMPLES as f64;
                match v.available_force(g, s, road) {
                    Some((f, _)) => {
                        p_max = p_max.max(f * s);
                        (speed(s), power(f * s))
                    }
                    None => (speed(s), f64::NAN),
                }
            })
            .collect();
        chart.push(Series::new(
            format!("gear {}", g + 1),
            pts,
            Style::gear(g + 1),
        ));
    }

    let required = |r: &Road| -> Vec<(f64, f64)> {
        (0..=SAMPLES)
            .map(|i| {
                let s = v_end * i as f64 / SAMPLES as f64;
                (speed(s), power(v.resistance(s, r).total() * s))
            })
            .collect()
    };
    let level = road.with_grade(0.0);
    chart.push(Series::new(
        "power required, level road",
        required(&level),
        Style::reference().width(3),
    ));
    if road.grade != 0.0 {
        chart.push(Series::new(
            format!(
                "power required, {} grade",
                super::grade_text(road.grade, true)
            ),
            required(road),
            Style::new(REFERENCE_GREY).dotted().width(3),
        ));
    }

    // Power required grows with v³ and leaves the chart; the range is set by
    // what the engine delivers, with room above it for the legend.
    chart.x_range = Some((0.0, round_up(speed(v_end))));
    let y_max = round_up(1.6 * power(p_max));
    chart.y_range = Some((0.0, y_max));

    if let Some(t) = r.top {
        let (top, s) = (speed(t.speed), t.speed);
        let p = power(v.resistance(s, road).total() * s);
        let gear = format!(", gear {}", t.gear + 1);
        let text = format!("{} {}", trimmed(top, 1), unit(Quantity::Speed, u));
        super::mark_on_axis(
            &mut chart,
            format!(
                "top speed {text}{gear}, {} {}",
                trimmed(p, 1),
                unit(Quantity::Power, u)
            ),
            (top, p),
            (0.0, y_max),
            text,
        );
    }
    Figure::single(chart)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmd;
    use crate::model::fixtures::generic_car;
    use crate::units::UnitSystem;

    #[test]
    fn gear_power_is_force_times_speed_and_the_top_speed_meets_the_requirement() {
        let v = generic_car();
        let road = Road::level(1.0).with_grade(0.02);
        let report = cmd::topspeed::build(&v, &road);
        let c = Conditions {
            surface: None,
            mu: 1.0,
            grade: 0.02,
            wind: 0.0,
            units: UnitSystem::Si,
        };
        let fig = figure(&report, &v, &road, &c);
        let chart = &fig.panels[0];
        // Gear 3 at 6000 rpm: v = 2π·100·0.31725 / (1.36·3.85) = 38.07 m/s,
        // F = 132 · 1.36 · 3.85 · 0.9 / 0.31725 = 1960.9 N, P = 74.64 kW.
        let g3 = chart.series.iter().find(|s| s.name == "gear 3").unwrap();
        let (x, p) = *g3.points.last().unwrap();
        let vs = 2.0 * std::f64::consts::PI * 100.0 * 0.31725 / (1.36 * 3.85);
        let f = 132.0 * 1.36 * 3.85 * 0.9 / 0.31725;
        assert!((x - vs * 3.6).abs() < 1e-9, "{x}");
        assert!((p - f * vs / 1000.0).abs() < 1e-9, "{p} kW");
        assert!((p - 74.64).abs() < 0.01, "{p} kW");
        // Both power-required curves: level and the 2 % road.
        assert!(chart
            .series
            .iter()
            .any(|s| s.name == "power required, +2 % grade"));
        // The marker's power equals the best gear's available power there,
        // since top speed is the balance (power-limited on this road).
        let top = chart
            .series
            .iter()
            .find(|s| s.name.starts_with("top speed"))
            .unwrap();
        let (kmh, kw) = top.points[0];
        let gear = report.top.unwrap().gear;
        let s = kmh / 3.6;
        let (fa, _) = v.available_force(gear, s, &road).unwrap();
        assert!(
            (kw - fa * s / 1000.0).abs() < 1e-3,
            "{kw} vs {}",
            fa * s / 1000.0
        );
    }
}
