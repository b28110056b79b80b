//! The curve stroker: anti-aliased lines, dashes and dots at sub-pixel
//! positions on an RGB buffer (plotters' wide lines are polygons on integer
//! vertices and look ragged).

/// Side of a coverage tile, in pixels (a power of two): 32 x 32 `f32`
/// values are 4 kB, one page of memory.
const TILE: usize = 32;
const TILE_SHIFT: u32 = TILE.trailing_zeros();
/// A tile not yet allocated.
const NO_TILE: u32 = u32::MAX;

/// Anti-aliased strokes on an RGB buffer. Coverage of one stroke is
/// collected first (the maximum over its segments, so joints are not
/// painted twice) and then blended once.
///
/// Coverage lives in tiles allocated where a stroke passes: a chart's
/// curves touch a few dozen tiles, where one dense buffer of the image
/// (4 MB at 1200 x 800) was faulted in page by page along every curve.
pub(super) struct Raster<'a> {
    buf: &'a mut [u8],
    w: usize,
    h: usize,
    /// Tiles across the image.
    tiles_x: usize,
    /// Per tile, row by row, its offset in `pool` divided by `TILE²`, or
    /// [`NO_TILE`].
    slot: Vec<u32>,
    /// The coverage of the allocated tiles, `TILE²` values each; zero
    /// outside the stroke being collected.
    pool: Vec<f32>,
    /// Pixels with coverage in the current stroke: index into `pool`, and
    /// into the image.
    touched: Vec<(u32, u32)>,
}

impl<'a> Raster<'a> {
    pub(super) fn new(buf: &'a mut [u8], w: usize, h: usize) -> Raster<'a> {
        let tiles_x = w.div_ceil(TILE);
        let tiles_y = h.div_ceil(TILE);
        Raster {
            buf,
            w,
            h,
            tiles_x,
            slot: vec![NO_TILE; tiles_x * tiles_y],
            // Address space for every tile, taken by the operating system
            // only where tiles are used: the pool never moves.
            pool: Vec::with_capacity(tiles_x * tiles_y * TILE * TILE),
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
        // A multiplication per pixel, not a division; 0 for a dot.
        let inv_ll = if ll > 0.0 { 1.0 / ll } else { 0.0 };
        let edge = Edge::new(r);
        let reach2 = edge.outer2;
        for y in y0 as usize..=y1 as usize {
            let py = y as f64 - a.1;
            let ty = py * dy;
            // Only the pixels of this row within reach of the segment.
            let Some((lo, hi)) = row_span(a, (dx, dy), y as f64, reach2) else {
                continue;
            };
            // Both ends clamped into the image, so never negative: a cast
            // truncates (floors) and one comparison rounds up.
            let (lo, hi) = (lo.max(x0), hi.min(x1));
            if lo > hi {
                continue;
            }
            let xa = lo as usize;
            let xb = hi as usize + usize::from((hi as usize as f64) < hi);
            let tiles = (y >> TILE_SHIFT) * self.tiles_x;
            let row = (y % TILE) * TILE;
            let mut x = xa;
            // A tile at a time, its pool offset looked up once.
            while x <= xb {
                let end = xb.min(x | (TILE - 1));
                let tile = tiles + (x >> TILE_SHIFT);
                for x in x..=end {
                    let px = x as f64 - a.0;
                    let t = ((px * dx + ty) * inv_ll).clamp(0.0, 1.0);
                    let (ex, ey) = (px - t * dx, py - t * dy);
                    let c = edge.coverage(ex * ex + ey * ey);
                    if c > 0.0 {
                        let k = self.tile(tile) + row + x % TILE;
                        let old = self.pool[k];
                        if old == 0.0 {
                            self.touched.push((k as u32, (y * self.w + x) as u32));
                        }
                        if c > old {
                            self.pool[k] = c;
                        }
                    }
                }
                x = end + 1;
            }
        }
    }

    /// The offset in `pool` of tile `tile`, allocated on first use.
    #[inline]
    fn tile(&mut self, tile: usize) -> usize {
        if self.slot[tile] == NO_TILE {
            self.slot[tile] = (self.pool.len() / (TILE * TILE)) as u32;
            self.pool.resize(self.pool.len() + TILE * TILE, 0.0);
        }
        self.slot[tile] as usize * TILE * TILE
    }

    fn flush(&mut self, (r, g, b): (u8, u8, u8)) {
        for &(k, i) in &self.touched {
            let a = std::mem::take(&mut self.pool[k as usize]);
            let i = 3 * i as usize;
            for (c, v) in self.buf[i..i + 3].iter_mut().zip([r, g, b]) {
                *c = blend(*c, v, a);
            }
        }
        self.touched.clear();
    }
}

/// How far (pixels) a point may lie off the segment that replaces it in
/// [`simplify`]: the coverage of a pixel moves by at most this much, a
/// quarter of one level of 255.
pub(super) const SIMPLIFY_PX: f64 = 1e-3;

/// Longest run of points one segment replaces (bounds the checks, which
/// look at every point of the run).
const SIMPLIFY_RUN: usize = 64;

/// `pts` without the points that lie within `eps` of a straight segment
/// joining their neighbours in order (every point of a merged run between
/// its ends, and within `eps` of the line): the stroke covers the same
/// pixels to within `eps` of a pixel, with far fewer segments where a
/// curve is straight.
pub(super) fn simplify(pts: &[(f64, f64)], eps: f64) -> Vec<(f64, f64)> {
    if pts.len() < 3 {
        return pts.to_vec();
    }
    // All of pts[i + 1..j] within eps of pts[i]–pts[j] and between its ends.
    let straight = |i: usize, j: usize| {
        let (a, b) = (pts[i], pts[j]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let ll = dx * dx + dy * dy;
        if ll <= 0.0 || !ll.is_finite() {
            return false;
        }
        let len = ll.sqrt();
        pts[i + 1..j].iter().all(|p| {
            let (px, py) = (p.0 - a.0, p.1 - a.1);
            let along = px * dx + py * dy;
            (px * dy - py * dx).abs() <= eps * len && along >= 0.0 && along <= ll
        })
    };
    let mut out = vec![pts[0]];
    let mut i = 0;
    while i + 1 < pts.len() {
        let mut j = i + 1;
        while j + 1 < pts.len() && j + 1 - i <= SIMPLIFY_RUN && straight(i, j + 1) {
            j += 1;
        }
        out.push(pts[j]);
        i = j;
    }
    out
}

/// The x interval of row `y` within distance √`reach2` of the segment
/// from `a` along `(dx, dy)`; `None` if the row passes beyond. The capsule
/// is convex, so the interval is the union of what the row cuts from the
/// discs at both ends and from the band between them.
fn row_span(a: (f64, f64), (dx, dy): (f64, f64), y: f64, reach2: f64) -> Option<(f64, f64)> {
    let mut span: Option<(f64, f64)> = None;
    let mut join = |lo: f64, hi: f64| {
        if lo <= hi {
            span = Some(match span {
                None => (lo, hi),
                Some((l, h)) => (l.min(lo), h.max(hi)),
            });
        }
    };
    // The end discs.
    for (cx, cy) in [a, (a.0 + dx, a.1 + dy)] {
        let h2 = reach2 - (y - cy) * (y - cy);
        if h2 >= 0.0 {
            let h = h2.sqrt();
            join(cx - h, cx + h);
        }
    }
    // The band: along the segment (projection 0..=ll) and within reach of
    // its line, both linear in x on this row.
    let ll = dx * dx + dy * dy;
    if ll > 0.0 {
        let py = y - a.1;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        // 0 <= (x - a.0) dx + py dy <= ll
        if dx != 0.0 {
            let (u, v) = ((-py * dy) / dx, (ll - py * dy) / dx);
            lo = lo.max(u.min(v));
            hi = hi.min(u.max(v));
        } else if py * dy < 0.0 || py * dy > ll {
            return span;
        }
        // |(x - a.0) dy - py dx| < reach √ll
        let w = (reach2 * ll).sqrt();
        if dy != 0.0 {
            let (u, v) = ((py * dx - w) / dy, (py * dx + w) / dy);
            lo = lo.max(u.min(v));
            hi = hi.min(u.max(v));
        } else if (py * dx).abs() >= w {
            return span;
        }
        join(a.0 + lo, a.0 + hi);
    }
    span
}

/// `from` moved towards `to` by the fraction `a` (0..=1), rounded to the
/// nearest level. The result lies between the two, so it is never
/// negative and adding ½ before truncating rounds it (without a call to
/// the C library's `roundf`).
fn blend(from: u8, to: u8, a: f32) -> u8 {
    (from as f32 + (to as f32 - from as f32) * a + 0.5) as u8
}

/// The box-filtered edge of a stroke of half-width `r`: a pixel whose
/// centre is at distance d from the stroke's centre line is covered by
/// `r + ½ − d`, clamped to 0..=1 (fully inside r − ½, not at all beyond
/// r + ½). Distances come squared, so the square root is taken only in
/// the one-pixel band of the edge.
#[derive(Clone, Copy, Debug)]
struct Edge {
    r: f64,
    /// (r + ½)²: no coverage at or beyond.
    outer2: f64,
    /// (r − ½)² when r > ½: full coverage at or within; below 0 otherwise.
    inner2: f64,
}

impl Edge {
    fn new(r: f64) -> Edge {
        let inner = r - 0.5;
        Edge {
            r,
            outer2: (r + 0.5) * (r + 0.5),
            inner2: if inner > 0.0 { inner * inner } else { -1.0 },
        }
    }

    /// Coverage of a pixel whose centre is `d2` (squared) from the line.
    fn coverage(&self, d2: f64) -> f32 {
        if d2 >= self.outer2 {
            0.0
        } else if d2 <= self.inner2 {
            1.0
        } else {
            (self.r + 0.5 - d2.sqrt()).clamp(0.0, 1.0) as f32
        }
    }
}

fn lerp(a: (f64, f64), b: (f64, f64), t: f64) -> (f64, f64) {
    (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance from point p to segment a–b, the textbook way (projection
    /// clamped to the segment, then `hypot`).
    fn dist(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let ll = dx * dx + dy * dy;
        let t = if ll > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / ll).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
    }

    #[test]
    fn edge_coverage_is_the_box_filtered_edge() {
        // Closed form: clamp(r + 1/2 - d, 0, 1).
        for r in [0.375, 0.5, 1.0, 1.5, 2.25] {
            let e = Edge::new(r);
            for d in [0.0, 0.2, 0.5, 0.9, 1.0, 1.3, 1.75, 2.0, 2.5, 2.75, 3.0] {
                let want = (r + 0.5 - d).clamp(0.0, 1.0) as f32;
                let got = e.coverage(d * d);
                assert!((got - want).abs() < 1e-6, "r {r} d {d}: {got} vs {want}");
            }
        }
        // Worked values for a 3 px line (r = 1.5): full to d = 1, half at
        // 1.5, none from 2.
        let e = Edge::new(1.5);
        assert_eq!((e.coverage(1.0), e.coverage(4.0)), (1.0, 0.0));
        assert!((e.coverage(2.25) - 0.5).abs() < 1e-7);
    }

    #[test]
    fn row_spans_hold_every_pixel_within_reach() {
        // Segments of all directions and lengths (a small linear
        // congruential sequence), including a dot and axis-parallel ones.
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut cases = vec![
            ((10.3, 10.7), (10.3, 10.7)),
            ((3.2, 8.0), (30.9, 8.0)),
            ((12.5, 2.1), (12.5, 29.4)),
        ];
        for _ in 0..200 {
            let a = (40.0 * next(), 40.0 * next());
            let b = (a.0 + 24.0 * next() - 12.0, a.1 + 24.0 * next() - 12.0);
            cases.push((a, b));
        }
        let reach = 2.0f64;
        for (a, b) in cases {
            for y in -5..50 {
                let span = row_span(a, (b.0 - a.0, b.1 - a.1), y as f64, reach * reach);
                for x in -5..50 {
                    let p = (x as f64, y as f64);
                    if dist(p, a, b) < reach - 1e-9 {
                        let (lo, hi) = span.unwrap_or_else(|| panic!("{a:?}-{b:?} row {y}"));
                        assert!(lo <= p.0 && p.0 <= hi, "{a:?}-{b:?} at {p:?}: {lo}..{hi}");
                    }
                }
                // And the span is tight: its ends are within reach.
                if let Some((lo, hi)) = span {
                    for x in [lo, hi] {
                        let d = dist((x, y as f64), a, b);
                        assert!(d < reach + 1e-6, "{a:?}-{b:?} row {y}: end {x} at {d}");
                    }
                }
            }
        }
    }

    /// Black strokes on white, as darkness 0..=1 per pixel.
    fn darkness(w: usize, h: usize, draw: impl FnOnce(&mut Raster<'_>)) -> Vec<f64> {
        let mut buf = vec![255u8; w * h * 3];
        let mut raster = Raster::new(&mut buf, w, h);
        draw(&mut raster);
        drop(raster);
        buf.chunks(3).map(|p| 1.0 - p[0] as f64 / 255.0).collect()
    }

    #[test]
    fn a_horizontal_line_has_its_width_in_every_column() {
        // The box-filtered edge integrates to the width exactly: a 3 px
        // line at y = 20.3 covers rows 19..22 by 0.7, 1, 1, 0.3.
        let (w, h) = (100, 40);
        let dark = darkness(w, h, |r| {
            r.stroke(&[(10.0, 20.3), (90.0, 20.3)], 3.0, None, (0, 0, 0))
        });
        for x in 20..80 {
            let col: f64 = (0..h).map(|y| dark[y * w + x]).sum();
            assert!((col - 3.0).abs() < 4.0 / 255.0, "column {x}: {col}");
            assert!((dark[19 * w + x] - 0.7).abs() < 1.0 / 255.0);
            assert!((dark[22 * w + x] - 0.3).abs() < 1.0 / 255.0);
        }
        // Nothing beyond the round caps (radius 1.5 + 0.5 from the ends).
        assert!((0..h).all(|y| dark[y * w + 7] == 0.0 && dark[y * w + 93] == 0.0));
    }

    #[test]
    fn tiled_strokes_match_the_coverage_of_the_nearest_segment() {
        // A zig-zag across many 32 px tiles, each pixel blended once with
        // the coverage of the segment nearest to it.
        let pts: Vec<(f64, f64)> = (0..40)
            .map(|i| (3.0 + 4.9 * i as f64, 50.0 + 40.0 * ((i as f64) * 0.7).sin()))
            .collect();
        let (w, h) = (210, 100);
        let dark = darkness(w, h, |r| r.stroke(&pts, 2.5, None, (0, 0, 0)));
        for y in 0..h {
            for x in 0..w {
                let p = (x as f64, y as f64);
                let d = pts
                    .windows(2)
                    .map(|s| dist(p, s[0], s[1]))
                    .fold(f64::INFINITY, f64::min);
                let want = (1.25 + 0.5 - d).clamp(0.0, 1.0);
                let got = dark[y * w + x];
                assert!(
                    (got - want).abs() <= 1.0 / 255.0,
                    "({x}, {y}): {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn simplify_merges_straight_runs_only() {
        // 101 points on one line: its two ends remain.
        let line: Vec<(f64, f64)> = (0..=100)
            .map(|i| (i as f64, 3.0 + 0.5 * i as f64))
            .collect();
        let s = simplify(&line, 1e-3);
        assert_eq!(s.len(), 3, "{s:?}"); // runs of at most 64 segments
        assert_eq!((s[0], s[2]), (line[0], line[100]));
        // A corner stays.
        let corner = [(0.0, 0.0), (5.0, 0.0), (10.0, 0.0), (10.0, 5.0)];
        assert_eq!(
            simplify(&corner, 1e-3),
            [(0.0, 0.0), (10.0, 0.0), (10.0, 5.0)]
        );
        // Going back along the line is not straight: the turn stays.
        let back = [(0.0, 0.0), (10.0, 0.0), (4.0, 0.0)];
        assert_eq!(simplify(&back, 1e-3), back);
        // A parabola sampled every pixel: every original point is within
        // eps of the simplified polyline, and most points are kept.
        let curve: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                let x = i as f64;
                (x, 0.002 * x * x)
            })
            .collect();
        let s = simplify(&curve, 1e-3);
        assert!(s.len() > 100, "{}", s.len());
        for &p in &curve {
            let d = s
                .windows(2)
                .map(|w| dist(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 1e-3 + 1e-12, "{p:?} is {d} off");
        }
    }

    #[test]
    fn blending_rounds_to_the_nearest_level() {
        assert_eq!(blend(255, 0, 0.5), 128); // 127.5 rounds up
        assert_eq!(blend(0, 255, 0.3), 77); // 76.5
        assert_eq!(blend(200, 100, 0.0), 200);
        assert_eq!(blend(200, 100, 1.0), 100);
    }
}
