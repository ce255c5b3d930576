//! A figure and its arguments, as the page last asked for it: what `Figure::draw` draws on any
//! backend, so that the canvas a figure was drawn on can be drawn again into SVG (`plot_svg`).

use super::map::TailoringMap;
use super::required_damping::RequiredDamping;
use super::roots::{Quantity, XAxis};
use super::{campbell, fiber_sweep, flutter, map, message, mode_shapes, modes, phase, required_damping, teaching, Sheet, Units, R};
use crate::flutter::FlutterSolution;
use crate::studies::{Campbell, FiberSweep, LiftDeficiency, ModeShapes, ModesReport, SectionVsPhase};
use plotters::prelude::DrawingBackend;

/// One of the page's figures with its (deserialised) arguments.
#[derive(Debug, Clone)]
pub enum Figure {
    /// Frequencies against fibre sweep, `marker_deg` marked.
    FiberSweep { sweep: FiberSweep, marker_deg: f64, units: Units },
    /// The Campbell diagram, `marker_rpm` marked.
    Campbell { campbell: Campbell, marker_rpm: f64, units: Units },
    /// The modes at one setting as stems, under `title`.
    Modes { report: ModesReport, title: String, units: Units },
    /// A plot that does not apply.
    Message { title: String, text: String },
    /// Frequency or damping against the operating line at σ `choice` (None: least stable).
    FlutterVsSpeed {
        solution: std::rc::Rc<FlutterSolution>,
        choice: Option<usize>,
        x: XAxis,
        speed_index: i32,
        quantity: Quantity,
        units: Units,
    },
    /// Damping against σ at operating point `speed_index`.
    DampingVsPhase { solution: std::rc::Rc<FlutterSolution>, speed_index: usize, choice: Option<usize>, units: Units },
    /// Damping of mode `mode` (0-based) at every σ.
    DampingAllPhases { solution: std::rc::Rc<FlutterSolution>, mode: usize, x: XAxis, speed_index: i32, units: Units },
    /// C′(k) of the isolated airfoil.
    LiftDeficiency { data: LiftDeficiency, log_k: bool, highlight_mach: f64 },
    /// The cascade coefficients of one section against σ.
    SectionVsPhase { data: SectionVsPhase, parts: String },
    /// Mode shapes, each scaled by `scale`.
    ModeShapes { data: ModeShapes, scale: f64, units: Units },
    /// The tailoring map.
    TailoringMap(TailoringMap),
    /// The structural damping needed against fibre sweep (the tailoring map's rows).
    RequiredDamping { data: RequiredDamping, units: Units },
}

impl Figure {
    /// Draw the figure on `sheet`.
    pub fn draw<DB: DrawingBackend>(&self, sheet: &Sheet<DB>) -> R<()> {
        match self {
            Figure::FiberSweep { sweep, marker_deg, units } => fiber_sweep::fiber_sweep(sheet, sweep, *marker_deg, *units),
            Figure::Campbell { campbell, marker_rpm, units } => campbell::campbell(sheet, campbell, *marker_rpm, *units),
            Figure::Modes { report, title, units } => modes::modes(sheet, report, title, *units),
            Figure::Message { title, text } => message::message(sheet, title, text),
            Figure::FlutterVsSpeed { solution, choice, x, speed_index, quantity, units } => {
                flutter::flutter_vs_speed(sheet, solution, *choice, *x, *speed_index, *quantity, *units)
            }
            Figure::DampingVsPhase { solution, speed_index, choice, units } => {
                phase::damping_vs_phase(sheet, solution, *speed_index, *choice, *units)
            }
            Figure::DampingAllPhases { solution, mode, x, speed_index, units } => {
                flutter::damping_all_phases(sheet, solution, *mode, *x, *speed_index, *units)
            }
            Figure::LiftDeficiency { data, log_k, highlight_mach } => teaching::lift_deficiency(sheet, data, *log_k, *highlight_mach),
            Figure::SectionVsPhase { data, parts } => teaching::section_vs_phase(sheet, data, parts),
            Figure::ModeShapes { data, scale, units } => mode_shapes::mode_shapes(sheet, data, *scale, *units),
            Figure::TailoringMap(m) => map::tailoring_map(sheet, m),
            Figure::RequiredDamping { data, units } => required_damping::required_damping(sheet, data, *units),
        }
    }

    /// The figure drawn into an SVG document of `width` × `height` pixels at `pixel_ratio` pixels
    /// per design pixel (no page buttons over it).
    pub fn svg(&self, width: u32, height: u32, pixel_ratio: f64) -> R<String> {
        let mut out = String::new();
        {
            let root = plotters::prelude::IntoDrawingArea::into_drawing_area(plotters::prelude::SVGBackend::with_string(
                &mut out,
                (width.max(1), height.max(1)),
            ));
            let sheet = Sheet::new(root, pixel_ratio, 0.0)?;
            self.draw(&sheet)?;
            sheet.finish()?;
        }
        Ok(out)
    }
}
