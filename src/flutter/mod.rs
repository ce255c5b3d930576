//! Flutter along the operating line (paper Eq. 20–25, Results; docs/method/flutter.md): at each
//! speed the modal system of Eq. (24) (`modal`), then the p-k method (`pk`) per mode for every
//! interblade phase σ = 2πn/B with the strip coefficients from their rational approximants
//! (`aero_line`, `approximant`), modes tracked along the speed, and the crossings and unstable
//! bands located on the continuous line between the grid points (`onset`).
//!
//! By stage: `operating` (the line), `aero_line` (strips and coefficient approximants), `modal` (the
//! structure along the line), `pk` (one root), `line` (every root along the line, per phase),
//! `onset` (crossings and bands), `mistuning` (blade mistuning on the tuned aerodynamics,
//! docs/method/mistuning.md), `solution` (the result types and the validity check),
//! `session` (set up once, solved per fibre angle).

pub mod aero_line;
pub mod approximant;
pub(crate) mod line;
pub mod mistuning;
pub(crate) mod modal;
pub(crate) mod onset;
pub mod operating;
mod parallel;
pub mod pk;
pub(crate) mod session;
pub(crate) mod solution;

pub use aero_line::AeroEvaluation;
pub use line::{pk_line, pk_line_with};
pub use mistuning::{
    MistunedBand, MistunedCrossing, MistunedMode, MistunedOnset, MistunedRoot, MistunedSolution, MistunedSpeed, Mistuning, MistuningCost,
    MistuningMethod, MistuningSweepRow,
};
pub use modal::{modal_line, ModalLine, ModalPoint};
pub use session::{FlutterSession, StagedSolve};
pub use solution::{
    Band, BandEdge, FlutterSolution, LeastStable, Margins, Onset, PhaseSolution, RequiredDamping, Root, SolveStats, SpeedRoots,
    TailoringRow, Validity, Verdict,
};
