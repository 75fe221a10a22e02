//! [`OrWhyNot`]: a logged quantity that may have no value, and why.
//!
//! A message field that may have no value is an `Option` (protobuf explicit presence: the
//! field is left out of the message, so Foxglove's plots leave a gap rather than draw a
//! zero) with a string field beside it, named `…_because`, that says why it is left out
//! (empty when there is a value). [`OrWhyNot::split`] fills both from one value, so the two
//! never disagree; `every_optional_field_has_a_reason_beside_it` in this module's tests
//! holds every twirl.* schema to the pattern.

/// A value, or the reason there is none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OrWhyNot<T> {
    /// The value.
    Value(T),
    /// Why there is none, in a few words ("in the air").
    WhyNot(&'static str),
}

impl<T> OrWhyNot<T> {
    /// The value for the `Option` field and the reason for the `…_because` field beside it.
    pub fn split(self) -> (Option<T>, String) {
        match self {
            Self::Value(v) => (Some(v), String::new()),
            Self::WhyNot(reason) => (None, reason.to_owned()),
        }
    }
}

#[cfg(test)]
mod tests {
    use prost::Message;
    use prost_types::{DescriptorProto, FileDescriptorSet, field_descriptor_proto::Type};

    use super::*;
    use crate::log::writer::{CHANNELS, OPTIONAL_CHANNELS};

    #[test]
    fn a_value_leaves_the_reason_empty_and_none_gives_the_reason() {
        assert_eq!(OrWhyNot::Value(2.5).split(), (Some(2.5), String::new()));
        assert_eq!(
            OrWhyNot::<f64>::WhyNot("in the air").split(),
            (None, "in the air".to_owned())
        );
    }

    fn check(message: &DescriptorProto, path: &str) -> Result<(), String> {
        let reasons = message
            .field
            .iter()
            .any(|f| f.name().ends_with("_because") && f.r#type() == Type::String);
        for field in &message.field {
            if field.proto3_optional() && !reasons {
                return Err(format!(
                    "{path}.{}: optional, with no `…_because` field beside it",
                    field.name()
                ));
            }
        }
        for nested in &message.nested_type {
            check(nested, &format!("{path}.{}", nested.name()))?;
        }
        Ok(())
    }

    #[test]
    fn every_optional_field_has_a_reason_beside_it() {
        for spec in CHANNELS.iter().chain(&OPTIONAL_CHANNELS) {
            let schema = (spec.schema)();
            if !schema.name.starts_with("twirl.") {
                continue;
            }
            let set = FileDescriptorSet::decode(schema.data.as_ref()).unwrap();
            for file in set.file.iter().filter(|f| f.package() == "twirl") {
                for message in &file.message_type {
                    check(message, &format!("twirl.{}", message.name())).unwrap();
                }
            }
        }
    }
}
