//! The road and the air the vehicle drives in (docs/model.md §1).

/// Operating conditions of one calculation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Road {
    /// Grade `G = tan θ`; positive uphill.
    pub grade: f64,
    /// Peak tyre–road adhesion coefficient μ.
    pub mu: f64,
    /// Headwind speed, m/s (negative = tailwind).
    pub wind: f64,
}

impl Road {
    /// Level, still air, adhesion `mu`.
    pub fn level(mu: f64) -> Road {
        Road {
            grade: 0.0,
            mu,
            wind: 0.0,
        }
    }
    /// The same road on another grade.
    pub fn with_grade(self, grade: f64) -> Road {
        Road { grade, ..self }
    }
    /// `(sin θ, cos θ)`, exact (no small-angle approximation), from
    /// `tan θ = G`: `sin θ = G / √(1 + G²)`, `cos θ = 1 / √(1 + G²)`, which
    /// costs one square root instead of three transcendental functions in
    /// the inner loops.
    pub fn sin_cos(&self) -> (f64, f64) {
        let c = 1.0 / self.grade.mul_add(self.grade, 1.0).sqrt();
        (self.grade * c, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_from_the_grade_equal_the_trigonometric_ones() {
        for g in [0.0, 0.05, -0.03, 0.12, 0.3, -0.6, 2.0] {
            let (s, c) = Road::level(1.0).with_grade(g).sin_cos();
            let (s0, c0) = g.atan().sin_cos();
            assert!((s - s0).abs() < 1e-15 && (c - c0).abs() < 1e-15, "{g}");
        }
    }
}
