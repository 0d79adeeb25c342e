//! Numerical building blocks the planners share: scalar root finding, cubic roots, polynomials
//! on the unit interval and contractions of the kinematic derivative tensors.

pub(crate) mod cubic;
pub(crate) mod jet;
pub(crate) mod poly;
pub(crate) mod roots;
pub(crate) mod tensor;
