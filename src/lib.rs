//! propflutter — aeroelastic tailoring calculator for composite propfan blades.
//!
//! Yamane & Friedmann's preliminary-design analysis (AIAA 90-1160). The layers, bottom up (README
//! "Architecture"): `units`, `error`, `material`, `atmosphere`; `section`; `blade` (geometry and
//! construction); `structure` (the beam model and its analyses); `aero` (theory only); `coupling`
//! (aerodynamics on the finite-element blade); `problem` (the domain data the analyses take: a
//! [`Problem`]); `flutter` and `studies` (the analyses, functions over a `Problem`; neither knows
//! the case file); `input` (the case file, and its one conversion into a `Problem`,
//! [`Case::to_problem`]); and the front ends, `web` (wasm only) and the CLI
//! (`src/bin/propflutter/`), which convert the case once and only translate.
//!
//! The public API is the list of re-exports below: a [`Case`] (from JSON or a [`preset`]) and the
//! [`Problem`] it converts into, the [`studies`], a [`FlutterSession`] giving a
//! [`FlutterSolution`] per fibre angle, and the pieces the validation tests check on their own
//! (sections, beam model, momentum and cascade theory, strips). The modules are `pub(crate)`
//! (except `studies` and `web`), so files can move without breaking a front end or a test.

pub(crate) mod aero;
pub(crate) mod atmosphere;
pub(crate) mod blade;
pub(crate) mod coupling;
pub(crate) mod error;
pub(crate) mod flutter;
pub(crate) mod input;
pub(crate) mod material;
pub(crate) mod problem;
pub(crate) mod quadrature;
pub(crate) mod rational;
pub(crate) mod section;
pub(crate) mod structure;
pub mod studies;
pub(crate) mod units;

/// The page's figures (`src/web/plot/`) compiled natively for their unit tests, which draw them
/// into SVG; the page's API around them is wasm-only, so much of it is unused here.
#[cfg(all(test, not(target_arch = "wasm32")))]
#[allow(dead_code, unused_imports)]
#[path = "web/plot/mod.rs"]
mod plot;
#[cfg(target_arch = "wasm32")]
pub mod web;

// The public API, by layer (bottom up). Everything a front end or an integration test names is
// listed here, so that files can move inside the crate without breaking them.

// Errors and units.
pub use error::{require_finite, require_positive, Error, Result};
pub use units::{damping_ratio, growth, is_unstable, rad_s_to_hz, rad_s_to_rpm, rpm_to_rad_s, UNSTABLE};

// Material, air, sections.
pub use atmosphere::{isa, isentropic_static, AirModel, Atmosphere, GasState, HEAT_RATIO};
pub use material::{
    abd, beam_q, bond_rotation, fibre_direction_cosines, material_library, narrow_strip_stiffness, narrow_strip_stiffness_free_shear,
    ply_stiffness, rotated_compliance, rotated_stiffness, stiffness, NamedMaterial, Orthotropic,
};
pub use section::{
    chord_points, laminate_section, material_section, material_section_on, naca16_integrals, section_integrals, Airfoil, DirectSection,
    SectionIntegrals, SectionPly, SectionProperties, EXT, FLAP, LAG, TWIST,
};

// The blade and its finite-element model.
pub use blade::{AeroSection, BladeGeometry, BladeStation, Construction, Laminate, Ply, StripLayout};
pub use structure::assembly::{dof_kind, gather, potential_gradient, DofKind};
pub use structure::modes::{take_lanczos_stats, ModeContent};
pub use structure::shape::{PHI1, PHI2, PHIM, W1X, W2, W2X};
pub use structure::tracking::mac;
pub use structure::{
    continue_equilibrium, continue_equilibrium_from, line_guess, linearise, natural_modes, natural_modes_from, natural_modes_full,
    predict_state, solve_equilibrium, BladeModel, Element, Equilibrium, GaussPoint, LinearSystem, Mode, NewtonSettings,
};

// Aerodynamic theory: momentum theory, Smith's cascade theory and its isolated limits.
pub use aero::cascade::collocation::{points as collocation_points, solve as solve_collocation};
pub use aero::cascade::kernel::CascadeKernel;
pub use aero::cascade::waves::Flow;
pub use aero::cascade::{
    c_prime_curve, cascade_coefficients, cascade_coefficients_phases, cascade_report, isolated_collocation, kernel, resonance_phases,
    CascadeContext, CascadeParams, CascadeResult, Coefficients, COLLOCATION_POINTS,
};
pub use aero::momentum::{solve as solve_momentum, MomentumInput, MomentumSolution, MomentumStation, DEFAULT_LIFT_SLOPE};
pub use aero::theodorsen::{isolated_incompressible, theodorsen};

// Aerodynamics on the finite-element blade.
pub use coupling::pitch::PitchModel;
pub use coupling::steady::steady_load_vector;
pub use coupling::strip::{aero_matrix, heave_pitch_rows, propeller_strips, wing_strips, AeroSettings, Strip};

// The case file, and the domain problem it converts into.
pub use input::{
    momentum_input, preset, strip_layout, AirSetting, Analysis, Blade, Case, DesignEdit, LaminateSpec, MistuningSpec, ModelSetting,
    Operating, PlyMaterial, PlyRotation, PlySpec, RandomMistuning, Station, Symmetry, WindTunnel, PRESET_NAMES,
};
pub use problem::{AnalysisSettings, OperatingLine, Problem};

// Flutter along the operating line.
pub use flutter::aero_line::{
    default_settings, interblade_phases, resonance_wavenumbers, strip_coefficients, strips_at, FrequencyRange, SlotKey,
    APPROXIMANT_TOLERANCE,
};
pub use flutter::approximant::StripApproximant;
pub use flutter::mistuning::{
    coupled_eigenvalues, mistuned_pk_root, normal_draws, wave_content, CoupledSystem, WaveBlock, MAX_DEVIATION,
    ONSET_METHOD as MISTUNED_ONSET_METHOD,
};
pub use flutter::operating::{operating_line, point_at_mach, OperatingPoint};
pub use flutter::pk::{pk_root_seeded, PkRoot, PkSettings};
pub use flutter::{
    modal_line, pk_line, pk_line_with, AeroEvaluation, Band, BandEdge, FlutterSession, FlutterSolution, LeastStable, Margins, MistunedBand,
    MistunedCrossing, MistunedMode, MistunedOnset, MistunedRoot, MistunedSolution, MistunedSpeed, Mistuning, MistuningCost,
    MistuningMethod, MistuningSweepRow, ModalLine, ModalPoint, Onset, PhaseSolution, RequiredDamping, Root, SolveStats, SpeedRoots,
    StagedSolve, TailoringRow, Validity, Verdict,
};
