//! The page's canvases: a figure drawn on the `<canvas>` of an id (plotters-canvas), what the
//! drawing recorded kept for `plot_texts` and `plot_coords`, and the last figure of each canvas
//! kept with its arguments so that `plot_svg` can draw it again as SVG.

use crate::figures::{self as plot, Figure, Sheet, R};
use plotters::prelude::IntoDrawingArea;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind};
use plotters_canvas::CanvasBackend;
use std::cell::RefCell;
use std::collections::HashMap;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// The normal line height of the page's sans-serif font, in font sizes (what a span of the text
/// measures in Chromium).
const LINE_HEIGHT: f64 = 1.17;

/// plotters' canvas backend measuring texts with the canvas's `measureText`. plotters' own estimate
/// adds a span to the page and reads its size, which lays the whole page out again (about 1 ms
/// each; a σ-slider redraw measured eight of them, 7 ms). Width: measureText, rounded up; height:
/// the font's normal line height, as the span gave.
struct MeasuringCanvas {
    inner: CanvasBackend,
    context: CanvasRenderingContext2d,
}

/// plotters-canvas's error type (not exported by name).
type CanvasError = <CanvasBackend as DrawingBackend>::ErrorType;

/// A text measureText could not measure.
#[derive(Debug)]
struct MeasureError(String);

impl std::fmt::Display for MeasureError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "measureText failed: {}", self.0)
    }
}

impl std::error::Error for MeasureError {}

impl DrawingBackend for MeasuringCanvas {
    type ErrorType = CanvasError;
    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.present()
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.fill_polygon(vert, style)
    }
    fn draw_text<S: BackendTextStyle>(&mut self, text: &str, style: &S, pos: BackendCoord) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_text(text, style, pos)
    }
    fn estimate_text_size<S: BackendTextStyle>(&self, text: &str, style: &S) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        // the font string of plotters-canvas's draw_text
        self.context.set_font(&format!("{} {}px {}", style.style().as_str(), style.size(), style.family().as_str()));
        let metrics = self.context.measure_text(text).map_err(|e| DrawingErrorKind::FontError(Box::new(MeasureError(format!("{e:?}")))))?;
        let width = metrics.width();
        Ok((width.ceil() as u32, (style.size() * LINE_HEIGHT).round() as u32))
    }
    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.blit_bitmap(pos, size, src)
    }
}

thread_local! {
    /// The last figure drawn on each canvas, by id.
    static LAST: RefCell<HashMap<String, Figure>> = RefCell::new(HashMap::new());
}

fn element(id: &str) -> R<HtmlCanvasElement> {
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let element = document.get_element_by_id(id).ok_or_else(|| format!("no element #{id} in the page"))?;
    element.dyn_into().map_err(|_| format!("#{id} is not a <canvas>"))
}

/// Draw `figure` on canvas `id` (its backing store is CSS size × devicePixelRatio, so the figure
/// is scaled by backing pixels per CSS pixel) and remember it as the canvas's last figure.
pub fn draw(id: &str, figure: Figure) -> R<()> {
    let canvas = element(id)?;
    let css_width = canvas.client_width();
    let ratio = if css_width > 0 { canvas.width() as f64 / css_width as f64 } else { 1.0 };
    let context: CanvasRenderingContext2d =
        canvas.get_context("2d").ok().flatten().and_then(|c| c.dyn_into().ok()).ok_or_else(|| format!("#{id}: no 2d context"))?;
    let inner = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| format!("#{id}: no 2d context"))?;
    let backend = MeasuringCanvas { inner, context };
    let sheet = Sheet::new(backend.into_drawing_area(), ratio, plot::title_reserve())?;
    if let Err(e) = figure.draw(&sheet) {
        plot::keep(id, sheet.take_record());
        LAST.with(|m| m.borrow_mut().remove(id));
        return Err(e);
    }
    plot::keep(id, sheet.finish()?);
    LAST.with(|m| m.borrow_mut().insert(id.to_string(), figure));
    Ok(())
}

/// The last figure drawn on canvas `id` drawn again as an SVG document at the canvas's CSS size.
pub fn svg(id: &str) -> R<String> {
    let canvas = element(id)?;
    let (w, h) = match (canvas.client_width(), canvas.client_height()) {
        (w, h) if w > 0 && h > 0 => (w as u32, h as u32),
        _ => (canvas.width(), canvas.height()),
    };
    LAST.with(|m| m.borrow().get(id).map(|f| f.svg(w, h, 1.0)))
        .unwrap_or_else(|| Err(format!("nothing has been drawn on canvas #{id} yet")))
}
