//! `cargo bench --bench cascade`: µs per full coefficient set (N = 12) for a compressible
//! cascade, an incompressible cascade and the isolated compressible (Possio) airfoil.
use propflutter::aero::cascade::{cascade_coefficients, CascadeParams};
use std::hint::black_box;
use std::time::Instant;

fn time(label: &str, p: &CascadeParams, reps: usize) {
    // warm-up
    let _ = cascade_coefficients(p).unwrap();
    let t = Instant::now();
    let mut acc = 0.0;
    for j in 0..reps {
        let mut q = p.clone();
        q.interblade_phase += 1e-6 * j as f64; // defeat any constant folding
        acc += cascade_coefficients(black_box(&q)).unwrap().coefficients.l_h.re;
    }
    let us = t.elapsed().as_secs_f64() * 1e6 / reps as f64;
    black_box(acc);
    println!("{label:<58} {us:>9.1} µs per set");
}

fn main() {
    let deg = f64::to_radians;
    let cascade = |m: f64, k: f64, xi: f64, s: f64, sig: f64, n: usize| CascadeParams {
        mach: m,
        reduced_frequency: k,
        interblade_phase: deg(sig),
        stagger: deg(xi),
        spacing: s,
        isolated: false,
        points: n,
    };
    time("cascade M=0.7 k=0.5 xi=45 s/c=1 sigma=60 N=12", &cascade(0.7, 0.5, 45.0, 1.0, 60.0, 12), 2000);
    time("cascade M=0.5 k=0.5 xi=30 s/c=1 sigma=60 N=12", &cascade(0.5, 0.5, 30.0, 1.0, 60.0, 12), 2000);
    time("cascade M=0   k=0.5 xi=0  s/c=1 sigma=90 N=12", &cascade(0.0, 0.5, 0.0, 1.0, 90.0, 12), 2000);
    time("cascade M=0.8 k=1.0 xi=60 s/c=0.8 sigma=-90 N=12", &cascade(0.8, 1.0, 60.0, 0.8, -90.0, 12), 2000);
    time("cascade M=0.7 k=0.5 xi=45 s/c=1 sigma=60 N=16", &cascade(0.7, 0.5, 45.0, 1.0, 60.0, 16), 1000);
    time("cascade M=0.7 k=0.5 xi=45 s/c=200 sigma=0 N=12", &cascade(0.7, 0.5, 45.0, 200.0, 0.0, 12), 50);
    let iso = |m: f64, k: f64| CascadeParams { mach: m, reduced_frequency: k, isolated: true, ..Default::default() };
    time("isolated (Possio) M=0.5 k=0.5 N=12", &iso(0.5, 0.5), 500);
    time("isolated (Possio) M=0.8 k=1.0 N=12", &iso(0.8, 1.0), 500);
    time("isolated (Theodorsen closed form) M=0 k=0.5", &iso(0.0, 0.5), 20000);
}
