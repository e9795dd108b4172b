//! Joints and contacts as penalty springs: the actual relative displacement of the two contact
//! points and frames (the finite form of (8)), the elastic force (9) with a damper, unilateral
//! (a separating contact carries no force), its wrenches (10), and the rolling update of the
//! contact coordinates by Montana's equations (14)-(15).

use super::bodies::{BodyState, rotation_vector};
use super::hand::RollingContact;
use super::montana::{self, flip};
use super::surface::LocalGeometry;
use nalgebra::{Matrix3, Vector2, Vector3};
use tendon_core::model::ConnectionKind;

/// Geometry and kinematics of one connection at the current state, in {C_i}.
#[derive(Debug, Clone, Copy)]
pub struct ContactGeom {
    /// Axes of {C_i} in {P} (columns x, y, z; z the outward normal of body i).
    pub frame: Matrix3<f64>,
    /// Contact point of body i in {P}.
    pub p_i: Vector3<f64>,
    /// Contact point of body k in {P}.
    pub p_k: Vector3<f64>,
    /// Local geometry of surface i.
    pub gi: LocalGeometry,
    /// Local geometry of surface k.
    pub gk: LocalGeometry,
    /// Displacement of k's point from i's, in {C_i}: `d_z < 0` is penetration.
    pub disp: Vector3<f64>,
    /// Rotation of k's frame away from its rolling position (axis-angle, {C_i}).
    pub rot: Vector3<f64>,
    /// Velocity of k's material point relative to i's at the contact, {C_i}.
    pub vel: Vector3<f64>,
    /// Angular velocity of k relative to i, {C_i}.
    pub omega: Vector3<f64>,
}

fn pose_of(bodies: &[BodyState], b: Option<usize>) -> Option<&BodyState> {
    b.map(|i| &bodies[i])
}

/// Evaluates the connection `c` at the state `bodies` with contact coordinates `coords`.
pub fn geometry(
    c: &RollingContact,
    bodies: &[BodyState],
    coords: &montana::ContactCoords,
) -> ContactGeom {
    let (ri_b, pi_b, gi) = c.surf_i.frame_in_body(coords.alpha_i);
    let (rk_b, pk_b, gk) = c.surf_k.frame_in_body(coords.alpha_k);
    let (frame, p_i, vi, wi) = match pose_of(bodies, c.body_i) {
        Some(s) => {
            let r = s.rotation();
            let p = s.position() + r * pi_b;
            (r * ri_b, p, s.point_velocity(&p), s.w)
        }
        None => (ri_b, pi_b, Vector3::zeros(), Vector3::zeros()),
    };
    let sk = &bodies[c.body_k];
    let rk = sk.rotation();
    let p_k = sk.position() + rk * pk_b;
    let fk = rk * rk_b;
    let ideal = frame * flip(coords.psi);
    let rot_w = rotation_vector(&(fk * ideal.transpose()));
    let ft = frame.transpose();
    ContactGeom {
        frame,
        p_i,
        p_k,
        gi,
        gk,
        disp: ft * (p_k - p_i),
        rot: ft * rot_w,
        vel: ft * (sk.point_velocity(&p_k) - vi),
        omega: ft * (sk.w - wi),
    }
}

/// Damping coefficients of a connection: 2ζ√(k m) with the reduced mass and inertia of its bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// Normal (N·s/m).
    pub normal: f64,
    /// Tangential (N·s/m).
    pub tangential: f64,
    /// Rotational (N·m·s/rad).
    pub rotational: f64,
}

impl Damping {
    /// From the connection parameters and the reduced mass `m` and inertia `i` of its bodies.
    pub fn new(c: &RollingContact, m: f64, i: f64) -> Self {
        let z = 2.0 * c.params.damping_ratio;
        Damping {
            normal: z * (c.params.normal_stiffness * m).sqrt(),
            tangential: z * (c.params.tangential_stiffness * m).sqrt(),
            rotational: z * (c.params.rotational_stiffness * i).sqrt(),
        }
    }
}

/// The penalty force on body k in {C_i}: `[f_x, f_y, f_z, moments...]` in the order of the
/// connection kind (length [`ConnectionKind::size`], the rest zero). Zero when the contact
/// separates (`d_z > 0`); the normal force never pulls.
pub fn penalty(c: &RollingContact, d: &Damping, g: &ContactGeom) -> [f64; 5] {
    let mut out = [0.0; 5];
    if g.disp.z > 0.0 {
        return out;
    }
    let p = &c.params;
    out[0] = -p.tangential_stiffness * g.disp.x - d.tangential * g.vel.x;
    out[1] = -p.tangential_stiffness * g.disp.y - d.tangential * g.vel.y;
    out[2] = (-p.normal_stiffness * g.disp.z - d.normal * g.vel.z).max(0.0);
    for (n, &a) in c.kind.moment_axes().iter().enumerate() {
        out[3 + n] = -p.rotational_stiffness * g.rot[a] - d.rotational * g.omega[a];
    }
    out
}

/// Force and moment in {P} of the force components `f` (as from [`penalty`]) acting on body k.
pub fn world_force(
    kind: ConnectionKind,
    frame: &Matrix3<f64>,
    f: &[f64],
) -> (Vector3<f64>, Vector3<f64>) {
    let force = frame * Vector3::new(f[0], f[1], f[2]);
    let mut m = Vector3::zeros();
    for (n, &a) in kind.moment_axes().iter().enumerate() {
        m[a] = f[3 + n];
    }
    (force, frame * m)
}

/// Rolling velocity (ω_x, ω_y) that drives the contact coordinates: both components for point
/// contacts, only the one about the cylinder axis (y of {C_i}) for line contacts.
pub fn rolling(kind: ConnectionKind, omega: &Vector3<f64>) -> Vector2<f64> {
    match kind {
        ConnectionKind::LineContact => Vector2::new(0.0, omega.y),
        _ => Vector2::new(omega.x, omega.y),
    }
}

/// Advances the contact coordinates by one Euler step of Montana's equations (14).
pub fn advance(kind: ConnectionKind, g: &ContactGeom, coords: &mut montana::ContactCoords, h: f64) {
    let r = montana::rates(&g.gi, &g.gk, coords.psi, rolling(kind, &g.omega));
    coords.alpha_i += h * r.alpha_i;
    coords.alpha_k += h * r.alpha_k;
    coords.psi += h * r.psi;
}

/// The unit wrenches of the force components of a connection: column n is the wrench (force,
/// moment about the barycentre, {P}) on body k of a unit component n; the wrench on body i is
/// its opposite about i's barycentre. These are the columns of G (10)-(13) for this connection.
pub fn unit_directions(kind: ConnectionKind, frame: &Matrix3<f64>) -> [(Vector3<f64>, bool); 5] {
    let mut out = [(Vector3::zeros(), false); 5];
    for (a, o) in out.iter_mut().take(3).enumerate() {
        *o = (frame.column(a).into(), false);
    }
    for (n, &a) in kind.moment_axes().iter().enumerate() {
        out[3 + n] = (frame.column(a).into(), true);
    }
    out
}
