//! The log written from a synthetic run and read back with the mcap crate's reader, each
//! message decoded by prost-reflect from the schema the log carries (not from twirl's
//! types), and shown as JSON with the schema's own field names.

use std::collections::BTreeMap;
use std::path::Path;

use foxglove::messages::{PoseInFrame, SceneUpdate};
use mcap::read::{Options, Summary};
use proptest::prelude::*;
use prost::Message as _;
use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor, SerializeOptions};
use serde_json::{Value, json};

use super::scene::all_finite;
use super::synthetic::{rotating_bar, summary};
use super::*;

/// Writes a synthetic run turning by `rotation_rad` to `path`; returns its frames.
pub(crate) fn write_synthetic(path: &Path, rotation_rad: f64, frames: usize) -> Vec<LogFrame> {
    let run = rotating_bar(rotation_rad, frames, 3_000_000_000);
    let mut log = LogWriter::create(path, &config(), false).unwrap();
    for frame in &run {
        log.write_frame(frame).unwrap();
    }
    log.finish(&summary(rotation_rad, &run)).unwrap();
    run
}

fn config() -> Value {
    json!({ "mode": "planar", "shape": "hex", "mu": [0.5, 0.5, 0.5] })
}

struct ReadBack {
    /// (topic, schema name, log time, message) in file order.
    messages: Vec<(String, String, u64, Value)>,
    /// (topic, the message's bytes) in file order.
    raw: Vec<(String, Vec<u8>)>,
    /// Metadata record name to its map.
    metadata: BTreeMap<String, BTreeMap<String, String>>,
}

impl ReadBack {
    /// (log time, message) of every message on `topic`.
    fn on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = (u64, &'a Value)> + 'a {
        self.messages
            .iter()
            .filter(move |(t, ..)| t == topic)
            .map(|(_, _, time, message)| (*time, message))
    }

    /// The bytes of every message on `topic`.
    fn raw_on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a [u8]> + 'a {
        self.raw
            .iter()
            .filter(move |(t, _)| t == topic)
            .map(|(_, data)| data.as_slice())
    }
}

/// The message `name` of the FileDescriptorSet `schema`.
fn descriptor(schema: &[u8], name: &str) -> MessageDescriptor {
    DescriptorPool::decode(schema)
        .unwrap()
        .get_message_by_name(name)
        .unwrap_or_else(|| panic!("{name} is not in its own schema"))
}

/// Fails on a field the schema does not know, anywhere in `message`.
fn all_fields_known(message: &DynamicMessage, path: &str) {
    assert_eq!(
        message.unknown_fields().count(),
        0,
        "{path}: unknown fields"
    );
    for (field, value) in message.fields() {
        let path = format!("{path}.{}", field.name());
        match value {
            prost_reflect::Value::Message(m) => all_fields_known(m, &path),
            prost_reflect::Value::List(items) => {
                for item in items {
                    if let prost_reflect::Value::Message(m) = item {
                        all_fields_known(m, &path);
                    }
                }
            }
            _ => {}
        }
    }
}

/// `data` decoded with its schema, as JSON with the schema's field names (absent fields
/// left out, 64-bit integers as numbers, timestamps as RFC 3339 text).
fn decode(descriptor: &MessageDescriptor, data: &[u8], topic: &str) -> Value {
    let message = DynamicMessage::decode(descriptor.clone(), data).unwrap();
    all_fields_known(&message, topic);
    let options = SerializeOptions::new()
        .use_proto_field_name(true)
        .stringify_64_bit_integers(false)
        .skip_default_fields(false);
    message
        .serialize_with_options(serde_json::value::Serializer, &options)
        .unwrap()
}

fn read_back(path: &Path) -> ReadBack {
    let bytes = std::fs::read(path).unwrap();
    let mut messages = Vec::new();
    let mut raw = Vec::new();
    let mut descriptors = BTreeMap::new();
    for message in
        mcap::MessageStream::new_with_options(&bytes, Options::ValidateChunkCrcs.into()).unwrap()
    {
        let message = message.unwrap();
        let channel = &message.channel;
        assert_eq!(channel.message_encoding, MESSAGE_ENCODING);
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, SCHEMA_ENCODING);
        let descriptor = descriptors
            .entry(schema.name.clone())
            .or_insert_with(|| descriptor(&schema.data, &schema.name));
        messages.push((
            channel.topic.clone(),
            schema.name.clone(),
            message.log_time,
            decode(descriptor, &message.data, &channel.topic),
        ));
        raw.push((channel.topic.clone(), message.data.to_vec()));
    }
    let summary = Summary::read(&bytes).unwrap().expect("a summary section");
    let metadata = summary
        .metadata_indexes
        .iter()
        .map(|index| {
            let m = mcap::read::metadata(&bytes, index).unwrap();
            (m.name, m.metadata)
        })
        .collect();
    ReadBack {
        messages,
        raw,
        metadata,
    }
}

fn topics(read: &ReadBack) -> Vec<String> {
    let mut topics: Vec<String> = read.messages.iter().map(|(t, ..)| t.clone()).collect();
    topics.sort();
    topics.dedup();
    topics
}

/// The bar's rotation about z from `/bar/pose`, unwrapped, rad.
fn rotation_from_bar_pose(read: &ReadBack) -> f64 {
    let yaws: Vec<f64> = read
        .on("/bar/pose")
        .map(|(_, m)| {
            let q = &m["pose"]["orientation"];
            2.0 * q["z"].as_f64().unwrap().atan2(q["w"].as_f64().unwrap())
        })
        .collect();
    yaws.windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            d - (d / std::f64::consts::TAU).round() * std::f64::consts::TAU
        })
        .sum()
}

#[test]
fn a_synthetic_run_reads_back_with_foxglove_schema_names_and_all_channels() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let frames = write_synthetic(&path, 2.0, 40);
    let read = read_back(&path);

    let expected: BTreeMap<&str, &str> = [
        ("/scene", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/bar/pose", "foxglove.PoseInFrame"),
        ("/bar/estimate", "foxglove.PoseInFrame"),
        ("/fingers/joints", "twirl.FingerJoints"),
        ("/fingers/force", "twirl.CommandedForce"),
        ("/contacts", "twirl.Contacts"),
        ("/gait", "twirl.Gait"),
        ("/gait/regrasp", "twirl.Regrasp"),
        ("/servo", "twirl.ServoTiming"),
        ("/tactile", "twirl.Tactile"),
    ]
    .into();
    assert_eq!(
        topics(&read),
        expected.keys().map(|t| t.to_string()).collect::<Vec<_>>()
    );
    for (topic, schema, ..) in &read.messages {
        assert_eq!(expected[topic.as_str()], schema, "{topic}");
    }
    for topic in expected.keys() {
        let count = read.on(topic).count();
        assert_eq!(count, frames.len(), "one message a frame on {topic}");
    }
}

#[test]
fn log_times_are_the_frames_times_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let frames = write_synthetic(&path, 1.0, 25);
    let read = read_back(&path);
    let times: Vec<u64> = read.messages.iter().map(|(_, _, t, _)| *t).collect();
    assert!(
        times.windows(2).all(|w| w[0] <= w[1]),
        "monotonic in file order"
    );
    let log_times: Vec<u64> = read.on("/bar/pose").map(|(t, _)| t).collect();
    let pose_times: Vec<u64> = read
        .raw_on("/bar/pose")
        .map(|data| {
            let pose = PoseInFrame::decode(data).unwrap();
            pose.timestamp.unwrap().total_nanos()
        })
        .collect();
    assert_eq!(pose_times, log_times, "message timestamp = log time");
    let frame_times: Vec<u64> = frames.iter().map(|f| f.time_ns).collect();
    assert_eq!(pose_times, frame_times);
    assert_eq!(*frame_times.last().unwrap(), 3_000_000_000);
}

#[test]
fn metadata_holds_the_version_the_configuration_and_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let frames = write_synthetic(&path, 1.5, 10);
    let read = read_back(&path);
    let twirl = &read.metadata[CONFIG_METADATA];
    assert_eq!(twirl["version"], TWIRL_VERSION);
    let config_back: Value = serde_json::from_str(&twirl["config"]).unwrap();
    assert_eq!(config_back, config());
    let summary_back: Value =
        serde_json::from_str(&read.metadata[SUMMARY_METADATA]["json"]).unwrap();
    assert_eq!(summary_back, summary(1.5, &frames));
}

#[test]
fn the_rotation_from_bar_pose_is_the_rotation_the_run_made() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    // Two and a half turns, well over the quaternion's own wrap.
    let rotation = 5.0 * std::f64::consts::PI;
    write_synthetic(&path, rotation, 200);
    let read = read_back(&path);
    let measured = rotation_from_bar_pose(&read);
    assert!(
        (measured - rotation).abs() < 1e-9,
        "{measured} vs {rotation}"
    );
    let (_, pose) = read.on("/bar/pose").next().unwrap();
    assert_eq!(pose["frame_id"], "world");
}

#[test]
fn every_message_decodes_with_its_own_schema_and_every_field_is_known() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let mut frames = rotating_bar(1.0, 12, 1_000_000_000);
    for (i, frame) in frames.iter_mut().enumerate().skip(4) {
        for finger in &mut frame.fingers {
            finger.tendon_tensions_n = Some(vec![1.0 + i as f64, 2.0]);
        }
    }
    let mut log = LogWriter::create(&path, &config(), false).unwrap();
    for frame in &frames {
        log.write_frame(frame).unwrap();
    }
    log.finish(&json!({})).unwrap();
    // read_back decodes every message with its schema and checks every field is known.
    let read = read_back(&path);
    let (_, tendons) = read.on("/tendons").next().unwrap();
    assert_eq!(tendons["fingers"][2]["tensions_n"], json!([5.0, 2.0]));
    assert_eq!(tendons["fingers"][2]["finger"], 3);
    assert_eq!(
        read.on("/tendons").count(),
        8,
        "/tendons from the first frame with tensions"
    );
}

#[test]
fn an_existing_file_is_kept_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    std::fs::write(&path, b"precious").unwrap();
    let err = LogWriter::create(&path, &config(), false).unwrap_err();
    assert!(matches!(
        err,
        LogError::Output(crate::output::OutputError::Exists { .. })
    ));
    assert!(err.to_string().contains("run.mcap"), "{err}");
    assert_eq!(std::fs::read(&path).unwrap(), b"precious");

    let log = LogWriter::create(&path, &config(), true).unwrap();
    log.finish(&json!({ "rotation_deg": 0.0 })).unwrap();
    assert!(std::fs::read(&path).unwrap().starts_with(mcap::MAGIC));
}

#[test]
fn nothing_appears_at_the_destination_until_finish() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let mut log = LogWriter::create(&path, &config(), false).unwrap();
    for frame in &rotating_bar(1.0, 5, 1_000_000) {
        log.write_frame(frame).unwrap();
    }
    assert!(!path.exists());
    drop(log);
    assert!(
        !path.exists(),
        "a log dropped without finish leaves nothing"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn an_interrupted_run_finishes_with_what_it_simulated() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let frames = rotating_bar(1.0, 30, 3_000_000_000);
    let mut log = LogWriter::create(&path, &config(), false).unwrap();
    for frame in &frames[..11] {
        log.write_frame(frame).unwrap();
    }
    let stats = log.finish(&json!({ "interrupted": true })).unwrap();
    assert_eq!(stats.frames, 11);
    assert_eq!(stats.duration_ns, frames[10].time_ns);
    let read = read_back(&path);
    assert_eq!(read.on("/bar/pose").count(), 11);
    assert!(read.metadata.contains_key(SUMMARY_METADATA));
}

#[test]
fn a_frame_earlier_than_the_last_is_refused_and_the_log_still_finishes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let frames = rotating_bar(1.0, 3, 2_000);
    let mut log = LogWriter::create(&path, &config(), false).unwrap();
    log.write_frame(&frames[2]).unwrap();
    let err = log.write_frame(&frames[1]).unwrap_err();
    assert!(matches!(
        err,
        LogError::TimeWentBack {
            previous_ns: 2_000,
            time_ns: 1_000
        }
    ));
    assert!(err.to_string().contains("time_ns = 1000"), "{err}");
    log.write_frame(&frames[2]).unwrap();
    assert_eq!(log.finish(&json!({})).unwrap().frames, 2);
}

#[test]
fn a_contact_in_the_air_leaves_its_angles_out_with_the_reason_and_is_empty_in_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let frames = write_synthetic(&path, 1.0, 9);
    let read = read_back(&path);
    let in_air: Vec<usize> = frames
        .iter()
        .enumerate()
        .filter(|(_, f)| f.fingers[0].contact.is_none())
        .map(|(i, _)| i)
        .collect();
    assert!(!in_air.is_empty());
    let contacts: Vec<&Value> = read.on("/contacts").map(|(_, m)| m).collect();
    let scenes: Vec<&Value> = read.on("/scene").map(|(_, m)| m).collect();
    for &i in &in_air {
        let finger1 = &contacts[i]["fingers"][0];
        assert_eq!(finger1["in_contact"], false);
        for left_out in ["force_angle_deg", "friction_angle_deg"] {
            assert!(finger1.get(left_out).is_none(), "{finger1}");
        }
        assert_eq!(finger1["no_angles_because"], plots::IN_THE_AIR);
        let contact1 = scenes[i]["entities"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["id"] == "contact 1")
            .unwrap();
        assert_eq!(contact1["arrows"], json!([]));
        assert_eq!(contact1["spheres"], json!([]));
    }
    let touching = &contacts[0]["fingers"][0];
    let expected = synthetic::TANGENTIAL_FORCE_N
        .atan2(synthetic::NORMAL_FORCE_N)
        .to_degrees();
    assert!((touching["force_angle_deg"].as_f64().unwrap() - expected).abs() < 1e-9);
    assert_eq!(touching["no_angles_because"], "");
    let friction = synthetic::MU.atan().to_degrees();
    assert!((touching["friction_angle_deg"].as_f64().unwrap() - friction).abs() < 1e-9);
    // The bar's rotation beside the angles, for Figure 2-3's axes.
    let last = contacts.last().unwrap();
    assert!((last["bar_rotation_deg"].as_f64().unwrap() - 1.0_f64.to_degrees()).abs() < 1e-9);
}

fn arbitrary_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0_f64,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
    ]
}

fn arbitrary_frame() -> impl Strategy<Value = LogFrame> {
    (
        prop::array::uniform4(arbitrary_f64()),
        prop::collection::vec(prop::array::uniform2(arbitrary_f64()), 0..6),
        prop::array::uniform3(arbitrary_f64()),
        prop::array::uniform3(arbitrary_f64()),
        arbitrary_f64(),
        any::<bool>(),
    )
        .prop_map(|(q, section, point, force, angle, slipping)| {
            let mut frame = rotating_bar(0.5, 1, 0).remove(0);
            frame.bar.orientation_xyzw = q;
            frame.estimate = Some(PoseFrame {
                position_m: point,
                orientation_xyzw: q,
            });
            frame.bar.cross_section_m = section;
            frame.bar.length_m = angle;
            let finger = &mut frame.fingers[1];
            finger.tip.position_m = point;
            finger.tip.axis = force;
            finger.links[0].end_m = point;
            finger.commanded.cartesian_n = force;
            finger.contact = Some(ContactFrame {
                point_m: point,
                normal: force,
                force_n: force,
                normal_force_n: angle,
                tangential_force_n: angle,
                force_angle_rad: angle,
                friction_angle_rad: angle,
                slipping,
            });
            frame
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn any_frame_is_written_and_the_file_stays_readable(frame in arbitrary_frame()) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.mcap");
        let mut log = LogWriter::create(&path, &config(), false).unwrap();
        log.write_frame(&frame).unwrap();
        log.finish(&json!({})).unwrap();
        let read = read_back(&path);
        // Every channel, and the synthetic frame's pose estimate, tactile report and last
        // regrasp.
        prop_assert_eq!(read.messages.len(), CHANNELS.len() + 3);
        let scene = SceneUpdate::decode(read.raw_on("/scene").next().unwrap()).unwrap();
        // The 3D scene is drawn from sanitised geometry: no NaN reaches Foxglove's renderer.
        prop_assert!(all_finite(&scene), "{:?}", scene);
    }
}

#[test]
fn frames_of_a_simulated_run_conform_to_the_schemas_and_match_its_ground_truth() {
    use crate::run::Run;
    use crate::run::config::RunConfig;

    let mut config = RunConfig::default();
    config.run.duration_s = 0.25;
    let mut run = Run::new(&config).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sim.mcap");
    let mut log = LogWriter::create(&path, &config, false).unwrap();
    let mut last = None;
    while run.stop().is_none() {
        run.step();
        if run.simulation().scene().steps().is_multiple_of(50) {
            let frame = run.frame();
            log.write_frame(&frame).unwrap();
            last = Some(frame);
        }
    }
    log.finish(&run.summary(0.0, false)).unwrap();
    // Every message decodes with its own schema, every field known.
    let read = read_back(&path);
    let (_, contacts) = read.on("/contacts").last().unwrap();
    let rotation = contacts["bar_rotation_deg"].as_f64().unwrap();
    assert!((rotation - run.rotation_deg()).abs() < 1e-9, "{rotation}");
    // The frame is the simulator's state: three fingers of three links each ending at the
    // fingertip, at least two touching the bar and pushing into it, each contact's force
    // angle that of its own force, and the servo's commanded forces.
    let frame = last.unwrap();
    // Simulated time counts f32 steps of 1 ms: 0.25 s within a microsecond.
    assert!(
        frame.time_ns.abs_diff(250_000_000) < 1_000,
        "{}",
        frame.time_ns
    );
    assert_eq!(frame.fingers.len(), 3);
    let scene = run.simulation().scene();
    let pose = scene.bar_pose();
    assert_eq!(frame.bar.position_m[0], f64::from(pose.position.x));
    assert_eq!(frame.bar.cross_section_m.len(), 6);
    for (f, finger) in frame.fingers.iter().enumerate() {
        assert_eq!(finger.links.len(), 3);
        let tip = scene.tip_position(f);
        let end = finger.links[2].end_m;
        assert!((end[0] - f64::from(tip.x)).abs() < 1e-6, "finger {f}");
        assert!(finger.commanded.cartesian_n.iter().any(|c| *c != 0.0));
        assert_eq!(finger.joints.torques_nm.len(), 3);
        if let Some(c) = &finger.contact {
            assert!(c.normal_force_n > 0.0, "finger {f}: {c:?}");
            assert!((c.friction_angle_rad - 0.5f64.atan()).abs() < 1e-6);
            // The force angle is the force's own: tan = T / N.
            let ratio = c.tangential_force_n / c.normal_force_n;
            assert!((c.force_angle_rad.tan() - ratio).abs() < 1e-4, "finger {f}");
        }
    }
    assert!(frame.fingers.iter().filter(|f| f.contact.is_some()).count() >= 2);
}

#[test]
fn a_joint_at_its_limit_is_logged_as_the_simulator_reports_it() {
    use crate::run::Run;
    use crate::run::config::RunConfig;

    // Joint 1's lower limit at the lowest first angle of the three fingers: that finger
    // starts on it; the others are free.
    let mut config = RunConfig::default();
    let q0 = Run::new(&config)
        .unwrap()
        .simulation()
        .scene()
        .setup()
        .initial_joint_angles;
    let lowest = (0..3)
        .min_by(|&a, &b| q0[a][0].total_cmp(&q0[b][0]))
        .unwrap();
    let wide = [-180.0, 180.0];
    config.sim.hand.joint_limits_deg = Some([[q0[lowest][0].to_degrees(), 180.0], wide, wide]);
    let run = Run::new(&config).unwrap();
    let frame = run.frame();
    let reported = run.simulation().scene().joints_at_limit();
    for (f, finger) in frame.fingers.iter().enumerate() {
        let expected = if f == lowest {
            vec![-1, 0, 0]
        } else {
            vec![0; 3]
        };
        assert_eq!(finger.joints.at_limit, expected, "finger {f}: {reported:?}");
    }
    let joints = plots::joints_message(&frame);
    assert!(joints.fingers[lowest].finger_at_limit);
    assert_eq!(
        joints.fingers.iter().filter(|f| f.finger_at_limit).count(),
        1
    );
}
