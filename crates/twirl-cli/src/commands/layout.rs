//! `twirl layout`: the Foxglove layout made for twirl's logs, ready to import.
//!
//! The layout is crates/twirl-cli/layout/twirl.json, built into the binary: the 3D scene
//! following the bar, each finger's force angle against its friction angle over time and
//! against the bar's rotation (Figure 2-3's axes), the gait phase and each finger's
//! operation, commanded against measured fingertip force, and the servo's timing.
//! tools/foxglove-check's layout test holds every topic and message path it names to a
//! real log's schemas.

use clap::Args;

use crate::error::CliError;
use crate::figures::print_stdout;

/// The layout, as Foxglove's "Export layout" writes one.
pub const LAYOUT: &str = include_str!("../../layout/twirl.json");

/// Arguments of `twirl layout` (none).
#[derive(Debug, Args)]
pub struct LayoutArgs {}

/// Prints the layout on stdout.
pub fn run(_: &LayoutArgs) -> Result<(), CliError> {
    print_stdout(LAYOUT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_is_json_whose_tree_names_only_configured_panels() {
        let layout: serde_json::Value = serde_json::from_str(LAYOUT).unwrap();
        let configured = layout["configById"].as_object().unwrap();
        let mut named = Vec::new();
        let mut stack = vec![&layout["layout"]];
        while let Some(node) = stack.pop() {
            match node {
                serde_json::Value::String(panel) => named.push(panel.as_str()),
                node => stack.extend([&node["first"], &node["second"]]),
            }
        }
        named.sort_unstable();
        let mut panels: Vec<&str> = configured.keys().map(String::as_str).collect();
        panels.sort_unstable();
        assert_eq!(named, panels, "every panel placed once, none unconfigured");
    }
}
