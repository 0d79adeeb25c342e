//! A task path travelled by a time law.

use super::TaskMotion;
use crate::TaskKind;
use crate::path::{Path, TaskPath, TaskPathPoint};
use crate::trajectory::TimeLaw;

/// The task path `x(s)` travelled by the time law `s(t)`: by the chain rule
///
/// * `ẋ = x_s ṡ`
/// * `ẍ = x_ss ṡ² + x_s s̈`
/// * `x⃛ = x_sss ṡ³ + 3 x_ss ṡ s̈ + x_s s⃛`
#[derive(Debug, Clone, PartialEq)]
pub struct PathAlong<P, L> {
    path: TaskPath<P>,
    law: L,
}

impl<P: Path, L: TimeLaw> PathAlong<P, L> {
    /// `path` by `law`.
    pub fn new(path: TaskPath<P>, law: L) -> PathAlong<P, L> {
        PathAlong { path, law }
    }

    /// The path.
    pub fn path(&self) -> &TaskPath<P> {
        &self.path
    }

    /// The time law.
    pub fn law(&self) -> &L {
        &self.law
    }
}

impl<P: Path, L: TimeLaw> TaskMotion for PathAlong<P, L> {
    fn task(&self) -> TaskKind {
        self.path.kind()
    }

    fn duration(&self) -> f64 {
        self.law.duration()
    }

    fn phase_times(&self, out: &mut Vec<f64>) {
        self.law.phase_times(out);
    }

    fn eval(&self, t: f64, out: &mut TaskPathPoint) {
        let pt = self.law.at(t);
        self.path.eval(pt.s, out);
        let (sd, sdd, sddd) = (pt.sd, pt.sdd, pt.sddd);
        for i in 0..out.dim() {
            let (x1, x2, x3) = (out.d1()[i], out.d2()[i], out.d3()[i]);
            out.derivative_mut(1)[i] = x1 * sd;
            out.derivative_mut(2)[i] = x2 * sd * sd + x1 * sdd;
            out.derivative_mut(3)[i] = x3 * sd * sd * sd + 3.0 * x2 * sd * sdd + x1 * sddd;
        }
    }
}
