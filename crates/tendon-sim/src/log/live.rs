//! The live view: the log's messages published on a Foxglove WebSocket server.

use super::{Sink, channels, nanos};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tendon_core::error::{Result, TendonError};

/// Channels of a live Foxglove server (a [`foxglove::Context`] with a WebSocket server as its
/// sink), paced at `speed` × wall-clock time from the first message.
pub struct Live {
    channels: Vec<Arc<foxglove::RawChannel>>,
    pub(super) speed: f64,
    start: Option<Instant>,
}

impl Live {
    /// Creates every channel of [`channels`] on `ctx`; messages of simulated time t are
    /// published no earlier than t / `speed` wall-clock seconds after the first.
    pub fn new(ctx: &Arc<foxglove::Context>, speed: f64) -> Result<Live> {
        let mut chans = Vec::new();
        for (topic, schema, enc) in channels() {
            let c = foxglove::ChannelBuilder::new(topic)
                .context(ctx)
                .schema(schema)
                .message_encoding(enc)
                .build_raw()
                .map_err(|e| TendonError::Solver(format!("Foxglove channel {topic}: {e}")))?;
            chans.push(c);
        }
        Ok(Live {
            channels: chans,
            speed,
            start: None,
        })
    }
}

impl Sink for Live {
    fn put(&mut self, ch: usize, t: f64, data: &[u8]) -> Result<()> {
        let start = *self.start.get_or_insert_with(Instant::now);
        if self.speed.is_finite() && self.speed > 0.0 {
            let due = start + Duration::from_secs_f64(t / self.speed);
            let now = Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            }
        }
        self.channels[ch].log_with_meta(
            data,
            foxglove::PartialMetadata {
                log_time: Some(nanos(t)),
            },
        );
        Ok(())
    }
}
