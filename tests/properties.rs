//! Property tests (proptest): identities that must hold for every input, not only for the cases
//! the other tests pick. Each names its identity and tolerance.

use num_complex::Complex64;
use propflutter::figures::tables::{csv_cell, six_digits};
use propflutter::figures::{Damping, Units};
use propflutter::input::DesignEdit;
use propflutter::prelude::{preset, Case};
use propflutter::units::{damping_ratio, hz_to_rad_s, rad_s_to_hz, rad_s_to_rpm, rpm_to_rad_s};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// rpm → rad/s → rpm and Hz → rad/s → Hz give the value back to 2 ulp.
    #[test]
    fn unit_conversions_invert(x in 1e-6f64..1e7) {
        let eps = 4.0 * f64::EPSILON * x;
        prop_assert!((rad_s_to_rpm(rpm_to_rad_s(x)) - x).abs() <= eps);
        prop_assert!((rad_s_to_hz(hz_to_rad_s(x)) - x).abs() <= eps);
        // ω = 2π f and Ω = 2π n/60 exactly as written.
        prop_assert!((hz_to_rad_s(x) - 2.0 * std::f64::consts::PI * x).abs() <= eps * 8.0);
        prop_assert!((rpm_to_rad_s(x) - std::f64::consts::PI * x / 30.0).abs() <= eps);
    }

    /// The display dampings of a root p: g = −2ζ with ζ = −Re p/|p| ∈ [−1, 1], Re p itself, and the
    /// sign that means unstable is the same in all three (Re p > 0 ⇔ ζ < 0 ⇔ g > 0).
    #[test]
    fn damping_conventions_agree(re in -1e3f64..1e3, im in 1e-3f64..1e4) {
        let p = [re, im];
        let of = |d| Units { damping: d, ..Units::default() }.damping_of(p);
        let (rep, zeta, g) = (of(Damping::ReP), of(Damping::Ratio), of(Damping::G));
        prop_assert_eq!(rep, re);
        prop_assert!((zeta - damping_ratio(Complex64::new(re, im))).abs() <= 1e-15);
        prop_assert!((-1.0..=1.0).contains(&zeta));
        prop_assert!((g + 2.0 * zeta).abs() <= 1e-15);
        prop_assert_eq!(rep > 0.0, zeta < 0.0);
        prop_assert_eq!(zeta < 0.0, g > 0.0);
    }

    /// A CSV number reads back within half a unit of its 6th significant digit, and writing what
    /// was read gives the same text (the writer is a projection).
    #[test]
    fn csv_numbers_read_back(mantissa in -1.0f64..1.0, exponent in -30i32..30) {
        let x = mantissa * 10f64.powi(exponent);
        let text = six_digits(x);
        let back: f64 = text.parse().unwrap();
        prop_assert!((back - x).abs() <= 5.000001e-6 * x.abs(), "{} → {}", x, text);
        prop_assert_eq!(six_digits(back), text.clone());
        prop_assert_eq!(csv_cell(&serde_json::json!(x)), text);
    }

    /// A case with any valid design edit writes to JSON and reads back equal (every field kept,
    /// every number exact), and so does the edit's fibre sweep.
    #[test]
    fn case_json_round_trip(
        which in 0usize..4,
        chord in 0.7f64..1.4,
        thickness in 0.7f64..1.4,
        sweep in 0.0f64..1.5,
        blades in 2usize..13,
        fiber in -90.0f64..90.0,
    ) {
        let name = ["sr3", "sr3-laminate", "goland", "uniform-beam"][which];
        let base = preset(name).unwrap();
        let rotating = base.is_rotating();
        let edit = DesignEdit {
            chord_scale: Some(chord),
            thickness_scale: Some(thickness),
            sweep_scale: rotating.then_some(sweep),
            blades: rotating.then_some(blades),
            ..DesignEdit::default()
        };
        let Ok(case) = base.with_design(&edit) else { return Ok(()) };
        let again = Case::from_json(&case.to_json()).unwrap();
        prop_assert_eq!(&again, &case);
        if case.has_material() {
            let turned = case.with_fiber_deg(fiber).unwrap();
            prop_assert_eq!(Case::from_json(&turned.to_json()).unwrap(), turned);
        }
    }
}
