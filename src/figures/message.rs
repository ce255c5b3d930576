//! A plot that does not apply: its title and an explanation, wrapped to the sheet's width.

use super::{de, font, px, Sheet, INK, MUTED, R};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The title at the top and `text` wrapped into centred lines in the middle.
pub fn message<DB: DrawingBackend>(sheet: &Sheet<DB>, title: &str, text: &str) -> R<()> {
    let (root, s) = (&sheet.root, sheet.s);
    sheet.note(title);
    sheet.note(text);
    let (w, h) = root.dim_in_pixel();
    root.draw(&Text::new(title.to_string(), (w as i32 / 2, px(14.0, s)), font(16.0, s, &INK).pos(Pos::new(HPos::Center, VPos::Top))))
        .map_err(de)?;
    let per_line = ((w as f64 / s - 40.0) / 7.5).max(20.0) as usize;
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > per_line {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    let lh = px(20.0, s);
    let y0 = h as i32 / 2 - lh * lines.len() as i32 / 2;
    for (i, l) in lines.into_iter().enumerate() {
        let style = font(14.0, s, &MUTED).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(l, (w as i32 / 2, y0 + lh * i as i32), style)).map_err(de)?;
    }
    Ok(())
}
