//! The gradeability diagram (`vperf grade`, docs/diagrams.md): the steepest grade held at
//! steady speed per gear against speed, the best gear's envelope under
//! them, the best grade and the start-ability from rest marked.

use super::{axis, curve, display, title, trimmed, unit, Conditions, ENVELOPE};
use crate::cmd::grade::{GradeResult, GradeRow};
use crate::output::plot::{Chart, Colour, Figure, Marker, Series, Style};
use crate::units::Quantity;

/// The figure of a `grade` result.
pub fn figure(r: &GradeResult, c: &Conditions) -> Figure {
    let u = c.units;
    let mut chart = Chart::new(
        title("Gradeability", &r.vehicle),
        axis("speed", Quantity::Speed, u),
        axis("grade", Quantity::Grade, u),
    );
    // The grade is the result here; only surface and wind are conditions.
    chart.subtitle = c.describe_without_grade();
    let speed = |row: &GradeRow| Quantity::Speed.convert(row.speed, u);
    let grade = |x: Option<f64>| display(Quantity::Grade, x, u);
    chart.push(Series::new(
        "best gear",
        curve(&r.rows, speed, |row| grade(row.max_grade)),
        Style::new(ENVELOPE).width(11),
    ));
    for g in 0..r.gears {
        chart.push(Series::new(
            format!("gear {}", g + 1),
            curve(&r.rows, speed, |row| grade(row.gears[g])),
            Style::gear(g + 1),
        ));
    }
    let su = unit(Quantity::Speed, u);
    if let Some(best) = r.best {
        let (g, s) = (
            grade(Some(best.grade)),
            display(Quantity::Speed, Some(best.speed), u),
        );
        chart.push(Series::new(
            format!(
                "max grade {} % at {} {su}, gear {}",
                trimmed(g, 1),
                trimmed(s, 1),
                best.gear + 1
            ),
            vec![(s, g)],
            Style::new(Colour::Rgb(0, 0, 0)).points(Marker::Circle),
        ));
    }
    if let Some(start) = r.start {
        let g = grade(Some(start.grade));
        chart.push(Series::new(
            format!("start from rest {} %", trimmed(g, 1)),
            vec![(0.0, g)],
            Style::new(Colour::Rgb(0, 0, 0)).points(Marker::Triangle),
        ));
    }
    Figure::single(chart)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmd;
    use crate::model::fixtures::generic_car;
    use crate::model::Road;
    use crate::units::UnitSystem;

    #[test]
    fn gears_in_percent_and_the_best_grade_marked_at_the_summary() {
        let v = generic_car();
        let road = Road::level(1.0);
        let report = cmd::grade::build(&v, &road, 1.0, UnitSystem::Si).unwrap();
        let c = Conditions {
            surface: Some("dry".into()),
            mu: 1.0,
            grade: 0.0,
            wind: 0.0,
            units: UnitSystem::Si,
        };
        let chart = &figure(&report, &c).panels[0];
        assert_eq!(chart.y_label, "grade (%)");
        let gears: Vec<_> = chart
            .series
            .iter()
            .filter(|s| s.name.starts_with("gear "))
            .collect();
        assert_eq!(gears.len(), 5);
        // Each gear point is the core's gradeability × 100 at that speed.
        let g2 = gears[1];
        let (kmh, pct) = g2.points.iter().copied().find(|p| p.1.is_finite()).unwrap();
        let core = v.gradeability(1, kmh / 3.6, &road).unwrap().grade;
        assert!((pct - 100.0 * core).abs() < 1e-9, "{pct} vs {core}");
        // The max-grade marker is no lower than any plotted gear point.
        let max = chart
            .series
            .iter()
            .find(|s| s.name.starts_with("max grade"))
            .unwrap()
            .points[0]
            .1;
        let highest = gears
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|y| y.is_finite())
            .fold(f64::MIN, f64::max);
        assert!(max >= highest - 1e-9, "{max} < {highest}");
        assert!(chart
            .series
            .iter()
            .any(|s| s.name.starts_with("start from rest 44.8 %")));
    }
}
