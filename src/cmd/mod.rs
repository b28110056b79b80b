//! One module per subcommand: options → core → report. What they share is
//! here: loading the vehicle, the road, the speed grid, and writing.

pub mod accel;
pub mod brake;
pub mod check;
pub mod diff;
pub mod examples;
pub mod grade;
pub mod shell;
pub mod ssd;
pub mod topspeed;
pub mod traction;
pub mod tyre;

use crate::cli::{OutputArgs, RoadArgs};
use crate::diagram::Conditions;
use crate::model::surface;
use crate::model::{Road, Vehicle};
use crate::output::plot::{self, Figure};
use crate::output::table::Output;
use crate::output::units::{Quantity, UnitSystem};
use crate::output::write;
use crate::units;
use crate::vehicle::{self, Override};
use anyhow::{anyhow, Context, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// An invalid invocation: exit status 2 (every other error is 1).
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// `Err(UsageError)` with a formatted message.
#[macro_export]
macro_rules! usage {
    ($($t:tt)*) => { return Err($crate::cmd::UsageError(format!($($t)*)).into()) };
}

/// The vehicle of a run and the stem its batch outputs are named by.
pub struct Loaded {
    pub vehicle: Vehicle,
    pub stem: String,
}

/// Loads the vehicle argument: an existing path, `-` (standard input), or
/// the name of a bundled example.
pub fn load_vehicle(arg: &str, out: &OutputArgs) -> Result<Loaded> {
    load_with(arg, &out.set)
}

/// [`load_vehicle`] with the `--set` overrides given directly.
pub fn load_with(arg: &str, set: &[String]) -> Result<Loaded> {
    let overrides = set
        .iter()
        .map(|s| Override::parse(s).map_err(|e| UsageError(e.to_string())))
        .collect::<Result<Vec<_>, _>>()?;
    let path = Path::new(arg);
    if arg == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .context("cannot read the vehicle from standard input")?;
        let vehicle = vehicle::parse(&text, "<stdin>", None, &overrides)?;
        return Ok(Loaded {
            vehicle,
            stem: "stdin".into(),
        });
    }
    if path.is_dir() {
        usage!(
            "{arg}: is a folder; expected a vehicle file (TOML) or the name of a bundled example"
        );
    }
    if path.exists() {
        let vehicle = vehicle::load(path, &overrides)?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "vehicle".into());
        return Ok(Loaded { vehicle, stem });
    }
    if let Some(ex) = crate::examples::find(arg) {
        let vehicle = vehicle::parse(ex.text, &format!("{}.toml", ex.name), None, &overrides)?;
        return Ok(Loaded {
            vehicle,
            stem: ex.name.to_string(),
        });
    }
    usage!(
        "{arg}: no such vehicle file, and no bundled example of that name (`vperf examples` lists them: {})",
        crate::examples::names().join(", ")
    )
}

/// The road of a run: adhesion from `--mu` or `--surface` (default dry),
/// `--grade`, `--wind`.
pub fn road(args: &RoadArgs, units_out: UnitSystem) -> Result<Road> {
    let mu = match (args.mu, &args.surface) {
        (Some(mu), _) => {
            if !(mu.is_finite() && mu > 0.0 && mu <= 2.0) {
                usage!("--mu: expected an adhesion coefficient in (0, 2], found {mu}");
            }
            mu
        }
        (None, name) => {
            let name = name.as_deref().unwrap_or(surface::DEFAULT_SURFACE);
            match surface::surface(name) {
                Some(s) => s.peak_mu(),
                None => usage!(
                    "--surface: unknown surface `{name}`; expected one of {}",
                    surface::SURFACES
                        .iter()
                        .map(|s| s.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }
        }
    };
    let grade = match &args.grade {
        Some(g) => units::parse_grade(g).map_err(|e| UsageError(format!("--grade: {e}")))?,
        None => 0.0,
    };
    let wind = match &args.wind {
        Some(w) => units::parse_speed(w, speed_unit(units_out))
            .map_err(|e| UsageError(format!("--wind: {e}")))?,
        None => 0.0,
    };
    Ok(Road { grade, mu, wind })
}

/// The unit a bare speed on the command line means: km/h, or mph with `--units us`.
pub fn speed_unit(u: UnitSystem) -> units::SpeedUnit {
    match u {
        UnitSystem::Si => units::SpeedUnit::Kmh,
        UnitSystem::Us => units::SpeedUnit::Mph,
    }
}

/// A list of grades, `0,5,-3,2deg` → fractions `G`.
pub fn grade_list(option: &str, list: &str) -> Result<Vec<f64>> {
    let grades: Vec<f64> = list
        .split(',')
        .map(|s| units::parse_grade(s.trim()).map_err(|e| UsageError(format!("{option}: {e}"))))
        .collect::<Result<_, _>>()?;
    // Two grades with one column name would give a CSV with a repeated
    // header and JSON rows with a repeated key.
    for (i, g) in grades.iter().enumerate() {
        if grades[..i]
            .iter()
            .any(|h| grade_label(*h) == grade_label(*g))
        {
            usage!("{option}: the grade {} % is given twice", grade_label(*g));
        }
    }
    Ok(grades)
}

/// `--step` as a speed in display units (km/h or mph): a bare number is in
/// them already, a value with a unit (`5km/h`, `2mph`) is converted.
pub fn step_option(text: &str, units_out: UnitSystem) -> Result<f64> {
    let si = units::parse_speed(text, speed_unit(units_out))
        .map_err(|e| UsageError(format!("--step: {e}")))?;
    let step = Quantity::Speed.convert(si, units_out);
    if !(step.is_finite() && step > 0.0) {
        usage!("--step: expected a positive speed step, found {text}");
    }
    Ok(step)
}

/// The speed grid 0, step, 2 step, … up to `end` (m/s), the step given in
/// display units (km/h or mph).
pub fn speed_grid(step_display: f64, end: f64, units_out: UnitSystem) -> Result<Vec<f64>> {
    if !(step_display.is_finite() && step_display > 0.0) {
        usage!("--step: expected a positive speed step, found {step_display}");
    }
    let step = Quantity::Speed.to_si(step_display, units_out);
    let n = (end / step + 1e-9).floor() as usize;
    if n > 1_000_000 {
        usage!(
            "the speed grid from 0 to {:.4e} in steps of {step_display} would have more than a million rows; expected a larger --step (or a smaller speed range)",
            Quantity::Speed.convert(end, units_out)
        );
    }
    // Multiply rather than accumulate so grid values are exact multiples.
    Ok((0..=n)
        .map(|k| Quantity::Speed.to_si(step_display * k as f64, units_out))
        .collect())
}

/// A grade as it appears in a column name: percent, sign kept, at most two
/// decimals (`resistance_-3pct_N`, `ssd_2.5pct_m`).
pub fn grade_label(grade: f64) -> String {
    let s = format!("{:.2}", grade * 100.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Builds a command's diagram; called only when a plot is asked for, so a
/// run without `--plot` or `--out-dir` draws nothing and loads no font.
pub type DiagramFn<'a> = &'a dyn Fn() -> Figure;

/// The road conditions of a run, described for diagram titles.
pub fn conditions(args: &RoadArgs, road: &Road, units_out: UnitSystem) -> Conditions {
    let surface = match args.mu {
        Some(_) => None,
        None => Some(
            args.surface
                .as_deref()
                .and_then(surface::surface)
                .map_or(surface::DEFAULT_SURFACE, |s| s.name)
                .to_string(),
        ),
    };
    Conditions {
        surface,
        mu: road.mu,
        grade: road.grade,
        wind: road.wind,
        units: units_out,
    }
}

/// Writes a command's result (a typed result as
/// [`crate::output::table::Exported`], or accel's legacy
/// [`crate::output::report::Report`]) as the output options ask: CSV or JSON to `-o` or
/// standard output, the diagram to `--plot`, and in batch mode
/// `<stem>-<command>.csv`, `.json` and `.png` into `--out-dir`.
///
/// Every file is staged (written to a temporary sibling) before any is
/// renamed into place, so a run that fails on one output (a plot folder
/// that does not exist) leaves no file at all, and nothing on standard
/// output either.
pub fn emit(
    report: &dyn Output,
    out: &OutputArgs,
    stem: &str,
    diagram: Option<DiagramFn<'_>>,
) -> Result<()> {
    if let Some(p) = &out.plot {
        let png = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if !png {
            usage!(
                "--plot: {}: expected a file name ending in .png (vperf writes PNG only)",
                p.display()
            );
        }
    }
    let batch = match &out.out_dir {
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
            Some(dir.join(format!("{stem}-{}", report.command())))
        }
        None => None,
    };
    let with_ext = |base: &Path, ext: &str| {
        let mut name = base.as_os_str().to_owned();
        name.push(format!(".{ext}"));
        PathBuf::from(name)
    };

    // One file named twice would be written twice, the second silently
    // replacing the first: compare the names as absolute paths.
    let same = |a: &Path, b: &Path| match (std::path::absolute(a), std::path::absolute(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    };
    if let (Some(o), Some(p)) = (
        out.output.as_ref().filter(|p| p.as_os_str() != "-"),
        &out.plot,
    ) {
        if same(o, p) {
            usage!(
                "-o and --plot name the same file {}; expected two different files",
                p.display()
            );
        }
    }
    let mut plots: Vec<PathBuf> = out.plot.iter().cloned().collect();
    if let (Some(base), Some(_)) = (&batch, diagram) {
        let png = with_ext(base, "png");
        if !plots.iter().any(|p| same(p, &png)) {
            plots.push(png);
        }
    }
    let mut staged = Vec::new();
    if let Some(first) = plots.first() {
        let Some(build) = diagram else {
            usage!("--plot: the {} command has no diagram", report.command());
        };
        let mut fig = build();
        fig.size = out.plot_size;
        let png = plot::render_png_bytes(&fig)
            .map_err(|e| anyhow!("cannot draw the plot {}: {e}", first.display()))?;
        for p in &plots {
            staged.push(
                write::stage(p, |w| w.write_all(&png))
                    .with_context(|| format!("cannot write the plot {}", p.display()))?,
            );
        }
    }

    let body = |w: &mut dyn std::io::Write| {
        if out.json {
            report.write_json(w)
        } else {
            report.write_csv(w)
        }
    };
    let to_file: Option<&PathBuf> = out.output.as_ref().filter(|p| p.as_os_str() != "-");
    if let Some(base) = &batch {
        let csv = with_ext(base, "csv");
        staged.push(
            write::stage(&csv, |w| report.write_csv(w))
                .with_context(|| format!("cannot write {}", csv.display()))?,
        );
        let json = with_ext(base, "json");
        staged.push(
            write::stage(&json, |w| report.write_json(w))
                .with_context(|| format!("cannot write {}", json.display()))?,
        );
    } else if let Some(p) = to_file {
        staged
            .push(write::stage(p, body).with_context(|| format!("cannot write {}", p.display()))?);
    }
    for s in staged {
        let path = s.path().to_path_buf();
        s.commit()
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if batch.is_none() && to_file.is_none() {
        write::stdout(body).context("cannot write to standard output")?;
    }
    Ok(())
}
