//! [`Motion`]: the trajectory of whichever planner a job asked for, as one type.

use super::PcmTrajectory;
use crate::Kinematics;
use crate::lswb::{CartesianLswb, JointLswb};
use crate::ptp::{CartesianPtp, JointPath};
use crate::trajectory::{IkScratch, IkTrajectory, JointRows, JointState, MotionError, Trajectory};

/// The planned trajectory of a job: one variant per planner and space.
#[derive(Debug)]
#[non_exhaustive]
pub enum Motion<'k, K: Kinematics + ?Sized> {
    /// Point-to-point in joint space (synchronised moves, stopping at every waypoint).
    JointPtp(JointPath),
    /// Linear segments with blends in joint space.
    JointLswb(Box<JointLswb>),
    /// Point-to-point in Cartesian space: straight lines, stopping at every waypoint.
    CartesianPtp(Box<CartesianPtp<'k, K>>),
    /// Linear segments with blends in Cartesian space.
    CartesianLswb(Box<IkTrajectory<'k, K, CartesianLswb>>),
    /// Path-constrained motion along the job's `[path]`.
    Pcm(Box<PcmTrajectory<'k, K>>),
}

/// The scratch of a [`Motion`]'s evaluations.
#[derive(Debug)]
pub enum MotionScratch<'k, K: Kinematics + ?Sized> {
    /// Closed-form trajectories need none.
    None,
    /// Trajectories through inverse kinematics.
    Ik(Box<IkScratch<'k, K>>),
}

impl<K: Kinematics + ?Sized> Motion<'_, K> {
    /// The times the motion passes its waypoints, in the order of the waypoints it was planned
    /// through (at a blend its middle).
    pub fn arrival_times(&self) -> Vec<f64> {
        match self {
            Motion::JointPtp(path) => (0..=path.moves().len())
                .map(|k| path.arrival_time(k))
                .collect(),
            Motion::JointLswb(m) => m.lswb().arrival_times().to_vec(),
            Motion::CartesianPtp(path) => (0..=path.segments().len())
                .map(|k| path.arrival_time(k))
                .collect(),
            Motion::CartesianLswb(traj) => traj.motion().lswb().arrival_times().to_vec(),
            Motion::Pcm(traj) => vec![0.0, traj.duration()],
        }
    }
}

impl<'k, K: Kinematics + ?Sized> Trajectory for Motion<'k, K> {
    type Scratch = MotionScratch<'k, K>;

    fn duration(&self) -> f64 {
        match self {
            Motion::JointPtp(m) => m.duration(),
            Motion::JointLswb(m) => m.duration(),
            Motion::CartesianPtp(m) => m.duration(),
            Motion::CartesianLswb(m) => m.duration(),
            Motion::Pcm(m) => m.duration(),
        }
    }

    fn dof(&self) -> usize {
        match self {
            Motion::JointPtp(m) => m.dof(),
            Motion::JointLswb(m) => m.dof(),
            Motion::CartesianPtp(m) => m.dof(),
            Motion::CartesianLswb(m) => m.dof(),
            Motion::Pcm(m) => m.dof(),
        }
    }

    fn scratch(&self) -> MotionScratch<'k, K> {
        match self {
            Motion::JointPtp(_) | Motion::JointLswb(_) => MotionScratch::None,
            Motion::CartesianPtp(m) => MotionScratch::Ik(Box::new(m.scratch())),
            Motion::CartesianLswb(m) => MotionScratch::Ik(Box::new(m.scratch())),
            Motion::Pcm(m) => MotionScratch::Ik(Box::new(m.scratch())),
        }
    }

    fn joint_state(
        &self,
        t: f64,
        scratch: &mut MotionScratch<'k, K>,
        out: &mut JointState,
    ) -> Result<(), MotionError> {
        match (self, scratch) {
            (Motion::JointPtp(m), _) => m.joint_state(t, &mut (), out),
            (Motion::JointLswb(m), _) => m.joint_state(t, &mut (), out),
            (Motion::CartesianPtp(m), MotionScratch::Ik(sc)) => m.joint_state(t, sc, out),
            (Motion::CartesianLswb(m), MotionScratch::Ik(sc)) => m.joint_state(t, sc, out),
            (Motion::Pcm(m), MotionScratch::Ik(sc)) => m.joint_state(t, sc, out),
            (m, sc) => {
                *sc = m.scratch();
                m.joint_state(t, sc, out)
            }
        }
    }

    fn joint_states(
        &self,
        times: &[f64],
        scratch: &mut MotionScratch<'k, K>,
        out: &mut JointRows<'_>,
    ) -> Result<(), MotionError> {
        match (self, scratch) {
            (Motion::JointPtp(m), _) => m.joint_states(times, &mut (), out),
            (Motion::JointLswb(m), _) => m.joint_states(times, &mut (), out),
            (Motion::CartesianPtp(m), MotionScratch::Ik(sc)) => m.joint_states(times, sc, out),
            (Motion::CartesianLswb(m), MotionScratch::Ik(sc)) => m.joint_states(times, sc, out),
            (Motion::Pcm(m), MotionScratch::Ik(sc)) => m.joint_states(times, sc, out),
            (m, sc) => {
                *sc = m.scratch();
                m.joint_states(times, sc, out)
            }
        }
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        match self {
            Motion::JointPtp(m) => m.phase_times(out),
            Motion::JointLswb(m) => m.phase_times(out),
            Motion::CartesianPtp(m) => m.phase_times(out),
            Motion::CartesianLswb(m) => m.phase_times(out),
            Motion::Pcm(m) => m.phase_times(out),
        }
    }
}
