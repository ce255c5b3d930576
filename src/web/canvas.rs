//! The page's canvases: a figure drawn on the `<canvas>` of an id (plotters-canvas), what the
//! drawing recorded kept for `plot_texts` and `plot_coords`, and the last figure of each canvas
//! kept with its arguments so that `plot_svg` can draw it again as SVG.

use super::plot::{self, Figure, Sheet, R};
use plotters::prelude::IntoDrawingArea;
use plotters_canvas::CanvasBackend;
use std::cell::RefCell;
use std::collections::HashMap;
use wasm_bindgen::JsCast;
use web_sys::HtmlCanvasElement;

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
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| format!("#{id}: no 2d context"))?;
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
    LAST.with(|m| m.borrow().get(id).map(|f| f.svg(w, h, 1.0))).unwrap_or_else(|| Err(format!("nothing has been drawn on canvas #{id} yet")))
}
