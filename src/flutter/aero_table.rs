//! The fibre-independent aerodynamic data of an operating line: at every speed the strips (from
//! the steady momentum solution) and, per interblade phase and strip, the 2-D coefficients
//! tabulated over the local reduced frequency, so that the p-k loop interpolates instead of
//! re-solving Smith's integral equation (issue: compute once, reuse on every slider move).

use super::operating::{operating_line, OperatingPoint};
use crate::aero::cascade::Coefficients;
use crate::aero::momentum::{self, MomentumSolution};
use crate::aero::strip::{propeller_strips, wing_strips, AeroSettings, Strip};
use crate::case::{Case, Operating};
use crate::error::{Error, Result};
use crate::structure::BladeModel;
use nalgebra::SMatrix;
use num_complex::Complex64;

/// Local reduced frequencies of the table: 24 points log-spaced from 0.01 to 4 (cubic interpolation
/// in ln k; accurate to a few 1e-3 up to k ≈ 0.6, coarse across the acoustic resonance peaks above).
pub fn k_grid() -> Vec<f64> {
    let (lo, hi, n) = (0.01f64, 4.0f64, 24usize);
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

/// Coefficients of one strip at one σ over the k grid.
#[derive(Debug, Clone)]
pub struct StripTable {
    pub coefficients: Vec<Coefficients>,
    /// Any grid point at (or next to) an acoustic resonance.
    pub resonance: bool,
}

/// Aerodynamic data at one operating point.
#[derive(Debug, Clone)]
pub struct PointAero {
    pub point: OperatingPoint,
    pub strips: Vec<Strip>,
    pub momentum: Option<MomentumSolution>,
    /// tables[σ index][strip index]
    pub tables: Vec<Vec<StripTable>>,
}

/// Everything aerodynamic the flutter solution needs, for all speeds and phases.
#[derive(Debug, Clone)]
pub struct AeroDatabase {
    pub settings: AeroSettings,
    /// Interblade phases σ [rad].
    pub sigmas: Vec<f64>,
    pub k_grid: Vec<f64>,
    /// ln of `k_grid`.
    pub ln_k_grid: Vec<f64>,
    pub points: Vec<PointAero>,
}

/// The interblade phases σ = 2πn/B, n = 0 … B−1 (one phase, 0, for a single blade or wing).
pub fn interblade_phases(blades: usize) -> Vec<f64> {
    (0..blades.max(1)).map(|n| 2.0 * std::f64::consts::PI * n as f64 / blades.max(1) as f64).collect()
}

/// Aerodynamic model of the case: a propeller line uses the cascade (or isolated) theory with
/// tip loss; a wing uses the isolated incompressible airfoil without tip loss.
pub fn default_settings(case: &Case) -> AeroSettings {
    match case.operating {
        Operating::Propeller { .. } => AeroSettings::default(),
        Operating::Wing { .. } => AeroSettings { isolated: true, tip_loss: false, incompressible: true, points: 8 },
    }
}

/// Build the database for `case` (its geometry at any fibre angle: the strips do not depend on it).
pub fn aero_database(case: &Case, settings: AeroSettings, sigmas: &[f64]) -> Result<AeroDatabase> {
    let mut b = AeroDatabaseBuilder::new(case, settings, sigmas)?;
    while !b.step()? {}
    Ok(b.finish())
}

/// The database built one operating point at a time, so that a front end can show progress and
/// stay responsive (each `step` tabulates one speed for all phases and strips).
#[derive(Debug, Clone)]
pub struct AeroDatabaseBuilder {
    case: Case,
    model: BladeModel,
    line: Vec<OperatingPoint>,
    db: AeroDatabase,
}

impl AeroDatabaseBuilder {
    pub fn new(case: &Case, settings: AeroSettings, sigmas: &[f64]) -> Result<Self> {
        if sigmas.is_empty() || sigmas.iter().any(|s| !s.is_finite()) {
            return Err(Error::input("sigma", "interblade phases must be finite and at least one"));
        }
        let model = BladeModel::from_case(case, case.blade.fiber_deg)?;
        let kg = k_grid();
        let ln_k_grid = kg.iter().map(|k| k.ln()).collect();
        Ok(AeroDatabaseBuilder {
            case: case.clone(),
            model,
            line: operating_line(case),
            db: AeroDatabase { settings, sigmas: sigmas.to_vec(), k_grid: kg, ln_k_grid, points: Vec::new() },
        })
    }

    /// Tabulate the next operating point; `Ok(true)` when all are done.
    pub fn step(&mut self) -> Result<bool> {
        let i = self.db.points.len();
        if i >= self.line.len() {
            return Ok(true);
        }
        let p = self.line[i];
        let (strips, momentum) = strips_at(&self.case, &self.model, &p)?;
        let mut tables = Vec::with_capacity(self.db.sigmas.len());
        for &sigma in &self.db.sigmas {
            let mut per_strip = Vec::with_capacity(strips.len());
            for s in &strips {
                per_strip.push(tabulate(s, sigma, &self.db.k_grid, &self.db.settings)?);
            }
            tables.push(per_strip);
        }
        self.db.points.push(PointAero { point: p, strips, momentum, tables });
        Ok(self.db.points.len() >= self.line.len())
    }

    /// Fraction of the operating points done.
    pub fn progress(&self) -> f64 {
        self.db.points.len() as f64 / self.line.len().max(1) as f64
    }

    pub fn finish(self) -> AeroDatabase {
        self.db
    }
}

/// Strips (and the momentum solution) at one operating point.
pub fn strips_at(case: &Case, model: &BladeModel, p: &OperatingPoint) -> Result<(Vec<Strip>, Option<MomentumSolution>)> {
    let section = |r: f64| model.aero_section(r);
    match case.operating {
        Operating::Propeller { air_density, speed_of_sound, .. } => {
            let input = momentum::from_case(case, p.mach)?;
            let sol = momentum::solve(&input)?;
            let strips = propeller_strips(model, case.blade.blades, &sol, speed_of_sound, air_density, section);
            for s in &strips {
                if s.effective_mach() >= 1.0 {
                    return Err(Error::input(
                        "operating.mach_max",
                        format!(
                            "at flight Mach {:.3} the strip at r = {:.4} m has effective Mach M₀cos Λ = {:.3} ≥ 1: outside the subsonic cascade theory",
                            p.mach,
                            s.radius,
                            s.effective_mach()
                        ),
                    ));
                }
            }
            Ok((strips, Some(sol)))
        }
        Operating::Wing { air_density, speed_of_sound, .. } => Ok((wing_strips(model, p.speed_m_s, speed_of_sound, air_density, section), None)),
    }
}

fn tabulate(s: &Strip, sigma: f64, kg: &[f64], settings: &AeroSettings) -> Result<StripTable> {
    let zero = Coefficients { l_h: Complex64::new(0.0, 0.0), l_delta: Complex64::new(0.0, 0.0), m_h: Complex64::new(0.0, 0.0), m_delta: Complex64::new(0.0, 0.0) };
    if settings.tip_loss && s.tip_loss <= 0.0 {
        return Ok(StripTable { coefficients: vec![zero; kg.len()], resonance: false });
    }
    let mut coefficients = Vec::with_capacity(kg.len());
    let mut resonance = false;
    for &k in kg {
        let (c, near) = s.coefficients(k, sigma, settings)?;
        resonance |= near;
        coefficients.push(c);
    }
    Ok(StripTable { coefficients, resonance })
}

/// Cubic Lagrange interpolation in ln k on the grid `ln_k` (natural logarithms of the grid,
/// ascending), clamped to its ends.
pub fn interpolate(ln_k: &[f64], table: &[Coefficients], k: f64) -> Coefficients {
    let n = ln_k.len();
    let x = k.max(1e-300).ln().clamp(ln_k[0], ln_k[n - 1]);
    let i = ln_k.partition_point(|&v| v < x).clamp(1, n - 1) - 1;
    let start = i.saturating_sub(1).min(n - 4);
    let xs = &ln_k[start..start + 4];
    let mut w = [0.0; 4];
    for a in 0..4 {
        let mut l = 1.0;
        for b in 0..4 {
            if a != b {
                l *= (x - xs[b]) / (xs[a] - xs[b]);
            }
        }
        w[a] = l;
    }
    let mix = |f: &dyn Fn(&Coefficients) -> Complex64| (0..4).fold(Complex64::new(0.0, 0.0), |acc, a| acc + f(&table[start + a]) * w[a]);
    Coefficients { l_h: mix(&|c| c.l_h), l_delta: mix(&|c| c.l_delta), m_h: mix(&|c| c.m_h), m_delta: mix(&|c| c.m_delta) }
}

impl PointAero {
    /// Node section matrices with the 2-D coefficients solved afresh at `omega` (no table).
    pub fn exact_section_matrices(&self, db: &AeroDatabase, sigma: f64, omega: f64) -> Result<Vec<SMatrix<Complex64, 2, 2>>> {
        self.strips
            .iter()
            .map(|s| {
                if db.settings.tip_loss && s.tip_loss <= 0.0 {
                    return Ok(SMatrix::<Complex64, 2, 2>::zeros());
                }
                let k = s.reduced_frequency(omega.abs().max(1e-9)).clamp(1e-4, 20.0);
                s.coefficients(k, sigma, &db.settings).map(|(c, _)| s.section_matrix(&c, &db.settings))
            })
            .collect()
    }

    /// Node section matrices Q (ρW²F cos Λ included) at circular frequency `omega` and phase index.
    pub fn section_matrices(&self, db: &AeroDatabase, sigma_index: usize, omega: f64) -> Vec<SMatrix<Complex64, 2, 2>> {
        self.strips
            .iter()
            .zip(&self.tables[sigma_index])
            .map(|(s, t)| {
                let k = s.reduced_frequency(omega.abs().max(1e-9));
                s.section_matrix(&interpolate(&db.ln_k_grid, &t.coefficients, k), &db.settings)
            })
            .collect()
    }
}
