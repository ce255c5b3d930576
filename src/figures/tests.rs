//! The figures drawn natively into SVG: what the page's SVG export writes.

use super::labels::{Labels, Note, Rect};
use super::roots::{Quantity, XAxis};
use super::{Figure, Sheet, Units, INK};
use crate::flutter::solution::{PhaseSolution, Root, SpeedRoots, Validity};
use crate::flutter::{Band, BandEdge, FlutterSolution, Onset};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Two modes on three speeds at four phases; mode 2 goes unstable at σ = 90° between the last two
/// speeds.
fn solution() -> FlutterSolution {
    let root = |mode: usize, re: f64, f: f64| Root {
        mode,
        label: ["1F", "1T"][mode - 1].to_string(),
        p: [re, 2.0 * std::f64::consts::PI * f],
        frequency_hz: f,
        damping_ratio: 0.0,
        converged: true,
        iterations: 3,
        high_k_share: 0.0,
    };
    let phases = (0..4)
        .map(|n| {
            let sigma = 90.0 * n as f64;
            let speeds = (0..3)
                .map(|i| {
                    let mach = 0.5 + 0.1 * i as f64;
                    let second = if n == 1 { -2.0 + 2.0 * i as f64 } else { -3.0 };
                    SpeedRoots {
                        speed_m_s: 340.0 * mach,
                        mach,
                        rpm: 6000.0 + 500.0 * i as f64,
                        atmosphere: Default::default(),
                        roots: vec![root(1, -5.0, 80.0), root(2, second, 200.0 - 10.0 * i as f64)],
                    }
                })
                .collect();
            let onset = (n == 1).then_some(Onset {
                speed_m_s: 204.0,
                mach: 0.6,
                rpm: 6500.0,
                frequency_rad_s: 1200.0,
                frequency_hz: 190.0,
                mode: 2,
                sigma_deg: 90.0,
                at_range_start: false,
            });
            PhaseSolution { sigma_deg: sigma, nodal_diameter: n, speeds, onset, incomplete: false }
        })
        .collect();
    let validity = Validity { max_effective_mach: 0.8, max_tip_deflection_ratio: 0.01, max_steady_twist_deg: 1.0, warnings: Vec::new() };
    let mut sol = FlutterSolution::assemble(
        30.0,
        vec!["1F".into(), "1T".into()],
        phases,
        Vec::new(),
        Vec::new(),
        validity,
        Default::default(),
        Default::default(),
    );
    sol.onset = sol.phases[1].onset;
    sol
}

#[test]
fn the_flutter_figure_draws_into_svg_with_its_title_and_axis_titles() {
    let figure = Figure::FlutterVsSpeed {
        solution: solution().into(),
        choice: None,
        x: XAxis::Mach,
        speed_index: 1,
        quantity: Quantity::Damping,
        units: Units::default(),
    };
    let svg = figure.svg(640, 360, 1.0).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
    for text in [
        "Damping at least stable σ, Λ_F = 30°",
        "Flight Mach number M [–]",
        "Damping Re p [1/s]",
        "Re p &gt; 0: unstable",
        "flutter M 0.600",
        "1F",
        "1T",
    ] {
        assert!(svg.contains(text), "no “{text}” in the SVG");
    }
}

/// Where two modes exchange character along the line, the curves keep the names they have at the
/// line's top (their end labels) wherever the operating point is marked.
#[test]
fn the_curves_are_named_at_the_top_of_the_line_wherever_the_operating_point_is() {
    let mut sol = solution();
    sol.labels_at = vec![vec!["1F".into(), "1T".into()], vec!["1F".into(), "1T".into()], vec!["2F".into(), "1T".into()]];
    let svgs: Vec<String> = [0, 1, 2]
        .iter()
        .map(|&speed_index| {
            Figure::FlutterVsSpeed {
                solution: sol.clone().into(),
                choice: None,
                x: XAxis::Mach,
                speed_index,
                quantity: Quantity::Frequency,
                units: Units::default(),
            }
            .svg(640, 360, 1.0)
            .unwrap()
        })
        .collect();
    let names = |svg: &str| ["1F", "2F", "1T"].map(|n| svg.contains(&format!(">\n{n}\n</text>")));
    for svg in &svgs {
        assert_eq!(names(svg), [false, true, true], "the curves are not named as at the top");
    }
    let all = Figure::DampingAllPhases { solution: sol.clone().into(), mode: 0, x: XAxis::Mach, speed_index: 0, units: Units::default() }
        .svg(640, 360, 1.0)
        .unwrap();
    assert!(all.contains("Mode 1 (2F) at every σ"), "the all-σ title is not named as at the top");
    // The σ plot at the first point names its curves as the other flutter figures do.
    let phase =
        Figure::DampingVsPhase { solution: sol.into(), speed_index: 0, choice: None, units: Units::default() }.svg(640, 360, 1.0).unwrap();
    assert_eq!(names(&phase), [false, true, true], "the σ plot names its curves otherwise");
}

/// A blade without a fibre sweep (the Goland wing) is not titled "Λ_F = 0°".
#[test]
fn a_solution_without_a_fibre_sweep_does_not_name_one() {
    let mut sol = solution();
    sol.no_fiber = true;
    for quantity in [Quantity::Frequency, Quantity::Damping] {
        let svg = Figure::FlutterVsSpeed {
            solution: sol.clone().into(),
            choice: None,
            x: XAxis::Mach,
            speed_index: 1,
            quantity,
            units: Units::default(),
        }
        .svg(640, 360, 1.0)
        .unwrap();
        assert!(svg.contains("at least stable σ") && !svg.contains("Λ_F"), "a fibre sweep named");
    }
    let svg = Figure::DampingAllPhases { solution: sol.into(), mode: 0, x: XAxis::Mach, speed_index: 0, units: Units::default() }
        .svg(640, 360, 1.0)
        .unwrap();
    assert!(svg.contains("Mode 1 (1F) at every σ") && !svg.contains("Λ_F"));
}

/// A band found between two grid points (both stable) is drawn: its σ's damping curve runs
/// through its edges at zero, where the onset dot sits; the least-stable curve through the
/// mode's first band start only; another σ's curve as before.
#[test]
fn a_band_between_two_grid_points_is_drawn_through_its_edges() {
    use super::flutter::through_edges;
    use super::roots::{band_edges, mode_curve};
    use crate::flutter::solution::BandEdge;
    let mut sol = solution();
    let edge =
        |mach: f64| BandEdge { mach, speed_m_s: 340.0 * mach, rpm: 6000.0 + 5000.0 * (mach - 0.5), frequency_hz: 80.0, at_line_end: false };
    sol.bands.push(band(1, "1F", 180.0, edge(0.52), edge(0.55)));
    let u = Units::default();
    let edges = band_edges(&sol, Some(2), 0, XAxis::Mach, Quantity::Damping, u);
    assert_eq!(edges, vec![(0.52, 0.0), (0.55, 0.0)]);
    let line = through_edges(&mode_curve(&sol, Some(2), 0, XAxis::Mach, Quantity::Damping, u), &edges);
    let xs: Vec<f64> = line.iter().map(|p| (p.0 * 100.0).round() / 100.0).collect();
    assert_eq!(xs, vec![0.5, 0.52, 0.55, 0.6, 0.7]);
    assert_eq!((line[1].1, line[2].1), (0.0, 0.0));
    assert_eq!(band_edges(&sol, None, 0, XAxis::Mach, Quantity::Damping, u), vec![(0.52, 0.0)]);
    assert_eq!(band_edges(&sol, Some(2), 0, XAxis::Mach, Quantity::Frequency, u), vec![(0.52, 80.0), (0.55, 80.0)]);
    assert!(band_edges(&sol, Some(1), 0, XAxis::Mach, Quantity::Damping, u).is_empty());
    assert!(band_edges(&sol, Some(2), 1, XAxis::Mach, Quantity::Damping, u).is_empty());
}

#[test]
fn the_phase_figure_and_a_message_draw_into_svg() {
    let svg = Figure::DampingVsPhase { solution: solution().into(), speed_index: 2, choice: None, units: Units::default() }
        .svg(390, 300, 2.0)
        .unwrap();
    assert!(svg.contains("Damping vs σ at M 0.700"), "no title");
    assert!(svg.contains("least stable σ = 90.0°"), "no marked phase");
    let svg = Figure::Message { title: "Nothing here".into(), text: "A plot that does not apply.".into() }.svg(300, 200, 1.0).unwrap();
    assert!(svg.contains("Nothing here") && svg.contains("does not apply"));
}

#[test]
fn a_note_goes_to_the_first_free_place_and_end_labels_stay_apart_below_the_buttons() {
    let mut out = String::new();
    let sheet = Sheet::new(SVGBackend::with_string(&mut out, (400, 300)).into_drawing_area(), 1.0, 86.0).unwrap();
    let mut labels = Labels::new(&sheet);
    let plot = Rect { left: 50, top: 10, right: 350, bottom: 260 };
    labels.take(Rect { left: 100, top: 80, right: 200, bottom: 120 });
    let note = Note { text: "onset", size: 12.0, color: INK };
    let blocked = ((110, 100), Pos::new(HPos::Left, VPos::Center));
    let free = ((110, 200), Pos::new(HPos::Left, VPos::Center));
    assert_eq!(labels.place(&sheet, &note, &[blocked, free], plot).unwrap().0, 1);
    // A note sticking out of the plot is slid into it.
    let (k, r) = labels.place(&sheet, &note, &[((340, 150), Pos::new(HPos::Left, VPos::Center))], plot).unwrap();
    assert!(k == 0 && r.left >= plot.left && r.right <= plot.right, "{r:?}");
    // Three curve ends at the plot's top right: spread apart, below the page's buttons (29 px).
    let ends = (0..3).map(|k| (350, 12, format!("{k}F"), INK)).collect();
    let boxes = labels.end_labels(&sheet, ends, 12.0, plot).unwrap();
    assert_eq!(boxes.len(), 3);
    for (a, b) in boxes.iter().zip(boxes.iter().skip(1)) {
        assert!(a.bottom <= b.top + 2 && a.top < b.top, "{a:?} {b:?}");
    }
    assert!(boxes[0].top >= 29 && boxes[2].bottom <= plot.bottom, "{boxes:?}");
    drop(labels);
    sheet.finish().unwrap();
    assert!(out.contains("0F") && out.contains("2F"));
}

/// The all-σ view marks the mode's own onset, the lowest start of its bands, even where each
/// phase's onset is another mode's (it starts lower: mode 2 at σ 90°, M 0.6, in `solution`).
#[test]
fn the_all_phase_figure_marks_the_mode_s_own_onset() {
    let mut sol = solution();
    let edge = |mach: f64, at_line_end: bool| BandEdge {
        mach,
        speed_m_s: 340.0 * mach,
        rpm: 6000.0 + 5000.0 * (mach - 0.5),
        frequency_hz: 80.0,
        at_line_end,
    };
    sol.bands = vec![
        band(2, "1T", 90.0, edge(0.6, false), edge(0.7, true)),
        band(1, "1F", 180.0, edge(0.65, false), edge(0.7, true)),
        band(1, "1F", 270.0, edge(0.68, false), edge(0.7, true)),
    ];
    let sol = std::rc::Rc::new(sol);
    let svg = |mode| {
        Figure::DampingAllPhases { solution: sol.clone(), mode, x: XAxis::Mach, speed_index: 1, units: Units::default() }
            .svg(640, 360, 1.0)
            .unwrap()
    };
    let first = svg(0);
    assert!(first.contains("onset σ 180°, M 0.650"), "mode 1's own onset is not marked");
    assert!(svg(1).contains("onset σ 90°, M 0.600"));
    assert!(!first.contains("M 0.600"), "mode 2's onset marked on mode 1");
}

#[test]
fn a_tick_that_rounds_to_zero_has_no_sign() {
    use super::frame::tick_text;
    for (v, d) in [(-1e-17, 2usize), (-0.004, 2), (-0.4, 0), (-0.0, 1)] {
        assert_eq!(tick_text(format!("{v:.d$}")), format!("{:.d$}", 0.0), "{v} at {d} decimals");
    }
    for (v, d, s) in [(-0.005, 3usize, "-0.005"), (-1.0, 0, "-1"), (-10.0, 1, "-10.0"), (0.5, 1, "0.5")] {
        assert_eq!(tick_text(format!("{v:.d$}")), s);
    }
}

/// The structural figures' CSV tables are in the display units, as the flutter plots' are.
#[test]
fn the_structural_tables_follow_the_units() {
    use super::tables::{campbell_table, fiber_sweep_table};
    use crate::studies::{Campbell, FiberPoint, FiberSweep};
    let sweep = FiberSweep {
        rpm: 6000.0,
        labels: vec!["1F".into()],
        points: vec![FiberPoint { fiber_deg: 0.0, frequencies_hz: vec![50.0] }],
        labels_at: Vec::new(),
    };
    let campbell = Campbell {
        fiber_deg: 0.0,
        labels: vec!["1F".into()],
        rpm: vec![0.0, 6000.0],
        frequencies_hz: vec![vec![40.0, 50.0]],
        labels_at: Vec::new(),
    };
    let hz = Units::default();
    let rad = Units { rotor_rad_s: true, frequency_rad_s: true, ..Units::default() };
    let t = fiber_sweep_table(&sweep, 0.0, hz);
    assert_eq!((t.columns.clone(), t.rows[0][1].as_f64()), (vec!["fiber_deg".to_string(), "mode1_1F_hz".into()], Some(50.0)));
    let t = fiber_sweep_table(&sweep, 0.0, rad);
    assert_eq!(t.columns[1], "mode1_1F_rad_s");
    assert!((t.rows[0][1].as_f64().unwrap() - 100.0 * std::f64::consts::PI).abs() < 1e-9);
    let t = campbell_table(&campbell, 6000.0, rad);
    assert_eq!(t.columns, vec!["rotor_speed_rad_s".to_string(), "mode1_1F_rad_s".into()]);
    assert!((t.rows[1][0].as_f64().unwrap() - 200.0 * std::f64::consts::PI).abs() < 1e-9, "6000 rpm = 200π rad/s");
}

/// A band with its edges and no margin data.
fn band(mode: usize, label: &str, sigma_deg: f64, from: BandEdge, to: BandEdge) -> Band {
    Band {
        mode,
        label: label.into(),
        sigma_deg,
        from,
        to,
        peak_growth: 0.0,
        least_damping_ratio: 0.0,
        width_mach: to.mach - from.mach,
        marginal: false,
        non_unique: false,
    }
}

#[test]
fn the_required_damping_figure_draws_estimates_verified_values_and_the_margin_level() {
    use super::required_damping::RequiredDamping;
    use crate::flutter::solution::RequiredDamping as Verified;
    use crate::flutter::TailoringRow;
    let row = |fiber_deg: f64, estimate: Option<f64>, verified: Option<f64>| TailoringRow {
        fiber_deg,
        sigma_deg: vec![0.0],
        onset_mach: vec![None],
        onset_mode: vec![None],
        unresolved: vec![false],
        least_damping_ratio: estimate.map(|z| -z),
        required_damping_estimate: estimate,
        required_damping: verified.map(|z| Verified { estimate: 0.0, damping_ratio: Some(z), g: Some(2.0 * z), solves: 1 }),
    };
    // A row without an estimate (a solve that found no root) leaves a gap, not a NaN point.
    let rows = vec![row(-10.0, Some(0.04), None), row(0.0, None, None), row(10.0, Some(0.02), Some(0.025))];
    let data = RequiredDamping { rows, fibers: vec![-10.0, 0.0, 10.0, 20.0], margin_damping: 0.015, marker_fiber: 0.0 };
    let svg = Figure::RequiredDamping { data: data.clone(), units: Units::default() }.svg(640, 300, 1.0).unwrap();
    assert!(svg.contains("Structural damping for no flutter up to the line") && svg.contains("(3 of 4 fibre angles)"), "no title");
    assert!(svg.contains("ζ_s needed [%]"), "no axis title");
    assert!(svg.contains("margin level ζ_s 1.5 %"), "no margin level");
    assert!(svg.contains("verified by a solve"), "no legend of the verified dots");
    assert!(!svg.contains("NaN"));
    let g = Units { damping: super::Damping::G, ..Units::default() };
    let svg = Figure::RequiredDamping { data, units: g }.svg(640, 300, 1.0).unwrap();
    assert!(svg.contains("g needed [%]") && svg.contains("margin level g 3.0 %"), "g = 2ζ not shown");
}

/// The numbers written as tick labels in an SVG document (every `<text>` that parses as one).
fn numeric_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').map(|(_, rest)| rest.split("</text>").next().unwrap_or("").trim().to_string()))
        .filter(|t| t.parse::<f64>().is_ok())
        .collect()
}

/// Tick labels are distinct at any data range: a nearly neutral line (damping ratios of order
/// 1e-7, 1e-5 and 1e-3) and a damping axis in g, Re p or ζ never write two ticks alike.
#[test]
fn tick_labels_are_distinct_at_any_data_range() {
    for scale in [1e-7, 1e-5, 1e-3, 1.0, 1e3] {
        let mut sol = solution();
        for ph in &mut sol.phases {
            for (i, sp) in ph.speeds.iter_mut().enumerate() {
                for r in &mut sp.roots {
                    r.p[0] = -scale * (1.0 + i as f64 + r.mode as f64) * r.p[1];
                }
            }
        }
        for damping in [super::Damping::ReP, super::Damping::Ratio, super::Damping::G] {
            let units = Units { damping, ..Units::default() };
            let fig = Figure::FlutterVsSpeed {
                solution: std::rc::Rc::new(sol.clone()),
                choice: None,
                x: XAxis::Mach,
                speed_index: -1,
                quantity: Quantity::Damping,
                units,
            };
            let texts = numeric_texts(&fig.svg(600, 400, 1.0).unwrap());
            let mut seen = std::collections::HashSet::new();
            for t in &texts {
                assert!(seen.insert(t.clone()), "scale {scale}, {damping:?}: tick `{t}` twice in {texts:?}");
            }
            assert!(texts.len() >= 6, "scale {scale}: only {texts:?}");
        }
    }
}
