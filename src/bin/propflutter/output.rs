//! Output: pretty JSON, CSV tables, and writing to stdout.

use propflutter::figures::tables::Table;
use propflutter::figures::Figure;
use propflutter::prelude::Error;
use std::io::Write;
use std::process::ExitCode;

pub fn json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// `table` as the page writes it (`figures::tables`, the same cells), under the lines
/// `# propflutter VERSION: what`, `# case: NAME` (none for an empty `case`: a result of no case)
/// and `meta`; no final newline ([`write_output`] adds it).
pub fn csv_text(table: &Table, what: &str, case: &str, meta: &[String]) -> String {
    let mut lines = vec![format!("propflutter {}: {what}", env!("CARGO_PKG_VERSION"))];
    if !case.is_empty() {
        lines.push(format!("case: {case}"));
    }
    lines.extend(meta.iter().cloned());
    table.to_csv(&lines).trim_end_matches('\n').to_string()
}

/// A table of plain numbers and texts (the CLI's own tables, written as the figures' are).
pub fn table<S: ToString>(columns: impl IntoIterator<Item = S>, rows: Vec<Vec<serde_json::Value>>) -> Table {
    Table { columns: columns.into_iter().map(|c| c.to_string()).collect(), rows }
}

/// The size [px] of a figure written with `--svg`.
pub const SVG_SIZE: (u32, u32) = (900, 540);

/// `figure` as an SVG document (the drawing of the page's SVG export, at [`SVG_SIZE`]).
pub fn svg(figure: &Figure) -> Result<String, Error> {
    figure.svg(SVG_SIZE.0, SVG_SIZE.1, 1.0).map_err(|e| Error::input("--svg", format!("the figure could not be drawn: {e}")))
}

/// Writes the command's output and a final newline. A reader that closed the pipe early
/// (`propflutter modes | head`) wanted no more: that is a clean exit, not a panic (`println!`
/// panics on a closed pipe). Any other write error is reported with exit status 1.
pub fn write_output(w: &mut impl Write, out: &str) -> ExitCode {
    match w.write_all(out.as_bytes()).and_then(|_| w.write_all(b"\n")).and_then(|_| w.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr().lock(), "error: cannot write the output: {e}");
            ExitCode::FAILURE
        }
    }
}
