//! Parsing a case from JSON, with errors that name the offending key (`blade.stations[3].chord`)
//! or the line and column of a syntax error.

use super::schema::Case;
use crate::error::{Error, Result};

impl Case {
    /// Parse and validate a case from JSON text. Errors name the offending key.
    pub fn from_json(text: &str) -> Result<Case> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let case: Case = serde_path_to_error::deserialize(de).map_err(|e| {
            use serde_json::error::Category;
            if matches!(e.inner().classify(), Category::Syntax | Category::Eof) {
                return syntax_error(text, e.inner());
            }
            let path = e.path().to_string();
            let message = e.into_inner().to_string();
            let field = if path == "." { "case".to_string() } else { path };
            let field = if field == "operating" { locate_in_operating(text, &message).unwrap_or(field) } else { field };
            Error::input(field, plain_types(&message))
        })?;
        case.validate()?;
        Ok(case)
    }
}

/// A JSON syntax error, at the place a reader would fix it: the parser notices a missing comma at
/// the next token, so "expected `,`" points just after the previous value instead.
fn syntax_error(text: &str, e: &serde_json::Error) -> Error {
    let (mut line, mut column) = (e.line(), e.column());
    let message = e.to_string();
    let what = message.split(" at line ").next().unwrap_or(&message).to_string();
    if what.starts_with("expected `,`") {
        let offset: usize = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum::<usize>() + column.saturating_sub(1);
        let before = text[..offset.min(text.len())].trim_end();
        line = before.matches('\n').count() + 1;
        column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    }
    Error::input("case", format!("JSON syntax: {what} at line {line} column {column}"))
}

/// serde's messages name Rust types ("invalid type: string \"eight\", expected usize"): said in
/// the words of the case file instead.
fn plain_types(message: &str) -> String {
    let mut out = message.to_string();
    for (rust, plain) in [
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected i32", "expected a whole number"),
        ("expected i64", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
    ] {
        out = out.replace(rust, plain);
    }
    out
}

/// The key inside `operating` that a serde error names only by its message: `operating` is an
/// internally tagged enum, which serde parses from a buffer that loses the path below it.
fn locate_in_operating(text: &str, message: &str) -> Option<String> {
    let root: serde_json::Value = serde_json::from_str(text).ok()?;
    let operating = root.get("operating")?.as_object()?;
    let quoted = |prefix: &str| message.strip_prefix(prefix).and_then(|rest| rest.split('`').next()).map(str::to_string);
    let mut keys: Vec<(String, &serde_json::Value)> = Vec::new();
    for (k, v) in operating {
        keys.push((format!("operating.{k}"), v));
        if let Some(inner) = v.as_object() {
            keys.extend(inner.iter().map(|(ik, iv)| (format!("operating.{k}.{ik}"), iv)));
        }
    }
    if let Some(name) = quoted("unknown field `") {
        return keys.iter().find(|(path, _)| path.rsplit('.').next() == Some(name.as_str())).map(|(p, _)| p.clone());
    }
    if let Some(name) = quoted("missing field `") {
        let nested = ["total_pressure_pa", "total_temperature_k"].contains(&name.as_str()) && operating.contains_key("wind_tunnel");
        return Some(if nested { format!("operating.wind_tunnel.{name}") } else { format!("operating.{name}") });
    }
    // "invalid type: string \"fast\", expected f64": the one key whose value has that JSON type.
    let kind = message.strip_prefix("invalid type: ")?.split([' ', ',']).next()?;
    let of_kind = |v: &serde_json::Value| match kind {
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "map" => v.is_object(),
        "sequence" => v.is_array(),
        "integer" | "floating" => v.is_number(),
        _ => false,
    };
    let candidates: Vec<&String> = keys.iter().filter(|(p, v)| p != "operating.kind" && of_kind(v)).map(|(p, _)| p).collect();
    (candidates.len() == 1).then(|| candidates[0].clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_key_is_named() {
        let mut v: serde_json::Value = serde_json::from_str(include_str!("../../presets/sr3.json")).unwrap();
        v["blade"]["stations"][3]["chord"] = serde_json::json!("wide");
        let err = Case::from_json(&v.to_string()).unwrap_err();
        match err {
            Error::Input { field, .. } => assert_eq!(field, "blade.stations[3].chord"),
            e => panic!("{e}"),
        }
        let mut w: serde_json::Value = serde_json::from_str(include_str!("../../presets/sr3.json")).unwrap();
        w["operating"]["mach_max"] = serde_json::json!("fast");
        match Case::from_json(&w.to_string()).unwrap_err() {
            Error::Input { field, .. } => assert_eq!(field, "operating.mach_max"),
            e => panic!("{e}"),
        }
        // In the case file's words, not Rust's types.
        let mut b = v.clone();
        b["blade"]["stations"][3]["chord"] = serde_json::json!(0.05);
        b["blade"]["blades"] = serde_json::json!("eight");
        match Case::from_json(&b.to_string()).unwrap_err() {
            Error::Input { field, message } => assert!(
                field == "blade.blades" && message.starts_with("invalid type: string \"eight\", expected a whole number ≥ 0 at line 1"),
                "{field}: {message}"
            ),
            e => panic!("{e}"),
        }
        w["operating"]["mach_max"] = serde_json::json!(0.8);
        w["operating"]["machmax"] = serde_json::json!(0.8);
        match Case::from_json(&w.to_string()).unwrap_err() {
            Error::Input { field, .. } => assert_eq!(field, "operating.machmax"),
            e => panic!("{e}"),
        }
        // A missing comma is reported where it is missing, not at the next key.
        let text = include_str!("../../presets/sr3.json").replacen("\"blades\": 8,", "\"blades\": 8", 1);
        match Case::from_json(&text).unwrap_err() {
            Error::Input { field, message } => {
                assert_eq!(field, "case");
                let line = text.lines().position(|l| l.contains("\"blades\": 8")).unwrap() + 1;
                let column = text.lines().nth(line - 1).unwrap().len() + 1;
                assert!(message.contains(&format!("at line {line} column {column}")), "{message}");
            }
            e => panic!("{e}"),
        }
        v["blade"]["stations"][3]["chord"] = serde_json::json!(-1.0);
        match Case::from_json(&v.to_string()).unwrap_err() {
            Error::Input { field, .. } => assert_eq!(field, "blade.stations[3].chord"),
            e => panic!("{e}"),
        }
    }
}
