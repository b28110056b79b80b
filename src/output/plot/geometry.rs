//! Geometry in data space: a series split into polylines at its gaps (and
//! into a staircase for step series), clipped to the axes (plotters clamps
//! coordinates outside a chart onto its border instead of clipping them),
//! and the polygon of a shaded area under a curve.

use super::model::Series;

/// Split a series into drawable polylines: gaps at non-finite points, the
/// staircase for step series.
pub(super) fn polylines(s: &Series) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for &(x, y) in &s.points {
        if !(x.is_finite() && y.is_finite()) {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            continue;
        }
        if s.style.step {
            if let Some(&(_, py)) = cur.last() {
                cur.push((x, py));
            }
        }
        cur.push((x, y));
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Clip segment p–q to the rectangle (Liang–Barsky); `None` when outside.
pub(super) fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    Some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
    ))
}

/// Clip a polyline to the rectangle, splitting it where it leaves.
pub(super) fn clip_polyline(
    line: &[(f64, f64)],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1;
    let mut out = Vec::new();
    if line.len() == 1 {
        if inside(line[0]) {
            out.push(vec![line[0]]);
        }
        return out;
    }
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in line.windows(2) {
        match clip_segment(w[0], w[1], xr, yr) {
            Some((a, b)) => {
                if cur.last() != Some(&a) {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// The polygon of the area between a polyline and y = 0 over `[a, b]`,
/// clipped to the x range and with y clamped to the y range.
pub(super) fn fill_polygon(
    line: &[(f64, f64)],
    (a, b): (f64, f64),
    xr: (f64, f64),
    yr: (f64, f64),
) -> Option<Vec<(f64, f64)>> {
    let a = a.max(xr.0);
    let b = b.min(xr.1);
    if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) || line.len() < 2 {
        return None;
    }
    let mut top: Vec<(f64, f64)> = Vec::new();
    for w in line.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        let (lo, hi) = (x0.min(x1), x0.max(x1));
        if hi < a || lo > b || hi == lo {
            continue;
        }
        let at = |x: f64| y0 + (y1 - y0) * (x - x0) / (x1 - x0);
        let s = lo.max(a);
        let e = hi.min(b);
        let (s, e) = if x1 >= x0 { (s, e) } else { (e, s) };
        top.push((s, at(s)));
        top.push((e, at(e)));
    }
    if top.is_empty() {
        return None;
    }
    let base = 0f64.clamp(yr.0, yr.1);
    let first_x = top[0].0;
    let last_x = top[top.len() - 1].0;
    let mut poly: Vec<(f64, f64)> = top
        .into_iter()
        .map(|(x, y)| (x, y.clamp(yr.0, yr.1)))
        .collect();
    poly.push((last_x, base));
    poly.push((first_x, base));
    Some(poly)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plot::model::Style;

    #[test]
    fn clipping_keeps_the_inside_part() {
        let r = (0.0, 10.0);
        // Crosses the top edge y = 10 at x = 5.
        let ((ax, ay), (bx, by)) = clip_segment((0.0, 0.0), (10.0, 20.0), r, r).unwrap();
        assert_eq!((ax, ay), (0.0, 0.0));
        assert!((bx - 5.0).abs() < 1e-12 && (by - 10.0).abs() < 1e-12);
        assert!(clip_segment((0.0, 11.0), (10.0, 12.0), r, r).is_none());
        // Out and back in: two pieces.
        let parts = clip_polyline(&[(0.0, 5.0), (5.0, 15.0), (10.0, 5.0)], r, r);
        assert_eq!(parts.len(), 2);
    }

    #[test]
    fn gaps_and_steps_shape_polylines() {
        let s = Series::new(
            "",
            vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 2.0), (3.0, 3.0)],
            Style::gear(1).step(),
        );
        let p = polylines(&s);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0], vec![(0.0, 1.0)]);
        // Step: hold 2 until x = 3, then rise.
        assert_eq!(p[1], vec![(2.0, 2.0), (3.0, 2.0), (3.0, 3.0)]);
    }

    #[test]
    fn fill_polygon_spans_the_requested_x() {
        let line = [(0.0, 1.0), (10.0, 11.0)];
        let poly = fill_polygon(&line, (2.0, 4.0), (0.0, 10.0), (0.0, 20.0)).unwrap();
        assert_eq!(poly, vec![(2.0, 3.0), (4.0, 5.0), (4.0, 0.0), (2.0, 0.0)]);
    }
}
