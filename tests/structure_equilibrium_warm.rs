//! Warm starts of the steady equilibrium (`continue_equilibrium_from`, `predict_state`,
//! `line_guess`): the same converged states as the plain continuation, in fewer Newton
//! iterations; a poor or unusable guess falls back to the continuation.

use nalgebra::DVector;
use propflutter::coupling::steady::steady_load_vector;
use propflutter::flutter::aero_line::strips_at;
use propflutter::flutter::operating::operating_line;
use propflutter::prelude::preset;
use propflutter::structure::assembly::potential_gradient;
use propflutter::structure::{
    continue_equilibrium, continue_equilibrium_from, line_guess, predict_state, BladeModel, Equilibrium, NewtonSettings,
};

/// A guess for point i from the states solved so far.
type Guess<'a> = &'a dyn Fn(usize, &[Equilibrium]) -> Option<DVector<f64>>;

/// The SR-3 operating line at `fiber` with its steady aerodynamic loads; `guess(i, path)`.
fn line(fiber: f64, guess: Guess) -> Vec<Equilibrium> {
    let case = preset("sr3").unwrap();
    let model = BladeModel::from_case(&case, fiber).unwrap();
    let layout = propflutter::input::strip_layout(&case).unwrap();
    let mut path: Vec<Equilibrium> = Vec::new();
    let problem = case.to_problem().unwrap();
    for (i, p) in operating_line(&problem).iter().enumerate() {
        let (strips, mom) = strips_at(&problem, &layout, p).unwrap();
        let loads = mom.as_ref().map(|s| steady_load_vector(&model, &strips, s));
        let g = guess(i, &path);
        let eq = continue_equilibrium_from(&model, path.last(), g.as_ref(), p.omega, loads.as_ref(), &NewtonSettings::default()).unwrap();
        // The convergence criterion is the continuation's.
        let (r, _) = potential_gradient(&model, &eq.q, p.omega, false);
        let (r0, _) = potential_gradient(&model, &DVector::zeros(model.ndof()), p.omega, false);
        let f = loads.clone().unwrap_or_else(|| DVector::zeros(model.ndof()));
        assert!((r - &f).norm() <= 1e-9 * (r0.norm() + f.norm()), "point {i}");
        path.push(eq);
    }
    path
}

fn iterations(path: &[Equilibrium]) -> usize {
    path.iter().map(|e| e.iterations).sum()
}

fn max_difference(a: &[Equilibrium], b: &[Equilibrium]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (&x.q - &y.q).norm() / x.q.norm()).fold(0.0, f64::max)
}

#[test]
fn predictors_reach_the_same_states_in_fewer_iterations() {
    let cold = line(30.0, &|_, _| None);
    let sr3 = preset("sr3").unwrap().to_problem().unwrap();
    let along = line(30.0, &|i, path| predict_state(path, operating_line(&sr3)[i].omega));
    let previous = line(29.0, &|i, path| predict_state(path, operating_line(&sr3)[i].omega));
    let across = line(30.0, &|i, path| line_guess(path, Some(&previous), previous[i].omega));
    eprintln!(
        "Newton iterations per line: cold {}, along the line {}, from the previous fibre angle {}",
        iterations(&cold),
        iterations(&along),
        iterations(&across)
    );
    assert!(iterations(&along) < iterations(&cold));
    assert!(iterations(&across) < iterations(&along));
    // The same states to within the Newton tolerance (relative residual 1e-9).
    assert!(max_difference(&cold, &along) < 1e-7, "{}", max_difference(&cold, &along));
    assert!(max_difference(&cold, &across) < 1e-7, "{}", max_difference(&cold, &across));
}

#[test]
fn unusable_or_poor_guesses_fall_back_to_the_continuation() {
    let case = preset("sr3").unwrap();
    let model = BladeModel::from_case(&case, 30.0).unwrap();
    let s = NewtonSettings::default();
    let omega = 837.8;
    let reference = continue_equilibrium(&model, None, omega, None, &s).unwrap();
    let n = model.ndof();
    let wrong_size = DVector::zeros(3);
    let non_finite = DVector::from_element(n, f64::NAN);
    let wild = DVector::from_fn(n, |i, _| if i % 2 == 0 { 3.0 } else { -3.0 });
    for guess in [None, Some(&wrong_size), Some(&non_finite), Some(&wild)] {
        let eq = continue_equilibrium_from(&model, None, guess, omega, None, &s).unwrap();
        assert!((&eq.q - &reference.q).norm() <= 1e-7 * reference.q.norm());
    }
    // A converged state as its own guess: no iteration needed.
    let eq = continue_equilibrium_from(&model, None, Some(&reference.q), omega, None, &s).unwrap();
    assert_eq!(eq.iterations, 0);
    assert_eq!(eq.q, reference.q);
    // Bad inputs are still rejected.
    assert!(continue_equilibrium_from(&model, None, Some(&reference.q), f64::NAN, None, &s).is_err());
}

#[test]
fn predict_state_is_the_lagrange_polynomial_in_omega() {
    let state = |omega: f64| Equilibrium {
        omega,
        q: DVector::from_vec(vec![1.0 + omega * omega, 2.0 * omega]),
        iterations: 0,
        residual: 0.0,
        loads: None,
    };
    let path = vec![state(1.0), state(2.0), state(4.0)];
    // Quadratic through three states: exact for q(Ω) quadratic.
    let q = predict_state(&path, 5.0).unwrap();
    assert!((q[0] - 26.0).abs() < 1e-12 && (q[1] - 10.0).abs() < 1e-12);
    // Two states: the secant.
    let q = predict_state(&path[1..], 6.0).unwrap();
    assert!((q[0] - (17.0 + (17.0 - 5.0))).abs() < 1e-12);
    assert!(predict_state(&path[..1], 3.0).is_none());
    assert!(predict_state(&[state(1.0), state(1.0)], 3.0).is_none());
    // line_guess without a previous line is the predictor; with one, it corrects by the
    // predictor's error there (exact for a shift of the whole line).
    assert_eq!(line_guess(&path, None, 5.0), predict_state(&path, 5.0));
    let shift = |e: &Equilibrium| Equilibrium { q: &e.q + DVector::from_vec(vec![0.5, -0.25]), ..e.clone() };
    let previous: Vec<Equilibrium> = [1.0, 2.0, 4.0, 5.0].iter().map(|&w| state(w)).collect();
    let shifted: Vec<Equilibrium> = previous[..3].iter().map(shift).collect();
    let g = line_guess(&shifted, Some(&previous), 5.0).unwrap();
    assert!((g - shift(&previous[3]).q).norm() < 1e-12);
}
