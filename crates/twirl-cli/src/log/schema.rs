//! The channels' schemas: protobuf FileDescriptorSets made by Foxglove's SDK.
//!
//! Foxglove's well-known messages (`foxglove.SceneUpdate`, ...) come with the schemas the
//! SDK ships. A twirl.* message is a Rust struct deriving `foxglove::Encode`, whose
//! schema the derive makes from the struct's fields (numbered in declaration order) and
//! names after the struct in a package of its own; [`twirl_schema`] moves it into the
//! `twirl` package, so `Contacts` is `twirl.Contacts`. Every log carries the schema it was
//! written with, so a field added to a struct, anywhere in it, is read back correctly from
//! old and new logs alike.

use std::borrow::Cow;

use foxglove::{Encode, Schema};
use prost::Message;
use prost_types::FileDescriptorSet;

/// The package of twirl's own messages.
pub const TWIRL_PACKAGE: &str = "twirl";

/// The schema of the twirl.* message `M`: the derived one, in the `twirl` package.
pub fn twirl_schema<M: Encode>() -> Schema {
    let derived = M::get_schema().unwrap_or_else(|| Schema::new("", "protobuf", Vec::new()));
    let short = derived
        .name
        .rsplit_once('.')
        .map_or(derived.name.as_str(), |(_, name)| name)
        .to_owned();
    let mut set = FileDescriptorSet::decode(derived.data.as_ref()).unwrap_or_default();
    // The derive puts the message itself in the last file, after the well-known types'.
    if let Some(file) = set.file.last_mut() {
        file.package = Some(TWIRL_PACKAGE.to_owned());
        file.name = Some(format!("{TWIRL_PACKAGE}/{short}.proto"));
    }
    Schema::new(
        format!("{TWIRL_PACKAGE}.{short}"),
        derived.encoding,
        Cow::Owned(set.encode_to_vec()),
    )
}

/// The schema of Foxglove's well-known message `M`, as the SDK ships it.
pub fn foxglove_schema<M: Encode>() -> Schema {
    M::get_schema().unwrap_or_else(|| Schema::new("", "protobuf", Vec::new()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(foxglove::Encode)]
    struct Probe {
        value: f64,
        inner: Vec<ProbeInner>,
    }

    #[derive(foxglove::Encode)]
    struct ProbeInner {
        x: Option<f64>,
    }

    #[test]
    fn a_derived_message_is_named_in_the_twirl_package_with_its_nested_types() {
        let schema = twirl_schema::<Probe>();
        assert_eq!(schema.name, "twirl.Probe");
        assert_eq!(schema.encoding, "protobuf");
        let set = FileDescriptorSet::decode(schema.data.as_ref()).unwrap();
        let file = set.file.last().unwrap();
        assert_eq!(file.package(), "twirl");
        let message = &file.message_type[0];
        assert_eq!(message.name(), "Probe");
        assert_eq!(message.nested_type[0].name(), "ProbeInner");
        assert!(message.nested_type[0].field[0].proto3_optional());
        let _ = Probe {
            value: 0.0,
            inner: vec![ProbeInner { x: None }],
        };
    }

    #[test]
    fn a_well_known_message_keeps_the_sdk_schema() {
        let schema = foxglove_schema::<foxglove::messages::SceneUpdate>();
        assert_eq!(schema.name, "foxglove.SceneUpdate");
        assert_eq!(schema.encoding, "protobuf");
        let set = FileDescriptorSet::decode(schema.data.as_ref()).unwrap();
        assert!(set.file.iter().any(|f| f.package() == "foxglove"));
    }
}
