//! SVG plots of a run, like Figs. 4-6 of the paper: the object barycentre against its reference
//! (x-z plane, and the error over time), the tensions of the last finger (flexors 1 and 3; the
//! others), and the normal contact forces of the pads and joints; and a picture of the Foxglove
//! scene ([`scene_svg`]) drawn from the very `/scene` and `/tf` messages of the log.

use super::run::SimResult;
use std::fmt::Write;

/// One curve: label, colour, points, dashed.
struct Series {
    label: String,
    color: &'static str,
    points: Vec<(f64, f64)>,
    dashed: bool,
}

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];

fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if (hi - lo).abs() < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A line plot as an SVG document.
fn line_plot(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    equal_axes: bool,
) -> String {
    let (w, h, ml, mr, mt, mb) = (640.0, 420.0, 70.0, 150.0, 40.0, 50.0);
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (mut x0, mut x1) = nice_range(x0, x1);
    let (mut y0, mut y1) = nice_range(y0, y1);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    if equal_axes {
        let s = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1, y0, y1) = (
            cx - s * pw / 2.0,
            cx + s * pw / 2.0,
            cy - s * ph / 2.0,
            cy + s * ph / 2.0,
        );
    }
    let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| mt + ph - (y - y0) / (y1 - y0) * ph;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12"><rect width="{w}" height="{h}" fill="white"/><text x="{}" y="22" text-anchor="middle" font-size="14">{title}</text><rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#,
        ml + pw / 2.0
    );
    for i in 0..=5 {
        let (fx, fy) = (
            x0 + (x1 - x0) * i as f64 / 5.0,
            y0 + (y1 - y0) * i as f64 / 5.0,
        );
        let _ = write!(
            s,
            r##"<line x1="{0:.1}" y1="{1}" x2="{0:.1}" y2="{2}" stroke="#ddd"/><text x="{0:.1}" y="{3}" text-anchor="middle">{4:.4}</text><line x1="{5}" y1="{6:.1}" x2="{7}" y2="{6:.1}" stroke="#ddd"/><text x="{8}" y="{9:.1}" text-anchor="end">{10:.4}</text>"##,
            sx(fx),
            mt,
            mt + ph,
            mt + ph + 16.0,
            fx,
            ml,
            sy(fy),
            ml + pw,
            ml - 4.0,
            sy(fy) + 4.0,
            fy
        );
    }
    let _ = write!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{xlabel}</text><text x="16" y="{}" text-anchor="middle" transform="rotate(-90 16 {})">{ylabel}</text>"#,
        ml + pw / 2.0,
        h - 10.0,
        mt + ph / 2.0,
        mt + ph / 2.0
    );
    for (n, se) in series.iter().enumerate() {
        let mut d = String::new();
        for (i, &(x, y)) in se.points.iter().enumerate() {
            let _ = write!(
                d,
                "{}{:.2},{:.2}",
                if i == 0 { "M" } else { " L" },
                sx(x),
                sy(y)
            );
        }
        let dash = if se.dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = write!(
            s,
            r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.5"{dash}/>"#,
            se.color
        );
        let ly = mt + 14.0 + 18.0 * n as f64;
        let _ = write!(
            s,
            r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{}" stroke-width="2"{dash}/><text x="{}" y="{}">{}</text>"#,
            ml + pw + 10.0,
            ml + pw + 34.0,
            se.color,
            ml + pw + 40.0,
            ly + 4.0,
            se.label
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The plots of a run: (file name, SVG text).
pub fn plots(res: &SimResult) -> Vec<(&'static str, String)> {
    let r = &res.records;
    let hand = &res.hand;
    let traj = line_plot(
        "Object barycentre (Fig. 4): reference dashed, actual solid",
        "x [m]",
        "z [m]",
        &[
            Series {
                label: "reference".into(),
                color: COLORS[0],
                points: r.iter().map(|s| (s.reference.x, s.reference.z)).collect(),
                dashed: true,
            },
            Series {
                label: "actual".into(),
                color: COLORS[1],
                points: r.iter().map(|s| (s.position.x, s.position.z)).collect(),
                dashed: false,
            },
        ],
        true,
    );
    let err = line_plot(
        "Tracking error of the object barycentre",
        "t [s]",
        "error [mm]",
        &[Series {
            label: "|p - p_ref|".into(),
            color: COLORS[1],
            points: r
                .iter()
                .map(|s| (s.t, 1e3 * (s.position - s.reference).norm()))
                .collect(),
            dashed: false,
        }],
        false,
    );
    let last = 8 * (hand.spec.finger.count - 1);
    let fnum = hand.spec.finger.count;
    let tension_series = |idx: &[usize]| -> Vec<Series> {
        idx.iter()
            .enumerate()
            .map(|(n, &j)| Series {
                label: format!("tendon {}", j + 1),
                color: COLORS[n % COLORS.len()],
                points: r.iter().map(|s| (s.t, s.tensions[last + j])).collect(),
                dashed: false,
            })
            .collect()
    };
    let flex = line_plot(
        &format!("Tendon tensions, finger {fnum}: 1 and 3 (Fig. 5)"),
        "t [s]",
        "tension [N]",
        &tension_series(&[0, 2]),
        false,
    );
    let anta = line_plot(
        &format!("Tendon tensions, finger {fnum}: 2, 4-8 (Fig. 6)"),
        "t [s]",
        "tension [N]",
        &tension_series(&[1, 3, 4, 5, 6, 7]),
        false,
    );
    let forces: Vec<Series> = hand
        .connections
        .iter()
        .enumerate()
        .filter(|(ci, _)| ci / 4 == fnum - 1)
        .enumerate()
        .map(|(n, (ci, c))| Series {
            label: c.name.rsplit('/').next().unwrap_or("").to_string(),
            color: COLORS[n % COLORS.len()],
            points: r
                .iter()
                .map(|s| (s.t, s.forces[res.offsets[ci] + 2]))
                .collect(),
            dashed: false,
        })
        .collect();
    let cf = line_plot(
        &format!("Normal contact forces, finger {fnum}"),
        "t [s]",
        "force [N]",
        &forces,
        false,
    );
    let mid = res.frames.len() / 2;
    vec![
        ("trajectory.svg", traj),
        ("tracking_error.svg", err),
        ("tensions_flexors.svg", flex),
        ("tensions_antagonists.svg", anta),
        ("contact_forces.svg", cf),
        ("scene.svg", scene_svg(res, mid)),
    ]
}

/// A picture of the `/scene` message of frame `n` (the one [`super::log::scene_update`] logs),
/// in an axonometric view of the palm frame (azimuth 35°, elevation 20°): phalanges, pads,
/// object, saddles, tendons coloured by tension, contact-force arrows, the reference path.
pub fn scene_svg(res: &SimResult, n: usize) -> String {
    use nalgebra::{Isometry3, Point3, Vector3};
    let n = n.min(res.frames.len() - 1);
    let frame = &res.frames[n];
    let rec = n.checked_sub(1).map(|k| &res.records[k]);
    let path = super::log::reference_points(&res.reference_path);
    let scene = super::log::scene_update(&res.hand, frame, rec, &path);
    let frames: std::collections::BTreeMap<String, Isometry3<f64>> = res
        .hand
        .bodies
        .iter()
        .zip(&frame.poses)
        .map(|(b, p)| (super::log::frame_id(&b.name), *p))
        .collect();
    let (az, el) = (35f64.to_radians(), 20f64.to_radians());
    // Screen coordinates (m): right and up.
    let project = |p: &Vector3<f64>| -> (f64, f64) {
        let x = p.x * az.cos() - p.y * az.sin();
        let depth = p.x * az.sin() + p.y * az.cos();
        (x, p.z * el.cos() - depth * el.sin())
    };
    let v = |p: &Option<foxglove::messages::Vector3>| {
        p.map_or(Vector3::zeros(), |p| Vector3::new(p.x, p.y, p.z))
    };
    let pose = |p: &Option<foxglove::messages::Pose>| -> Isometry3<f64> {
        let p = p.unwrap_or_default();
        let q = p.orientation.unwrap_or_default();
        Isometry3::from_parts(
            nalgebra::Translation3::from(v(&p.position)),
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q.w, q.x, q.y, q.z,
            )),
        )
    };
    let rgb = |c: &Option<foxglove::messages::Color>| {
        let c = c.unwrap_or_default();
        format!(
            "rgb({},{},{})",
            (255.0 * c.r).round(),
            (255.0 * c.g).round(),
            (255.0 * c.b).round()
        )
    };
    // Shapes in screen metres, drawn in the scene's order (bodies, tendons, arrows, path).
    enum Shape {
        Line(Vec<(f64, f64)>, String, f64),
        Circle((f64, f64), f64, String),
    }
    let mut shapes = Vec::new();
    for e in &scene.entities {
        let base = if e.frame_id == "palm" {
            Isometry3::identity()
        } else {
            frames[&e.frame_id]
        };
        for c in &e.cylinders {
            let m = base * pose(&c.pose);
            let h = v(&c.size).z / 2.0;
            let a = (m * Point3::new(0.0, 0.0, -h)).coords;
            let b = (m * Point3::new(0.0, 0.0, h)).coords;
            shapes.push(Shape::Line(
                vec![project(&a), project(&b)],
                rgb(&c.color),
                v(&c.size).x,
            ));
        }
        for sp in &e.spheres {
            let m = base * pose(&sp.pose);
            shapes.push(Shape::Circle(
                project(&m.translation.vector),
                v(&sp.size).x / 2.0,
                rgb(&sp.color),
            ));
        }
        for l in &e.lines {
            let m = base * pose(&l.pose);
            let pts = l
                .points
                .iter()
                .map(|p| project(&(m * Point3::new(p.x, p.y, p.z)).coords))
                .collect();
            shapes.push(Shape::Line(pts, rgb(&l.color), l.thickness));
        }
        for a in &e.arrows {
            let m = base * pose(&a.pose);
            let len = a.shaft_length + a.head_length;
            let tip = (m * Point3::new(len, 0.0, 0.0)).coords;
            let start = m.translation.vector;
            shapes.push(Shape::Line(
                vec![project(&start), project(&tip)],
                rgb(&a.color),
                a.shaft_diameter,
            ));
            shapes.push(Shape::Circle(
                project(&tip),
                a.head_diameter / 2.0,
                rgb(&a.color),
            ));
        }
    }
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in &shapes {
        let pts: Vec<(f64, f64)> = match s {
            Shape::Line(p, _, _) => p.clone(),
            Shape::Circle(c, r, _) => vec![(c.0 - r, c.1 - r), (c.0 + r, c.1 + r)],
        };
        for (x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    let (w, h, m) = (640.0, 560.0, 30.0);
    let scale = ((w - 2.0 * m) / (x1 - x0)).min((h - 2.0 * m - 40.0) / (y1 - y0));
    let sx = |x: f64| m + (x - x0) * scale;
    let sy = |y: f64| h - m - (y - y0) * scale;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{m}" y="22">/scene at t = {:.2} s: tendons by tension (blue 0 N → red {} N), contact forces (green, {} mm/N), reference path (cyan)</text>"#,
        frame.t,
        res.hand.spec.tendons.t_max,
        1e3 * super::log::ARROW_M_PER_N
    );
    for s in &shapes {
        match s {
            Shape::Line(p, c, t) => {
                let pts: Vec<String> = p
                    .iter()
                    .map(|(x, y)| format!("{:.1},{:.1}", sx(*x), sy(*y)))
                    .collect();
                let _ = writeln!(
                    out,
                    r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="{:.2}" stroke-linecap="round" stroke-opacity="0.9"/>"#,
                    pts.join(" "),
                    (t * scale).max(0.8)
                );
            }
            Shape::Circle((x, y), r, c) => {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="{:.2}" fill="{c}" fill-opacity="0.75"/>"#,
                    sx(*x),
                    sy(*y),
                    (r * scale).max(1.0)
                );
            }
        }
    }
    out.push_str("</svg>\n");
    out
}
