//! [`LiveView`]: the run served over the Foxglove WebSocket protocol while it simulates.
//!
//! The server is the Foxglove SDK's own. Every channel of the log is advertised with the
//! same schema, and every frame goes out as the same bytes the log gets, stamped with its
//! simulated time; the server also broadcasts that time (the protocol's `time`
//! capability), so Foxglove's clock follows the simulation. A client that connects
//! mid-run sees the run from then on: every `/scene` message carries the whole scene.

use std::fmt;
use std::net::SocketAddr;
use std::sync::Arc;

use foxglove::websocket::Capability;
use foxglove::{Context, PartialMetadata, RawChannel, WebSocketServer, WebSocketServerHandle};

use super::writer::{CHANNELS, ChannelSpec, EncodedFrame, OPTIONAL_CHANNELS};

/// The address `twirl sim --live` serves on when none is given.
pub const DEFAULT_LIVE_ADDR: &str = "127.0.0.1:8765";

/// The live view could not start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LiveError {
    addr: SocketAddr,
    detail: String,
}

impl fmt::Display for LiveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot serve on {}: {}", self.addr, self.detail)
    }
}

impl std::error::Error for LiveError {}

/// A Foxglove WebSocket server with the log's channels.
pub struct LiveView {
    context: Arc<Context>,
    server: Option<WebSocketServerHandle>,
    addr: SocketAddr,
    channels: Vec<Arc<RawChannel>>,
    /// The channels of [`OPTIONAL_CHANNELS`], each made with the first frame that has it.
    optional: [Option<Arc<RawChannel>>; OPTIONAL_CHANNELS.len()],
}

impl fmt::Debug for LiveView {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LiveView")
            .field("addr", &self.addr)
            .finish_non_exhaustive()
    }
}

impl LiveView {
    /// Serves on `addr` (port 0: any free port, see [`LiveView::addr`]).
    pub fn start(addr: SocketAddr) -> Result<Self, LiveError> {
        let error = |detail: String| LiveError { addr, detail };
        let context = Context::new();
        let server = WebSocketServer::new()
            .name(format!("twirl {}", super::TWIRL_VERSION))
            .bind(addr.ip().to_string(), addr.port())
            .capabilities([Capability::Time])
            .context(&context)
            .start_blocking()
            .map_err(|e| error(e.to_string()))?;
        let bound = SocketAddr::new(addr.ip(), server.port());
        let channels = CHANNELS
            .iter()
            .map(|spec| channel(&context, spec))
            .collect::<Result<_, _>>()
            .map_err(|e| error(e.to_string()))?;
        Ok(Self {
            context,
            server: Some(server),
            addr: bound,
            channels,
            optional: Default::default(),
        })
    }

    /// The address served on, with the port the system chose for port 0.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Sends one frame to every subscribed client.
    pub fn publish(&mut self, frame: &EncodedFrame) {
        let at = PartialMetadata::with_log_time(frame.time_ns);
        if let Some(server) = &self.server {
            server.broadcast_time(frame.time_ns);
        }
        for (channel, data) in self.channels.iter().zip(&frame.messages) {
            channel.log_with_meta(data, at);
        }
        for (k, data) in frame.optional.iter().enumerate() {
            let Some(data) = data else { continue };
            if self.optional[k].is_none() {
                // A topic registered once on a context of its own cannot clash.
                self.optional[k] = channel(&self.context, &OPTIONAL_CHANNELS[k]).ok();
            }
            if let Some(channel) = &self.optional[k] {
                channel.log_with_meta(data, at);
            }
        }
    }

    /// Closes the connections once what was sent has gone out.
    pub fn finish(mut self) {
        if let Some(server) = self.server.take() {
            server.stop().wait_blocking();
        }
    }
}

fn channel(
    context: &Arc<Context>,
    spec: &ChannelSpec,
) -> Result<Arc<RawChannel>, foxglove::FoxgloveError> {
    let schema = (spec.schema)();
    context
        .channel_builder(spec.topic)
        .message_encoding(schema.encoding.clone())
        .schema(schema)
        .build_raw()
}
