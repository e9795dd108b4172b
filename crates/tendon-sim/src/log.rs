//! The MCAP log of a run, with Foxglove JSON schemas, so that it opens in Foxglove with a 3-D
//! view and plots.
//!
//! Topics (JSON messages, log and publish times = simulated time):
//! - `/tf` (`foxglove.FrameTransform`): the pose of every body in the frame `palm`, every
//!   `viz_every` control steps; frame ids are the body names with `/` replaced by `_`;
//! - `/scene` (`foxglove.SceneUpdate`): phalanges (cylinders), fingerpads and the object
//!   (spheres) and the palm saddles, frame-locked to the body frames, at t = 0 and every second;
//! - `/object/reference`, `/object/actual`: `{timestamp, position {x,y,z}, orientation {x,y,z,w}}`
//!   per control step (`actual` also `velocity`, `angular_velocity`, {P});
//! - `/tendons`: `{timestamp, tensions [all r commanded], actual [means over the period]}`;
//! - `/contacts`: `{timestamp, contacts: [{name, force [mean actual components in {C_i}],
//!   commanded [the f of (35)], sigma [σ₁, σ₂, σ₃ of Table I], world_force, world_moment}]}`
//!   (world force and moment about the barycentre of body k, {P}, means over the period);
//! - `/optimizer`: `{timestamp, status, iterations, cost, max_sigma}`.
//!
//! Reproducibility: the file contains only simulated quantities (no wall-clock time, no host
//! names), messages in a fixed order, so identical inputs give byte-identical files. The
//! optimizer's wall-clock solve times are reported only in the JSON summary.

use super::run::SimResult;
use mcap::records::MessageHeader;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::io::Cursor;
use tendon_core::error::{Result, TendonError};

/// Options of the log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogOptions {
    /// Write `/tf` every this many control steps (≥ 1).
    pub viz_every: usize,
}

impl Default for LogOptions {
    fn default() -> Self {
        LogOptions { viz_every: 10 }
    }
}

const TIME: &str = r#"{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}}"#;
const VEC3: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}}"#;
const QUAT: &str = r#"{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}"#;

fn frame_transform_schema() -> String {
    format!(
        r#"{{"title":"foxglove.FrameTransform","type":"object","properties":{{"timestamp":{TIME},"parent_frame_id":{{"type":"string"}},"child_frame_id":{{"type":"string"}},"translation":{VEC3},"rotation":{QUAT}}}}}"#
    )
}

fn scene_update_schema() -> String {
    let color = r#"{"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}}"#;
    let pose =
        format!(r#"{{"type":"object","properties":{{"position":{VEC3},"orientation":{QUAT}}}}}"#);
    let prim = format!(
        r#"{{"type":"object","properties":{{"pose":{pose},"size":{VEC3},"color":{color}}}}}"#
    );
    let cyl = format!(
        r#"{{"type":"object","properties":{{"pose":{pose},"size":{VEC3},"bottom_scale":{{"type":"number"}},"top_scale":{{"type":"number"}},"color":{color}}}}}"#
    );
    format!(
        r#"{{"title":"foxglove.SceneUpdate","type":"object","properties":{{"deletions":{{"type":"array","items":{{"type":"object"}}}},"entities":{{"type":"array","items":{{"type":"object","properties":{{"timestamp":{TIME},"frame_id":{{"type":"string"}},"id":{{"type":"string"}},"lifetime":{TIME},"frame_locked":{{"type":"boolean"}},"metadata":{{"type":"array"}},"arrows":{{"type":"array"}},"cubes":{{"type":"array"}},"spheres":{{"type":"array","items":{prim}}},"cylinders":{{"type":"array","items":{cyl}}},"lines":{{"type":"array"}},"triangles":{{"type":"array"}},"texts":{{"type":"array"}},"models":{{"type":"array"}}}}}}}}}}}}"#
    )
}

fn pose_schema(title: &str, extra: &str) -> String {
    format!(
        r#"{{"title":"{title}","type":"object","properties":{{"timestamp":{TIME},"position":{VEC3},"orientation":{QUAT}{extra}}}}}"#
    )
}

fn nanos(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

fn stamp(t: f64) -> Value {
    let n = nanos(t);
    json!({"sec": n / 1_000_000_000, "nsec": n % 1_000_000_000})
}

fn v3(v: &nalgebra::Vector3<f64>) -> Value {
    json!({"x": v.x, "y": v.y, "z": v.z})
}

fn quat(q: &nalgebra::UnitQuaternion<f64>) -> Value {
    json!({"x": q.i, "y": q.j, "z": q.k, "w": q.w})
}

/// Frame id of a body name.
pub fn frame_id(name: &str) -> String {
    name.replace('/', "_")
}

fn scene(res: &SimResult, t: f64) -> Value {
    let hand = &res.hand;
    let ident = json!({"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}});
    let entity = |frame: String, id: String, spheres: Vec<Value>, cylinders: Vec<Value>| {
        json!({
            "timestamp": stamp(t), "frame_id": frame, "id": id,
            "lifetime": {"sec": 0, "nsec": 0}, "frame_locked": true, "metadata": [],
            "arrows": [], "cubes": [], "spheres": spheres, "cylinders": cylinders,
            "lines": [], "triangles": [], "texts": [], "models": []
        })
    };
    let sphere = |pos: nalgebra::Vector3<f64>, d: f64, c: [f64; 4]| {
        json!({"pose": {"position": v3(&pos), "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
               "size": {"x": d, "y": d, "z": d}, "color": {"r": c[0], "g": c[1], "b": c[2], "a": c[3]}})
    };
    let mut entities = Vec::new();
    for (j, b) in hand.bodies.iter().enumerate() {
        let fid = frame_id(&b.name);
        if j == hand.object {
            entities.push(entity(
                fid,
                b.name.clone(),
                vec![sphere(
                    nalgebra::Vector3::zeros(),
                    2.0 * b.radius,
                    [0.9, 0.5, 0.1, 0.9],
                )],
                vec![],
            ));
            continue;
        }
        let cyl = json!({"pose": ident, "size": {"x": 2.0 * b.radius, "y": 2.0 * b.radius, "z": b.length},
                         "bottom_scale": 1.0, "top_scale": 1.0, "color": {"r": 0.8, "g": 0.75, "b": 0.7, "a": 1.0}});
        let mut spheres = Vec::new();
        if j % 3 == 2 {
            let pad = &hand.connections[4 * (j / 3) + 3].surf_i;
            if let super::surface::Surface::Sphere { radius } = pad.surface {
                spheres.push(sphere(
                    pad.pose.translation.vector,
                    2.0 * radius,
                    [0.9, 0.3, 0.3, 1.0],
                ));
            }
        }
        entities.push(entity(fid, b.name.clone(), spheres, vec![cyl]));
    }
    let saddles = hand
        .connections
        .iter()
        .filter(|c| c.body_i.is_none())
        .map(|c| {
            let (_, p, _) = c.surf_i.frame_in_body(c.coords0.alpha_i);
            sphere(p, 0.012, [0.4, 0.4, 0.5, 1.0])
        })
        .collect();
    entities.push(entity("palm".into(), "palm".into(), saddles, vec![]));
    json!({"deletions": [], "entities": entities})
}

struct Out {
    w: mcap::Writer<Cursor<Vec<u8>>>,
    seq: BTreeMap<u16, u32>,
}

impl Out {
    fn put(&mut self, ch: u16, t: f64, v: &Value) -> Result<()> {
        let s = self.seq.entry(ch).or_insert(0);
        *s += 1;
        let header = MessageHeader {
            channel_id: ch,
            sequence: *s,
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        let bytes = serde_json::to_vec(v).map_err(|e| TendonError::Solver(e.to_string()))?;
        self.w
            .write_to_known_channel(&header, &bytes)
            .map_err(mcap_err)
    }
}

fn mcap_err(e: mcap::McapError) -> TendonError {
    TendonError::Solver(format!("MCAP writer: {e}"))
}

/// The MCAP file of a run, as bytes (write it with [`tendon_core::io::write_atomic`]).
pub fn mcap_bytes(res: &SimResult, opts: &LogOptions) -> Result<Vec<u8>> {
    let viz = opts.viz_every.max(1);
    let mut w = mcap::Writer::new(Cursor::new(Vec::new())).map_err(mcap_err)?;
    let none = BTreeMap::new();
    let channel = |w: &mut mcap::Writer<Cursor<Vec<u8>>>,
                   schema: &str,
                   text: String,
                   topic: &str|
     -> Result<u16> {
        let id = w
            .add_schema(schema, "jsonschema", text.as_bytes())
            .map_err(mcap_err)?;
        w.add_channel(id, topic, "json", &none).map_err(mcap_err)
    };
    let tf = channel(
        &mut w,
        "foxglove.FrameTransform",
        frame_transform_schema(),
        "/tf",
    )?;
    let sc = channel(
        &mut w,
        "foxglove.SceneUpdate",
        scene_update_schema(),
        "/scene",
    )?;
    let oref = channel(
        &mut w,
        "tendon.ObjectPose",
        pose_schema("tendon.ObjectPose", ""),
        "/object/reference",
    )?;
    let oact = channel(
        &mut w,
        "tendon.ObjectState",
        pose_schema(
            "tendon.ObjectState",
            &format!(r#","velocity":{VEC3},"angular_velocity":{VEC3}"#),
        ),
        "/object/actual",
    )?;
    let arr = r#"{"type":"array","items":{"type":"number"}}"#;
    let ten = channel(
        &mut w,
        "tendon.Tensions",
        format!(
            r#"{{"title":"tendon.Tensions","type":"object","properties":{{"timestamp":{TIME},"tensions":{arr},"actual":{arr}}}}}"#
        ),
        "/tendons",
    )?;
    let con = channel(
        &mut w,
        "tendon.Contacts",
        format!(
            r#"{{"title":"tendon.Contacts","type":"object","properties":{{"timestamp":{TIME},"contacts":{{"type":"array","items":{{"type":"object","properties":{{"name":{{"type":"string"}},"force":{arr},"commanded":{arr},"sigma":{arr},"world_force":{arr},"world_moment":{arr}}}}}}}}}}}"#
        ),
        "/contacts",
    )?;
    let opt = channel(
        &mut w,
        "tendon.Optimizer",
        format!(
            r#"{{"title":"tendon.Optimizer","type":"object","properties":{{"timestamp":{TIME},"status":{{"type":"string"}},"iterations":{{"type":"integer"}},"cost":{{"type":"number"}},"max_sigma":{{"type":"number"}}}}}}"#
        ),
        "/optimizer",
    )?;
    let mut out = Out {
        w,
        seq: BTreeMap::new(),
    };
    let hand = &res.hand;
    let names: Vec<String> = hand.bodies.iter().map(|b| frame_id(&b.name)).collect();
    let mut next_scene = 0.0;
    for (n, fr) in res.frames.iter().enumerate() {
        if fr.t + 1e-9 >= next_scene {
            out.put(sc, fr.t, &scene(res, fr.t))?;
            next_scene += 1.0;
        }
        if n % viz == 0 {
            for (p, name) in fr.poses.iter().zip(&names) {
                out.put(
                    tf,
                    fr.t,
                    &json!({"timestamp": stamp(fr.t), "parent_frame_id": "palm", "child_frame_id": name,
                            "translation": v3(&p.translation.vector), "rotation": quat(&p.rotation)}),
                )?;
            }
        }
        if n == 0 {
            continue;
        }
        let r = &res.records[n - 1];
        let q0 = hand.initial[hand.object].rotation;
        out.put(oref, r.t, &json!({"timestamp": stamp(r.t), "position": v3(&r.reference), "orientation": quat(&q0)}))?;
        out.put(
            oact,
            r.t,
            &json!({"timestamp": stamp(r.t), "position": v3(&r.position), "orientation": quat(&r.orientation),
                    "velocity": v3(&r.velocity), "angular_velocity": v3(&r.angular_velocity)}),
        )?;
        out.put(
            ten,
            r.t,
            &json!({"timestamp": stamp(r.t), "tensions": r.tensions, "actual": r.actual_tensions}),
        )?;
        let contacts: Vec<Value> = hand
            .connections
            .iter()
            .enumerate()
            .map(|(ci, c)| {
                let o = res.offsets[ci];
                let m = c.kind.components();
                let (f, mo) = (&r.world_force[ci], &r.world_moment[ci]);
                json!({"name": c.name, "force": &r.forces[o..o + m], "commanded": &r.commanded[o..o + m],
                       "sigma": r.sigma[ci], "world_force": [f.x, f.y, f.z], "world_moment": [mo.x, mo.y, mo.z]})
            })
            .collect();
        out.put(
            con,
            r.t,
            &json!({"timestamp": stamp(r.t), "contacts": contacts}),
        )?;
        out.put(
            opt,
            r.t,
            &json!({"timestamp": stamp(r.t), "status": r.status, "iterations": r.iterations, "cost": r.cost,
                    "max_sigma": r.max_sigma_commanded}),
        )?;
    }
    out.w.finish().map_err(mcap_err)?;
    Ok(out.w.into_inner().into_inner())
}
