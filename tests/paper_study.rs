//! The paper-reproduction table of docs/validation.md is the output of `propflutter paper --markdown`
//! ("Reproducing the paper" there): regenerate it and compare, so the table cannot go stale.

use propflutter::prelude::preset;
use propflutter::studies::reproduction::{markdown, paper_study, PAPER_MODES};

#[test]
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
    let readme = include_str!("../docs/validation.md");
    let begin = readme.find("<!-- paper-study:begin").expect("docs/validation.md has the paper-study markers");
    let start = begin + readme[begin..].find('\n').unwrap() + 1;
    let end = readme.find("<!-- paper-study:end -->").unwrap();
    let in_readme = &readme[start..end];
    assert_eq!(
        in_readme.trim(),
        generated.trim(),
        "the table of docs/validation.md differs from `propflutter paper --markdown`: regenerate it"
    );
}
