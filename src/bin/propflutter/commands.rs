//! The commands: each parses its options, calls the library and formats the result.

use crate::options::Options;
use crate::output::{json, Table};
use propflutter::studies;
use propflutter::Error;
use propflutter::PRESET_NAMES;

const USAGE: &str = "propflutter — aeroelastic tailoring calculator for composite propfan blades

USAGE: propflutter <COMMAND> [--case FILE | --preset NAME] [OPTIONS] [--csv]

COMMANDS
  modes        [--fiber-deg X] [--rpm R]                natural frequencies and mode labels
  fiber-sweep  --from A --to B --step S [--rpm R]       frequencies against fibre sweep (Fig. 5)
  campbell     --fiber-deg X --rpm-max R --steps N      frequencies against rotor speed (Fig. 6)
  cascade      --mach M --k K --sigma-deg S --stagger-deg T --spacing P [--isolated] [--points N]
  momentum     --mach M                                 steady momentum theory per station
  lift-deficiency [--machs 0,0.5,0.7,0.8] [--k-min A] [--k-max B] [--points N]
                                                        C′(k) of the isolated airfoil (Fig. 2)
  flutter      [--fiber-deg X] [--sigma-deg S | --all-phases] [--isolated] [--no-tip-loss] [--exact-aero] [--no-margins]
                                                        p-k flutter along the operating line
  mistuning-sweep --alternate-max E --steps N [--fiber-deg X]
                                                        mistuned onset against the alternate pattern's ε
                                                        (δ_j = ±ε, ε = 0, E/N, …, E; docs/method/mistuning.md)
  bench        [--repeat N] [--fiber-deg X]             time the set-up, the approximants, solves, the map, the CLI
  mode-shapes  [--fiber-deg X] [--rpm R] [--count N]    lead, flap, torsion, elongation along the span (Fig. 14)
  tailoring    --from A --to B --step S [--verify-damping]
                                                        flutter-onset Mach over fibre sweep and σ, and the
                                                        structural damping each angle needs (estimated; verified)
  paper        [--markdown]                             onset at Λ_F = 0…60° for each pitch model × air (docs/validation.md)
  presets                                               list the shipped presets
  case                                                  print the case as JSON

Presets: sr3 (default), uniform-beam, goland, sr3-laminate (the SR-3 stand-in as a [45/-45/0/0]s laminate). Angles in degrees, rotor speed in rpm.
Output: JSON on stdout; --csv for tables. Errors on stderr, exit status 1.";

pub fn run(args: &[String]) -> Result<String, Error> {
    let Some(command) = args.first() else { return Ok(USAGE.to_string()) };
    if command == "--help" || command == "help" || command == "-h" {
        return Ok(USAGE.to_string());
    }
    let o = Options::parse(&args[1..])?;
    if o.flag("--help") {
        return Ok(USAGE.to_string());
    }
    let csv = o.flag("--csv");
    match command.as_str() {
        "presets" => {
            o.check_known(&[])?;
            Ok(json(&PRESET_NAMES))
        }
        "case" => {
            o.check_known(&[])?;
            Ok(o.case()?.to_json())
        }
        "modes" => {
            o.check_known(&["fiber-deg", "rpm", "--csv"])?;
            let problem = o.problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let r = studies::modes_at(&problem, fiber, o.number("rpm")?.unwrap_or(0.0))?;
            if csv {
                let mut t = Table::new(["index", "label", "frequency_hz"]);
                for m in &r.modes {
                    t.row([m.index.to_string(), m.label.clone(), m.frequency_hz.to_string()]);
                }
                Ok(t.to_string())
            } else {
                Ok(json(&r))
            }
        }
        "fiber-sweep" => {
            o.check_known(&["from", "to", "step", "rpm", "--csv"])?;
            let problem = o.problem()?;
            let r = studies::fiber_sweep(&problem, o.required("from")?, o.required("to")?, o.required("step")?, o.number("rpm")?.unwrap_or(0.0))?;
            if csv {
                let mut t = Table::new(std::iter::once("fiber_deg".to_string()).chain(r.labels.iter().map(|l| format!("{l}_hz"))));
                for p in &r.points {
                    t.row(std::iter::once(&p.fiber_deg).chain(&p.frequencies_hz));
                }
                Ok(t.to_string())
            } else {
                Ok(json(&r))
            }
        }
        "campbell" => {
            o.check_known(&["fiber-deg", "rpm-max", "steps", "--csv"])?;
            let problem = o.problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let steps = o.count("steps")?.unwrap_or(20);
            let r = studies::campbell(&problem, fiber, o.required("rpm-max")?, steps)?;
            if csv {
                let mut t = Table::new(std::iter::once("rpm".to_string()).chain(r.labels.iter().map(|l| format!("{l}_hz"))));
                for (i, rpm) in r.rpm.iter().enumerate() {
                    t.row(std::iter::once(*rpm).chain(r.frequencies_hz.iter().map(|c| c[i])));
                }
                Ok(t.to_string())
            } else {
                Ok(json(&r))
            }
        }
        "cascade" => {
            o.check_known(&["mach", "k", "sigma-deg", "stagger-deg", "spacing", "points", "--isolated", "--csv"])?;
            let isolated = o.flag("--isolated");
            let p = propflutter::CascadeParams {
                mach: o.required("mach")?,
                reduced_frequency: o.required("k")?,
                interblade_phase: o.number("sigma-deg")?.unwrap_or(0.0).to_radians(),
                stagger: o.number("stagger-deg")?.unwrap_or(0.0).to_radians(),
                spacing: if isolated { o.number("spacing")?.unwrap_or(1.0) } else { o.required("spacing")? },
                isolated,
                points: o.count("points")?.unwrap_or(propflutter::COLLOCATION_POINTS),
            };
            if !isolated {
                o.required("sigma-deg")?;
                o.required("stagger-deg")?;
            }
            let report = propflutter::cascade_report(&p)?;
            if csv {
                let mut t = Table::new(["coefficient", "re", "im"]);
                for k in ["l_h", "l_delta", "m_h", "m_delta", "c_prime"] {
                    t.row([k.to_string(), report[k][0].to_string(), report[k][1].to_string()]);
                }
                Ok(t.to_string())
            } else {
                Ok(serde_json::to_string_pretty(&report).unwrap_or_default())
            }
        }
        "momentum" => {
            o.check_known(&["mach", "--csv"])?;
            let input = o.problem()?.momentum_input(o.required("mach")?)?;
            let sol = propflutter::solve_momentum(&input)?;
            if csv {
                let mut t = Table::new(["radius_m", "a", "b", "f", "c_l", "inflow_deg", "alpha_deg", "w_m_s", "helical_mach", "lift_n_m", "thrust_n_m", "tangential_n_m"]);
                for st in &sol.stations {
                    t.row([
                        st.radius,
                        st.a,
                        st.b,
                        st.f,
                        st.c_l,
                        st.inflow_angle.to_degrees(),
                        st.angle_of_attack.to_degrees(),
                        st.relative_speed,
                        st.helical_mach,
                        st.lift_per_length,
                        st.thrust_per_length,
                        st.tangential_force_per_length,
                    ]);
                }
                Ok(t.to_string())
            } else {
                Ok(json(&sol))
            }
        }
        "lift-deficiency" => {
            o.check_known(&["machs", "k-min", "k-max", "points", "--csv"])?;
            let machs: Vec<f64> = match o.values.get("machs") {
                None => vec![0.0, 0.5, 0.7, 0.8],
                Some(list) => list
                    .split(',')
                    .map(|m| m.trim().parse::<f64>().map_err(|_| Error::input("--machs", format!("`{m}` is not a number"))))
                    .collect::<Result<_, _>>()?,
            };
            let r = studies::lift_deficiency(&machs, o.number("k-min")?.unwrap_or(0.01), o.number("k-max")?.unwrap_or(2.0), o.count("points")?.unwrap_or(40))?;
            if csv {
                let mut t = Table::new(std::iter::once("k".to_string()).chain(r.mach.iter().flat_map(|m| [format!("re_c_prime_m{m}"), format!("im_c_prime_m{m}")])));
                for (i, k) in r.k.iter().enumerate() {
                    t.row(std::iter::once(*k).chain(r.c_prime.iter().flat_map(|c| c[i])));
                }
                Ok(t.to_string())
            } else {
                Ok(json(&r))
            }
        }
        "flutter" => {
            o.check_known(&["fiber-deg", "sigma-deg", "--all-phases", "--isolated", "--no-tip-loss", "--exact-aero", "--no-margins", "--csv"])?;
            let mut problem = o.problem()?;
            if o.flag("--no-tip-loss") {
                problem.settings.tip_loss = false;
            }
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let mut settings = propflutter::default_settings(&problem);
            if o.flag("--isolated") {
                settings.isolated = true;
            }
            let sigma = o.number("sigma-deg")?;
            if sigma.is_some() && o.flag("--all-phases") {
                return Err(Error::input("--sigma-deg", "give either --sigma-deg or --all-phases, not both"));
            }
            let sigmas = match sigma {
                Some(deg) => {
                    propflutter::require_finite("--sigma-deg", deg)?;
                    vec![deg.to_radians()]
                }
                None if settings.isolated => vec![0.0],
                None => propflutter::interblade_phases(problem.blades),
            };
            let session = propflutter::FlutterSession::with_phases(&problem, settings, &sigmas)?;
            let evaluation = if o.flag("--exact-aero") { propflutter::AeroEvaluation::Exact } else { propflutter::AeroEvaluation::Approximant };
            let sol = session.solve_case(fiber, evaluation, !o.flag("--no-margins"))?;
            if let (true, Some(m)) = (csv, &sol.mistuning) {
                // A mistuned case's table is its mistuned roots (σ the dominant travelling wave).
                let mut t = Table::new([
                    "id", "mode", "seed_sigma_deg", "sigma_deg", "speed_m_s", "mach", "rpm", "re_p", "im_p", "frequency_hz", "damping_ratio",
                    "localisation", "converged",
                ]);
                for sp in &m.speeds {
                    for r in &sp.roots {
                        let head = [r.id.to_string(), r.mode.to_string()];
                        let numbers =
                            [r.seed_sigma_deg, r.sigma_deg, sp.speed_m_s, sp.mach, sp.rpm, r.p[0], r.p[1], r.frequency_hz, r.damping_ratio, r.localisation]
                                .map(|x| x.to_string());
                        t.row(head.into_iter().chain(numbers).chain([r.converged.to_string()]));
                    }
                }
                return Ok(t.to_string());
            }
            if csv {
                let mut t = Table::new(["sigma_deg", "speed_m_s", "mach", "rpm", "mode", "label", "re_p", "im_p", "frequency_hz", "damping_ratio", "converged"]);
                for ph in &sol.phases {
                    for sp in &ph.speeds {
                        for r in &sp.roots {
                            let [re, im] = r.p;
                            let (mode, label, converged) = (r.mode.to_string(), r.label.clone(), r.converged.to_string());
                            let numbers = [ph.sigma_deg, sp.speed_m_s, sp.mach, sp.rpm].map(|x| x.to_string());
                            let tail = [re, im, r.frequency_hz, r.damping_ratio].map(|x| x.to_string());
                            t.row(numbers.into_iter().chain([mode, label]).chain(tail).chain([converged]));
                        }
                    }
                }
                Ok(t.to_string())
            } else {
                Ok(json(&sol))
            }
        }
        "mode-shapes" => {
            o.check_known(&["fiber-deg", "rpm", "count", "--csv"])?;
            let problem = o.problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let r = studies::mode_shapes(&problem, fiber, o.number("rpm")?.unwrap_or(0.0), o.count("count")?.unwrap_or(4))?;
            if csv {
                let mut t = Table::new(["mode", "label", "radius_m", "lead", "flap", "torsion", "elongation"]);
                for (i, m) in r.modes.iter().enumerate() {
                    for (k, rad) in r.radius.iter().enumerate() {
                        let numbers = [*rad, m.lead[k], m.flap[k], m.torsion[k], m.elongation[k]].map(|x| x.to_string());
                        t.row([(i + 1).to_string(), m.label.clone()].into_iter().chain(numbers));
                    }
                }
                Ok(t.to_string())
            } else {
                Ok(json(&r))
            }
        }
        "paper" => {
            o.check_known(&["--markdown", "--csv"])?;
            let rows = studies::reproduction::paper_study(&o.problem()?)?;
            if o.flag("--markdown") {
                Ok(studies::reproduction::markdown(&rows).trim_end().to_string())
            } else if csv {
                let mut t = Table::new(["aero_pitch", "air", "tip_loss", "fiber_deg", "mode", "label", "onset_mach", "sigma_deg", "paper_mode"]);
                for r in &rows {
                    for (c, p) in r.cells.iter().zip(studies::reproduction::PAPER_MODES) {
                        let (mode, label, mach, sigma) = match &c.onset {
                            Some(o) => (o.mode.to_string(), o.label.clone(), format!("{:.6}", o.mach), format!("{}", o.sigma_deg)),
                            None => Default::default(),
                        };
                        let air = serde_json::to_value(r.air).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
                        let pitch = serde_json::to_value(r.aero_pitch).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
                        let paper = p.map(|m| m.to_string()).unwrap_or_default();
                        t.row([pitch, air, r.tip_loss.to_string(), c.fiber_deg.to_string(), mode, label, mach, sigma, paper]);
                    }
                }
                Ok(t.to_string())
            } else {
                Ok(json(&rows))
            }
        }
        "tailoring" => {
            o.check_known(&["from", "to", "step", "--verify-damping", "--csv"])?;
            let problem = o.problem()?;
            let (from, to, step) = (o.required("from")?, o.required("to")?, o.required("step")?);
            // Written so that a NaN fails every comparison and is rejected.
            let valid = step > 0.0 && to >= from && (to - from) / step <= 360.0;
            if !valid {
                return Err(Error::input("--step", "need step > 0, to ≥ from and at most 361 fibre angles"));
            }
            let session = propflutter::FlutterSession::new(&problem)?;
            let n = ((to - from) / step + 1e-9).floor() as usize + 1;
            // Over more than a few angles the approximants (one build for every angle) pay for themselves.
            if n > 2 {
                session.build_all_approximants()?;
            }
            let verify = o.flag("--verify-damping");
            let mut rows = Vec::with_capacity(n);
            for i in 0..n {
                let fiber = from + step * i as f64;
                let sol = session.solve(fiber)?;
                let mut row = propflutter::TailoringRow::of(&sol);
                if verify {
                    row.required_damping = Some(session.required_damping(fiber, &sol, propflutter::AeroEvaluation::Approximant)?);
                }
                rows.push(row);
            }
            if csv {
                let sig = rows.first().map(|r| r.sigma_deg.clone()).unwrap_or_default();
                let onsets = sig.iter().map(|x| format!("onset_mach_sigma_{x}"));
                let open = sig.iter().map(|x| format!("unresolved_sigma_{x}"));
                let damping = ["least_damping_ratio", "required_damping_estimate", "required_damping_verified"].map(String::from);
                let mut t = Table::new(std::iter::once("fiber_deg".to_string()).chain(onsets).chain(open).chain(damping));
                let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
                for r in &rows {
                    let verified = r.required_damping.as_ref().and_then(|d| d.damping_ratio);
                    t.row(
                        std::iter::once(r.fiber_deg.to_string())
                            .chain(r.onset_mach.iter().map(|m| opt(*m)))
                            .chain(r.unresolved.iter().map(|u| u.to_string()))
                            .chain([opt(r.least_damping_ratio), opt(r.required_damping_estimate), opt(verified)]),
                    );
                }
                Ok(t.to_string())
            } else {
                Ok(json(&rows))
            }
        }
        "mistuning-sweep" => {
            o.check_known(&["alternate-max", "steps", "fiber-deg", "--csv"])?;
            let problem = o.problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            propflutter::require_finite("--fiber-deg", fiber)?;
            let top = o.required("alternate-max")?;
            // Written so that a NaN fails the comparison and is rejected.
            if !(0.0..propflutter::MAX_DEVIATION).contains(&top) {
                return Err(Error::input("--alternate-max", format!("must lie in [0, {}), got {top}", propflutter::MAX_DEVIATION)));
            }
            let steps = o.count("steps")?.ok_or_else(|| Error::input("--steps", "is required"))?;
            if !(1..=50).contains(&steps) {
                return Err(Error::input("--steps", format!("must lie in 1 … 50, got {steps}")));
            }
            let patterns = (0..=steps)
                .map(|i| {
                    let eps = top * i as f64 / steps as f64;
                    propflutter::Mistuning::alternate(problem.blades, eps, "--alternate-max").map(|m| (eps, m))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let session = propflutter::FlutterSession::new(&problem)?;
            // Over more than two solves the approximants (built once) pay for themselves.
            if patterns.len() > 2 {
                session.build_all_approximants()?;
            }
            let mut rows = Vec::with_capacity(patterns.len());
            for (eps, m) in &patterns {
                let sol = session.solve_mistuned(fiber, m, propflutter::MistuningMethod::Auto, propflutter::AeroEvaluation::Approximant)?;
                rows.push(propflutter::MistuningSweepRow::of(*eps, &sol));
            }
            if csv {
                let mut t = Table::new([
                    "epsilon", "verdict", "onset_mach", "stable_mach", "unstable_mach", "onset_speed_m_s", "onset_frequency_hz", "onset_mode",
                    "seed_sigma_deg", "sigma_deg", "least_damping_ratio", "first_unknown_mach", "unconverged_roots",
                    "repeated_roots",
                ]);
                let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
                for r in &rows {
                    let verdict = serde_json::to_value(r.verdict).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
                    t.row(
                        [r.epsilon.to_string(), verdict]
                            .into_iter()
                            .chain([r.onset_mach, r.stable_mach, r.unstable_mach, r.onset_speed_m_s, r.onset_frequency_hz].map(opt))
                            .chain([r.onset_mode.map(|m| m.to_string()).unwrap_or_default()])
                            .chain([r.seed_sigma_deg, r.sigma_deg, r.least_damping_ratio, r.first_unknown_mach].map(opt))
                            .chain([r.unconverged_roots.to_string(), r.repeated_roots.to_string()]),
                    );
                }
                Ok(t.to_string())
            } else {
                Ok(json(&serde_json::json!({
                    "fiber_deg": fiber,
                    "structural_damping": problem.settings.structural_damping,
                    "onset_method": propflutter::MISTUNED_ONSET_METHOD,
                    "rows": rows,
                })))
            }
        }
        "bench" => {
            o.check_known(&["repeat", "fiber-deg"])?;
            let case = o.case()?;
            let problem = case.to_problem()?;
            let repeat = o.count("repeat")?.unwrap_or(5).max(1);
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let ms = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e3;
            let median = |v: &mut Vec<f64>| {
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let t = std::time::Instant::now();
            let session = propflutter::FlutterSession::new(&problem)?;
            let setup_ms = ms(t);
            // A one-off solve before any approximant: Smith's theory at every trial frequency.
            let t = std::time::Instant::now();
            let first = session.solve(fiber)?;
            let first_solve_ms = ms(t);
            // The approximants of every (point, σ, strip), for every fibre angle at once.
            let t = std::time::Instant::now();
            session.frequency_range()?;
            let range_ms = ms(t);
            let t = std::time::Instant::now();
            session.build_all_approximants()?;
            let build_ms = ms(t);
            let (approximants, slots) = session.db.built();
            let approximant_sets = session.db.approximant_sets();
            // A move to a new angle once they are built, split into structure, the grid roots (the
            // curves) and the crossings and bands; each angle new, so the structure is solved.
            let (mut structure, mut curves, mut whole) = (Vec::new(), Vec::new(), Vec::new());
            let mut probes = 0;
            for i in 0..repeat {
                let f = fiber + 3.0 * (i + 1) as f64;
                let t = std::time::Instant::now();
                let mut staged = session.staged(f)?;
                structure.push(ms(t));
                for phase in 0..session.db.sigmas.len() {
                    staged.solve_grid(&session, phase)?;
                }
                curves.push(ms(t));
                let sol = staged.solution(&session).ok_or_else(|| Error::input("bench", "no phases solved"))?;
                whole.push(ms(t));
                probes = sol.stats.probes;
            }
            // The tailoring map of the goal, 37 fibre angles −90…90° × all σ, on the
            // approximants built above.
            let t = std::time::Instant::now();
            for i in 0..37 {
                session.tailoring_row(-90.0 + 5.0 * i as f64)?;
            }
            let map_ms = ms(t);
            // The whole command-line process of a one-off solve (`flutter --all-phases`), as a user runs it.
            let mut process = Vec::new();
            if let Ok(exe) = std::env::current_exe() {
                for _ in 0..repeat.min(3) {
                    let t = std::time::Instant::now();
                    let status = std::process::Command::new(&exe)
                        .args(["flutter", "--all-phases", "--no-margins", "--fiber-deg", &fiber.to_string()])
                        .args(o.case_args())
                        .stdout(std::process::Stdio::null())
                        .status();
                    if status.is_ok_and(|s| s.success()) {
                        process.push(ms(t));
                    }
                }
            }
            // One exact coefficient set (N = 8, an SR-3-like strip), as the p-k loop asks for it.
            let set_us = {
                let p = propflutter::CascadeParams {
                    mach: 0.7,
                    reduced_frequency: 0.5,
                    interblade_phase: 1.0,
                    stagger: 0.8,
                    spacing: 1.2,
                    isolated: false,
                    points: propflutter::COLLOCATION_POINTS,
                };
                let n = 2000;
                let t = std::time::Instant::now();
                for j in 0..n {
                    let q = propflutter::CascadeParams { reduced_frequency: 0.5 + 1e-4 * j as f64, ..p.clone() };
                    std::hint::black_box(propflutter::cascade_coefficients(&q)?);
                }
                ms(t) * 1e3 / n as f64
            };
            let roots: usize = first.phases.iter().map(|p| p.speeds.iter().map(|s| s.roots.len()).sum::<usize>()).sum();
            Ok(json(&serde_json::json!({
                "case": case.name,
                "fiber_deg": fiber,
                "speeds": session.db.points.len(),
                "phases": session.db.sigmas.len(),
                "roots_per_solve": roots,
                "setup_ms": setup_ms,
                "first_solve_exact_ms": first_solve_ms,
                "frequency_range_ms": range_ms,
                "approximants_build_ms": build_ms,
                "approximants": approximants,
                "approximant_slots": slots,
                "approximant_exact_sets": approximant_sets,
                "move_structure_ms_median": median(&mut structure),
                "move_curves_ms_median": median(&mut curves),
                "move_whole_solution_ms_median": median(&mut whole),
                "probes_per_solve": probes,
                "tailoring_map_37_angles_ms": map_ms,
                "cli_process_all_phases_ms_median": (!process.is_empty()).then(|| median(&mut process)),
                "cascade_set_us": set_us,
                "threads": std::thread::available_parallelism().map_or(1, |n| n.get()),
                "repeat": repeat,
            })))
        }
        other => Err(Error::input(
            "command",
            format!("unknown command `{other}`; one of modes, fiber-sweep, campbell, cascade, momentum, lift-deficiency, flutter, mode-shapes, tailoring, paper, bench, presets, case"),
        )),
    }
}
