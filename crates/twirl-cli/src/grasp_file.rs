//! The grasp file of `twirl statics --grasp FILE`: TOML, SI units.
//!
//! ```toml
//! [[contact]]               # finger 1, then finger 2, then finger 3
//! position = [0.0, 0.025]   # m
//! normal = [0.0, -1.0]      # unit inward normal of the object's surface
//! mu = 0.4
//! # ... two more [[contact]] tables
//! [load]
//! f1r = 2.0                 # N, finger 1's force along the line toward finger 2
//! f3 = [0.2, -0.8]          # N, finger 3's force on the object
//! ```
//!
//! Errors name the field as `contact[i].key` with `i` the finger number (1
//! to 3, the order of the `[[contact]]` tables) or `load.key`, then its value.

use nalgebra::Vector2;
use toml::{Table, Value};
use twirl_core::statics::{Contact, GraspLoad, StaticsError, solve_grasp};

/// A grasp read from a file: contacts in the order finger 1, 2, 3, and the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspFile {
    /// The three contacts.
    pub contacts: [Contact; 3],
    /// F1r and F3.
    pub load: GraspLoad,
}

/// Parses and validates a grasp file's text. The error is one line,
/// `field = value: reason`.
pub fn parse(text: &str) -> Result<GraspFile, String> {
    let table: Table = text
        .parse()
        .map_err(|e: toml::de::Error| syntax_error(text, &e))?;
    only_keys(&table, "", &["contact", "load"])?;
    let contacts = match table.get("contact") {
        None => {
            return Err("contact: missing: need three [[contact]] tables (fingers 1, 2, 3)".into());
        }
        Some(Value::Array(entries)) if entries.len() == 3 => {
            let mut made = Vec::with_capacity(3);
            for (i, entry) in entries.iter().enumerate() {
                made.push(contact(entry, &format!("contact[{}]", i + 1))?);
            }
            <[Contact; 3]>::try_from(made).map_err(|_| "contact: need exactly three".to_string())?
        }
        Some(Value::Array(entries)) => {
            return Err(format!(
                "contact: {} [[contact]] tables: need exactly three (fingers 1, 2, 3)",
                entries.len()
            ));
        }
        Some(other) => {
            return Err(format!(
                "contact = {}: need three [[contact]] tables",
                shown(other)
            ));
        }
    };
    let load = match table.get("load") {
        None => return Err("load: missing: need a [load] table with f1r and f3".into()),
        Some(Value::Table(load)) => {
            only_keys(load, "load.", &["f1r", "f3"])?;
            GraspLoad {
                f1r: number(load, "load.", "f1r")?,
                f3: pair(load, "load.", "f3")?,
            }
        }
        Some(other) => return Err(format!("load = {}: need a [load] table", shown(other))),
    };
    load.validate().map_err(|e| format!("load.{e}"))?;
    // What is left to refuse depends on the geometry and the load together.
    match solve_grasp(&contacts, &load) {
        Err(e @ StaticsError::FingersCoincide { .. }) => {
            let p = contacts[0].position();
            Err(format!("contact[1].position = [{}, {}]: {e}", p.x, p.y))
        }
        Err(e) => Err(format!("load: {e}")),
        Ok(_) => Ok(GraspFile { contacts, load }),
    }
}

/// One `[[contact]]` table.
fn contact(entry: &Value, path: &str) -> Result<Contact, String> {
    let Value::Table(t) = entry else {
        return Err(format!("{path} = {}: need a table", shown(entry)));
    };
    let prefix = format!("{path}.");
    only_keys(t, &prefix, &["position", "normal", "mu"])?;
    let position = pair(t, &prefix, "position")?;
    let normal = pair(t, &prefix, "normal")?;
    let mu = number(t, &prefix, "mu")?;
    Contact::new(position, normal, mu).map_err(|e| format!("{prefix}{e}"))
}

/// Refuses keys other than `allowed`: a misspelt key would otherwise be ignored.
fn only_keys(t: &Table, prefix: &str, allowed: &[&str]) -> Result<(), String> {
    match t.iter().find(|(k, _)| !allowed.contains(&k.as_str())) {
        Some((k, v)) => Err(format!(
            "{prefix}{k} = {}: unknown key (expected {})",
            shown(v),
            allowed.join(", ")
        )),
        None => Ok(()),
    }
}

/// A required number.
fn number(t: &Table, prefix: &str, key: &str) -> Result<f32, String> {
    let v = t
        .get(key)
        .ok_or_else(|| format!("{prefix}{key}: missing"))?;
    to_f32(v)
        .ok_or_else(|| format!("{prefix}{key} = {}: need a number", shown(v)))?
        .map_err(|reason| format!("{prefix}{key} = {}: {reason}", shown(v)))
}

/// A required array of two numbers.
fn pair(t: &Table, prefix: &str, key: &str) -> Result<Vector2<f32>, String> {
    let v = t
        .get(key)
        .ok_or_else(|| format!("{prefix}{key}: missing"))?;
    let bad = || format!("{prefix}{key} = {}: need an array of two numbers", shown(v));
    let Value::Array(items) = v else {
        return Err(bad());
    };
    let [x, y] = items.as_slice() else {
        return Err(bad());
    };
    let x = to_f32(x).ok_or_else(bad)?;
    let y = to_f32(y).ok_or_else(bad)?;
    match (x, y) {
        (Ok(x), Ok(y)) => Ok(Vector2::new(x, y)),
        (Err(reason), _) | (_, Err(reason)) => {
            Err(format!("{prefix}{key} = {}: {reason}", shown(v)))
        }
    }
}

/// A TOML number as f32: `None` if not a number, `Some(Err)` if out of f32's range.
fn to_f32(v: &Value) -> Option<Result<f32, &'static str>> {
    let wide = match v {
        Value::Float(f) => *f,
        Value::Integer(i) => *i as f64,
        _ => return None,
    };
    let narrow = wide as f32;
    Some(if wide.is_finite() && !narrow.is_finite() {
        Err("too large for f32")
    } else {
        Ok(narrow)
    })
}

/// A value as TOML, on one line; numbers short (1e300, not 300 digits).
fn shown(v: &Value) -> String {
    match v {
        // Debug keeps "2.0" a float and writes 1e300 short.
        Value::Float(f) => format!("{f:?}"),
        Value::Array(items) => {
            let items: Vec<String> = items.iter().map(shown).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string().replace(['\n', '\r'], " "),
    }
}

/// A TOML syntax error as `line L, column C: message`.
fn syntax_error(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().replace(['\n', '\r'], " ");
    match e.span() {
        Some(span) => {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("invalid TOML at line {line}, column {column}: {message}")
        }
        None => format!("invalid TOML: {message}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = include_str!("../../../examples/grasp.toml");

    #[test]
    fn reads_the_example() {
        let g = parse(EXAMPLE).unwrap();
        assert_eq!(g.load.f1r, 2.0);
        assert_eq!(g.contacts[2].position(), Vector2::new(0.03, 0.025));
    }

    #[test]
    fn integers_are_numbers() {
        let text = EXAMPLE.replace("f1r = 2.0", "f1r = 2");
        assert_eq!(parse(&text).unwrap().load.f1r, 2.0);
    }

    /// The example with its second contact's `mu` line replaced.
    fn second_mu(text: &str, with: &str) -> String {
        let at = text
            .match_indices("mu = 0.4")
            .nth(1)
            .map(|(i, _)| i)
            .unwrap();
        format!("{}{with}{}", &text[..at], &text[at + "mu = 0.4".len()..])
    }

    #[test]
    fn messages_name_field_and_value() {
        let cases = [
            (
                second_mu(EXAMPLE, "mu = -0.1"),
                "contact[2].mu = -0.1: friction coefficient must be >= 0",
            ),
            (EXAMPLE.replace("f1r = 2.0", "f1r = 0.0"), "load.f1r = 0: "),
            (
                EXAMPLE.replace("f1r = 2.0", "f1r = \"two\""),
                "load.f1r = \"two\": need a number",
            ),
            (
                EXAMPLE.replace("f1r = 2.0", "f1r = 1e300"),
                "load.f1r = 1e300: too large for f32",
            ),
            (
                EXAMPLE.replace("f1r = 2.0", "f1 = 2.0"),
                "load.f1 = 2.0: unknown key",
            ),
            (
                EXAMPLE.replace("f3 = [0.2, -0.8]", "f3 = [0.2]"),
                "load.f3 = [0.2]: need an array of two numbers",
            ),
            (EXAMPLE.replace("[load]", "[lode]"), "lode = "),
        ];
        for (text, start) in cases {
            let e = parse(&text).unwrap_err();
            assert!(e.starts_with(start), "{e:?} should start with {start:?}");
            assert!(!e.contains('\n'));
        }
    }

    proptest::proptest! {
        /// Any text, or the example with any one character changed: a grasp or
        /// a one-line error, never a panic.
        #[test]
        fn never_panics(text in ".{0,200}", at in 0usize..2000, c: char) {
            for candidate in [text.clone(), {
                let mut chars: Vec<char> = EXAMPLE.chars().collect();
                let i = at % chars.len();
                chars[i] = c;
                chars.into_iter().collect()
            }] {
                if let Err(e) = parse(&candidate) {
                    proptest::prop_assert!(!e.contains('\n') && !e.is_empty());
                }
            }
        }
    }
}
