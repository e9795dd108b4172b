//! The log of a run: an MCAP file that opens in Foxglove with a 3-D view and plots, and the same
//! messages served live over the Foxglove WebSocket protocol.
//!
//! Foxglove topics (protobuf, the official schemas of the `foxglove` SDK crate; log and publish
//! times = simulated time):
//! - `/tf` (`foxglove.FrameTransforms`): the pose of every body in the frame `palm`, every
//!   `viz_every` control steps; frame ids are the body names with `/` replaced by `_`;
//! - `/scene` (`foxglove.SceneUpdate`), every `viz_every` control steps: the phalanges
//!   (cylinders), fingerpads and the object (spheres) and the palm saddles, frame-locked to the
//!   body frames; entity `tendons` with one line strip per tendon through its routing points
//!   (palm sheath, sheaths, anchor), coloured by its mean actual tension over the control period
//!   ([`tension_color`]); entity `contacts` with one arrow per active connection (mean force
//!   over the period on body k at its contact point, [`ARROW_M_PER_N`]); entity `reference` with
//!   the whole reference trajectory of the object barycentre as a line strip;
//! - `/object/reference/pose`, `/object/actual/pose` (`foxglove.PoseInFrame`, frame `palm`),
//!   every `viz_every` control steps: the 3-D panel draws their history as the two paths.
//!
//! Own topics (JSON with complete JSON schemas, every control step):
//! - `/object/reference`, `/object/actual`: `{timestamp, position {x,y,z}, orientation {x,y,z,w}}`
//!   (`actual` also `velocity`, `angular_velocity`, {P});
//! - `/tendons`: `{timestamp, tensions [all r commanded], actual [means over the period]}`;
//! - `/contacts`: `{timestamp, contacts: [{name, force [mean actual components in {C_i}],
//!   commanded [the f of (35)], sigma [σ₁, σ₂, σ₃ of Table I], world_force, world_moment}]}`
//!   (world force and moment about the barycentre of body k, {P}, means over the period);
//! - `/optimizer`: `{timestamp, status, iterations, cost, max_sigma}`.
//!
//! The hand: the attachment `hand.toml` (the description simulated) and the metadata record
//! `hand` ([`hand_metadata`]: object mass and inertia, gravity, μ per connection, tendon bounds,
//! control and dynamics periods).
//!
//! Reproducibility: the file contains only simulated quantities (no wall-clock time, no host
//! names), messages in a fixed order, single-threaded chunk compression (LZ4 by default), so
//! identical inputs give byte-identical files. The wall-clock figures are reported only in the JSON summary.

use super::hand::Hand;
use super::record::{Frame, SimResult, StepRecord};
use foxglove::Encode;
use foxglove::messages as fx;
use mcap::records::MessageHeader;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;
use std::sync::Arc;
use std::time::{Duration, Instant};
use tendon_core::error::{Result, TendonError};

/// Length of a contact-force arrow per newton of force (m/N): 1 mm per N.
pub const ARROW_M_PER_N: f64 = 0.001;

/// Forces below this (N) draw no arrow: the connection is not active.
pub const ACTIVE_FORCE_N: f64 = 1e-6;

/// Chunk compression of the MCAP file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compression {
    /// Uncompressed chunks.
    None,
    /// LZ4 frames (the library's default level): the default, chosen by measurement (the
    /// README's log size and speed table): the logging thread stays cheaper than the loop.
    #[default]
    Lz4,
    /// Zstandard (single-threaded, the library's default level 3): smaller files, but its
    /// compression alone costs the logging thread about as much as the whole loop.
    Zstd,
}

impl Compression {
    /// Parses `none`, `lz4` or `zstd`.
    pub fn parse(s: &str) -> Option<Compression> {
        match s {
            "none" => Some(Compression::None),
            "lz4" => Some(Compression::Lz4),
            "zstd" => Some(Compression::Zstd),
            _ => None,
        }
    }
}

/// Options of the log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOptions {
    /// Write `/tf`, `/scene` and the poses every this many control steps (≥ 1).
    pub viz_every: usize,
    /// Chunk compression.
    pub compression: Compression,
    /// The hand description as TOML text, for the attachment `hand.toml`; when `None` the
    /// description is serialized from the hand's [`super::hand::HandSpec`].
    pub hand_toml: Option<String>,
}

impl Default for LogOptions {
    fn default() -> Self {
        LogOptions {
            viz_every: 10,
            compression: Compression::default(),
            hand_toml: None,
        }
    }
}

const TIME: &str = r#"{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}}"#;
const VEC3: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}}"#;
const QUAT: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}"#;
const ARR: &str = r#"{"type":"array","items":{"type":"number"}}"#;

fn pose_schema(title: &str, extra: &str) -> String {
    format!(
        r#"{{"title":"{title}","type":"object","properties":{{"timestamp":{TIME},"position":{VEC3},"orientation":{QUAT}{extra}}}}}"#
    )
}

/// Every channel of the log: topic, schema (name, encoding, data) and message encoding, in the
/// order of their channel ids.
pub fn channels() -> Vec<(&'static str, foxglove::Schema, &'static str)> {
    let fox = |topic, s: Option<foxglove::Schema>| (topic, s.expect("official schema"), "protobuf");
    let json = |topic, name: &str, text: String| {
        (
            topic,
            foxglove::Schema::new(name, "jsonschema", text.into_bytes()),
            "json",
        )
    };
    vec![
        fox("/tf", fx::FrameTransforms::get_schema()),
        fox("/scene", fx::SceneUpdate::get_schema()),
        fox("/object/reference/pose", fx::PoseInFrame::get_schema()),
        fox("/object/actual/pose", fx::PoseInFrame::get_schema()),
        json(
            "/object/reference",
            "tendon.ObjectPose",
            pose_schema("tendon.ObjectPose", ""),
        ),
        json(
            "/object/actual",
            "tendon.ObjectState",
            pose_schema(
                "tendon.ObjectState",
                &format!(r#","velocity":{VEC3},"angular_velocity":{VEC3}"#),
            ),
        ),
        json(
            "/tendons",
            "tendon.Tensions",
            format!(
                r#"{{"title":"tendon.Tensions","type":"object","properties":{{"timestamp":{TIME},"tensions":{ARR},"actual":{ARR}}}}}"#
            ),
        ),
        json(
            "/contacts",
            "tendon.Contacts",
            format!(
                r#"{{"title":"tendon.Contacts","type":"object","properties":{{"timestamp":{TIME},"contacts":{{"type":"array","items":{{"type":"object","properties":{{"name":{{"type":"string"}},"force":{ARR},"commanded":{ARR},"sigma":{ARR},"world_force":{ARR},"world_moment":{ARR}}}}}}}}}}}"#
            ),
        ),
        json(
            "/optimizer",
            "tendon.Optimizer",
            format!(
                r#"{{"title":"tendon.Optimizer","type":"object","properties":{{"timestamp":{TIME},"status":{{"type":"string"}},"iterations":{{"type":"integer"}},"cost":{{"type":"number"}},"max_sigma":{{"type":"number"}}}}}}"#
            ),
        ),
    ]
}

const TF: usize = 0;
const SCENE: usize = 1;
const REF_POSE: usize = 2;
const ACT_POSE: usize = 3;
const OREF: usize = 4;
const OACT: usize = 5;
const TENDONS: usize = 6;
const CONTACTS: usize = 7;
const OPTIMIZER: usize = 8;

fn nanos(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

/// Frame id of a body name.
pub fn frame_id(name: &str) -> String {
    name.replace('/', "_")
}

/// Colour of a tendon line strip for the tension `t` (N): linear from blue (0 N) through
/// purple to red at `t_max` (the hand's upper tension bound), clamped; opaque.
pub fn tension_color(t: f64, t_max: f64) -> [f64; 4] {
    let c = (t / t_max).clamp(0.0, 1.0);
    [c, 0.15, 1.0 - c, 1.0]
}

/// The metadata record `hand`: what was simulated, values as text (numbers in Rust's shortest
/// round-trip form, vectors as JSON arrays).
pub fn hand_metadata(hand: &Hand) -> BTreeMap<String, String> {
    let s = &hand.spec;
    let obj = &hand.bodies[hand.object];
    let arr = |v: &[f64]| {
        let parts: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        format!("[{}]", parts.join(", "))
    };
    let mut m = BTreeMap::new();
    m.insert("object_mass_kg".into(), format!("{:?}", obj.mass));
    m.insert("object_inertia_kg_m2".into(), arr(obj.inertia.as_slice()));
    m.insert("object_radius_m".into(), format!("{:?}", obj.radius));
    m.insert("gravity_m_s2".into(), arr(&s.gravity));
    for c in &hand.connections {
        m.insert(format!("mu.{}", c.name), format!("{:?}", c.params.mu));
    }
    m.insert("tendon_t_min_n".into(), format!("{:?}", s.tendons.t_min));
    m.insert("tendon_t_max_n".into(), format!("{:?}", s.tendons.t_max));
    m.insert(
        "tendon_stiffness_n_m".into(),
        format!("{:?}", s.tendons.stiffness),
    );
    m.insert("tendons".into(), hand.tendons.len().to_string());
    m.insert("fingers".into(), s.finger.count.to_string());
    m.insert(
        "control_period_s".into(),
        format!("{:?}", 1.0 / s.control.rate_hz),
    );
    m.insert(
        "dynamics_period_s".into(),
        format!(
            "{:?}",
            1.0 / (s.control.rate_hz * s.control.substeps as f64)
        ),
    );
    m
}

fn stamp(t: f64) -> fx::Timestamp {
    let n = nanos(t);
    fx::Timestamp::new((n / 1_000_000_000) as u32, (n % 1_000_000_000) as u32)
}

fn fv3(v: &Vector3<f64>) -> fx::Vector3 {
    fx::Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn fp3(v: &Vector3<f64>) -> fx::Point3 {
    fx::Point3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn fquat(q: &UnitQuaternion<f64>) -> fx::Quaternion {
    fx::Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn fcolor(c: [f64; 4]) -> fx::Color {
    fx::Color {
        r: c[0],
        g: c[1],
        b: c[2],
        a: c[3],
    }
}

fn fpose(p: &Vector3<f64>, q: &UnitQuaternion<f64>) -> fx::Pose {
    fx::Pose {
        position: Some(fv3(p)),
        orientation: Some(fquat(q)),
    }
}

#[derive(Serialize)]
struct JTime {
    sec: u64,
    nsec: u64,
}

fn jtime(t: f64) -> JTime {
    let n = nanos(t);
    JTime {
        sec: n / 1_000_000_000,
        nsec: n % 1_000_000_000,
    }
}

#[derive(Serialize)]
struct JV3 {
    x: f64,
    y: f64,
    z: f64,
}

fn jv3(v: &Vector3<f64>) -> JV3 {
    JV3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

#[derive(Serialize)]
struct JQuat {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

fn jquat(q: &UnitQuaternion<f64>) -> JQuat {
    JQuat {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

#[derive(Serialize)]
struct JPose {
    timestamp: JTime,
    position: JV3,
    orientation: JQuat,
}

#[derive(Serialize)]
struct JState {
    timestamp: JTime,
    position: JV3,
    orientation: JQuat,
    velocity: JV3,
    angular_velocity: JV3,
}

#[derive(Serialize)]
struct JTensions<'a> {
    timestamp: JTime,
    tensions: &'a [f64],
    actual: &'a [f64],
}

#[derive(Serialize)]
struct JContact<'a> {
    name: &'a str,
    force: &'a [f64],
    commanded: &'a [f64],
    sigma: [f64; 3],
    world_force: [f64; 3],
    world_moment: [f64; 3],
}

#[derive(Serialize)]
struct JContacts<'a> {
    timestamp: JTime,
    contacts: Vec<JContact<'a>>,
}

#[derive(Serialize)]
struct JOptimizer {
    timestamp: JTime,
    status: &'static str,
    iterations: usize,
    cost: f64,
    max_sigma: f64,
}

/// Where encoded messages go: an MCAP file and/or a live server.
trait Sink: Send {
    fn put(&mut self, channel: usize, t: f64, data: &[u8]) -> Result<()>;
}

fn mcap_err(e: mcap::McapError) -> TendonError {
    TendonError::Solver(format!("MCAP writer: {e}"))
}

struct McapSink {
    w: mcap::Writer<Cursor<Vec<u8>>>,
    ids: Vec<u16>,
    seq: Vec<u32>,
}

impl McapSink {
    fn new(hand: &Hand, opts: &LogOptions) -> Result<McapSink> {
        let compression = match opts.compression {
            Compression::None => None,
            Compression::Lz4 => Some(mcap::Compression::Lz4),
            Compression::Zstd => Some(mcap::Compression::Zstd),
        };
        let mut w = mcap::WriteOptions::new()
            .compression(compression)
            .compression_threads(0)
            .create(Cursor::new(Vec::new()))
            .map_err(mcap_err)?;
        let toml_text = match &opts.hand_toml {
            Some(t) => t.clone(),
            None => toml::to_string(&hand.spec)
                .map_err(|e| TendonError::Solver(format!("hand TOML: {e}")))?,
        };
        w.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: "hand.toml".into(),
            media_type: "application/toml".into(),
            data: Cow::Borrowed(toml_text.as_bytes()),
        })
        .map_err(mcap_err)?;
        w.write_metadata(&mcap::records::Metadata {
            name: "hand".into(),
            metadata: hand_metadata(hand),
        })
        .map_err(mcap_err)?;
        let mut ids = Vec::new();
        let none = BTreeMap::new();
        for (topic, schema, enc) in channels() {
            let sid = w
                .add_schema(&schema.name, &schema.encoding, &schema.data)
                .map_err(mcap_err)?;
            ids.push(w.add_channel(sid, topic, enc, &none).map_err(mcap_err)?);
        }
        let seq = vec![0; ids.len()];
        Ok(McapSink { w, ids, seq })
    }

    fn finish(mut self) -> Result<Vec<u8>> {
        self.w.finish().map_err(mcap_err)?;
        Ok(self.w.into_inner().into_inner())
    }
}

impl Sink for McapSink {
    fn put(&mut self, ch: usize, t: f64, data: &[u8]) -> Result<()> {
        self.seq[ch] += 1;
        let header = MessageHeader {
            channel_id: self.ids[ch],
            sequence: self.seq[ch],
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        self.w
            .write_to_known_channel(&header, data)
            .map_err(mcap_err)
    }
}

/// Channels of a live Foxglove server (a [`foxglove::Context`] with a WebSocket server as its
/// sink), paced at `speed` × wall-clock time from the first message.
pub struct Live {
    channels: Vec<Arc<foxglove::RawChannel>>,
    speed: f64,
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

/// The streaming encoder of a run: fed one frame (and its step record) at a time, on the
/// logging thread or from a finished [`SimResult`].
pub struct Logger {
    hand: Hand,
    offsets: Vec<usize>,
    names: Vec<String>,
    reference_path: Vec<fx::Point3>,
    viz: usize,
    mcap: Option<McapSink>,
    live: Option<Live>,
    buf: Vec<u8>,
    busy: Duration,
}

/// What a finished [`Logger`] hands back.
#[derive(Debug, Clone, PartialEq)]
pub struct LogOutput {
    /// The MCAP file (when one was asked for).
    pub mcap: Option<Vec<u8>>,
    /// Wall-clock time spent encoding and writing (s).
    pub busy_s: f64,
}

impl Logger {
    /// A logger of `hand` (connection offsets `offsets` into f̄, reference barycentre path
    /// `reference` at every control step from t = 0), writing an MCAP file when `mcap` and
    /// publishing to `live` when given.
    pub fn new(
        hand: &Hand,
        offsets: &[usize],
        reference: &[Vector3<f64>],
        opts: &LogOptions,
        mcap: bool,
        live: Option<Live>,
    ) -> Result<Logger> {
        let t0 = Instant::now();
        let viz = opts.viz_every.max(1);
        let reference_path = reference_points(reference);
        let mcap = if mcap {
            Some(McapSink::new(hand, opts)?)
        } else {
            None
        };
        Ok(Logger {
            hand: hand.clone(),
            offsets: offsets.to_vec(),
            names: hand.bodies.iter().map(|b| frame_id(&b.name)).collect(),
            reference_path,
            viz,
            mcap,
            live,
            buf: Vec::with_capacity(1 << 14),
            busy: t0.elapsed(),
        })
    }

    fn emit(&mut self, ch: usize, t: f64) -> Result<()> {
        if let Some(m) = &mut self.mcap {
            m.put(ch, t, &self.buf)?;
        }
        if let Some(l) = &mut self.live {
            l.put(ch, t, &self.buf)?;
        }
        Ok(())
    }

    fn proto(&mut self, ch: usize, t: f64, msg: &impl Encode) -> Result<()> {
        self.buf.clear();
        msg.encode(&mut self.buf)
            .map_err(|e| TendonError::Solver(format!("protobuf encoding: {e}")))?;
        self.emit(ch, t)
    }

    fn json(&mut self, ch: usize, t: f64, msg: &impl Serialize) -> Result<()> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg)
            .map_err(|e| TendonError::Solver(e.to_string()))?;
        self.emit(ch, t)
    }

    /// Logs control step `n`: `frame` holds the body poses at its time, `rec` the record of the
    /// control period ending there (`None` for the initial frame, n = 0).
    pub fn step(&mut self, n: usize, frame: &Frame, rec: Option<&StepRecord>) -> Result<()> {
        let t0 = Instant::now();
        let t = frame.t;
        if n.is_multiple_of(self.viz) {
            let tf = fx::FrameTransforms {
                transforms: frame
                    .poses
                    .iter()
                    .zip(&self.names)
                    .map(|(p, name)| fx::FrameTransform {
                        timestamp: Some(stamp(t)),
                        parent_frame_id: "palm".into(),
                        child_frame_id: name.clone(),
                        translation: Some(fv3(&p.translation.vector)),
                        rotation: Some(fquat(&p.rotation)),
                    })
                    .collect(),
            };
            self.proto(TF, t, &tf)?;
            let scene = scene_update(&self.hand, frame, rec, &self.reference_path);
            self.proto(SCENE, t, &scene)?;
            let obj = self.hand.object;
            let q0 = self.hand.initial[obj].rotation;
            let (rpos, apos, aq) = match rec {
                Some(r) => (r.reference, r.position, r.orientation),
                None => {
                    let p = frame.poses[obj];
                    (p.translation.vector, p.translation.vector, p.rotation)
                }
            };
            let pose = |p: &Vector3<f64>, q: &UnitQuaternion<f64>| fx::PoseInFrame {
                timestamp: Some(stamp(t)),
                frame_id: "palm".into(),
                pose: Some(fpose(p, q)),
            };
            self.proto(REF_POSE, t, &pose(&rpos, &q0))?;
            self.proto(ACT_POSE, t, &pose(&apos, &aq))?;
        }
        if let Some(r) = rec {
            let q0 = self.hand.initial[self.hand.object].rotation;
            self.json(
                OREF,
                t,
                &JPose {
                    timestamp: jtime(t),
                    position: jv3(&r.reference),
                    orientation: jquat(&q0),
                },
            )?;
            self.json(
                OACT,
                t,
                &JState {
                    timestamp: jtime(t),
                    position: jv3(&r.position),
                    orientation: jquat(&r.orientation),
                    velocity: jv3(&r.velocity),
                    angular_velocity: jv3(&r.angular_velocity),
                },
            )?;
            self.json(
                TENDONS,
                t,
                &JTensions {
                    timestamp: jtime(t),
                    tensions: &r.tensions,
                    actual: &r.actual_tensions,
                },
            )?;
            let hand = &self.hand;
            let contacts = JContacts {
                timestamp: jtime(t),
                contacts: hand
                    .connections
                    .iter()
                    .enumerate()
                    .map(|(ci, c)| {
                        let o = self.offsets[ci];
                        let m = c.kind.components();
                        let (f, mo) = (&r.world_force[ci], &r.world_moment[ci]);
                        JContact {
                            name: &c.name,
                            force: &r.forces[o..o + m],
                            commanded: &r.commanded[o..o + m],
                            sigma: r.sigma[ci],
                            world_force: [f.x, f.y, f.z],
                            world_moment: [mo.x, mo.y, mo.z],
                        }
                    })
                    .collect(),
            };
            self.buf.clear();
            serde_json::to_writer(&mut self.buf, &contacts)
                .map_err(|e| TendonError::Solver(e.to_string()))?;
            self.emit(CONTACTS, t)?;
            self.json(
                OPTIMIZER,
                t,
                &JOptimizer {
                    timestamp: jtime(t),
                    status: r.status,
                    iterations: r.iterations,
                    cost: r.cost,
                    max_sigma: r.max_sigma_commanded,
                },
            )?;
        }
        self.busy += t0.elapsed();
        Ok(())
    }

    /// Publishes every further message to the live server at once, without waiting for its
    /// wall-clock time (the run was interrupted).
    pub fn stop_pacing(&mut self) {
        if let Some(l) = &mut self.live {
            l.speed = f64::INFINITY;
        }
    }

    /// Finishes the file (when one was asked for).
    pub fn finish(self) -> Result<LogOutput> {
        let t0 = Instant::now();
        let mcap = match self.mcap {
            Some(m) => Some(m.finish()?),
            None => None,
        };
        Ok(LogOutput {
            mcap,
            busy_s: (self.busy + t0.elapsed()).as_secs_f64(),
        })
    }
}

/// The reference path as the scene draws it: at most about 120 points of `reference` (the
/// barycentre at every control step), the last one always included.
pub fn reference_points(reference: &[Vector3<f64>]) -> Vec<fx::Point3> {
    let stride = reference.len().div_ceil(120).max(1);
    let mut path: Vec<fx::Point3> = reference.iter().step_by(stride).map(fp3).collect();
    if let Some(last) = reference.last()
        && !(reference.len() - 1).is_multiple_of(stride)
    {
        path.push(fp3(last));
    }
    path
}

/// The `/scene` message of a frame (`rec`: the record of the period ending there, `None` at
/// t = 0; `reference_path` from [`reference_points`]).
pub fn scene_update(
    hand: &Hand,
    frame: &Frame,
    rec: Option<&StepRecord>,
    reference_path: &[fx::Point3],
) -> fx::SceneUpdate {
    {
        let t = frame.t;
        let ident = fx::Pose {
            position: Some(fx::Vector3::default()),
            orientation: Some(fx::Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        };
        let entity = |frame_id: String, id: String, frame_locked: bool| fx::SceneEntity {
            timestamp: Some(stamp(t)),
            frame_id,
            id,
            lifetime: Some(fx::Duration::new(0, 0)),
            frame_locked,
            ..Default::default()
        };
        let sphere = |pos: Vector3<f64>, d: f64, c: [f64; 4]| fx::SpherePrimitive {
            pose: Some(fx::Pose {
                position: Some(fv3(&pos)),
                orientation: ident.orientation,
            }),
            size: Some(fx::Vector3 { x: d, y: d, z: d }),
            color: Some(fcolor(c)),
        };
        let mut entities = Vec::new();
        for (j, b) in hand.bodies.iter().enumerate() {
            let mut e = entity(frame_id(&b.name), b.name.clone(), true);
            if j == hand.object {
                e.spheres.push(sphere(
                    Vector3::zeros(),
                    2.0 * b.radius,
                    [0.9, 0.5, 0.1, 0.9],
                ));
                entities.push(e);
                continue;
            }
            e.cylinders.push(fx::CylinderPrimitive {
                pose: Some(ident),
                size: Some(fx::Vector3 {
                    x: 2.0 * b.radius,
                    y: 2.0 * b.radius,
                    z: b.length,
                }),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: Some(fcolor([0.8, 0.75, 0.7, 1.0])),
            });
            if j % 3 == 2 {
                let pad = &hand.connections[4 * (j / 3) + 3].surf_i;
                if let super::surface::Surface::Sphere { radius } = pad.surface {
                    e.spheres.push(sphere(
                        pad.pose.translation.vector,
                        2.0 * radius,
                        [0.9, 0.3, 0.3, 1.0],
                    ));
                }
            }
            entities.push(e);
        }
        let mut palm = entity("palm".into(), "palm".into(), true);
        palm.spheres = hand
            .connections
            .iter()
            .filter(|c| c.body_i.is_none())
            .map(|c| {
                let (_, p, _) = c.surf_i.frame_in_body(c.coords0.alpha_i);
                sphere(p, 0.012, [0.4, 0.4, 0.5, 1.0])
            })
            .collect();
        entities.push(palm);
        // Tendons: line strips in {P} through the routing points at this frame's poses.
        let t_max = hand.spec.tendons.t_max;
        let mut tendons = entity("palm".into(), "tendons".into(), false);
        tendons.lines = hand
            .tendons
            .iter()
            .enumerate()
            .map(|(j, route)| {
                let tension = rec.map_or(0.0, |r| r.actual_tensions[j]);
                fx::LinePrimitive {
                    r#type: fx::line_primitive::Type::LineStrip as i32,
                    pose: Some(ident),
                    thickness: 0.0012,
                    scale_invariant: false,
                    points: route
                        .points
                        .iter()
                        .map(|(b, p)| match b {
                            Some(i) => fp3(&(frame.poses[*i] * nalgebra::Point3::from(*p)).coords),
                            None => fp3(p),
                        })
                        .collect(),
                    color: Some(fcolor(tension_color(tension, t_max))),
                    colors: vec![],
                    indices: vec![],
                }
            })
            .collect();
        entities.push(tendons);
        // Contact forces: an arrow along the mean force on body k at its contact point.
        let mut contacts = entity("palm".into(), "contacts".into(), false);
        if let Some(r) = rec {
            for (f, p) in r.world_force.iter().zip(&r.contact_points) {
                let norm = f.norm();
                if norm <= ACTIVE_FORCE_N {
                    continue;
                }
                let q = UnitQuaternion::rotation_between(&Vector3::x(), f).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
                });
                contacts.arrows.push(fx::ArrowPrimitive {
                    pose: Some(fpose(p, &q)),
                    shaft_length: norm * ARROW_M_PER_N,
                    shaft_diameter: 0.0015,
                    head_length: 0.003,
                    head_diameter: 0.003,
                    color: Some(fcolor([0.1, 0.8, 0.2, 1.0])),
                });
            }
        }
        entities.push(contacts);
        let mut reference = entity("palm".into(), "reference".into(), false);
        reference.lines.push(fx::LinePrimitive {
            r#type: fx::line_primitive::Type::LineStrip as i32,
            pose: Some(ident),
            thickness: 0.0006,
            scale_invariant: false,
            points: reference_path.to_vec(),
            color: Some(fcolor([0.1, 0.7, 0.9, 1.0])),
            colors: vec![],
            indices: vec![],
        });
        entities.push(reference);
        fx::SceneUpdate {
            deletions: vec![],
            entities,
        }
    }
}

/// The MCAP file of a finished run, as bytes (write it with [`tendon_core::io::write_atomic`]);
/// byte-identical to the file [`super::run::simulate_logged`] writes while it runs.
pub fn mcap_bytes(res: &SimResult, opts: &LogOptions) -> Result<Vec<u8>> {
    let mut log = Logger::new(
        &res.hand,
        &res.offsets,
        &res.reference_path,
        opts,
        true,
        None,
    )?;
    for (n, fr) in res.frames.iter().enumerate() {
        log.step(n, fr, n.checked_sub(1).map(|k| &res.records[k]))?;
    }
    Ok(log.finish()?.mcap.expect("asked for"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn complete(v: &serde_json::Value, path: &str) {
        match v.get("type").and_then(|t| t.as_str()) {
            Some("array") => complete(
                v.get("items")
                    .unwrap_or_else(|| panic!("{path}: array without items")),
                &format!("{path}[]"),
            ),
            Some("object") => {
                let p = v
                    .get("properties")
                    .and_then(|p| p.as_object())
                    .unwrap_or_else(|| panic!("{path}: object without properties"));
                for (k, sub) in p {
                    complete(sub, &format!("{path}.{k}"));
                }
            }
            _ => {}
        }
    }

    #[test]
    fn json_schemas_are_complete_and_foxglove_ones_official() {
        let mut json = 0;
        for (topic, schema, enc) in channels() {
            if enc == "json" {
                json += 1;
                assert_eq!(schema.encoding, "jsonschema");
                let v: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
                complete(&v, topic);
            } else {
                assert_eq!(schema.encoding, "protobuf");
                assert!(schema.name.starts_with("foxglove."), "{topic}");
                assert!(schema.data.len() > 100, "{topic}: a FileDescriptorSet");
            }
        }
        assert_eq!(json, 5);
        // The check itself fails on an incomplete schema.
        let bad: serde_json::Value =
            serde_json::from_str(r#"{"type":"object","properties":{"a":{"type":"array"}}}"#)
                .unwrap();
        assert!(std::panic::catch_unwind(|| complete(&bad, "bad")).is_err());
    }

    #[test]
    fn tension_colours_run_from_blue_to_red() {
        assert_eq!(tension_color(0.0, 20.0), [0.0, 0.15, 1.0, 1.0]);
        assert_eq!(tension_color(20.0, 20.0), [1.0, 0.15, 0.0, 1.0]);
        assert_eq!(tension_color(40.0, 20.0), [1.0, 0.15, 0.0, 1.0]);
        assert_eq!(tension_color(5.0, 20.0)[0], 0.25);
    }
}
