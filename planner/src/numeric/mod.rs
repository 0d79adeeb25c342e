//! Numerical building blocks the planners share: scalar root finding, cubic roots, polynomials
//! on the unit interval (the contractions of the kinematic derivative tensors are methods of
//! [`TaskDerivatives`](crate::TaskDerivatives), the jets [`Jet`](trajgen_kinematics::Jet)).

pub(crate) mod cubic;
pub(crate) mod display;
pub(crate) mod poly;
pub(crate) mod roots;

pub(crate) use display::{Num, Short};
