//! The curve stroker: anti-aliased lines, dashes and dots at sub-pixel
//! positions on an RGB buffer (plotters' wide lines are polygons on integer
//! vertices and look ragged).

/// Anti-aliased strokes on an RGB buffer. Coverage of one stroke is
/// collected first (the maximum over its segments, so joints are not
/// painted twice) and then blended once.
pub(super) struct Raster<'a> {
    buf: &'a mut [u8],
    w: usize,
    h: usize,
    cov: Vec<f32>,
    touched: Vec<usize>,
}

impl<'a> Raster<'a> {
    pub(super) fn new(buf: &'a mut [u8], w: usize, h: usize) -> Raster<'a> {
        Raster {
            buf,
            w,
            h,
            cov: vec![0.0; w * h],
            touched: Vec::new(),
        }
    }

    /// A polyline `width` pixels wide; `dash` = (on, off) lengths.
    pub(super) fn stroke(
        &mut self,
        pts: &[(f64, f64)],
        width: f64,
        dash: Option<(f64, f64)>,
        rgb: (u8, u8, u8),
    ) {
        let r = width / 2.0;
        match dash {
            None => {
                if pts.len() == 1 {
                    self.cover_segment(pts[0], pts[0], r);
                }
                for seg in pts.windows(2) {
                    self.cover_segment(seg[0], seg[1], r);
                }
            }
            Some((on, off)) => {
                // Walk the line, alternating `on` pixels drawn and `off`
                // skipped, the pattern running on across vertices.
                let mut drawing = true;
                let mut left = on;
                for seg in pts.windows(2) {
                    let (a, b) = (seg[0], seg[1]);
                    let len = (b.0 - a.0).hypot(b.1 - a.1);
                    let mut t = 0.0;
                    while len - t > 1e-9 {
                        let step = left.min(len - t);
                        if drawing {
                            let p = lerp(a, b, t / len);
                            let q = lerp(a, b, (t + step) / len);
                            self.cover_segment(p, q, r);
                        }
                        t += step;
                        left -= step;
                        if left <= 1e-9 {
                            drawing = !drawing;
                            left = if drawing { on } else { off };
                        }
                    }
                }
            }
        }
        self.flush(rgb);
    }

    /// Round dots of radius `r` every `spacing` pixels along a polyline.
    pub(super) fn dots(&mut self, pts: &[(f64, f64)], spacing: f64, r: f64, rgb: (u8, u8, u8)) {
        let mut next = 0.0;
        let mut walked = 0.0;
        if pts.len() == 1 {
            self.cover_segment(pts[0], pts[0], r);
        }
        for seg in pts.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let len = (b.0 - a.0).hypot(b.1 - a.1);
            while next <= walked + len {
                let p = if len > 0.0 {
                    lerp(a, b, (next - walked) / len)
                } else {
                    a
                };
                self.cover_segment(p, p, r);
                next += spacing;
            }
            walked += len;
        }
        self.flush(rgb);
    }

    /// Coverage of a capsule of radius `r` around segment a–b, pixel centres
    /// at integer coordinates; long segments go in pieces so the boxes
    /// scanned stay small.
    fn cover_segment(&mut self, a: (f64, f64), b: (f64, f64), r: f64) {
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        if !(len.is_finite() && a.0.is_finite() && a.1.is_finite()) {
            return;
        }
        let pieces = (len / 16.0).ceil().max(1.0) as usize;
        for k in 0..pieces {
            let p = lerp(a, b, k as f64 / pieces as f64);
            let q = lerp(a, b, (k + 1) as f64 / pieces as f64);
            self.cover_piece(p, q, r);
        }
    }

    fn cover_piece(&mut self, a: (f64, f64), b: (f64, f64), r: f64) {
        let reach = r + 1.0;
        let x0 = (a.0.min(b.0) - reach).floor().max(0.0);
        let x1 = (a.0.max(b.0) + reach).ceil().min(self.w as f64 - 1.0);
        let y0 = (a.1.min(b.1) - reach).floor().max(0.0);
        let y1 = (a.1.max(b.1) + reach).ceil().min(self.h as f64 - 1.0);
        if x0 > x1 || y0 > y1 {
            return;
        }
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let ll = dx * dx + dy * dy;
        for y in y0 as usize..=y1 as usize {
            for x in x0 as usize..=x1 as usize {
                let (px, py) = (x as f64, y as f64);
                let t = if ll > 0.0 {
                    (((px - a.0) * dx + (py - a.1) * dy) / ll).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = (px - a.0 - t * dx).hypot(py - a.1 - t * dy);
                // Box-filtered edge: full inside r - 0.5, none beyond r + 0.5.
                let c = (r + 0.5 - d).clamp(0.0, 1.0) as f32;
                if c > 0.0 {
                    let i = y * self.w + x;
                    if self.cov[i] == 0.0 {
                        self.touched.push(i);
                    }
                    if c > self.cov[i] {
                        self.cov[i] = c;
                    }
                }
            }
        }
    }

    fn flush(&mut self, (r, g, b): (u8, u8, u8)) {
        for &i in &self.touched {
            let a = self.cov[i];
            self.cov[i] = 0.0;
            let px = &mut self.buf[3 * i..3 * i + 3];
            for (c, v) in px.iter_mut().zip([r, g, b]) {
                *c = (*c as f32 + (v as f32 - *c as f32) * a).round() as u8;
            }
        }
        self.touched.clear();
    }
}

fn lerp(a: (f64, f64), b: (f64, f64), t: f64) -> (f64, f64) {
    (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
}
