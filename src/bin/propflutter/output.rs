//! Output: pretty JSON, CSV tables, and writing to stdout.

use std::io::Write;
use std::process::ExitCode;

pub fn json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// A CSV table: a header line and one line per row, cells joined by commas (no final newline).
pub struct Table {
    lines: Vec<String>,
}

impl Table {
    pub fn new<S: ToString>(header: impl IntoIterator<Item = S>) -> Table {
        let mut t = Table { lines: Vec::new() };
        t.row(header);
        t
    }

    pub fn row<S: ToString>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.lines.push(cells.into_iter().map(|c| c.to_string()).collect::<Vec<_>>().join(","));
    }
}

impl std::fmt::Display for Table {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.lines.join("\n"))
    }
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
