//! `twirl info FILE`: what a log holds.
//!
//! The file is read from start to end (chunk CRCs checked), so the counts are those of the
//! messages actually present, and a file cut short still shows what it kept, with a
//! warning. Anything that is not an MCAP file is one error line, never a panic.

use std::collections::BTreeMap;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

use mcap::read::{ChunkFlattener, Options};
use mcap::records::Record;
use serde_json::Value;

use super::writer::{CONFIG_METADATA, SUMMARY_METADATA};

/// Why a file could not be summarised.
#[derive(Debug)]
pub enum InfoError {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// The file does not start with the MCAP magic bytes.
    NotMcap {
        /// The file.
        path: PathBuf,
    },
    /// The file starts like MCAP but not one record of it could be read.
    Unreadable {
        /// The file.
        path: PathBuf,
        /// The reader's complaint.
        detail: String,
    },
}

impl fmt::Display for InfoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            Self::NotMcap { path } => write!(
                f,
                "{} is not an MCAP file (it does not start with the MCAP magic bytes)",
                path.display()
            ),
            Self::Unreadable { path, detail } => {
                write!(
                    f,
                    "{} is not a readable MCAP file: {detail}",
                    path.display()
                )
            }
        }
    }
}

impl std::error::Error for InfoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Read { source, .. } => Some(source),
            Self::NotMcap { .. } | Self::Unreadable { .. } => None,
        }
    }
}

/// One channel of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Schema name, `None` for a channel without a schema.
    pub schema_name: Option<String>,
    /// Message encoding (`protobuf`; logs before twirl wrote protobuf have `json`).
    pub message_encoding: String,
    /// Messages on the channel.
    pub messages: u64,
}

/// What a log holds.
#[derive(Debug, Clone, PartialEq)]
pub struct LogInfo {
    /// The file.
    pub path: PathBuf,
    /// Its channels, in the order they were registered.
    pub channels: Vec<ChannelInfo>,
    /// All messages.
    pub messages: u64,
    /// Earliest and latest log time, ns; `None` without messages.
    pub time_range_ns: Option<(u64, u64)>,
    /// The twirl version that wrote it, from the `twirl` metadata record.
    pub twirl_version: Option<String>,
    /// The run summary from the `summary` metadata record (a string if it is not JSON).
    pub summary: Option<Value>,
    /// Why reading stopped before the end of the file, if it did.
    pub damage: Option<String>,
}

impl LogInfo {
    /// Simulated time from the first message to the last, ns.
    pub fn duration_ns(&self) -> u64 {
        self.time_range_ns.map_or(0, |(start, end)| end - start)
    }
}

/// Reads `path` through and counts what it holds.
pub fn read_info(path: &Path) -> Result<LogInfo, InfoError> {
    let bytes = std::fs::read(path).map_err(|source| InfoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(InfoError::NotMcap {
            path: path.to_path_buf(),
        });
    }
    let unreadable = |e: mcap::McapError| InfoError::Unreadable {
        path: path.to_path_buf(),
        detail: e.to_string(),
    };
    let records = ChunkFlattener::new_with_options(
        &bytes,
        Options::IgnoreEndMagic | Options::ValidateChunkCrcs,
    )
    .map_err(unreadable)?;

    let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
    let mut channels: Vec<(u16, u16, ChannelInfo)> = Vec::new();
    let mut info = LogInfo {
        path: path.to_path_buf(),
        channels: Vec::new(),
        messages: 0,
        time_range_ns: None,
        twirl_version: None,
        summary: None,
        damage: None,
    };
    for (records_read, record) in records.enumerate() {
        let record = match record {
            Ok(record) => record,
            Err(e) if records_read == 0 => return Err(unreadable(e)),
            Err(e) => {
                info.damage = Some(e.to_string());
                break;
            }
        };
        match record {
            Record::Schema { header, .. } => {
                schemas.insert(header.id, header.name);
            }
            Record::Channel(c) if !channels.iter().any(|(id, ..)| *id == c.id) => {
                channels.push((
                    c.id,
                    c.schema_id,
                    ChannelInfo {
                        topic: c.topic,
                        schema_name: None,
                        message_encoding: c.message_encoding,
                        messages: 0,
                    },
                ));
            }
            Record::Message { header, .. } => {
                info.messages += 1;
                if let Some((.., channel)) = channels
                    .iter_mut()
                    .find(|(id, ..)| *id == header.channel_id)
                {
                    channel.messages += 1;
                }
                let t = header.log_time;
                info.time_range_ns = Some(match info.time_range_ns {
                    None => (t, t),
                    Some((start, end)) => (start.min(t), end.max(t)),
                });
            }
            Record::Metadata(m) if m.name == CONFIG_METADATA => {
                info.twirl_version = m.metadata.get("version").cloned();
            }
            Record::Metadata(m) if m.name == SUMMARY_METADATA => {
                info.summary = m.metadata.get("json").map(|text| {
                    serde_json::from_str(text).unwrap_or_else(|_| Value::String(text.clone()))
                });
            }
            Record::Footer(_) => break,
            _ => {}
        }
    }
    info.channels = channels
        .into_iter()
        .map(|(_, schema_id, mut channel)| {
            channel.schema_name = schemas.get(&schema_id).cloned();
            channel
        })
        .collect();
    Ok(info)
}

impl fmt::Display for LogInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let writer = self
            .twirl_version
            .as_ref()
            .map_or_else(|| "MCAP file".to_owned(), |v| format!("twirl {v} log"));
        writeln!(
            f,
            "{}: {writer}, {:.3} s simulated, {} messages on {} channels",
            self.path.display(),
            self.duration_ns() as f64 * 1e-9,
            self.messages,
            self.channels.len()
        )?;
        if let Some(damage) = &self.damage {
            writeln!(
                f,
                "warning: the file ends early ({damage}); counted what could be read"
            )?;
        }
        // Each column as wide as its heading or its widest entry.
        let width = |heading: &str, entry: fn(&ChannelInfo) -> usize| {
            self.channels
                .iter()
                .map(entry)
                .fold(heading.len(), usize::max)
        };
        let topic_width = width("topic", |c| c.topic.len());
        let schema_width = width("schema", |c| c.schema_name.as_deref().map_or(1, str::len));
        let encoding_width = width("encoding", |c| c.message_encoding.len());
        writeln!(
            f,
            "  {:topic_width$}  {:schema_width$}  {:encoding_width$}  messages",
            "topic", "schema", "encoding"
        )?;
        for c in &self.channels {
            writeln!(
                f,
                "  {:topic_width$}  {:schema_width$}  {:encoding_width$}  {:>8}",
                c.topic,
                c.schema_name.as_deref().unwrap_or("-"),
                c.message_encoding,
                c.messages
            )?;
        }
        match &self.summary {
            Some(Value::Object(fields)) => {
                writeln!(f, "run summary:")?;
                let width = fields.keys().map(String::len).max().unwrap_or(0);
                for (key, value) in fields {
                    writeln!(f, "  {key:width$}  {value}")?;
                }
            }
            Some(other) => writeln!(f, "run summary: {other}")?,
            None => writeln!(f, "no run summary (the run did not finish its log)")?,
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::tests::write_synthetic;
    use crate::log::{CHANNELS, ChannelSpec, ESTIMATE_CHANNEL, REGRASP_CHANNEL, TACTILE_CHANNEL};
    use proptest::prelude::*;

    #[test]
    fn a_log_reports_its_channels_counts_duration_and_summary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.mcap");
        write_synthetic(&path, 2.0, 20);
        let info = read_info(&path).unwrap();
        let topics: Vec<&str> = info.channels.iter().map(|c| c.topic.as_str()).collect();
        // Every channel, then the synthetic run's pose estimate, tactile reports and
        // regrasp records.
        let specs: Vec<&ChannelSpec> = CHANNELS
            .iter()
            .chain([&ESTIMATE_CHANNEL, &TACTILE_CHANNEL, &REGRASP_CHANNEL])
            .collect();
        let expected: Vec<&str> = specs.iter().map(|c| c.topic).collect();
        assert_eq!(topics, expected);
        for (channel, spec) in info.channels.iter().zip(&specs) {
            assert_eq!(channel.schema_name, Some(spec.schema_name()));
            assert_eq!(channel.message_encoding, "protobuf");
            assert_eq!(channel.messages, 20);
        }
        assert_eq!(info.messages, 20 * specs.len() as u64);
        assert_eq!(info.time_range_ns, Some((0, 3_000_000_000)));
        assert_eq!(
            info.twirl_version.as_deref(),
            Some(crate::log::TWIRL_VERSION)
        );
        assert_eq!(info.damage, None);
        let rotation = info.summary.as_ref().unwrap()["rotation_deg"]
            .as_f64()
            .unwrap();
        assert!((rotation - 2.0_f64.to_degrees()).abs() < 1e-9);

        let text = info.to_string();
        assert!(
            text.contains("3.000 s simulated, 220 messages on 11 channels"),
            "{text}"
        );
        assert!(text.contains("foxglove.SceneUpdate"), "{text}");
        assert!(text.contains("rotation_deg"), "{text}");
    }

    #[test]
    fn a_log_of_json_messages_from_before_protobuf_still_reads() {
        use std::collections::BTreeMap;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("json.mcap");
        let mut mcap = mcap::Writer::new(std::io::BufWriter::new(
            std::fs::File::create(&path).unwrap(),
        ))
        .unwrap();
        let metadata = |name: &str, key: &str, value: &str| mcap::records::Metadata {
            name: name.to_owned(),
            metadata: BTreeMap::from([(key.to_owned(), value.to_owned())]),
        };
        mcap.write_metadata(&metadata("twirl", "version", "0.1.0"))
            .unwrap();
        let schema = mcap
            .add_schema(
                "twirl.Contacts",
                "jsonschema",
                br#"{"type":"object","properties":{"fingers":{"type":"array"}}}"#,
            )
            .unwrap();
        let channel = mcap
            .add_channel(schema, "/contacts", "json", &BTreeMap::new())
            .unwrap();
        for (sequence, t) in [0_u64, 20_000_000].into_iter().enumerate() {
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: sequence as u32,
                log_time: t,
                publish_time: t,
            };
            mcap.write_to_known_channel(&header, br#"{"fingers":[]}"#)
                .unwrap();
        }
        mcap.write_metadata(&metadata("summary", "json", r#"{"rotation_deg":60.0}"#))
            .unwrap();
        mcap.finish().unwrap();
        drop(mcap);
        let info = read_info(&path).unwrap();
        assert_eq!(info.channels.len(), 1);
        let channel = &info.channels[0];
        assert_eq!(channel.schema_name.as_deref(), Some("twirl.Contacts"));
        assert_eq!(
            (channel.message_encoding.as_str(), channel.messages),
            ("json", 2)
        );
        assert_eq!(info.summary.as_ref().unwrap()["rotation_deg"], 60.0);
        assert_eq!(info.duration_ns(), 20_000_000);
    }

    #[test]
    fn a_file_that_is_not_mcap_is_one_line_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("notes.txt");
        std::fs::write(&path, "not a log\n").unwrap();
        let err = read_info(&path).unwrap_err();
        assert!(matches!(err, InfoError::NotMcap { .. }));
        let line = err.to_string();
        assert!(line.contains("notes.txt") && line.contains("not an MCAP file"));
        assert!(!line.contains('\n'));
        std::fs::write(&path, "").unwrap();
        assert!(matches!(read_info(&path), Err(InfoError::NotMcap { .. })));
    }

    #[test]
    fn a_missing_file_is_a_read_error() {
        let err = read_info(Path::new("/no/such/run.mcap")).unwrap_err();
        assert!(matches!(err, InfoError::Read { .. }));
        assert!(err.to_string().contains("/no/such/run.mcap"));
    }

    #[test]
    fn a_truncated_log_shows_what_it_kept_with_a_warning() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.mcap");
        write_synthetic(&path, 1.0, 400);
        let whole = read_info(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let cut = dir.path().join("cut.mcap");
        std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
        let info = read_info(&cut).unwrap();
        assert!(info.damage.is_some());
        assert!(info.messages < whole.messages);
        assert_eq!(info.summary, None, "the summary comes last");
        assert!(info.to_string().contains("warning: the file ends early"));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn any_bytes_after_the_magic_give_info_or_an_error(tail in prop::collection::vec(any::<u8>(), 0..200)) {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("junk.mcap");
            let mut bytes = mcap::MAGIC.to_vec();
            bytes.extend(tail);
            std::fs::write(&path, bytes).unwrap();
            match read_info(&path) {
                Ok(info) => prop_assert!(!info.to_string().is_empty()),
                Err(e) => prop_assert!(!e.to_string().contains('\n')),
            }
        }
    }
}
