//! Labels placed where nothing else is: the curves' end labels (pushed apart vertically and kept
//! in the plot's height and clear of the page's buttons) and the notes inside a plot (onset,
//! marked phase, engine orders), each put at the first of its candidate places that is free.

use super::{de, font, Sheet, R};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The size [backing px] of `text` in `style` (the backend's estimate: in the browser the canvas's
/// measureText, `web::canvas`).
fn text_size<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: &TextStyle) -> R<(i32, i32)> {
    let (w, h) = area.estimate_text_size(text, style).map_err(de)?;
    Ok((w as i32, h as i32))
}

/// A rectangle in backing pixels: left, top, right, bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
}

impl Rect {
    /// The plot area of a chart.
    pub fn of_plot<DB: DrawingBackend, CT: CoordTranslate>(chart: &ChartContext<'_, DB, CT>) -> Rect {
        let (x, y) = chart.plotting_area().get_pixel_range();
        Rect { left: x.start, top: y.start, right: x.end, bottom: y.end }
    }

    fn overlap(&self, o: &Rect) -> i64 {
        let w = (self.right.min(o.right) - self.left.max(o.left)).max(0) as i64;
        let h = (self.bottom.min(o.bottom) - self.top.max(o.top)).max(0) as i64;
        w * h
    }

    fn grown(&self, by: i32) -> Rect {
        Rect { left: self.left - by, top: self.top - by, right: self.right + by, bottom: self.bottom + by }
    }
}

/// A curve's end: backing-pixel position, label and colour.
pub type End = (i32, i32, String, RGBColor);

/// A text to place: the text, its size [pt] and colour.
pub struct Note<'a> {
    pub text: &'a str,
    pub size: f64,
    pub color: RGBColor,
}

/// The labels of one figure placed so far.
pub struct Labels {
    taken: Vec<Rect>,
    /// Drawn points a note had better not cover, but may, rather than shrink or leave the plot.
    points: Vec<Rect>,
    /// Air kept around every label [backing px].
    pad: i32,
}

impl Labels {
    /// No label yet; the page's buttons over the top right of `sheet` are taken.
    pub fn new<DB: DrawingBackend>(sheet: &Sheet<DB>) -> Labels {
        let (w, _) = sheet.root.dim_in_pixel();
        let mut taken = Vec::new();
        if sheet.tools_height > 0.0 {
            let left = w as i32 - (sheet.reserve - 4.0 * sheet.s).round() as i32;
            taken.push(Rect { left, top: 0, right: w as i32, bottom: sheet.tools_height.round() as i32 });
        }
        Labels { taken, points: Vec::new(), pad: (2.0 * sheet.s).round() as i32 }
    }

    /// Mark `r` as taken.
    pub fn take(&mut self, r: Rect) {
        self.taken.push(r);
    }

    /// Mark the dots of radius `r` at the backing-pixel points `pts` as taken (the drawn roots,
    /// which a note should not cover).
    pub fn take_points(&mut self, pts: impl Iterator<Item = (i32, i32)>, r: i32) {
        self.points.extend(pts.map(|(x, y)| Rect { left: x - r, top: y - r, right: x + r, bottom: y + r }));
    }

    /// The box of `text` in `style` anchored at `at` by `pos`.
    fn bounds<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: &TextStyle, at: (i32, i32), pos: Pos) -> R<Rect> {
        Ok(Self::box_at(text_size(area, text, style)?, at, pos))
    }

    /// The box of size (`w`, `h`) anchored at `at` by `pos`.
    fn box_at((w, h): (i32, i32), at: (i32, i32), pos: Pos) -> Rect {
        let left = match pos.h_pos {
            HPos::Left => at.0,
            HPos::Right => at.0 - w,
            HPos::Center => at.0 - w / 2,
        };
        let top = match pos.v_pos {
            VPos::Top => at.1,
            VPos::Bottom => at.1 - h,
            VPos::Center => at.1 - h / 2,
        };
        Rect { left, top, right: left + w, bottom: top + h }
    }

    fn clash(&self, r: &Rect) -> i64 {
        let r = r.grown(self.pad);
        self.taken.iter().map(|t| r.overlap(t)).sum()
    }

    /// Draw `note` at the first of `candidates` (anchor point and anchor) whose box lies within
    /// `within` and clear of every label taken, covering the fewest drawn points; failing that,
    /// the same with the box slid sideways into `within`, then at smaller sizes (down to 9 pt);
    /// if none is clear, where it overlaps least (the earlier on a tie). The box is taken.
    /// Returns the candidate's index and the box.
    pub fn place<DB: DrawingBackend>(
        &mut self,
        sheet: &Sheet<DB>,
        note: &Note,
        candidates: &[((i32, i32), Pos)],
        within: Rect,
    ) -> R<(usize, Rect)> {
        // ((overlap with labels and outside `within`, with points), candidate, box, anchor point, anchor, size)
        struct Spot((i64, i64), usize, Rect, (i32, i32), Pos, f64);
        let mut best: Option<Spot> = None;
        let mut size = note.size;
        loop {
            // Measured once per size: the box only moves between the candidates.
            let measured = text_size(&sheet.root, note.text, &font(size, sheet.s, &note.color))?;
            for (k, &(at, pos)) in candidates.iter().enumerate() {
                let r = Self::box_at(measured, at, pos);
                // Slid sideways into `within` (keeping its height), when it sticks out.
                let shift = if r.left < within.left {
                    within.left - r.left
                } else if r.right > within.right {
                    (within.right - r.right).max(within.left - r.left)
                } else {
                    0
                };
                for (r, at) in [(r, at), (Rect { left: r.left + shift, right: r.right + shift, ..r }, (at.0 + shift, at.1))] {
                    // Outside `within` counts as overlapping all that is outside.
                    let out = (r.right - r.left) as i64 * (r.bottom - r.top) as i64 - r.overlap(&within);
                    let cost = (self.clash(&r) + out, self.points.iter().map(|p| r.overlap(p)).sum());
                    if best.as_ref().is_none_or(|b| cost < b.0) {
                        best = Some(Spot(cost, k, r, at, pos, size));
                    }
                }
            }
            // A place clear of the labels at this size: the one covering the fewest points.
            if size <= 9.0 || best.as_ref().is_some_and(|b| b.0 .0 == 0) {
                break;
            }
            size = (size - 1.5).max(9.0);
        }
        let Some(Spot(_, k, r, at, pos, size)) = best else { return Ok((0, within)) };
        sheet.root.draw(&Text::new(note.text.to_string(), at, font(size, sheet.s, &note.color).pos(pos))).map_err(de)?;
        self.take(r);
        Ok((k, r))
    }

    /// Draw `note` at `at` by `pos` only where it is clear of every label taken (then taken).
    pub fn place_if_clear<DB: DrawingBackend>(&mut self, sheet: &Sheet<DB>, note: &Note, at: (i32, i32), pos: Pos) -> R<bool> {
        let style = font(note.size, sheet.s, &note.color);
        let r = Self::bounds(&sheet.root, note.text, &style, at, pos)?;
        if self.clash(&r) > 0 {
            return Ok(false);
        }
        sheet.root.draw(&Text::new(note.text.to_string(), at, style.pos(pos))).map_err(de)?;
        self.take(r);
        Ok(true)
    }

    /// Labels (`size` pt) at the right end of the curves, pushed apart vertically so they do not
    /// overlap, within the height of `plot` (or down to the sheet's bottom when they need more
    /// room) and below the page's buttons; their boxes are taken (and returned).
    pub fn end_labels<DB: DrawingBackend>(&mut self, sheet: &Sheet<DB>, mut ends: Vec<End>, size: f64, plot: Rect) -> R<Vec<Rect>> {
        let s = sheet.s;
        let gap = ((size + 2.0) * s).round() as i32;
        let half = gap / 2;
        let dx = (5.0 * s) as i32;
        // Below anything taken in the labels' column (the buttons).
        let column_left = ends.iter().map(|e| e.0 + dx).min().unwrap_or(plot.right);
        let column = Rect { left: column_left, top: 0, right: sheet.root.dim_in_pixel().0 as i32, bottom: plot.bottom };
        let top = self.taken.iter().filter(|t| t.overlap(&column) > 0).map(|t| t.bottom).fold(plot.top, i32::max) + half;
        let n = ends.len() as i32;
        let bottom =
            if top + (n - 1).max(0) * gap <= plot.bottom - half { plot.bottom - half } else { sheet.root.dim_in_pixel().1 as i32 - half };
        ends.sort_by_key(|e| e.1);
        for i in 0..ends.len() {
            let floor = if i == 0 { top } else { ends[i - 1].1 + gap };
            ends[i].1 = ends[i].1.max(floor);
        }
        if let Some(last) = ends.last() {
            let over = last.1 - bottom;
            if over > 0 {
                for e in ends.iter_mut() {
                    e.1 -= over;
                }
                // Pushed up past the top: spread from the top again, as far as the bottom allows.
                for i in 0..ends.len() {
                    let floor = if i == 0 { top } else { ends[i - 1].1 + gap };
                    ends[i].1 = ends[i].1.max(floor.min(bottom));
                }
            }
        }
        let pos = Pos::new(HPos::Left, VPos::Center);
        let mut boxes = Vec::new();
        for (x, y, label, color) in ends {
            let style = font(size, s, &color);
            let r = Self::bounds(&sheet.root, &label, &style, (x + dx, y), pos)?;
            sheet.root.draw(&Text::new(label, (x + dx, y), style.pos(pos))).map_err(de)?;
            self.take(r);
            boxes.push(r);
        }
        Ok(boxes)
    }
}
