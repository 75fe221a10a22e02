//! Building blocks for the channels' JSON Schemas.
//!
//! Each channel's schema is built from these pieces in the module that defines its message,
//! so a message type and its schema sit side by side. The Foxglove pieces carry the titles
//! and field names of Foxglove's well-known schemas, which is what Foxglove reads.

use serde_json::{Map, Value, json};

/// `{"type": "number"}` with a description.
pub(crate) fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

/// A non-negative integer.
pub(crate) fn count(description: &str) -> Value {
    json!({ "type": "integer", "minimum": 0, "description": description })
}

/// A boolean.
pub(crate) fn boolean(description: &str) -> Value {
    json!({ "type": "boolean", "description": description })
}

/// A string.
pub(crate) fn string(description: &str) -> Value {
    json!({ "type": "string", "description": description })
}

/// A number, or null when it does not apply.
pub(crate) fn optional_number(description: &str) -> Value {
    json!({ "type": ["number", "null"], "description": description })
}

/// An array of `items`.
pub(crate) fn array(items: Value, description: &str) -> Value {
    json!({ "type": "array", "items": items, "description": description })
}

/// An object with a title and properties.
pub(crate) fn object(title: &str, description: &str, properties: &[(&str, Value)]) -> Value {
    let properties: Map<String, Value> = properties
        .iter()
        .map(|(name, schema)| ((*name).to_owned(), schema.clone()))
        .collect();
    json!({
        "title": title,
        "description": description,
        "type": "object",
        "properties": properties,
    })
}

/// Foxglove's `time`: seconds and nanoseconds.
pub(crate) fn time(description: &str) -> Value {
    let mut t = object(
        "time",
        description,
        &[
            ("sec", count("whole seconds")),
            ("nsec", count("nanoseconds, 0 to 999999999")),
        ],
    );
    t["properties"]["nsec"]["maximum"] = json!(999_999_999);
    t
}

/// Foxglove's `duration`, used only as a zero lifetime.
pub(crate) fn duration(description: &str) -> Value {
    object(
        "duration",
        description,
        &[
            ("sec", json!({ "type": "integer" })),
            ("nsec", count("nanoseconds, 0 to 999999999")),
        ],
    )
}

/// `foxglove.Vector3`.
pub(crate) fn vector3(description: &str) -> Value {
    xyz("foxglove.Vector3", description)
}

/// `foxglove.Point3`.
pub(crate) fn point3(description: &str) -> Value {
    xyz("foxglove.Point3", description)
}

fn xyz(title: &str, description: &str) -> Value {
    object(
        title,
        description,
        &[
            ("x", number("x, m")),
            ("y", number("y, m")),
            ("z", number("z, m")),
        ],
    )
}

/// `foxglove.Quaternion`.
pub(crate) fn quaternion(description: &str) -> Value {
    object(
        "foxglove.Quaternion",
        description,
        &[
            ("x", number("x")),
            ("y", number("y")),
            ("z", number("z")),
            ("w", number("w")),
        ],
    )
}

/// `foxglove.Pose`.
pub(crate) fn pose(description: &str) -> Value {
    object(
        "foxglove.Pose",
        description,
        &[
            ("position", vector3("position, m")),
            ("orientation", quaternion("orientation")),
        ],
    )
}

/// `foxglove.Color`.
pub(crate) fn color(description: &str) -> Value {
    object(
        "foxglove.Color",
        description,
        &[
            ("r", number("red, 0 to 1")),
            ("g", number("green, 0 to 1")),
            ("b", number("blue, 0 to 1")),
            ("a", number("alpha, 0 to 1")),
        ],
    )
}

/// A `foxglove.*Primitive`: `pose` (described by `pose_description`), `fields` and the
/// `color` every primitive has.
pub(crate) fn primitive(
    title: &str,
    description: &str,
    pose_description: &str,
    fields: &[(&str, Value)],
) -> Value {
    let mut all = vec![("pose", pose(pose_description)), ("color", color("colour"))];
    all.extend(fields.iter().cloned());
    object(title, description, &all)
}

/// The root of a channel's schema: an object whose title is the schema's name.
pub(crate) fn root(name: &str, description: &str, properties: &[(&str, Value)]) -> Value {
    let mut schema = object(name, description, properties);
    if let Value::Object(map) = &mut schema {
        map.insert(
            "$schema".to_owned(),
            json!("https://json-schema.org/draft/2020-12/schema"),
        );
    }
    schema
}

#[cfg(test)]
pub(crate) mod check {
    //! A small JSON Schema checker for the subset the schemas use (type, properties, items,
    //! minimum, maximum), so tests can prove each message matches its own schema.

    use serde_json::Value;

    /// Checks `value` against `schema`; returns the path of the first mismatch.
    pub(crate) fn conforms(value: &Value, schema: &Value, path: &str) -> Result<(), String> {
        if let Some(types) = schema.get("type") {
            let allowed: Vec<&str> = match types {
                Value::String(t) => vec![t.as_str()],
                Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
                _ => return Err(format!("{path}: bad type in schema")),
            };
            let ok = allowed.iter().any(|t| match *t {
                "object" => value.is_object(),
                "array" => value.is_array(),
                "number" => value.is_number(),
                "integer" => value.is_u64() || value.is_i64(),
                "boolean" => value.is_boolean(),
                "string" => value.is_string(),
                "null" => value.is_null(),
                _ => false,
            });
            if !ok {
                return Err(format!("{path}: {value} is not {allowed:?}"));
            }
        }
        if let (Some(min), Some(v)) = (
            schema.get("minimum").and_then(Value::as_f64),
            value.as_f64(),
        ) && v < min
        {
            return Err(format!("{path}: {v} below {min}"));
        }
        if let (Some(max), Some(v)) = (
            schema.get("maximum").and_then(Value::as_f64),
            value.as_f64(),
        ) && v > max
        {
            return Err(format!("{path}: {v} above {max}"));
        }
        if let Value::Object(fields) = value {
            let properties = schema.get("properties").and_then(Value::as_object);
            for (name, field) in fields {
                let sub = properties
                    .and_then(|p| p.get(name))
                    .ok_or_else(|| format!("{path}.{name}: not in the schema"))?;
                conforms(field, sub, &format!("{path}.{name}"))?;
            }
        }
        if let (Value::Array(items), Some(sub)) = (value, schema.get("items")) {
            for (i, item) in items.iter().enumerate() {
                conforms(item, sub, &format!("{path}[{i}]"))?;
            }
        }
        Ok(())
    }
}
