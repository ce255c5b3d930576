//! What the flutter plots draw, as tables (the page's CSV buttons): the numbers of each figure in
//! the display units.

use super::roots::{pick, unstable, Quantity};
use super::Units;
use crate::flutter::FlutterSolution as Solution;

/// What a plot draws, as a table: column names and rows (numbers, texts, flags).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<serde_json::Value>>,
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
