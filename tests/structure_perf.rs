//! Timing harness of the structural half of the flutter line (ignored by default):
//! `cargo test --release --test structure_perf -- --ignored --nocapture`.
//! The strips come from `strips_at` (no aerodynamic tables), so it also runs under callgrind.

use propflutter::aero::momentum::MomentumSolution;
use propflutter::coupling::steady::steady_load_vector;
use propflutter::coupling::strip::Strip;
use propflutter::flutter::aero_line::strips_at;
use propflutter::flutter::operating::{operating_line, OperatingPoint};
use propflutter::prelude::{preset, Case};
use propflutter::structure::{
    continue_equilibrium, continue_equilibrium_from, line_guess, linearise, natural_modes, predict_state, BladeModel, Equilibrium,
    NewtonSettings,
};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

type Line = Vec<(OperatingPoint, Vec<Strip>, Option<MomentumSolution>)>;

fn line(case: &Case) -> Line {
    let problem = case.to_problem().unwrap();
    let layout = problem.strip_layout();
    operating_line(&problem)
        .into_iter()
        .map(|p| {
            let (s, m) = strips_at(&problem, &layout, &p).unwrap();
            (p, s, m)
        })
        .collect()
}

/// Equilibria along the line: (ms, Newton iterations).
#[inline(never)]
fn equilibria(case: &Case, fiber: f64, line: &Line) -> (f64, usize, Vec<Equilibrium>, BladeModel) {
    let model = BladeModel::from_case(case, fiber).unwrap();
    let t = Instant::now();
    let mut eqs: Vec<Equilibrium> = Vec::new();
    for (p, strips, mom) in line {
        let loads = mom.as_ref().map(|s| steady_load_vector(&model, strips, s));
        let eq = continue_equilibrium(&model, eqs.last(), p.omega, loads.as_ref(), &NewtonSettings::default()).unwrap();
        eqs.push(eq);
    }
    let its = eqs.iter().map(|e| e.iterations).sum();
    (t.elapsed().as_secs_f64() * 1e3, its, eqs, model)
}

#[inline(never)]
fn linearise_all(model: &BladeModel, eqs: &[Equilibrium]) -> Vec<propflutter::structure::LinearSystem> {
    eqs.iter().map(|e| linearise(model, e)).collect()
}

#[inline(never)]
fn eigen_all(systems: &[propflutter::structure::LinearSystem], count: usize) -> usize {
    systems.iter().map(|s| natural_modes(s, count).unwrap().len()).sum()
}

#[inline(never)]
fn eigen_all_full(systems: &[propflutter::structure::LinearSystem], count: usize) -> usize {
    systems.iter().map(|s| propflutter::structure::natural_modes_full(s, count).unwrap().len()).sum()
}

#[test]
#[ignore]
fn structure_line_breakdown() {
    let case = preset("sr3").unwrap();
    let l = line(&case);
    let count = case.analysis.modes + 3;
    let reps: usize = std::env::var("PERF_REPS").ok().and_then(|s| s.parse().ok()).unwrap_or(7);
    let (mut t_eq, mut t_lin, mut t_eig, mut t_full, mut its) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), 0);
    for rep in 0..reps {
        let (ms, it, eqs, model) = equilibria(&case, 30.0 + rep as f64 * 1e-9, &l);
        t_eq.push(ms);
        its = it;
        let t = Instant::now();
        let systems = linearise_all(&model, &eqs);
        t_lin.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        assert!(eigen_all(&systems, count) > 0);
        t_eig.push(t.elapsed().as_secs_f64() * 1e3);
        if std::env::var("PERF_FULL").is_ok() {
            let t = Instant::now();
            assert!(eigen_all_full(&systems, count) > 0);
            t_full.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    let n = l.len() as f64;
    eprintln!(
        "points {n} | equilibrium {:.2} ms ({its} Newton iterations) | linearise {:.2} ms | eigen {:.2} ms ({:.3} ms/point)",
        median(t_eq),
        median(t_lin),
        median(t_eig.clone()),
        median(t_eig) / n
    );
    if !t_full.is_empty() {
        eprintln!("full reference solver: {:.3} ms/point", median(t_full) / n);
    }
}

/// Warm starts of the steady states: (ms, Newton iterations) along the line for
/// `guess(i, equilibria so far)`.
/// A guess for point i from the states solved so far.
type Guess<'a> = &'a dyn Fn(usize, &[Equilibrium]) -> Option<nalgebra::DVector<f64>>;

fn warm_line(case: &Case, fiber: f64, line: &Line, guess: Guess) -> (f64, usize, Vec<Equilibrium>) {
    let model = BladeModel::from_case(case, fiber).unwrap();
    let t = Instant::now();
    let mut eqs: Vec<Equilibrium> = Vec::new();
    for (i, (p, strips, mom)) in line.iter().enumerate() {
        let loads = mom.as_ref().map(|s| steady_load_vector(&model, strips, s));
        let g = guess(i, &eqs);
        let eq = continue_equilibrium_from(&model, eqs.last(), g.as_ref(), p.omega, loads.as_ref(), &NewtonSettings::default()).unwrap();
        eqs.push(eq);
    }
    (t.elapsed().as_secs_f64() * 1e3, eqs.iter().map(|e| e.iterations).sum(), eqs)
}

#[test]
#[ignore]
fn equilibrium_warm_starts() {
    let case = preset("sr3").unwrap();
    let l = line(&case);
    let secant = |i: usize, eqs: &[Equilibrium]| predict_state(&eqs[i.saturating_sub(2)..], l[i].0.omega);
    let quad = |i: usize, eqs: &[Equilibrium]| predict_state(eqs, l[i].0.omega);
    let (ms, its, base) = warm_line(&case, 30.0, &l, &|_, _| None);
    eprintln!("cold continuation: {its} iterations, {ms:.2} ms");
    let (ms, its, sec) = warm_line(&case, 30.0, &l, &secant);
    let dq = base.iter().zip(&sec).map(|(a, b)| (&a.q - &b.q).norm() / a.q.norm()).fold(0.0, f64::max);
    eprintln!("secant along the line: {its} iterations, {ms:.2} ms, max |Δq|/|q| vs cold {dq:.1e}");
    let (ms, its, _) = warm_line(&case, 30.0, &l, &quad);
    eprintln!("quadratic along the line: {its} iterations, {ms:.2} ms");
    for step in [0.5, 1.0, 5.0] {
        let (_, _, prev) = warm_line(&case, 30.0 - step, &l, &quad);
        let (ms, its, _) = warm_line(&case, 30.0, &l, &|i, _| Some(prev[i].q.clone()));
        eprintln!("fibre step {step}°: previous fibre, same point: {its} iterations, {ms:.2} ms");
        let (ms, its, _) = warm_line(&case, 30.0, &l, &|i, eqs| {
            if i == 0 {
                Some(prev[0].q.clone())
            } else {
                Some(&prev[i].q + (&eqs[i - 1].q - &prev[i - 1].q))
            }
        });
        eprintln!("fibre step {step}°: previous fibre + change at the previous point: {its} iterations, {ms:.2} ms");
        let (ms, its, _) = warm_line(&case, 30.0, &l, &|i, eqs| line_guess(eqs, Some(&prev), l[i].0.omega));
        eprintln!("fibre step {step}°: line predictor + its error at the previous fibre: {its} iterations, {ms:.2} ms");
    }
}

/// A whole fibre move as the flutter code would do it with the warm starts, on one thread (as in
/// wasm): model, steady states by `line_guess` from the previous fibre angle, linearisation,
/// modes, the previous angle 1° away. Against the current calls (continuation from the previous point, `natural_modes_full`).
#[test]
#[ignore]
fn fibre_move_single_thread() {
    use propflutter::structure::natural_modes_full;
    let case = preset("sr3").unwrap();
    let l = line(&case);
    let count = case.analysis.modes + 3;
    let (_, _, previous) = warm_line(&case, 29.0, &l, &|i, eqs| predict_state(eqs, l[i].0.omega));
    let (mut old, mut new, mut its) = (Vec::new(), Vec::new(), 0);
    for rep in 0..7 {
        let fiber = 30.0 + rep as f64 * 1e-9;
        let t = Instant::now();
        let model = BladeModel::from_case(&case, fiber).unwrap();
        let mut eqs: Vec<Equilibrium> = Vec::new();
        for (p, strips, mom) in &l {
            let loads = mom.as_ref().map(|s| steady_load_vector(&model, strips, s));
            eqs.push(continue_equilibrium(&model, eqs.last(), p.omega, loads.as_ref(), &NewtonSettings::default()).unwrap());
        }
        for e in &eqs {
            natural_modes_full(&linearise(&model, e), count).unwrap();
        }
        old.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        let model = BladeModel::from_case(&case, fiber).unwrap();
        let mut eqs: Vec<Equilibrium> = Vec::new();
        for (p, strips, mom) in &l {
            let loads = mom.as_ref().map(|s| steady_load_vector(&model, strips, s));
            let g = line_guess(&eqs, Some(&previous), p.omega);
            eqs.push(
                continue_equilibrium_from(&model, eqs.last(), g.as_ref(), p.omega, loads.as_ref(), &NewtonSettings::default()).unwrap(),
            );
        }
        for e in &eqs {
            natural_modes(&linearise(&model, e), count).unwrap();
        }
        new.push(t.elapsed().as_secs_f64() * 1e3);
        its = eqs.iter().map(|e| e.iterations).sum();
    }
    eprintln!("fibre move, one thread: before {:.2} ms, after {:.2} ms ({its} Newton iterations)", median(old), median(new));
}
