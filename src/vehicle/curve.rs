//! Full-load torque curves: inline `[[rpm, torque], ...]` or a two-column
//! CSV file `rpm,torque` (header row optional) beside the vehicle file.

use super::resolve::{describe, Ctx};
use super::VehicleError;
use crate::model::powertrain::TorqueCurve;
use toml::Value;

/// One point as read, with where it came from; its name in a message and
/// the TOML path whose line it is on are written only for a message (a
/// 10,000-point curve would otherwise format 20,000 strings).
struct Point<'a> {
    rpm: f64,
    torque: f64,
    from: From<'a>,
}

#[derive(Clone, Copy)]
enum From<'a> {
    /// Element `i` (0-based) of the inline array.
    Inline(usize),
    /// A line of the CSV file.
    Csv { file: &'a str, line: u64 },
}

impl Point<'_> {
    /// "point 3", "torque.csv line 4".
    fn label(&self) -> String {
        match self.from {
            From::Inline(i) => format!("point {}", i + 1),
            From::Csv { file, line } => format!("{file} line {line}"),
        }
    }
    /// The TOML path of the value whose line names the point.
    fn located(&self, path: &str) -> String {
        match self.from {
            From::Inline(i) => format!("{path}[{i}]"),
            From::Csv { .. } => path.to_string(),
        }
    }
}

/// Reads and checks the curve at `path`; torque values are multiplied by
/// `torque_factor` (the `torque_unit` in N·m).
pub(crate) fn torque_curve(
    ctx: &Ctx,
    v: &Value,
    path: &str,
    torque_factor: f64,
) -> Result<TorqueCurve, VehicleError> {
    let points = match v {
        Value::Array(a) => inline(ctx, a, path)?,
        Value::String(file) => csv_file(ctx, file, path)?,
        other => {
            return Err(ctx.invalid(
                path,
                format!(
                    "expected a torque curve [[rpm, torque], ...] or the name of a CSV file \"rpm,torque\", found {}",
                    describe(other)
                ),
            ))
        }
    };
    if points.len() < 2 {
        return Err(ctx.invalid(
            path,
            format!(
                "expected at least two points [rpm, torque], found {}",
                points.len()
            ),
        ));
    }
    for (i, p) in points.iter().enumerate() {
        if p.rpm < 0.0 {
            return Err(ctx.invalid_at(
                &p.located(path),
                path,
                format!(
                    "{}: expected an engine speed of at least 0 rpm, found {}",
                    p.label(),
                    p.rpm
                ),
            ));
        }
        if p.torque < 0.0 {
            return Err(ctx.invalid_at(
                &p.located(path),
                path,
                format!("{}: expected a torque of at least 0 (full-load torque is not negative), found {}", p.label(), p.torque),
            ));
        }
        if i > 0 && p.rpm <= points[i - 1].rpm {
            return Err(ctx.invalid_at(
                &p.located(path),
                path,
                format!(
                    "{}: engine speeds must be strictly increasing, but {} rpm follows {} rpm",
                    p.label(),
                    p.rpm,
                    points[i - 1].rpm
                ),
            ));
        }
    }
    if points.iter().all(|p| p.torque == 0.0) {
        return Err(ctx.invalid(path, "expected some positive torque, found only zeros"));
    }
    Ok(TorqueCurve::new(
        points.iter().map(|p| p.rpm).collect(),
        points.iter().map(|p| p.torque * torque_factor).collect(),
    ))
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) if f.is_finite() => Some(*f),
        _ => None,
    }
}

fn inline<'a>(ctx: &Ctx, a: &[Value], path: &str) -> Result<Vec<Point<'a>>, VehicleError> {
    let mut points = Vec::with_capacity(a.len());
    for (i, p) in a.iter().enumerate() {
        let pair = match p {
            Value::Array(xy) if xy.len() == 2 => number(&xy[0]).zip(number(&xy[1])),
            _ => None,
        };
        let Some((rpm, torque)) = pair else {
            return Err(ctx.invalid_at(
                &format!("{path}[{i}]"),
                path,
                format!(
                    "point {}: expected a pair [rpm, torque] of finite numbers, found {}",
                    i + 1,
                    describe(p)
                ),
            ));
        };
        points.push(Point {
            rpm,
            torque,
            from: From::Inline(i),
        });
    }
    Ok(points)
}

fn csv_file<'a>(ctx: &Ctx, file: &'a str, path: &str) -> Result<Vec<Point<'a>>, VehicleError> {
    let Some(base) = ctx.base_dir else {
        return Err(ctx.invalid(
            path,
            format!(
                "the torque curve names the file \"{file}\", but this vehicle was not read from a file, so there is no folder to find it in; give the curve inline as [[rpm, torque], ...]"
            ),
        ));
    };
    let full = base.join(file);
    crate::output::write::note_input(&full);
    let bytes = crate::input::read_file(&full).map_err(|e| match e {
        crate::input::ReadError::Io(source) => VehicleError::Io {
            message: format!(
                "{}: {path}: cannot read torque curve {}",
                ctx.at(path),
                full.display()
            ),
            source,
        },
        crate::input::ReadError::TooLarge => VehicleError::TooLarge {
            what: format!("{}: {path}: torque curve {}", ctx.at(path), full.display()),
        },
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(bytes.as_slice());
    let mut points = Vec::new();
    for (n, record) in reader.records().enumerate() {
        let record = record
            .map_err(|e| ctx.invalid(path, format!("{file}: not a readable CSV file ({e})")))?;
        let line = record.position().map_or(n as u64 + 1, |p| p.line());
        let parse = |s: &str| s.parse::<f64>().ok().filter(|x| x.is_finite());
        let pair = if record.len() == 2 {
            parse(&record[0]).zip(parse(&record[1]))
        } else {
            None
        };
        match pair {
            Some((rpm, torque)) => points.push(Point {
                rpm,
                torque,
                from: From::Csv { file, line },
            }),
            // The first row may be a header ("rpm,torque").
            None if n == 0 && record.len() == 2 => {}
            None => {
                let row: Vec<&str> = record.iter().collect();
                return Err(ctx.invalid(
                    path,
                    format!(
                        "{file} line {line}: expected two numbers \"rpm,torque\", found \"{}\"",
                        row.join(",")
                    ),
                ));
            }
        }
    }
    Ok(points)
}
