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
//! # Schema
//! Top level: `gravity` (3 numbers); tables `object` ([`ObjectSpec`]), `finger` ([`FingerSpec`]),
//! `joints` and `pads` ([`ContactParams`]), `tendons` ([`TendonParams`]), `control`
//! ([`ControlParams`]), `trajectory` ([`EllipseSpec`]). Unknown keys are errors.

use super::montana::{self, ContactCoords, place_k, psi_between};
use super::surface::{PlacedSurface, Surface};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use tendon_core::error::{Result, TendonError};
use tendon_core::model::{ConnectionKind, ConnectionLimits};
use tendon_core::source_error::toml_error;

/// The bundled default hand (human-finger sized; see the comments in the file).
pub const DEFAULT_HAND: &str = include_str!("hand.toml");

/// The whole hand description file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandSpec {
    /// Gravity in the palm frame (m/s²).
    #[serde(deserialize_with = "tendon_core::exact_len::array")]
    pub gravity: [f64; 3],
    /// The manipulated sphere.
    pub object: ObjectSpec,
    /// Finger geometry, masses and initial posture.
    pub finger: FingerSpec,
    /// Penalty and limit parameters of the finger joints.
    pub joints: ContactParams,
    /// Penalty and limit parameters of the fingerpad contacts.
    pub pads: ContactParams,
    /// Tendon elasticity and tension limits.
    pub tendons: TendonParams,
    /// Control loop parameters.
    pub control: ControlParams,
    /// Reference ellipse.
    pub trajectory: EllipseSpec,
}

/// The spherical object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Radius (m).
    pub radius: f64,
    /// Mass (kg); a solid sphere's inertia 2/5 m r².
    pub mass: f64,
}

/// The fingers (all alike).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerSpec {
    /// Number of fingers (1 to 6), evenly spaced about the palm z axis.
    pub count: usize,
    /// Phalanx lengths, proximal to distal (m).
    #[serde(deserialize_with = "tendon_core::exact_len::array")]
    pub lengths: [f64; 3],
    /// Phalanx radius (m): solid-cylinder inertia and drawing.
    pub radius: f64,
    /// Phalanx masses (kg).
    #[serde(deserialize_with = "tendon_core::exact_len::array")]
    pub masses: [f64; 3],
    /// Waist radius a of the saddle hyperboloids (m).
    pub saddle_a: f64,
    /// Axial scale c of the saddle hyperboloids (m), c > a.
    pub saddle_c: f64,
    /// Radius of the rolling cylinders of joints 2 and 3 (m).
    pub joint_radius: f64,
    /// Length of their contact line (m).
    pub joint_width: f64,
    /// Radius of the spherical fingerpad (m).
    pub pad_radius: f64,
    /// Initial flexion of joints 1, 2, 3 (degrees).
    #[serde(deserialize_with = "tendon_core::exact_len::array")]
    pub flexion: [f64; 3],
    /// Latitude of the pad contacts on the object (degrees, negative below the equator).
    pub contact_latitude: f64,
    /// Distance of the tendon sheaths from the phalanx axis (m).
    pub tendon_offset: f64,
    /// How the fingers leave the palm (see [`FingerLayout`]).
    pub layout: FingerLayout,
}

/// How the fingers leave the palm.
///
/// The second rolling axis of the saddle (ab/adduction) is the finger's palmar axis. For the
/// reference (33) to follow an object translation at constant orientation across a finger's
/// plane, the fingertip must move sideways while the pad turns only about axes tangent to the
/// object: the ab/adduction axis must then be perpendicular to the pad normal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FingerLayout {
    /// Straight fingers point up from the palm, palmar side towards the palm axis. The
    /// ab/adduction axis is horizontal and radial, along the pad normal: a sideways move would
    /// spin the pad about its normal, which the soft-finger contact forbids, so only
    /// translations within each finger's plane are reachable.
    Upright,
    /// Straight fingers reach in horizontally towards the palm axis, palmar side up, and curl up
    /// under the object. The ab/adduction axis is vertical and every object translation at
    /// constant orientation is reachable; gravity on the fingers loads the flexors.
    Cupped,
}

/// Penalty springs (9) and limits (25), Table I, of one family of connections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Normal stiffness (N/m).
    pub normal_stiffness: f64,
    /// Tangential stiffness (N/m).
    pub tangential_stiffness: f64,
    /// Stiffness of the constrained rotations (N·m/rad).
    pub rotational_stiffness: f64,
    /// Damping ratio of the springs (numerical dissipation added to (9)).
    pub damping_ratio: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Minimum normal force (N).
    pub f_min: f64,
    /// Maximum force module (N).
    pub f_max: f64,
    /// Torsion coefficient β of the friction cone (m⁻¹).
    pub torsion: f64,
}

/// Tendons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TendonParams {
    /// Stiffness k of every tendon (N/m), (7).
    pub stiffness: f64,
    /// Minimum tension (N), Table II.
    pub t_min: f64,
    /// Maximum tension (N), Table II.
    pub t_max: f64,
}

/// The control loop of section V.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlParams {
    /// Control rate (Hz).
    pub rate_hz: f64,
    /// Dynamics steps per control step.
    pub substeps: usize,
    /// Proportional gain K_p of (34) (1/s²).
    pub kp: f64,
    /// Derivative gain K_v of (34) (1/s).
    pub kv: f64,
    /// Barrier margin κ (N).
    pub kappa: f64,
    /// Newton iteration cap per control step.
    pub max_iterations: usize,
    /// Stopping test of the tension optimizer, λ²/2 ≤ tolerance · V (Newton decrement against
    /// the cost (30)); 1e-10 when absent. The library default 1e-12 takes 1.01 Newton steps
    /// per control step on the default hand instead of 0.69; the run agrees with it to about
    /// 1e-7 relative.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
}

/// [`ControlParams::tolerance`] when the file does not set it.
fn default_tolerance() -> f64 {
    1e-10
}

/// The reference: the object barycentre on an ellipse in the vertical x-z plane of the palm,
/// starting and ending at rest, orientation constant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipseSpec {
    /// Semi-axis along the palm x axis (m).
    pub semi_x: f64,
    /// Semi-axis along the palm z axis (m).
    pub semi_z: f64,
    /// Time for one revolution (s).
    pub period: f64,
}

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

/// A connection between body i (`None`: the palm) and body k, modelled by penalty springs.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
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

impl Connection {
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
    pub connections: Vec<Connection>,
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

impl HandSpec {
    /// Parses a hand description; `source` names the file in messages.
    pub fn from_toml(text: &str, source: &str) -> Result<Self> {
        let spec: HandSpec = toml::from_str(text)
            .map_err(|e| toml_error(text, source, e.span(), e.message(), &[]))?;
        spec.validate().map_err(|m| bad(format!("{source}: {m}")))?;
        Ok(spec)
    }

    /// The bundled default.
    pub fn default_hand() -> Self {
        Self::from_toml(DEFAULT_HAND, "<bundled hand.toml>").expect("the bundled hand is valid")
    }

    fn validate(&self) -> std::result::Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be positive, got {v}"))
            }
        };
        pos("object.radius", self.object.radius)?;
        pos("object.mass", self.object.mass)?;
        let f = &self.finger;
        if !(1..=6).contains(&f.count) {
            return Err(format!("finger.count must be 1 to 6, got {}", f.count));
        }
        for j in 0..3 {
            pos(&format!("finger.lengths[{j}]"), f.lengths[j])?;
            pos(&format!("finger.masses[{j}]"), f.masses[j])?;
            if !f.flexion[j].is_finite() || f.flexion[j].abs() > 80.0 {
                return Err(format!(
                    "finger.flexion[{j}] must be within ±80 degrees, got {}",
                    f.flexion[j]
                ));
            }
        }
        for (n, v) in [
            ("finger.radius", f.radius),
            ("finger.saddle_a", f.saddle_a),
            ("finger.saddle_c", f.saddle_c),
            ("finger.joint_radius", f.joint_radius),
            ("finger.joint_width", f.joint_width),
            ("finger.pad_radius", f.pad_radius),
            ("finger.tendon_offset", f.tendon_offset),
        ] {
            pos(n, v)?;
        }
        if f.saddle_c <= f.saddle_a {
            return Err(format!(
                "finger.saddle_c ({}) must exceed finger.saddle_a ({}) for a stable saddle contact",
                f.saddle_c, f.saddle_a
            ));
        }
        if f.contact_latitude.is_nan() || f.contact_latitude.abs() >= 60.0 {
            return Err(format!(
                "finger.contact_latitude must be within ±60 degrees, got {}",
                f.contact_latitude
            ));
        }
        if 2.0 * f.joint_radius > f.lengths.iter().cloned().fold(f64::INFINITY, f64::min) {
            return Err("finger.joint_radius is too large for the shortest phalanx".into());
        }
        for (name, c) in [("joints", &self.joints), ("pads", &self.pads)] {
            pos(&format!("{name}.normal_stiffness"), c.normal_stiffness)?;
            pos(
                &format!("{name}.tangential_stiffness"),
                c.tangential_stiffness,
            )?;
            pos(
                &format!("{name}.rotational_stiffness"),
                c.rotational_stiffness,
            )?;
            pos(&format!("{name}.mu"), c.mu)?;
            pos(&format!("{name}.f_max"), c.f_max)?;
            if !(c.damping_ratio.is_finite() && c.damping_ratio >= 0.0) {
                return Err(format!(
                    "{name}.damping_ratio must be ≥ 0, got {}",
                    c.damping_ratio
                ));
            }
            if !(c.f_min.is_finite() && c.f_min >= 0.0 && c.f_min < c.f_max) {
                return Err(format!(
                    "{name}.f_min must be in [0, f_max), got {}",
                    c.f_min
                ));
            }
            if !(c.torsion.is_finite() && c.torsion >= 0.0) {
                return Err(format!("{name}.torsion must be ≥ 0, got {}", c.torsion));
            }
        }
        pos("tendons.stiffness", self.tendons.stiffness)?;
        if !(self.tendons.t_min.is_finite()
            && self.tendons.t_min >= 0.0
            && self.tendons.t_min < self.tendons.t_max)
        {
            return Err("tendons: need 0 ≤ t_min < t_max".into());
        }
        let c = &self.control;
        pos("control.rate_hz", c.rate_hz)?;
        pos("control.kp", c.kp)?;
        pos("control.kv", c.kv)?;
        pos("control.kappa", c.kappa)?;
        if c.substeps == 0 || c.substeps > 1000 {
            return Err(format!(
                "control.substeps must be 1 to 1000, got {}",
                c.substeps
            ));
        }
        pos("control.tolerance", c.tolerance)?;
        if c.max_iterations == 0 {
            return Err("control.max_iterations must be at least 1".into());
        }
        pos("trajectory.period", self.trajectory.period)?;
        for (n, v) in [
            ("trajectory.semi_x", self.trajectory.semi_x),
            ("trajectory.semi_z", self.trajectory.semi_z),
        ] {
            if !(v.is_finite() && v.abs() < 0.05) {
                return Err(format!("{n} must be finite and below 0.05 m, got {v}"));
            }
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err("gravity must be finite".into());
        }
        Ok(())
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
                connections.push(Connection {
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
            connections.push(Connection {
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

    /// Errors in a hand file name its line, column and key on one line (issue 14), and a list of
    /// the wrong length is an error, not cut to size.
    #[test]
    fn hand_errors_name_the_line_and_key() {
        let line = |key: &str| {
            1 + DEFAULT_HAND
                .lines()
                .position(|l| l.starts_with(key))
                .unwrap()
        };
        let gravity = DEFAULT_HAND
            .lines()
            .find(|l| l.starts_with("gravity"))
            .unwrap();
        let text = DEFAULT_HAND.replace(gravity, "gravity = [0.0, 0.0, -9.81, 4.0]");
        let e = HandSpec::from_toml(&text, "h.toml")
            .unwrap_err()
            .to_string();
        let want = format!("h.toml:{}: column 11, key `gravity`", line("gravity"));
        assert!(
            e.starts_with(&want) && e.contains("4 numbers, expected 3"),
            "{e}"
        );
        let text = DEFAULT_HAND.replacen("count = ", "count = \"three\" #", 1);
        let e = HandSpec::from_toml(&text, "h.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("key `finger.count`") && !e.contains('\n'), "{e}");
        assert!(!e.contains(":0:"), "{e}");
    }

    /// The cylindrical joints are the core's line contact, whose line lies along y of {C_i}
    /// (`tendon_core::model::connection`): at the initial contact, y of the Gauss frame of both
    /// cylinders is their axis, and y is the one rotation the kind leaves free. The saddle and
    /// the pads are soft fingers (spin held, both rollings free).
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

    #[test]
    fn bad_files_are_named() {
        let err = HandSpec::from_toml("gravity = 3", "h.toml")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("h.toml"), "{err}");
        let text = DEFAULT_HAND.replace("saddle_c = 0.020", "saddle_c = 0.005");
        let err = HandSpec::from_toml(&text, "h.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("saddle_c"), "{err}");
    }
}
