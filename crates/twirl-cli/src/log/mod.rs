//! The run log: an MCAP file that Foxglove opens to show the hand and the bar in 3D and to
//! plot what the paper plots.
//!
//! The simulator hands each kept step to [`LogWriter::write_frame`] as a [`LogFrame`], a
//! plain snapshot of its own; [`Decimator`] picks the steps. Channels (protobuf messages
//! with their schemas, log time = simulated time; the foxglove.* ones are the Foxglove
//! SDK's own):
//!
//! | topic | schema | what |
//! | --- | --- | --- |
//! | `/scene` | `foxglove.SceneUpdate` | bar prism, finger links, fingertip cylinders, contact points, force arrows, friction cones |
//! | `/tf` | `foxglove.FrameTransforms` | world to `bar` and to each `finger N tip` |
//! | `/bar/pose` | `foxglove.PoseInFrame` | the bar's ground-truth pose in `world` |
//! | `/fingers/joints` | `twirl.FingerJoints` | joint angles, velocities, torques, which joints are at a limit |
//! | `/fingers/force` | `twirl.CommandedForce` | commanded force, spherical and Cartesian |
//! | `/contacts` | `twirl.Contacts` | normal and tangential force, force and friction angles, slip, the bar's rotation |
//! | `/gait` | `twirl.Gait` | phase, each finger's operation, regrasps |
//! | `/servo` | `twirl.ServoTiming` | execution time, jitter, overruns |
//! | `/tendons` | `twirl.Tendons` | tensions, from the first frame that has them |
//! | `/bar/estimate` | `foxglove.PoseInFrame` | the controller's estimate of the bar's pose from its joint sensors alone, beside `/bar/pose`, from the first frame that has one (the paper gait) |
//! | `/tactile` | `twirl.Tactile` | each fingertip's tactile report (place along and round the fingertip, its world point), the controller's only view of the contacts, from the first frame that has one (`--tactile`) |
//!
//! A frame is encoded once, as an [`EncodedFrame`]; with the `live` feature,
//! `live::LiveView` serves the same bytes over the Foxglove WebSocket protocol while the
//! run goes on, held to a [`Pace`].
//!
//! ```
//! use twirl_cli::log::{LogWriter, synthetic};
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("run.mcap");
//! let frames = synthetic::rotating_bar(1.0, 50, 2_000_000_000);
//! let mut log = LogWriter::create(&path, &serde_json::json!({ "mu": 0.5 }), false)?;
//! for frame in &frames {
//!     log.write_frame(frame)?;
//! }
//! let stats = log.finish(&synthetic::summary(1.0, &frames))?;
//! assert_eq!(stats.frames, 50);
//! let info = twirl_cli::log::info::read_info(&path)?;
//! assert_eq!(info.duration_ns(), 2_000_000_000);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod absent;
mod decimate;
mod frame;
pub(crate) mod geometry;
pub mod info;
mod interrupt;
#[cfg(feature = "live")]
pub mod live;
mod pace;
pub mod plots;
pub mod scene;
pub mod schema;
pub mod synthetic;
mod writer;

pub use absent::OrWhyNot;
pub use decimate::Decimator;
pub use frame::{
    BarFrame, CommandedForce, ContactFrame, FingerFrame, Fingertip, GaitFrame, JointFrame,
    LinkSegment, LogFrame, PoseFrame, RegraspFrame, SensedContact, ServoFrame, TactileFrame,
};
pub use interrupt::{InterruptError, interrupt_flag};
pub use pace::Pace;
pub use writer::{
    CHANNELS, CONFIG_METADATA, ChannelSpec, ESTIMATE_CHANNEL, EncodedFrame, LogError, LogStats,
    LogWriter, MESSAGE_ENCODING, OPTIONAL_CHANNELS, REGRASP_CHANNEL, SCHEMA_ENCODING,
    SUMMARY_METADATA, TACTILE_CHANNEL, TENDONS_CHANNEL, TWIRL_VERSION,
};

#[cfg(test)]
mod tests;
