//! Text drawn from a glyph cache. plotters' ab_glyph backend outlines and
//! rasterises every glyph of every label it draws (each tick label, the
//! legend, the notes); a figure uses a few dozen distinct glyphs several
//! hundred times, and blends every pixel of them through the backend's
//! generic pixel call. [`Cached`] is plotters' bitmap backend with the text
//! of the embedded faces drawn by itself: each (face, size, character)
//! rasterised once, placed and blended exactly as plotters does, so the
//! pixels are the same.

use std::cell::RefCell;
use std::collections::HashMap;

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle,
};

use super::text::{dejavu_bold, dejavu_font, FONT_FAMILY};

/// One rasterised glyph: where its rows start relative to the text's top,
/// and its pixels with their coverage (only those above 0).
struct Glyph {
    y_shift: i32,
    pixels: Vec<(i32, i32, f32)>,
}

/// Rasterised glyphs by face (bold or not), size in pixels (as bits) and
/// character; `None` for a character without an outline (a space).
#[derive(Default)]
pub(super) struct GlyphCache {
    glyphs: HashMap<(bool, u64, char), Option<Glyph>>,
}

impl GlyphCache {
    fn glyph(&mut self, face: &FontRef<'static>, bold: bool, size: f64, c: char) -> Option<&Glyph> {
        self.glyphs
            .entry((bold, size.to_bits(), c))
            .or_insert_with(|| rasterise(face, size, c))
            .as_ref()
    }
}

/// The glyph of `c` at `size` as plotters' ab_glyph backend draws it: the
/// outline at the origin, its rows shifted by half the size plus the top
/// of its pixel bounds.
fn rasterise(face: &FontRef<'static>, size: f64, c: char) -> Option<Glyph> {
    let font = face.as_scaled(size as f32);
    let outlined = font.outline_glyph(font.scaled_glyph(c))?;
    let y_shift = ((size as f32) / 2.0 + outlined.px_bounds().min.y) as i32;
    let mut pixels = Vec::new();
    outlined.draw(|x, y, a| {
        if a > 0.0 {
            pixels.push((x as i32, y as i32, a));
        }
    });
    Some(Glyph { y_shift, pixels })
}

/// plotters' bitmap backend on a borrowed RGB buffer, with the text of the
/// embedded faces drawn from a [`GlyphCache`] straight into the buffer;
/// every other primitive goes to a [`BitMapBackend`] on the same buffer.
pub(super) struct Cached<'a, 'c> {
    buf: &'a mut [u8],
    size: (u32, u32),
    cache: &'c RefCell<GlyphCache>,
}

type Error = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

impl<'a, 'c> Cached<'a, 'c> {
    pub(super) fn new(
        buf: &'a mut [u8],
        size: (u32, u32),
        cache: &'c RefCell<GlyphCache>,
    ) -> Cached<'a, 'c> {
        Cached { buf, size, cache }
    }

    /// plotters' backend for one primitive (it only borrows the buffer).
    fn bitmap(&mut self) -> BitMapBackend<'_> {
        BitMapBackend::with_buffer(self.buf, self.size)
    }
}

/// Pixel (x, y) of `buf` blended towards `rgb` by `alpha`, exactly as
/// plotters' bitmap backend blends a pixel (`RGBPixel::draw_pixel`): opaque
/// from 255/256, else by `⌊256 alpha⌋ / 256` in integers.
fn blend_pixel(buf: &mut [u8], w: u32, (x, y): (i32, i32), rgb: (u8, u8, u8), alpha: f64) {
    let i = 3 * (y as usize * w as usize + x as usize);
    let px = &mut buf[i..i + 3];
    if alpha >= 1.0 - 1.0 / 256.0 {
        px.copy_from_slice(&[rgb.0, rgb.1, rgb.2]);
    } else if alpha > 0.0 {
        // floor, as alpha is positive.
        let a = (alpha * 256.0) as u64;
        for (p, v) in px.iter_mut().zip([rgb.0, rgb.1, rgb.2]) {
            if v > *p {
                *p += (u64::from(v - *p) * a / 256) as u8;
            } else {
                *p -= (u64::from(*p - v) * a / 256) as u8;
            }
        }
    }
}

impl DrawingBackend for Cached<'_, '_> {
    type ErrorType = Error;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Error>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Error>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap().draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap().draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap()
            .draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap().draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap().draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap().fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Error>> {
        self.bitmap().blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), DrawingErrorKind<Error>> {
        let ((x0, y0), (x1, y1)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        Ok(((x1 - x0) as u32, (y1 - y0) as u32))
    }

    /// plotters' own text drawing (the default of `DrawingBackend` with
    /// its ab_glyph font data), the glyphs taken from the cache.
    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Error>> {
        let bold = match style.style() {
            FontStyle::Normal => false,
            FontStyle::Bold => true,
            _ => return self.bitmap().draw_text(text, style, pos),
        };
        let face = if bold { dejavu_bold() } else { dejavu_font() };
        let (Some(face), true) = (face, style.family().as_str() == FONT_FAMILY) else {
            return self.bitmap().draw_text(text, style, pos);
        };
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.size;
        let size = style.size();
        let scaled = face.as_scaled(size as f32);
        let mut cache = self.cache.borrow_mut();
        let mut x_shift = 0f32;
        let mut prev = None;
        for c in text.chars() {
            // As plotters does: the kerning of the pair, by glyph ids.
            if let Some(pc) = prev {
                x_shift += scaled.kern(scaled.glyph_id(pc), scaled.glyph_id(c));
            }
            prev = Some(c);
            if let Some(g) = cache.glyph(face, bold, size, c) {
                let xs = x_shift as i32;
                for &(gx, gy, a) in &g.pixels {
                    let (x, y) = trans.transform(gx + xs + dx - min_x, gy + g.y_shift + dy - min_y);
                    let (x, y) = (pos.0 + x, pos.1 + y);
                    if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                        blend_pixel(self.buf, w, (x, y), color.rgb, color.alpha * a as f64);
                    }
                }
            }
            x_shift += scaled.h_advance(scaled.glyph_id(c));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    use plotters::style::FontTransform;

    use crate::output::plot::raster::text::{bold_font, ensure_font, font};

    const LABELS: [&str; 4] = [
        "0.25 km/h",
        "Tractive force \u{2013} AVAV To",
        "force (kN)",
        "187 km/h",
    ];

    /// Draws labels as the diagrams do (anchors, bold, the rotated y-axis
    /// name, text running off the image), on `buf` through `backend`.
    fn labels<B: DrawingBackend>(backend: B) {
        let area = backend.into_drawing_area();
        area.fill(&WHITE).unwrap();
        let styles = [
            font(19.0)
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Top)),
            bold_font(30.0)
                .color(&RGBColor(31, 119, 180))
                .pos(Pos::new(HPos::Center, VPos::Center)),
            font(22.0)
                .transform(FontTransform::Rotate270)
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
            font(19.0)
                .color(&BLACK.mix(0.6))
                .pos(Pos::new(HPos::Right, VPos::Bottom)),
        ];
        for (i, style) in styles.iter().enumerate() {
            for (j, text) in LABELS.iter().enumerate() {
                let at = (40 + 97 * j as i32 - 30, 30 + 61 * i as i32);
                area.draw_text(text, style, at).unwrap();
            }
        }
        area.present().unwrap();
    }

    #[test]
    fn cached_text_has_the_pixels_plotters_draws() {
        ensure_font().unwrap();
        let (w, h) = (360u32, 260u32);
        let mut plain = vec![0u8; (w * h * 3) as usize];
        labels(BitMapBackend::with_buffer(&mut plain, (w, h)));
        let cache = RefCell::new(GlyphCache::default());
        let mut cached = vec![0u8; (w * h * 3) as usize];
        labels(Cached::new(&mut cached, (w, h), &cache));
        assert!(
            plain.iter().filter(|&&v| v < 128).count() > 2000,
            "no text drawn"
        );
        assert!(plain == cached, "cached glyphs differ from plotters' own");
        // Each glyph was rasterised once per face and size: three of
        // those (19 px regular twice, 30 px bold, 22 px regular) times the
        // distinct characters, against 4 x 52 characters drawn.
        let mut chars: Vec<char> = LABELS.concat().chars().collect();
        chars.sort_unstable();
        chars.dedup();
        assert_eq!(cache.borrow().glyphs.len(), 3 * chars.len());
    }
}
