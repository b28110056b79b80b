//! ISO metric tyre size designations (`195/65R15`, `P225/60R15`,
//! `LT265/70R17`, `225/45 ZR17 94W`) and the radius they imply.

use crate::units::INCH;

/// Section width, aspect ratio and rim diameter of a tyre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreSize {
    /// Section width, mm.
    pub width_mm: f64,
    /// Sidewall height over width, percent.
    pub aspect_pct: f64,
    /// Rim diameter, inches.
    pub rim_in: f64,
}

impl TyreSize {
    /// Reads an ISO metric designation: an optional service prefix (`P`,
    /// `LT`, `ST`, `T`), `width/aspect`, the construction (`R`, with an
    /// optional speed letter as in `ZR`; `D` or `B` for bias), the rim
    /// diameter in inches, and an optional service description (load index
    /// and speed symbol, `94W`, `121/118S`). Case and spaces are free.
    pub fn parse(text: &str) -> Option<TyreSize> {
        // Spaces may stand between the parts, but the one after the rim
        // diameter is what separates it from the load index ("R17 94W").
        let s = text.trim().to_ascii_uppercase();
        let mut rest = s.as_str();
        for prefix in ["LT", "ST", "P", "T"] {
            if let Some(r) = rest.strip_prefix(prefix) {
                rest = r;
                break;
            }
        }
        let (width, r) = take_number(rest.trim_start(), false)?;
        let r = r.trim_start().strip_prefix('/')?;
        let (aspect, r) = take_number(r.trim_start(), false)?;
        let r = r.trim_start();
        let r = if let Some(r) = r
            .strip_prefix('R')
            .or_else(|| r.strip_prefix('D'))
            .or_else(|| r.strip_prefix('B'))
        {
            r
        } else {
            // A speed letter before R (ZR, VR, HR: the older marking).
            let mut c = r.chars();
            let letter = c.next()?;
            if !letter.is_ascii_alphabetic() {
                return None;
            }
            c.as_str().strip_prefix('R')?
        };
        let (rim, r) = take_number(r.trim_start(), true)?;
        let r = r.trim();
        if !(r.is_empty() || is_service_description(r)) {
            return None;
        }
        if width > 0.0 && aspect > 0.0 && rim > 0.0 {
            Some(TyreSize {
                width_mm: width,
                aspect_pct: aspect,
                rim_in: rim,
            })
        } else {
            None
        }
    }

    /// Unloaded radius `r = rim/2 + width · aspect`, m (docs/model.md §3). The
    /// loaded, rolling radius is a few percent smaller; give
    /// `rolling_radius` where it is known.
    pub fn unloaded_radius(&self) -> f64 {
        self.rim_in * INCH / 2.0 + self.width_mm / 1000.0 * self.aspect_pct / 100.0
    }
}

/// A leading decimal number (digits, with a fraction if `fraction`) and the rest.
fn take_number(s: &str, fraction: bool) -> Option<(f64, &str)> {
    let mut end = s.bytes().take_while(u8::is_ascii_digit).count();
    if end == 0 {
        return None;
    }
    if fraction && s[end..].starts_with('.') {
        let more = s[end + 1..].bytes().take_while(u8::is_ascii_digit).count();
        if more > 0 {
            end += 1 + more;
        }
    }
    Some((s[..end].parse().ok()?, &s[end..]))
}

/// `94W`, `(94W)`, `121/118S`: load index (or two) and one speed symbol.
fn is_service_description(s: &str) -> bool {
    let s = s
        .strip_prefix('(')
        .and_then(|r| r.strip_suffix(')'))
        .unwrap_or(s);
    let digits = |t: &str| !t.is_empty() && t.len() <= 3 && t.bytes().all(|b| b.is_ascii_digit());
    let Some(symbol) = s.chars().last() else {
        return false;
    };
    if !symbol.is_ascii_alphabetic() {
        return false;
    }
    let load = &s[..s.len() - 1];
    match load.split_once('/') {
        Some((a, b)) => digits(a) && digits(b),
        None => digits(load),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn radius(s: &str) -> f64 {
        TyreSize::parse(s)
            .unwrap_or_else(|| panic!("{s}"))
            .unloaded_radius()
    }

    #[test]
    fn designations() {
        // 15 in / 2 = 0.1905 m; 0.195 × 0.65 = 0.12675 m
        assert!((radius("195/65R15") - 0.31725).abs() < 1e-12);
        // 0.1905 + 0.225 × 0.60 = 0.3255
        assert!((radius("P225/60R15") - 0.3255).abs() < 1e-12);
        // 17 in / 2 = 0.2159; 0.265 × 0.70 = 0.1855 → 0.4014
        assert!((radius("LT265/70R17") - 0.4014).abs() < 1e-12);
        // 0.2159 + 0.225 × 0.45 = 0.2159 + 0.10125 = 0.31715
        assert!((radius("225/45 ZR17 94W") - 0.31715).abs() < 1e-12);
        assert!((radius("225/45R17 94W") - 0.31715).abs() < 1e-12);
        assert!((radius("225/45r17") - 0.31715).abs() < 1e-12);
        assert!((radius("LT265/70R17 121/118S") - 0.4014).abs() < 1e-12);
        // 16.5 in rim: 0.20955 + 0.215 × 0.85 = 0.39230
        assert!((radius("LT215/85R16.5") - 0.3923).abs() < 1e-12);
    }

    #[test]
    fn rejected() {
        for s in [
            "",
            "195/65",
            "195R15",
            "195/65R",
            "abc",
            "195/65R15 extra",
            "0/65R15",
            "195/65X15",
        ] {
            assert_eq!(TyreSize::parse(s), None, "{s}");
        }
    }
}
