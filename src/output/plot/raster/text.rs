//! Text: the embedded DejaVu Sans faces, registered with plotters'
//! ab_glyph backend; labels with the characters the font lacks replaced;
//! text measured and cut to a width.

use std::sync::OnceLock;

use plotters::prelude::*;

use super::PlotError;

pub(super) const FONT_FAMILY: &str = "sans-serif";

/// Characters of `text` that the embedded font cannot draw. Labels are
/// drawn with these replaced by `?`.
#[cfg(test)]
pub(crate) fn missing_glyphs(text: &str) -> Vec<char> {
    use ab_glyph::Font;
    let Some(font) = dejavu_font() else {
        return text.chars().collect();
    };
    let mut missing: Vec<char> = Vec::new();
    for c in text.chars() {
        if font.glyph_id(c).0 == 0 && !missing.contains(&c) {
            missing.push(c);
        }
    }
    missing
}

pub(super) fn dejavu_font() -> Option<&'static ab_glyph::FontRef<'static>> {
    static FONT: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| ab_glyph::FontRef::try_from_slice(dejavu::sans::regular()).ok())
        .as_ref()
}

pub(super) fn dejavu_bold() -> Option<&'static ab_glyph::FontRef<'static>> {
    static FONT: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| ab_glyph::FontRef::try_from_slice(dejavu::sans::bold()).ok())
        .as_ref()
}

/// Replace characters the font lacks, so that user-supplied names (a vehicle
/// called in CJK, an emoji) print as `?` rather than as empty boxes.
pub(super) fn drawable(text: &str) -> String {
    use ab_glyph::Font;
    match dejavu_font() {
        Some(font) => text
            .chars()
            .map(|c| if font.glyph_id(c).0 == 0 { '?' } else { c })
            .collect(),
        None => text.to_string(),
    }
}

/// Register DejaVu Sans with plotters' ab_glyph text backend, once.
pub(super) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, dejavu::sans::regular())
            .is_ok()
            && plotters::style::register_font(FONT_FAMILY, FontStyle::Bold, dejavu::sans::bold())
                .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

pub(super) fn font(px: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT_FAMILY), px, FontStyle::Normal)
}

// `FontDesc::style` keeps the glyphs already loaded, so a bold face must be
// asked for when the description is created.
pub(super) fn bold_font(px: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT_FAMILY), px, FontStyle::Bold)
}

/// `text` shortened with an ellipsis to at most `max_w` pixels in `font`,
/// so a long vehicle name in a narrow panel is cut, not clipped at the edge.
pub(super) fn fit_width(text: String, max_w: u32, font: &FontDesc<'_>) -> String {
    let width = |t: &str| font.box_size(t).map(|(w, _)| w).unwrap_or(0);
    if width(&text) <= max_w {
        return text;
    }
    let mut chars: Vec<char> = text.chars().collect();
    // No glyph is narrower than 4 px at the sizes used: start from there.
    chars.truncate(max_w as usize / 4 + 1);
    while !chars.is_empty() {
        chars.pop();
        let cut: String = chars.iter().collect::<String>().trim_end().to_string() + "\u{2026}";
        if width(&cut) <= max_w {
            return cut;
        }
    }
    String::new()
}

pub(super) fn text_width(text: &str, px: f64) -> u32 {
    font(px).box_size(text).map(|(w, _)| w).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_titles_are_cut_to_the_panel_with_an_ellipsis() {
        ensure_font().unwrap();
        let f = bold_font(30.0);
        let short = fit_width("Braking".into(), 600, &f);
        assert_eq!(short, "Braking");
        let long = "Brake-force distribution \u{2013} A very long vehicle name indeed".to_string();
        let cut = fit_width(long.clone(), 600, &f);
        assert!(cut.ends_with('\u{2026}') && cut.len() < long.len(), "{cut}");
        assert!(f.box_size(&cut).unwrap().0 <= 600);
        assert_eq!(fit_width(long, 0, &f), "");
    }
}
