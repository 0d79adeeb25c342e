//! The rigid-body model of a serial robot and its dynamics: recursive Newton–Euler inverse
//! dynamics and the composite-rigid-body mass matrix.
//!
//! Method:
//! 1. [`RigidBodyModel::new`] walks the description's chain: the constant steps between two
//!    actuated joints become the joint's fixed placement in its predecessor's body frame; the
//!    link inertials carried by a joint (URDF links behind fixed joints included) are merged into
//!    one body (mass, centre of mass, inertia about it, by the parallel-axis theorem). Every
//!    mass must be positive and every inertia tensor positive definite; a moving body without
//!    inertial data is refused, naming its link.
//! 2. [`RigidBodyModel::inverse_dynamics`]: the recursive Newton–Euler algorithm in body frames
//!    (Luh, Walker and Paul; Craig (1986) Sec. 6.5): an outward pass of angular velocity and
//!    acceleration and of the linear acceleration of each body origin, with gravity entered as
//!    an upward acceleration of the base; each body's Newton and Euler equations at its centre
//!    of mass; an inward pass of forces and moments, projected on the joint axes:
//!    τ = M(q) q̈ + C(q, q̇) q̇ + g(q), plus the reflected rotor inertia `G² J_m q̈`.
//! 3. [`RigidBodyModel::mass_matrix`]: the composite-rigid-body algorithm (Featherstone
//!    (2008) Sec. 6.2) with 3-vector quantities: composite mass, first moment and rotational
//!    inertia about the body origin, accumulated inwards; column `i` is the composite's
//!    momentum for a unit rate of joint `i`, carried inwards and projected on each axis.
//! 4. [`RigidBodyModel::forward_dynamics`]: q̈ = M⁻¹ (τ − ID(q, q̇, 0)) by a Cholesky solve.

use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};
use trajgen_kinematics::description::{ChainStep, JointKind, RobotDescription, Transform};

/// Problems building a dynamic model from a robot description.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// A moving link has no mass data.
    #[error(
        "{file}: link \"{link}\" (moved by joint \"{joint}\") has no inertial data: the dynamics \
         need the mass, centre of mass and inertia of every moving link (URDF <inertial>, or a \
         [dynamics] table in a DH file); planning is unaffected"
    )]
    NoInertial {
        /// The robot file.
        file: PathBuf,
        /// The link without data.
        link: String,
        /// The joint that moves it.
        joint: String,
    },
    /// A mass or inertia value that no body can have.
    #[error("{file}: {key}: {message}")]
    BadInertial {
        /// The robot file.
        file: PathBuf,
        /// Where the value is (the key or element, with its line).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The mass matrix is not positive definite at a configuration (a massless chain).
    #[error(
        "the mass matrix is not positive definite at q = {q:?} (its pivot of joint {} vanished: \
         that joint moves no inertia)", joint + 1
    )]
    SingularMassMatrix {
        /// The configuration.
        q: Vec<f64>,
        /// The joint (0-based) whose pivot vanished.
        joint: usize,
    },
}

/// One actuated joint with the body it moves.
#[derive(Debug, Clone, PartialEq)]
struct Body {
    kind: JointKind,
    /// Rotation of the joint frame (before the motion) in the previous body frame.
    fixed_rotation: Matrix3<f64>,
    /// Origin of the joint frame in the previous body frame.
    fixed_translation: Vector3<f64>,
    /// Unit joint axis in the joint (and body) frame.
    axis: Vector3<f64>,
    /// Constant added to the joint variable.
    offset: f64,
    /// `[axis]×`, for the Rodrigues rotation.
    axis_cross: Matrix3<f64>,
    /// `axis axisᵀ`.
    axis_outer: Matrix3<f64>,
    /// Body mass, kg.
    mass: f64,
    /// Centre of mass in the body frame.
    com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes.
    inertia_com: Matrix3<f64>,
    /// First moment `m c` about the body origin.
    moment: Vector3<f64>,
    /// Rotational inertia about the body origin, `I_c − m [c]×²`.
    inertia_origin: Matrix3<f64>,
    /// Reflected rotor inertia `G² J_m` on the joint axis.
    armature: f64,
}

/// The rigid-body dynamics of a serial robot, built once from its description.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBodyModel {
    /// Robot name.
    pub name: String,
    /// Joint names, one per joint.
    pub joint_names: Vec<String>,
    /// Gravitational acceleration in the base frame, m/s².
    pub gravity: Vector3<f64>,
    bodies: Vec<Body>,
}

/// Scratch space of one dynamics evaluation: body transforms, motions and forces.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    rotation: Vec<Matrix3<f64>>,
    translation: Vec<Vector3<f64>>,
    /// Net force on each body (Newton), body axes.
    net_force: Vec<Vector3<f64>>,
    /// Net moment on each body about its origin (Euler), body axes.
    net_moment: Vec<Vector3<f64>>,
    mass: Vec<f64>,
    moment: Vec<Vector3<f64>>,
    inertia: Vec<Matrix3<f64>>,
    bias: Vec<f64>,
    matrix: Vec<f64>,
}

impl Scratch {
    /// Size every buffer for `n` joints (a no-op when already sized).
    fn ensure(&mut self, n: usize) {
        if self.rotation.len() != n {
            self.rotation.resize(n, Matrix3::identity());
            self.translation.resize(n, Vector3::zeros());
            self.net_force.resize(n, Vector3::zeros());
            self.net_moment.resize(n, Vector3::zeros());
            self.mass.resize(n, 0.0);
            self.moment.resize(n, Vector3::zeros());
            self.inertia.resize(n, Matrix3::zeros());
            self.bias.resize(n, 0.0);
            self.matrix.resize(n * n, 0.0);
        }
    }
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

fn matrix_of(t: &Transform) -> (Matrix3<f64>, Vector3<f64>) {
    let r = &t.rotation;
    (
        Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        ),
        Vector3::new(t.translation[0], t.translation[1], t.translation[2]),
    )
}

/// Rotation by `angle` about a unit vector `k` given as `[k]×` and `k kᵀ` (Rodrigues:
/// `c I + s [k]× + (1 − c) k kᵀ`).
fn axis_rotation(cross: &Matrix3<f64>, outer: &Matrix3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::from_diagonal_element(c) + cross * s + outer * (1.0 - c)
}

/// `−[a]×[b]× − [b]×[a]× = 2 (a·b) I − a bᵀ − b aᵀ`.
fn cross_pair(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::from_diagonal_element(2.0 * a.dot(b)) - a * b.transpose() - b * a.transpose()
}

/// `−m [p]×² = m (|p|² I − p pᵀ)`: the inertia of a point mass `m` at `p` about the origin.
fn point_inertia(m: f64, p: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::from_diagonal_element(p.norm_squared()) - p * p.transpose()) * m
}

/// The inertia tensor `[ixx, ixy, ixz, iyy, iyz, izz]` as a symmetric matrix.
fn tensor(i: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::new(i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5])
}

impl RigidBodyModel {
    /// Build the model of `desc`; gravity is the file's (`[dynamics].gravity`) or, for URDF,
    /// `[0, 0, −9.80665]` m/s² in the root link frame (Pinocchio's and Gazebo's default).
    ///
    /// # Errors
    /// [`DynamicsError::NoInertial`] naming the first moving link without inertial data;
    /// [`DynamicsError::BadInertial`] naming the key of a mass that is not positive or an
    /// inertia tensor that is not positive definite.
    pub fn new(desc: &RobotDescription) -> Result<RigidBodyModel, DynamicsError> {
        let file = desc.source.clone();
        for inertial in &desc.inertials {
            let bad = |message: String| DynamicsError::BadInertial {
                file: file.clone(),
                key: inertial.key.clone(),
                message,
            };
            if !(inertial.mass.is_finite() && inertial.mass > 0.0) {
                return Err(bad(format!(
                    "the mass must be a positive number of kg, got {}",
                    inertial.mass
                )));
            }
            let i = &inertial.inertia;
            let minors = [i[0], i[0] * i[3] - i[1] * i[1], tensor(i).determinant()];
            if !minors.iter().all(|m| m.is_finite() && *m > 0.0) {
                return Err(bad(format!(
                    "the inertia tensor [ixx, ixy, ixz, iyy, iyz, izz] = {i:?} is not positive \
                     definite (leading minors {minors:?} must all be positive)"
                )));
            }
        }
        let mut bodies = Vec::with_capacity(desc.dof());
        let mut pending = Transform::IDENTITY;
        for step in &desc.chain {
            match step {
                ChainStep::Fixed(t) => pending = pending.then(t),
                ChainStep::Joint {
                    index,
                    axis,
                    offset,
                } => {
                    debug_assert_eq!(*index, bodies.len(), "a serial chain in joint order");
                    let (fixed_rotation, fixed_translation) = matrix_of(&pending);
                    pending = Transform::IDENTITY;
                    let axis = Vector3::from(*axis).normalize();
                    bodies.push(Body {
                        kind: desc.joints[*index].kind,
                        fixed_rotation,
                        fixed_translation,
                        axis,
                        offset: *offset,
                        axis_cross: skew(&axis),
                        axis_outer: axis * axis.transpose(),
                        mass: 0.0,
                        com: Vector3::zeros(),
                        inertia_com: Matrix3::zeros(),
                        moment: Vector3::zeros(),
                        inertia_origin: Matrix3::zeros(),
                        armature: desc
                            .drives
                            .get(*index)
                            .map_or(0.0, |d| d.gear_ratio * d.gear_ratio * d.rotor_inertia),
                    });
                }
            }
        }
        for (i, body) in bodies.iter_mut().enumerate() {
            let parts: Vec<_> = desc
                .inertials
                .iter()
                .filter(|inertial| inertial.body == Some(i))
                .collect();
            if parts.is_empty() {
                return Err(DynamicsError::NoInertial {
                    file: file.clone(),
                    link: desc
                        .links
                        .get(i)
                        .cloned()
                        .unwrap_or_else(|| desc.joints[i].name.clone()),
                    joint: desc.joints[i].name.clone(),
                });
            }
            let mass: f64 = parts.iter().map(|p| p.mass).sum();
            let com = parts
                .iter()
                .map(|p| Vector3::from(p.placement.translation) * p.mass)
                .sum::<Vector3<f64>>()
                / mass;
            let mut inertia = Matrix3::zeros();
            for p in &parts {
                let (r, c) = matrix_of(&p.placement);
                let d = skew(&(c - com));
                inertia += r * tensor(&p.inertia) * r.transpose() - d * d * p.mass;
            }
            body.mass = mass;
            body.com = com;
            body.inertia_com = inertia;
            body.moment = com * mass;
            body.inertia_origin = inertia + point_inertia(mass, &com);
        }
        let gravity = Vector3::from(
            desc.gravity
                .unwrap_or(trajgen_kinematics::description::dh::DEFAULT_GRAVITY),
        );
        Ok(RigidBodyModel {
            name: desc.name.clone(),
            joint_names: desc.joints.iter().map(|j| j.name.clone()).collect(),
            gravity,
            bodies,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Whether joint `i` is prismatic (its torque is a force in N, its inertia a mass).
    pub fn is_prismatic(&self, i: usize) -> bool {
        self.bodies[i].kind == JointKind::Prismatic
    }

    /// Fill `s.rotation[i]` (body i in body i−1) and `s.translation[i]` for configuration `q`.
    fn place(&self, q: &[f64], s: &mut Scratch) {
        let n = self.dof();
        s.ensure(n);
        for (i, b) in self.bodies.iter().enumerate() {
            let v = q[i] + b.offset;
            match b.kind {
                JointKind::Revolute => {
                    s.rotation[i] = if b.axis == Vector3::z() {
                        // R_f Rz(v): only the first two columns mix.
                        let (sn, c) = v.sin_cos();
                        let f = &b.fixed_rotation;
                        let (c0, c1) = (f.column(0), f.column(1));
                        Matrix3::from_columns(&[
                            c0 * c + c1 * sn,
                            c1 * c - c0 * sn,
                            f.column(2).into(),
                        ])
                    } else {
                        b.fixed_rotation * axis_rotation(&b.axis_cross, &b.axis_outer, v)
                    };
                    s.translation[i] = b.fixed_translation;
                }
                JointKind::Prismatic => {
                    s.rotation[i] = b.fixed_rotation;
                    s.translation[i] = b.fixed_translation + b.fixed_rotation * (b.axis * v);
                }
            }
        }
    }

    /// Inverse dynamics τ = ID(q, q̇, q̈) by recursive Newton–Euler, gravity included; allocates
    /// (see [`RigidBodyModel::inverse_dynamics_with`] for the allocation-free form).
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let mut tau = vec![0.0; self.dof()];
        self.inverse_dynamics_with(q, qd, qdd, true, &mut tau, &mut Scratch::default());
        tau
    }

    /// Inverse dynamics into `tau`, with or without gravity, using `s` for scratch.
    pub fn inverse_dynamics_with(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: bool,
        tau: &mut [f64],
        s: &mut Scratch,
    ) {
        self.place(q, s);
        self.inverse_dynamics_placed(qd, Some(qdd), gravity, tau, s);
    }

    /// [`RigidBodyModel::inverse_dynamics_with`] on the body placements already in `s`;
    /// `qdd = None` for zero joint accelerations.
    fn inverse_dynamics_placed(
        &self,
        qd: &[f64],
        qdd: Option<&[f64]>,
        gravity: bool,
        tau: &mut [f64],
        s: &mut Scratch,
    ) {
        let n = self.dof();
        let mut omega = Vector3::zeros();
        let mut omega_dot = Vector3::zeros();
        let mut accel = if gravity {
            -self.gravity
        } else {
            Vector3::zeros()
        };
        // Outward pass: motion of each body frame, in its own axes, and the net force and moment
        // that motion takes.
        for (i, b) in self.bodies.iter().enumerate() {
            let qdd_i = qdd.map_or(0.0, |a| a[i]);
            let r = &s.rotation[i];
            let p = &s.translation[i];
            let a = r.tr_mul(&(accel + omega_dot.cross(p) + omega.cross(&omega.cross(p))));
            let w_in = r.tr_mul(&omega);
            let wd_in = r.tr_mul(&omega_dot);
            match b.kind {
                JointKind::Revolute => {
                    omega = w_in + b.axis * qd[i];
                    omega_dot = wd_in + b.axis * qdd_i + w_in.cross(&(b.axis * qd[i]));
                    accel = a;
                }
                JointKind::Prismatic => {
                    omega = w_in;
                    omega_dot = wd_in;
                    accel = a + omega.cross(&(b.axis * qd[i])) * 2.0 + b.axis * qdd_i;
                }
            }
            // Newton and Euler at the centre of mass: net force and moment on body i.
            let f_com =
                (accel + omega_dot.cross(&b.com) + omega.cross(&omega.cross(&b.com))) * b.mass;
            s.net_force[i] = f_com;
            s.net_moment[i] = b.inertia_com * omega_dot
                + omega.cross(&(b.inertia_com * omega))
                + b.com.cross(&f_com);
        }
        // Inward pass: force and moment each body exerts through its joint.
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for i in (0..n).rev() {
            let b = &self.bodies[i];
            if i + 1 < n {
                let r = &s.rotation[i + 1];
                let f = r * force;
                moment = s.net_moment[i] + r * moment + s.translation[i + 1].cross(&f);
                force = s.net_force[i] + f;
            } else {
                force = s.net_force[i];
                moment = s.net_moment[i];
            }
            tau[i] = match b.kind {
                JointKind::Revolute => b.axis.dot(&moment),
                JointKind::Prismatic => b.axis.dot(&force),
            } + b.armature * qdd.map_or(0.0, |a| a[i]);
        }
    }

    /// The joint-space mass matrix M(q), row-major n×n, by the composite-rigid-body algorithm;
    /// allocates.
    pub fn mass_matrix(&self, q: &[f64]) -> Vec<f64> {
        let n = self.dof();
        let mut m = vec![0.0; n * n];
        self.mass_matrix_with(q, &mut m, &mut Scratch::default());
        m
    }

    /// The mass matrix into `m` (row-major n×n), using `s` for scratch.
    pub fn mass_matrix_with(&self, q: &[f64], m: &mut [f64], s: &mut Scratch) {
        self.place(q, s);
        self.mass_matrix_placed(m, s);
    }

    /// [`RigidBodyModel::mass_matrix_with`] on the body placements already in `s`.
    fn mass_matrix_placed(&self, m: &mut [f64], s: &mut Scratch) {
        let n = self.dof();
        for (i, b) in self.bodies.iter().enumerate() {
            s.mass[i] = b.mass;
            s.moment[i] = b.moment;
            s.inertia[i] = b.inertia_origin;
        }
        // Composite bodies, accumulated inwards: mass, first moment and inertia about the
        // body origin.
        for i in (1..n).rev() {
            let (r, p) = (s.rotation[i], s.translation[i]);
            let (mass, h) = (s.mass[i], r * s.moment[i]);
            let j = r * s.inertia[i] * r.transpose() + cross_pair(&p, &h) + point_inertia(mass, &p);
            s.mass[i - 1] += mass;
            s.moment[i - 1] += h + p * mass;
            s.inertia[i - 1] += j;
        }
        for i in 0..n {
            let b = &self.bodies[i];
            let (mut nn, mut f) = match b.kind {
                JointKind::Revolute => (s.inertia[i] * b.axis, b.axis.cross(&s.moment[i])),
                JointKind::Prismatic => (s.moment[i].cross(&b.axis), b.axis * s.mass[i]),
            };
            let project = |j: usize, nn: &Vector3<f64>, f: &Vector3<f64>| {
                let bj = &self.bodies[j];
                match bj.kind {
                    JointKind::Revolute => bj.axis.dot(nn),
                    JointKind::Prismatic => bj.axis.dot(f),
                }
            };
            m[i * n + i] = project(i, &nn, &f) + b.armature;
            let mut j = i;
            while j > 0 {
                let fp = s.rotation[j] * f;
                nn = s.rotation[j] * nn + s.translation[j].cross(&fp);
                f = fp;
                j -= 1;
                let v = project(j, &nn, &f);
                m[i * n + j] = v;
                m[j * n + i] = v;
            }
        }
    }

    /// Forward dynamics q̈ = M(q)⁻¹ (τ − ID(q, q̇, 0)) into `qdd`, using `s` for scratch.
    ///
    /// # Errors
    /// [`DynamicsError::SingularMassMatrix`] if M(q) is not positive definite.
    pub fn forward_dynamics_with(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        s: &mut Scratch,
    ) -> Result<(), DynamicsError> {
        let n = self.dof();
        s.ensure(n);
        let mut bias = std::mem::take(&mut s.bias);
        self.place(q, s);
        self.inverse_dynamics_placed(qd, None, true, &mut bias, s);
        let mut m = std::mem::take(&mut s.matrix);
        self.mass_matrix_placed(&mut m, s);
        for i in 0..n {
            qdd[i] = tau[i] - bias[i];
        }
        let solved = cholesky_solve(&mut m, n, qdd);
        s.bias = bias;
        s.matrix = m;
        solved.map_err(|joint| DynamicsError::SingularMassMatrix {
            q: q.to_vec(),
            joint,
        })
    }

    /// Forward dynamics q̈ = M(q)⁻¹ (τ − ID(q, q̇, 0)); allocates.
    ///
    /// # Errors
    /// [`DynamicsError::SingularMassMatrix`] if M(q) is not positive definite.
    pub fn forward_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<Vec<f64>, DynamicsError> {
        let mut qdd = vec![0.0; self.dof()];
        self.forward_dynamics_with(q, qd, tau, &mut qdd, &mut Scratch::default())?;
        Ok(qdd)
    }

    /// Kinetic energy ½ q̇ᵀ M(q) q̇ (rotor inertia included), J.
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let n = self.dof();
        let m = self.mass_matrix(q);
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                e += qd[i] * m[i * n + j] * qd[j];
            }
        }
        0.5 * e
    }

    /// Potential energy −Σ mᵢ gᵀ cᵢ of the bodies in the gravity field (zero at the base
    /// origin), J.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let mut s = Scratch::default();
        self.place(q, &mut s);
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        let mut e = 0.0;
        for (i, b) in self.bodies.iter().enumerate() {
            p += r * s.translation[i];
            r *= s.rotation[i];
            e -= b.mass * self.gravity.dot(&(p + r * b.com));
        }
        e
    }
}

/// Solve `m x = b` in place (`b` becomes `x`) for symmetric positive definite `m` (row-major
/// n×n, overwritten by its Cholesky factor). `Err(i)`: the pivot of row `i` is not positive.
pub(crate) fn cholesky_solve(m: &mut [f64], n: usize, b: &mut [f64]) -> Result<(), usize> {
    // Small chains (every robot of this project) take a fixed-size copy: constant loop bounds
    // let the compiler unroll the loops and drop the index checks.
    match n {
        1 => return cholesky_solve_fixed::<1>(m, b),
        2 => return cholesky_solve_fixed::<2>(m, b),
        3 => return cholesky_solve_fixed::<3>(m, b),
        4 => return cholesky_solve_fixed::<4>(m, b),
        5 => return cholesky_solve_fixed::<5>(m, b),
        6 => return cholesky_solve_fixed::<6>(m, b),
        7 => return cholesky_solve_fixed::<7>(m, b),
        _ => {}
    }
    let m = &mut m[..n * n];
    let b = &mut b[..n];
    // The factor's reciprocal diagonal, kept in the diagonal slots.
    for j in 0..n {
        let row_j = &mut m[j * n..(j + 1) * n];
        let mut d = row_j[j];
        for &x in &row_j[..j] {
            d -= x * x;
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(j);
        }
        let inv = 1.0 / d.sqrt();
        row_j[j] = inv;
        for i in j + 1..n {
            let mut v = m[i * n + j];
            for k in 0..j {
                v -= m[i * n + k] * m[j * n + k];
            }
            m[i * n + j] = v * inv;
        }
    }
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            v -= m[i * n + k] * b[k];
        }
        b[i] = v * m[i * n + i];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in i + 1..n {
            v -= m[k * n + i] * b[k];
        }
        b[i] = v * m[i * n + i];
    }
    Ok(())
}

/// [`cholesky_solve`] for `N` joints on a fixed-size copy (`m` is left as it was).
fn cholesky_solve_fixed<const N: usize>(m: &[f64], b: &mut [f64]) -> Result<(), usize> {
    let mut l = [[0.0; N]; N];
    for (i, row) in l.iter_mut().enumerate() {
        row.copy_from_slice(&m[i * N..(i + 1) * N]);
    }
    let mut x = [0.0; N];
    x.copy_from_slice(&b[..N]);
    // l's diagonal holds the reciprocal of the factor's diagonal.
    for j in 0..N {
        let row_j = l[j];
        let d = row_j[j] - row_j[..j].iter().map(|x| x * x).sum::<f64>();
        if !(d > 0.0 && d.is_finite()) {
            return Err(j);
        }
        let inv = 1.0 / d.sqrt();
        l[j][j] = inv;
        for row_i in &mut l[j + 1..] {
            let dot: f64 = row_i[..j].iter().zip(&row_j[..j]).map(|(a, b)| a * b).sum();
            row_i[j] = (row_i[j] - dot) * inv;
        }
    }
    for i in 0..N {
        let mut v = x[i];
        for k in 0..i {
            v -= l[i][k] * x[k];
        }
        x[i] = v * l[i][i];
    }
    for i in (0..N).rev() {
        let mut v = x[i];
        for k in i + 1..N {
            v -= l[k][i] * x[k];
        }
        x[i] = v * l[i][i];
    }
    b[..N].copy_from_slice(&x);
    Ok(())
}
