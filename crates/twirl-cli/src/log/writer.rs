//! [`LogWriter`]: a run's MCAP file, one [`LogFrame`] at a time.
//!
//! Zstd-compressed chunks of protobuf messages with their schemas (FileDescriptorSets, see
//! [`super::schema`]); log time and publish time are the frame's simulated time. A frame is
//! encoded once, as an [`EncodedFrame`], which the live view sends on as it is. The first
//! record after the header is the metadata record `twirl` (`version`, and `config`: the
//! whole configuration as a JSON string), so even a run cut short says what it was; [`LogWriter::finish`] adds the metadata record `summary`
//! (`json`: the run summary) and renames the file into place. An interrupted run is
//! finished the same way: stop simulating, call `finish` with the summary so far.
//! A writer dropped without `finish` leaves no file behind.
//!
//! Compression runs on the calling thread: the log is small and the simulator needs the
//! cores.

use std::collections::BTreeMap;
use std::fmt;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use foxglove::messages::{FrameTransforms, PoseInFrame, SceneUpdate};
use foxglove::{Encode, Schema};
use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, McapError, WriteOptions};
use serde::Serialize;

use super::frame::LogFrame;
use super::plots::{
    self, CommandedForce, Contacts, FingerJoints, Gait, Regrasp, ServoTiming, Tactile, Tendons,
};
use super::scene::{bar_estimate_message, bar_pose_message, scene_message, transforms_message};
use super::schema::{foxglove_schema, twirl_schema};
use crate::output::{OutputError, OutputFile};

/// The twirl version written into every log.
pub const TWIRL_VERSION: &str = env!("CARGO_PKG_VERSION");
/// Name of the metadata record holding the version and the configuration.
pub const CONFIG_METADATA: &str = "twirl";
/// Name of the metadata record holding the run summary.
pub const SUMMARY_METADATA: &str = "summary";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "protobuf";
/// Schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "protobuf";

/// A channel of the log: its topic and its schema.
#[derive(Debug, Clone, Copy)]
pub struct ChannelSpec {
    /// Topic.
    pub topic: &'static str,
    /// Its schema: Foxglove's for a well-known message, twirl's own otherwise.
    pub schema: fn() -> Schema,
}

impl ChannelSpec {
    /// The schema's name.
    pub fn schema_name(&self) -> String {
        (self.schema)().name
    }
}

/// The channels every log has, in the order they are registered.
pub const CHANNELS: [ChannelSpec; 8] = [
    ChannelSpec {
        topic: "/scene",
        schema: foxglove_schema::<SceneUpdate>,
    },
    ChannelSpec {
        topic: "/tf",
        schema: foxglove_schema::<FrameTransforms>,
    },
    ChannelSpec {
        topic: "/bar/pose",
        schema: foxglove_schema::<PoseInFrame>,
    },
    ChannelSpec {
        topic: "/fingers/joints",
        schema: twirl_schema::<FingerJoints>,
    },
    ChannelSpec {
        topic: "/fingers/force",
        schema: twirl_schema::<CommandedForce>,
    },
    ChannelSpec {
        topic: "/contacts",
        schema: twirl_schema::<Contacts>,
    },
    ChannelSpec {
        topic: "/gait",
        schema: twirl_schema::<Gait>,
    },
    ChannelSpec {
        topic: "/servo",
        schema: twirl_schema::<ServoTiming>,
    },
];

/// The channel added with the first frame that has tendon tensions.
pub const TENDONS_CHANNEL: ChannelSpec = ChannelSpec {
    topic: "/tendons",
    schema: twirl_schema::<Tendons>,
};

/// The channel added with the first frame that has the controller's pose estimate.
pub const ESTIMATE_CHANNEL: ChannelSpec = ChannelSpec {
    topic: "/bar/estimate",
    schema: foxglove_schema::<PoseInFrame>,
};

/// The channel added with the first frame that has a tactile report.
pub const TACTILE_CHANNEL: ChannelSpec = ChannelSpec {
    topic: "/tactile",
    schema: twirl_schema::<Tactile>,
};

/// The channel added with the first frame after a regrasp completes.
pub const REGRASP_CHANNEL: ChannelSpec = ChannelSpec {
    topic: "/gait/regrasp",
    schema: twirl_schema::<Regrasp>,
};

/// The channels a run has only when its frames carry them, each registered with the
/// first frame that does (a run without tendons has no `/tendons`, rather than empty
/// messages).
pub const OPTIONAL_CHANNELS: [ChannelSpec; 4] = [
    TENDONS_CHANNEL,
    ESTIMATE_CHANNEL,
    TACTILE_CHANNEL,
    REGRASP_CHANNEL,
];

/// One frame's messages, encoded: one a channel of [`CHANNELS`] in that order, then
/// those of [`OPTIONAL_CHANNELS`] the frame has.
#[derive(Debug, Clone, PartialEq)]
pub struct EncodedFrame {
    /// The frame's simulated time, ns.
    pub time_ns: u64,
    /// The messages of [`CHANNELS`], in order.
    pub messages: [Vec<u8>; CHANNELS.len()],
    /// The messages of [`OPTIONAL_CHANNELS`], in order, where the frame has them.
    pub optional: [Option<Vec<u8>>; OPTIONAL_CHANNELS.len()],
}

impl EncodedFrame {
    /// Encodes every message of `frame`.
    pub fn of(frame: &LogFrame) -> Result<Self, LogError> {
        Ok(Self {
            time_ns: frame.time_ns,
            messages: [
                encode(&scene_message(frame))?,
                encode(&transforms_message(frame))?,
                encode(&bar_pose_message(frame))?,
                encode(&plots::joints_message(frame))?,
                encode(&plots::force_message(frame))?,
                encode(&plots::contacts_message(frame))?,
                encode(&plots::gait_message(frame))?,
                encode(&plots::servo_message(frame))?,
            ],
            optional: [
                plots::tendons_message(frame)
                    .map(|m| encode(&m))
                    .transpose()?,
                bar_estimate_message(frame)
                    .map(|m| encode(&m))
                    .transpose()?,
                plots::tactile_message(frame)
                    .map(|m| encode(&m))
                    .transpose()?,
                plots::regrasp_message(frame)
                    .map(|m| encode(&m))
                    .transpose()?,
            ],
        })
    }

    /// Each message with its channel, the optional ones last.
    pub fn iter(&self) -> impl Iterator<Item = (&ChannelSpec, &[u8])> {
        CHANNELS
            .iter()
            .zip(self.messages.iter().map(Vec::as_slice))
            .chain(
                OPTIONAL_CHANNELS
                    .iter()
                    .zip(&self.optional)
                    .filter_map(|(spec, m)| m.as_deref().map(|m| (spec, m))),
            )
    }
}

fn encode<M: Encode>(message: &M) -> Result<Vec<u8>, LogError> {
    let mut data = Vec::with_capacity(message.encoded_len().unwrap_or(256));
    message
        .encode(&mut data)
        .map_err(|e| LogError::EncodeMessage {
            schema: M::get_schema().map(|s| s.name).unwrap_or_default(),
            detail: e.to_string(),
        })?;
    Ok(data)
}

/// Why the log could not be written.
#[derive(Debug)]
pub enum LogError {
    /// Opening or renaming the output file failed, or it exists and `force` was not given.
    Output(OutputError),
    /// The MCAP writer failed.
    Mcap {
        /// The log's path.
        path: PathBuf,
        /// What failed.
        source: McapError,
    },
    /// A message could not be encoded.
    EncodeMessage {
        /// The message's schema name.
        schema: String,
        /// Why.
        detail: String,
    },
    /// The configuration or the summary could not be encoded as JSON.
    Encode {
        /// What was being encoded.
        what: &'static str,
        /// Why.
        source: serde_json::Error,
    },
    /// A frame's time is earlier than the previous frame's.
    TimeWentBack {
        /// Time of the previous frame, ns.
        previous_ns: u64,
        /// Time of the rejected frame, ns.
        time_ns: u64,
    },
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Output(e) => e.fmt(f),
            Self::Mcap { path, source } => write!(f, "cannot write {}: {source}", path.display()),
            Self::EncodeMessage { schema, detail } => {
                write!(f, "cannot encode a {schema} message: {detail}")
            }
            Self::Encode { what, source } => {
                write!(f, "cannot encode the {what} as JSON: {source}")
            }
            Self::TimeWentBack {
                previous_ns,
                time_ns,
            } => write!(
                f,
                "log frame time_ns = {time_ns} is earlier than the previous frame's {previous_ns}"
            ),
        }
    }
}

impl std::error::Error for LogError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Output(e) => Some(e),
            Self::Mcap { source, .. } => Some(source),
            Self::Encode { source, .. } => Some(source),
            Self::EncodeMessage { .. } | Self::TimeWentBack { .. } => None,
        }
    }
}

impl From<OutputError> for LogError {
    fn from(e: OutputError) -> Self {
        Self::Output(e)
    }
}

/// What a finished log holds.
#[derive(Debug, Clone, PartialEq)]
pub struct LogStats {
    /// Where it was written.
    pub path: PathBuf,
    /// Frames written.
    pub frames: u64,
    /// Messages written.
    pub messages: u64,
    /// Simulated time from the first frame to the last, ns.
    pub duration_ns: u64,
}

/// An MCAP log being written.
pub struct LogWriter {
    mcap: mcap::Writer<BufWriter<OutputFile>>,
    path: PathBuf,
    channels: [u16; CHANNELS.len()],
    optional: [Option<u16>; OPTIONAL_CHANNELS.len()],
    first_ns: Option<u64>,
    last_ns: Option<u64>,
    frames: u64,
    messages: u64,
}

impl fmt::Debug for LogWriter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LogWriter")
            .field("path", &self.path)
            .field("frames", &self.frames)
            .finish_non_exhaustive()
    }
}

impl LogWriter {
    /// Starts a log at `path` recording `config`; refuses an existing `path` unless `force`.
    pub fn create(path: &Path, config: &impl Serialize, force: bool) -> Result<Self, LogError> {
        let config = serde_json::to_string(config).map_err(|source| LogError::Encode {
            what: "configuration",
            source,
        })?;
        let output = OutputFile::create(path, force)?;
        let mcap_error = |source| LogError::Mcap {
            path: path.to_path_buf(),
            source,
        };
        let mut mcap = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .compression_threads(0)
            .library(format!(
                "twirl {TWIRL_VERSION} / {}",
                mcap::LIBRARY_IDENTIFIER
            ))
            .create(BufWriter::new(output))
            .map_err(mcap_error)?;
        mcap.write_metadata(&Metadata {
            name: CONFIG_METADATA.to_owned(),
            metadata: BTreeMap::from([
                ("version".to_owned(), TWIRL_VERSION.to_owned()),
                ("config".to_owned(), config),
            ]),
        })
        .map_err(mcap_error)?;
        let mut channels = [0; CHANNELS.len()];
        for (id, spec) in channels.iter_mut().zip(&CHANNELS) {
            *id = add_channel(&mut mcap, spec).map_err(mcap_error)?;
        }
        Ok(Self {
            mcap,
            path: path.to_path_buf(),
            channels,
            optional: [None; OPTIONAL_CHANNELS.len()],
            first_ns: None,
            last_ns: None,
            frames: 0,
            messages: 0,
        })
    }

    /// Where the log will be.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Writes one frame to every channel; frames must come in time order (equal times
    /// allowed).
    pub fn write_frame(&mut self, frame: &LogFrame) -> Result<(), LogError> {
        self.write_encoded(&EncodedFrame::of(frame)?)
    }

    /// Writes one frame already encoded, as [`LogWriter::write_frame`] does.
    pub fn write_encoded(&mut self, frame: &EncodedFrame) -> Result<(), LogError> {
        let t = frame.time_ns;
        if let Some(previous_ns) = self.last_ns
            && t < previous_ns
        {
            return Err(LogError::TimeWentBack {
                previous_ns,
                time_ns: t,
            });
        }
        let channels = self.channels;
        for (&id, data) in channels.iter().zip(&frame.messages) {
            self.message(id, t, data)?;
        }
        for (k, data) in frame.optional.iter().enumerate() {
            let Some(data) = data else { continue };
            let id = match self.optional[k] {
                Some(id) => id,
                None => {
                    let id = add_channel(&mut self.mcap, &OPTIONAL_CHANNELS[k])
                        .map_err(|source| self.mcap_error(source))?;
                    *self.optional[k].insert(id)
                }
            };
            self.message(id, t, data)?;
        }
        self.first_ns.get_or_insert(t);
        self.last_ns = Some(t);
        self.frames += 1;
        Ok(())
    }

    /// Writes the summary, completes the file and renames it into place.
    pub fn finish(mut self, summary: &impl Serialize) -> Result<LogStats, LogError> {
        let summary = serde_json::to_string(summary).map_err(|source| LogError::Encode {
            what: "run summary",
            source,
        })?;
        self.mcap
            .write_metadata(&Metadata {
                name: SUMMARY_METADATA.to_owned(),
                metadata: BTreeMap::from([("json".to_owned(), summary)]),
            })
            .map_err(|source| self.mcap_error(source))?;
        self.mcap
            .finish()
            .map_err(|source| self.mcap_error(source))?;
        let stats = LogStats {
            path: self.path.clone(),
            frames: self.frames,
            messages: self.messages,
            duration_ns: match (self.first_ns, self.last_ns) {
                (Some(first), Some(last)) => last - first,
                _ => 0,
            },
        };
        let output = self
            .mcap
            .into_inner()
            .into_inner()
            .map_err(|e| OutputError::Io {
                path: stats.path.clone(),
                source: e.into_error(),
            })?;
        output.persist()?;
        Ok(stats)
    }

    fn message(&mut self, channel_id: u16, time_ns: u64, data: &[u8]) -> Result<(), LogError> {
        let header = MessageHeader {
            channel_id,
            // Wraps after 4 billion messages, as MCAP's 32-bit sequence does.
            sequence: self.messages as u32,
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.mcap
            .write_to_known_channel(&header, data)
            .map_err(|source| self.mcap_error(source))?;
        self.messages += 1;
        Ok(())
    }

    fn mcap_error(&self, source: McapError) -> LogError {
        LogError::Mcap {
            path: self.path.clone(),
            source,
        }
    }
}

fn add_channel<W: std::io::Write + std::io::Seek>(
    mcap: &mut mcap::Writer<W>,
    spec: &ChannelSpec,
) -> Result<u16, McapError> {
    let schema = (spec.schema)();
    let schema_id = mcap.add_schema(&schema.name, &schema.encoding, &schema.data)?;
    mcap.add_channel(schema_id, spec.topic, MESSAGE_ENCODING, &BTreeMap::new())
}
