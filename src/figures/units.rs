//! Display units of every plot and read-out (rotor speed, frequency, damping): conversion of the
//! core's results and the unit texts, nothing more. The page passes them with each drawing call.

use crate::flutter::Root;

/// How damping is shown (conversion of the p-k root p = λ + iω only).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Damping {
    /// Re p [1/s]; positive: unstable.
    #[default]
    ReP,
    /// The damping ratio ζ = −Re p/|p| [–]; negative: unstable.
    Ratio,
    /// The structural-damping style g = 2 Re p/|p| [–] of NASTRAN's V-g plots: positive, unstable,
    /// so flutter is an upward crossing of zero.
    G,
}

/// Display units of every plot and read-out (rotor speed, frequency, damping), passed by the page
/// with each drawing call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Units {
    pub rotor_rad_s: bool,
    pub frequency_rad_s: bool,
    pub damping: Damping,
}

/// The unit texts of one `Units` setting, for the plots and for the page's captions and inputs.
#[derive(Debug, Clone, serde::Serialize)]
pub struct UnitLabels {
    /// "rpm" or "rad/s".
    pub rotor: &'static str,
    /// Rotor-speed axis title.
    pub rotor_axis: &'static str,
    /// Short symbol with unit for read-outs: "rpm" or "Ω [rad/s]".
    pub rotor_symbol: &'static str,
    /// "Hz" or "rad/s".
    pub frequency: &'static str,
    /// Frequency axis title.
    pub frequency_axis: &'static str,
    /// Short symbol with unit for read-outs: "f [Hz]" or "ω [rad/s]".
    pub frequency_symbol: &'static str,
    /// The frequency of a p-k root in these units: "Im p/2π [Hz]" or "Im p [rad/s]".
    pub frequency_of_root: &'static str,
    /// Engine-order lines in these units: "f = n·rpm/60", …
    pub engine_order: &'static str,
    /// Damping axis title.
    pub damping_axis: &'static str,
    /// Short symbol with unit for read-outs.
    pub damping_symbol: &'static str,
    /// The damping quantity with its formula, unit and unstable sign, for captions.
    pub damping_caption: &'static str,
    /// Which sign is unstable, for captions and the plots' note.
    pub damping_unstable: &'static str,
}

impl Units {
    /// Rotor speed `rpm` in the display unit.
    pub fn rotor(&self, rpm: f64) -> f64 {
        if self.rotor_rad_s {
            crate::units::rpm_to_rad_s(rpm)
        } else {
            rpm
        }
    }
    /// A rotor speed in the display unit back to rpm.
    pub fn rotor_to_rpm(&self, v: f64) -> f64 {
        if self.rotor_rad_s {
            crate::units::rad_s_to_rpm(v)
        } else {
            v
        }
    }
    /// Frequency `hz` in the display unit.
    pub fn frequency(&self, hz: f64) -> f64 {
        if self.frequency_rad_s {
            crate::units::hz_to_rad_s(hz)
        } else {
            hz
        }
    }
    /// A rotor speed with its unit, for titles and read-outs ("8754 rpm", "916.7 rad/s").
    pub fn rotor_text(&self, rpm: f64) -> String {
        if self.rotor_rad_s {
            format!("{:.1} rad/s", self.rotor(rpm))
        } else {
            format!("{rpm:.0} rpm")
        }
    }
    /// A frequency with its unit ("123.4 Hz", "775 rad/s").
    pub fn frequency_text(&self, hz: f64) -> String {
        if self.frequency_rad_s {
            format!("{:.0} rad/s", self.frequency(hz))
        } else {
            format!("{hz:.1} Hz")
        }
    }
    pub(crate) fn frequency_desc(&self) -> &'static str {
        self.labels().frequency_axis
    }
    /// CSV column names of the quantities in these units.
    pub fn rotor_column(&self) -> &'static str {
        if self.rotor_rad_s {
            "rotor_speed_rad_s"
        } else {
            "rotor_speed_rpm"
        }
    }
    pub fn frequency_column(&self) -> &'static str {
        if self.frequency_rad_s {
            "frequency_rad_s"
        } else {
            "frequency_hz"
        }
    }
    pub fn damping_column(&self) -> &'static str {
        match self.damping {
            Damping::ReP => "re_p_per_s",
            Damping::Ratio => "damping_ratio_zeta",
            Damping::G => "damping_g",
        }
    }
    /// The damping of root p = [Re, Im] in the display convention (NaN for p = 0, where a ratio
    /// has no meaning); g = 2 Re p/|p| = −2ζ.
    pub fn damping_of(&self, p: [f64; 2]) -> f64 {
        let z = num_complex::Complex64::new(p[0], p[1]);
        match self.damping {
            Damping::ReP => p[0],
            _ if z.norm() == 0.0 => f64::NAN,
            Damping::Ratio => crate::units::damping_ratio(z),
            Damping::G => -2.0 * crate::units::damping_ratio(z),
        }
    }
    pub(crate) fn damping(&self, r: &Root) -> f64 {
        self.damping_of(r.p)
    }
    pub(crate) fn damping_desc(&self) -> &'static str {
        self.labels().damping_axis
    }
    pub fn labels(&self) -> UnitLabels {
        let (rotor, rotor_axis, rotor_symbol) =
            if self.rotor_rad_s { ("rad/s", "Rotor speed Ω [rad/s]", "Ω [rad/s]") } else { ("rpm", "Rotor speed [rpm]", "rpm") };
        let (frequency, frequency_axis, frequency_symbol, frequency_of_root) = if self.frequency_rad_s {
            ("rad/s", "Frequency ω [rad/s]", "ω [rad/s]", "Im p [rad/s]")
        } else {
            ("Hz", "Frequency [Hz]", "f [Hz]", "Im p/2π [Hz]")
        };
        let engine_order = match (self.frequency_rad_s, self.rotor_rad_s) {
            (false, false) => "f = n·rpm/60",
            (false, true) => "f = n·Ω/2π",
            (true, false) => "ω = n·rpm·π/30",
            (true, true) => "ω = n·Ω",
        };
        let (damping_axis, damping_symbol, damping_caption, damping_unstable) = match self.damping {
            Damping::ReP => ("Damping Re p [1/s]", "Re p [1/s]", "Damping Re p [1/s] (Re p > 0: unstable)", "Re p > 0: unstable"),
            Damping::Ratio => {
                ("Damping ratio ζ = −Re p/|p| [–]", "ζ", "Damping ratio ζ = −Re p/|p| [–] (ζ < 0: unstable)", "ζ < 0: unstable")
            }
            Damping::G => (
                "Damping g = 2 Re p/|p| [–]",
                "g",
                "Damping g = 2 Re p/|p| [–] (NASTRAN V-g convention: g > 0: unstable, flutter is an upward crossing of zero)",
                "g > 0: unstable",
            ),
        };
        UnitLabels {
            rotor,
            rotor_axis,
            rotor_symbol,
            frequency,
            frequency_axis,
            frequency_symbol,
            frequency_of_root,
            engine_order,
            damping_axis,
            damping_symbol,
            damping_caption,
            damping_unstable,
        }
    }
}
