//! The evaluation tape: a [`Program`] interpreted at run time, for robot files opened by a user.
//!
//! An interpreter that dispatches on every instruction spends most of its time in mispredicted
//! branches. The tape instead sorts the program into dependency levels (an instruction's level
//! is one more than its operands' highest) and, within a level, groups instructions by
//! operation: evaluation is a short list of batches, each a tight loop of one operation over
//! independent instructions. Every instruction still computes exactly what the program says,
//! from the same operands, so the tape agrees with the generated code bit for bit.

use crate::jet::Jet;
use crate::schedule::{Instr, Operand, Program, Reg};

/// The operation of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Q,
    Sin,
    Cos,
    Add,
    Sub,
    Mul,
    Div,
    Recip,
    Neg,
    Scale,
    AddScaled,
    SubScaled,
    AddConst,
    Sqrt,
    Atan2,
    Const,
}

/// One instruction in batch form: `dst = op(a, b, c)`; unused fields are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Op {
    dst: u32,
    a: u32,
    b: u32,
    c: f64,
}

/// A run of instructions with one operation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Batch {
    kind: Kind,
    start: usize,
    end: usize,
}

/// An immutable evaluation tape; the registers it writes live in a caller-owned scratch
/// buffer, so evaluation allocates nothing once the buffer has grown.
#[derive(Debug, Clone, PartialEq)]
pub struct Tape {
    program: Program,
    leaves: Vec<Leaf>,
    /// The constant registers (`Instr::Const`) and their values, written with the leaves.
    constants: Vec<(u32, f64)>,
    ops: Vec<Op>,
    batches: Vec<Batch>,
}

/// The registers of one joint's leaves: qⱼ, sin qⱼ, cos qⱼ (sine and cosine in one call).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Leaf {
    joint: usize,
    q: Option<u32>,
    sin: Option<u32>,
    cos: Option<u32>,
}

fn decode(instr: Instr) -> (Kind, [Reg; 2], f64) {
    match instr {
        Instr::Q(j) => (Kind::Q, [j, 0], 0.0),
        Instr::Sin(j) => (Kind::Sin, [j, 0], 0.0),
        Instr::Cos(j) => (Kind::Cos, [j, 0], 0.0),
        Instr::Add(a, b) => (Kind::Add, [a, b], 0.0),
        Instr::Sub(a, b) => (Kind::Sub, [a, b], 0.0),
        Instr::Mul(a, b) => (Kind::Mul, [a, b], 0.0),
        Instr::Div(a, b) => (Kind::Div, [a, b], 0.0),
        Instr::Recip(a) => (Kind::Recip, [a, 0], 0.0),
        Instr::Neg(a) => (Kind::Neg, [a, 0], 0.0),
        Instr::Scale(a, c) => (Kind::Scale, [a, 0], c),
        Instr::AddScaled(acc, a, c) => (Kind::AddScaled, [acc, a], c),
        Instr::SubScaled(acc, a, c) => (Kind::SubScaled, [acc, a], c),
        Instr::AddConst(a, c) => (Kind::AddConst, [a, 0], c),
        Instr::Sqrt(a) => (Kind::Sqrt, [a, 0], 0.0),
        Instr::Atan2(y, x) => (Kind::Atan2, [y, x], 0.0),
        Instr::Const(c) => (Kind::Const, [0, 0], c),
    }
}

/// How many register operands an operation reads.
fn arity(kind: Kind) -> usize {
    match kind {
        Kind::Q | Kind::Sin | Kind::Cos | Kind::Const => 0,
        Kind::Recip | Kind::Neg | Kind::Scale | Kind::AddConst | Kind::Sqrt => 1,
        _ => 2,
    }
}

impl Tape {
    /// A tape executing `program`.
    pub fn new(program: Program) -> Tape {
        let decoded: Vec<(Kind, [Reg; 2], f64)> =
            program.instrs.iter().map(|&i| decode(i)).collect();
        let mut level = vec![0usize; decoded.len()];
        for (i, (kind, regs, _)) in decoded.iter().enumerate() {
            level[i] = regs[..arity(*kind)]
                .iter()
                .map(|&r| level[r as usize] + 1)
                .max()
                .unwrap_or(0);
        }
        let mut leaves: Vec<Leaf> = Vec::new();
        for (i, instr) in program.instrs.iter().enumerate() {
            let (joint, slot) = match *instr {
                Instr::Q(j) => (j as usize, 0),
                Instr::Sin(j) => (j as usize, 1),
                Instr::Cos(j) => (j as usize, 2),
                _ => continue,
            };
            let leaf = match leaves.iter_mut().find(|l| l.joint == joint) {
                Some(l) => l,
                None => {
                    leaves.push(Leaf {
                        joint,
                        q: None,
                        sin: None,
                        cos: None,
                    });
                    let last = leaves.len() - 1;
                    &mut leaves[last]
                }
            };
            let reg = Some(i as u32);
            match slot {
                0 => leaf.q = reg,
                1 => leaf.sin = reg,
                _ => leaf.cos = reg,
            }
        }
        let mut order: Vec<usize> = (0..decoded.len())
            .filter(|&i| arity(decoded[i].0) > 0)
            .collect();
        order.sort_by_key(|&i| (level[i], decoded[i].0, i));
        let mut ops = Vec::with_capacity(order.len());
        let mut batches: Vec<Batch> = Vec::new();
        for &i in &order {
            let (kind, [a, b], c) = decoded[i];
            let key = (level[i], kind);
            match batches.last_mut() {
                Some(batch) if (level[order[batch.start]], batch.kind) == key => batch.end += 1,
                _ => batches.push(Batch {
                    kind,
                    start: ops.len(),
                    end: ops.len() + 1,
                }),
            }
            ops.push(Op {
                dst: i as u32,
                a,
                b,
                c,
            });
        }
        let constants = decoded
            .iter()
            .enumerate()
            .filter(|(_, d)| d.0 == Kind::Const)
            .map(|(i, d)| (i as u32, d.2))
            .collect();
        Tape {
            program,
            leaves,
            constants,
            ops,
            batches,
        }
    }

    /// The program this tape runs.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// Number of outputs.
    pub fn output_len(&self) -> usize {
        self.program.outputs.len()
    }

    /// Number of batches (operation runs) one evaluation dispatches.
    pub fn batch_count(&self) -> usize {
        self.batches.len()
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
        regs.resize(self.program.instrs.len(), 0.0);
        let r = regs.as_mut_slice();
        for leaf in &self.leaves {
            let x = q[leaf.joint];
            if let Some(k) = leaf.q {
                r[k as usize] = x;
            }
            match (leaf.sin, leaf.cos) {
                (Some(a), Some(b)) => (r[a as usize], r[b as usize]) = x.sin_cos(),
                (Some(a), None) => r[a as usize] = x.sin(),
                (None, Some(b)) => r[b as usize] = x.cos(),
                (None, None) => {}
            }
        }
        for &(k, c) in &self.constants {
            r[k as usize] = c;
        }
        for batch in &self.batches {
            let ops = &self.ops[batch.start..batch.end];
            macro_rules! run {
                (|$op:ident| $e:expr) => {
                    for $op in ops {
                        r[$op.dst as usize] = $e;
                    }
                };
            }
            match batch.kind {
                Kind::Q | Kind::Sin | Kind::Cos | Kind::Const => {
                    unreachable!("leaves and constants are written first")
                }
                Kind::Add => run!(|o| r[o.a as usize] + r[o.b as usize]),
                Kind::Sub => run!(|o| r[o.a as usize] - r[o.b as usize]),
                Kind::Mul => run!(|o| r[o.a as usize] * r[o.b as usize]),
                Kind::Div => run!(|o| r[o.a as usize] / r[o.b as usize]),
                Kind::Recip => run!(|o| 1.0 / r[o.a as usize]),
                Kind::Neg => run!(|o| -r[o.a as usize]),
                Kind::Scale => run!(|o| o.c * r[o.a as usize]),
                Kind::AddScaled => run!(|o| r[o.a as usize] + o.c * r[o.b as usize]),
                Kind::SubScaled => run!(|o| r[o.a as usize] - o.c * r[o.b as usize]),
                Kind::AddConst => run!(|o| r[o.a as usize] + o.c),
                Kind::Sqrt => run!(|o| r[o.a as usize].sqrt()),
                Kind::Atan2 => run!(|o| r[o.a as usize].atan2(r[o.b as usize])),
            }
        }
        for (o, operand) in out.iter_mut().zip(&self.program.outputs) {
            *o = match *operand {
                Operand::Reg(k) => r[k as usize],
                Operand::Const(c) => c,
            };
        }
    }

    /// Evaluate along a joint motion: `q[j]` is the [`Jet`] of joint `j` (its value and first
    /// three time derivatives), `out` receives the jet of every output — the outputs' values and
    /// their first three time derivatives, by Taylor arithmetic through the same program. The
    /// values are those of [`eval`](Tape::eval) bit for bit (each operation's value term is the
    /// plain operation on the operands' values).
    ///
    /// # Panics
    /// If `q` is shorter than the robot's joint count or `out` shorter than the outputs.
    pub fn eval_jet(&self, q: &[Jet], regs: &mut Vec<Jet>, out: &mut [Jet]) {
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
        regs.resize(self.program.instrs.len(), Jet::default());
        let r = regs.as_mut_slice();
        for leaf in &self.leaves {
            let x = q[leaf.joint];
            if let Some(k) = leaf.q {
                r[k as usize] = x;
            }
            if leaf.sin.is_some() || leaf.cos.is_some() {
                let (s, c) = x.sin_cos();
                if let Some(a) = leaf.sin {
                    r[a as usize] = s;
                }
                if let Some(b) = leaf.cos {
                    r[b as usize] = c;
                }
            }
        }
        for &(k, c) in &self.constants {
            r[k as usize] = Jet::constant(c);
        }
        for batch in &self.batches {
            let ops = &self.ops[batch.start..batch.end];
            macro_rules! run {
                (|$op:ident| $e:expr) => {
                    for $op in ops {
                        r[$op.dst as usize] = $e;
                    }
                };
            }
            match batch.kind {
                Kind::Q | Kind::Sin | Kind::Cos | Kind::Const => {
                    unreachable!("leaves and constants are written first")
                }
                Kind::Add => run!(|o| r[o.a as usize] + r[o.b as usize]),
                Kind::Sub => run!(|o| r[o.a as usize] - r[o.b as usize]),
                Kind::Mul => run!(|o| r[o.a as usize] * r[o.b as usize]),
                Kind::Div => run!(|o| r[o.a as usize] / r[o.b as usize]),
                Kind::Recip => run!(|o| r[o.a as usize].recip()),
                Kind::Neg => run!(|o| -r[o.a as usize]),
                Kind::Scale => run!(|o| r[o.a as usize].scale(o.c)),
                Kind::AddScaled => run!(|o| r[o.a as usize] + r[o.b as usize].scale(o.c)),
                Kind::SubScaled => run!(|o| r[o.a as usize] - r[o.b as usize].scale(o.c)),
                Kind::AddConst => run!(|o| r[o.a as usize].add_const(o.c)),
                Kind::Sqrt => run!(|o| r[o.a as usize].sqrt()),
                Kind::Atan2 => run!(|o| r[o.a as usize].atan2(r[o.b as usize])),
            }
        }
        for (o, operand) in out.iter_mut().zip(&self.program.outputs) {
            *o = match *operand {
                Operand::Reg(k) => r[k as usize],
                Operand::Const(c) => Jet::constant(c),
            };
        }
    }
}
