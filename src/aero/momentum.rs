//! Steady loads: Glauert's general momentum theory with Prandtl's tip-loss factor
//! (Yamane & Friedmann, "Steady Momentum Analysis", Eqs. 11–12).
//!
//! # Notation
//!
//! At a station of radius r on a B-bladed rotor of tip radius R turning at Ω in an axial flight
//! speed V: λ = rΩ/V is the local speed ratio, `aV` the induced axial velocity at the disk (positive
//! accelerating the flow, so the axial velocity through the disk is V(1+a)), `b rΩ` the induced
//! tangential velocity (positive in the direction of rotation, so the blade sees rΩ(1−b)), and
//! σ' = Bc/(2πr) the local solidity. The inflow angle φ, measured like the blade angle β from the
//! plane of rotation, and the relative speed W are
//!
//! ```text
//!   tan φ = (1+a) / (λ(1−b)),    W = sqrt(V²(1+a)² + (rΩ)²(1−b)²) = V·[(1+a)² + λ²(1−b)²]^{1/2}.
//! ```
//!
//! # Equations (paper Eq. 11, drag neglected)
//!
//! ```text
//!   4F a(1+a) = σ' C_L λ(1−b) [(1+a)² + λ²(1−b)²]^{1/2}          (thrust)
//!   4F λ b    = σ' C_L        [(1+a)² + λ²(1−b)²]^{1/2}          (torque)
//!   C_L = C_Lα cos Λ / sqrt(1 − M0² cos²Λ) · [β(r) + β_0.75 − φ],   M0 = W / a_sound
//! ```
//!
//! These are the momentum balance of an annulus dr, derived as follows. Momentum theory (axial
//! far-wake velocity V(1+2a), far-wake swirl 2bΩr, Prandtl's factor F on the momentum side):
//!
//! ```text
//!   dT = 4π r ρ V²(1+a) a F dr,          dQ = 4π r³ ρ V Ω (1+a) b F dr.
//! ```
//!
//! Blade elements (B blades, lift L' = ½ρW²c C_L normal to W, no drag):
//!
//! ```text
//!   dT = B L' cos φ dr,                   dQ = B L' sin φ r dr,
//! ```
//!
//! with cos φ = λ(1−b)V/W and sin φ = (1+a)V/W. Equating the two thrusts and dividing by πrρV²
//! gives the first of Eq. (11); equating the torques, the factor (1+a) cancels and dividing by
//! πr²ρV² gives the second. So the printed Eq. (11) *is* a consistent (drag-free) momentum
//! balance; in the usual Glauert notation it reads
//! a/(1+a) = σ' C_L cos φ/(4F sin²φ) and b/(1−b) = σ' C_L/(4F cos φ).
//!
//! # Prandtl's factor (paper Eq. 12)
//!
//! ```text
//!   F = (2/π) acos( exp[ (B/2)(r/R − 1) · {1 + (λ(1−b)/(1+a))²}^{1/2} ] )
//!     = (2/π) acos( exp[ −(B/2)(1 − r/R) / sin φ ] ),
//! ```
//!
//! implemented as `(4/π) asin(sqrt(−expm1(−f)/2))`, which is the same function without the loss
//! of precision of `acos` near 1. F = 0 at and beyond the tip radius; `tip_loss = false` sets F = 1.
//! Note that the paper's exponent is −B(R−r)/(2R sin φ), with the local φ; the form common in
//! blade-element codes is −B(R−r)/(2r sin φ), and Prandtl's original uses the tip helix angle.
//! They agree at the tip; inboard the paper's form gives a smaller F (e.g. 0.91 against 0.99 at
//! r = R/2, B = 8, φ = 90°). Eq. (12) is used as printed.
//!
//! # Solution method: one unknown on a circle
//!
//! Dividing the two lines of Eq. (11) gives a(1+a) = λ² b(1−b), i.e. the induced velocity
//! (aV, −b rΩ) is orthogonal to the relative velocity (drag-free blade elements). The end point of
//! the relative velocity (axial V(1+a), tangential rΩ(1−b)) therefore lies on the circle of
//! diameter V0 = sqrt(V² + (rΩ)²) through the origin and (V, rΩ) (Thales). Measuring φ on that
//! circle, with φ₀ = atan(V/(rΩ)) the inflow angle without induction,
//!
//! ```text
//!   W = V0 cos(φ − φ₀),   a = cos φ sin(φ − φ₀) / sin φ₀,   b = sin φ sin(φ − φ₀) / cos φ₀,
//! ```
//!
//! exactly. The orthogonality together with the torque line of Eq. (11) implies the thrust line,
//! so the station is solved by one scalar equation in φ,
//!
//! ```text
//!   g(φ) = F(φ) b(φ) − σ' C_L(φ) W(φ) / (4 rΩ) = 0        (the torque line divided by 4λ)
//! ```
//!
//! For β > φ₀ (propeller loading) g(φ₀) = −σ' C_L W/(4rΩ) < 0 and g(β) = F b(β) > 0, so a root
//! is bracketed in (φ₀, β); for 0 < β < φ₀ (negative loading) likewise in (β, φ₀). For β ≤ 0 the
//! search stops at φ = 0+ (φ ≤ 0 is reverse flow through the disk, outside the theory). On the
//! whole interval W ≤ V0, so once the undisturbed helical effective Mach V0 cos Λ / a_sound is
//! below 1 the compressibility factor sqrt(1 − M0² cos²Λ) stays real. The interval is scanned in
//! 64 cells from φ₀ outwards, and the first sign change (the solution nearest the no-induction
//! state) is refined by Illinois (modified regula falsi) steps safeguarded by bisection, on
//! δ = φ − φ₀ so that light loadings keep full relative precision. No under-relaxed fixed point
//! is needed: the bracket guarantees convergence. No sign change → `Error::NotConverged`.
//!
//! # Loads and quadrature
//!
//! Section loads are per blade and per unit radius: lift L' = ½ρW²c C_L (normal to W; the sweep
//! and compressibility are inside C_L; F acts on the momentum side only, as in Eq. 11), thrust
//! L' cos φ along the flight direction, tangential force L' sin φ opposing the rotation. Totals
//! use the trapezoidal rule over the station radii plus, when the last station lies inboard of
//! the tip, a tip segment over which the integrand falls linearly to zero at r = R (where F = 0).
//! Nothing is integrated inboard of the first station (the hub). Each station's weight is
//! reported in [`StationSolution::weight`]:
//! T = B Σ wᵢ (dT/dr)ᵢ, Q = B Σ wᵢ rᵢ (tangential force)ᵢ, P = ΩQ.
//!
//! Left out: profile drag, stall, sweep-induced spanwise flow and any tip-relief beyond F.

use crate::error::{require_finite, require_positive, Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// Default lift-curve slope C_Lα [1/rad] (thin airfoil).
pub const DEFAULT_LIFT_SLOPE: f64 = 2.0 * PI;

const SOLVER: &str = "momentum theory";
const MAX_ITERATIONS: usize = 400;
/// Cells of the coarse scan of the inflow-angle interval before the bracketed refinement.
const SCAN_CELLS: usize = 64;

/// One blade station of the momentum analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MomentumStation {
    /// Radius r [m].
    pub radius: f64,
    /// Chord c [m].
    pub chord: f64,
    /// Blade angle β(r) + β_0.75 [rad], measured from the plane of rotation.
    pub blade_angle: f64,
    /// Local sweep Λ [rad].
    pub sweep: f64,
}

/// Input of [`solve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MomentumInput {
    /// Number of blades B.
    pub blades: usize,
    /// Tip radius R [m].
    pub tip_radius: f64,
    /// Stations, radii strictly increasing.
    pub stations: Vec<MomentumStation>,
    /// Flight (axial) speed V [m/s].
    pub flight_speed: f64,
    /// Rotational speed Ω [rad/s].
    pub omega: f64,
    /// Air density ρ [kg/m³].
    pub air_density: f64,
    /// Speed of sound [m/s].
    pub speed_of_sound: f64,
    /// Lift-curve slope C_Lα [1/rad]; [`DEFAULT_LIFT_SLOPE`] = 2π.
    pub lift_slope: f64,
    /// Prandtl's tip-loss factor on (true) or F = 1 (false).
    pub tip_loss: bool,
}

/// The converged state of one station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationSolution {
    /// Radius r [m].
    pub radius: f64,
    /// Axial induction a (induced axial velocity aV).
    pub a: f64,
    /// Angular induction b (induced tangential velocity b rΩ).
    pub b: f64,
    /// Prandtl's factor F (Eq. 12); 1 without tip loss.
    pub f: f64,
    /// Section lift coefficient C_L (Eq. 11).
    pub c_l: f64,
    /// Inflow angle φ = atan((1+a)/(λ(1−b))) [rad] from the plane of rotation.
    pub inflow_angle: f64,
    /// Angle of attack β − φ [rad].
    pub angle_of_attack: f64,
    /// Relative speed W [m/s].
    pub relative_speed: f64,
    /// Helical Mach number M0 = W / a_sound.
    pub helical_mach: f64,
    /// Lift per unit radius, one blade, normal to W [N/m].
    pub lift_per_length: f64,
    /// dT/dr for one blade, along the flight direction [N/m].
    pub thrust_per_length: f64,
    /// (dQ/dr)/r for one blade, opposing rotation [N/m].
    pub tangential_force_per_length: f64,
    /// Quadrature weight of this station in the radial integrals [m].
    pub weight: f64,
    /// Residual evaluations used (64-cell scan up to the bracketing cell, plus refinement steps).
    pub iterations: usize,
}

/// Result of [`solve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MomentumSolution {
    pub stations: Vec<StationSolution>,
    /// Total thrust of all blades [N].
    pub thrust: f64,
    /// Total torque of all blades [N m].
    pub torque: f64,
    /// Shaft power ΩQ [W].
    pub power: f64,
}

impl MomentumInput {
    /// Range checks; errors name the offending field of this struct.
    pub fn validate(&self) -> Result<()> {
        if self.blades == 0 {
            return Err(Error::input("blades", "must be at least 1"));
        }
        require_positive("tip_radius", self.tip_radius)?;
        require_positive("flight_speed", self.flight_speed)?;
        require_positive("omega", self.omega)?;
        require_positive("air_density", self.air_density)?;
        require_positive("speed_of_sound", self.speed_of_sound)?;
        require_positive("lift_slope", self.lift_slope)?;
        if self.stations.is_empty() {
            return Err(Error::input("stations", "needs at least 1 station"));
        }
        let mut previous = 0.0;
        for (i, s) in self.stations.iter().enumerate() {
            let p = format!("stations[{i}]");
            require_finite(&format!("{p}.radius"), s.radius)?;
            if s.radius <= 0.0 {
                return Err(Error::input(
                    format!("{p}.radius"),
                    format!("momentum theory needs every station at a positive radius (λ = rΩ/V), got {}; a beam from the axis (uniform-beam) has no aerodynamic model", s.radius),
                ));
            }
            if s.radius <= previous {
                return Err(Error::input(format!("{p}.radius"), "radii must increase strictly from station to station"));
            }
            previous = s.radius;
            require_positive(&format!("{p}.chord"), s.chord)?;
            require_finite(&format!("{p}.blade_angle"), s.blade_angle)?;
            if s.blade_angle.abs() >= FRAC_PI_2 {
                return Err(Error::input(format!("{p}.blade_angle"), "must lie within ±90° (±π/2 rad)"));
            }
            require_finite(&format!("{p}.sweep"), s.sweep)?;
            if s.sweep.abs() >= FRAC_PI_2 {
                return Err(Error::input(format!("{p}.sweep"), "must lie within ±90° (±π/2 rad)"));
            }
            let v0 = self.flight_speed.hypot(s.radius * self.omega);
            let m_eff = v0 / self.speed_of_sound * s.sweep.cos();
            if m_eff.is_nan() || m_eff >= 1.0 {
                return Err(Error::input(
                    "flight_speed",
                    format!(
                        "the helical effective Mach M0·cosΛ = {m_eff:.4} at station r = {} m is not subsonic \
                         (sqrt(1 − M0² cos²Λ) would be imaginary); lower the speed",
                        s.radius
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Prandtl's factor (Eq. 12) as a function of the inflow angle φ ∈ (0, π/2].
fn prandtl(blades: usize, r_over_r_tip: f64, phi: f64) -> f64 {
    if r_over_r_tip >= 1.0 {
        return 0.0;
    }
    let f = 0.5 * blades as f64 * (1.0 - r_over_r_tip) / phi.sin().abs();
    // (2/π) acos(e^{-f}) = (4/π) asin(sqrt((1 − e^{-f})/2))
    ((4.0 / PI) * (0.5 * -(-f).exp_m1()).sqrt().asin()).min(1.0)
}

/// Everything at one station that follows from the inflow angle φ = φ₀ + δ.
struct State {
    delta: f64,
    phi: f64,
    a: f64,
    b: f64,
    f: f64,
    w: f64,
    c_l: f64,
    residual: f64,
}

struct Station<'a> {
    input: &'a MomentumInput,
    s: &'a MomentumStation,
    phi0: f64,
    v0: f64,
    omega_r: f64,
    solidity: f64,
}

impl Station<'_> {
    fn state(&self, delta: f64) -> State {
        let inp = self.input;
        let phi = self.phi0 + delta;
        let sd = delta.sin();
        let a = phi.cos() * sd / self.phi0.sin();
        let b = phi.sin() * sd / self.phi0.cos();
        let w = self.v0 * delta.cos();
        let f = if inp.tip_loss { prandtl(inp.blades, self.s.radius / inp.tip_radius, phi) } else { 1.0 };
        let cl = self.s.sweep.cos();
        let m0 = w / inp.speed_of_sound;
        let c_l = inp.lift_slope * cl / (1.0 - m0 * m0 * cl * cl).sqrt() * (self.s.blade_angle - phi);
        let residual = f * b - self.solidity * c_l * w / (4.0 * self.omega_r);
        State { delta, phi, a, b, f, w, c_l, residual }
    }

    fn fail(&self, why: impl std::fmt::Display) -> Error {
        Error::not_converged(SOLVER, format!("station r = {} m: {why}", self.s.radius))
    }

    /// Root of the residual in δ = φ − φ₀ by Illinois steps safeguarded with bisection.
    fn solve(&self) -> Result<(State, usize)> {
        let beta = self.s.blade_angle;
        let d_beta = beta - self.phi0;
        if self.input.tip_loss && self.s.radius >= self.input.tip_radius {
            // F = 0: the momentum side vanishes, so C_L = 0 and φ = β exactly (a, b stay finite, Thales circle).
            let mut x = self.state(d_beta);
            x.phi = beta;
            x.c_l = 0.0;
            x.residual = 0.0;
            return Ok((x, 0));
        }
        // Far end of the search: φ = β, but not below 0+ (reverse flow through the disk, φ ≤ 0, is
        // outside the theory). Scan from the no-induction state φ₀ towards it and refine the first
        // sign change, i.e. the momentum solution nearest the no-induction state.
        let far = if d_beta >= 0.0 { d_beta } else { beta.max(1e-9 * self.phi0) - self.phi0 };
        let mut prev = self.state(0.0);
        if prev.residual == 0.0 {
            return Ok((prev, 0));
        }
        let mut bracket = None;
        for k in 1..=SCAN_CELLS {
            let sx = self.state(far * k as f64 / SCAN_CELLS as f64);
            if !sx.residual.is_finite() || !prev.residual.is_finite() {
                return Err(self.fail(format!("non-finite residual at inflow angle {:.6}°", sx.phi.to_degrees())));
            }
            if sx.residual == 0.0 {
                return Ok((sx, k));
            }
            if sx.residual.signum() != prev.residual.signum() {
                bracket = Some((prev, sx, k));
                break;
            }
            prev = sx;
        }
        let Some((s_near, s_far, scanned)) = bracket else {
            return Err(self.fail(format!(
                "no inflow angle between {:.6}° and {:.6}° balances the momentum (blade angle {:.4}°, \
                 no-induction inflow angle {:.4}°): windmilling or reverse-flow state",
                self.phi0.to_degrees(),
                (self.phi0 + far).to_degrees(),
                beta.to_degrees(),
                self.phi0.to_degrees()
            )));
        };
        let (mut s_lo, mut s_hi) = if s_near.delta <= s_far.delta { (s_near, s_far) } else { (s_far, s_near) };
        let (mut lo, mut hi) = (s_lo.delta, s_hi.delta);
        let (mut g_lo, mut g_hi) = (s_lo.residual, s_hi.residual);
        let mut side = 0i8; // which end was kept last (for the Illinois halving)
        let mut width_before = hi - lo;
        for it in 1..=MAX_ITERATIONS {
            let width = hi - lo;
            let scale = lo.abs().max(hi.abs());
            if width <= 4.0 * f64::EPSILON * scale || width <= f64::MIN_POSITIVE {
                let best = if s_lo.residual.abs() <= s_hi.residual.abs() { s_lo } else { s_hi };
                return Ok((best, scanned + it - 1));
            }
            // Illinois step, bisection if it leaves the bracket or the bracket stopped shrinking.
            let mut x = hi - g_hi * (hi - lo) / (g_hi - g_lo);
            if it % 3 == 0 {
                if width > 0.5 * width_before {
                    x = 0.5 * (lo + hi);
                }
                width_before = width;
            }
            if !(x > lo && x < hi) {
                x = 0.5 * (lo + hi);
            }
            if !(x > lo && x < hi) {
                let best = if s_lo.residual.abs() <= s_hi.residual.abs() { s_lo } else { s_hi };
                return Ok((best, scanned + it));
            }
            let sx = self.state(x);
            let gx = sx.residual;
            if !gx.is_finite() {
                return Err(self.fail(format!("non-finite residual at inflow angle {:.6}°", sx.phi.to_degrees())));
            }
            if gx == 0.0 {
                return Ok((sx, scanned + it));
            }
            if gx.signum() == g_hi.signum() {
                hi = x;
                g_hi = gx;
                s_hi = sx;
                if side == -1 {
                    g_lo *= 0.5;
                }
                side = -1;
            } else {
                lo = x;
                g_lo = gx;
                s_lo = sx;
                if side == 1 {
                    g_hi *= 0.5;
                }
                side = 1;
            }
        }
        Err(self.fail(format!("inflow-angle bracket still {:.3e} rad wide after {MAX_ITERATIONS} iterations", hi - lo)))
    }
}

/// Solve the steady momentum balance (Eqs. 11–12) at every station and integrate the loads.
pub fn solve(input: &MomentumInput) -> Result<MomentumSolution> {
    input.validate()?;
    let n = input.stations.len();
    let rho = input.air_density;
    let bl = input.blades as f64;
    let mut out = Vec::with_capacity(n);
    for s in &input.stations {
        let omega_r = s.radius * input.omega;
        let st = Station {
            input,
            s,
            phi0: input.flight_speed.atan2(omega_r),
            v0: input.flight_speed.hypot(omega_r),
            omega_r,
            solidity: bl * s.chord / (2.0 * PI * s.radius),
        };
        let (x, iterations) = st.solve()?;
        let lift = 0.5 * rho * x.w * x.w * s.chord * x.c_l;
        let sol = StationSolution {
            radius: s.radius,
            a: x.a,
            b: x.b,
            f: x.f,
            c_l: x.c_l,
            inflow_angle: x.phi,
            angle_of_attack: s.blade_angle - x.phi,
            relative_speed: x.w,
            helical_mach: x.w / input.speed_of_sound,
            lift_per_length: lift,
            thrust_per_length: lift * x.phi.cos(),
            tangential_force_per_length: lift * x.phi.sin(),
            weight: 0.0,
            iterations,
        };
        let values = [
            sol.a,
            sol.b,
            sol.f,
            sol.c_l,
            sol.inflow_angle,
            sol.relative_speed,
            sol.lift_per_length,
            sol.thrust_per_length,
            sol.tangential_force_per_length,
        ];
        if values.iter().any(|v| !v.is_finite()) || x.a <= -1.0 || x.b >= 1.0 {
            return Err(st.fail("non-finite or unphysical induction at the converged inflow angle"));
        }
        out.push(sol);
    }
    // Trapezoidal weights over the stations, plus a tip segment with the integrand falling to zero at R.
    for i in 0..n {
        let mut w = 0.0;
        if i > 0 {
            w += 0.5 * (out[i].radius - out[i - 1].radius);
        }
        if i + 1 < n {
            w += 0.5 * (out[i + 1].radius - out[i].radius);
        }
        if i + 1 == n && input.tip_radius > out[i].radius {
            w += 0.5 * (input.tip_radius - out[i].radius);
        }
        out[i].weight = w;
    }
    let thrust = bl * out.iter().map(|s| s.weight * s.thrust_per_length).sum::<f64>();
    let torque = bl * out.iter().map(|s| s.weight * s.radius * s.tangential_force_per_length).sum::<f64>();
    let power = input.omega * torque;
    if !(thrust.is_finite() && torque.is_finite() && power.is_finite()) {
        return Err(Error::not_converged(SOLVER, "non-finite integrated thrust or torque"));
    }
    Ok(MomentumSolution { stations: out, thrust, torque, power })
}
