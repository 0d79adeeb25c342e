//! Common-subexpression elimination and lowering: graph nodes → a straight-line program.
//!
//! The graph is already a DAG with every common subexpression interned once; scheduling walks
//! it from the requested outputs, emits each reachable node exactly once (after its operands),
//! and lowers sums and products to chains of binary operations. The resulting [`Program`] is
//! what both back ends execute: the code generator prints it as Rust, the tape interprets it,
//! with the same operations in the same order, so both give the same numbers.

use std::collections::HashMap;

use crate::expr::{Graph, Id, Node, Var};

/// A register: the result of one instruction.
pub type Reg = u32;

/// An output slot: a register or a constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Operand {
    /// The value of a register.
    Reg(Reg),
    /// A constant.
    Const(f64),
}

/// One operation of a [`Program`]; it defines the register with its own index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Instr {
    /// qⱼ.
    Q(u32),
    /// sin qⱼ.
    Sin(u32),
    /// cos qⱼ.
    Cos(u32),
    /// a + b.
    Add(Reg, Reg),
    /// a − b.
    Sub(Reg, Reg),
    /// a · b.
    Mul(Reg, Reg),
    /// a / b.
    Div(Reg, Reg),
    /// 1 / a.
    Recip(Reg),
    /// −a.
    Neg(Reg),
    /// c · a.
    Scale(Reg, f64),
    /// acc + c · a (c > 0).
    AddScaled(Reg, Reg, f64),
    /// acc − c · a (c > 0).
    SubScaled(Reg, Reg, f64),
    /// a + c.
    AddConst(Reg, f64),
    /// √a.
    Sqrt(Reg),
    /// atan2(y, x).
    Atan2(Reg, Reg),
}

/// A straight-line program computing a list of outputs from the joint values.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Number of joints read.
    pub dof: usize,
    /// Instructions; instruction `i` defines register `i`.
    pub instrs: Vec<Instr>,
    /// Per register: `true` if it holds the value of a graph node (a named temporary in
    /// generated code), `false` if it is an intermediate step of a chain, used exactly once by
    /// the next instruction of the same node.
    pub is_node: Vec<bool>,
    /// The outputs in order.
    pub outputs: Vec<Operand>,
}

impl Program {
    /// Schedule the graph nodes `outputs` into a program.
    pub fn schedule(graph: &Graph, dof: usize, outputs: &[Id]) -> Program {
        let mut s = Scheduler { graph, regs: HashMap::new(), instrs: Vec::new(), is_node: Vec::new() };
        // Joint leaves first, in joint order, so generated code opens with the sin/cos block.
        let mut leaves: Vec<(Var, Id)> = Vec::new();
        let mut seen = vec![false; graph.len()];
        let mut stack: Vec<Id> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            match graph.node(id) {
                Node::Var(v) => leaves.push((*v, id)),
                Node::Sum { terms, .. } => stack.extend(terms.iter().map(|&(t, _)| t)),
                Node::Product(factors) => stack.extend(factors.iter().map(|&(f, _)| f)),
                Node::Atan2(y, x) => stack.extend([*y, *x]),
                Node::Sqrt(x) => stack.push(*x),
                Node::Const(_) => {}
            }
        }
        leaves.sort();
        for (v, id) in leaves {
            let instr = match v {
                Var::Q(j) => Instr::Q(j),
                Var::Sin(j) => Instr::Sin(j),
                Var::Cos(j) => Instr::Cos(j),
            };
            let r = s.push(instr, true);
            s.regs.insert(id, r);
        }
        let outputs = outputs
            .iter()
            .map(|&id| match graph.as_const(id) {
                Some(c) => Operand::Const(c),
                None => Operand::Reg(s.lower(id)),
            })
            .collect();
        Program { dof, instrs: s.instrs, is_node: s.is_node, outputs }
    }

    /// Number of arithmetic operations (everything but loads and sin/cos).
    pub fn op_count(&self) -> usize {
        self.instrs.iter().filter(|i| !matches!(i, Instr::Q(_) | Instr::Sin(_) | Instr::Cos(_))).count()
    }
}

struct Scheduler<'g> {
    graph: &'g Graph,
    regs: HashMap<Id, Reg>,
    instrs: Vec<Instr>,
    is_node: Vec<bool>,
}

impl Scheduler<'_> {
    fn push(&mut self, instr: Instr, is_node: bool) -> Reg {
        self.instrs.push(instr);
        self.is_node.push(is_node);
        Reg::try_from(self.instrs.len() - 1).unwrap_or(Reg::MAX)
    }

    /// The register of non-constant node `id`, emitting it (and its operands) if needed.
    fn lower(&mut self, id: Id) -> Reg {
        if let Some(&r) = self.regs.get(&id) {
            return r;
        }
        // Iterative post-order so deep graphs cannot overflow the stack.
        let mut stack = vec![(id, false)];
        while let Some((node, expanded)) = stack.pop() {
            if self.regs.contains_key(&node) {
                continue;
            }
            if !expanded {
                stack.push((node, true));
                for child in self.children(node) {
                    if !self.regs.contains_key(&child) {
                        stack.push((child, false));
                    }
                }
                continue;
            }
            let r = self.emit(node);
            self.regs.insert(node, r);
        }
        self.regs[&id]
    }

    fn children(&self, id: Id) -> Vec<Id> {
        let g = self.graph;
        let mut out: Vec<Id> = match g.node(id) {
            Node::Sum { terms, .. } => terms.iter().map(|&(t, _)| t).collect(),
            Node::Product(factors) => factors.iter().map(|&(f, _)| f).collect(),
            Node::Atan2(y, x) => vec![*y, *x],
            Node::Sqrt(x) => vec![*x],
            Node::Const(_) | Node::Var(_) => vec![],
        };
        // Pushed on a stack: reverse so operands are emitted in their natural order.
        out.reverse();
        out
    }

    /// Emit the instructions of node `id`, whose operands all have registers.
    fn emit(&mut self, id: Id) -> Reg {
        let g = self.graph;
        match g.node(id) {
            Node::Const(_) | Node::Var(_) => unreachable!("leaves and constants are not emitted here"),
            Node::Sum { constant, terms } => {
                let constant = f64::from_bits(*constant);
                let mut terms: Vec<(Reg, f64)> =
                    terms.iter().map(|&(t, c)| (self.regs[&t], f64::from_bits(c))).collect();
                // Positive terms first: reads as `a + b − c` rather than `−c + a + b`.
                terms.sort_by_key(|&(_, c)| c < 0.0);
                let mut steps: Vec<Instr> = Vec::with_capacity(terms.len() + 1);
                let (r0, c0) = terms[0];
                let mut acc_is_first = true;
                if c0 != 1.0 {
                    steps.push(if c0 == -1.0 { Instr::Neg(r0) } else { Instr::Scale(r0, c0) });
                    acc_is_first = false;
                }
                for &(r, c) in &terms[1..] {
                    let acc = if acc_is_first { r0 } else { Reg::MAX };
                    steps.push(match c {
                        1.0 => Instr::Add(acc, r),
                        -1.0 => Instr::Sub(acc, r),
                        c if c > 0.0 => Instr::AddScaled(acc, r, c),
                        c => Instr::SubScaled(acc, r, -c),
                    });
                    acc_is_first = false;
                }
                if constant != 0.0 {
                    let acc = if acc_is_first { r0 } else { Reg::MAX };
                    steps.push(Instr::AddConst(acc, constant));
                }
                self.chain(steps)
            }
            Node::Product(factors) => {
                let mut num: Vec<Reg> = Vec::new();
                let mut den: Vec<Reg> = Vec::new();
                for &(f, e) in factors.iter() {
                    let r = self.regs[&f];
                    let list = if e > 0 { &mut num } else { &mut den };
                    list.extend(std::iter::repeat_n(r, e.unsigned_abs() as usize));
                }
                let mut steps = Vec::new();
                let mut acc: Option<Reg> = None;
                for &r in &num {
                    match acc {
                        None => acc = Some(r),
                        Some(a) => {
                            steps.push(Instr::Mul(a, r));
                            acc = Some(Reg::MAX);
                        }
                    }
                }
                if !den.is_empty() {
                    let num_acc = acc;
                    // The denominator is its own chain: emit it as a node of its own.
                    let mut dsteps = Vec::new();
                    let mut dacc: Option<Reg> = None;
                    for &r in &den {
                        match dacc {
                            None => dacc = Some(r),
                            Some(a) => {
                                dsteps.push(Instr::Mul(a, r));
                                dacc = Some(Reg::MAX);
                            }
                        }
                    }
                    let d = if dsteps.is_empty() { den[0] } else { self.chain(dsteps) };
                    match num_acc {
                        None => steps.push(Instr::Recip(d)),
                        Some(a) => steps.push(Instr::Div(a, d)),
                    }
                }
                self.chain(steps)
            }
            Node::Atan2(y, x) => {
                let (y, x) = (self.regs[y], self.regs[x]);
                self.push(Instr::Atan2(y, x), true)
            }
            Node::Sqrt(x) => {
                let x = self.regs[x];
                self.push(Instr::Sqrt(x), true)
            }
        }
    }

    /// Push a chain of steps in which `Reg::MAX` stands for "the previous step"; the last step
    /// is the node's value.
    fn chain(&mut self, steps: Vec<Instr>) -> Reg {
        let last = steps.len() - 1;
        let mut prev = Reg::MAX;
        for (k, mut step) in steps.into_iter().enumerate() {
            let fix = |r: &mut Reg| {
                if *r == Reg::MAX {
                    *r = prev;
                }
            };
            match &mut step {
                Instr::Add(a, _) | Instr::Sub(a, _) | Instr::Mul(a, _) | Instr::Div(a, _) => fix(a),
                Instr::AddScaled(a, _, _) | Instr::SubScaled(a, _, _) => fix(a),
                Instr::AddConst(a, _) | Instr::Neg(a) | Instr::Scale(a, _) | Instr::Recip(a) => fix(a),
                _ => {}
            }
            prev = self.push(step, k == last);
        }
        prev
    }
}
