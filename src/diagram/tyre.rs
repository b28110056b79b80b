//! The tyre diagram (`vperf tyre`): the normalised longitudinal force
//! `μ(κ) = F_x / F_z` against slip, one curve per surface or coefficient
//! set, each peak marked; for a fit, the data points and the fitted curve.

use super::{curve, title, trimmed};
use crate::cmd::tyre::{TyreCurves, TyreFit};
use crate::output::plot::{Chart, Colour, Figure, Marker, Series, Style};

/// The chart both tyre figures start from.
fn chart(name: &str) -> Chart {
    let mut chart = Chart::new(
        title("Tyre longitudinal force", name),
        "longitudinal slip".to_string(),
        "\u{3bc} = F_x / F_z".to_string(),
    );
    chart.x_range = Some((0.0, 1.0));
    chart
}

/// The figure of a `tyre` result: one curve per surface or coefficient
/// set, each with its highest point on the grid marked.
pub fn figure(r: &TyreCurves) -> Figure {
    let mut chart = chart(&r.vehicle);
    chart.subtitle = "peak marked on each curve".to_string();
    for (i, (name, _)) in r.curves.iter().enumerate() {
        let pts = curve(&r.rows, |row| row.slip, |row| row.mu[i]);
        let peak = pts.iter().copied().filter(|p| p.1.is_finite()).fold(
            None,
            |m: Option<(f64, f64)>, p| match m {
                Some(m) if m.1 >= p.1 => Some(m),
                _ => Some(p),
            },
        );
        chart.push(Series::new(name.clone(), pts, Style::gear(i + 1)));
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

/// The figure of a `tyre --fit` result: the data points and the fitted
/// curve through them.
pub fn fit_figure(r: &TyreFit) -> Figure {
    let mut chart = chart("Magic Formula fit");
    chart.subtitle = "least-squares fit".to_string();
    chart.push(Series::new(
        "data",
        r.data.clone(),
        Style::new(Colour::Rgb(0, 0, 0)).points(Marker::Cross),
    ));
    let mf = r.fit.mf;
    let name = format!(
        "fit B = {}, C = {}, D = {}, E = {}",
        trimmed(mf.b, 3),
        trimmed(mf.c, 3),
        trimmed(mf.d, 3),
        trimmed(mf.e, 3)
    );
    chart.push(Series::new(
        name,
        curve(&r.data, |p| p.0, |p| mf.mu(p.0)),
        Style::gear(1),
    ));
    Figure::single(chart)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::surface::SURFACES;

    #[test]
    fn one_curve_per_surface_with_its_peak_at_d() {
        let curves: Vec<_> = SURFACES
            .iter()
            .map(|s| (s.name.to_string(), s.mf))
            .collect();
        let report = crate::cmd::tyre::curve_report("Magic Formula", &curves, 0.01).unwrap();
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
