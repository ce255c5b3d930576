//! The paper-reproduction table of docs/validation.md is the output of `propflutter paper --markdown`
//! ("Reproducing the paper" there): regenerate it and compare, so the table cannot go stale. The
//! default tier regenerates the default model's row (5 solves); the whole table (40 solves) is in
//! the slow tier.

use propflutter::coupling::pitch::PitchModel;
use propflutter::prelude::preset;
use propflutter::studies::reproduction::{markdown, paper_row, paper_study, AirChoice, PAPER_MODES};

/// The table between the markers of docs/validation.md.
fn table_in_the_docs() -> &'static str {
    let readme = include_str!("../docs/validation.md");
    let begin = readme.find("<!-- paper-study:begin").expect("docs/validation.md has the paper-study markers");
    let start = begin + readme[begin..].find('\n').unwrap() + 1;
    let end = readme.find("<!-- paper-study:end -->").unwrap();
    &readme[start..end]
}

/// The preset's own model (section rotation, sea level, tip loss) regenerated: its line of the table.
#[test]
fn the_default_model_s_row_is_the_study_output() {
    let problem = preset("sr3").unwrap().to_problem().unwrap();
    let row = paper_row(&problem, PitchModel::SectionRotation, AirChoice::SeaLevel, true).unwrap();
    let generated = markdown(&[row]);
    let line = generated.lines().last().unwrap();
    assert!(
        table_in_the_docs().lines().any(|l| l == line),
        "docs/validation.md lacks the regenerated row\n{line}\nregenerate it with `propflutter paper --markdown`"
    );
}

#[test]
#[ignore = "slow tier: the whole study, 40 all-σ solves (about 2.5 minutes)"]
fn readme_table_is_the_study_output() {
    let rows = paper_study(&preset("sr3").unwrap().to_problem().unwrap()).unwrap();
    assert_eq!(rows.len(), 8);
    assert_eq!(rows.iter().filter(|r| !r.tip_loss).count(), 2);
    for r in &rows {
        assert_eq!(r.cells.len(), PAPER_MODES.len());
        for c in &r.cells {
            if let Some(o) = &c.onset {
                assert!(o.mach > 0.1 - 1e-9 && o.mach < 0.8 + 1e-9, "onset outside the line: {o:?}");
            }
        }
    }
    let generated = markdown(&rows);
    let in_readme = table_in_the_docs();
    assert_eq!(
        in_readme.trim(),
        generated.trim(),
        "the table of docs/validation.md differs from `propflutter paper --markdown`: regenerate it"
    );
}
