//! [`TomlPath`]: a field of the configuration file named as a sweep names it,
//! `sim.hand.friction[1]`: table keys joined by dots, array elements by their index.
//!
//! The path is resolved in the configuration's TOML tree, not in Rust types, so any field
//! the configuration gains is addressable at once; whether a value fits is decided by
//! deserialising the patched tree into the real configuration.

use std::fmt;

use toml::{Table, Value};

/// One step of a path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index, from 0.
    Index(usize),
}

/// A dotted path with array indices, e.g. `sim.hand.placement_offset_m[2][0]`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TomlPath(Vec<Segment>);

impl TomlPath {
    /// Parses `text`; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if key.is_empty() || !key.chars().all(bare) {
                return Err(format!(
                    "`{text}` is not a field path (keys of letters, digits, _ and -, joined \
                     by dots, each optionally followed by [index])"
                ));
            }
            segments.push(Segment::Key(key.to_owned()));
            while !rest.is_empty() {
                let index = rest
                    .strip_prefix('[')
                    .and_then(|r| r.split_once(']'))
                    .and_then(|(n, r)| n.parse::<usize>().ok().map(|n| (n, r)));
                let Some((n, r)) = index else {
                    return Err(format!(
                        "`{text}` is not a field path (an index is [0], [1], ...)"
                    ));
                };
                segments.push(Segment::Index(n));
                rest = r;
            }
        }
        Ok(Self(segments))
    }

    /// The same path with `[index]` appended.
    pub fn index(&self, index: usize) -> Self {
        let mut segments = self.0.clone();
        segments.push(Segment::Index(index));
        Self(segments)
    }

    /// The value at the path, if there is one.
    pub fn get<'a>(&self, tree: &'a Table) -> Option<&'a Value> {
        let (first, rest) = self.split_first()?;
        let mut at = tree.get(first)?;
        for segment in rest {
            at = match (segment, at) {
                (Segment::Key(k), Value::Table(t)) => t.get(k)?,
                (Segment::Index(i), Value::Array(a)) => a.get(*i)?,
                _ => return None,
            };
        }
        Some(at)
    }

    /// Sets the value at the path in `tree`, a partial configuration whose missing fields
    /// take their defaults: a missing field on the way is copied from `reference` (the same
    /// configuration in full) where it has it, or made an empty table (an optional table
    /// such as `sim.hand.tendons`); an index must name an element that exists. A value
    /// that is not an array, set on an array, sets each of its elements (`friction = 0.4`
    /// for every finger). Setting a table's `kind` to another kind drops the table's other
    /// fields, which belonged to the old kind.
    pub fn set(&self, tree: &mut Table, reference: &Table, value: Value) -> Result<(), String> {
        let Some((first, rest)) = self.split_first() else {
            return Err("the empty path".into());
        };
        let missing = |upto: usize| {
            TomlPath(self.0[..=upto].to_vec())
                .get(reference)
                .cloned()
                .unwrap_or_else(|| Value::Table(Table::new()))
        };
        let mut at = tree.entry(first.to_owned()).or_insert_with(|| missing(0));
        for (i, segment) in rest.iter().enumerate() {
            let so_far = TomlPath(self.0[..=i].to_vec());
            at = match (segment, at) {
                (Segment::Key(k), Value::Table(t)) => {
                    if k == "kind" && t.get(k).is_some_and(|old| *old != value) {
                        t.retain(|key, _| key == "kind");
                    }
                    t.entry(k.clone()).or_insert_with(|| missing(i + 1))
                }
                (Segment::Index(n), Value::Array(a)) => {
                    let len = a.len();
                    a.get_mut(*n).ok_or_else(|| {
                        format!("{so_far} has {len} elements, so there is no [{n}]")
                    })?
                }
                (Segment::Key(k), other) => {
                    return Err(format!(
                        "{so_far} is {}, not a table with a field {k}",
                        kind(other)
                    ));
                }
                (Segment::Index(n), other) => {
                    return Err(format!(
                        "{so_far} is {}, not an array to take [{n}] of",
                        kind(other)
                    ));
                }
            };
        }
        match at {
            Value::Array(elements) if !value.is_array() => {
                elements.iter_mut().for_each(|e| *e = value.clone());
            }
            _ => *at = value,
        }
        Ok(())
    }

    /// Removes the value at the path (an optional table switched off); nothing to remove is
    /// not an error.
    pub fn remove(&self, tree: &mut Table) -> Result<(), String> {
        let Some((Segment::Key(last), parent)) = self.0.split_last() else {
            return Err(format!("{self}: only a table's field can be switched off"));
        };
        let parent = TomlPath(parent.to_vec());
        let table = if parent.0.is_empty() {
            Some(tree)
        } else {
            parent.get_mut(tree).and_then(Value::as_table_mut)
        };
        if let Some(table) = table {
            table.remove(last);
        }
        Ok(())
    }

    fn get_mut<'a>(&self, tree: &'a mut Table) -> Option<&'a mut Value> {
        let (first, rest) = self.split_first()?;
        let mut at = tree.get_mut(first)?;
        for segment in rest {
            at = match (segment, at) {
                (Segment::Key(k), Value::Table(t)) => t.get_mut(k)?,
                (Segment::Index(i), Value::Array(a)) => a.get_mut(*i)?,
                _ => return None,
            };
        }
        Some(at)
    }

    fn split_first(&self) -> Option<(&str, &[Segment])> {
        match self.0.split_first()? {
            (Segment::Key(k), rest) => Some((k, rest)),
            (Segment::Index(_), _) => None,
        }
    }
}

fn kind(value: &Value) -> &'static str {
    match value {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

impl fmt::Display for TomlPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, segment) in self.0.iter().enumerate() {
            match segment {
                Segment::Key(k) if i == 0 => f.write_str(k)?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree() -> Table {
        toml::from_str("[sim.hand]\nfriction = [0.5, 0.5, 0.5]\noffset = [[0.0, 1.0]]\n").unwrap()
    }

    #[test]
    fn a_path_reads_back_as_written() {
        for text in [
            "sim.hand.friction[1]",
            "a",
            "sim.hand.offset[0][1]",
            "x-y.z_2",
        ] {
            assert_eq!(TomlPath::parse(text).unwrap().to_string(), text);
        }
        for bad in ["", "a..b", "a[", "a[x]", "a[1", "[0]", "a.b c", "a[-1]"] {
            assert!(TomlPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn set_reaches_array_elements_and_fills_what_the_partial_tree_lacks() {
        let reference = tree();
        let mut t = Table::new();
        let p = TomlPath::parse("sim.hand.friction[1]").unwrap();
        p.set(&mut t, &reference, Value::Float(0.7)).unwrap();
        assert_eq!(p.get(&t), Some(&Value::Float(0.7)));
        // The rest of the array came from the reference.
        assert_eq!(
            TomlPath::parse("sim.hand.friction[0]").unwrap().get(&t),
            Some(&Value::Float(0.5))
        );
        let nested = TomlPath::parse("sim.hand.offset[0][1]").unwrap();
        nested.set(&mut t, &reference, Value::Float(2.0)).unwrap();
        assert_eq!(nested.get(&t), Some(&Value::Float(2.0)));
        let new = TomlPath::parse("sim.hand.tendons.servo_period_s").unwrap();
        new.set(&mut t, &reference, Value::Float(0.01)).unwrap();
        assert!(t["sim"]["hand"]["tendons"].is_table());
        TomlPath::parse("sim.hand.tendons")
            .unwrap()
            .remove(&mut t)
            .unwrap();
        assert_eq!(new.get(&t), None);
        // One value on an array sets every element.
        let all = TomlPath::parse("sim.hand.friction").unwrap();
        all.set(&mut t, &reference, Value::Float(0.4)).unwrap();
        assert_eq!(
            t["sim"]["hand"]["friction"],
            Value::try_from([0.4; 3]).unwrap()
        );
    }

    #[test]
    fn another_kind_drops_the_old_kinds_fields() {
        let reference: Table =
            toml::from_str("[bar.shape]\nkind = \"hexagon\"\nacross_flats_m = 0.04\n").unwrap();
        let mut t = reference.clone();
        let kind = TomlPath::parse("bar.shape.kind").unwrap();
        kind.set(&mut t, &reference, Value::String("hexagon".into()))
            .unwrap();
        assert_eq!(t, reference);
        kind.set(&mut t, &reference, Value::String("triangle".into()))
            .unwrap();
        assert_eq!(t["bar"]["shape"].as_table().unwrap().len(), 1);
    }

    #[test]
    fn set_says_why_a_path_does_not_fit() {
        let mut t = tree();
        let e = TomlPath::parse("sim.hand.friction[3]")
            .unwrap()
            .set(&mut t, &tree(), Value::Float(0.1))
            .unwrap_err();
        assert_eq!(e, "sim.hand.friction has 3 elements, so there is no [3]");
        let e = TomlPath::parse("sim.hand.friction.x")
            .unwrap()
            .set(&mut t, &tree(), Value::Float(0.1))
            .unwrap_err();
        assert_eq!(
            e,
            "sim.hand.friction is an array, not a table with a field x"
        );
        let e = TomlPath::parse("sim[0]")
            .unwrap()
            .set(&mut t, &tree(), Value::Float(0.1))
            .unwrap_err();
        assert!(e.contains("not an array"), "{e}");
    }
}
