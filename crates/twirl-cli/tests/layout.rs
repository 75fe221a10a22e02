//! `twirl layout`: every topic, frame and message path the Foxglove layout names is in the
//! schemas of real planar, 3D and tendon logs, and each plotted path ends in a number.
//! (tools/foxglove-check holds the layout to the same with Foxglove's own decoder.)

mod support;

use foxglove::messages::FrameTransforms;
use mcap::read::Summary;
use prost::Message as _;
use prost_reflect::{DescriptorPool, Kind, MessageDescriptor};
use serde_json::Value;

/// The message type of each topic of the log at `path`, from the schemas it carries, and
/// every frame its `/tf` names.
struct LogTypes {
    topics: Vec<(String, MessageDescriptor)>,
    frames: Vec<String>,
}

fn log_types(path: &std::path::Path) -> LogTypes {
    let bytes = std::fs::read(path).unwrap();
    let summary = Summary::read(&bytes).unwrap().unwrap();
    let topics = summary
        .channels
        .values()
        .map(|c| {
            let schema = c.schema.as_ref().unwrap();
            let pool = DescriptorPool::decode(schema.data.as_ref()).unwrap();
            let message = pool.get_message_by_name(&schema.name).unwrap();
            (c.topic.clone(), message)
        })
        .collect();
    let mut frames = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        if message.channel.topic == "/tf" {
            for t in FrameTransforms::decode(message.data.as_ref())
                .unwrap()
                .transforms
            {
                frames.extend([t.parent_frame_id, t.child_frame_id]);
            }
        }
    }
    frames.sort_unstable();
    frames.dedup();
    LogTypes { topics, frames }
}

/// The kind of the field that `path` (`/topic.field[0].field`) ends at, or where it breaks.
fn resolve(path: &str, log: &LogTypes) -> Result<Kind, String> {
    let (topic, message) = log
        .topics
        .iter()
        .filter(|(t, _)| path.starts_with(&format!("{t}.")))
        .max_by_key(|(t, _)| t.len())
        .ok_or_else(|| format!("{path}: no topic of the log starts it"))?;
    let mut message = message.clone();
    let segments: Vec<&str> = path[topic.len() + 1..].split('.').collect();
    for (i, segment) in segments.iter().enumerate() {
        let (name, indexed) = match segment.split_once('[') {
            Some((name, index))
                if index.ends_with(']') && index[..index.len() - 1].parse::<usize>().is_ok() =>
            {
                (name, true)
            }
            Some(_) => return Err(format!("{path}: cannot read {segment}")),
            None => (*segment, false),
        };
        let field = message
            .get_field_by_name(name)
            .ok_or_else(|| format!("{path}: {} has no field {name}", message.full_name()))?;
        if field.is_list() != indexed {
            return Err(format!(
                "{path}: {name} is a list exactly when it is indexed"
            ));
        }
        if i + 1 == segments.len() {
            return Ok(field.kind());
        }
        message = match field.kind() {
            Kind::Message(m) => m,
            kind => return Err(format!("{path}: {name} is a {kind:?}, not a message")),
        };
    }
    unreachable!("a path has at least one segment after its topic")
}

fn is_number(kind: &Kind) -> bool {
    !matches!(
        kind,
        Kind::Message(_) | Kind::String | Kind::Bytes | Kind::Bool | Kind::Enum(_)
    )
}

#[test]
fn every_path_of_the_layout_is_in_real_logs_of_each_mode() {
    let out = support::twirl(&["layout"]);
    assert!(out.status.success(), "{out:?}");
    let layout: Value = serde_json::from_slice(&out.stdout).unwrap();
    let panels = layout["configById"].as_object().unwrap();
    // (panel, path, whether it must be a number)
    let mut paths = Vec::new();
    for (id, config) in panels {
        let kind = id.split('!').next().unwrap();
        if kind == "Plot" || kind == "StateTransitions" {
            for p in config["paths"].as_array().unwrap() {
                paths.push((id, p["value"].as_str().unwrap(), kind == "Plot"));
            }
        }
        if config["xAxisVal"] == "custom" {
            paths.push((id, config["xAxisPath"]["value"].as_str().unwrap(), true));
        }
    }
    assert!(paths.len() >= 20, "{paths:?}");
    let scene = panels
        .iter()
        .find(|(id, _)| id.starts_with("3D!"))
        .expect("a 3D panel")
        .1;

    let dir = support::scratch("layout", "modes");
    for mode in [&["--mode", "planar"][..], &["--mode", "3d"], &["--tendons"]] {
        let log = dir.join(format!(
            "{}.mcap",
            mode.last().unwrap().trim_start_matches('-')
        ));
        let mut args = vec!["sim", "--regrasps", "1", "--duration", "0.5", "--json"];
        args.extend_from_slice(mode);
        args.extend(["--out", log.to_str().unwrap()]);
        let run = support::twirl(&args);
        assert!(run.status.success(), "{args:?}: {run:?}");
        let types = log_types(&log);
        for (panel, path, number) in &paths {
            let kind = resolve(path, &types).unwrap_or_else(|e| panic!("{mode:?} {panel}: {e}"));
            assert!(
                !number || is_number(&kind),
                "{mode:?} {panel}: {path} is a {kind:?}, not a number"
            );
            assert!(
                !matches!(kind, Kind::Message(_)),
                "{panel}: {path} ends at a message"
            );
        }
        for topic in scene["topics"].as_object().unwrap().keys() {
            assert!(
                types.topics.iter().any(|(t, _)| t == topic),
                "{mode:?}: {topic}"
            );
        }
        let followed = scene["followTf"].as_str().unwrap();
        assert!(
            types.frames.iter().any(|f| f == followed),
            "{followed} in {:?}",
            types.frames
        );
    }
}

#[test]
fn a_path_the_log_lacks_is_refused() {
    let dir = support::scratch("layout", "refused");
    let log = dir.join("run.mcap");
    let run = support::twirl(&[
        "sim",
        "--duration",
        "0.05",
        "--json",
        "--out",
        log.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{run:?}");
    let types = log_types(&log);
    assert!(matches!(
        resolve("/contacts.fingers[0].force_angle_deg", &types),
        Ok(Kind::Double)
    ));
    for (path, says) in [
        (
            "/contacts.fingers[0].no_such_field",
            "has no field no_such_field",
        ),
        ("/contacts.fingers.force_angle_deg", "indexed"),
        ("/contacts.bar_rotation_deg[0]", "indexed"),
        ("/nowhere.x", "no topic"),
        ("/contacts.bar_rotation_deg.x", "not a message"),
    ] {
        let e = resolve(path, &types).unwrap_err();
        assert!(e.contains(says), "{path}: {e}");
    }
}
