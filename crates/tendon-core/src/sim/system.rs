//! The assembled system: bodies, connections and tendons of a [`Hand`], its state, the global
//! wrench map Ḡ = [G T] (16) at a state, the stiffness K̄ (19), and one dynamics step.
//!
//! Layout of f̄ = [f; t]: the force components of the connections in their order (4 for
//! saddles and pads, 5 for line contacts, each in its frame {C_i}, see
//! [`super::hand::ConnectionKind`]), then the tensions of the tendons in their order. Wrenches
//! F^B stack per body (force, moment about the barycentre) in {P}, 6 rows per body.

use super::contact::{self, ContactGeom, Damping};
use super::hand::Hand;
use super::montana::ContactCoords;
use super::rigid::{self, BodyState};
use super::tendons::{self, MAX_POINTS};
use nalgebra::{DMatrix, Vector3};

/// The simulated system (fixed data).
#[derive(Debug, Clone)]
pub struct System {
    /// The hand model.
    pub hand: Hand,
    /// Damping of every connection.
    pub damping: Vec<Damping>,
    /// Position in f̄ of the first component of every connection.
    pub offsets: Vec<usize>,
    /// Number s of contact components.
    pub s: usize,
    /// Number r of tendons.
    pub r: usize,
    /// Gravity (m/s²).
    pub gravity: Vector3<f64>,
}

/// The dynamic state: body states, contact coordinates and motor rest lengths of the tendons.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Body states.
    pub bodies: Vec<BodyState>,
    /// Contact coordinates of every connection (the ends of its springs).
    pub coords: Vec<ContactCoords>,
    /// Rest length q of every tendon, set by its motor (m).
    pub rest: Vec<f64>,
}

/// Forces accumulated over the dynamics steps of one control interval (their means are logged).
#[derive(Debug, Clone, PartialEq)]
pub struct Accumulator {
    /// Steps accumulated.
    pub steps: usize,
    /// Sum of the force components of every connection (s entries).
    pub components: Vec<f64>,
    /// Sum of the force on body k of every connection ({P}).
    pub force: Vec<Vector3<f64>>,
    /// Sum of the moment on body k about its barycentre of every connection ({P}).
    pub moment: Vec<Vector3<f64>>,
    /// Sum of the actual tendon tensions.
    pub tensions: Vec<f64>,
}

impl Accumulator {
    fn new(sys: &System) -> Self {
        let c = sys.hand.connections.len();
        Accumulator {
            steps: 0,
            components: vec![0.0; sys.s],
            force: vec![Vector3::zeros(); c],
            moment: vec![Vector3::zeros(); c],
            tensions: vec![0.0; sys.r],
        }
    }

    /// Clears the sums.
    pub fn clear(&mut self) {
        self.steps = 0;
        self.components.fill(0.0);
        self.force.fill(Vector3::zeros());
        self.moment.fill(Vector3::zeros());
        self.tensions.fill(0.0);
    }
}

/// Scratch buffers of a dynamics step.
#[derive(Debug, Clone)]
pub struct Scratch {
    geoms: Vec<ContactGeom>,
    force: Vec<Vector3<f64>>,
    moment: Vec<Vector3<f64>>,
    /// Accumulated forces of the current control interval.
    pub acc: Accumulator,
}

fn reduced(a: f64, b: Option<f64>) -> f64 {
    match b {
        Some(b) => a * b / (a + b),
        None => a,
    }
}

impl System {
    /// Builds the system of a hand.
    pub fn new(hand: Hand) -> Self {
        let mut offsets = Vec::new();
        let mut s = 0;
        let damping = hand
            .connections
            .iter()
            .map(|c| {
                offsets.push(s);
                s += c.kind.components();
                let bk = &hand.bodies[c.body_k];
                let bi = c.body_i.map(|i| &hand.bodies[i]);
                let m = reduced(bk.mass, bi.map(|b| b.mass));
                let i = reduced(bk.inertia.min(), bi.map(|b| b.inertia.min()));
                Damping::new(c, m, i)
            })
            .collect();
        let g = hand.spec.gravity;
        System {
            r: hand.tendons.len(),
            gravity: Vector3::new(g[0], g[1], g[2]),
            hand,
            damping,
            offsets,
            s,
        }
    }

    /// Number of bodies n.
    pub fn bodies(&self) -> usize {
        self.hand.bodies.len()
    }

    /// Scratch buffers for [`System::step`].
    pub fn scratch(&self) -> Scratch {
        let n = self.bodies();
        Scratch {
            geoms: Vec::with_capacity(self.hand.connections.len()),
            force: vec![Vector3::zeros(); n],
            moment: vec![Vector3::zeros(); n],
            acc: Accumulator::new(self),
        }
    }

    /// The state at t = 0: bodies at rest in the initial poses, tendons at rest length (slack).
    pub fn initial_state(&self) -> State {
        let bodies: Vec<BodyState> = self
            .hand
            .initial
            .iter()
            .map(|p| BodyState::at_rest(*p))
            .collect();
        let mut st = State {
            coords: self.hand.connections.iter().map(|c| c.coords0).collect(),
            rest: vec![0.0; self.r],
            bodies,
        };
        for j in 0..self.r {
            st.rest[j] = self.tendon_length(&st, j);
        }
        st
    }

    /// Geometry of every connection at a state.
    pub fn geometries(&self, st: &State, out: &mut Vec<ContactGeom>) {
        out.clear();
        for (c, co) in self.hand.connections.iter().zip(&st.coords) {
            out.push(contact::geometry(c, &st.bodies, co));
        }
    }

    /// Current path length of tendon j (m).
    pub fn tendon_length(&self, st: &State, j: usize) -> f64 {
        let mut pts = [(None, Vector3::zeros()); MAX_POINTS];
        let n = tendons::world_points(&self.hand.tendons[j], &st.bodies, &mut pts);
        tendons::length(&pts[..n])
    }

    /// Fills Ḡ = [G T] (16) at the state with connection geometries `geoms`:
    /// 6n × (s + r), wrenches in {P} about the barycentres (zeroed first).
    pub fn gbar(&self, st: &State, geoms: &[ContactGeom], out: &mut DMatrix<f64>) {
        out.fill(0.0);
        let put =
            |out: &mut DMatrix<f64>, b: usize, col: usize, f: &Vector3<f64>, m: &Vector3<f64>| {
                for a in 0..3 {
                    out[(6 * b + a, col)] += f[a];
                    out[(6 * b + 3 + a, col)] += m[a];
                }
            };
        for (ci, (c, g)) in self.hand.connections.iter().zip(geoms).enumerate() {
            let dirs = contact::unit_directions(c.kind, &g.frame);
            let ck = st.bodies[c.body_k].position();
            for (n, (d, is_moment)) in dirs.iter().take(c.kind.components()).enumerate() {
                let col = self.offsets[ci] + n;
                let z = Vector3::zeros();
                if *is_moment {
                    put(out, c.body_k, col, &z, d);
                    if let Some(i) = c.body_i {
                        put(out, i, col, &z, &-d);
                    }
                } else {
                    put(out, c.body_k, col, d, &(g.p_k - ck).cross(d));
                    if let Some(i) = c.body_i {
                        let pi = st.bodies[i].position();
                        put(out, i, col, &-d, &(g.p_i - pi).cross(&-d));
                    }
                }
            }
        }
        let mut pts = [(None, Vector3::zeros()); MAX_POINTS];
        for (j, route) in self.hand.tendons.iter().enumerate() {
            let n = tendons::world_points(route, &st.bodies, &mut pts);
            tendons::for_each_unit_force(&pts[..n], |b, p, u| {
                let pb = st.bodies[b].position();
                put(out, b, self.s + j, &u, &(p - pb).cross(&u));
            });
        }
    }

    /// Diagonal of K̄ = blkdiag(K_c, K_t) (19): the spring stiffness of every component of f̄.
    pub fn kbar(&self) -> Vec<f64> {
        let mut k = Vec::with_capacity(self.s + self.r);
        for c in &self.hand.connections {
            let p = &c.params;
            k.extend([
                p.tangential_stiffness,
                p.tangential_stiffness,
                p.normal_stiffness,
            ]);
            k.extend(std::iter::repeat_n(
                p.rotational_stiffness,
                c.kind.moment_axes().len(),
            ));
        }
        k.extend(std::iter::repeat_n(
            self.hand.spec.tendons.stiffness,
            self.r,
        ));
        k
    }

    /// One dynamics step of length h: penalty forces (9)-(10) and elastic tendon tensions (7)
    /// at the current state, the semi-implicit Euler step of every body, and the rolling update
    /// (14) of every contact. Forces are added to `sc.acc`.
    pub fn step(&self, st: &mut State, sc: &mut Scratch, h: f64) {
        self.geometries(st, &mut sc.geoms);
        sc.force.fill(Vector3::zeros());
        sc.moment.fill(Vector3::zeros());
        for (ci, (c, g)) in self.hand.connections.iter().zip(&sc.geoms).enumerate() {
            let f = contact::penalty(c, &self.damping[ci], g);
            let (fw, mw) = contact::world_force(c.kind, &g.frame, &f);
            let k = c.body_k;
            let mk = (g.p_k - st.bodies[k].position()).cross(&fw) + mw;
            sc.force[k] += fw;
            sc.moment[k] += mk;
            if let Some(i) = c.body_i {
                sc.force[i] -= fw;
                sc.moment[i] -= (g.p_i - st.bodies[i].position()).cross(&fw) + mw;
            }
            let o = self.offsets[ci];
            let m = c.kind.components();
            for (a, v) in sc.acc.components[o..o + m].iter_mut().zip(&f) {
                *a += v;
            }
            sc.acc.force[ci] += fw;
            sc.acc.moment[ci] += mk;
        }
        let mut pts = [(None, Vector3::zeros()); MAX_POINTS];
        let k_t = self.hand.spec.tendons.stiffness;
        for (j, route) in self.hand.tendons.iter().enumerate() {
            let n = tendons::world_points(route, &st.bodies, &mut pts);
            let t = tendons::tension(tendons::length(&pts[..n]), st.rest[j], k_t);
            sc.acc.tensions[j] += t;
            if t > 0.0 {
                tendons::for_each_unit_force(&pts[..n], |b, p, u| {
                    let f = t * u;
                    sc.force[b] += f;
                    sc.moment[b] += (p - st.bodies[b].position()).cross(&f);
                });
            }
        }
        sc.acc.steps += 1;
        for (b, (s, body)) in st.bodies.iter_mut().zip(&self.hand.bodies).enumerate() {
            rigid::step(
                s,
                body.mass,
                &body.inertia,
                &sc.force[b],
                &sc.moment[b],
                &self.gravity,
                h,
            );
        }
        for ((c, g), co) in self
            .hand
            .connections
            .iter()
            .zip(&sc.geoms)
            .zip(st.coords.iter_mut())
        {
            contact::advance(c.kind, g, co, h);
        }
    }
}
