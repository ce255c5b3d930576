//! One error type for the whole calculator. Every entry point returns `Result<_, Error>`:
//! a bad input names the offending field, a solver that fails says which and why. Nothing panics.

use std::fmt;

/// What went wrong, in words a user of the page or the CLI can act on.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// An input value is missing, malformed or outside its physical range.
    /// `field` is the dotted path of the key (e.g. `blade.stations[3].chord`).
    Input { field: String, message: String },
    /// An iterative solver (Newton–Raphson, eigen-solver, momentum iteration, p-k) did not converge.
    NotConverged { solver: String, message: String },
    /// The cascade is at (or numerically at) an acoustic resonance: a wave is exactly cut-on.
    Resonance { message: String },
}

impl Error {
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input { field: field.into(), message: message.into() }
    }
    pub fn not_converged(solver: impl Into<String>, message: impl Into<String>) -> Self {
        Error::NotConverged { solver: solver.into(), message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input { field, message } => write!(f, "invalid input `{field}`: {message}"),
            Error::NotConverged { solver, message } => write!(f, "{solver} did not converge: {message}"),
            Error::Resonance { message } => write!(f, "acoustic resonance: {message}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// Check that `value` is finite and strictly positive; otherwise an `Error::Input` naming `field`.
pub fn require_positive(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::input(field, format!("must be a finite number, got {value}")));
    }
    if value <= 0.0 {
        return Err(Error::input(field, format!("must be positive, got {value}")));
    }
    Ok(value)
}

/// Check that `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<f64> {
    if !value.is_finite() {
        return Err(Error::input(field, format!("must be a finite number, got {value}")));
    }
    Ok(value)
}
