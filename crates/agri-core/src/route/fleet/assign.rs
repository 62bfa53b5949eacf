//! Who sprays what: the single aircraft's spray lines shared out among bands of the field.
//!
//! A band is the field between two cut heights of the sweep frame (driving direction +x). Cuts
//! lie between neighbouring swath rows, so every row (a line of constant height) belongs to one
//! band, and the strips of two bands' rows meet along the cut without overlapping. A headland
//! loop runs across the cuts; it is cut so that each stretch of it goes with the rows its strip
//! overlaps (see `loops`), which leaves no strip of one band overlapping a strip of another
//! (exactly on straight edges, by slivers at the loop's corners).
//!
//! The pieces are then grouped into *runs*: consecutive pieces (in the single aircraft's flight
//! order) of one band, with the turns and transits between them, which one aircraft flies as
//! they are.

use super::loops::{self, RowStrip, Rows};
use crate::geom::{dist, SweepFrame};
use crate::path::{Segment, SegmentKind};
use geo::Coord;

/// A spray line whose vertices' heights (sweep frame) differ by less than this is a swath row,
/// m: round-off of the rotation to the local frame and back.
const ROW_FLAT_M: f64 = 1e-6;
/// A row is shared only this far from its ends at least, m: no sliver of spray line.
const SHARE_END_KEEP_M: f64 = 0.05;
/// Rows further apart than this many spray widths are not neighbours: the cut between them goes
/// half a width above the lower one.
const NEIGHBOUR_ROWS_WIDTHS: f64 = 1.5;
/// Legs of a loop probed to find which side of it the field is.
const SIDE_PROBES: usize = 64;

/// A run of the single aircraft's path that one aircraft flies as it is: from a spray line to a
/// spray line, all of one band.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Run {
    /// Its segments in flight order (vehicle 0).
    pub segments: Vec<Segment>,
    /// Its band (0 at the bottom).
    pub band: usize,
}

impl Run {
    /// Where it starts.
    pub fn start(&self) -> Option<Coord<f64>> {
        self.segments.first().and_then(|s| s.points.first().copied())
    }

    /// Where it ends.
    pub fn end(&self) -> Option<Coord<f64>> {
        self.segments.last().and_then(|s| s.points.last().copied())
    }

    /// The run flown backwards.
    pub fn reversed(&self) -> Vec<Segment> {
        self.segments
            .iter()
            .rev()
            .map(|s| Segment { points: s.points.iter().rev().copied().collect(), ..s.clone() })
            .collect()
    }
}

/// True for a spray line of constant height in `frame` (a swath row, or a piece of one).
fn is_row(pts: &[Coord<f64>], frame: SweepFrame) -> bool {
    let mut ys = pts.iter().map(|&c| frame.to_sweep(c).y);
    let Some(first) = ys.next() else { return false };
    ys.all(|y| (y - first).abs() <= ROW_FLAT_M * first.abs().max(1.0))
}

/// The heights where bands may be cut: between neighbouring swath rows of `segments`, sorted.
pub(super) fn cut_heights(segments: &[Segment], frame: SweepFrame, width: f64) -> Vec<f64> {
    let mut ys: Vec<f64> = segments
        .iter()
        .filter(|s| s.kind == SegmentKind::Spray && is_row(&s.points, frame))
        .filter_map(|s| s.points.first().map(|&c| frame.to_sweep(c).y))
        .collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup_by(|a, b| (*a - *b).abs() <= 0.01 * width);
    ys.windows(2)
        .map(|w| if w[1] - w[0] <= NEIGHBOUR_ROWS_WIDTHS * width { 0.5 * (w[0] + w[1]) } else { w[0] + 0.5 * width })
        .collect()
}

/// Which band a height lies in, for the sorted cut heights `cuts`.
fn band_of(y: f64, cuts: &[f64]) -> usize {
    cuts.partition_point(|c| *c < y)
}

/// A cut between two bands: the line at height `y` (sweep frame), and the row just above it
/// shared at `x`: its part left of `x` goes to the band below (−∞: none of it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cut {
    /// Height of the cut line.
    pub y: f64,
    /// Where the row just above the line is shared.
    pub x: f64,
}

/// Which band the part of a row at height `y` around `x` belongs to.
fn row_band(y: f64, x: f64, cuts: &[Cut], width: f64) -> usize {
    cuts.iter().filter(|c| y > c.y && !(y < c.y + width && x < c.x)).count()
}

/// Where to share the row(s) just above height `y` so that the share `f` (0 to 1) of their
/// length lies to the left: a sweep-frame x (−∞ for f = 0).
pub(super) fn share_x(segments: &[Segment], frame: SweepFrame, width: f64, y: f64, f: f64) -> f64 {
    if f <= 0.0 {
        return f64::NEG_INFINITY;
    }
    let mut spans: Vec<(f64, f64)> = segments
        .iter()
        .filter(|s| s.kind == SegmentKind::Spray && is_row(&s.points, frame))
        .filter_map(|s| {
            let (a, b) = (frame.to_sweep(*s.points.first()?), frame.to_sweep(*s.points.last()?));
            (a.y > y && a.y < y + width).then(|| (a.x.min(b.x), a.x.max(b.x)))
        })
        .collect();
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = spans.iter().map(|s| s.1 - s.0).sum();
    let mut want = f.min(1.0) * total;
    for (x0, x1) in &spans {
        if want <= x1 - x0 {
            return x0 + want;
        }
        want -= x1 - x0;
    }
    f64::INFINITY
}

/// A row's pieces (local metres, in flight order) either side of the cuts' shares, each with its
/// band.
fn row_pieces(pts: &[Coord<f64>], frame: SweepFrame, cuts: &[Cut], width: f64) -> Vec<(Vec<Coord<f64>>, usize)> {
    let sweep: Vec<Coord<f64>> = pts.iter().map(|&c| frame.to_sweep(c)).collect();
    let y = sweep.first().map_or(0.0, |p| p.y);
    // Share points strictly inside the row, in flight order.
    let (x_first, x_last) = (sweep.first().map_or(0.0, |p| p.x), sweep.last().map_or(0.0, |p| p.x));
    let (lo, hi) = (x_first.min(x_last), x_first.max(x_last));
    let mut xs: Vec<f64> = cuts
        .iter()
        .filter(|c| y > c.y && y < c.y + width && c.x > lo + SHARE_END_KEEP_M && c.x < hi - SHARE_END_KEEP_M)
        .map(|c| c.x)
        .collect();
    if x_last < x_first {
        xs.sort_by(|a, b| b.total_cmp(a));
    } else {
        xs.sort_by(f64::total_cmp);
    }
    xs.dedup();
    let mut out = Vec::new();
    let mut cur = vec![pts[0]];
    let mut xi = 0;
    for i in 0..pts.len().saturating_sub(1) {
        let (a, b) = (sweep[i], sweep[i + 1]);
        while let Some(&x) = xs.get(xi) {
            let inside = (a.x - x) * (b.x - x) < 0.0;
            if !inside {
                break;
            }
            let t = (x - a.x) / (b.x - a.x);
            let p = Coord { x: pts[i].x + t * (pts[i + 1].x - pts[i].x), y: pts[i].y + t * (pts[i + 1].y - pts[i].y) };
            cur.push(p);
            out.push(std::mem::replace(&mut cur, vec![p]));
            xi += 1;
        }
        cur.push(pts[i + 1]);
    }
    out.push(cur);
    out.into_iter()
        .filter(|p| p.len() >= 2)
        .map(|p| {
            let m =
                frame.to_sweep(Coord { x: 0.5 * (p[0].x + p[p.len() - 1].x), y: 0.5 * (p[0].y + p[p.len() - 1].y) });
            let band = row_band(y, m.x, cuts, width);
            (p, band)
        })
        .collect()
}

/// Which side of the polyline `pts` (local metres) the field lies on: +1 left, −1 right, 0
/// unknown. Probes `probe` metres either side of sampled legs; `outside` tells a point outside
/// the sprayable side (out of the free space, or in a no-spray zone).
fn field_side(pts: &[Coord<f64>], probe: f64, outside: &dyn Fn(Coord<f64>) -> bool) -> f64 {
    let n = pts.len().saturating_sub(1);
    if n == 0 {
        return 0.0;
    }
    let step = n.div_ceil(SIDE_PROBES).max(1);
    let mut vote = 0i64;
    for i in (0..n).step_by(step) {
        let (a, b) = (pts[i], pts[i + 1]);
        let l = dist(a, b);
        if l <= 0.0 {
            continue;
        }
        let left = Coord { x: -(b.y - a.y) / l, y: (b.x - a.x) / l };
        let mid = Coord { x: 0.5 * (a.x + b.x), y: 0.5 * (a.y + b.y) };
        let l_out = outside(Coord { x: mid.x + probe * left.x, y: mid.y + probe * left.y });
        let r_out = outside(Coord { x: mid.x - probe * left.x, y: mid.y - probe * left.y });
        match (l_out, r_out) {
            (false, true) => vote += 1,
            (true, false) => vote -= 1,
            _ => {}
        }
    }
    (vote.signum()) as f64
}

/// True for a spray line that is not a swath row of `frame`: a headland loop (or another part's
/// line, driven in another direction), which [`loops::cut`] shares out.
fn is_loop(s: &Segment, frame: SweepFrame) -> bool {
    s.kind == SegmentKind::Spray && !is_row(&s.points, frame)
}

/// The loops of the single aircraft's path, with what [`runs`] needs of them for any set of cuts:
/// which side of each the field lies on, and their stretches and the overlaps between them
/// ([`loops::Stretches`]). None of it changes with the cuts, so it is made once per fleet plan.
pub(super) struct Loops {
    /// Which side of each loop the field lies on (see [`field_side`]), in flight order.
    sides: Vec<f64>,
    /// The loops walked in stretches, in flight order.
    stretches: loops::Stretches,
}

impl Loops {
    /// The loops of `segments` (flight order) in the sweep frame `frame`, spray width `width`;
    /// `probe` and `outside` find the field's side of each (see [`field_side`]).
    pub fn new(
        segments: &[Segment],
        frame: SweepFrame,
        width: f64,
        probe: f64,
        outside: &dyn Fn(Coord<f64>) -> bool,
    ) -> Self {
        let pts: Vec<&[Coord<f64>]> = segments.iter().filter(|s| is_loop(s, frame)).map(|s| &s.points[..]).collect();
        let sides = pts.iter().map(|p| field_side(p, probe, outside)).collect();
        Loops { sides, stretches: loops::Stretches::new(&pts, frame, width) }
    }
}

/// The single aircraft's `segments` (flight order) shared out among the bands cut at the sorted
/// heights `cuts`: its runs, in flight order, and the area each cut leaves sprayed by both bands
/// it separates, m² (see [`loops::residual`]). `loops`: the loops of the same `segments`.
pub(super) fn runs(
    segments: &[Segment],
    frame: SweepFrame,
    width: f64,
    cuts: &[Cut],
    loops: &Loops,
) -> (Vec<Run>, Vec<f64>) {
    let heights: Vec<f64> = cuts.iter().map(|c| c.y).collect();
    let (Some(first), Some(last)) = (
        segments.iter().position(|s| s.kind == SegmentKind::Spray),
        segments.iter().rposition(|s| s.kind == SegmentKind::Spray),
    ) else {
        return (Vec::new(), vec![0.0; cuts.len()]);
    };
    let work = &segments[first..=last];
    // Every row's strip, with its band.
    // Every row's pieces, with their bands.
    let row_parts: Vec<Option<Vec<(Vec<Coord<f64>>, usize)>>> = work
        .iter()
        .map(|s| {
            (s.kind == SegmentKind::Spray && is_row(&s.points, frame))
                .then(|| row_pieces(&s.points, frame, cuts, width))
        })
        .collect();
    let rows = Rows::new(
        row_parts
            .iter()
            .flatten()
            .flatten()
            .filter_map(|(pts, band)| {
                let (a, b) = (frame.to_sweep(*pts.first()?), frame.to_sweep(*pts.last()?));
                Some(RowStrip { y: a.y, x0: a.x.min(b.x), x1: a.x.max(b.x), band: *band })
            })
            .collect(),
        0.5 * width,
    );
    // The loops, cut all together (they may overlap each other).
    let loop_idx: Vec<usize> = (0..work.len()).filter(|&i| is_loop(&work[i], frame)).collect();
    // A stretch of loop that overlaps nothing goes by the height of its strip's inner edge.
    let heights = &heights;
    let fallbacks: Vec<Box<dyn Fn(Coord<f64>, usize) -> usize + '_>> = loops
        .stretches
        .sweeps()
        .zip(&loops.sides)
        .map(|(sweep, &side)| {
            Box::new(move |p: Coord<f64>, leg: usize| -> usize {
                // The stretch's leg, or its last point where `leg` runs past the end.
                let (Some(&a), Some(&b)) = (sweep.get(leg).or(sweep.last()), sweep.get(leg + 1).or(sweep.last()))
                else {
                    return band_of(p.y, heights);
                };
                let l = dist(a, b);
                let ny = if l > 0.0 { (b.x - a.x) / l } else { 0.0 };
                band_of(p.y + side * 0.5 * width * ny, heights)
            }) as Box<dyn Fn(Coord<f64>, usize) -> usize + '_>
        })
        .collect();
    let fb_refs: Vec<&dyn Fn(Coord<f64>, usize) -> usize> = fallbacks.iter().map(|f| f.as_ref()).collect();
    let loop_pts: Vec<&[Coord<f64>]> = loop_idx.iter().map(|&i| &work[i].points[..]).collect();
    let cut_loops = if cuts.is_empty() {
        loop_pts.iter().map(|p| vec![(p.to_vec(), 0)]).collect()
    } else {
        loops::cut(&loops.stretches, &rows, &fb_refs)
    };
    let residual = loops::residual(&cut_loops, frame, width, &rows, cuts.len());
    let mut cut_loops = cut_loops.into_iter();
    let mut out: Vec<Run> = Vec::new();
    let mut pending: Vec<Segment> = Vec::new();
    let push_spray = |out: &mut Vec<Run>, pending: &mut Vec<Segment>, pts: Vec<Coord<f64>>, band: usize| {
        let seg = Segment { kind: SegmentKind::Spray, vehicle: 0, sortie: 0, points: pts, rate_l_ha: None };
        match out.last_mut() {
            Some(run) if run.band == band => {
                run.segments.append(pending);
                run.segments.push(seg);
            }
            _ => {
                pending.clear();
                out.push(Run { segments: vec![seg], band });
            }
        }
    };
    for (s, parts) in work.iter().zip(row_parts) {
        if s.kind != SegmentKind::Spray {
            pending.push(s.clone());
        } else if let Some(parts) = parts {
            for (pts, band) in parts {
                push_spray(&mut out, &mut pending, pts, band);
            }
        } else {
            for (pts, band) in cut_loops.next().unwrap_or_default() {
                push_spray(&mut out, &mut pending, pts, band);
            }
        }
    }
    (out, residual)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn the_field_side_of_a_loop() {
        // A square loop 2.5 m inside a 100 × 100 field, counter-clockwise: the field is on the left.
        let pts = vec![c(2.5, 2.5), c(97.5, 2.5), c(97.5, 97.5), c(2.5, 97.5), c(2.5, 2.5)];
        let outside = |p: Coord<f64>| !(0.0..=100.0).contains(&p.x) || !(0.0..=100.0).contains(&p.y);
        assert_eq!(field_side(&pts, 7.5, &outside), 1.0);
        let reversed: Vec<Coord<f64>> = pts.iter().rev().copied().collect();
        assert_eq!(field_side(&reversed, 7.5, &outside), -1.0);
        assert_eq!(field_side(&pts, 7.5, &|_| false), 0.0);
    }

    #[test]
    fn a_loop_follows_the_rows_it_overlaps() {
        // A 100 × 40 field: the loop 2.5 m inside, rows 5 m apart between x = 5 and 95 (their
        // strips reach the loop's inner edge), cut at y = 20.
        let frame = SweepFrame::from_bearing(90.0);
        let seg = |kind, pts: Vec<Coord<f64>>| Segment { kind, vehicle: 0, sortie: 0, points: pts, rate_l_ha: None };
        let mut segs = vec![seg(
            SegmentKind::Spray,
            vec![c(50.0, 2.5), c(97.5, 2.5), c(97.5, 37.5), c(2.5, 37.5), c(2.5, 2.5), c(50.0, 2.5)],
        )];
        for r in 0..6 {
            let y = 7.5 + 5.0 * r as f64;
            segs.push(seg(SegmentKind::Transit, vec![c(5.0, y - 5.0), c(5.0, y)]));
            segs.push(seg(SegmentKind::Spray, vec![c(5.0, y), c(95.0, y)]));
        }
        let outside = |p: Coord<f64>| !(0.0..=100.0).contains(&p.x) || !(0.0..=40.0).contains(&p.y);
        let loops = Loops::new(&segs, frame, 5.0, 7.5, &outside);
        let (rs, res) = runs(&segs, frame, 5.0, &[Cut { y: 20.0, x: f64::NEG_INFINITY }], &loops);
        assert!(res[0] < 1e-6, "{res:?}");
        // The loop in four pieces (bottom and lower sides, the upper sides and top, then the
        // lower left side and bottom again), the rows in two runs.
        let bands: Vec<usize> = rs.iter().map(|r| r.band).collect();
        assert_eq!(bands, vec![0, 1, 0, 1], "{rs:?}");
        // The right side is cut at the cut height (its inner edge is parallel to the cut's normal).
        let end = rs[0].end().unwrap();
        assert!((end.x - 97.5).abs() < 1e-9 && (end.y - 20.0).abs() < 0.05, "{end:?}");
    }

    #[test]
    fn rows_go_to_their_band_and_runs_keep_their_turns() {
        let frame = SweepFrame::from_bearing(90.0);
        let seg = |kind, pts: Vec<Coord<f64>>| Segment { kind, vehicle: 0, sortie: 0, points: pts, rate_l_ha: None };
        let mut segs = Vec::new();
        for r in 0..4 {
            let y = 2.5 + 5.0 * r as f64;
            let (a, b) = if r % 2 == 0 { (0.0, 50.0) } else { (50.0, 0.0) };
            if r > 0 {
                segs.push(seg(SegmentKind::Turn, vec![c(a, y - 5.0), c(a, y)]));
            }
            segs.push(seg(SegmentKind::Spray, vec![c(a, y), c(b, y)]));
        }
        let cuts = cut_heights(&segs, frame, 5.0);
        assert_eq!(cuts, vec![5.0, 10.0, 15.0]);
        let never = |_: Coord<f64>| false;
        let loops = Loops::new(&segs, frame, 5.0, 7.5, &never);
        let cut = |y: f64| Cut { y, x: f64::NEG_INFINITY };
        let (rs, res) = runs(&segs, frame, 5.0, &[cut(10.0)], &loops);
        assert_eq!(res, vec![0.0]);
        assert_eq!(rs.len(), 2);
        assert_eq!((rs[0].band, rs[0].segments.len()), (0, 3), "two rows and the turn between");
        assert_eq!((rs[1].band, rs[1].segments.len()), (1, 3));
        assert_eq!(rs[1].start(), Some(c(0.0, 12.5)));
        // Sharing the row above the cut at x = 20: its left part (flown leftwards, so last)
        // goes below. Row 2 runs 0 → 50: its first 20 m go to band 0.
        let x = share_x(&segs, frame, 5.0, 10.0, 0.4);
        assert!((x - 20.0).abs() < 1e-9, "{x}");
        let (rs, _) = runs(&segs, frame, 5.0, &[Cut { y: 10.0, x }], &loops);
        let sprays: Vec<(usize, f64)> = rs
            .iter()
            .flat_map(|r| {
                r.segments
                    .iter()
                    .filter(|s| s.kind == SegmentKind::Spray)
                    .map(move |s| (r.band, crate::geom::polyline_length(&s.points)))
            })
            .collect();
        assert_eq!(sprays.len(), 5, "{sprays:?}");
        let below: f64 = sprays.iter().filter(|s| s.0 == 0).map(|s| s.1).sum();
        assert!((below - 120.0).abs() < 1e-9, "{below}");
    }
}
