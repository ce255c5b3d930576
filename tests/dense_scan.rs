//! An independent brute-force oracle for the flutter onset (docs/method/flutter.md §3): a dense
//! scan of the operating line, against which the reported onset must never be late.
//!
//! **What the oracle is.** The case's line (its own `mach_min`, `mach_max`, air, advance ratio) on
//! 141 equally spaced flight Mach points, every interblade phase σ = 360°·n/B, grid roots only
//! (`FlutterSession::grid_roots_exact`: no probes, no crossings located), each root continued along
//! the line from the previous point's root (as the solver's grid stage does), with Smith's theory
//! solved at every trial frequency. Its result M_d is the lowest grid Mach at which any converged
//! root of any mode at any σ has growth rate g = Re p − 1e-7|p| > 0 (`propflutter::units::growth`). The
//! first crossing of the roots it follows lies in (M_d − h, M_d], h = (mach_max − mach_min)/140
//! (0.005 on SR-3): M_d is an upper bound on it, to the grid step.
//!
//! **The checks** (per case: SR-3, fibre sweep Λ_F, `analysis.elements`, `analysis.structural_damping`):
//! 1. the onset of `FlutterSession::new(&problem)?.solve(Λ_F)` on the case's own 25-point line is
//!    never later than M_d + 1e-4 (when the scan finds no flutter the solve may report any);
//! 2. the lower bound: the reported onset's mode at the reported σ is unstable just above the
//!    onset, on a line of that σ alone from `mach_min` to exactly onset + 1e-4 at the dense
//!    spacing (so the root is continued from the start, not started afresh near the onset), exact
//!    aerodynamics: an onset may be early only where the solution can show the mode unstable.
//!
//! **What the oracle is not.**
//! * Not a proof of stability below M_d: an unstable band narrower than h between two dense
//!   points is not seen, and an unconverged root is unknown, not stable (the table lists them,
//!   and says when any precede M_d).
//! * Not a unique answer where p-k has several fixed points ω = Im p(ω) for one mode (next to an
//!   acoustic cut-on, several coexisting p-k branches): the continued root sits on whichever the
//!   continuation reaches, and may change branch between two dense points. The scan then shows a
//!   sudden jump of Re p (and usually of Im p) between neighbouring points, much larger than the
//!   changes on either side; the biggest such jumps of each case are printed. M_d is the first
//!   unstable point of the branches the continuation followed, no more; a branch the scan does
//!   not sit on may be unstable earlier.
//! * Not independent of the model: it shares the structure, the modal line and its mode tracking,
//!   the p-k root and Smith's theory with the solver. It checks the search for crossings between
//!   grid points (`onset.rs`), which it does not use, not the physics.
//!
//! `DENSE_SCAN_DUMP=<dir>` writes each scan's grid roots there as JSON (a `FlutterSolution`).
//!
//! Tiers: two cases in the default run (Λ_F 30°, 12 elements, ζ_s 0.005; Λ_F 45°, 36 elements,
//! ζ_s 0), the whole matrix Λ_F 0/15/30/45/60° × 12/24/36 elements × ζ_s 0/0.005/0.015/0.02
//! behind `#[ignore]`, one test per damping value, each printing its table and failing at the end
//! with every violating case; and the oracle's own resolution (141 vs 281 points), also ignored.

use num_complex::Complex64;
use propflutter::flutter::aero_line::default_settings;
use propflutter::flutter::Onset;
use propflutter::input::Operating;
use propflutter::prelude::{preset, Case, FlutterSession, FlutterSolution};
use propflutter::units::growth;
use std::fmt::Write as _;
use std::time::Instant;

/// Points of the dense line: 140 intervals.
const DENSE: usize = 141;
/// How far past M_d the reported onset may be, and how far above the onset the lower bound looks.
const SLACK: f64 = 1e-4;
const FIBRES: [f64; 5] = [0.0, 15.0, 30.0, 45.0, 60.0];
const ELEMENTS: [usize; 3] = [12, 24, 36];
/// A root is near the stability boundary below this damping ratio.
const NEAR_NEUTRAL: f64 = 0.02;

/// One case of the matrix.
#[derive(Debug, Clone, Copy)]
struct Key {
    fiber_deg: f64,
    elements: usize,
    damping: f64,
}

impl std::fmt::Display for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Λ_F {:>2}° n {:>2} ζ_s {:.3}", self.fiber_deg, self.elements, self.damping)
    }
}

/// The SR-3 preset with `elements`, `damping`, and `speeds` points between `mach_min` and `mach_max`
/// (`None`: the preset's own).
fn sr3(key: Key, speeds: Option<usize>, mach_max: Option<f64>) -> Case {
    let mut case = preset("sr3").unwrap();
    case.analysis.elements = key.elements;
    case.analysis.structural_damping = key.damping;
    if let Operating::Propeller { speeds: n, mach_max: top, .. } = &mut case.operating {
        if let Some(s) = speeds {
            *n = s;
        }
        if let Some(m) = mach_max {
            *top = m;
        }
    }
    case
}

fn mach_range(case: &Case) -> (f64, f64) {
    match case.operating {
        Operating::Propeller { mach_min, mach_max, .. } => (mach_min, mach_max),
        _ => panic!("a propeller line"),
    }
}

fn g_of(p: [f64; 2]) -> f64 {
    growth(Complex64::new(p[0], p[1]))
}

/// A root of the scan: where, which, what.
#[derive(Debug, Clone, Copy)]
struct At {
    mach: f64,
    sigma_deg: f64,
    mode: usize,
    p: [f64; 2],
}

/// A jump of Re p between neighbouring dense points of one curve (σ, mode), by how much it
/// exceeds the changes next to it: `excess` = |Δ_i − (Δ_{i−1} + Δ_{i+1})/2| [1/s].
#[derive(Debug, Clone, Copy)]
struct Jump {
    from: At,
    to: At,
    excess: f64,
}

/// A curve (σ, mode) of the scan that is unstable somewhere.
#[derive(Debug, Clone, Copy)]
struct Unstable {
    /// Its first unstable root.
    first: At,
    /// The converged root of the dense point before (`None` at the line's start or after an
    /// unconverged root).
    before: Option<At>,
    /// Its biggest jump of Re p up to the first unstable root: how smoothly it got there.
    worst: Option<Jump>,
}

/// The dense scan of one case.
#[derive(Debug, Clone)]
struct Scan {
    points: usize,
    /// The scan's last Mach (a line cut at its last subsonic point ends below `mach_max`).
    last_mach: f64,
    /// The first unstable grid root (lowest Mach; at that Mach, the largest g).
    first: Option<At>,
    /// Every curve (σ, mode) unstable somewhere, by the Mach of its first unstable root.
    curves: Vec<Unstable>,
    unconverged: Vec<At>,
    /// The biggest jumps of Re p, biggest first: of all curves, and of those near the stability
    /// boundary (damping ratio −Re p/|p| below 2 % at either end), where a jump can move M_d.
    jumps: Vec<Jump>,
    neutral_jumps: Vec<Jump>,
    seconds: f64,
}

impl Scan {
    fn m_d(&self) -> Option<f64> {
        self.first.map(|a| a.mach)
    }

    fn unconverged_before(&self) -> usize {
        let m_d = self.m_d().unwrap_or(f64::INFINITY);
        self.unconverged.iter().filter(|u| u.mach < m_d).count()
    }
}

/// The oracle: the case's line on `points` points, grid roots with exact aerodynamics.
fn dense_scan(key: Key, points: usize) -> Scan {
    dense_scan_with_roots(key, points).0
}

/// As [`dense_scan`], with the grid roots.
fn dense_scan_with_roots(key: Key, points: usize) -> (Scan, FlutterSolution) {
    let t = Instant::now();
    let problem = sr3(key, Some(points), None).to_problem().unwrap();
    let sol = FlutterSession::new(&problem).unwrap().grid_roots_exact(key.fiber_deg).unwrap();
    let mut scan = scan_of(&sol);
    scan.seconds = t.elapsed().as_secs_f64();
    // The raw grid roots, for a look at the curves without solving again.
    if let Some(dir) = std::env::var_os("DENSE_SCAN_DUMP") {
        let name = format!("sr3_fibre{}_n{}_damping{}_{}pts.json", key.fiber_deg, key.elements, key.damping, points);
        std::fs::write(std::path::Path::new(&dir).join(name), serde_json::to_string(&sol).unwrap()).unwrap();
    }
    (scan, sol)
}

/// The roots of `coarse` and of `fine` (twice as dense: its even points are `coarse`'s) at the
/// common points, both converged, whose p differ by more than 1e-3 |p|: the continuation reached
/// another p-k branch on the finer line. Biggest difference first.
fn branch_differences(coarse: &FlutterSolution, fine: &FlutterSolution) -> Vec<(At, At, f64)> {
    let mut out = Vec::new();
    for (a, b) in coarse.phases.iter().zip(&fine.phases) {
        assert_eq!(a.sigma_deg, b.sigma_deg);
        for (i, sa) in a.speeds.iter().enumerate() {
            let sb = &b.speeds[2 * i];
            assert!((sa.mach - sb.mach).abs() < 1e-9, "not a common point: M {} vs {}", sa.mach, sb.mach);
            for (ra, rb) in sa.roots.iter().zip(&sb.roots) {
                let (pa, pb) = (Complex64::new(ra.p[0], ra.p[1]), Complex64::new(rb.p[0], rb.p[1]));
                let d = (pa - pb).norm() / pa.norm();
                if ra.converged && rb.converged && d > 1e-3 {
                    let at = |p: [f64; 2]| At { mach: sa.mach, sigma_deg: a.sigma_deg, mode: ra.mode, p };
                    out.push((at(ra.p), at(rb.p), d));
                }
            }
        }
    }
    out.sort_by(|x, y| y.2.total_cmp(&x.2));
    out
}

fn scan_of(sol: &FlutterSolution) -> Scan {
    let mut first: Option<(At, f64)> = None;
    let mut unconverged = Vec::new();
    let mut jumps = Vec::new();
    let mut curves = Vec::new();
    for phase in &sol.phases {
        let modes = phase.speeds[0].roots.len();
        for r in 0..modes {
            let curve: Vec<At> = phase
                .speeds
                .iter()
                .map(|s| At { mach: s.mach, sigma_deg: phase.sigma_deg, mode: s.roots[r].mode, p: s.roots[r].p })
                .collect();
            let converged: Vec<bool> = phase.speeds.iter().map(|s| s.roots[r].converged).collect();
            for (a, &ok) in curve.iter().zip(&converged) {
                if !ok {
                    unconverged.push(*a);
                    continue;
                }
                let g = g_of(a.p);
                let earlier = match first {
                    None => true,
                    Some((f, fg)) => a.mach < f.mach || (a.mach == f.mach && g > fg),
                };
                if g > 0.0 && earlier {
                    first = Some((*a, g));
                }
            }
            // Δ_i = Re p_{i+1} − Re p_i, compared with the changes on either side.
            let delta = |i: usize| (converged[i] && converged[i + 1]).then(|| curve[i + 1].p[0] - curve[i].p[0]);
            let mut here = Vec::new();
            for i in 0..curve.len() - 1 {
                let Some(d) = delta(i) else { continue };
                let side: Vec<f64> =
                    [i.checked_sub(1), Some(i + 1).filter(|&j| j + 1 < curve.len())].into_iter().flatten().filter_map(delta).collect();
                let expected = if side.is_empty() { 0.0 } else { side.iter().sum::<f64>() / side.len() as f64 };
                here.push((i, Jump { from: curve[i], to: curve[i + 1], excess: (d - expected).abs() }));
            }
            if let Some(i) = (0..curve.len()).find(|&i| converged[i] && g_of(curve[i].p) > 0.0) {
                curves.push(Unstable {
                    first: curve[i],
                    before: i.checked_sub(1).filter(|&j| converged[j]).map(|j| curve[j]),
                    worst: here.iter().filter(|(j, _)| *j < i).map(|(_, jump)| *jump).max_by(|a, b| a.excess.total_cmp(&b.excess)),
                });
            }
            jumps.extend(here.into_iter().map(|(_, jump)| jump));
        }
    }
    jumps.sort_by(|a, b| b.excess.total_cmp(&a.excess));
    let near = |a: &At| -a.p[0] < NEAR_NEUTRAL * Complex64::new(a.p[0], a.p[1]).norm();
    let neutral_jumps: Vec<Jump> = jumps.iter().filter(|j| near(&j.from) || near(&j.to)).take(3).copied().collect();
    jumps.truncate(3);
    unconverged.sort_by(|a, b| a.mach.total_cmp(&b.mach));
    curves.sort_by(|a, b| a.first.mach.total_cmp(&b.first.mach));
    let last_mach = sol.phases[0].speeds.last().map_or(f64::NAN, |s| s.mach);
    Scan {
        points: sol.phases[0].speeds.len(),
        last_mach,
        first: first.map(|f| f.0),
        curves,
        unconverged,
        jumps,
        neutral_jumps,
        seconds: 0.0,
    }
}

/// The lower bound (check 2): the onset's mode at its σ, on a line of that σ alone from the
/// case's `mach_min` to exactly onset + 1e-4 at the dense spacing, exact aerodynamics.
#[derive(Debug, Clone, Copy)]
struct LowerBound {
    mach: f64,
    points: usize,
    p: [f64; 2],
    converged: bool,
}

impl LowerBound {
    fn holds(&self) -> bool {
        self.converged && g_of(self.p) > 0.0
    }
}

fn lower_bound(key: Key, onset: &Onset) -> LowerBound {
    let (lo, hi) = mach_range(&sr3(key, None, None));
    let top = onset.mach + SLACK;
    let step = (hi - lo) / (DENSE - 1) as f64;
    let points = ((top - lo) / step).ceil() as usize + 1;
    let problem = sr3(key, Some(points.max(2)), Some(top)).to_problem().unwrap();
    let session = FlutterSession::with_phases(&problem, default_settings(&problem), &[onset.sigma_deg.to_radians()]).unwrap();
    let sol = session.grid_roots_exact(key.fiber_deg).unwrap();
    let last = sol.phases[0].speeds.last().unwrap();
    let root = &last.roots[onset.mode - 1];
    assert_eq!(root.mode, onset.mode);
    LowerBound { mach: last.mach, points: sol.phases[0].speeds.len(), p: root.p, converged: root.converged }
}

/// One case checked: the scan, the reported onset, the lower bound, what failed.
struct Checked {
    key: Key,
    scan: Scan,
    onset: Option<Onset>,
    bound: Option<LowerBound>,
    violations: Vec<String>,
    seconds: f64,
}

fn check(key: Key) -> Checked {
    let t = Instant::now();
    let scan = dense_scan(key, DENSE);
    let problem = sr3(key, None, None).to_problem().unwrap();
    let onset = FlutterSession::new(&problem).unwrap().solve(key.fiber_deg).unwrap().onset;
    let bound = onset.as_ref().map(|o| lower_bound(key, o));
    let mut violations = Vec::new();
    match (scan.m_d(), onset) {
        (Some(m_d), None) => violations.push(format!("the scan is unstable at M {m_d:.4}, the solve reports no flutter")),
        (Some(m_d), Some(o)) if o.mach > m_d + SLACK => {
            violations.push(format!("onset M {:.4} is later than M_d {m_d:.4} by {:.4}", o.mach, o.mach - m_d))
        }
        _ => {}
    }
    if let (Some(o), Some(b)) = (onset, bound) {
        if (b.mach - (o.mach + SLACK)).abs() > 1e-9 {
            violations.push(format!("the lower-bound line ends at M {:.5}, not at the onset + 1e-4 (cut?)", b.mach));
        } else if !b.holds() {
            violations.push(format!(
                "mode {} at σ {:.0}° is not unstable at M {:.5} (Re p {:.4}, g {:.3e}, converged {})",
                o.mode,
                o.sigma_deg,
                b.mach,
                b.p[0],
                g_of(b.p),
                b.converged
            ));
        }
    }
    let checked = Checked { key, scan, onset, bound, violations, seconds: t.elapsed().as_secs_f64() };
    eprintln!("{}", report(&checked));
    checked
}

fn report(c: &Checked) -> String {
    let s = &c.scan;
    let mut out = String::new();
    let m_d = match s.first {
        Some(a) => format!("M_d {:.4} (mode {} σ {:>3.0}°, Re p {:+.3})", a.mach, a.mode, a.sigma_deg, a.p[0]),
        None => format!("M_d none (stable to M {:.4})", s.last_mach),
    };
    let onset = match c.onset {
        Some(o) => format!("onset {:.4} (mode {} σ {:>3.0}°)", o.mach, o.mode, o.sigma_deg),
        None => "onset none".into(),
    };
    let diff = match (c.onset, s.m_d()) {
        (Some(o), Some(m)) => format!("Δ {:+.4}", o.mach - m),
        _ => "Δ   —    ".into(),
    };
    let bound = match c.bound {
        Some(b) => format!(
            "bound {} (M {:.5}, {} pts, g {:+.3e}{})",
            if b.holds() { "holds" } else { "FAILS" },
            b.mach,
            b.points,
            g_of(b.p),
            if b.converged { "" } else { ", unconverged" }
        ),
        None => "bound —".into(),
    };
    let _ = write!(
        out,
        "{} | {m_d} | {onset} | {diff} | {bound} | unconverged {} ({} before M_d) | {:.0} s (scan {:.0} s)",
        c.key,
        s.unconverged.len(),
        s.unconverged_before(),
        c.seconds,
        s.seconds
    );
    for u in &s.curves {
        let a = u.first;
        let before = u.before.map_or("—".into(), |b| format!("{:+.3} at M {:.4}", b.p[0], b.mach));
        let worst = u.worst.map_or("—".into(), |j| {
            format!("{:+.3}→{:+.3} at M {:.4}→{:.4}, excess {:.3}", j.from.p[0], j.to.p[0], j.from.mach, j.to.mach, j.excess)
        });
        let _ = write!(
            out,
            "\n    scan: σ {:>3.0}° mode {} unstable from M {:.4} (Re p {:+.3}; before: {before}; biggest jump before: {worst})",
            a.sigma_deg, a.mode, a.mach, a.p[0]
        );
    }
    if let Some(o) = c.onset {
        if !s.curves.iter().any(|u| u.first.mode == o.mode && u.first.sigma_deg == o.sigma_deg) {
            let _ = write!(out, "\n    scan: the onset's σ {:.0}° mode {} is stable at every dense point", o.sigma_deg, o.mode);
        }
    }
    if !s.unconverged.is_empty() {
        let list: Vec<String> =
            s.unconverged.iter().take(12).map(|u| format!("M {:.4} σ {:.0}° mode {}", u.mach, u.sigma_deg, u.mode)).collect();
        let more = if s.unconverged.len() > 12 { format!(" … {} more", s.unconverged.len() - 12) } else { String::new() };
        let _ = write!(out, "\n    unconverged: {}{more}", list.join("; "));
    }
    for (what, j) in s.jumps.iter().map(|j| ("jump", j)).chain(s.neutral_jumps.iter().map(|j| ("jump near g = 0", j))) {
        let _ = write!(
            out,
            "\n    {what} σ {:>3.0}° mode {} M {:.4}→{:.4}: Re p {:+.3}→{:+.3} (excess {:.3}), Im p {:.1}→{:.1}",
            j.from.sigma_deg, j.from.mode, j.from.mach, j.to.mach, j.from.p[0], j.to.p[0], j.excess, j.from.p[1], j.to.p[1]
        );
    }
    for v in &c.violations {
        let _ = write!(out, "\n    VIOLATION: {v}");
    }
    out
}

fn assert_no_violations(checked: &[Checked]) {
    let bad: Vec<String> =
        checked.iter().filter(|c| !c.violations.is_empty()).map(|c| format!("{}: {}", c.key, c.violations.join("; "))).collect();
    assert!(bad.is_empty(), "{} of {} cases violate:\n{}", bad.len(), checked.len(), bad.join("\n"));
}

/// The audit's case: the onset was reported at M 0.6236, the first crossing is at M 0.6136.
#[test]
fn sr3_fibre_30_twelve_elements_damping_0_005_is_not_late() {
    assert_no_violations(&[check(Key { fiber_deg: 30.0, elements: 12, damping: 0.005 })]);
}

/// The audit's case: a σ = 135° band at M 0.7502–0.7644 was missed and the onset reported later.
#[test]
fn sr3_fibre_45_thirty_six_elements_undamped_is_not_late() {
    assert_no_violations(&[check(Key { fiber_deg: 45.0, elements: 36, damping: 0.0 })]);
}

/// Every fibre angle and element count at structural damping `damping`, as a table.
fn matrix(damping: f64) {
    let t = Instant::now();
    let mut checked = Vec::new();
    for elements in ELEMENTS {
        for fiber_deg in FIBRES {
            checked.push(check(Key { fiber_deg, elements, damping }));
        }
    }
    eprintln!("\n=== ζ_s {damping}: {} cases in {:.0} s ===", checked.len(), t.elapsed().as_secs_f64());
    for c in &checked {
        eprintln!("{}", report(c).lines().next().unwrap_or_default());
    }
    assert_no_violations(&checked);
}

#[test]
#[ignore = "the matrix: about 15 dense scans; run with --ignored"]
fn matrix_undamped() {
    matrix(0.0);
}

#[test]
#[ignore = "the matrix: about 15 dense scans; run with --ignored"]
fn matrix_damping_0_005() {
    matrix(0.005);
}

#[test]
#[ignore = "the matrix: about 15 dense scans; run with --ignored (0.015 is the margin level)"]
fn matrix_damping_0_015() {
    matrix(0.015);
}

#[test]
#[ignore = "the matrix: about 15 dense scans; run with --ignored"]
fn matrix_damping_0_02() {
    matrix(0.02);
}

/// The oracle's own resolution: 141 and 281 points give M_d within one 141-point step
/// (the first crossing lies in (M_d − h, M_d] on each line, when both follow the same branches);
/// the roots at the common points that differ (another branch reached) are printed.
#[test]
#[ignore = "two cases at 141 and 281 points; run with --ignored"]
fn the_oracle_resolves_the_onset_to_its_grid_step() {
    let mut bad = Vec::new();
    for key in [Key { fiber_deg: 30.0, elements: 12, damping: 0.005 }, Key { fiber_deg: 45.0, elements: 36, damping: 0.0 }] {
        let (lo, hi) = mach_range(&sr3(key, None, None));
        let h = (hi - lo) / (DENSE - 1) as f64;
        let ((a, coarse), (b, fine)) = (dense_scan_with_roots(key, DENSE), dense_scan_with_roots(key, 2 * DENSE - 1));
        let show = |s: &Scan| match s.first {
            Some(f) => format!("M_d {:.4} (mode {} σ {:.0}°) [{} pts, {:.0} s]", f.mach, f.mode, f.sigma_deg, s.points, s.seconds),
            None => format!("no flutter [{} pts, {:.0} s]", s.points, s.seconds),
        };
        eprintln!("{key}: {} | {}", show(&a), show(&b));
        let differ = branch_differences(&coarse, &fine);
        eprintln!("    {} converged roots at the common points differ by more than 1e-3 |p|", differ.len());
        for (x, y, d) in differ.iter().take(8) {
            eprintln!(
                "    σ {:>3.0}° mode {} M {:.4}: p {:+.3}{:+.1}i (141) vs {:+.3}{:+.1}i (281), |Δp|/|p| {d:.2e}",
                x.sigma_deg, x.mode, x.mach, x.p[0], x.p[1], y.p[0], y.p[1]
            );
        }
        match (a.first, b.first) {
            (Some(x), Some(y)) if (x.mach - y.mach).abs() <= h + 1e-9 => {}
            (None, None) => {}
            _ => bad.push(format!("{key}: {} vs {}", show(&a), show(&b))),
        }
    }
    assert!(bad.is_empty(), "M_d moves by more than the 141-point step:\n{}", bad.join("\n"));
}
