//! The chart frame every figure shares: a title fitted between the page's buttons, the margins,
//! the axis label areas, the house mesh with the axis titles and tick formatters, and (for the
//! figures the page reads with the pointer) the plot area recorded for hover read-outs.

use super::{de, px, HouseStyle, Sheet, R};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Tick labels of one axis.
pub type Ticks<'f> = &'f dyn Fn(&f64) -> String;

/// The chart a frame builds over the axis ranges `X` × `Y`.
pub type Framed<'a, DB, X, Y> = ChartContext<'a, DB, Cartesian2d<<X as AsRangedCoord>::CoordDescType, <Y as AsRangedCoord>::CoordDescType>>;

/// A chart frame: title, axis titles, tick counts and sizes [design px].
#[derive(Debug, Clone, Copy)]
pub struct Frame<'t> {
    pub title: &'t str,
    pub x_desc: &'t str,
    pub y_desc: &'t str,
    /// Title size, and the smallest it may shrink to.
    pub title_size: f64,
    pub title_min: f64,
    /// Pixels kept free each side of the title (at least the buttons' reserve).
    pub title_margin: f64,
    /// Tick label size (axis titles one point larger).
    pub label_size: f64,
    pub x_labels: usize,
    pub y_labels: usize,
    /// Grid lines across the x axis (off where the figure draws its own).
    pub x_mesh: bool,
    /// No grid at all (the tailoring map's cells).
    pub no_mesh: bool,
    /// Margins: top, left, bottom, right.
    pub margins: [f64; 4],
    /// Heights of the x label area and widths of the y label area.
    pub x_area: f64,
    pub y_area: f64,
    /// Record the plot area for the page's hover read-outs (`coords`).
    pub hover: bool,
}

impl<'t> Frame<'t> {
    /// The frame of the structural figures (fibre sweep, Campbell, modes): 16 pt title, 13 pt ticks.
    pub fn large(title: &'t str, x_desc: &'t str, y_desc: &'t str) -> Self {
        Frame {
            title,
            x_desc,
            y_desc,
            title_size: 16.0,
            title_min: 9.0,
            title_margin: 0.0,
            label_size: 13.0,
            x_labels: 8,
            y_labels: 8,
            x_mesh: true,
            no_mesh: false,
            margins: [6.0, 10.0, 8.0, 52.0],
            x_area: 46.0,
            y_area: 64.0,
            hover: true,
        }
    }

    /// The frame of the flutter and teaching figures: 15 pt title, 12 pt ticks.
    pub fn compact(title: &'t str, x_desc: &'t str, y_desc: &'t str) -> Self {
        Frame {
            title_size: 15.0,
            label_size: 12.0,
            x_labels: 7,
            y_labels: 7,
            margins: [6.0, 8.0, 6.0, 44.0],
            x_area: 42.0,
            y_area: 58.0,
            ..Frame::large(title, x_desc, y_desc)
        }
    }

    /// Build the chart on `area` of `sheet` over `x` × `y`, draw its mesh and, for `hover`,
    /// record its plot area.
    pub fn build<'a, DB, X, Y>(
        &self,
        sheet: &Sheet<DB>,
        area: &'a DrawingArea<DB, Shift>,
        x: X,
        y: Y,
        fx: Ticks<'_>,
        fy: Ticks<'_>,
    ) -> R<Framed<'a, DB, X, Y>>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let s = sheet.s;
        let [top, left, bottom, right] = self.margins;
        let title_style = sheet.fit_title(area, self.title, self.title_size, self.title_min, self.title_margin * s)?;
        let mut chart = ChartBuilder::on(area)
            .caption(self.title, title_style)
            .margin_top(px(top, s))
            .margin_left(px(left, s))
            .margin_bottom(px(bottom, s))
            .margin_right(px(right, s))
            .x_label_area_size(px(self.x_area, s))
            .y_label_area_size(px(self.y_area, s))
            .build_cartesian_2d(x, y)
            .map_err(de)?;
        let spec = chart.as_coord_spec();
        let (xs, ys) = (spec.x_spec().key_points(self.x_labels), spec.y_spec().key_points(self.y_labels));
        let (fx, fy) = (distinct_ticks(&xs, fx), distinct_ticks(&ys, fy));
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(self.x_desc)
            .y_desc(self.y_desc)
            .house_style(self.label_size, s)
            .x_labels(self.x_labels)
            .y_labels(self.y_labels)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy);
        if !self.x_mesh {
            mesh.disable_x_mesh();
        }
        if self.no_mesh {
            mesh.disable_mesh();
        }
        mesh.draw().map_err(de)?;
        if self.hover {
            sheet.remember(&chart);
        }
        Ok(chart)
    }
}

/// The tick formatter of an axis whose ticks are `keys`: the figure's own (`f`, through
/// [`tick_text`]) when it writes every tick differently, else one with as many decimals as the
/// tick step needs (scientific below 1e-6), so that no two ticks read alike (the damping axis of a
/// nearly neutral line read "0.0000" five times).
pub fn distinct_ticks<'f>(keys: &[f64], f: Ticks<'f>) -> Box<dyn Fn(&f64) -> String + 'f> {
    let own: Vec<String> = keys.iter().map(|v| tick_text(f(v))).collect();
    let mut sorted = own.clone();
    sorted.sort();
    sorted.dedup();
    if sorted.len() == own.len() {
        return Box::new(move |v| tick_text(f(v)));
    }
    let step = keys.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    if !step.is_finite() {
        return Box::new(move |v| tick_text(f(v)));
    }
    let d = (-step.log10()).ceil().max(0.0) as usize;
    if d <= 6 {
        Box::new(move |v| tick_text(format!("{v:.d$}")))
    } else {
        Box::new(move |v| if *v == 0.0 { "0".to_string() } else { format!("{v:.1e}") })
    }
}

/// A tick label without the sign of a value that rounds to zero ("−0.00" → "0.00": a tick a
/// hair below zero, such as −1e−17 in damping-ratio units, is zero at the label's precision).
pub fn tick_text(label: String) -> String {
    match label.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => label,
    }
}
