//! Derived quantities, each computed in one place: rotor-speed and frequency units, the rotor speed
//! of a propeller operating line, the damping ratio of a root and the instability test. The core
//! (`aero`, `flutter`, `structure`), `studies`, the CLI and `src/web` call these instead of writing
//! the formula again. Pure functions of numbers; this module imports nothing of the crate.
//!
//! Conventions (README "Axes and signs"): roots p = λ + iω with time factor e^{pt}; Re p > 0 grows.

use num_complex::Complex64;
use std::f64::consts::PI;

/// Rotor speed Ω [rad/s] from revolutions per minute.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * PI / 30.0
}

/// Revolutions per minute from the rotor speed Ω [rad/s].
pub fn rad_s_to_rpm(omega: f64) -> f64 {
    omega * 30.0 / PI
}

/// Frequency [Hz] from the circular frequency ω [rad/s].
pub fn rad_s_to_hz(omega: f64) -> f64 {
    omega / (2.0 * PI)
}

/// Circular frequency ω [rad/s] from a frequency [Hz].
pub fn hz_to_rad_s(hz: f64) -> f64 {
    hz * 2.0 * PI
}

/// Rotor speed Ω = πV/(JR) [rad/s] of a propeller at flight speed V [m/s], advance ratio
/// J = πV/(ΩR) and tip radius R [m] (the operating line keeps J fixed; paper §IV).
pub fn propeller_rotor_speed(speed_m_s: f64, advance_ratio: f64, tip_radius: f64) -> f64 {
    PI * speed_m_s / (advance_ratio * tip_radius)
}

/// Damping ratio ζ = −Re p/|p| of a root p (positive: stable).
pub fn damping_ratio(p: Complex64) -> f64 {
    -p.re / p.norm().max(1e-300)
}

/// A root counts as unstable when Re p exceeds this fraction of |p|: modes without aerodynamic
/// damping (in-plane lag, with no drag in the model) sit at Re p = 0 up to round-off.
pub const UNSTABLE: f64 = 1e-7;

/// Growth rate g = Re p − ε|p| (ε = [`UNSTABLE`]) whose sign change is a flutter crossing.
pub fn growth(p: Complex64) -> f64 {
    p.re - UNSTABLE * p.norm()
}

/// The instability test of every report: Re p > ε|p|, i.e. [`growth`] > 0.
pub fn is_unstable(p: Complex64) -> bool {
    growth(p) > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_invert_and_match_the_definitions() {
        assert!((rpm_to_rad_s(60.0) - 2.0 * PI).abs() < 1e-15);
        assert!((rad_s_to_rpm(rpm_to_rad_s(8754.0)) - 8754.0).abs() < 1e-9);
        assert!((rad_s_to_hz(hz_to_rad_s(12.5)) - 12.5).abs() < 1e-12);
        // J = πV/(ΩR) recovered from Ω
        let (v, j, r) = (272.2, 3.0, 0.311);
        assert!((PI * v / (propeller_rotor_speed(v, j, r) * r) - j).abs() < 1e-12);
    }

    #[test]
    fn damping_ratio_and_instability() {
        let p = Complex64::new(-3.0, 4.0);
        assert!((damping_ratio(p) - 0.6).abs() < 1e-15);
        assert!(!is_unstable(p));
        assert!(is_unstable(Complex64::new(1e-3, 100.0)));
        // a neutral lag mode at Re p = round-off is not unstable
        assert!(!is_unstable(Complex64::new(1e-12, 100.0)));
        assert_eq!(damping_ratio(Complex64::new(0.0, 0.0)), 0.0);
    }
}
