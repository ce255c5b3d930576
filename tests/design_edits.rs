//! The page's design what-ifs (`Case::with_design`) and its material list: each edit changes what
//! it says and nothing else, bad factors and out-of-range results are named, the section
//! stiffness follows the thin-section scaling laws, and every listed material is a valid lamina
//! whose isotropic entries have G = E/2(1 + ν).

use propflutter::input::DesignEdit;
use propflutter::material::{material_library, Orthotropic};
use propflutter::prelude::{preset, Case, Error, FlutterSession};
use propflutter::section::naca16_integrals;

#[test]
fn edits_change_what_they_say() {
    let base = preset("sr3").unwrap();
    let d = DesignEdit {
        chord_scale: Some(1.2),
        thickness_scale: Some(0.8),
        sweep_scale: Some(0.5),
        blades: Some(6),
        advance_ratio: Some(3.2),
        mach_max: Some(0.75),
        ..Default::default()
    };
    let c = base.with_design(&d).unwrap();
    for (a, b) in base.blade.stations.iter().zip(&c.blade.stations) {
        assert!((b.chord - 1.2 * a.chord).abs() < 1e-15);
        assert!((b.thickness_ratio - 0.8 * a.thickness_ratio).abs() < 1e-15);
        let (ta, tb) = (a.sweep_deg.to_radians().tan(), b.sweep_deg.to_radians().tan());
        assert!((tb - 0.5 * ta).abs() < 1e-12, "tan Λ {ta} → {tb}");
        assert_eq!((a.radius, a.twist_deg), (b.radius, b.twist_deg));
    }
    assert_eq!(c.blade.blades, 6);
    assert_eq!(c.blade.material, base.blade.material);
    let json: serde_json::Value = serde_json::from_str(&c.to_json()).unwrap();
    assert_eq!(json["operating"]["advance_ratio"], 3.2);
    assert_eq!(json["operating"]["mach_max"], 0.75);
    assert_eq!(json["operating"]["mach_min"], serde_json::from_str::<serde_json::Value>(&base.to_json()).unwrap()["operating"]["mach_min"]);
    // An empty edit is the identity; a zero sweep factor straightens the blade.
    assert_eq!(base.with_design(&DesignEdit::default()).unwrap(), base);
    // Unswept, the outboard strips are supersonic at M 0.8 (sweep is what keeps them subsonic):
    // the line is cut there, and the cut names the key.
    let straight = DesignEdit { sweep_scale: Some(0.0), ..Default::default() };
    let cut = base.with_design(&straight).unwrap().to_problem().unwrap().line_cut();
    assert!(cut.as_deref().is_some_and(|c| c.starts_with("operating.mach_max: ")), "{cut:?}");
    let straight = base.with_design(&DesignEdit { mach_max: Some(0.6), ..straight }).unwrap();
    assert!(straight.blade.stations.iter().all(|s| s.sweep_deg == 0.0));
}

/// The page's form sends every field: an edit of the material alone (factors 1, the case's own
/// operating values) leaves the geometry and line bit for bit, so the solved aerodynamics are kept.
#[test]
fn a_material_only_edit_keeps_the_aerodynamics() {
    let base = preset("sr3").unwrap();
    let glass = material_library().into_iter().find(|m| m.key == "glass_epoxy").unwrap().constants;
    let blades = base.blade.blades;
    let d = DesignEdit {
        chord_scale: Some(1.0),
        thickness_scale: Some(1.0),
        sweep_scale: Some(1.0),
        blades: Some(blades),
        material: Some(glass),
        ..Default::default()
    };
    let edited = base.with_design(&d).unwrap();
    assert_eq!(edited.blade.stations, base.blade.stations);
    assert_ne!(edited.blade.material, base.blade.material);
    let session = FlutterSession::new(&base.to_problem().unwrap()).unwrap();
    assert!(session.reuse_for(&edited.to_problem().unwrap()).is_some(), "a material-only edit rebuilt the aerodynamics");
    let swept = base.with_design(&DesignEdit { sweep_scale: Some(1.1), ..d }).unwrap();
    assert!(session.reuse_for(&swept.to_problem().unwrap()).is_none(), "a new sweep needs new aerodynamics");
}

/// After a what-if the description says what was changed: the preset's own text names its blades
/// and material, which the edit may have replaced. A field sent unchanged is not named.
#[test]
fn the_description_names_the_what_if() {
    let base = preset("sr3").unwrap();
    let glass = material_library().into_iter().find(|m| m.key == "glass_epoxy").unwrap();
    let d = DesignEdit {
        chord_scale: Some(1.1),
        thickness_scale: Some(1.0),
        blades: Some(6),
        advance_ratio: Some(3.2),
        material: Some(glass.constants),
        ..Default::default()
    };
    let c = base.with_design(&d).unwrap();
    let what_if = c.description.strip_prefix(base.description.trim_end()).expect("the case's own text first");
    assert_eq!(what_if, format!(" What-if on this case: chord ×1.1, 6 blades (not 8), J 3.2 (not 3), material {}.", glass.name));
    let custom = propflutter::material::Orthotropic { e_l: 100e9, ..glass.constants };
    let c = base.with_design(&DesignEdit { material: Some(custom), ..Default::default() }).unwrap();
    assert!(
        c.description.ends_with("What-if on this case: custom material (E_L 100 GPa, E_T 8.27 GPa, G_LT 4.14 GPa, ρ 1800 kg/m³)."),
        "{}",
        c.description
    );
    // A refused modulus is said in the form's unit too: E_L = −10 GPa, not only "-10000000000".
    let negative = propflutter::material::Orthotropic { e_l: -10e9, ..glass.constants };
    let e = base.with_design(&DesignEdit { material: Some(negative), ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("blade.material.e_l") && e.contains("= -10 GPa"), "{e}");
    let same = DesignEdit { chord_scale: Some(1.0), blades: Some(8), material: base.blade.material, ..Default::default() };
    assert_eq!(base.with_design(&same).unwrap().description, base.description);
}

#[test]
fn bad_edits_are_named() {
    let base = preset("sr3").unwrap();
    let named = |d: DesignEdit, key: &str| match base.with_design(&d) {
        Err(Error::Input { field, .. }) => assert_eq!(field, key),
        other => panic!("expected an error naming {key}, got {other:?}"),
    };
    named(DesignEdit { chord_scale: Some(0.0), ..Default::default() }, "chord_scale");
    // Plausibility ranges: a 50-fold chord is another blade (its p-k roots did not converge).
    named(DesignEdit { chord_scale: Some(50.0), ..Default::default() }, "chord_scale");
    named(DesignEdit { chord_scale: Some(0.19), ..Default::default() }, "chord_scale");
    named(DesignEdit { thickness_scale: Some(0.1), ..Default::default() }, "thickness_scale");
    assert!(base.with_design(&DesignEdit { chord_scale: Some(5.0), ..Default::default() }).is_ok());
    // A lamina of 1 kg/m³ (1 194 of 1 200 p-k roots unconverged, minutes per solve) or of 10 kPa is no
    // structural material.
    let gr = propflutter::material::Orthotropic::graphite_epoxy();
    named(
        DesignEdit { material: Some(propflutter::material::Orthotropic { density: 1.0, ..gr }), ..Default::default() },
        "blade.material.density",
    );
    named(DesignEdit { material: Some(propflutter::material::Orthotropic { e_t: 1e4, ..gr }), ..Default::default() }, "blade.material.e_t");
    named(DesignEdit { thickness_scale: Some(f64::NAN), ..Default::default() }, "thickness_scale");
    named(DesignEdit { sweep_scale: Some(-1.0), ..Default::default() }, "sweep_scale");
    // Results outside the model's range name the case key.
    named(DesignEdit { thickness_scale: Some(20.0), ..Default::default() }, "blade.stations[0].thickness_ratio");
    named(DesignEdit { mach_max: Some(1.0), ..Default::default() }, "operating.mach_max");
    named(DesignEdit { mach_min: Some(0.96), mach_max: Some(0.97), ..Default::default() }, "operating.mach_min");
    named(DesignEdit { blades: Some(0), ..Default::default() }, "blade.blades");
    // A start raised above the top (the form sends the top unchanged) names the start; a top
    // lowered below the start names the top.
    named(DesignEdit { mach_min: Some(0.9), mach_max: Some(0.8), ..Default::default() }, "operating.mach_min");
    named(DesignEdit { mach_min: Some(0.1), mach_max: Some(0.05), ..Default::default() }, "operating.mach_max");
    named(DesignEdit { pitch_075_deg: Some(90.0), ..Default::default() }, "operating.pitch_075_deg");
    let wing = preset("goland").unwrap();
    assert!(
        matches!(wing.with_design(&DesignEdit { advance_ratio: Some(3.0), ..Default::default() }), Err(Error::Input { ref field, .. }) if field == "operating.kind")
    );
    // A fixed wing is one blade (four would repeat its one phase four times); its own count passes.
    assert!(
        matches!(wing.with_design(&DesignEdit { blades: Some(4), ..Default::default() }), Err(Error::Input { ref field, .. }) if field == "blade.blades")
    );
    assert!(wing.with_design(&DesignEdit { blades: Some(wing.blade.blades), ..Default::default() }).is_ok());
}

#[test]
fn section_stiffness_follows_the_thin_section_scaling_laws() {
    // Flap ∫ζ² dA ∝ c t³ = (t/c)³ c⁴ and the area ∝ c t: a chord factor s (t/c kept) scales them
    // by s⁴ and s², a thickness factor f by f³ and f.
    let (c, tc, s, f) = (0.05, 0.04, 1.3, 0.7);
    let base = naca16_integrals(c, tc, 0.5 * c);
    let chord = naca16_integrals(s * c, tc, 0.5 * s * c);
    let thick = naca16_integrals(c, f * tc, 0.5 * c);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(chord.i_flap, base.i_flap * s.powi(4)) < 1e-12, "{} {}", chord.i_flap, base.i_flap * s.powi(4));
    assert!(rel(chord.area, base.area * s * s) < 1e-12);
    assert!(rel(thick.i_flap, base.i_flap * f.powi(3)) < 1e-12);
    assert!(rel(thick.area, base.area * f) < 1e-12);
}

#[test]
fn listed_materials_are_valid_laminae() {
    let list = material_library();
    assert_eq!(list[0].constants, Orthotropic::graphite_epoxy());
    for m in &list {
        m.constants.validate(m.key).unwrap_or_else(|e| panic!("{}: {e}", m.key));
        assert!(!m.source.is_empty());
        let c = m.constants;
        if c.e_l == c.e_t {
            assert!((c.g_lt - c.e_l / (2.0 * (1.0 + c.nu_lt))).abs() < 1e-6 * c.g_lt, "{}", m.key);
        }
    }
    // Each one turns the SR-3 stand-in into a valid case.
    let base = preset("sr3").unwrap();
    for m in &list {
        base.with_design(&DesignEdit { material: Some(m.constants), ..Default::default() }).unwrap();
    }
}

/// The presets say in fields what was once written into their descriptions: `stand_in` for the
/// SR-3 stand-ins, `references` to the method notes, each naming a file of this repository and,
/// with `§n`, a heading `n.` or `n ` in it; the descriptions themselves name no note.
#[test]
fn presets_keep_their_references_and_stand_in_flag_in_fields() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in propflutter::prelude::PRESET_NAMES {
        let case = propflutter::prelude::preset(name).unwrap();
        assert_eq!(case.stand_in, name.starts_with("sr3"), "{name}: stand_in");
        assert!(!case.description.contains("docs/") && !case.description.contains('§'), "{name}: {}", case.description);
        assert!(!case.references.is_empty(), "{name}: no references");
        for r in &case.references {
            let (file, section) = r.split_once(" §").map_or((r.as_str(), None), |(f, s)| (f, Some(s)));
            let text = std::fs::read_to_string(root.join(file)).unwrap_or_else(|e| panic!("{name}: {r}: {e}"));
            if let Some(sec) = section {
                let heading = |l: &str| {
                    let l = l.trim_start_matches('#').trim_start();
                    l.starts_with(&format!("{sec}.")) || l.starts_with(&format!("{sec} "))
                };
                assert!(text.lines().any(|l| l.starts_with('#') && heading(l)), "{name}: no heading §{sec} in {file}");
            }
        }
        // Written back, the case keeps both fields (or leaves out a false flag and no references).
        let again = propflutter::prelude::Case::from_json(&case.to_json()).unwrap();
        assert_eq!(again, case, "{name}: the JSON round trip");
    }
}

/// The layup editor's edit: a laminate put on the SR-3 stand-in is the case file's `blade.laminate`
/// (the same blade as writing the plies into the file), named in the description in the usual
/// notation; "one fibre angle" takes a laminate off again; a bad layup is refused by its key.
#[test]
fn a_layup_edit_is_the_case_file_s_laminate() {
    use propflutter::input::{LaminateSpec, Layup};
    let base = preset("sr3").unwrap();
    let spec: LaminateSpec =
        serde_json::from_str(r#"{"plies": [{"angle_deg": 30}, {"angle_deg": -30}, {"angle_deg": 0}], "symmetry": "symmetric"}"#).unwrap();
    let edit = DesignEdit { layup: Some(Layup::Laminate(spec.clone())), ..Default::default() };
    let c = base.with_design(&edit).unwrap();
    assert!(c.description.ends_with("What-if on this case: layup [30/-30/0]s."), "{}", c.description);
    let mut by_hand: serde_json::Value = serde_json::from_str(&base.to_json()).unwrap();
    by_hand["blade"]["laminate"] = serde_json::to_value(&spec).unwrap();
    let by_hand = Case::from_json(&by_hand.to_string()).unwrap();
    assert_eq!(c.blade, by_hand.blade);
    let (a, b) = (
        propflutter::studies::modes_at(&c.to_problem().unwrap(), 20.0, 0.0).unwrap(),
        propflutter::studies::modes_at(&by_hand.to_problem().unwrap(), 20.0, 0.0).unwrap(),
    );
    assert_eq!(a, b);
    // Back to one fibre angle, and the laminate preset to one fibre angle.
    let back = c.with_design(&DesignEdit { layup: Some(Layup::Unidirectional), ..Default::default() }).unwrap();
    assert_eq!(back.blade.laminate, None);
    assert!(back.description.ends_with("What-if on this case: one fibre angle (no laminate)."), "{}", back.description);
    // A ply fraction that does not add up is refused with its key.
    let bad: LaminateSpec =
        serde_json::from_str(r#"{"plies": [{"angle_deg": 30, "fraction": 0.3}, {"angle_deg": 0, "fraction": 0.3}]}"#).unwrap();
    let e = base.with_design(&DesignEdit { layup: Some(Layup::Laminate(bad)), ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("blade.laminate"), "{e}");
    // The notation of repeats, antisymmetry and a turned group.
    let group: LaminateSpec = serde_json::from_str(
        r#"{"plies": [{"angle_deg": 45}, {"angle_deg": 0}], "repeat": 3, "symmetry": "antisymmetric", "rotate": [0]}"#,
    )
    .unwrap();
    assert_eq!(propflutter::input::layup_notation(&group), "[45/0]3as (Λ_F turns plies 1)");
}
