//! The commands: each parses its options, calls the library and formats the result.

use crate::options::Options;
use crate::output::{csv_text, json, svg, table};
use crate::spec;
use propflutter::figures::tables::six_digits;
use propflutter::figures::tables::{
    campbell_table, fiber_sweep_table, flutter_roots_table, lift_deficiency_table, mode_shapes_table, modes_table, required_damping_table,
    tailoring_map_table,
};
use propflutter::figures::{Damping, Figure, Units};
use propflutter::flutter::aero_line::{default_settings, interblade_phases};
use propflutter::flutter::mistuning::{
    Mistuning, MistuningMethod, MistuningSweepRow, MAX_DEVIATION, ONSET_METHOD as MISTUNED_ONSET_METHOD,
};
use propflutter::flutter::operating::operating_line;
use propflutter::prelude::Error;
use propflutter::prelude::PRESET_NAMES;
use propflutter::prelude::{AeroEvaluation, FlutterSession, TailoringRow};
use propflutter::studies;
use propflutter::studies::tailoring_search::{tailoring_search, SearchSettings};
use propflutter::units::rad_s_to_rpm;
use serde_json::Value;

/// The CLI's display units: rpm, Hz and the damping ratio ζ.
const UNITS: Units = Units { rotor_rad_s: false, frequency_rad_s: false, damping: Damping::Ratio };

/// A number as a table cell.
fn n(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

pub fn run(args: &[String]) -> Result<String, Error> {
    let Some(command) = args.first() else { return Ok(spec::usage()) };
    if command == "--help" || command == "help" || command == "-h" {
        return Ok(spec::usage());
    }
    let names = || spec::COMMANDS.iter().map(|c| c.name).collect::<Vec<_>>().join(", ");
    let spec = spec::find(command).ok_or_else(|| Error::input("command", format!("unknown command `{command}`; one of {}", names())))?;
    let o = Options::parse(&args[1..])?;
    if o.flag("--help") {
        return Ok(spec::usage());
    }
    o.check_known(spec)?;
    let csv = o.flag("--csv");
    match command.as_str() {
        "presets" => Ok(json(&PRESET_NAMES)),
        "case" => Ok(o.case()?.to_json()),
        "modes" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let rpm = o.number("rpm")?.unwrap_or(0.0);
            let r = studies::modes_at(&problem, fiber, rpm)?;
            let what = format!("Natural frequencies at Λ_F = {fiber}°, {rpm} rpm");
            if csv {
                Ok(csv_text(&modes_table(&r, UNITS), &what, &case.name, &["units: frequency Hz".into()]))
            } else if o.flag("--svg") {
                svg(&Figure::Modes { report: r, title: what, units: UNITS })
            } else {
                Ok(json(&r))
            }
        }
        "fiber-sweep" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let (from, to, step) = (o.required("from")?, o.required("to")?, o.required("step")?);
            let rpm = o.number("rpm")?.unwrap_or(0.0);
            let r = studies::fiber_sweep(&problem, from, to, step, rpm)?;
            // Modes are named as at this angle (the page's slider).
            let marker = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            if csv {
                let meta = [
                    format!("rotor speed: {rpm} rpm"),
                    format!("fibre sweep Λ_F: {from} … {to} deg in {step} deg steps (modes named as at {marker} deg)"),
                    "units: fibre sweep deg, frequencies Hz".to_string(),
                ];
                Ok(csv_text(&fiber_sweep_table(&r, marker, UNITS), "natural frequencies against fibre sweep", &case.name, &meta))
            } else if o.flag("--svg") {
                svg(&Figure::FiberSweep { sweep: r, marker_deg: marker, units: UNITS })
            } else {
                Ok(json(&r))
            }
        }
        "campbell" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let steps = o.count("steps")?.unwrap_or(20);
            let r = studies::campbell(&problem, fiber, o.required("rpm-max")?, steps)?;
            // The marked rotor speed (modes named as there): the top of the operating line, as on the page.
            let top = operating_line(&problem).last().map_or(0.0, |p| rad_s_to_rpm(p.omega).round());
            let marker = o.number("rpm")?.unwrap_or(top);
            if csv {
                let meta = [
                    format!("fibre sweep Λ_F: {fiber} deg"),
                    "units: rotor speed rpm, frequencies Hz (engine order nP: f = n·rpm/60)".to_string(),
                ];
                Ok(csv_text(&campbell_table(&r, marker, UNITS), "Campbell diagram", &case.name, &meta))
            } else if o.flag("--svg") {
                svg(&Figure::Campbell { campbell: r, marker_rpm: marker, units: UNITS })
            } else {
                Ok(json(&r))
            }
        }
        "cascade" => {
            let isolated = o.flag("--isolated");
            let p = propflutter::aero::cascade::CascadeParams {
                mach: o.required("mach")?,
                reduced_frequency: o.required("k")?,
                interblade_phase: o.number("sigma-deg")?.unwrap_or(0.0).to_radians(),
                stagger: o.number("stagger-deg")?.unwrap_or(0.0).to_radians(),
                spacing: if isolated { o.number("spacing")?.unwrap_or(1.0) } else { o.required("spacing")? },
                isolated,
                points: o.count("points")?.unwrap_or(propflutter::aero::cascade::COLLOCATION_POINTS),
            };
            if !isolated {
                o.required("sigma-deg")?;
                o.required("stagger-deg")?;
            }
            let report = propflutter::aero::cascade::cascade_report(&p)?;
            if csv {
                let rows = ["l_h", "l_delta", "m_h", "m_delta", "c_prime"]
                    .iter()
                    .map(|k| vec![Value::from(*k), report[*k][0].clone(), report[*k][1].clone()])
                    .collect();
                let meta = ["units: coefficients – (L/(ρW²c) = L_h h/c + L_δ δ, M_LE/(ρW²c²) = M_h h/c + M_δ δ)".to_string()];
                Ok(csv_text(&table(["coefficient", "re", "im"], rows), "cascade coefficients", "", &meta))
            } else {
                Ok(serde_json::to_string_pretty(&report).unwrap_or_default())
            }
        }
        "momentum" => {
            let case = o.case()?;
            let mach = o.required("mach")?;
            let input = case.to_problem()?.momentum_input(mach)?;
            let sol = propflutter::aero::momentum::solve(&input)?;
            if csv {
                let columns = [
                    "radius_m",
                    "a",
                    "b",
                    "f",
                    "c_l",
                    "inflow_deg",
                    "alpha_deg",
                    "w_m_s",
                    "helical_mach",
                    "lift_n_m",
                    "thrust_n_m",
                    "tangential_n_m",
                ];
                let mut rows = Vec::new();
                for st in &sol.stations {
                    let cells = [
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
                    ];
                    rows.push(cells.into_iter().map(n).collect());
                }
                let meta = [format!("flight Mach {mach}"), "units: m, –, deg, m/s, N/m".to_string()];
                Ok(csv_text(&table(columns, rows), "steady momentum theory per station", &case.name, &meta))
            } else {
                Ok(json(&sol))
            }
        }
        "lift-deficiency" => {
            let machs: Vec<f64> = match o.values.get("machs") {
                None => vec![0.0, 0.5, 0.7, 0.8],
                Some(list) => list
                    .split(',')
                    .map(|m| m.trim().parse::<f64>().map_err(|_| Error::input("--machs", format!("`{m}` is not a number"))))
                    .collect::<Result<_, _>>()?,
            };
            let r = studies::lift_deficiency(
                &machs,
                o.number("k-min")?.unwrap_or(0.01),
                o.number("k-max")?.unwrap_or(2.0),
                o.count("points")?.unwrap_or(40),
            )?;
            let what = format!("isolated airfoil at Mach {}", r.mach.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", "));
            if csv {
                Ok(csv_text(
                    &lift_deficiency_table(&r),
                    "lift deficiency C′(k)",
                    "",
                    &[what, "units: reduced frequency k –, C′(k) –".into()],
                ))
            } else if o.flag("--svg") {
                let highlight_mach = r.mach.first().copied().unwrap_or(0.0);
                svg(&Figure::LiftDeficiency { data: r, log_k: true, highlight_mach })
            } else {
                Ok(json(&r))
            }
        }
        "flutter" => {
            let case = o.case()?;
            let mut problem = case.to_problem()?;
            if o.flag("--no-tip-loss") {
                problem.settings.tip_loss = false;
            }
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let mut settings = default_settings(&problem);
            if o.flag("--isolated") {
                settings.isolated = true;
            }
            let sigma = o.number("sigma-deg")?;
            if sigma.is_some() && o.flag("--all-phases") {
                return Err(Error::input("--sigma-deg", "give either --sigma-deg or --all-phases, not both"));
            }
            let sigmas = match sigma {
                Some(deg) => {
                    propflutter::error::require_finite("--sigma-deg", deg)?;
                    vec![deg.to_radians()]
                }
                None if settings.isolated => vec![0.0],
                None => interblade_phases(problem.blades),
            };
            let session = FlutterSession::with_phases(&problem, settings, &sigmas)?;
            let evaluation = if o.flag("--exact-aero") { AeroEvaluation::Exact } else { AeroEvaluation::Approximant };
            let sol = session.solve_case(fiber, evaluation, !o.flag("--no-margins"))?;
            if let (true, Some(m)) = (csv, &sol.mistuning) {
                // A mistuned case's table is its mistuned roots (σ the dominant travelling wave).
                let columns = [
                    "id",
                    "mode",
                    "seed_sigma_deg",
                    "sigma_deg",
                    "speed_m_s",
                    "mach",
                    "rpm",
                    "re_p",
                    "im_p",
                    "frequency_hz",
                    "damping_ratio",
                    "localisation",
                    "converged",
                ];
                let mut rows = Vec::new();
                for sp in &m.speeds {
                    for r in &sp.roots {
                        let numbers = [
                            r.seed_sigma_deg,
                            r.sigma_deg,
                            sp.speed_m_s,
                            sp.mach,
                            sp.rpm,
                            r.p[0],
                            r.p[1],
                            r.frequency_hz,
                            r.damping_ratio,
                            r.localisation,
                        ];
                        rows.push(
                            [Value::from(r.id), Value::from(r.mode)]
                                .into_iter()
                                .chain(numbers.map(n))
                                .chain([Value::from(r.converged)])
                                .collect(),
                        );
                    }
                }
                let meta = [
                    format!("fibre sweep Λ_F: {fiber} deg"),
                    "units: σ deg (the dominant travelling wave), flight speed m/s, Mach –, rotor speed rpm, p [1/s], frequency Hz, damping ratio –, localisation (inverse participation ratio over the blades) –".to_string(),
                ];
                return Ok(csv_text(&table(columns, rows), "mistuned p-k roots along the operating line", &case.name, &meta));
            }
            if csv {
                let meta = [
                    format!("fibre sweep Λ_F: {fiber} deg"),
                    "units: σ deg, Mach –, rotor speed rpm, flight speed m/s, p [1/s], frequency Im p/2π Hz, damping ratio ζ = −Re p/|p| –"
                        .to_string(),
                ];
                Ok(csv_text(&flutter_roots_table(&sol, UNITS), "p-k roots along the operating line", &case.name, &meta))
            } else if o.flag("--svg") {
                let solution = std::rc::Rc::new(sol);
                svg(&Figure::FlutterVsSpeed {
                    solution,
                    choice: None,
                    x: propflutter::figures::XAxis::Mach,
                    speed_index: -1,
                    quantity: propflutter::figures::Quantity::Damping,
                    units: UNITS,
                })
            } else {
                Ok(json(&sol))
            }
        }
        "mode-shapes" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            let rpm = o.number("rpm")?.unwrap_or(0.0);
            let r = studies::mode_shapes(&problem, fiber, rpm, o.count("count")?.unwrap_or(4))?;
            if csv {
                let frequencies = r.modes.iter().enumerate().map(|(i, m)| format!("mode{} {} Hz", i + 1, six_digits(m.frequency_hz)));
                let couplings = r.modes.iter().enumerate().map(|(i, m)| format!("mode{} {}", i + 1, six_digits(m.coupling)));
                let meta = [
                    format!("fibre sweep Λ_F: {fiber} deg"),
                    format!("rotor speed: {rpm} rpm"),
                    format!("frequencies: {}", frequencies.collect::<Vec<_>>().join(", ")),
                    format!("coupling: {}", couplings.collect::<Vec<_>>().join(", ")),
                    "units: radius m; lead v, flap w, torsion φ·c/2 and elongation u normalised by the largest of them".to_string(),
                ];
                Ok(csv_text(&mode_shapes_table(&r), "mode shapes", &case.name, &meta))
            } else if o.flag("--svg") {
                svg(&Figure::ModeShapes { data: r, scale: 1.0, units: UNITS })
            } else {
                Ok(json(&r))
            }
        }
        "optimise" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let top = operating_line(&problem).last().map_or(0.0, |p| p.rpm);
            let orders: Vec<u32> = match o.values.get("orders") {
                None => vec![1, 2, 3, 4],
                Some(list) => list
                    .split(',')
                    .map(|n| match n.trim().parse::<u32>() {
                        Ok(v) if v > 0 => Ok(v),
                        _ => Err(Error::input("--orders", format!("`{n}` is not an engine order (a whole number ≥ 1)"))),
                    })
                    .collect::<Result<_, _>>()?,
            };
            let settings = SearchSettings {
                from_deg: o.number("from")?.unwrap_or(-90.0),
                to_deg: o.number("to")?.unwrap_or(90.0),
                step_deg: o.number("step")?.unwrap_or(10.0),
                resolution_deg: o.number("resolution")?.unwrap_or(1.25),
                frequency_margin: o.number("margin")?.unwrap_or(0.1),
                orders,
                rpm: o.number("rpm")?.unwrap_or(top),
                min_flap_hz: o.number("min-flap-hz")?,
            };
            let r = tailoring_search(&problem, &settings)?;
            if csv {
                let rows = r
                    .candidates
                    .iter()
                    .map(|c| {
                        let closest = c.placement.closest.as_ref();
                        vec![
                            n(c.fiber_deg),
                            c.feasible.into(),
                            c.onset_mach.map_or(Value::Null, n),
                            c.onset_mode.into(),
                            serde_json::to_value(c.verdict).unwrap_or(Value::Null),
                            c.required_damping_estimate.map_or(Value::Null, n),
                            closest.map(|x| x.0.clone()).into(),
                            closest.map(|x| x.1).into(),
                            closest.map_or(Value::Null, |x| n(x.2)),
                            c.placement.violations.join("; ").into(),
                        ]
                    })
                    .collect();
                let columns = [
                    "fiber_deg",
                    "feasible",
                    "onset_mach_at_margin_damping",
                    "onset_mode",
                    "verdict",
                    "required_damping_estimate",
                    "closest_mode",
                    "closest_order",
                    "closest_distance",
                    "violations",
                ];
                let best = |c: &Option<propflutter::studies::tailoring_search::Candidate>| {
                    c.as_ref().map_or("none".to_string(), |c| format!("{} deg", c.fiber_deg))
                };
                let meta = [
                    format!(
                        "rotor speed {} rpm, frequency margin {} from engine orders {:?}, margin damping ζ_m {}",
                        settings.rpm, settings.frequency_margin, settings.orders, problem.settings.margin_damping
                    ),
                    format!("optimum {}, unconstrained optimum {}", best(&r.optimum), best(&r.unconstrained)),
                    "units: fibre sweep deg, onset flight Mach –, damping ratio –, distance relative to the order's frequency".to_string(),
                ];
                Ok(csv_text(&table(columns, rows), "tailoring search with frequency placement", &case.name, &meta))
            } else {
                Ok(json(&r))
            }
        }
        "paper" => {
            let rows = studies::reproduction::paper_study(&o.problem()?)?;
            if o.flag("--markdown") {
                Ok(studies::reproduction::markdown(&rows).trim_end().to_string())
            } else if csv {
                let columns = ["aero_pitch", "air", "tip_loss", "fiber_deg", "mode", "label", "onset_mach", "sigma_deg", "paper_mode"];
                let mut out = Vec::new();
                for r in &rows {
                    for (c, p) in r.cells.iter().zip(studies::reproduction::PAPER_MODES) {
                        let (mode, label, mach, sigma) = match &c.onset {
                            Some(o) => (o.mode.into(), o.label.clone().into(), n(o.mach), n(o.sigma_deg)),
                            None => (Value::Null, Value::Null, Value::Null, Value::Null),
                        };
                        let air = serde_json::to_value(r.air).unwrap_or(Value::Null);
                        let pitch = serde_json::to_value(r.aero_pitch).unwrap_or(Value::Null);
                        out.push(vec![pitch, air, r.tip_loss.into(), n(c.fiber_deg), mode, label, mach, sigma, p.into()]);
                    }
                }
                let meta = ["units: fibre sweep deg, onset flight Mach –, σ deg".to_string()];
                Ok(csv_text(&table(columns, out), "paper-reproduction study (docs/validation.md)", &o.case()?.name, &meta))
            } else {
                Ok(json(&rows))
            }
        }
        "tailoring" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let (from, to, step) = (o.required("from")?, o.required("to")?, o.required("step")?);
            // Written so that a NaN fails every comparison and is rejected.
            let valid = step > 0.0 && to >= from && (to - from) / step <= 360.0;
            if !valid {
                return Err(Error::input("--step", "need step > 0, to ≥ from and at most 361 fibre angles"));
            }
            let session = FlutterSession::new(&problem)?;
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
                let mut row = TailoringRow::of(&sol);
                if verify {
                    row.required_damping = Some(session.required_damping(fiber, &sol, AeroEvaluation::Approximant)?);
                }
                rows.push(row);
            }
            if csv {
                let meta = [
                    format!("fibre sweep Λ_F: {from} … {to} deg in {step} deg steps"),
                    "units: fibre sweep deg, σ deg, onset flight Mach – (empty: no onset up to the top of the line; a \"no flutter\" only where unresolved is 0)".to_string(),
                ];
                Ok(csv_text(&tailoring_map_table(&rows), "tailoring map", &case.name, &meta))
            } else if o.flag("--damping-csv") {
                let meta = [
                    format!("margin level ζ_m: {}", problem.settings.margin_damping),
                    format!("structural damping of the case ζ_s: {}", problem.settings.structural_damping),
                    "required_damping_estimate = max(0, ζ_s − least_damping_ratio) (V-g reading, docs/method/flutter.md §4); required_damping_verified empty: not verified (--verify-damping)".to_string(),
                    "units: fibre sweep deg, damping ratios – (g = 2ζ)".to_string(),
                ];
                Ok(csv_text(&required_damping_table(&rows), "structural damping needed for no flutter", &case.name, &meta))
            } else if o.flag("--svg") {
                let grid = problem.line.grid();
                let map = propflutter::figures::map::TailoringMap {
                    fibers: rows.iter().map(|r| r.fiber_deg).collect(),
                    sigmas: rows.first().map(|r| r.sigma_deg.clone()).unwrap_or_default(),
                    mach_min: grid.first().copied().unwrap_or(0.0),
                    mach_max: grid.last().copied().unwrap_or(1.0),
                    marker_fiber: f64::NAN,
                    marker_phase: -1,
                    rows,
                };
                svg(&Figure::TailoringMap(map))
            } else {
                Ok(json(&rows))
            }
        }
        "mistuning-sweep" => {
            let case = o.case()?;
            let problem = case.to_problem()?;
            let fiber = o.number("fiber-deg")?.unwrap_or(problem.construction.fiber_deg);
            propflutter::error::require_finite("--fiber-deg", fiber)?;
            let top = o.required("alternate-max")?;
            // Written so that a NaN fails the comparison and is rejected.
            if !(0.0..MAX_DEVIATION).contains(&top) {
                return Err(Error::input("--alternate-max", format!("must lie in [0, {MAX_DEVIATION}), got {top}")));
            }
            let steps = o.count("steps")?.ok_or_else(|| Error::input("--steps", "is required"))?;
            if !(1..=50).contains(&steps) {
                return Err(Error::input("--steps", format!("must lie in 1 … 50, got {steps}")));
            }
            let patterns = (0..=steps)
                .map(|i| {
                    let eps = top * i as f64 / steps as f64;
                    Mistuning::alternate(problem.blades, eps, "--alternate-max").map(|m| (eps, m))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let session = FlutterSession::new(&problem)?;
            // Over more than two solves the approximants (built once) pay for themselves.
            if patterns.len() > 2 {
                session.build_all_approximants()?;
            }
            let mut rows = Vec::with_capacity(patterns.len());
            for (eps, m) in &patterns {
                let sol = session.solve_mistuned(fiber, m, MistuningMethod::Auto, AeroEvaluation::Approximant)?;
                rows.push(MistuningSweepRow::of(*eps, &sol));
            }
            if csv {
                let columns = [
                    "epsilon",
                    "verdict",
                    "onset_mach",
                    "estimate_mach",
                    "stable_mach",
                    "unstable_mach",
                    "onset_speed_m_s",
                    "onset_frequency_hz",
                    "onset_mode",
                    "seed_sigma_deg",
                    "sigma_deg",
                    "least_damping_ratio",
                    "first_unknown_mach",
                    "unconverged_roots",
                    "repeated_roots",
                ];
                let opt = |x: Option<f64>| x.map_or(Value::Null, n);
                let table_rows = rows
                    .iter()
                    .map(|r| {
                        let verdict = serde_json::to_value(r.verdict).unwrap_or(Value::Null);
                        [n(r.epsilon), verdict]
                            .into_iter()
                            .chain(
                                [r.onset_mach, r.estimate_mach, r.stable_mach, r.unstable_mach, r.onset_speed_m_s, r.onset_frequency_hz]
                                    .map(opt),
                            )
                            .chain([Value::from(r.onset_mode)])
                            .chain([r.seed_sigma_deg, r.sigma_deg, r.least_damping_ratio, r.first_unknown_mach].map(opt))
                            .chain([Value::from(r.unconverged_roots), Value::from(r.repeated_roots)])
                            .collect()
                    })
                    .collect();
                let meta = [
                    format!("fibre sweep Λ_F: {fiber} deg, structural damping ζ_s {}", problem.settings.structural_damping),
                    format!("alternate mistuning δ_j = ±ε (fractional frequency deviations), ε = 0 … {top} in {steps} steps; onset: {MISTUNED_ONSET_METHOD}"),
                    "units: ε –, flight Mach –, speed m/s, frequency Hz, σ deg, damping ratio –".to_string(),
                ];
                Ok(csv_text(&table(columns, table_rows), "mistuned onset against the alternate pattern's ε", &case.name, &meta))
            } else {
                Ok(json(&serde_json::json!({
                    "fiber_deg": fiber,
                    "structural_damping": problem.settings.structural_damping,
                    "onset_method": MISTUNED_ONSET_METHOD,
                    "rows": rows,
                })))
            }
        }
        "bench" => {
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
            let session = FlutterSession::new(&problem)?;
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
                let p = propflutter::aero::cascade::CascadeParams {
                    mach: 0.7,
                    reduced_frequency: 0.5,
                    interblade_phase: 1.0,
                    stagger: 0.8,
                    spacing: 1.2,
                    isolated: false,
                    points: propflutter::aero::cascade::COLLOCATION_POINTS,
                };
                let n = 2000;
                let t = std::time::Instant::now();
                for j in 0..n {
                    let q = propflutter::aero::cascade::CascadeParams { reduced_frequency: 0.5 + 1e-4 * j as f64, ..p.clone() };
                    std::hint::black_box(propflutter::aero::cascade::cascade_coefficients(&q)?);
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
        // `spec::find` refused any other name above; a command listed there must be handled here.
        other => Err(Error::input("command", format!("`{other}` is listed in the commands' table but not implemented"))),
    }
}
