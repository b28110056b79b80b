//! Least-squares fit of the longitudinal Magic Formula
//! `μ(κ) = D sin(C atan(Bκ − E(Bκ − atan Bκ)))` to measured `(κ, μ)` points.
//!
//! The course assignment of docs/validation.md §4 tunes C, D and E by hand over
//! nested loops, with B tied to the initial slope `BCD = dμ/dκ|₀`. Here the
//! same four coefficients are found by Levenberg–Marquardt on the sum of
//! squared residuals, started where the shape of the data puts them
//! (Pacejka, *Tyre and Vehicle Dynamics*, §4.3.2):
//!
//! - `D` from the peak: the largest `|μ|`;
//! - `C` from the sliding/peak ratio: `C = 1 + (1 − (2/π) asin(μ_s/D))`,
//!   `μ_s` the value at the largest slip;
//! - `B` from the initial slope `K = BCD`: `B = K/(C D)`, `K` the
//!   least-squares slope through the origin of the points below a quarter of
//!   the peak slip, as the course assignment of docs/model.md §12 does;
//! - `E` from the position of the peak `κ_p`, where `C atan x = π/2`:
//!   `E = (Bκ_p − tan(π/(2C))) / (Bκ_p − atan(Bκ_p))`.
//!
//! `E` is otherwise free (the assignment's best fit has E = −4, docs/validation.md §4). Because the
//! squared error is not convex in the coefficients (dry asphalt's own curve
//! has a second minimum at C = 1.33, E = 0.18 with an RMS error of 0.003),
//! the fit is also started from a small grid of C and E and keeps the best
//! result.
//! [`fit_magic_formula_with_slope`] holds the initial slope at a given value
//! and fits C, D and E only (B = K/(C D)), the assignment's procedure exactly.

use super::numeric::solve_linear;
use super::surface::MagicFormula;
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;

/// Most Levenberg–Marquardt iterations of one start.
pub const MAX_ITERATIONS: usize = 500;
/// Fewest data points of a fit (four coefficients).
pub const MIN_POINTS: usize = 4;

/// The fitted curve and how well it fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MfFit {
    /// The fitted coefficients.
    pub mf: MagicFormula,
    /// `sqrt(Σ (μ_fit − μ)² / n)`.
    pub rms_residual: f64,
    /// Levenberg–Marquardt iterations of the start that won.
    pub iterations: usize,
    /// Number of data points.
    pub points: usize,
}

impl MfFit {
    /// Initial slope `dμ/dκ` at zero slip, `BCD`.
    pub fn slope(&self) -> f64 {
        self.mf.b * self.mf.c * self.mf.d
    }
}

/// Why a fit cannot be made.
#[derive(Debug, Clone, PartialEq)]
pub enum FitError {
    /// Fewer than [`MIN_POINTS`] points with distinct slip.
    TooFewPoints {
        /// How many there are.
        points: usize,
    },
    /// A slip or μ value is NaN or infinite (0-based point index).
    NonFinite {
        /// The point's index, 0-based.
        index: usize,
    },
    /// Every μ is zero: there is no curve to fit.
    NoForce,
    /// No point has a non-zero slip, so the initial slope is undefined.
    NoSlip,
    /// The points near zero slip do not rise with the slip (μ of the same
    /// sign as κ), so there is no initial slope to start from.
    NoInitialSlope,
    /// The given initial slope is not a finite positive number.
    InvalidSlope {
        /// The slope given.
        slope: f64,
    },
    /// The iteration did not reach finite coefficients.
    NoConvergence,
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FitError::TooFewPoints { points } => write!(
                f,
                "a Magic Formula fit needs at least {MIN_POINTS} points with distinct slip; found {points}"
            ),
            FitError::NonFinite { index } => {
                write!(f, "data point {} is not a finite number", index + 1)
            }
            FitError::NoForce => write!(f, "every mu value is zero: there is no curve to fit"),
            FitError::NoSlip => write!(
                f,
                "no data point has a non-zero slip: the initial slope is undefined"
            ),
            FitError::NoInitialSlope => write!(
                f,
                "the data do not rise from zero slip (mu must have the sign of the slip near zero)"
            ),
            FitError::InvalidSlope { slope } => {
                write!(f, "the initial slope is {slope}; expected a finite number above 0")
            }
            FitError::NoConvergence => {
                write!(f, "the Magic Formula fit did not converge to finite coefficients")
            }
        }
    }
}

impl std::error::Error for FitError {}

/// `μ` and its partial derivatives `(∂/∂B, ∂/∂C, ∂/∂D, ∂/∂E)` at slip `κ`.
/// With `x = (1 − E) Bκ + E atan Bκ`, `φ = atan x`, `μ = D sin(Cφ)`:
/// `∂μ/∂D = sin Cφ`, `∂μ/∂C = D φ cos Cφ`, `∂μ/∂x = D C cos Cφ / (1 + x²)`,
/// `∂x/∂B = κ (1 − E + E / (1 + B²κ²))`, `∂x/∂E = atan Bκ − Bκ`.
fn mu_and_gradient(mf: &MagicFormula, kappa: f64) -> (f64, [f64; 4]) {
    let MagicFormula { b, c, d, e } = *mf;
    let bk = b * kappa;
    let x = bk - e * (bk - bk.atan());
    let phi = x.atan();
    let (s, co) = (c * phi).sin_cos();
    let dmu_dx = d * c * co / (1.0 + x * x);
    let dx_db = kappa * (1.0 - e + e / (1.0 + bk * bk));
    let dx_de = bk.atan() - bk;
    (d * s, [dmu_dx * dx_db, d * phi * co, s, dmu_dx * dx_de])
}

/// The coefficients a parameter vector stands for: `(B, C, D, E)`, or with a
/// fixed slope `K` the vector `(C, D, E)` and `B = K / (C D)`.
#[derive(Debug, Clone, Copy)]
enum Param {
    Free,
    Slope(f64),
}

impl Param {
    fn len(self) -> usize {
        match self {
            Param::Free => 4,
            Param::Slope(_) => 3,
        }
    }
    fn coefficients(self, p: &[f64; 4]) -> MagicFormula {
        match self {
            Param::Free => MagicFormula {
                b: p[0],
                c: p[1],
                d: p[2],
                e: p[3],
            },
            Param::Slope(k) => MagicFormula {
                b: k / (p[0] * p[1]),
                c: p[0],
                d: p[1],
                e: p[2],
            },
        }
    }
    fn vector(self, mf: &MagicFormula) -> [f64; 4] {
        match self {
            Param::Free => [mf.b, mf.c, mf.d, mf.e],
            Param::Slope(_) => [mf.c, mf.d, mf.e, 0.0],
        }
    }
    /// Row of the Jacobian in this parametrisation. With `B = K/(C D)`:
    /// `dμ/dC = ∂μ/∂C − (B/C) ∂μ/∂B`, `dμ/dD = ∂μ/∂D − (B/D) ∂μ/∂B`.
    fn row(self, mf: &MagicFormula, g: [f64; 4]) -> [f64; 4] {
        match self {
            Param::Free => g,
            Param::Slope(_) => [
                g[1] - mf.b / mf.c * g[0],
                g[2] - mf.b / mf.d * g[0],
                g[3],
                0.0,
            ],
        }
    }
}

/// Sum of squared residuals.
fn cost(mf: &MagicFormula, data: &[(f64, f64)]) -> f64 {
    data.iter()
        .map(|&(k, m)| (mf.mu(k) - m).powi(2))
        .sum::<f64>()
}

/// Solves the leading `n × n` block of `a x = rhs` (n = 3 or 4).
fn solve(a: [[f64; 4]; 4], rhs: [f64; 4], n: usize) -> Option<[f64; 4]> {
    if n == 4 {
        return solve_linear(a, rhs);
    }
    let a3: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| a[i][j]));
    let x = solve_linear(a3, [rhs[0], rhs[1], rhs[2]])?;
    Some([x[0], x[1], x[2], 0.0])
}

/// Levenberg–Marquardt from `start` (Marquardt's scaling by the diagonal of
/// `JᵀJ`; the damping falls by 3 after a successful step and doubles after a
/// rejected one). Returns the coefficients, their cost and the iterations.
fn levenberg_marquardt(
    data: &[(f64, f64)],
    param: Param,
    start: MagicFormula,
) -> (MagicFormula, f64, usize) {
    let n = param.len();
    let mut p = param.vector(&start);
    let mut mf = param.coefficients(&p);
    let mut c0 = cost(&mf, data);
    if !c0.is_finite() {
        return (mf, f64::INFINITY, 0);
    }
    let mut lambda = 1e-3;
    let mut iterations = 0;
    while iterations < MAX_ITERATIONS {
        iterations += 1;
        let mut jtj = [[0.0; 4]; 4];
        let mut jtr = [0.0; 4];
        for &(k, m) in data {
            let (mu, g) = mu_and_gradient(&mf, k);
            let row = param.row(&mf, g);
            let r = mu - m;
            for i in 0..n {
                jtr[i] += row[i] * r;
                for j in 0..n {
                    jtj[i][j] += row[i] * row[j];
                }
            }
        }
        let mut improved = false;
        // Raise the damping until a step lowers the cost (or give up: the
        // point is then a minimum to the precision of the arithmetic).
        while lambda < 1e16 {
            let mut a = jtj;
            for (i, ai) in a.iter_mut().enumerate().take(n) {
                ai[i] += lambda * jtj[i][i].max(1e-12);
            }
            let rhs = [-jtr[0], -jtr[1], -jtr[2], -jtr[3]];
            if let Some(step) = solve(a, rhs, n) {
                let mut trial = p;
                for i in 0..n {
                    trial[i] += step[i];
                }
                let tmf = param.coefficients(&trial);
                let c1 = cost(&tmf, data);
                if c1.is_finite() && c1 < c0 {
                    let rel_drop = (c0 - c1) / c0.max(1e-300);
                    let small_step = (0..n).all(|i| step[i].abs() <= 1e-12 * (1.0 + p[i].abs()));
                    p = trial;
                    mf = tmf;
                    c0 = c1;
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = true;
                    if rel_drop < 1e-15 || small_step || c0 == 0.0 {
                        return (mf, c0, iterations);
                    }
                    break;
                }
            }
            lambda *= 2.0;
        }
        if !improved {
            break;
        }
    }
    (mf, c0, iterations)
}

/// Checks the data and returns `(D, κ_p, μ_s at the largest slip, slope K)`
/// estimated from it, all for the curve's positive-slip side (the formula is
/// odd in κ, so a braking point `(−κ, −μ)` counts as `(κ, μ)`).
fn shape(data: &[(f64, f64)]) -> Result<(f64, f64, f64, Option<f64>), FitError> {
    if let Some(i) = data
        .iter()
        .position(|&(k, m)| !(k.is_finite() && m.is_finite()))
    {
        return Err(FitError::NonFinite { index: i });
    }
    let mut slips: Vec<f64> = data.iter().map(|p| p.0).collect();
    slips.sort_by(f64::total_cmp);
    slips.dedup();
    if slips.len() < MIN_POINTS {
        return Err(FitError::TooFewPoints {
            points: slips.len(),
        });
    }
    if data.iter().all(|p| p.1 == 0.0) {
        return Err(FitError::NoForce);
    }
    if data.iter().all(|p| p.0 == 0.0) {
        return Err(FitError::NoSlip);
    }
    // Points folded onto κ ≥ 0.
    let folded: Vec<(f64, f64)> = data
        .iter()
        .map(|&(k, m)| if k < 0.0 { (-k, -m) } else { (k, m) })
        .collect();
    let peak = folded
        .iter()
        .copied()
        .fold((0.0, f64::MIN), |b, p| if p.1 > b.1 { p } else { b });
    let sliding = folded
        .iter()
        .copied()
        .fold((0.0, 0.0), |b, p| if p.0 > b.0 { p } else { b });
    let (d, kp) = (peak.1.max(1e-9), peak.0);
    // Initial slope through the origin from the points below a quarter of
    // the peak slip, or else from the smallest non-zero slip.
    let lin: Vec<&(f64, f64)> = folded
        .iter()
        .filter(|p| p.0 > 0.0 && p.0 <= 0.25 * kp)
        .collect();
    let slope = if lin.is_empty() {
        folded
            .iter()
            .filter(|p| p.0 > 0.0)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|p| p.1 / p.0)
    } else {
        let sxy: f64 = lin.iter().map(|p| p.0 * p.1).sum();
        let sxx: f64 = lin.iter().map(|p| p.0 * p.0).sum();
        Some(sxy / sxx)
    };
    Ok((
        d,
        kp,
        sliding.1,
        slope.filter(|k| *k > 0.0 && k.is_finite()),
    ))
}

/// The starting points of the fit: the one the data's shape gives, then a
/// small grid of shape factors C and curvatures E around it (B from the
/// slope and E from the peak position recomputed for each C). The ratio
/// formula for C assumes the curve has reached its sliding asymptote by the
/// largest slip, which a curve with E near 1 has not (dry asphalt: the
/// ratio gives C = 1.27 against 1.9), hence the grid.
fn starts(d: f64, kp: f64, mu_s: f64, slope: f64) -> Vec<MagicFormula> {
    let ratio = (mu_s / d).clamp(-1.0, 1.0);
    let c0 = (1.0 + (1.0 - 2.0 / PI * ratio.asin())).clamp(1.0, 2.5);
    let mut v = Vec::new();
    for c in [c0, 1.3, 1.6, 1.9, 2.2] {
        let b = slope / (c * d);
        let bk = b * kp;
        let e_peak = if c > 1.0 + 1e-6 && bk > 1e-9 {
            let xp = (FRAC_PI_2 / c).tan();
            ((bk - xp) / (bk - bk.atan()).max(1e-12)).clamp(-10.0, 1.0)
        } else {
            0.0
        };
        for e in [e_peak, -4.0, -1.0, 0.0, 0.5, 0.9, 1.0] {
            v.push(MagicFormula { b, c, d, e });
        }
    }
    v
}

fn best_fit(
    data: &[(f64, f64)],
    param: Param,
    starts: Vec<MagicFormula>,
) -> Result<MfFit, FitError> {
    let mut best: Option<(MagicFormula, f64, usize)> = None;
    for s in starts {
        let (mf, c, it) = levenberg_marquardt(data, param, s);
        let finite = [mf.b, mf.c, mf.d, mf.e].iter().all(|x| x.is_finite());
        if finite && c.is_finite() && best.is_none_or(|b| c < b.1) {
            best = Some((mf, c, it));
        }
    }
    let (mf, c, iterations) = best.ok_or(FitError::NoConvergence)?;
    Ok(MfFit {
        mf,
        rms_residual: (c / data.len() as f64).sqrt(),
        iterations,
        points: data.len(),
    })
}

/// Least-squares Magic Formula through `(κ, μ)` points: all four
/// coefficients free, started from the data's peak, sliding value, initial
/// slope and peak position (see the module notes).
pub fn fit_magic_formula(data: &[(f64, f64)]) -> Result<MfFit, FitError> {
    let (d, kp, mu_s, slope) = shape(data)?;
    let slope = slope.ok_or(FitError::NoInitialSlope)?;
    best_fit(data, Param::Free, starts(d, kp, mu_s, slope))
}

/// The assignment's procedure (docs/validation.md §4): the initial slope `K = BCD` held at `slope`
/// (`dμ/dκ` at zero slip), C, D and E fitted, `B = K / (C D)`.
pub fn fit_magic_formula_with_slope(data: &[(f64, f64)], slope: f64) -> Result<MfFit, FitError> {
    if !(slope.is_finite() && slope > 0.0) {
        return Err(FitError::InvalidSlope { slope });
    }
    let (d, kp, mu_s, _) = shape(data)?;
    best_fit(data, Param::Slope(slope), starts(d, kp, mu_s, slope))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::surface::SURFACES;

    /// `n + 1` points of `mf` at κ = 0, 1/n, …, 1.
    fn sample(mf: &MagicFormula, n: usize) -> Vec<(f64, f64)> {
        (0..=n)
            .map(|i| {
                let k = i as f64 / n as f64;
                (k, mf.mu(k))
            })
            .collect()
    }

    /// Deterministic noise in [−a, a] (a 64-bit LCG, Knuth's MMIX constants),
    /// so the test is reproducible without a random-number crate.
    fn noise(n: usize, a: f64, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                let u = (s >> 11) as f64 / (1u64 << 53) as f64;
                a * (2.0 * u - 1.0)
            })
            .collect()
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let mf = MagicFormula {
            b: 7.0,
            c: 1.6,
            d: 0.9,
            e: -0.5,
        };
        let (_, g) = mu_and_gradient(&mf, 0.13);
        let h = 1e-6;
        let bump = |i: usize, s: f64| {
            let mut p = [mf.b, mf.c, mf.d, mf.e];
            p[i] += s;
            MagicFormula {
                b: p[0],
                c: p[1],
                d: p[2],
                e: p[3],
            }
            .mu(0.13)
        };
        for (i, gi) in g.iter().enumerate() {
            let fd = (bump(i, h) - bump(i, -h)) / (2.0 * h);
            assert!((fd - gi).abs() < 1e-8, "parameter {i}: {fd} vs {gi}");
        }
    }

    #[test]
    fn recovers_every_built_in_surface_from_its_own_curve() {
        for s in &SURFACES {
            let data = sample(&s.mf, 100);
            let fit = fit_magic_formula(&data).unwrap();
            let (t, f) = (s.mf, fit.mf);
            for (name, want, got) in [
                ("B", t.b, f.b),
                ("C", t.c, f.c),
                ("D", t.d, f.d),
                ("E", t.e, f.e),
            ] {
                assert!(
                    ((got - want) / want).abs() < 1e-5,
                    "{}: {name} = {got}, expected {want}",
                    s.name
                );
            }
            assert!(fit.rms_residual < 1e-8, "{}: {}", s.name, fit.rms_residual);
            assert_eq!(fit.points, 101);
            assert!(fit.iterations >= 1 && fit.iterations <= MAX_ITERATIONS);
        }
    }

    #[test]
    fn recovers_the_assignments_fitted_curve() {
        // The course assignment of docs/validation.md §4: C = 1.5, D = 0.95, E = −4, and
        // B = 100 atan(3π/180) / (C D) = 100 · 0.052312 / 1.425 = 3.6710.
        let b = 100.0 * (3.0 * PI / 180.0f64).atan() / (1.5 * 0.95);
        assert!((b - 3.671).abs() < 1e-3, "{b}");
        let truth = MagicFormula {
            b,
            c: 1.5,
            d: 0.95,
            e: -4.0,
        };
        let data = sample(&truth, 50);
        let fit = fit_magic_formula(&data).unwrap();
        assert!((fit.mf.e + 4.0).abs() < 1e-5, "{:?}", fit.mf);
        assert!((fit.mf.b - b).abs() < 1e-5, "{:?}", fit.mf);
        // With the slope held at the true BCD the assignment's way gives the same.
        let held = fit_magic_formula_with_slope(&data, b * 1.5 * 0.95).unwrap();
        assert!((held.mf.c - 1.5).abs() < 1e-6, "{:?}", held.mf);
        assert!((held.mf.d - 0.95).abs() < 1e-6, "{:?}", held.mf);
        assert!((held.slope() - b * 1.425).abs() < 1e-9);
    }

    #[test]
    fn noisy_data_fit_is_at_least_as_good_as_the_truth() {
        let truth = SURFACES[1].mf; // wet
        let clean = sample(&truth, 80);
        let a = 0.02; // uniform noise: σ = a/√3 = 0.011547
        let data: Vec<(f64, f64)> = clean
            .iter()
            .zip(noise(clean.len(), a, 42))
            .map(|(&(k, m), n)| (k, m + n))
            .collect();
        let fit = fit_magic_formula(&data).unwrap();
        let truth_rms = (cost(&truth, &data) / data.len() as f64).sqrt();
        // Least squares: the fitted curve cannot be worse than the curve
        // that made the data, and with 4 free coefficients of 81 points it
        // cannot absorb much of the noise either.
        assert!(
            fit.rms_residual <= truth_rms,
            "{} > {truth_rms}",
            fit.rms_residual
        );
        assert!(fit.rms_residual > 0.8 * truth_rms, "{}", fit.rms_residual);
        let sigma = a / 3f64.sqrt();
        assert!((truth_rms / sigma - 1.0).abs() < 0.25, "{truth_rms}");
        // The curve's features are recovered to the noise level.
        let (kp, mp) = fit.mf.peak();
        let (tk, tm) = truth.peak();
        assert!((mp - tm).abs() < 0.01, "peak {mp} vs {tm}");
        assert!((kp - tk).abs() < 0.02, "peak slip {kp} vs {tk}");
        assert!((fit.mf.mu(1.0) - truth.mu(1.0)).abs() < 0.02);
    }

    #[test]
    fn braking_side_points_fit_the_same_odd_curve() {
        let truth = SURFACES[0].mf;
        let data: Vec<(f64, f64)> = sample(&truth, 40)
            .into_iter()
            .map(|(k, m)| (-k, -m))
            .collect();
        let fit = fit_magic_formula(&data).unwrap();
        assert!((fit.mf.d - 1.0).abs() < 1e-5 && (fit.mf.b - 10.0).abs() < 1e-4);
    }

    #[test]
    fn degenerate_data_are_errors() {
        let few = [(0.0, 0.0), (0.1, 0.9), (0.2, 1.0)];
        assert_eq!(
            fit_magic_formula(&few),
            Err(FitError::TooFewPoints { points: 3 })
        );
        // Four rows but only three distinct slips.
        let dup = [(0.0, 0.0), (0.1, 0.9), (0.1, 0.91), (0.2, 1.0)];
        assert_eq!(
            fit_magic_formula(&dup),
            Err(FitError::TooFewPoints { points: 3 })
        );
        let zero: Vec<(f64, f64)> = (0..10).map(|i| (i as f64 / 10.0, 0.0)).collect();
        assert_eq!(fit_magic_formula(&zero), Err(FitError::NoForce));
        let nan = [(0.0, 0.0), (0.1, f64::NAN), (0.2, 1.0), (0.3, 0.9)];
        assert_eq!(
            fit_magic_formula(&nan),
            Err(FitError::NonFinite { index: 1 })
        );
        assert_eq!(
            fit_magic_formula(&[]),
            Err(FitError::TooFewPoints { points: 0 })
        );
        let data = sample(&SURFACES[0].mf, 20);
        assert_eq!(
            fit_magic_formula_with_slope(&data, 0.0),
            Err(FitError::InvalidSlope { slope: 0.0 })
        );
        // Negative forces on positive slip only: no positive initial slope.
        let neg: Vec<(f64, f64)> = sample(&SURFACES[0].mf, 20)
            .into_iter()
            .map(|(k, m)| (k, -m))
            .collect();
        assert_eq!(fit_magic_formula(&neg), Err(FitError::NoInitialSlope));
    }
}
