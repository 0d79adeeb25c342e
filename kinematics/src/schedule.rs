//! Common-subexpression elimination and lowering: graph nodes → a straight-line program.
//!
//! The graph is already a DAG with every common subexpression interned once; scheduling walks
//! it from the requested outputs, emits each reachable node exactly once (after its operands),
//! and lowers sums and products to chains of binary operations. The resulting [`Program`] is
//! what both back ends execute: the code generator prints it as Rust, the tape interprets it,
//! with the same operations in the same order, so both give the same numbers.

use std::collections::{BTreeMap, HashMap};

use crate::expr::{Graph, Id, Node, Var};

/// Longest chain of operations printed as one expression.
const MAX_CHAIN: usize = 12;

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
    /// The constant c: an operand the graph could not fold into its user (`atan2(0, x)` in the
    /// orientation of an arm whose roll is fixed, such as a pose task on a three-joint arm).
    Const(f64),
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
        let mut s = Scheduler {
            graph,
            regs: HashMap::new(),
            sums: Vec::new(),
            monomials: BTreeMap::new(),
            instrs: Vec::new(),
            is_node: Vec::new(),
        };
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
        leaves.sort_by_key(|&(v, _)| (v.joint(), v));
        for (v, id) in leaves {
            let instr = match v {
                Var::Q(j) => Instr::Q(j),
                Var::Sin(j) => Instr::Sin(j),
                Var::Cos(j) => Instr::Cos(j),
            };
            let r = s.push(instr, true);
            s.regs.insert(id, r);
        }
        // Sums and products smallest first, so a larger one finds the smaller ones it contains
        // already computed (`a + b + c` reuses `b + c`, `c₁c₂c₃` reuses `c₁c₂`).
        let mut composite: Vec<(usize, Id)> = (0..graph.len())
            .filter(|&k| seen[k])
            .filter_map(|k| {
                let id = crate::expr::Id::from_index(k);
                match graph.node(id) {
                    Node::Sum { terms, .. } => Some((terms.len(), id)),
                    Node::Product(factors) => Some((
                        factors.iter().map(|f| f.1.unsigned_abs() as usize).sum(),
                        id,
                    )),
                    _ => None,
                }
            })
            .collect();
        composite.sort_unstable();
        for (_, id) in composite {
            s.lower(id);
        }
        let outputs = outputs
            .iter()
            .map(|&id| match graph.as_const(id) {
                Some(c) => Operand::Const(c),
                None => Operand::Reg(s.lower(id)),
            })
            .collect();
        Program {
            dof,
            instrs: s.instrs,
            is_node: s.is_node,
            outputs,
        }
    }

    /// Number of arithmetic operations (everything but loads and sin/cos).
    pub fn op_count(&self) -> usize {
        self.instrs
            .iter()
            .filter(|i| {
                !matches!(
                    i,
                    Instr::Q(_) | Instr::Sin(_) | Instr::Cos(_) | Instr::Const(_)
                )
            })
            .count()
    }
}

struct Scheduler<'g> {
    graph: &'g Graph,
    regs: HashMap<Id, Reg>,
    /// Emitted constant-free sums (terms sorted by register) and their registers.
    sums: Vec<(Vec<(Reg, f64)>, Reg)>,
    /// Emitted products (sorted factor multisets) and their registers.
    monomials: BTreeMap<Vec<Reg>, Reg>,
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
            // Joint leaves are emitted first, in joint order (`schedule`); a constant only
            // where an operation cannot take it as a coefficient.
            Node::Var(v) => self.push(
                match *v {
                    Var::Q(j) => Instr::Q(j),
                    Var::Sin(j) => Instr::Sin(j),
                    Var::Cos(j) => Instr::Cos(j),
                },
                true,
            ),
            Node::Const(c) => self.push(Instr::Const(f64::from_bits(*c)), false),
            Node::Sum { constant, terms } => {
                let terms: Vec<(Reg, f64)> = terms
                    .iter()
                    .map(|&(t, c)| (self.regs[&t], f64::from_bits(c)))
                    .collect();
                self.sum(f64::from_bits(*constant), terms)
            }
            Node::Product(factors) => {
                let mut num: Vec<Reg> = Vec::new();
                let mut den: Vec<Reg> = Vec::new();
                for &(f, e) in factors.iter() {
                    let r = self.regs[&f];
                    let list = if e > 0 { &mut num } else { &mut den };
                    list.extend(std::iter::repeat_n(r, e.unsigned_abs() as usize));
                }
                num.sort_unstable();
                den.sort_unstable();
                let den = if den.is_empty() {
                    None
                } else {
                    Some(self.monomial(den))
                };
                let num = if num.is_empty() {
                    None
                } else {
                    Some(self.monomial(num))
                };
                match (num, den) {
                    (Some(a), Some(d)) => self.push(Instr::Div(a, d), true),
                    (None, Some(d)) => self.push(Instr::Recip(d), true),
                    (Some(a), None) => a,
                    (None, None) => unreachable!("a product node has factors"),
                }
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

    /// `constant + Σ c·r`, reusing an already computed sum of some of the terms (scaled by a
    /// common factor) where there is one.
    fn sum(&mut self, constant: f64, mut terms: Vec<(Reg, f64)>) -> Reg {
        terms.sort_by_key(|&(r, _)| r);
        if constant == 0.0
            && let Some((_, r)) = self.sums.iter().find(|(t, _)| *t == terms)
        {
            return *r;
        }
        // The largest earlier sum whose terms are among ours with one common ratio λ.
        let mut best: Option<(usize, f64)> = None;
        for (k, (sub, _)) in self.sums.iter().enumerate() {
            if sub.len() < 2
                || sub.len() > terms.len()
                || best.is_some_and(|(b, _)| self.sums[b].0.len() >= sub.len())
            {
                continue;
            }
            if let Some(ratio) = scaled_subset(sub, &terms) {
                best = Some((k, ratio));
            }
        }
        if let Some((k, ratio)) = best {
            let (sub, reg) = self.sums[k].clone();
            let mut rest: Vec<(Reg, f64)> = terms
                .iter()
                .filter(|t| !sub.iter().any(|u| u.0 == t.0))
                .copied()
                .collect();
            rest.push((reg, ratio));
            return self.sum(constant, rest);
        }
        let r = self.sum_chain(constant, &terms);
        if constant == 0.0 {
            self.sums.push((terms, r));
        }
        r
    }

    fn sum_chain(&mut self, constant: f64, terms: &[(Reg, f64)]) -> Reg {
        let mut terms = terms.to_vec();
        // Positive terms first: reads as `a + b − c` rather than `−c + a + b`.
        terms.sort_by_key(|&(_, c)| c < 0.0);
        let mut steps: Vec<Instr> = Vec::with_capacity(terms.len() + 1);
        let (r0, c0) = terms[0];
        let mut acc_is_first = true;
        if c0 != 1.0 {
            steps.push(if c0 == -1.0 {
                Instr::Neg(r0)
            } else {
                Instr::Scale(r0, c0)
            });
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
        if steps.is_empty() {
            return r0;
        }
        self.chain(steps)
    }

    /// The product of the sorted multiset `factors`, each computed product named and kept, so
    /// later products reuse the largest earlier one they contain (c₁c₂c₃ = (c₁c₂)·c₃).
    fn monomial(&mut self, factors: Vec<Reg>) -> Reg {
        if factors.len() == 1 {
            return factors[0];
        }
        if let Some(&r) = self.monomials.get(&factors) {
            return r;
        }
        let best = self
            .monomials
            .iter()
            .filter(|(m, _)| {
                m.len() >= 2 && m.len() < factors.len() && is_sub_multiset(m, &factors)
            })
            .max_by_key(|(m, r)| (m.len(), std::cmp::Reverse(**r)))
            .map(|(m, &r)| (m.clone(), r));
        let r = match best {
            Some((sub, sub_reg)) => {
                let mut rest = factors.clone();
                for f in &sub {
                    if let Some(pos) = rest.iter().position(|x| x == f) {
                        rest.remove(pos);
                    }
                }
                let mut steps = vec![Instr::Mul(sub_reg, rest[0])];
                steps.extend(rest[1..].iter().map(|&f| Instr::Mul(Reg::MAX, f)));
                self.chain(steps)
            }
            None if factors.len() >= 3 => {
                let (last, prefix) = factors
                    .split_last()
                    .map(|(l, p)| (*l, p.to_vec()))
                    .unwrap_or_default();
                let p = self.monomial(prefix);
                self.push(Instr::Mul(p, last), true)
            }
            None => self.push(Instr::Mul(factors[0], factors[1]), true),
        };
        self.monomials.insert(factors, r);
        r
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
                Instr::AddConst(a, _) | Instr::Neg(a) | Instr::Scale(a, _) | Instr::Recip(a) => {
                    fix(a)
                }
                _ => {}
            }
            // Long chains are cut into named pieces: one expression of hundreds of terms
            // nests as deep in the compiler, which then runs out of stack.
            prev = self.push(step, k == last || k % MAX_CHAIN == MAX_CHAIN - 1);
        }
        prev
    }
}

/// If every term of `sub` appears in `terms` with `λ` times its coefficient, for one `λ`
/// exactly, return `λ`.
fn scaled_subset(sub: &[(Reg, f64)], terms: &[(Reg, f64)]) -> Option<f64> {
    let mut ratio: Option<f64> = None;
    let mut k = 0;
    for &(r, c) in sub {
        while k < terms.len() && terms[k].0 < r {
            k += 1;
        }
        let (t, d) = *terms.get(k)?;
        if t != r {
            return None;
        }
        let l = d / c;
        if l * c != d || ratio.is_some_and(|x| x != l) {
            return None;
        }
        ratio = Some(l);
    }
    ratio
}

/// Whether sorted multiset `sub` is contained in sorted multiset `set`.
fn is_sub_multiset(sub: &[Reg], set: &[Reg]) -> bool {
    let mut k = 0;
    for &x in sub {
        while k < set.len() && set[k] < x {
            k += 1;
        }
        if k == set.len() || set[k] != x {
            return false;
        }
        k += 1;
    }
    true
}
