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

/// The JSON of the own topics, written straight into a buffer: the bytes of serde_json's
/// compact form of the same objects (keys in schema order; numbers by serde_json's float and
/// integer formatters, non-finite numbers as `null`), without its per-key escaping and
/// serialization calls.
struct Json<'a>(&'a mut Vec<u8>);

impl Json<'_> {
    fn raw(&mut self, s: &str) {
        self.0.extend_from_slice(s.as_bytes());
    }

    fn num(&mut self, v: f64) {
        use serde_json::ser::Formatter;
        if v.is_finite() {
            // Writing to a Vec cannot fail.
            let _ = serde_json::ser::CompactFormatter.write_f64(&mut *self.0, v);
        } else {
            self.raw("null");
        }
    }

    fn int(&mut self, v: u64) {
        use serde_json::ser::Formatter;
        let _ = serde_json::ser::CompactFormatter.write_u64(&mut *self.0, v);
    }

    fn str(&mut self, s: &str) {
        let _ = serde_json::to_writer(&mut *self.0, s);
    }

    fn nums(&mut self, v: &[f64]) {
        self.0.push(b'[');
        for (i, &x) in v.iter().enumerate() {
            if i > 0 {
                self.0.push(b',');
            }
            self.num(x);
        }
        self.0.push(b']');
    }

    /// `{"timestamp":{"sec":..,"nsec":..}` (the object stays open).
    fn open_stamped(&mut self, t: f64) {
        let n = nanos(t);
        self.raw(r#"{"timestamp":{"sec":"#);
        self.int(n / 1_000_000_000);
        self.raw(r#","nsec":"#);
        self.int(n % 1_000_000_000);
        self.0.push(b'}');
    }

    fn v3(&mut self, key: &str, v: &Vector3<f64>) {
        self.raw(key);
        self.raw(r#"{"x":"#);
        self.num(v.x);
        self.raw(r#","y":"#);
        self.num(v.y);
        self.raw(r#","z":"#);
        self.num(v.z);
        self.0.push(b'}');
    }

    fn quat(&mut self, key: &str, q: &UnitQuaternion<f64>) {
        self.raw(key);
        self.raw(r#"{"x":"#);
        self.num(q.i);
        self.raw(r#","y":"#);
        self.num(q.j);
        self.raw(r#","z":"#);
        self.num(q.k);
        self.raw(r#","w":"#);
        self.num(q.w);
        self.0.push(b'}');
    }
}

/// `/object/reference` (`tendon.ObjectPose`) of the record `r`, orientation `q0`.
fn json_reference(buf: &mut Vec<u8>, r: &StepRecord, q0: &UnitQuaternion<f64>) {
    let mut j = Json(buf);
    j.open_stamped(r.t);
    j.v3(r#","position":"#, &r.reference);
    j.quat(r#","orientation":"#, q0);
    j.0.push(b'}');
}

/// `/object/actual` (`tendon.ObjectState`) of the record `r`.
fn json_actual(buf: &mut Vec<u8>, r: &StepRecord) {
    let mut j = Json(buf);
    j.open_stamped(r.t);
    j.v3(r#","position":"#, &r.position);
    j.quat(r#","orientation":"#, &r.orientation);
    j.v3(r#","velocity":"#, &r.velocity);
    j.v3(r#","angular_velocity":"#, &r.angular_velocity);
    j.0.push(b'}');
}

/// `/tendons` (`tendon.Tensions`) of the record `r`.
fn json_tendons(buf: &mut Vec<u8>, r: &StepRecord) {
    let mut j = Json(buf);
    j.open_stamped(r.t);
    j.raw(r#","tensions":"#);
    j.nums(&r.tensions);
    j.raw(r#","actual":"#);
    j.nums(&r.actual_tensions);
    j.0.push(b'}');
}

/// `/contacts` (`tendon.Contacts`) of the record `r` (`offsets`: first force component of
/// every connection).
fn json_contacts(buf: &mut Vec<u8>, hand: &Hand, offsets: &[usize], r: &StepRecord) {
    let mut j = Json(buf);
    j.open_stamped(r.t);
    j.raw(r#","contacts":["#);
    for (ci, c) in hand.connections.iter().enumerate() {
        if ci > 0 {
            j.0.push(b',');
        }
        let (o, m) = (offsets[ci], c.kind.size());
        let (f, mo) = (&r.world_force[ci], &r.world_moment[ci]);
        j.raw(r#"{"name":"#);
        j.str(&c.name);
        j.raw(r#","force":"#);
        j.nums(&r.forces[o..o + m]);
        j.raw(r#","commanded":"#);
        j.nums(&r.commanded[o..o + m]);
        j.raw(r#","sigma":"#);
        j.nums(&r.sigma[ci]);
        j.raw(r#","world_force":"#);
        j.nums(&[f.x, f.y, f.z]);
        j.raw(r#","world_moment":"#);
        j.nums(&[mo.x, mo.y, mo.z]);
        j.0.push(b'}');
    }
    j.raw("]}");
}

/// `/optimizer` (`tendon.Optimizer`) of the record `r`.
fn json_optimizer(buf: &mut Vec<u8>, r: &StepRecord) {
    let mut j = Json(buf);
    j.open_stamped(r.t);
    j.raw(r#","status":"#);
    j.str(r.status);
    j.raw(r#","iterations":"#);
    j.int(r.iterations as u64);
    j.raw(r#","cost":"#);
    j.num(r.cost);
    j.raw(r#","max_sigma":"#);
    j.num(r.max_sigma_commanded);
    j.0.push(b'}');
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
    scene: SceneEncoder,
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
        let scene = SceneEncoder::new(hand, &reference_points(reference))?;
        let mcap = if mcap {
            Some(McapSink::new(hand, opts)?)
        } else {
            None
        };
        Ok(Logger {
            hand: hand.clone(),
            offsets: offsets.to_vec(),
            names: hand.bodies.iter().map(|b| frame_id(&b.name)).collect(),
            scene,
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
        msg.encode(&mut self.buf).map_err(proto_err)?;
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
            self.buf.clear();
            self.scene.encode(&self.hand, frame, rec, &mut self.buf)?;
            self.emit(SCENE, t)?;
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
            self.buf.clear();
            json_reference(&mut self.buf, r, &q0);
            self.emit(OREF, t)?;
            self.buf.clear();
            json_actual(&mut self.buf, r);
            self.emit(OACT, t)?;
            self.buf.clear();
            json_tendons(&mut self.buf, r);
            self.emit(TENDONS, t)?;
            self.buf.clear();
            json_contacts(&mut self.buf, &self.hand, &self.offsets, r);
            self.emit(CONTACTS, t)?;
            self.buf.clear();
            json_optimizer(&mut self.buf, r);
            self.emit(OPTIMIZER, t)?;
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

fn ident() -> fx::Pose {
    fx::Pose {
        position: Some(fx::Vector3::default()),
        orientation: Some(fx::Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }),
    }
}

fn entity(
    timestamp: Option<fx::Timestamp>,
    frame_id: String,
    id: String,
    frame_locked: bool,
) -> fx::SceneEntity {
    fx::SceneEntity {
        timestamp,
        frame_id,
        id,
        lifetime: Some(fx::Duration::new(0, 0)),
        frame_locked,
        ..Default::default()
    }
}

fn sphere(pos: Vector3<f64>, d: f64, c: [f64; 4]) -> fx::SpherePrimitive {
    fx::SpherePrimitive {
        pose: Some(fx::Pose {
            position: Some(fv3(&pos)),
            orientation: ident().orientation,
        }),
        size: Some(fx::Vector3 { x: d, y: d, z: d }),
        color: Some(fcolor(c)),
    }
}

/// The entities of the scene that are the same in every frame but for their `timestamp`: the
/// bodies (frame-locked: phalanges, pads, object), the palm saddles, and the reference path;
/// the first list precedes the tendons and contacts in [`scene_update`], the reference follows.
fn fixed_entities(
    hand: &Hand,
    timestamp: Option<fx::Timestamp>,
    reference_path: &[fx::Point3],
) -> (Vec<fx::SceneEntity>, fx::SceneEntity) {
    let mut entities = Vec::new();
    for (j, b) in hand.bodies.iter().enumerate() {
        let mut e = entity(timestamp, frame_id(&b.name), b.name.clone(), true);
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
            pose: Some(ident()),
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
    let mut palm = entity(timestamp, "palm".into(), "palm".into(), true);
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
    let mut reference = entity(timestamp, "palm".into(), "reference".into(), false);
    reference.lines.push(fx::LinePrimitive {
        r#type: fx::line_primitive::Type::LineStrip as i32,
        pose: Some(ident()),
        thickness: 0.0006,
        scale_invariant: false,
        points: reference_path.to_vec(),
        color: Some(fcolor([0.1, 0.7, 0.9, 1.0])),
        colors: vec![],
        indices: vec![],
    });
    (entities, reference)
}

/// The entities of the scene that change from frame to frame: `tendons` (line strips in {P}
/// through the routing points at this frame's poses, coloured by tension) and `contacts` (an
/// arrow along the mean force on body k at its contact point).
fn moving_entities(hand: &Hand, frame: &Frame, rec: Option<&StepRecord>) -> [fx::SceneEntity; 2] {
    let ts = Some(stamp(frame.t));
    let t_max = hand.spec.tendons.t_max;
    let mut tendons = entity(ts, "palm".into(), "tendons".into(), false);
    tendons.lines = hand
        .tendons
        .iter()
        .enumerate()
        .map(|(j, route)| {
            let tension = rec.map_or(0.0, |r| r.actual_tensions[j]);
            fx::LinePrimitive {
                r#type: fx::line_primitive::Type::LineStrip as i32,
                pose: Some(ident()),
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
    let mut contacts = entity(ts, "palm".into(), "contacts".into(), false);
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
    [tendons, contacts]
}

/// The `/scene` message of a frame (`rec`: the record of the period ending there, `None` at
/// t = 0; `reference_path` from [`reference_points`]).
pub fn scene_update(
    hand: &Hand,
    frame: &Frame,
    rec: Option<&StepRecord>,
    reference_path: &[fx::Point3],
) -> fx::SceneUpdate {
    let (mut entities, reference) = fixed_entities(hand, Some(stamp(frame.t)), reference_path);
    entities.extend(moving_entities(hand, frame, rec));
    entities.push(reference);
    fx::SceneUpdate {
        deletions: vec![],
        entities,
    }
}

/// Protobuf tag of `SceneUpdate.entities` (field 2, length-delimited).
const ENTITIES_TAG: u8 = (2 << 3) | 2;

fn put_varint(buf: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        buf.push(v as u8 | 0x80);
        v >>= 7;
    }
    buf.push(v as u8);
}

fn proto_err(e: impl std::fmt::Display) -> TendonError {
    TendonError::Solver(format!("protobuf encoding: {e}"))
}

/// The `/scene` encoder of [`Logger`]: the fixed entities are encoded once without their
/// timestamp (field 1 of `SceneEntity`, which protobuf writes first), and every frame writes
/// each as its timestamp followed by those bytes; only the tendons and contacts are built and
/// encoded per frame. The bytes equal those of encoding [`scene_update`].
struct SceneEncoder {
    before: Vec<Vec<u8>>,
    reference: Vec<u8>,
    stamp: Vec<u8>,
}

impl SceneEncoder {
    fn new(hand: &Hand, reference_path: &[fx::Point3]) -> Result<SceneEncoder> {
        let (before, reference) = fixed_entities(hand, None, reference_path);
        let enc = |e: &fx::SceneEntity| -> Result<Vec<u8>> {
            let mut b = Vec::new();
            e.encode(&mut b).map_err(proto_err)?;
            Ok(b)
        };
        Ok(SceneEncoder {
            before: before.iter().map(enc).collect::<Result<_>>()?,
            reference: enc(&reference)?,
            stamp: Vec::new(),
        })
    }

    fn put_fixed(buf: &mut Vec<u8>, stamp: &[u8], rest: &[u8]) {
        buf.push(ENTITIES_TAG);
        put_varint(buf, (stamp.len() + rest.len()) as u64);
        buf.extend_from_slice(stamp);
        buf.extend_from_slice(rest);
    }

    /// Appends the `/scene` message of `frame` to `buf`.
    fn encode(
        &mut self,
        hand: &Hand,
        frame: &Frame,
        rec: Option<&StepRecord>,
        buf: &mut Vec<u8>,
    ) -> Result<()> {
        self.stamp.clear();
        fx::SceneEntity {
            timestamp: Some(stamp(frame.t)),
            ..Default::default()
        }
        .encode(&mut self.stamp)
        .map_err(proto_err)?;
        for e in &self.before {
            Self::put_fixed(buf, &self.stamp, e);
        }
        // A SceneUpdate of the moving entities alone encodes as their `entities` fields.
        fx::SceneUpdate {
            deletions: vec![],
            entities: moving_entities(hand, frame, rec).into(),
        }
        .encode(buf)
        .map_err(proto_err)?;
        Self::put_fixed(buf, &self.stamp, &self.reference);
        Ok(())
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

    // The own topics' messages as serde structs: what the JSON writers must match byte for byte.
    fn serde<T: serde::Serialize>(v: &T) -> Vec<u8> {
        serde_json::to_vec(v).unwrap()
    }

    #[derive(serde::Serialize)]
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

    #[derive(serde::Serialize)]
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

    #[derive(serde::Serialize)]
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

    #[derive(serde::Serialize)]
    struct JPose {
        timestamp: JTime,
        position: JV3,
        orientation: JQuat,
    }

    #[derive(serde::Serialize)]
    struct JState {
        timestamp: JTime,
        position: JV3,
        orientation: JQuat,
        velocity: JV3,
        angular_velocity: JV3,
    }

    #[derive(serde::Serialize)]
    struct JTensions<'a> {
        timestamp: JTime,
        tensions: &'a [f64],
        actual: &'a [f64],
    }

    #[derive(serde::Serialize)]
    struct JContact<'a> {
        name: &'a str,
        force: &'a [f64],
        commanded: &'a [f64],
        sigma: [f64; 3],
        world_force: [f64; 3],
        world_moment: [f64; 3],
    }

    #[derive(serde::Serialize)]
    struct JContacts<'a> {
        timestamp: JTime,
        contacts: Vec<JContact<'a>>,
    }

    #[derive(serde::Serialize)]
    struct JOptimizer {
        timestamp: JTime,
        status: &'static str,
        iterations: usize,
        cost: f64,
        max_sigma: f64,
    }

    #[test]
    fn the_json_writers_match_serde_json() {
        let opts = super::super::run::SimOptions {
            duration: 0.02,
            settle: 0.01,
            preload: 0.01,
        };
        let mut res = super::super::run::simulate(&Hand::default_hand(), &opts).unwrap();
        // Non-finite numbers are written as null, as serde_json does.
        res.records[3].cost = f64::NAN;
        res.records[4].actual_tensions[2] = f64::INFINITY;
        let hand = &res.hand;
        let q0 = hand.initial[hand.object].rotation;
        for r in &res.records {
            let t = r.t;
            let mut b = Vec::new();
            json_reference(&mut b, r, &q0);
            assert_eq!(
                b,
                serde(&JPose {
                    timestamp: jtime(t),
                    position: jv3(&r.reference),
                    orientation: jquat(&q0),
                })
            );
            b.clear();
            json_actual(&mut b, r);
            assert_eq!(
                b,
                serde(&JState {
                    timestamp: jtime(t),
                    position: jv3(&r.position),
                    orientation: jquat(&r.orientation),
                    velocity: jv3(&r.velocity),
                    angular_velocity: jv3(&r.angular_velocity),
                })
            );
            b.clear();
            json_tendons(&mut b, r);
            assert_eq!(
                b,
                serde(&JTensions {
                    timestamp: jtime(t),
                    tensions: &r.tensions,
                    actual: &r.actual_tensions,
                })
            );
            b.clear();
            json_contacts(&mut b, hand, &res.offsets, r);
            let contacts = JContacts {
                timestamp: jtime(t),
                contacts: hand
                    .connections
                    .iter()
                    .enumerate()
                    .map(|(ci, c)| {
                        let (o, m) = (res.offsets[ci], c.kind.size());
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
            assert_eq!(b, serde(&contacts));
            b.clear();
            json_optimizer(&mut b, r);
            assert_eq!(
                b,
                serde(&JOptimizer {
                    timestamp: jtime(t),
                    status: r.status,
                    iterations: r.iterations,
                    cost: r.cost,
                    max_sigma: r.max_sigma_commanded,
                })
            );
        }
    }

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
    fn the_scene_encoder_writes_the_bytes_of_the_whole_message() {
        let opts = super::super::run::SimOptions {
            duration: 0.02,
            settle: 0.01,
            preload: 0.01,
        };
        let res = super::super::run::simulate(&Hand::default_hand(), &opts).unwrap();
        let path = reference_points(&res.reference_path);
        let mut enc = SceneEncoder::new(&res.hand, &path).unwrap();
        let mut arrows = 0;
        for (n, frame) in res.frames.iter().enumerate() {
            let rec = n.checked_sub(1).map(|k| &res.records[k]);
            let whole = scene_update(&res.hand, frame, rec, &path);
            arrows += whole.entities.iter().map(|e| e.arrows.len()).sum::<usize>();
            let mut slow = Vec::new();
            whole.encode(&mut slow).unwrap();
            let mut fast = vec![7u8];
            enc.encode(&res.hand, frame, rec, &mut fast).unwrap();
            assert_eq!(fast[0], 7, "appends");
            assert!(fast[1..] == slow[..], "frame {n}");
        }
        assert!(arrows > 0, "the frames compared have contact arrows");
    }

    #[test]
    fn tension_colours_run_from_blue_to_red() {
        assert_eq!(tension_color(0.0, 20.0), [0.0, 0.15, 1.0, 1.0]);
        assert_eq!(tension_color(20.0, 20.0), [1.0, 0.15, 0.0, 1.0]);
        assert_eq!(tension_color(40.0, 20.0), [1.0, 0.15, 0.0, 1.0]);
        assert_eq!(tension_color(5.0, 20.0)[0], 0.25);
    }
}
