//! The commands with their options and flags, in one table: the usage text, the parser's list of
//! flags and the refusal of anything a command does not take all come from it.

/// An option `--name VALUE`.
pub struct Opt {
    pub name: &'static str,
    /// The placeholder of its value in the usage text.
    pub value: &'static str,
    pub required: bool,
}

/// One command.
pub struct Command {
    pub name: &'static str,
    pub options: &'static [Opt],
    pub flags: &'static [&'static str],
    pub about: &'static str,
}

const fn opt(name: &'static str, value: &'static str) -> Opt {
    Opt { name, value, required: false }
}
const fn req(name: &'static str, value: &'static str) -> Opt {
    Opt { name, value, required: true }
}

pub const COMMANDS: &[Command] = &[
    Command {
        name: "modes",
        options: &[opt("fiber-deg", "X"), opt("rpm", "R")],
        flags: &["--csv", "--svg"],
        about: "natural frequencies and mode labels",
    },
    Command {
        name: "fiber-sweep",
        options: &[req("from", "A"), req("to", "B"), req("step", "S"), opt("rpm", "R"), opt("fiber-deg", "X")],
        flags: &["--csv", "--svg"],
        about: "frequencies against fibre sweep (paper Fig. 5; modes named as at X)",
    },
    Command {
        name: "campbell",
        options: &[req("rpm-max", "R"), opt("steps", "N"), opt("fiber-deg", "X"), opt("rpm", "M")],
        flags: &["--csv", "--svg"],
        about: "frequencies against rotor speed (paper Fig. 6; modes named as at M, default the line's top)",
    },
    Command {
        name: "cascade",
        options: &[
            req("mach", "M"),
            req("k", "K"),
            req("sigma-deg", "S"),
            req("stagger-deg", "T"),
            req("spacing", "P"),
            opt("points", "N"),
        ],
        flags: &["--isolated", "--csv"],
        about: "Smith's cascade coefficients of one section (--isolated: the isolated airfoil, σ, ξ, s/c not needed)",
    },
    Command { name: "momentum", options: &[req("mach", "M")], flags: &["--csv"], about: "steady momentum theory per station" },
    Command {
        name: "lift-deficiency",
        options: &[opt("machs", "0,0.5,0.7,0.8"), opt("k-min", "A"), opt("k-max", "B"), opt("points", "N")],
        flags: &["--csv", "--svg"],
        about: "C′(k) of the isolated airfoil (paper Fig. 2)",
    },
    Command {
        name: "flutter",
        options: &[opt("fiber-deg", "X"), opt("sigma-deg", "S")],
        flags: &["--all-phases", "--isolated", "--no-tip-loss", "--exact-aero", "--no-margins", "--csv", "--svg"],
        about: "p-k flutter along the operating line (--sigma-deg S or --all-phases, the default)",
    },
    Command {
        name: "mistuning-sweep",
        options: &[req("alternate-max", "E"), req("steps", "N"), opt("fiber-deg", "X")],
        flags: &["--csv"],
        about: "mistuned onset against the alternate pattern's ε (δ_j = ±ε, ε = 0, E/N, …, E; docs/method/mistuning.md)",
    },
    Command {
        name: "mode-shapes",
        options: &[opt("fiber-deg", "X"), opt("rpm", "R"), opt("count", "N")],
        flags: &["--csv", "--svg"],
        about: "lead, flap, torsion, elongation along the span (paper Fig. 14)",
    },
    Command {
        name: "tailoring",
        options: &[req("from", "A"), req("to", "B"), req("step", "S")],
        flags: &["--verify-damping", "--csv", "--damping-csv", "--svg"],
        about: "flutter-onset Mach over fibre sweep and σ (the map), and the structural damping each angle needs (estimated; verified)",
    },
    Command {
        name: "optimise",
        options: &[
            opt("from", "A"),
            opt("to", "B"),
            opt("step", "S"),
            opt("resolution", "R"),
            opt("margin", "F"),
            opt("orders", "1,2,3,4"),
            opt("rpm", "N"),
            opt("min-flap-hz", "F1"),
        ],
        flags: &["--csv"],
        about: "the fibre sweep with the latest onset at the margin damping whose frequencies at N rpm (default the line's top) clear the engine orders by F (0.1)",
    },
    Command {
        name: "paper",
        options: &[],
        flags: &["--markdown", "--csv"],
        about: "onset at Λ_F = 0…60° for each pitch model × air (docs/validation.md)",
    },
    Command {
        name: "bench",
        options: &[opt("repeat", "N"), opt("fiber-deg", "X")],
        flags: &[],
        about: "time the set-up, the approximants, solves, the map, the CLI",
    },
    Command { name: "presets", options: &[], flags: &[], about: "list the shipped presets" },
    Command { name: "case", options: &[], flags: &[], about: "print the case as JSON" },
];

/// The command named `name`.
pub fn find(name: &str) -> Option<&'static Command> {
    COMMANDS.iter().find(|c| c.name == name)
}

/// Every flag of every command, and `--help` (the parser reads no value after these).
pub fn all_flags() -> Vec<&'static str> {
    let mut out: Vec<&str> = COMMANDS.iter().flat_map(|c| c.flags.iter().copied()).collect();
    out.push("--help");
    out.sort_unstable();
    out.dedup();
    out
}

impl Command {
    /// The command's options and flags as the usage text shows them.
    pub fn synopsis(&self) -> String {
        let options = self.options.iter().map(|o| {
            let text = format!("--{} {}", o.name, o.value);
            if o.required {
                text
            } else {
                format!("[{text}]")
            }
        });
        let flags = self.flags.iter().map(|f| format!("[{f}]"));
        options.chain(flags).collect::<Vec<_>>().join(" ")
    }
}

/// The usage text (`propflutter --help`).
pub fn usage() -> String {
    let mut out = String::from(
        "propflutter — aeroelastic tailoring calculator for composite propfan blades\n\n\
         USAGE: propflutter <COMMAND> [--case FILE | --preset NAME] [OPTIONS]\n\nCOMMANDS\n",
    );
    for c in COMMANDS {
        out.push_str(&format!("  {:<16} {}\n  {:<16} {}\n", c.name, c.synopsis(), "", c.about));
    }
    out.push_str(
        "\nPresets: sr3 (default), uniform-beam, goland, sr3-laminate (the SR-3 stand-in as a [45/-45/0/0]s laminate).\n\
         Angles in degrees, rotor speed in rpm. Output: JSON on stdout; --csv for the figure's table (the page's CSV, `#`\n\
         lines first), --svg for the figure as the page draws it. Errors on stderr, exit status 1.",
    );
    out
}
