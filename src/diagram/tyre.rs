//! The tyre diagram (`vperf tyre`): the normalised longitudinal force
//! `μ(κ) = F_x / F_z` against slip, one curve per surface or coefficient
//! set, each peak marked; for a fit, the data points and the fitted curve.

use super::{columns_like, points, points_of, title, trimmed};
use crate::output::plot::{Chart, Colour, Figure, Marker, Series, Style};
use crate::output::report::Report;

/// The figure of a `tyre` report (curves or fit).
pub fn figure(report: &Report) -> Figure {
    let mut chart = Chart::new(
        title("Tyre longitudinal force", &report.vehicle),
        "longitudinal slip".to_string(),
        "\u{3bc} = F_x / F_z".to_string(),
    );
    chart.x_range = Some((0.0, 1.0));
    let data = points(report, "slip", "mu_data");
    if !data.is_empty() {
        chart.subtitle = "least-squares fit".to_string();
        chart.push(Series::new(
            "data",
            data,
            Style::new(Colour::Rgb(0, 0, 0)).points(Marker::Cross),
        ));
        let s = &report.summary;
        let name = match (
            s["B"].as_f64(),
            s["C"].as_f64(),
            s["D"].as_f64(),
            s["E"].as_f64(),
        ) {
            (Some(b), Some(c), Some(d), Some(e)) => format!(
                "fit B = {}, C = {}, D = {}, E = {}",
                trimmed(b, 3),
                trimmed(c, 3),
                trimmed(d, 3),
                trimmed(e, 3)
            ),
            _ => "fit".to_string(),
        };
        chart.push(Series::new(
            name,
            points(report, "slip", "mu_fit"),
            Style::gear(1),
        ));
        return Figure::single(chart);
    }
    let Some(slip) = super::column(report, "slip") else {
        return Figure::single(chart);
    };
    chart.subtitle = "peak marked on each curve".to_string();
    for (i, col) in columns_like(report, "mu_", "").into_iter().enumerate() {
        let name = report.table.columns[col]
            .base
            .trim_start_matches("mu_")
            .to_string();
        let pts = points_of(report, slip, col);
        let peak = pts.iter().copied().filter(|p| p.1.is_finite()).fold(
            None,
            |m: Option<(f64, f64)>, p| match m {
                Some(m) if m.1 >= p.1 => Some(m),
                _ => Some(p),
            },
        );
        chart.push(Series::new(name, pts, Style::gear(i + 1)));
        if let Some(p) = peak {
            chart.push(Series::new(
                String::new(),
                vec![p],
                Style::gear(i + 1).points(Marker::Circle),
            ));
        }
    }
    Figure::single(chart)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::surface::SURFACES;
    use crate::units::UnitSystem;

    #[test]
    fn one_curve_per_surface_with_its_peak_at_d() {
        let curves: Vec<_> = SURFACES
            .iter()
            .map(|s| (s.name.to_string(), s.mf))
            .collect();
        let report =
            crate::cmd::tyre::curve_report("Magic Formula", &curves, 0.01, UnitSystem::Si).unwrap();
        let fig = figure(&report);
        let chart = &fig.panels[0];
        let named: Vec<_> = chart.series.iter().filter(|s| !s.name.is_empty()).collect();
        assert_eq!(named.len(), SURFACES.len());
        for (s, surface) in named.iter().zip(SURFACES.iter()) {
            assert_eq!(s.name, surface.name);
        }
        // Each peak marker sits at the grid's highest μ, within a step of D.
        let peaks: Vec<_> = chart.series.iter().filter(|s| s.name.is_empty()).collect();
        for (p, surface) in peaks.iter().zip(SURFACES.iter()) {
            assert!(
                (p.points[0].1 - surface.mf.d).abs() < 2e-3,
                "{}: {:?}",
                surface.name,
                p.points[0]
            );
        }
    }
}
