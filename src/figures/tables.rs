//! What the figures draw, as tables in the display units, and their CSV text: the page's CSV
//! buttons and the CLI's `--csv` write the same tables through [`Table::to_csv`].

use super::roots::{pick, unstable, Quantity};
use super::Units;
use crate::flutter::FlutterSolution as Solution;

/// What a plot draws, as a table: column names and rows (numbers, texts, flags).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<serde_json::Value>>,
}

impl Table {
    /// The CSV text: a `# ` line per entry of `meta` (settings, units), the header row, one line per
    /// row, and a final newline. Cells as [`csv_cell`].
    pub fn to_csv(&self, meta: &[String]) -> String {
        csv_text(meta, &self.columns, &self.rows)
    }
}

/// CSV text of `columns` and `rows` under `#` lines `meta` ([`Table::to_csv`]).
pub fn csv_text(meta: &[String], columns: &[String], rows: &[Vec<serde_json::Value>]) -> String {
    let mut out = String::new();
    for line in meta {
        out.push_str("# ");
        out.push_str(line);
        out.push('\n');
    }
    let header: Vec<serde_json::Value> = columns.iter().map(|c| serde_json::Value::String(c.clone())).collect();
    let lines: Vec<String> = std::iter::once(&header).chain(rows).map(|r| r.iter().map(csv_cell).collect::<Vec<_>>().join(",")).collect();
    out.push_str(&lines.join("\n"));
    out.push('\n');
    out
}

/// One CSV cell: a number (integer or not) to 6 significant digits in the shortest form that reads back to that
/// rounded value (as ECMAScript writes `Number(v.toPrecision(6))`, so that both fronts print the
/// same text); a text quoted when it holds a quote, comma or line break; empty for null.
pub fn csv_cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::Bool(b) => b.to_string(),
        serde_json::Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), six_digits),
        serde_json::Value::String(t) if t.contains(['"', ',', '\n']) => format!("\"{}\"", t.replace('"', "\"\"")),
        serde_json::Value::String(t) => t.clone(),
        other => other.to_string(),
    }
}

/// `x` rounded to 6 significant digits as `toPrecision(6)` rounds: to nearest, an exact tie to the
/// larger magnitude (Rust's own formatting breaks ties to even).
fn round_six(x: f64) -> f64 {
    let exact = format!("{:.60e}", x.abs());
    let (mantissa, exponent) = exact.split_once('e').unwrap_or((&exact, "0"));
    let digits: Vec<u8> = mantissa.bytes().filter(u8::is_ascii_digit).collect();
    let tie = digits.get(6) == Some(&b'5') && digits[7..].iter().all(|&d| d == b'0');
    let magnitude: f64 = if tie {
        let head: u64 = digits[..6].iter().fold(0, |a, &d| a * 10 + u64::from(d - b'0'));
        format!("{}e{}", head + 1, exponent.parse::<i32>().unwrap_or(0) - 5).parse().unwrap_or(x.abs())
    } else {
        format!("{:.5e}", x.abs()).parse().unwrap_or(x.abs())
    };
    magnitude.copysign(x)
}

/// `x` rounded to 6 significant digits, written as ECMAScript's Number::toString writes it
/// (ECMA-262 §6.1.6.1.20): positional for decimal exponents −7 < e < 21, else `d.ddde±n`; empty
/// when not finite.
pub fn six_digits(x: f64) -> String {
    if !x.is_finite() {
        return String::new();
    }
    let rounded = round_six(x);
    if rounded == 0.0 {
        return "0".to_string();
    }
    // The shortest round-trip digits and the exponent of the first: "1.2345e-7" → "12345", −7.
    let e_form = format!("{:e}", rounded.abs());
    let (mantissa, exponent) = e_form.split_once('e').unwrap_or((&e_form, "0"));
    let digits: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    let (k, n) = (digits.len() as i32, exponent.parse::<i32>().unwrap_or(0) + 1);
    let sign = if rounded < 0.0 { "-" } else { "" };
    let body = if k <= n && n <= 21 {
        format!("{digits}{}", "0".repeat((n - k) as usize))
    } else if 0 < n && n <= 21 {
        format!("{}.{}", &digits[..n as usize], &digits[n as usize..])
    } else if -6 < n && n <= 0 {
        format!("0.{}{digits}", "0".repeat((-n) as usize))
    } else {
        let rest = if k > 1 { format!(".{}", &digits[1..]) } else { String::new() };
        let e = n - 1;
        format!("{}{rest}e{}{}", &digits[..1], if e < 0 { "-" } else { "+" }, e.abs())
    };
    format!("{sign}{body}")
}

fn num(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// The numbers of `flutter_vs_speed` (same σ choice, display units): one row per speed and mode
/// with the operating point (Mach, rotor speed, flight speed), the mode, the σ it is drawn at and
/// the frequency or damping.
pub fn flutter_vs_speed_table(sol: &Solution, choice: Option<usize>, q: Quantity, u: Units) -> Table {
    let rotating = sol.phases.first().is_some_and(|ph| ph.speeds.iter().any(|sp| sp.rpm > 0.0));
    let mut columns = vec!["mach".to_string()];
    if rotating {
        columns.push(u.rotor_column().to_string());
    }
    columns.extend(["speed_m_s", "mode", "label", "sigma_deg"].map(String::from));
    columns.push(
        match q {
            Quantity::Frequency => u.frequency_column(),
            Quantity::Damping => u.damping_column(),
        }
        .to_string(),
    );
    columns.push("converged".to_string());
    let mut rows = Vec::new();
    if let Some(first) = sol.phases.first() {
        for (i, sp) in first.speeds.iter().enumerate() {
            for r in 0..sol.labels.len() {
                let Some((root, sigma)) = pick(sol, choice, i, r) else { continue };
                let mut row = vec![num(sp.mach)];
                if rotating {
                    row.push(num(u.rotor(sp.rpm)));
                }
                let y = match q {
                    Quantity::Frequency => u.frequency(root.frequency_hz),
                    Quantity::Damping => u.damping(root),
                };
                row.extend([num(sp.speed_m_s), (r + 1).into(), root.label.clone().into(), num(sigma), num(y), root.converged.into()]);
                rows.push(row);
            }
        }
    }
    Table { columns, rows }
}

/// The numbers of `damping_vs_phase`: one row per σ and mode at operating point `speed_index`.
pub fn damping_vs_phase_table(sol: &Solution, speed_index: usize, u: Units) -> Table {
    let columns = ["sigma_deg", "mode", "label", u.damping_column(), "unstable", "converged"].map(String::from).to_vec();
    let mut rows = Vec::new();
    for ph in &sol.phases {
        let Some(sp) = ph.speeds.get(speed_index) else { continue };
        for (r, root) in sp.roots.iter().enumerate() {
            let d = u.damping(root);
            rows.push(vec![
                num(ph.sigma_deg),
                (r + 1).into(),
                root.label.clone().into(),
                num(d),
                unstable(root).into(),
                root.converged.into(),
            ]);
        }
    }
    Table { columns, rows }
}

/// The per-mode V-g/V-f table (NASTRAN style) of mode `r` (0-based): per σ and operating point,
/// Mach, rotor speed, flight speed, σ, the damping and the frequency in the display units.
pub fn mode_vg_table(sol: &Solution, r: usize, u: Units) -> Table {
    let rotating = sol.phases.first().is_some_and(|ph| ph.speeds.iter().any(|sp| sp.rpm > 0.0));
    let mut columns = vec!["mach".to_string()];
    if rotating {
        columns.push(u.rotor_column().to_string());
    }
    columns.extend(["speed_m_s", "sigma_deg"].map(String::from));
    columns.push(u.damping_column().to_string());
    columns.push(u.frequency_column().to_string());
    columns.push("converged".to_string());
    let mut rows = Vec::new();
    for ph in &sol.phases {
        for sp in &ph.speeds {
            let Some(root) = sp.roots.get(r) else { continue };
            let mut row = vec![num(sp.mach)];
            if rotating {
                row.push(num(u.rotor(sp.rpm)));
            }
            row.extend([
                num(sp.speed_m_s),
                num(ph.sigma_deg),
                num(u.damping(root)),
                num(u.frequency(root.frequency_hz)),
                root.converged.into(),
            ]);
            rows.push(row);
        }
    }
    Table { columns, rows }
}

/// The suffix of a frequency column in these units (`mode3_1T_hz`, `mode3_1T_rad_s`).
fn frequency_suffix(u: Units) -> &'static str {
    u.frequency_column().trim_start_matches("frequency_")
}

/// The numbers of the fibre-sweep figure in the display units: one row per fibre angle, one
/// column per tracked mode, named as the figure names it at `fiber_deg` (the slider's angle).
pub fn fiber_sweep_table(s: &crate::studies::FiberSweep, fiber_deg: f64, u: Units) -> Table {
    let mut columns = vec!["fiber_deg".to_string()];
    columns.extend(s.labels_near(fiber_deg).iter().enumerate().map(|(i, l)| format!("mode{}_{l}_{}", i + 1, frequency_suffix(u))));
    let rows = s
        .points
        .iter()
        .map(|p| std::iter::once(num(p.fiber_deg)).chain(p.frequencies_hz.iter().map(|&f| num(u.frequency(f)))).collect())
        .collect();
    Table { columns, rows }
}

/// The numbers of the Campbell diagram in the display units: one row per rotor speed, the modes
/// named as at rotor speed `rpm` (the marked one).
pub fn campbell_table(c: &crate::studies::Campbell, rpm: f64, u: Units) -> Table {
    let mut columns = vec![u.rotor_column().to_string()];
    columns.extend(c.labels_near(rpm).iter().enumerate().map(|(i, l)| format!("mode{}_{l}_{}", i + 1, frequency_suffix(u))));
    let rows = c
        .rpm
        .iter()
        .enumerate()
        .map(|(j, &r)| {
            std::iter::once(num(u.rotor(r)))
                .chain(c.frequencies_hz.iter().map(|f| num(f.get(j).map_or(f64::NAN, |&v| u.frequency(v)))))
                .collect()
        })
        .collect();
    Table { columns, rows }
}

/// The natural frequencies at rest (a fixed wing's figure instead of a Campbell diagram).
pub fn modes_table(m: &crate::studies::ModesReport, u: Units) -> Table {
    let columns = ["mode", "label", u.frequency_column()].map(String::from).to_vec();
    let rows = m.modes.iter().map(|x| vec![x.index.into(), x.label.clone().into(), num(u.frequency(x.frequency_hz))]).collect();
    Table { columns, rows }
}

/// The numbers of the mode-shape figure: one row per node radius, four columns per mode (lead,
/// flap, torsion as φ·c/2, elongation; normalised by the mode's largest translation).
pub fn mode_shapes_table(d: &crate::studies::ModeShapes) -> Table {
    let mut columns = vec!["radius_m".to_string()];
    for (i, m) in d.modes.iter().enumerate() {
        columns.extend(["lead", "flap", "torsion", "elongation"].map(|c| format!("mode{}_{}_{c}", i + 1, m.label)));
    }
    let rows = d
        .radius
        .iter()
        .enumerate()
        .map(|(j, &r)| {
            let at = |v: &[f64]| num(v.get(j).copied().unwrap_or(f64::NAN));
            std::iter::once(num(r))
                .chain(d.modes.iter().flat_map(|m| [at(&m.lead), at(&m.flap), at(&m.torsion), at(&m.elongation)]))
                .collect()
        })
        .collect();
    Table { columns, rows }
}

/// The numbers of the lift-deficiency figure: C′(k) of the isolated airfoil, real and imaginary
/// part per Mach number.
pub fn lift_deficiency_table(d: &crate::studies::LiftDeficiency) -> Table {
    let mut columns = vec!["k".to_string()];
    columns.extend(d.mach.iter().flat_map(|m| [format!("re_c_prime_M{m}"), format!("im_c_prime_M{m}")]));
    let rows =
        d.k.iter()
            .enumerate()
            .map(|(i, &k)| {
                let parts = d.c_prime.iter().flat_map(|c| c.get(i).map_or([f64::NAN; 2], |v| *v)).map(num);
                std::iter::once(num(k)).chain(parts).collect()
            })
            .collect();
    Table { columns, rows }
}

/// The numbers of the tailoring map: one row per fibre angle and σ, with the onset flight Mach
/// (empty: no onset up to the top of the line), its mode, and whether the cell is unresolved.
pub fn tailoring_map_table(rows: &[crate::flutter::TailoringRow]) -> Table {
    let columns = ["fiber_deg", "sigma_deg", "onset_mach", "onset_mode", "unresolved"].map(String::from).to_vec();
    let mut out = Vec::new();
    for r in rows {
        for (j, &s) in r.sigma_deg.iter().enumerate() {
            let onset = r.onset_mach.get(j).copied().flatten();
            let mode = r.onset_mode.get(j).copied().flatten();
            let unresolved = r.unresolved.get(j).copied().unwrap_or(false);
            out.push(vec![num(r.fiber_deg), num(s), onset.map_or(serde_json::Value::Null, num), mode.into(), u8::from(unresolved).into()]);
        }
    }
    Table { columns, rows: out }
}

/// The numbers of the required-damping figure, by fibre angle: the least damping ratio along the
/// line, the V-g estimate max(0, ζ_s − ζ_least) and the verified value where a solve verified it.
pub fn required_damping_table(rows: &[crate::flutter::TailoringRow]) -> Table {
    let columns = ["fiber_deg", "least_damping_ratio", "required_damping_estimate", "required_damping_verified"].map(String::from).to_vec();
    let mut sorted: Vec<&crate::flutter::TailoringRow> = rows.iter().collect();
    sorted.sort_by(|a, b| a.fiber_deg.total_cmp(&b.fiber_deg));
    let opt = |v: Option<f64>| v.map_or(serde_json::Value::Null, num);
    let rows = sorted
        .iter()
        .map(|r| {
            let verified = r.required_damping.as_ref().and_then(|d| d.damping_ratio);
            vec![num(r.fiber_deg), opt(r.least_damping_ratio), opt(r.required_damping_estimate), opt(verified)]
        })
        .collect();
    Table { columns, rows }
}

/// Every p-k root of a solution: per σ, operating point and mode, p = λ + iω [1/s], the frequency
/// and the damping in the display units, and whether it converged.
pub fn flutter_roots_table(sol: &Solution, u: Units) -> Table {
    let mut columns = ["sigma_deg", "mach", u.rotor_column(), "speed_m_s", "mode", "label", "re_p", "im_p"].map(String::from).to_vec();
    columns.extend([u.frequency_column(), u.damping_column(), "converged"].map(String::from));
    let mut rows = Vec::new();
    for ph in &sol.phases {
        for sp in &ph.speeds {
            for r in &sp.roots {
                rows.push(vec![
                    num(ph.sigma_deg),
                    num(sp.mach),
                    num(u.rotor(sp.rpm)),
                    num(sp.speed_m_s),
                    r.mode.into(),
                    r.label.clone().into(),
                    num(r.p[0]),
                    num(r.p[1]),
                    num(u.frequency(r.frequency_hz)),
                    num(u.damping(r)),
                    r.converged.into(),
                ]);
            }
        }
    }
    Table { columns, rows }
}

#[cfg(test)]
mod csv_tests {
    use super::*;

    /// Against the texts ECMAScript gives for `String(Number(v.toPrecision(6)))` (node 20).
    #[test]
    fn numbers_are_written_as_the_page_writes_them() {
        let cases = [
            (0.0, "0"),
            (-0.0, "0"),
            (1.0, "1"),
            (-2.5, "-2.5"),
            (8754.0, "8754"),
            (0.7059123456, "0.705912"),
            (123456789.0, "123457000"),
            (1e21, "1e+21"),
            (1.234567e22, "1.23457e+22"),
            (1e-6, "0.000001"),
            (1.5e-7, "1.5e-7"),
            (-3.14159265e-9, "-3.14159e-9"),
            (0.1 + 0.2, "0.3"),
            (999999.5, "1000000"),
            (100000.5, "100001"),
            (-100000.5, "-100001"),
            (100001.5, "100002"),
            (2.0000025, "2"),
            (999999.4, "999999"),
            (12.0000001, "12"),
        ];
        assert_eq!(csv_cell(&serde_json::json!(1234567)), "1234570");
        for (x, want) in cases {
            assert_eq!(six_digits(x), want, "{x}");
        }
        assert_eq!(six_digits(f64::NAN), "");
        assert_eq!(six_digits(f64::INFINITY), "");
    }

    #[test]
    fn cells_and_text() {
        let t = Table {
            columns: vec!["a".into(), "b,c".into()],
            rows: vec![vec![serde_json::json!(3), serde_json::json!("x\"y")], vec![serde_json::Value::Null, serde_json::json!(true)]],
        };
        assert_eq!(t.to_csv(&["units: –".into()]), "# units: –\na,\"b,c\"\n3,\"x\"\"y\"\ntrue\n".replace("\ntrue", "\n,true"));
    }
}
