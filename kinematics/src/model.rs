//! The symbolic kinematic model of a robot: its forward kinematics as expressions in the graph,
//! and the output lists of every function the back ends provide.

use crate::description::{
    ChainStep, JointKind, RobotDescription, TaskKind, Transform, exact_sin_cos,
};
use crate::expr::{Graph, Id, Var};

/// Highest derivative order the model provides.
pub const MAX_ORDER: usize = 3;

pub use crate::description::MAX_JOINTS;

/// The forward kinematics of a robot as nodes of an expression graph.
///
/// The graph holds the tool frame (position, rotation), the angular part of the geometric
/// Jacobian, the task vector, and — built on demand — the derivative tensors of the task.
#[derive(Debug, Clone)]
pub struct SymbolicModel {
    /// The graph all expressions live in.
    pub graph: Graph,
    /// Number of joints n.
    pub dof: usize,
    /// The task kind.
    pub task: TaskKind,
    /// Tool position in the base frame.
    pub position: [Id; 3],
    /// Tool rotation in the base frame, row-major.
    pub rotation: [[Id; 3]; 3],
    /// Joint axes in the base frame (angular velocity per unit joint rate), zero for prismatic
    /// joints: the lower half of the geometric Jacobian, column by column.
    pub angular: Vec<[Id; 3]>,
    /// The task vector (position, or position and roll-pitch-yaw).
    pub task_value: Vec<Id>,
}

/// Symbolic frame: rotation and translation.
struct Frame {
    r: [[Id; 3]; 3],
    p: [Id; 3],
}

impl SymbolicModel {
    /// Build the symbolic forward kinematics of `desc`.
    ///
    /// # Panics
    /// If the description has more than [`MAX_JOINTS`] joints or a chain step names a joint
    /// that does not exist; descriptions from the parsers never do.
    pub fn new(desc: &RobotDescription) -> SymbolicModel {
        assert!(desc.dof() <= MAX_JOINTS, "at most {MAX_JOINTS} joints");
        let mut g = Graph::new();
        let zero = g.constant(0.0);
        let one = g.constant(1.0);
        let mut frame = Frame {
            r: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
            p: [zero; 3],
        };
        let mut angular = vec![[zero; 3]; desc.dof()];
        for step in &desc.chain {
            match step {
                ChainStep::Fixed(t) => frame = apply_fixed(&mut g, &frame, t),
                ChainStep::Joint {
                    index,
                    axis,
                    offset,
                } => {
                    let j = u32::try_from(*index).unwrap_or(u32::MAX);
                    match desc.joints[*index].kind {
                        JointKind::Revolute => {
                            angular[*index] = rotate_const(&mut g, &frame.r, axis);
                            frame = apply_revolute(&mut g, &frame, j, axis, *offset);
                        }
                        JointKind::Prismatic => {
                            frame = apply_prismatic(&mut g, &frame, j, axis, *offset)
                        }
                    }
                }
            }
        }
        let mut task_value = frame.p.to_vec();
        if desc.task == TaskKind::Pose {
            task_value.extend(rpy(&mut g, &frame.r));
        }
        SymbolicModel {
            graph: g,
            dof: desc.dof(),
            task: desc.task,
            position: frame.p,
            rotation: frame.r,
            angular,
            task_value,
        }
    }

    /// The outputs of the order-`order` function: task value, Jacobian, unique Hessian and
    /// third-derivative entries up to `order`, in the layout of [`crate::kinematics`].
    ///
    /// # Panics
    /// If `order > MAX_ORDER`.
    pub fn derivative_outputs(&mut self, order: usize) -> Vec<Id> {
        assert!(
            order <= MAX_ORDER,
            "kinematic derivatives go up to order {MAX_ORDER}"
        );
        let n = self.dof as u32;
        let mut out = self.task_value.clone();
        let value = self.task_value.clone();
        if order >= 1 {
            for &v in &value {
                for j in 0..n {
                    out.push(self.graph.diff(v, j));
                }
            }
        }
        if order >= 2 {
            for &v in &value {
                for j in 0..n {
                    let dj = self.graph.diff(v, j);
                    for k in j..n {
                        out.push(self.graph.diff(dj, k));
                    }
                }
            }
        }
        if order >= 3 {
            for &v in &value {
                for j in 0..n {
                    let dj = self.graph.diff(v, j);
                    for k in j..n {
                        let djk = self.graph.diff(dj, k);
                        for l in k..n {
                            out.push(self.graph.diff(djk, l));
                        }
                    }
                }
            }
        }
        out
    }

    /// The outputs of the pose function: position, rotation (row-major), geometric Jacobian
    /// (6×n row-major: linear velocity rows, then angular velocity rows).
    pub fn pose_outputs(&mut self) -> Vec<Id> {
        let n = self.dof as u32;
        let mut out = self.position.to_vec();
        out.extend(self.rotation.iter().flatten());
        for i in 0..3 {
            for j in 0..n {
                out.push(self.graph.diff(self.position[i], j));
            }
        }
        for i in 0..3 {
            for j in 0..self.dof {
                out.push(self.angular[j][i]);
            }
        }
        out
    }
}

/// `R·v` for a constant vector `v`.
fn rotate_const(g: &mut Graph, r: &[[Id; 3]; 3], v: &[f64; 3]) -> [Id; 3] {
    std::array::from_fn(|i| {
        let terms: Vec<(Id, f64)> = (0..3).map(|k| (r[i][k], v[k])).collect();
        g.sum(0.0, &terms)
    })
}

fn apply_fixed(g: &mut Graph, f: &Frame, t: &Transform) -> Frame {
    let dp = rotate_const(g, &f.r, &t.translation);
    let p = std::array::from_fn(|i| g.add(f.p[i], dp[i]));
    let r = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let terms: Vec<(Id, f64)> = (0..3).map(|k| (f.r[i][k], t.rotation[k][j])).collect();
            g.sum(0.0, &terms)
        })
    });
    Frame { r, p }
}

/// Rotation by `qⱼ + offset` about the unit `axis` (Rodrigues: I + sin·K + (1 − cos)·K²).
fn apply_revolute(g: &mut Graph, f: &Frame, j: u32, axis: &[f64; 3], offset: f64) -> Frame {
    let s = g.var(Var::Sin(j));
    let c = g.var(Var::Cos(j));
    // sin(q + θ) = s·cos θ + c·sin θ;  cos(q + θ) = c·cos θ − s·sin θ
    let (so, co) = exact_sin_cos(offset);
    let sin = g.sum(0.0, &[(s, co), (c, so)]);
    let cos = g.sum(0.0, &[(c, co), (s, -so)]);
    let [x, y, z] = *axis;
    let k = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]];
    let k2: [[f64; 3]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|b| (0..3).map(|m| k[a][m] * k[m][b]).sum()));
    // Entry (a, b) of the joint rotation: δ_ab + K_ab·sin + K²_ab·(1 − cos).
    let rot: [[Id; 3]; 3] = std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let delta = if a == b { 1.0 } else { 0.0 };
            g.sum(delta + k2[a][b], &[(sin, k[a][b]), (cos, -k2[a][b])])
        })
    });
    let r = std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let row: [Id; 3] = f.r[a];
            let col: [Id; 3] = [rot[0][b], rot[1][b], rot[2][b]];
            g.dot(&row, &col)
        })
    });
    Frame { r, p: f.p }
}

/// Translation by `qⱼ + offset` along the unit `axis`.
fn apply_prismatic(g: &mut Graph, f: &Frame, j: u32, axis: &[f64; 3], offset: f64) -> Frame {
    let q = g.var(Var::Q(j));
    let len = g.sum(offset, &[(q, 1.0)]);
    let dir = rotate_const(g, &f.r, axis);
    let p = std::array::from_fn(|i| {
        let step = g.mul(dir[i], len);
        g.add(f.p[i], step)
    });
    Frame { r: f.r, p }
}

/// Roll, pitch, yaw of a rotation `R = Rz(yaw)·Ry(pitch)·Rx(roll)` (thesis (D.2), whose
/// direction cosine matrix is Rᵀ): roll = atan2(r₃₂, r₃₃), pitch = atan2(−r₃₁, √(r₁₁² + r₂₁²)),
/// yaw = atan2(r₂₁, r₁₁).
fn rpy(g: &mut Graph, r: &[[Id; 3]; 3]) -> [Id; 3] {
    let roll = g.atan2(r[2][1], r[2][2]);
    let minus_r31 = g.scale(r[2][0], -1.0);
    let a = g.pow(r[0][0], 2);
    let b = g.pow(r[1][0], 2);
    let norm2 = g.add(a, b);
    let norm = g.sqrt(norm2);
    let pitch = g.atan2(minus_r31, norm);
    let yaw = g.atan2(r[1][0], r[0][0]);
    [roll, pitch, yaw]
}
