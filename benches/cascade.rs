//! `cargo bench --bench cascade`: µs per full coefficient set (N = 12 unless stated) for
//! compressible and incompressible cascades and the isolated compressible (Possio) airfoil, and
//! per set of an 8-σ `cascade_coefficients_phases` batch.
//! Plain `std::time::Instant` loop; each case is timed in 7 batches and the minimum and median
//! batch are printed (the minimum is the figure least disturbed by other load on the machine).
use propflutter::aero::cascade::collocation::{points, solve};
use propflutter::aero::cascade::kernel::CascadeKernel;
use propflutter::aero::cascade::waves::Flow;
use propflutter::aero::cascade::{cascade_coefficients, cascade_coefficients_phases, CascadeParams};
use std::hint::black_box;
use std::time::Instant;

const BATCHES: usize = 7;

/// (minimum, median) over `BATCHES` batches of µs per set: each batch makes `reps` calls
/// `call(batch, j)`, each solving `sets_per_call` coefficient sets.
fn per_set_batches(reps: usize, sets_per_call: usize, mut call: impl FnMut(usize, usize)) -> (f64, f64) {
    let mut v: Vec<f64> = (0..BATCHES)
        .map(|b| {
            let t = Instant::now();
            for j in 0..reps {
                call(b, j);
            }
            t.elapsed().as_secs_f64() * 1e6 / (reps * sets_per_call) as f64
        })
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    (v[0], v[v.len() / 2])
}

/// Times one case twice: consecutive calls differing only in σ (as in a σ loop: the per-thread
/// caches of the σ-independent work hit) and differing in stagger (a new blade row each call: only
/// the (M, k, N) collocation context is reused).
fn time(label: &str, p: &CascadeParams, reps: usize) {
    let _ = cascade_coefficients(p).unwrap(); // warm-up
    let mut acc = 0.0;
    let mut run = |vary_row: bool| {
        per_set_batches(reps, 1, |_, j| {
            let mut q = p.clone();
            if vary_row {
                q.stagger += 1e-9 * j as f64;
            } else {
                q.interblade_phase += 1e-9 * j as f64; // defeat any constant folding
            }
            acc += cascade_coefficients(black_box(&q)).unwrap().coefficients.l_h.re;
        })
    };
    let (lo, med) = run(false);
    let (lo_r, med_r) = run(true);
    black_box(acc);
    println!("{label:<52} min {lo:>8.1} µs  median {med:>8.1} µs per set (new row each call: min {lo_r:.1}, median {med_r:.1})");
}

/// µs per set through `cascade_coefficients_phases` (8 σ per call sharing the σ-independent work).
fn time_phases(label: &str, p: &CascadeParams, reps: usize) {
    let sigmas: Vec<f64> = (0..8).map(|j| (-180.0 + 45.0 * j as f64 + 7.0f64).to_radians()).collect();
    let _ = cascade_coefficients_phases(p, &sigmas).unwrap();
    let mut acc = 0.0;
    let (lo, med) = per_set_batches(reps, sigmas.len(), |_, j| {
        let mut q = p.clone();
        q.stagger += 1e-9 * j as f64; // a new blade row each call (no cache carry-over)
        acc += cascade_coefficients_phases(black_box(&q), &sigmas).unwrap()[3].coefficients.l_h.re;
    });
    black_box(acc);
    println!("{label:<52} min {lo:>8.1} µs  median {med:>8.1} µs per set");
}

/// µs per set in the p-k loop's pattern: one blade row (M, ξ, s/c, σ fixed), a new reduced
/// frequency every call, spread over [k_lo, k_hi] (the σ- and λ-independent tail work is shared,
/// the (M, k) collocation context is new each call).
fn time_pk_pattern(label: &str, p: &CascadeParams, k_lo: f64, k_hi: f64, reps: usize) {
    let mut acc = 0.0;
    let (lo, med) = per_set_batches(reps, 1, |b, j| {
        let mut q = p.clone();
        let u = ((j * 7919 + b * 13) % reps) as f64 / reps as f64;
        q.reduced_frequency = k_lo * (k_hi / k_lo).powf(u) * (1.0 + 1e-9 * b as f64);
        acc += cascade_coefficients(black_box(&q)).unwrap().coefficients.l_h.re;
    });
    black_box(acc);
    println!("{label:<52} min {lo:>8.1} µs  median {med:>8.1} µs per set");
}

/// Split of one cascade set into kernel set-up, kernel matrix and log correction + solve (minimum of batches).
fn breakdown(m: f64, k: f64, xi_deg: f64, s: f64, sig_deg: f64, n: usize, reps: usize) {
    let flow = Flow::new(m, k, xi_deg.to_radians(), s, sig_deg.to_radians());
    let (_, _, zv, zc) = points(n);
    let ker = CascadeKernel::new(flow).unwrap();
    let kraw = ker.matrix(&zc, &zv);
    let best = |f: &dyn Fn()| per_set_batches(reps, 1, |_, _| f()).0;
    let t_new = best(&|| {
        black_box(CascadeKernel::new(black_box(flow)).unwrap());
    });
    let t_mat = best(&|| {
        black_box(ker.matrix(black_box(&zc), &zv));
    });
    let t_solve = best(&|| {
        black_box(solve(black_box(kraw.clone()), m, 2.0 * k, n).unwrap());
    });
    println!(
        "  breakdown M={m} k={k} xi={xi_deg} s/c={s} N={n}: set-up {t_new:.1} µs, matrix {t_mat:.1} µs ({} modes/side), log correction + solve {t_solve:.1} µs",
        ker.modes_per_side()
    );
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
    time("cascade M=0.7 k=0.5 xi=45 s/c=1 sigma=60", &cascade(0.7, 0.5, 45.0, 1.0, 60.0, 12), 500);
    time("cascade M=0.5 k=0.5 xi=30 s/c=1 sigma=60", &cascade(0.5, 0.5, 30.0, 1.0, 60.0, 12), 500);
    time("cascade M=0   k=0.5 xi=0  s/c=1 sigma=90", &cascade(0.0, 0.5, 0.0, 1.0, 90.0, 12), 500);
    time("cascade M=0.8 k=1.0 xi=60 s/c=0.8 sigma=-90", &cascade(0.8, 1.0, 60.0, 0.8, -90.0, 12), 500);
    time("cascade M=0.7 k=0.5 xi=45 s/c=1 sigma=60 N=16", &cascade(0.7, 0.5, 45.0, 1.0, 60.0, 16), 300);
    time("cascade M=0.7 k=0.5 xi=45 s/c=1 sigma=60 N=8", &cascade(0.7, 0.5, 45.0, 1.0, 60.0, 8), 500);
    time("cascade M=0.85 k=2 xi=60 s/c=2 sigma=-90 N=8", &cascade(0.85, 2.0, 60.0, 2.0, -90.0, 8), 200);
    time_phases("phases x8: M=0.7 k=0.5 xi=45 s/c=1 N=8", &cascade(0.7, 0.5, 45.0, 1.0, 0.0, 8), 60);
    time_phases("phases x8: M=0.85 k=2 xi=60 s/c=2 N=8", &cascade(0.85, 2.0, 60.0, 2.0, 0.0, 8), 25);
    time_pk_pattern("p-k pattern: M=0.7 xi=45 s/c=1.2 sigma=90 N=8, k 0.2-2", &cascade(0.7, 0.5, 45.0, 1.2, 90.0, 8), 0.2, 2.0, 400);
    time_pk_pattern("p-k pattern: M=0.5 xi=60 s/c=2.5 sigma=-45 N=8, k 0.5-8", &cascade(0.5, 0.5, 60.0, 2.5, -45.0, 8), 0.5, 8.0, 200);
    time("cascade M=0.7 k=0.5 xi=45 s/c=200 sigma=0", &cascade(0.7, 0.5, 45.0, 200.0, 0.0, 12), 10);
    breakdown(0.7, 0.5, 45.0, 1.0, 60.0, 12, 500);
    breakdown(0.0, 0.5, 0.0, 1.0, 90.0, 12, 500);
    let iso = |m: f64, k: f64| CascadeParams { mach: m, reduced_frequency: k, isolated: true, ..Default::default() };
    time("isolated (Possio) M=0.5 k=0.5", &iso(0.5, 0.5), 200);
    time("isolated (Possio) M=0.8 k=1.0", &iso(0.8, 1.0), 200);
    time("isolated (Theodorsen closed form) M=0 k=0.5", &iso(0.0, 0.5), 20000);
}
