//! [`RuntimeRobot`]: the kinematics of a robot file opened at run time, evaluated by tapes.

use std::path::Path;
use std::sync::OnceLock;

use crate::description::{
    CartesianLimits, DescriptionError, JointLimits, LoadOptions, RobotDescription, TaskKind,
};
use crate::kinematics::{
    Kinematics, PoseData, TaskDerivatives, TaskRates, check_rates_input, task_rates_by_tape,
};
use crate::model::{MAX_ORDER, SymbolicModel};
use crate::schedule::Program;
use crate::tape::Tape;

/// A robot opened at run time: its description, the symbolic model, and one tape per function,
/// built on first use (the third-order tape of a six-axis arm takes a while to derive).
#[derive(Debug)]
pub struct RuntimeRobot {
    description: RobotDescription,
    limits: Vec<JointLimits>,
    model: std::sync::Mutex<SymbolicModel>,
    orders: [OnceLock<Tape>; MAX_ORDER + 1],
    pose: OnceLock<Tape>,
}

impl RuntimeRobot {
    /// Build the runtime kinematics of a description.
    pub fn new(description: RobotDescription) -> RuntimeRobot {
        let model = SymbolicModel::new(&description);
        let limits = description.joints.iter().map(|j| j.limits).collect();
        RuntimeRobot {
            description,
            limits,
            model: std::sync::Mutex::new(model),
            orders: std::array::from_fn(|_| OnceLock::new()),
            pose: OnceLock::new(),
        }
    }

    /// Read a robot file (DH TOML or URDF) and build its runtime kinematics.
    pub fn from_file(path: &Path, options: &LoadOptions) -> Result<RuntimeRobot, DescriptionError> {
        RobotDescription::from_file(path, options).map(RuntimeRobot::new)
    }

    /// The description this robot was built from.
    pub fn description(&self) -> &RobotDescription {
        &self.description
    }

    fn with_model<T>(&self, f: impl FnOnce(&mut SymbolicModel) -> T) -> T {
        let mut guard = match self.model.lock() {
            Ok(g) => g,
            Err(poisoned) => poisoned.into_inner(),
        };
        f(&mut guard)
    }

    /// The tape of the order-`order` derivative function (0..=3), built on first use.
    ///
    /// # Panics
    /// If `order > 3`.
    pub fn derivative_tape(&self, order: usize) -> &Tape {
        self.orders[order].get_or_init(|| {
            self.with_model(|m| {
                let outputs = m.derivative_outputs(order);
                Tape::new(Program::schedule(&m.graph, m.dof, &outputs))
            })
        })
    }

    /// The tape of the pose function, built on first use.
    pub fn pose_tape(&self) -> &Tape {
        self.pose.get_or_init(|| {
            self.with_model(|m| {
                let outputs = m.pose_outputs();
                Tape::new(Program::schedule(&m.graph, m.dof, &outputs))
            })
        })
    }
}

impl Kinematics for RuntimeRobot {
    fn name(&self) -> &str {
        &self.description.name
    }

    fn dof(&self) -> usize {
        self.description.dof()
    }

    fn task(&self) -> TaskKind {
        self.description.task
    }

    fn joint_limits(&self) -> &[JointLimits] {
        &self.limits
    }

    fn joint_name(&self, j: usize) -> &str {
        &self.description.joints[j].name
    }

    fn cartesian_limits(&self) -> Option<&CartesianLimits> {
        self.description.cartesian_limits.as_ref()
    }

    fn home(&self) -> Option<&[f64]> {
        self.description.home.as_deref()
    }

    fn evaluate(&self, q: &[f64], out: &mut TaskDerivatives) {
        assert_eq!(q.len(), self.dof(), "expected {} joint values", self.dof());
        assert_eq!(
            (out.task_dim(), out.dof()),
            (self.task().dim(), self.dof()),
            "buffers sized for another robot"
        );
        let tape = self.derivative_tape(out.order());
        let mut scratch = std::mem::take(&mut out.scratch);
        tape.eval(q, &mut scratch, out.as_mut_slice());
        out.scratch = scratch;
    }

    fn pose(&self, q: &[f64], out: &mut PoseData) {
        assert_eq!(q.len(), self.dof(), "expected {} joint values", self.dof());
        assert_eq!(out.dof(), self.dof(), "buffers sized for another robot");
        let tape = self.pose_tape();
        let mut scratch = std::mem::take(&mut out.scratch);
        tape.eval(q, &mut scratch, out.as_mut_slice());
        out.scratch = scratch;
    }

    /// The joint motion's jets through the forward-kinematics tape ([`Tape::eval_jet`]).
    fn task_rates(&self, q: &[f64], qd: &[f64], qdd: &[f64], qddd: &[f64], out: &mut TaskRates) {
        let joints = [q, qd, qdd, qddd];
        check_rates_input(self, joints, out);
        task_rates_by_tape(self.derivative_tape(0), joints, out);
    }
}
