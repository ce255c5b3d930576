//! The WebAssembly API of the page (`www/main.js`): a thin translator.
//!
//! Every function takes the case as `source`: either a preset name (`sr3`, `uniform-beam`,
//! `goland`) or the JSON text of a case file. It parses the case, calls `crate::studies`, and hands
//! the result back through serde-wasm-bindgen (`Serializer::json_compatible()`, so maps are plain
//! objects and `None` is `null`). The `draw_*` functions take a canvas element id plus such a
//! result and draw it with plotters on the canvas (`canvas`, the figures in `crate::figures`), which keeps
//! it as the canvas's last figure for `plot_svg`. No physics here beyond unit conversion:
//! errors of the core (`crate::error::Error`) become JS exceptions carrying the core's message.
//!
//! By concern: `case` (what the page shows of a case, the design and model edits), `frequencies`
//! (the structural studies and their figures), `session` (the flutter problem in a worker),
//! `flutter_plots` (the flutter figures, the map, read-outs), `teaching` (the cascade panel),
//! `display` (units, the figures' registry, CSV, the cascade benchmark), `canvas` (the backend).

mod canvas;
mod case;
mod display;
mod flutter_plots;
mod frequencies;
mod session;
mod teaching;

pub use case::{CaseInfo, DesignInfo, LinePoint};
pub use session::WebFlutterSession;

use display::units_of;
use flutter_plots::{Solution, TailoringRowData};

use crate::figures::{self as plot, Figure, XAxis};
use crate::flutter::aero_line::interblade_phases;
use crate::flutter::operating::operating_line;
use crate::input::{self, Case};
use crate::problem::Problem;
use crate::studies::{self, Campbell, FiberSweep, ModesReport};
use serde::{Deserialize, Serialize};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// Crate version (shown in the page footer).
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Names of the shipped presets, the default first.
#[wasm_bindgen]
pub fn preset_names() -> Vec<String> {
    input::PRESET_NAMES.iter().map(|s| s.to_string()).collect()
}

/// Parse `source`: JSON text if it starts with `{`, a preset name otherwise.
fn load(source: &str) -> Result<Case, JsError> {
    let s = source.trim();
    let r = if s.starts_with('{') { Case::from_json(s) } else { input::preset(s) };
    r.map_err(err)
}

/// `source` loaded and converted (validated) into what the analyses take.
fn load_problem(source: &str) -> Result<Problem, JsError> {
    load(source)?.to_problem().map_err(err)
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(err)
}

fn from_js<T: for<'de> Deserialize<'de>>(value: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("{what}: {e}")))
}
