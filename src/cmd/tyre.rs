//! `vperf tyre`: the longitudinal Magic Formula `μ(κ)` (docs/model.md §8, §12).
//!
//! Curve mode: rows `slip` from 0 to 1 by `--step` and one `mu_<name>`
//! column per curve: the built-in surfaces (all, or the one `--surface`
//! names), `mu_custom` from `--mf B,C,D,E`, `mu_vehicle` from the vehicle
//! file's `[tyres] magic_formula`. Summary `surfaces`: per curve its
//! coefficients, `peak_mu`, `peak_slip` and `sliding_mu` (μ at κ = 1).
//!
//! Fit mode (`--fit data.csv`): the least-squares Magic Formula through the
//! `slip, mu` points ([`crate::model::tyre_fit`]); summary `B, C, D, E,
//! rms_residual, points, iterations` and the fitted curve's peak; rows the
//! data beside the fit.

use super::{emit, load_with};
use crate::cli::TyreArgs;
use crate::diagram;
use crate::model::surface::{MagicFormula, SURFACES};
use crate::model::tyre_fit::{fit_magic_formula, fit_magic_formula_with_slope, MAX_ITERATIONS};
use crate::output::report::{Cell, Column, Report, Summary, Table};
use crate::units::UnitSystem;
use crate::{Error, Result};
use anyhow::Context;
use serde_json::{json, Value};
use std::path::Path;

/// Most rows of the curve table.
const MAX_ROWS: f64 = 1e6;

pub fn run(args: &TyreArgs) -> Result<()> {
    let u = args.out.units;
    if let Some(path) = &args.fit {
        let data = read_points(path)?;
        let report = fit_report(&data, args.slope, u)?;
        let peak_slip = report.summary["peak_slip"].as_f64().unwrap_or(0.0);
        if report.summary["iterations"].as_u64() >= Some(MAX_ITERATIONS as u64) {
            eprintln!("vperf: note: the fit stopped at its iteration limit; the coefficients may not be a minimum");
        }
        if data.iter().all(|p| p.0 < peak_slip) {
            eprintln!(
                "vperf: note: every data point lies below the fitted peak slip {peak_slip:.3}: the peak and the sliding value are extrapolated"
            );
        }
        let plot = || diagram::tyre::figure(&report);
        return emit(&report, &args.out, "tyre-fit", Some(&plot));
    }
    let loaded = match &args.vehicle {
        Some(v) => Some(load_with(v, &args.out.set)?),
        None => None,
    };
    let mut curves: Vec<(String, MagicFormula)> = Vec::new();
    if let Some(name) = args.surface {
        let s = name.surface();
        curves.push((s.name.to_string(), s.mf));
    }
    if let Some(mf) = args.mf {
        curves.push(("custom".into(), mf));
    }
    if let Some(l) = &loaded {
        match l.vehicle.tyres.magic_formula {
            Some(mf) => curves.push(("vehicle".into(), mf)),
            None => usage!(
                "{}: the vehicle file has no [tyres] magic_formula (add `magic_formula = {{ B = .., C = .., D = .., E = .. }}`, or use --mf)",
                args.vehicle.as_deref().unwrap_or("vehicle")
            ),
        }
    }
    if curves.is_empty() {
        curves.extend(SURFACES.iter().map(|s| (s.name.to_string(), s.mf)));
    }
    let name = loaded
        .as_ref()
        .map_or_else(|| "Magic Formula".to_string(), |l| l.vehicle.name.clone());
    let report = curve_report(&name, &curves, args.step, u)?;
    let stem = loaded.as_ref().map_or("tyre", |l| l.stem.as_str());
    let plot = || diagram::tyre::figure(&report);
    emit(&report, &args.out, stem, Some(&plot))
}

/// The curve of each `(name, coefficients)` on the slip grid.
pub fn curve_report(
    vehicle: &str,
    curves: &[(String, MagicFormula)],
    step: f64,
    u: UnitSystem,
) -> Result<Report> {
    if !(step.is_finite() && step > 0.0 && step <= 1.0 && 1.0 / step < MAX_ROWS) {
        usage!(
            "--step: expected a slip step in (0, 1] giving at most a million rows, found {step}"
        );
    }
    let n = (1.0 / step + 1e-9).floor() as usize;
    let mut columns = vec![Column::plain("slip", 4)];
    columns.extend(
        curves
            .iter()
            .map(|(name, _)| Column::plain(format!("mu_{name}"), 4)),
    );
    let mut table = Table::new(columns);
    for k in 0..=n {
        // Multiply rather than accumulate so grid values are exact multiples.
        let kappa = step * k as f64;
        let mut row = vec![Cell::Num(kappa)];
        row.extend(curves.iter().map(|(_, mf)| Cell::from(mf.mu(kappa))));
        table.push(row);
    }
    let list: Vec<Value> = curves
        .iter()
        .map(|(name, mf)| {
            let (kp, mp) = mf.peak();
            json!({
                "surface": name,
                "B": mf.b,
                "C": mf.c,
                "D": mf.d,
                "E": mf.e,
                "peak_mu": mp,
                "peak_slip": kp,
                "sliding_mu": mf.mu(1.0),
            })
        })
        .collect();
    let mut s = Summary::new(u);
    s.value("surfaces", Value::Array(list));
    Ok(Report {
        vehicle: vehicle.to_string(),
        command: "tyre",
        units: u,
        summary: s.into_value(),
        table,
    })
}

/// The fit of the Magic Formula to `data` and the data beside the fit.
pub fn fit_report(data: &[(f64, f64)], slope: Option<f64>, u: UnitSystem) -> Result<Report> {
    let fit = match slope {
        Some(k) => fit_magic_formula_with_slope(data, k),
        None => fit_magic_formula(data),
    }
    .map_err(|e| Error::Usage(format!("--fit: {e}")))?;
    let mf = fit.mf;
    let mut table = Table::new(vec![
        Column::plain("slip", 4),
        Column::plain("mu_data", 4),
        Column::plain("mu_fit", 4),
    ]);
    for &(k, m) in data {
        table.push(vec![Cell::Num(k), Cell::Num(m), Cell::from(mf.mu(k))]);
    }
    let (kp, mp) = mf.peak();
    let mut s = Summary::new(u);
    s.value("B", mf.b.into())
        .value("C", mf.c.into())
        .value("D", mf.d.into())
        .value("E", mf.e.into())
        .value("slope", fit.slope().into())
        .value("rms_residual", fit.rms_residual.into())
        .value("points", fit.points.into())
        .value("iterations", fit.iterations.into())
        .value("peak_mu", mp.into())
        .value("peak_slip", kp.into())
        .value("sliding_mu", mf.mu(1.0).into())
        .value(
            "slope_held",
            slope.map_or(Value::Bool(false), |_| Value::Bool(true)),
        );
    Ok(Report {
        vehicle: "Magic Formula fit".to_string(),
        command: "tyre",
        units: u,
        summary: s.into_value(),
        table,
    })
}

/// `(slip, mu)` points of a CSV file with a header naming the columns
/// `slip` (or `kappa`) and `mu` (case-insensitive, any order, other columns
/// ignored).
pub fn read_points(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the fit data {}", path.display()))?;
    parse_points(&text, &path.display().to_string())
}

/// [`read_points`] on the text of the file `name`.
pub fn parse_points(text: &str, name: &str) -> Result<Vec<(f64, f64)>> {
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header = match rd.headers() {
        Ok(h) => h.clone(),
        Err(e) => usage!("{name}: not a CSV file ({e})"),
    };
    let find = |names: &[&str]| {
        header
            .iter()
            .position(|h| names.iter().any(|n| h.eq_ignore_ascii_case(n)))
    };
    let (Some(ks), Some(ms)) = (find(&["slip", "kappa"]), find(&["mu"])) else {
        usage!("{name}: expected a header row with the columns `slip` and `mu`");
    };
    let mut points = Vec::new();
    for (i, rec) in rd.records().enumerate() {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => usage!("{name}: line {}: {e}", i + 2),
        };
        // The reader skips blank lines, so take the line it read the record
        // from, not the record's index.
        let line = rec.position().map_or(i + 2, |p| p.line() as usize);
        if rec.iter().all(|c| c.is_empty()) {
            continue;
        }
        let cell = |j: usize, col: &str| -> Result<f64> {
            let raw = rec.get(j).unwrap_or("");
            match raw.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(Error::Usage(format!(
                    "{name}: line {line}: {col} is `{raw}`; expected a finite number"
                ))),
            }
        };
        points.push((cell(ks, "slip")?, cell(ms, "mu")?));
    }
    Ok(points)
}
