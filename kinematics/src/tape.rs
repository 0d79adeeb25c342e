//! The evaluation tape: a [`Program`] interpreted at run time, for robot files opened by a user.

use crate::schedule::{Instr, Operand, Program};

/// An immutable evaluation tape (a scheduled program); the registers it writes live in a
/// caller-owned scratch buffer, so evaluation allocates nothing once the buffer has grown.
#[derive(Debug, Clone, PartialEq)]
pub struct Tape {
    program: Program,
}

impl Tape {
    /// A tape executing `program`.
    pub fn new(program: Program) -> Tape {
        Tape { program }
    }

    /// The program this tape runs.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Number of outputs.
    pub fn output_len(&self) -> usize {
        self.program.outputs.len()
    }

    /// Evaluate at `q` into `out`, using `regs` as scratch.
    ///
    /// # Panics
    /// If `q` is shorter than the robot's joint count or `out` shorter than the outputs.
    pub fn eval(&self, q: &[f64], regs: &mut Vec<f64>, out: &mut [f64]) {
        assert!(
            q.len() >= self.program.dof,
            "expected {} joint values, got {}",
            self.program.dof,
            q.len()
        );
        assert!(
            out.len() >= self.program.outputs.len(),
            "output buffer too short"
        );
        let instrs = &self.program.instrs;
        regs.resize(instrs.len(), 0.0);
        let r = regs.as_mut_slice();
        for (i, instr) in instrs.iter().enumerate() {
            let v = match *instr {
                Instr::Q(j) => q[j as usize],
                Instr::Sin(j) => q[j as usize].sin(),
                Instr::Cos(j) => q[j as usize].cos(),
                Instr::Add(a, b) => r[a as usize] + r[b as usize],
                Instr::Sub(a, b) => r[a as usize] - r[b as usize],
                Instr::Mul(a, b) => r[a as usize] * r[b as usize],
                Instr::Div(a, b) => r[a as usize] / r[b as usize],
                Instr::Recip(a) => 1.0 / r[a as usize],
                Instr::Neg(a) => -r[a as usize],
                Instr::Scale(a, c) => c * r[a as usize],
                Instr::AddScaled(acc, a, c) => r[acc as usize] + c * r[a as usize],
                Instr::SubScaled(acc, a, c) => r[acc as usize] - c * r[a as usize],
                Instr::AddConst(a, c) => r[a as usize] + c,
                Instr::Sqrt(a) => r[a as usize].sqrt(),
                Instr::Atan2(y, x) => r[y as usize].atan2(r[x as usize]),
            };
            r[i] = v;
        }
        for (o, operand) in out.iter_mut().zip(&self.program.outputs) {
            *o = match *operand {
                Operand::Reg(k) => r[k as usize],
                Operand::Const(c) => c,
            };
        }
    }
}
