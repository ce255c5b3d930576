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
        (&["mistuning-sweep", "--alternate-max", "0.01", "--steps", "2", "--all-phases"][..], "--all-phases"),
    ] {
        let (status, stderr) = finish(spawn(args));
        assert_eq!(status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: ") && stderr.contains(named), "{args:?}: {stderr}");
        assert!(stderr.contains("is not a flag of this command") || stderr.contains("is not an option of this command"), "{stderr}");
    }
    // An unknown command is refused with the list of the commands.
    let (status, stderr) = finish(spawn(&["frob"]));
    assert_eq!(status.code(), Some(1));
    assert!(stderr.contains("unknown command `frob`") && stderr.contains("mode-shapes"), "{stderr}");
    // Flags a command does take still pass.
    let (status, stderr) = finish(spawn(&["modes", "--csv"]));
    assert!(status.success(), "{stderr}");
}

fn output(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_propflutter")).args(args).output().expect("the propflutter binary starts");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// `--csv` writes the figure's table as the page does: `#` lines naming the tool, the case and the
/// units, then the header the page's CSV has (`figures::tables`; the browser test compares a whole
/// Campbell table with the page's), numbers to at most 6 significant digits.
#[test]
fn csv_is_the_figures_table_under_its_header_lines() {
    let text = output(&["campbell", "--rpm-max", "9000", "--steps", "3", "--csv"]);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("# propflutter ") && lines.contains(&"# case: sr3"), "{text}");
    let table: Vec<&str> = lines.iter().copied().filter(|l| !l.starts_with('#')).collect();
    assert!(table[0].starts_with("rotor_speed_rpm,mode1_1F_hz,"), "{}", table[0]);
    assert_eq!(table.len(), 1 + 4, "{text}");
    for cell in table[1..].iter().flat_map(|l| l.split(',')) {
        let digits = cell.trim_start_matches('-').replace('.', "");
        assert!(digits.trim_start_matches('0').len() <= 6, "`{cell}` has more than 6 significant digits");
    }
    let shapes = output(&["mode-shapes", "--count", "2", "--csv"]);
    assert!(
        shapes.lines().any(|l| l.starts_with("radius_m,mode1_1F_lead,mode1_1F_flap,mode1_1F_torsion,mode1_1F_elongation,mode2_")),
        "{shapes}"
    );
}

/// `--svg` draws the figure of each command that has one into an SVG document with its title.
#[test]
fn svg_draws_the_figure() {
    for (args, title) in [
        (&["modes", "--svg"][..], "Natural frequencies"),
        (&["campbell", "--rpm-max", "9000", "--steps", "2", "--svg"][..], "rpm"),
        (&["fiber-sweep", "--from", "0", "--to", "30", "--step", "30", "--svg"][..], "Λ"),
        (&["mode-shapes", "--count", "2", "--svg"][..], "1F"),
        (&["lift-deficiency", "--points", "5", "--svg"][..], "C′"),
    ] {
        let svg = output(args);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{args:?}: {}", &svg[..svg.len().min(200)]);
        assert!(svg.contains(title), "{args:?}: no `{title}` in the SVG");
    }
}

/// The command-line guide's synopsis is the usage text's, line for line (one table,
/// `src/bin/propflutter/spec.rs`, makes both): `propflutter NAME SYNOPSIS` per command.
#[test]
fn the_guide_lists_the_commands_as_the_usage_text_does() {
    let usage = output(&["--help"]);
    let lines: Vec<&str> = usage.lines().skip_while(|l| *l != "COMMANDS").skip(1).take_while(|l| !l.is_empty()).collect();
    let from_usage: Vec<String> = lines
        .chunks(2)
        .map(|pair| {
            let (name, synopsis) = pair[0].trim_start().split_once(' ').map_or((pair[0].trim(), ""), |(n, s)| (n, s.trim()));
            format!("{name} {synopsis}").trim_end().to_string()
        })
        .collect();
    let guide = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/guide/cli.md")).unwrap();
    let block = guide.split("```text\n").nth(1).and_then(|b| b.split("```").next()).expect("a ```text block in docs/guide/cli.md");
    let from_guide: Vec<String> = block
        .lines()
        .map(|l| {
            let rest = l.strip_prefix("propflutter ").unwrap_or(l);
            let (name, synopsis) = rest.split_once(' ').map_or((rest, ""), |(n, s)| (n, s.trim()));
            format!("{name} {synopsis}").trim_end().to_string()
        })
        .collect();
    assert_eq!(from_guide, from_usage);
}

/// `mistuning-sweep` is in the usage text, and its values are checked by name before any work.
#[test]
fn mistuning_sweep_is_listed_and_checks_its_values() {
    let child = spawn(&["--help"]);
    let mut out = String::new();
    let mut c = child;
    c.stdout.take().unwrap().read_to_string(&mut out).unwrap();
    let (status, _) = finish(c);
    let line = out.lines().find(|l| l.trim_start().starts_with("mistuning-sweep ")).unwrap_or("");
    assert!(status.success() && line.contains("--alternate-max E --steps N"), "{out}");
    for (args, named) in [
        (&["mistuning-sweep", "--alternate-max", "0.7", "--steps", "2"][..], "--alternate-max"),
        (&["mistuning-sweep", "--alternate-max", "NaN", "--steps", "2"][..], "--alternate-max"),
        (&["mistuning-sweep", "--alternate-max", "0.01", "--steps", "0"][..], "--steps"),
        (&["mistuning-sweep", "--steps", "3"][..], "--alternate-max"),
        (&["mistuning-sweep", "--alternate-max", "0.01"][..], "--steps"),
    ] {
        let (status, stderr) = finish(spawn(args));
        assert_eq!(status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
    }
}

/// A case with `blade.mistuning` gives `flutter` a `"mistuning"` block (the mistuned solve of the
/// same line); without the key there is none. A short SR-3 line (5 points, 2 modes) keeps it quick.
#[test]
fn flutter_of_a_mistuned_case_reports_the_mistuned_solve() {
    let run = |case: &serde_json::Value, name: &str, extra: &[&str]| {
        let path = std::env::temp_dir().join(format!("propflutter-cli-{}-{name}.json", std::process::id()));
        std::fs::write(&path, case.to_string()).unwrap();
        let mut args = vec!["flutter", "--no-margins", "--case", path.to_str().unwrap()];
        args.extend_from_slice(extra);
        let mut child = spawn(&args);
        let mut out = String::new();
        child.stdout.take().unwrap().read_to_string(&mut out).unwrap();
        let (status, stderr) = finish(child);
        let _ = std::fs::remove_file(&path);
        (status, out, stderr)
    };
    let mut child = spawn(&["case"]);
    let mut text = String::new();
    child.stdout.take().unwrap().read_to_string(&mut text).unwrap();
    finish(child);
    let mut case: serde_json::Value = serde_json::from_str(&text).unwrap();
    case["operating"]["speeds"] = 5.into();
    case["analysis"]["modes"] = 2.into();
    let (status, out, stderr) = run(&case, "tuned", &[]);
    assert!(status.success(), "{stderr}");
    assert!(!out.contains("\"mistuning\""), "a tuned case has no mistuning block");
    case["blade"]["mistuning"] = serde_json::json!({"alternate": 0.01});
    let (status, out, stderr) = run(&case, "mistuned", &[]);
    assert!(status.success(), "{stderr}");
    let sol: serde_json::Value = serde_json::from_str(&out).unwrap();
    let m = &sol["mistuning"];
    assert_eq!(m["method"], "pairs");
    assert_eq!(m["groups"].as_array().unwrap().len(), 4);
    let root = &m["speeds"][0]["roots"][0];
    let content: f64 = root["wave_content"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).sum();
    assert!((content - 1.0).abs() < 1e-12, "{root}");
    assert!(root["localisation"].as_f64().unwrap() >= 1.0 - 1e-12);
    assert!(m["onset_method"].as_str().unwrap().starts_with("lower bound"));
    // One σ alone cannot carry a mistuned mode: the error names the key.
    let (status, _, stderr) = run(&case, "one-sigma", &["--sigma-deg", "90"]);
    assert_eq!(status.code(), Some(1));
    assert!(stderr.contains("blade.mistuning"), "{stderr}");
}
