//! The command-line tool as a process: a reader that closes the pipe early (`propflutter … | head`)
//! ends it cleanly, with exit status 0 and no panic message.

use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};

fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_propflutter"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the propflutter binary starts")
}

fn finish(mut child: std::process::Child) -> (std::process::ExitStatus, String) {
    let mut stderr = String::new();
    child.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
    (child.wait().unwrap(), stderr)
}

/// `propflutter lift-deficiency --points 500 | head -1`: the output (about 160 kB) is larger than a
/// pipe's buffer, so the tool is still writing when the reader goes away.
#[test]
fn closed_pipe_after_the_first_line_is_a_clean_exit() {
    let mut child = spawn(&["lift-deficiency", "--points", "500"]);
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    assert_eq!(first.trim(), "{");
    let (status, stderr) = finish(child);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert!(status.success(), "status {status:?}, stderr: {stderr}");
}

/// `propflutter modes | true`: the reader closes before anything is written.
#[test]
fn closed_pipe_before_any_output_is_a_clean_exit() {
    let mut child = spawn(&["modes"]);
    drop(child.stdout.take());
    let (status, stderr) = finish(child);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert!(status.success(), "status {status:?}, stderr: {stderr}");
}

/// Errors still go to stderr with exit status 1.
#[test]
fn an_error_exits_with_status_one() {
    let child = spawn(&["modes", "--rpm", "fast"]);
    let (status, stderr) = finish(child);
    assert_eq!(status.code(), Some(1));
    assert!(stderr.contains("--rpm"), "stderr: {stderr}");
}

/// A flag or an option the command does not take is refused, naming it, before any work: a
/// `--no-tip-loss` given to `tailoring` would otherwise be ignored without a word.
#[test]
fn a_flag_or_option_of_another_command_is_refused_by_name() {
    for (args, named) in [
        (&["tailoring", "--from", "0", "--to", "0", "--step", "1", "--no-tip-loss"][..], "--no-tip-loss"),
        (&["modes", "--all-phases"][..], "--all-phases"),
        (&["presets", "--csv"][..], "--csv"),
        (&["case", "--verify-damping"][..], "--verify-damping"),
        (&["momentum", "--mach", "0.5", "--fiber-deg", "3"][..], "--fiber-deg"),
    ] {
        let (status, stderr) = finish(spawn(args));
        assert_eq!(status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: ") && stderr.contains(named), "{args:?}: {stderr}");
        assert!(stderr.contains("is not a flag of this command") || stderr.contains("is not an option of this command"), "{stderr}");
    }
    // Flags a command does take still pass.
    let (status, stderr) = finish(spawn(&["modes", "--csv"]));
    assert!(status.success(), "{stderr}");
}
