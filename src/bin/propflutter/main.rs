//! The command-line front end: the commands' table (`spec`), parses arguments (`options`), calls
//! the library (`commands`), prints JSON, CSV or SVG (`output`). No physics here.

mod commands;
mod options;
mod output;
mod spec;

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match commands::run(&args) {
        Ok(out) => output::write_output(&mut std::io::stdout().lock(), &out),
        Err(e) => {
            // Nothing more can be reported if stderr is closed too; the exit status still says it.
            let _ = writeln!(std::io::stderr().lock(), "error: {e}");
            ExitCode::FAILURE
        }
    }
}
