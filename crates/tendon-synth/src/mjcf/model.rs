//! The MJCF document of a design: bodies, joints, pulleys, wrap sites, tendons, actuators and
//! sensors (the layout described in the module doc of [`super`]).

use super::xml::{Xml, num, vec3};
use super::{MjcfDesign, TendonKind, wrap_ratio};
use std::f64::consts::FRAC_PI_2;
use tendon_core::Result;

/// Half width of a tendon's lane along the joint axes (m): tendons run in parallel planes.
const LANE: f64 = 0.0025;
/// Length of the base link behind joint 1, where the tendons are anchored (m).
const BASE_LENGTH: f64 = 0.02;
/// Radius of the link capsules (m).
const LINK_RADIUS: f64 = 0.004;

impl MjcfDesign {
    /// The MJCF text (deterministic: the same design gives the same bytes).
    pub fn to_xml(&self, kind: TendonKind) -> Result<String> {
        let ratios = (0..self.n())
            .map(|i| match kind {
                TendonKind::Spatial => wrap_ratio(i, &self.joint_ranges[i]),
                TendonKind::Fixed => Ok(2.0),
            })
            .collect::<Result<Vec<f64>>>()?;
        let mut x = Xml::new();
        x.open("mujoco", &[("model", format!("tendon design {}", self.id))]);
        x.empty(
            "compiler",
            &[("angle", "radian".into()), ("autolimits", "true".into())],
        );
        self.defaults(&mut x);
        x.open("worldbody", &[]);
        x.empty(
            "light",
            &[
                ("pos", "0 -0.4 0.4".into()),
                ("dir", "0 1 -1".into()),
                ("directional", "true".into()),
            ],
        );
        let c = std::f64::consts::FRAC_1_SQRT_2;
        x.open(
            "body",
            &[("name", "base".into()), ("quat", vec3([c, c, 0.0]) + " 0")],
        );
        x.empty(
            "geom",
            &[
                ("name", "base".into()),
                ("class", "link".into()),
                ("fromto", format!("{} 0 0 0 0 0", num(-BASE_LENGTH))),
            ],
        );
        if kind == TendonKind::Spatial {
            for j in 0..self.m() {
                x.empty(
                    "site",
                    &[
                        ("name", format!("{}_anchor", self.tendon_names[j])),
                        ("pos", vec3([-BASE_LENGTH, 0.0, lane(j, self.m())])),
                    ],
                );
            }
        }
        for (i, &ratio) in ratios.iter().enumerate() {
            if kind == TendonKind::Spatial {
                self.parent_sites(&mut x, i, ratio);
            }
            self.link(&mut x, i, kind, ratio);
        }
        for _ in 0..=self.n() {
            x.close("body");
        }
        x.close("worldbody");
        x.open("tendon", &[]);
        for j in 0..self.m() {
            match kind {
                TendonKind::Spatial => self.spatial(&mut x, j),
                TendonKind::Fixed => self.fixed(&mut x, j),
            }
        }
        x.close("tendon");
        x.open("actuator", &[]);
        let limit = format!("0 {}", num(self.max_force));
        for t in &self.tendon_names {
            x.empty(
                "motor",
                &[
                    ("name", t.clone()),
                    ("tendon", t.clone()),
                    ("gear", "-1".into()),
                    ("ctrlrange", limit.clone()),
                    ("forcerange", limit.clone()),
                ],
            );
        }
        x.close("actuator");
        x.open("sensor", &[]);
        for t in &self.tendon_names {
            x.empty(
                "tendonpos",
                &[("name", format!("{t}_length")), ("tendon", t.clone())],
            );
        }
        for t in &self.tendon_names {
            x.empty(
                "actuatorfrc",
                &[("name", format!("{t}_force")), ("actuator", t.clone())],
            );
        }
        x.close("sensor");
        x.close("mujoco");
        Ok(x.finish())
    }

    fn defaults(&self, x: &mut Xml) {
        x.open("default", &[]);
        x.empty(
            "geom",
            &[("contype", "0".into()), ("conaffinity", "0".into())],
        );
        x.empty("site", &[("size", "0.0008".into())]);
        x.empty(
            "tendon",
            &[("width", "0.0006".into()), ("rgba", "0.9 0.2 0.2 1".into())],
        );
        x.open("default", &[("class", "link".into())]);
        x.empty(
            "geom",
            &[
                ("type", "capsule".into()),
                ("size", num(LINK_RADIUS)),
                ("rgba", "0.8 0.7 0.5 1".into()),
            ],
        );
        x.close("default");
        x.open("default", &[("class", "pulley".into())]);
        x.empty(
            "geom",
            &[
                ("type", "cylinder".into()),
                ("density", "0".into()),
                ("rgba", "0.3 0.5 0.9 0.5".into()),
            ],
        );
        x.close("default");
        x.close("default");
    }

    /// The pose of joint i's body in its parent: translation and rotation `Rx(α_{i−1}) Rz(θ_i)`.
    fn joint_pose(&self, i: usize) -> ([f64; 3], Rot) {
        let theta = self.chain[i].theta;
        if i == 0 {
            ([0.0; 3], Rot::new(0.0, theta))
        } else {
            let p = &self.chain[i - 1];
            ([p.a, 0.0, p.d], Rot::new(p.alpha, theta))
        }
    }

    /// Wrap-site distance of tendon j at joint i (m): inside `(r, r / sin(h/2))`.
    pub(super) fn site_distance(&self, j: usize, i: usize, ratio: f64) -> f64 {
        self.matrix[j][i].abs() * (0.5 * (1.0 + ratio)).min(2.0)
    }

    /// Last joint (0-based) tendon j acts on.
    fn last_joint(&self, j: usize) -> usize {
        self.matrix[j].iter().rposition(|&a| a != 0.0).unwrap_or(0)
    }

    /// Sites of joint i held by its parent: per tendon with a pulley there, the site before the
    /// pulley and the side site.
    fn parent_sites(&self, x: &mut Xml, i: usize, ratio: f64) {
        let (p, rot) = self.joint_pose(i);
        let mid = 0.5 * (self.joint_ranges[i][0] + self.joint_ranges[i][1]);
        for j in 0..self.m() {
            let a = self.matrix[j][i];
            if a == 0.0 || i > self.last_joint(j) {
                continue;
            }
            let (d, z) = (self.site_distance(j, i, ratio), lane(j, self.m()));
            let side = mid + a.signum() * FRAC_PI_2;
            let name = format!("{}_{}", self.tendon_names[j], self.joint_names[i]);
            for (suffix, local) in [
                ("in", [-d * mid.cos(), -d * mid.sin(), z]),
                ("side", [d * side.cos(), d * side.sin(), z]),
            ] {
                x.empty(
                    "site",
                    &[
                        ("name", format!("{name}_{suffix}")),
                        ("pos", vec3(add(p, rot.apply(local)))),
                    ],
                );
            }
        }
    }

    /// Opens link i's body: its joint, capsule, pulleys and (spatial) the sites after the pulleys
    /// and on the axis.
    fn link(&self, x: &mut Xml, i: usize, kind: TendonKind, ratio: f64) {
        let (p, rot) = self.joint_pose(i);
        let mut attrs = vec![("name", format!("link{}", i + 1))];
        if p != [0.0; 3] {
            attrs.push(("pos", vec3(p)));
        }
        if !rot.is_identity() {
            attrs.push(("quat", rot.quat()));
        }
        x.open("body", &attrs);
        let r = self.joint_ranges[i];
        x.empty(
            "joint",
            &[
                ("name", self.joint_names[i].clone()),
                ("type", "hinge".into()),
                ("axis", "0 0 1".into()),
                ("range", format!("{} {}", num(r[0]), num(r[1]))),
            ],
        );
        let row = &self.chain[i];
        let end = [row.a, 0.0, row.d];
        if end == [0.0; 3] {
            x.empty(
                "geom",
                &[
                    ("name", format!("link{}", i + 1)),
                    ("type", "sphere".into()),
                    ("size", num(LINK_RADIUS)),
                ],
            );
        } else {
            x.empty(
                "geom",
                &[
                    ("name", format!("link{}", i + 1)),
                    ("class", "link".into()),
                    ("fromto", format!("0 0 0 {}", vec3(end))),
                ],
            );
        }
        for j in 0..self.m() {
            let a = self.matrix[j][i];
            if i > self.last_joint(j) {
                continue;
            }
            let name = format!("{}_{}", self.tendon_names[j], self.joint_names[i]);
            let z = lane(j, self.m());
            if a != 0.0 {
                x.empty(
                    "geom",
                    &[
                        ("name", format!("{name}_pulley")),
                        ("class", "pulley".into()),
                        ("pos", vec3([0.0, 0.0, z])),
                        ("size", format!("{} {}", num(a.abs()), num(0.4 * LANE))),
                    ],
                );
            }
            if kind == TendonKind::Spatial {
                let (suffix, pos) = if a != 0.0 {
                    ("out", [self.site_distance(j, i, ratio), 0.0, z])
                } else {
                    ("axis", [0.0, 0.0, z])
                };
                x.empty(
                    "site",
                    &[("name", format!("{name}_{suffix}")), ("pos", vec3(pos))],
                );
            }
        }
        if i + 1 == self.n() {
            x.empty("site", &[("name", "fingertip".into()), ("pos", vec3(end))]);
        }
    }

    fn spatial(&self, x: &mut Xml, j: usize) {
        let t = &self.tendon_names[j];
        x.open("spatial", &[("name", t.clone())]);
        x.empty("site", &[("site", format!("{t}_anchor"))]);
        for i in 0..=self.last_joint(j) {
            let name = format!("{t}_{}", self.joint_names[i]);
            if self.matrix[j][i] == 0.0 {
                x.empty("site", &[("site", format!("{name}_axis"))]);
            } else {
                x.empty("site", &[("site", format!("{name}_in"))]);
                x.empty(
                    "geom",
                    &[
                        ("geom", format!("{name}_pulley")),
                        ("sidesite", format!("{name}_side")),
                    ],
                );
                x.empty("site", &[("site", format!("{name}_out"))]);
            }
        }
        x.close("spatial");
    }

    fn fixed(&self, x: &mut Xml, j: usize) {
        x.open("fixed", &[("name", self.tendon_names[j].clone())]);
        for (i, &a) in self.matrix[j].iter().enumerate() {
            if a != 0.0 {
                x.empty(
                    "joint",
                    &[("joint", self.joint_names[i].clone()), ("coef", num(-a))],
                );
            }
        }
        x.close("fixed");
    }
}

/// Offset of tendon j's lane along the joint axes (m), the lanes centred on the links.
fn lane(j: usize, m: usize) -> f64 {
    (j as f64 - 0.5 * (m as f64 - 1.0)) * LANE
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The rotation `Rx(α) Rz(θ)`.
#[derive(Debug, Clone, Copy)]
struct Rot {
    alpha: f64,
    theta: f64,
}

impl Rot {
    fn new(alpha: f64, theta: f64) -> Self {
        Rot { alpha, theta }
    }

    fn is_identity(&self) -> bool {
        self.alpha == 0.0 && self.theta == 0.0
    }

    fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        let (st, ct) = self.theta.sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        let (x, y, z) = (ct * v[0] - st * v[1], st * v[0] + ct * v[1], v[2]);
        [x, ca * y - sa * z, sa * y + ca * z]
    }

    /// MuJoCo's `quat` (w x y z) of `Rx(α) Rz(θ)`: `(cos α/2, sin α/2, 0, 0) ⊗ (cos θ/2, 0, 0, sin θ/2)`.
    fn quat(&self) -> String {
        let (sa, ca) = (0.5 * self.alpha).sin_cos();
        let (st, ct) = (0.5 * self.theta).sin_cos();
        format!("{} {}", vec3([ca * ct, sa * ct, -sa * st]), num(ca * st))
    }
}
