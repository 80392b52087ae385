//! A trial served while it runs to the Foxglove app over its WebSocket protocol (the cargo
//! feature `live`): the same topics as the MCAP file ([`TrialLogger`]), on the trial's clock
//! (the server's time is the trial's), paced to wall-clock time at a chosen speed, and
//! `/trial_result` (JSON) once it has ended.

use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use foxglove::websocket::{Capability, ChannelView, Client, ServerListener};
use foxglove::{Channel, Context, WebSocketServer, WebSocketServerHandle};

use super::{log_time_ns, FrameTick, ResultMessage, TrialLogger, TrialScene, VizError, SPEEDS};
use crate::study::{Tick, TrialObserver, TrialRecord};

/// How often the arm's shapes and the targets are sent again, trial seconds, for a viewer that
/// joined after the start.
pub const STATIC_EVERY_S: f64 = 1.0;

/// Messages queued per client: past that, a slow viewer loses the oldest ticks (and is
/// disconnected if its time messages back up); the trial never waits for it.
const BACKLOG: usize = 1 << 16;

/// Counts subscriptions, and wakes whoever waits for the first.
#[derive(Default)]
struct Subscriptions {
    count: Mutex<usize>,
    changed: Condvar,
}

impl ServerListener for Subscriptions {
    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        let mut n = self.count.lock().unwrap_or_else(|e| e.into_inner());
        *n += 1;
        self.changed.notify_all();
    }
}

/// A trial's live view: a WebSocket server on 127.0.0.1 and the trial's channels on it. As a
/// [`TrialObserver`] it sends each tick when the wall clock reaches it.
pub struct LiveView<'a> {
    /// The context the channels and the server share (the server holds it weakly).
    _context: Arc<Context>,
    server: Option<WebSocketServerHandle>,
    logger: TrialLogger<'a>,
    /// How the trial ended, sent once after its last tick (on the same queue as the ticks, so
    /// a client has every tick when it has this).
    result: Channel<ResultMessage>,
    subscriptions: Arc<Subscriptions>,
    speed: f64,
    /// The last tick's time, s.
    last_t_s: f64,
    /// The wall-clock time and trial time of the first tick.
    start: Option<(Instant, f64)>,
    /// When the shapes and targets were last sent, trial s.
    static_sent_s: f64,
}

impl<'a> LiveView<'a> {
    /// Serves `trial` on 127.0.0.1:`port` (0: any free port) at `speed` trial seconds per
    /// wall-clock second.
    pub fn serve(trial: &'a TrialScene<'a>, port: u16, speed: f64) -> Result<Self, VizError> {
        if !SPEEDS.contains(&speed) {
            return Err(VizError::Live(format!(
                "the speed must be from {} to {}, got {speed}",
                SPEEDS.start(),
                SPEEDS.end()
            )));
        }
        let ctx = Context::new();
        let logger = TrialLogger::new(&ctx, trial);
        let result = ctx.channel_builder("/trial_result").build();
        let subscriptions = Arc::new(Subscriptions::default());
        let server = WebSocketServer::new()
            .name("intent-teleop")
            .bind("127.0.0.1", port)
            .capabilities([Capability::Time])
            .message_backlog_size(BACKLOG)
            .listener(subscriptions.clone())
            .context(&ctx)
            .start_blocking()
            .map_err(|e| VizError::Live(format!("serving on 127.0.0.1:{port}: {e}")))?;
        Ok(Self {
            _context: ctx,
            server: Some(server),
            logger,
            result,
            subscriptions,
            speed,
            last_t_s: 0.0,
            start: None,
            static_sent_s: f64::NEG_INFINITY,
        })
    }

    /// The address to open in the Foxglove app, `ws://127.0.0.1:PORT`.
    pub fn address(&self) -> String {
        format!("ws://127.0.0.1:{}", self.port())
    }

    /// The port served on.
    pub fn port(&self) -> u16 {
        self.server.as_ref().map_or(0, WebSocketServerHandle::port)
    }

    /// A link that opens the Foxglove app on this connection.
    pub fn app_url(&self) -> String {
        self.server
            .as_ref()
            .map_or_else(String::new, |s| s.app_url().to_string())
    }

    /// Subscriptions so far, over every client.
    pub fn subscriptions(&self) -> usize {
        *self
            .subscriptions
            .count
            .lock()
            .unwrap_or_else(|e| e.into_inner())
    }

    /// Blocks until a client has subscribed to a topic, then lets its other subscriptions of
    /// the same moment arrive (a viewer subscribes to what its panels show, all at once).
    pub fn wait_for_subscriber(&self) {
        let mut n = self
            .subscriptions
            .count
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        while *n == 0 {
            n = self
                .subscriptions
                .changed
                .wait(n)
                .unwrap_or_else(|e| e.into_inner());
        }
        drop(n);
        std::thread::sleep(Duration::from_millis(250));
    }

    /// Stops serving once every client has disconnected, or after `linger` (the server drops
    /// what it has not yet sent when it stops).
    pub fn finish(mut self, linger: Duration) {
        if let Some(server) = self.server.take() {
            let until = Instant::now() + linger;
            while server.client_count() > 0 && Instant::now() < until {
                std::thread::sleep(Duration::from_millis(20));
            }
            server.stop().wait_blocking();
        }
    }

    /// Sends one tick once the wall clock reaches it.
    fn send(&mut self, frame: &FrameTick) -> Result<(), VizError> {
        let (wall0, t0) = *self.start.get_or_insert((Instant::now(), frame.t_s));
        let due = Duration::from_secs_f64(((frame.t_s - t0) / self.speed).max(0.0));
        let elapsed = wall0.elapsed();
        if due > elapsed {
            std::thread::sleep(due - elapsed);
        }
        let ns = log_time_ns(frame.t_s);
        self.last_t_s = frame.t_s;
        if let Some(server) = &self.server {
            server.broadcast_time(ns);
        }
        let again = frame.t_s - self.static_sent_s >= STATIC_EVERY_S;
        self.logger.log_tick(frame)?;
        if again {
            if self.static_sent_s.is_finite() {
                self.logger.log_arm(ns);
                self.logger.log_targets_again(ns);
            }
            self.static_sent_s = frame.t_s;
        }
        Ok(())
    }
}

impl TrialObserver for LiveView<'_> {
    fn observe_tick(&mut self, tick: &Tick) -> std::io::Result<()> {
        self.send(&FrameTick::of(tick))
            .map_err(std::io::Error::other)
    }

    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        self.result.log_with_time(
            &ResultMessage {
                t_s: self.last_t_s,
                success: trial.success,
                completion_time_s: trial.completion_time_s,
                target: trial.target.clone(),
                mode: trial.mode.to_string(),
            },
            log_time_ns(self.last_t_s),
        );
        Ok(())
    }
}

impl Drop for LiveView<'_> {
    fn drop(&mut self) {
        if let Some(server) = self.server.take() {
            server.stop().detach_all();
        }
    }
}
