//! Road surfaces: peak and locked-wheel adhesion and the longitudinal Magic
//! Formula (docs/model.md §8).

/// Pacejka's Magic Formula `μ(κ) = D sin(C atan(Bκ − E(Bκ − atan Bκ)))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagicFormula {
    /// Stiffness factor `B`.
    pub b: f64,
    /// Shape factor `C`.
    pub c: f64,
    /// Peak factor `D` (the peak μ).
    pub d: f64,
    /// Curvature factor `E`.
    pub e: f64,
}

impl MagicFormula {
    /// Normalised longitudinal force `F_x / F_z` at slip `κ`.
    pub fn mu(&self, kappa: f64) -> f64 {
        let bk = self.b * kappa;
        self.d * (self.c * (bk - self.e * (bk - bk.atan())).atan()).sin()
    }
    /// Peak of the curve over `κ ∈ [0, 1]`: `(κ_peak, μ_peak)`, by a dense scan
    /// refined with golden-section search.
    pub fn peak(&self) -> (f64, f64) {
        super::numeric::maximise(|k| self.mu(k), 0.0, 1.0, 2000)
    }
}

/// A named road surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// The name `--surface` uses.
    pub name: &'static str,
    /// A one-line description.
    pub description: &'static str,
    /// Magic Formula coefficients.
    pub mf: MagicFormula,
    /// The curve's maximum `(κ, μ)`, as [`MagicFormula::peak`] finds it,
    /// kept with the coefficients so that a run does not search for it (a
    /// test holds the two equal to the bit).
    pub peak: (f64, f64),
}

impl Surface {
    /// Peak adhesion coefficient (the curve's maximum).
    pub fn peak_mu(&self) -> f64 {
        self.peak.1
    }
    /// Locked-wheel (sliding) adhesion, the curve at κ = 1.
    pub fn sliding_mu(&self) -> f64 {
        self.mf.mu(1.0)
    }
}

/// Built-in surfaces. Coefficients: MathWorks, Simscape Driveline
/// "Tire-Road Interaction (Magic Formula)", the commonly published set.
pub const SURFACES: [Surface; 4] = [
    Surface {
        name: "dry",
        description: "dry asphalt",
        mf: MagicFormula {
            b: 10.0,
            c: 1.9,
            d: 1.0,
            e: 0.97,
        },
        peak: (0.1801943946613488, 1.0),
    },
    Surface {
        name: "wet",
        description: "wet asphalt",
        mf: MagicFormula {
            b: 12.0,
            c: 2.3,
            d: 0.82,
            e: 1.0,
        },
        peak: (0.08816435819089119, 0.82),
    },
    Surface {
        name: "snow",
        description: "packed snow",
        mf: MagicFormula {
            b: 5.0,
            c: 2.0,
            d: 0.3,
            e: 1.0,
        },
        peak: (0.3114815377122396, 0.3),
    },
    Surface {
        name: "ice",
        description: "ice",
        mf: MagicFormula {
            b: 4.0,
            c: 2.0,
            d: 0.1,
            e: 1.0,
        },
        peak: (0.38935192214029934, 0.1),
    },
];

/// The default surface.
pub const DEFAULT_SURFACE: &str = "dry";

/// A built-in surface by name (case-insensitive).
pub fn surface(name: &str) -> Option<&'static Surface> {
    SURFACES.iter().find(|s| s.name.eq_ignore_ascii_case(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kept_peaks_are_the_searched_ones_to_the_bit() {
        for s in &SURFACES {
            assert_eq!(s.peak, s.mf.peak(), "{}", s.name);
        }
    }

    #[test]
    fn magic_formula_zero_slip_and_peak_equals_d_when_c_exceeds_one() {
        for s in &SURFACES {
            assert_eq!(s.mf.mu(0.0), 0.0);
            // With C > 1 the sine's argument passes π/2, so the peak is D.
            assert!(
                (s.peak_mu() - s.mf.d).abs() < 1e-9,
                "{}: {}",
                s.name,
                s.peak_mu()
            );
        }
    }

    #[test]
    fn dry_asphalt_hand_value() {
        // κ = 0.1: Bκ = 1, atan 1 = 0.785398; x = 1 − 0.97 (1 − 0.785398) = 0.791836;
        // atan x = 0.669173; 1.9 · 0.669173 = 1.271429; sin = 0.955842.
        let mu = surface("dry").unwrap().mf.mu(0.1);
        assert!((mu - 0.955_842).abs() < 2e-6, "{mu}");
    }

    #[test]
    fn sliding_is_below_peak() {
        for s in &SURFACES {
            assert!(s.sliding_mu() < s.peak_mu(), "{}", s.name);
        }
        assert!(surface("Wet").is_some() && surface("mud").is_none());
    }
}
