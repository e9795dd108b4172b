//! The hand description: a TOML file ([`HandSpec`], the bundled default is [`DEFAULT_HAND`]) and
//! the model built from it ([`Hand`]): bodies, connections with their surfaces and initial
//! contact coordinates, tendon routes, and the initial poses.
//!
//! # Layout (section VI, Fig. 2)
//! `finger.count` fingers evenly spaced about the palm z axis (palm frame {P}: z up, gravity
//! along −z), each of three phalanges (bodies `3f`, `3f+1`, `3f+2`), then the object (the last
//! body). Connections of finger f, in this order:
//! 1. joint 1 (metacarpal): two crossed hyperboloids of one sheet in point contact, the fixed one
//!    on the palm, a 2-DoF rolling saddle (constrained: 3 translations and the spin about the
//!    normal, components `[f_x, f_y, f_z, m_z]`: the core's
//!    [`ConnectionKind::SoftFinger`]);
//! 2. joints 2 and 3: two cylinders in line contact along the y axis of {C_i} (the cylinder
//!    axis), a 1-DoF rolling hinge (constrained: 3 translations, the tilt about x and the spin,
//!    `[f_x, f_y, f_z, m_x, m_z]`: [`ConnectionKind::LineContact`]);
//! 3. the spherical fingerpad on the object sphere, a soft-finger contact (`[f_x, f_y, f_z, m_z]`).
//!
//! All are unilateral. Tendons of finger f (8f .. 8f+7): 1 and 2 flex and extend the distal
//! phalanx, 3 and 4 the middle one, 5 and 6 the proximal one (palmar and dorsal sheaths at
//! `finger.tendon_offset` from the phalanx axes), 7 and 8 abduct and adduct the proximal phalanx
//! (lateral sheaths). Every tendon leaves its motor through a sheath fixed to the palm below the
//! saddle joint.
//!
//! # Placement
//! The fingers are built straight (all contact coordinates zero), rolled into the initial
//! flexion by integrating Montana's equations (14) at each joint, and the finger base radius and
//! the object height are then chosen so that the three pads touch the object at
//! `finger.contact_latitude`: the chain closes exactly at t = 0.
//!
//!
//! The description file and its schema: [`HandSpec`] (module `spec`).

mod spec;

pub use spec::{
    ContactParams, ControlParams, DEFAULT_HAND, EllipseSpec, FingerLayout, FingerSpec, HandSpec,
    ObjectSpec, TendonParams,
};

use super::montana::{self, ContactCoords, place_k, psi_between};
use super::surface::{PlacedSurface, Surface};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use tendon_core::error::{Result, TendonError};
use tendon_core::model::{ConnectionKind, ConnectionLimits};

/// A rigid body of the hand.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyModel {
    /// Name (`finger1/phalanx2`, `object`).
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Principal inertia about the barycentre, along the body axes (kg·m²).
    pub inertia: Vector3<f64>,
    /// Drawing radius (m).
    pub radius: f64,
    /// Drawing length along the body z axis (m); 0 for a sphere.
    pub length: f64,
}

/// A connection of the simulated hand between body i (`None`: the palm) and body k: two surfaces
/// rolling on each other (Montana's contact coordinates (14)), held together by penalty springs
/// (8)-(10). Its kind and Table I limits are the core's ([`RollingContact::limits`]); what it adds
/// to the quasi-static [`tendon_core::model::Connection`] is the geometry the dynamics needs.
#[derive(Debug, Clone, PartialEq)]
pub struct RollingContact {
    /// Name (`finger1/joint1`, `finger1/pad`).
    pub name: String,
    /// Kind and force components (in {C_i}, [`ConnectionKind::components`]): the saddle and
    /// the pad soft fingers, the cylindrical joints line contacts along y.
    pub kind: ConnectionKind,
    /// Body i, or `None` for the palm (its surface pose is then in {P}).
    pub body_i: Option<usize>,
    /// Body k.
    pub body_k: usize,
    /// Surface of body i.
    pub surf_i: PlacedSurface,
    /// Surface of body k.
    pub surf_k: PlacedSurface,
    /// Springs and limits.
    pub params: ContactParams,
    /// Contact coordinates at t = 0.
    pub coords0: ContactCoords,
    /// Length of the contact line (line contacts), m.
    pub width: f64,
}

impl RollingContact {
    /// Its kind and Table I limits, for the core's layout builder
    /// ([`tendon_core::model::problem_layout`]).
    pub fn limits(&self) -> ConnectionLimits {
        ConnectionLimits {
            kind: self.kind,
            mu: self.params.mu,
            f_min: self.params.f_min,
            f_max: Some(self.params.f_max),
            torsion: Some(self.params.torsion),
        }
    }
}

/// A tendon: the points it is fixed to or passes through, from the motor sheath on the palm
/// (`None`) to its anchor; points in the frame of their body.
#[derive(Debug, Clone, PartialEq)]
pub struct TendonRoute {
    /// Name (`finger1/tendon3`).
    pub name: String,
    /// Path points (body or `None` for the palm, point in that frame).
    pub points: Vec<(Option<usize>, Vector3<f64>)>,
}

/// The hand model built from a [`HandSpec`].
#[derive(Debug, Clone, PartialEq)]
pub struct Hand {
    /// The description it was built from.
    pub spec: HandSpec,
    /// Bodies: 3 phalanges per finger, then the object.
    pub bodies: Vec<BodyModel>,
    /// Index of the object body.
    pub object: usize,
    /// Connections, 4 per finger (joint 1, joint 2, joint 3, pad).
    pub connections: Vec<RollingContact>,
    /// Tendons, 8 per finger.
    pub tendons: Vec<TendonRoute>,
    /// Poses of the bodies at t = 0 (in {P}).
    pub initial: Vec<Isometry3<f64>>,
}

fn bad(msg: String) -> TendonError {
    TendonError::InvalidArgument(msg)
}

fn iso(rot: Matrix3<f64>, pos: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(pos),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot)),
    )
}

/// A surface whose frame {S} has the axes `x`, `y`, `z` (columns) and origin `o` in the body frame.
fn placed(surface: Surface, x: Vector3<f64>, z: Vector3<f64>, o: Vector3<f64>) -> PlacedSurface {
    PlacedSurface {
        surface,
        pose: iso(Matrix3::from_columns(&[x, z.cross(&x), z]), o),
    }
}

/// Rolls a contact from `c` by integrating Montana's equations (14) with the constant rolling
/// velocity `omega` (in {C_i}) for unit time (RK4, 200 steps).
fn roll(
    si: &PlacedSurface,
    sk: &PlacedSurface,
    mut c: ContactCoords,
    omega: Vector2<f64>,
) -> ContactCoords {
    let steps = 200;
    let h = 1.0 / steps as f64;
    for n in 0..steps {
        c = montana::rk4_step(si, sk, &c, &|_| omega, n as f64 * h, h);
    }
    c
}

impl Hand {
    /// The model of the bundled default hand.
    pub fn default_hand() -> Self {
        Self::build(&HandSpec::default_hand()).expect("the bundled hand builds")
    }

    /// Builds bodies, connections, tendons and the initial poses from a description.
    pub fn build(spec: &HandSpec) -> Result<Self> {
        let f = &spec.finger;
        let (ex, ey, ez) = (Vector3::x(), Vector3::y(), Vector3::z());
        let [l1, l2, l3] = f.lengths;
        let saddle = Surface::Hyperboloid {
            a: f.saddle_a,
            c: f.saddle_c,
        };
        let cyl = Surface::Cylinder {
            radius: f.joint_radius,
        };
        let (a, rj, rp) = (f.saddle_a, f.joint_radius, f.pad_radius);
        // Surfaces in the finger frame {F} (base at the origin, x towards the palm axis, z up) and
        // in the phalanx frames (barycentre, z along the phalanx, x palmar).
        let palm_saddle = placed(saddle, ez, ey, -a * ez);
        let base_saddle = placed(saddle, -ez, ex, Vector3::new(0.0, 0.0, -l1 / 2.0 + a));
        let distal_cyl = |l: f64| placed(cyl, ez, ey, Vector3::new(0.0, 0.0, l / 2.0 - rj));
        let proximal_cyl = |l: f64| placed(cyl, -ez, ey, Vector3::new(0.0, 0.0, -l / 2.0 + rj));
        let pad_centre = Vector3::new(0.0, 0.0, l3 / 2.0 - rp);
        let pad = placed(Surface::Sphere { radius: rp }, ex, ey, pad_centre);
        let surfaces = [
            (palm_saddle, base_saddle, -std::f64::consts::FRAC_PI_2),
            (distal_cyl(l1), proximal_cyl(l2), std::f64::consts::PI),
            (distal_cyl(l2), proximal_cyl(l3), std::f64::consts::PI),
        ];
        // Roll the straight finger into its flexion.
        let mut coords = [ContactCoords {
            alpha_i: Vector2::zeros(),
            alpha_k: Vector2::zeros(),
            psi: 0.0,
        }; 3];
        let mut local = [Isometry3::identity(); 3];
        let mut prev = Isometry3::identity();
        for j in 0..3 {
            let (si, sk, psi) = surfaces[j];
            let c0 = ContactCoords {
                alpha_i: Vector2::zeros(),
                alpha_k: Vector2::zeros(),
                psi,
            };
            coords[j] = roll(&si, &sk, c0, Vector2::new(0.0, f.flexion[j].to_radians()));
            local[j] = place_k(&prev, &si, &sk, &coords[j]);
            prev = local[j];
        }
        let pad_in_f = local[2] * nalgebra::Point3::from(pad_centre);
        let lat = f.contact_latitude.to_radians();
        let reach = spec.object.radius + rp;
        let rho_pad = reach * lat.cos();
        // The finger frame {F} has x palmar and z along the straight finger: (x_f, e_z) upright,
        // (e_z, x_f) cupped, with x_f towards the palm axis.
        let (inwards, up) = match f.layout {
            FingerLayout::Upright => (pad_in_f.x, pad_in_f.z),
            FingerLayout::Cupped => (pad_in_f.z, pad_in_f.x),
        };
        let base_radius = rho_pad + inwards;
        if base_radius <= f.radius {
            return Err(bad(format!(
                "the fingers do not reach around the object: base radius {base_radius:.4} m (flex less or use a larger object)"
            )));
        }
        let object_z = up - reach * lat.sin();
        let object_pose = Isometry3::translation(0.0, 0.0, object_z);
        let object_surface = placed(
            Surface::Sphere {
                radius: spec.object.radius,
            },
            ex,
            ez,
            Vector3::zeros(),
        );

        let mut bodies = Vec::new();
        let mut initial = Vec::new();
        let mut connections = Vec::new();
        let mut tendons = Vec::new();
        let n_obj = 3 * f.count;
        let d = f.tendon_offset;
        for fi in 0..f.count {
            let phi = 2.0 * std::f64::consts::PI * fi as f64 / f.count as f64;
            let xf = -Vector3::new(phi.cos(), phi.sin(), 0.0);
            let (fx, fz) = match f.layout {
                FingerLayout::Upright => (xf, ez),
                FingerLayout::Cupped => (ez, xf),
            };
            let frame = iso(
                Matrix3::from_columns(&[fx, fz.cross(&fx), fz]),
                -base_radius * xf,
            );
            for (j, local_pose) in local.iter().enumerate() {
                let (m, l, r) = (f.masses[j], f.lengths[j], f.radius);
                bodies.push(BodyModel {
                    name: format!("finger{}/phalanx{}", fi + 1, j + 1),
                    mass: m,
                    inertia: Vector3::new(
                        m * (3.0 * r * r + l * l) / 12.0,
                        m * (3.0 * r * r + l * l) / 12.0,
                        m * r * r / 2.0,
                    ),
                    radius: r,
                    length: l,
                });
                initial.push(frame * local_pose);
            }
            let b = 3 * fi;
            let kinds = [
                ConnectionKind::SoftFinger,
                ConnectionKind::LineContact,
                ConnectionKind::LineContact,
            ];
            for j in 0..3 {
                let (si, sk, _) = surfaces[j];
                let surf_i = if j == 0 {
                    PlacedSurface {
                        surface: si.surface,
                        pose: frame * si.pose,
                    }
                } else {
                    si
                };
                connections.push(RollingContact {
                    name: format!("finger{}/joint{}", fi + 1, j + 1),
                    kind: kinds[j],
                    body_i: if j == 0 { None } else { Some(b + j - 1) },
                    body_k: b + j,
                    surf_i,
                    surf_k: sk,
                    params: spec.joints.clone(),
                    coords0: coords[j],
                    width: if j == 0 { 0.0 } else { f.joint_width },
                });
            }
            // Pad on object: contact point on the line of centres.
            let pad_world = initial[b + 2] * nalgebra::Point3::from(pad_centre);
            let dir = (pad_world.coords - object_pose.translation.vector).normalize();
            let pc = object_pose.translation.vector + spec.object.radius * dir;
            let in_pad = pad
                .pose
                .inverse_transform_point(&initial[b + 2].inverse_transform_point(&pc.into()));
            let in_obj = object_surface
                .pose
                .inverse_transform_point(&object_pose.inverse_transform_point(&pc.into()));
            let alpha_i = pad.surface.coordinates_of(in_pad.coords);
            let alpha_k = object_surface.surface.coordinates_of(in_obj.coords);
            let (fi_rot, _, _) = pad.frame_in_body(alpha_i);
            let (fk_rot, _, _) = object_surface.frame_in_body(alpha_k);
            let wi = initial[b + 2].rotation.to_rotation_matrix().matrix() * fi_rot;
            let wk = object_pose.rotation.to_rotation_matrix().matrix() * fk_rot;
            connections.push(RollingContact {
                name: format!("finger{}/pad", fi + 1),
                kind: ConnectionKind::SoftFinger,
                body_i: Some(b + 2),
                body_k: n_obj,
                surf_i: pad,
                surf_k: object_surface,
                params: spec.pads.clone(),
                coords0: ContactCoords {
                    alpha_i,
                    alpha_k,
                    psi: psi_between(&wi, &wk),
                },
                width: 0.0,
            });
            // Tendons: palm sheath below the saddle, then sheaths near the ends of each phalanx.
            let palm_point = |side: Vector3<f64>| -> Vector3<f64> {
                (frame * nalgebra::Point3::from(0.009 * side - 0.010 * ez)).coords
            };
            let near =
                |j: usize, side: Vector3<f64>, distal: bool| -> (Option<usize>, Vector3<f64>) {
                    let l = f.lengths[j];
                    let z = if distal {
                        l / 2.0 - 0.004
                    } else {
                        -l / 2.0 + 0.004
                    };
                    (Some(b + j), d * side + z * ez)
                };
            for (t, (side, last)) in [
                (ex, 2),
                (-ex, 2),
                (ex, 1),
                (-ex, 1),
                (ex, 0),
                (-ex, 0),
                (ey, 0),
                (-ey, 0),
            ]
            .into_iter()
            .enumerate()
            {
                let mut points = vec![(None, palm_point(side))];
                for j in 0..=last {
                    points.push(near(j, side, false));
                    if j < last {
                        points.push(near(j, side, true));
                    }
                }
                tendons.push(TendonRoute {
                    name: format!("finger{}/tendon{}", fi + 1, t + 1),
                    points,
                });
            }
        }
        let (m, r) = (spec.object.mass, spec.object.radius);
        bodies.push(BodyModel {
            name: "object".into(),
            mass: m,
            inertia: Vector3::repeat(0.4 * m * r * r),
            radius: r,
            length: 0.0,
        });
        initial.push(object_pose);
        Ok(Hand {
            spec: spec.clone(),
            bodies,
            object: n_obj,
            connections,
            tendons,
            initial,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn line_contacts_lie_along_the_cylinder_axes() {
        let hand = Hand::default_hand();
        let mut lines = 0;
        for (n, c) in hand.connections.iter().enumerate() {
            let expected = if n % 4 == 1 || n % 4 == 2 {
                ConnectionKind::LineContact
            } else {
                ConnectionKind::SoftFinger
            };
            assert_eq!(c.kind, expected, "{}", c.name);
            if c.kind != ConnectionKind::LineContact {
                continue;
            }
            lines += 1;
            for (surf, alpha) in [
                (&c.surf_i, c.coords0.alpha_i),
                (&c.surf_k, c.coords0.alpha_k),
            ] {
                assert!(
                    matches!(surf.surface, Surface::Cylinder { .. }),
                    "{}",
                    c.name
                );
                let (frame, _, _) = surf.frame_in_body(alpha);
                let axis = surf.pose.rotation * Vector3::z();
                assert!(
                    (frame.column(1).dot(&axis).abs() - 1.0).abs() < 1e-12,
                    "{}",
                    c.name
                );
            }
            let free: Vec<usize> = (0..3)
                .filter(|a| !c.kind.moment_axes().contains(a))
                .collect();
            assert_eq!(free, vec![1], "{}", c.name);
        }
        assert_eq!(lines, 6);
    }

    #[test]
    fn both_layouts_close_their_chains() {
        let cupped = DEFAULT_HAND.replace("layout = \"upright\"", "layout = \"cupped\"");
        assert_ne!(cupped, DEFAULT_HAND);
        for text in [DEFAULT_HAND, cupped.as_str()] {
            closes_its_chains(&Hand::build(&HandSpec::from_toml(text, "h.toml").unwrap()).unwrap());
        }
    }

    fn closes_its_chains(hand: &Hand) {
        assert_eq!(hand.bodies.len(), 10);
        assert_eq!(hand.connections.len(), 12);
        assert_eq!(hand.tendons.len(), 24);
        for c in &hand.connections {
            let gi = c.body_i.map_or(Isometry3::identity(), |i| hand.initial[i]);
            let gk = place_k(&gi, &c.surf_i, &c.surf_k, &c.coords0);
            let actual = hand.initial[c.body_k];
            assert!(
                (gk.translation.vector - actual.translation.vector).norm() < 1e-9,
                "{}",
                c.name
            );
            assert!(gk.rotation.angle_to(&actual.rotation) < 1e-7, "{}", c.name);
        }
        // The object sits on the palm axis, inside the three fingers.
        let obj = hand.initial[hand.object].translation.vector;
        assert!(obj.x.abs() < 1e-12 && obj.y.abs() < 1e-12);
    }
}
