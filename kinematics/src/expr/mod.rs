//! A hash-consed expression graph over the joint variables.
//!
//! Every node is interned: building the same expression twice returns the same [`Id`], so the
//! graph is a DAG in which common subexpressions are shared by construction. Nodes are kept in a
//! canonical form that does the algebraic simplification as they are built:
//!
//! * a [`Node::Sum`] is `constant + Σ cᵢ·tᵢ` with its terms sorted, like terms collected, zero
//!   coefficients dropped, nested sums flattened and constants folded;
//! * a [`Node::Product`] is `Π fᵢ^eᵢ` with integer exponents, factors sorted, equal factors
//!   merged (x·x = x²), nested products flattened and constant factors moved out into the
//!   coefficient of a one-term sum;
//! * identities: `x + 0 = x`, `1·x = x`, `0·x = 0`, `x⁰ = 1`, and `sin²q + cos²q = 1` between
//!   like terms of a sum.
//!
//! Differentiation ([`Graph::diff`]) is exact and memoised per (node, joint), so the second and
//! third derivative tensors reuse the first-order expressions they are built from.

mod diff;
mod eval;

use std::collections::HashMap;

/// Handle of a node in a [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(u32);

impl Id {
    /// Position of the node in the graph (creation order).
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id of the node at position `index` (see [`Id::index`]).
    pub fn from_index(index: usize) -> Id {
        Id(u32::try_from(index).unwrap_or(u32::MAX))
    }
}

/// A leaf depending on one joint variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    /// The joint variable qⱼ itself (prismatic joints).
    Q(u32),
    /// sin qⱼ (revolute joints).
    Sin(u32),
    /// cos qⱼ (revolute joints).
    Cos(u32),
}

impl Var {
    /// The joint this leaf depends on.
    pub fn joint(self) -> u32 {
        match self {
            Var::Q(j) | Var::Sin(j) | Var::Cos(j) => j,
        }
    }
}

/// A node of the expression graph. Constants are stored as bit patterns so nodes can be hashed.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant.
    Const(u64),
    /// A joint variable or its sine or cosine.
    Var(Var),
    /// `constant + Σ coefficient·term`, terms sorted by id, at least one term.
    Sum {
        /// Constant part (bits of an f64).
        constant: u64,
        /// Terms and their coefficients (bits of f64), sorted by term id.
        terms: Box<[(Id, u64)]>,
    },
    /// `Π factor^exponent`, factors sorted by id, non-zero exponents, not a single `x¹`.
    Product(Box<[(Id, i32)]>),
    /// `atan2(y, x)`.
    Atan2(Id, Id),
    /// `√x`.
    Sqrt(Id),
}

fn bits(x: f64) -> u64 {
    // -0.0 and 0.0 are the same constant.
    if x == 0.0 {
        0.0f64.to_bits()
    } else {
        x.to_bits()
    }
}

fn val(b: u64) -> f64 {
    f64::from_bits(b)
}

/// The expression graph: interned nodes, their joint dependencies, and memoised derivatives.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    /// Bit j set: the node depends on joint j.
    deps: Vec<u64>,
    index: HashMap<Node, Id>,
    derivatives: HashMap<(Id, u32), Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind `id`.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// Joints `id` depends on, as a bit set.
    pub fn deps(&self, id: Id) -> u64 {
        self.deps[id.index()]
    }

    /// The value of `id` if it is a constant.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(b) => Some(val(*b)),
            _ => None,
        }
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let deps = match &node {
            Node::Const(_) => 0,
            Node::Var(v) => 1u64 << v.joint(),
            Node::Sum { terms, .. } => terms.iter().fold(0, |d, (t, _)| d | self.deps(*t)),
            Node::Product(factors) => factors.iter().fold(0, |d, (f, _)| d | self.deps(*f)),
            Node::Atan2(y, x) => self.deps(*y) | self.deps(*x),
            Node::Sqrt(x) => self.deps(*x),
        };
        let id = Id(u32::try_from(self.nodes.len()).unwrap_or(u32::MAX));
        self.nodes.push(node.clone());
        self.deps.push(deps);
        self.index.insert(node, id);
        id
    }

    /// The constant `x`.
    pub fn constant(&mut self, x: f64) -> Id {
        self.intern(Node::Const(bits(x)))
    }

    /// A joint leaf.
    ///
    /// # Panics
    /// If the joint index is 64 or more (the model builder rejects such robots first).
    pub fn var(&mut self, v: Var) -> Id {
        assert!(v.joint() < 64, "at most 64 joints");
        self.intern(Node::Var(v))
    }

    /// `constant + Σ c·t`, in canonical form.
    pub fn sum(&mut self, constant: f64, terms: &[(Id, f64)]) -> Id {
        let mut constant = constant;
        let mut flat: Vec<(Id, f64)> = Vec::with_capacity(terms.len());
        for &(t, c) in terms {
            if c == 0.0 {
                continue;
            }
            match self.node(t) {
                Node::Const(b) => constant += c * val(*b),
                Node::Sum {
                    constant: k,
                    terms: inner,
                } => {
                    constant += c * val(*k);
                    flat.extend(inner.iter().map(|&(u, d)| (u, c * val(d))));
                }
                _ => flat.push((t, c)),
            }
        }
        flat.sort_by_key(|&(t, _)| t);
        let mut merged: Vec<(Id, f64)> = Vec::with_capacity(flat.len());
        for (t, c) in flat {
            match merged.last_mut() {
                Some((u, d)) if *u == t => *d += c,
                _ => merged.push((t, c)),
            }
        }
        merged.retain(|&(_, c)| c != 0.0);
        if let Some((i, p, rest)) = self.find_pythagoras(&merged) {
            let c = merged[i].1;
            let mut next: Vec<(Id, f64)> = merged
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != i && k != p)
                .map(|(_, &t)| t)
                .collect();
            match rest {
                None => constant += c,
                Some(r) => next.push((r, c)),
            }
            return self.sum(constant, &next);
        }
        match merged.as_slice() {
            [] => self.constant(constant),
            [(t, c)] if constant == 0.0 && *c == 1.0 => *t,
            _ => {
                let terms = merged.iter().map(|&(t, c)| (t, bits(c))).collect();
                self.intern(Node::Sum {
                    constant: bits(constant),
                    terms,
                })
            }
        }
    }

    /// Find like terms `c·sin²qⱼ·r` and `c·cos²qⱼ·r` (identity sin² + cos² = 1): their
    /// positions and the common rest `r` (`None` when the terms are the bare squares).
    fn find_pythagoras(&mut self, terms: &[(Id, f64)]) -> Option<(usize, usize, Option<Id>)> {
        let square_of = |g: &Graph, t: Id, sine: bool| -> Option<(u32, usize)> {
            let Node::Product(factors) = g.node(t) else {
                return None;
            };
            factors
                .iter()
                .enumerate()
                .find_map(|(k, &(f, e))| match (g.node(f), sine) {
                    (Node::Var(Var::Sin(j)), true) | (Node::Var(Var::Cos(j)), false) if e == 2 => {
                        Some((*j, k))
                    }
                    _ => None,
                })
        };
        for (i, &(t, c)) in terms.iter().enumerate() {
            let Some((joint, ks)) = square_of(self, t, true) else {
                continue;
            };
            for (p, &(u, d)) in terms.iter().enumerate() {
                if d != c {
                    continue;
                }
                let Some((j2, kc)) = square_of(self, u, false) else {
                    continue;
                };
                if j2 != joint {
                    continue;
                }
                let (Node::Product(a), Node::Product(b)) = (self.node(t), self.node(u)) else {
                    continue;
                };
                let rest_a: Vec<(Id, i32)> = a
                    .iter()
                    .enumerate()
                    .filter(|&(k, _)| k != ks)
                    .map(|(_, &f)| f)
                    .collect();
                let same = a.len() == b.len()
                    && b.iter()
                        .enumerate()
                        .filter(|&(k, _)| k != kc)
                        .map(|(_, &f)| f)
                        .eq(rest_a.iter().copied());
                if same {
                    let rest = if rest_a.is_empty() {
                        None
                    } else {
                        Some(self.product(&rest_a))
                    };
                    return Some((i, p, rest));
                }
            }
        }
        None
    }

    /// `Π f^e`, in canonical form (constant factors become the coefficient of a one-term sum).
    pub fn product(&mut self, factors: &[(Id, i32)]) -> Id {
        let mut coef = 1.0;
        let mut flat: Vec<(Id, i32)> = Vec::with_capacity(factors.len());
        for &(f, e) in factors {
            if e == 0 {
                continue;
            }
            match self.node(f) {
                Node::Const(b) => coef *= val(*b).powi(e),
                Node::Product(inner) => flat.extend(inner.iter().map(|&(g, d)| (g, d * e))),
                Node::Sum { constant, terms } if val(*constant) == 0.0 && terms.len() == 1 => {
                    let (g, c) = terms[0];
                    coef *= val(c).powi(e);
                    match self.node(g) {
                        Node::Product(inner) => flat.extend(inner.iter().map(|&(h, d)| (h, d * e))),
                        _ => flat.push((g, e)),
                    }
                }
                // Sign normalisation: a sum factor leads with a positive coefficient, so
                // −(a − b) and (b − a) are one node and their products are shared.
                Node::Sum { constant, terms } if val(terms[0].1) < 0.0 => {
                    let negated: Vec<(Id, f64)> =
                        terms.iter().map(|&(t, c)| (t, -val(c))).collect();
                    let k = -val(*constant);
                    coef *= (-1.0f64).powi(e);
                    let g = self.sum(k, &negated);
                    flat.push((g, e));
                }
                _ => flat.push((f, e)),
            }
        }
        if coef == 0.0 {
            return self.constant(0.0);
        }
        flat.sort_by_key(|&(f, _)| f);
        let mut merged: Vec<(Id, i32)> = Vec::with_capacity(flat.len());
        for (f, e) in flat {
            match merged.last_mut() {
                Some((g, d)) if *g == f => *d += e,
                _ => merged.push((f, e)),
            }
        }
        merged.retain(|&(_, e)| e != 0);
        let core = match merged.as_slice() {
            [] => return self.constant(coef),
            [(f, 1)] => *f,
            _ => self.intern(Node::Product(merged.into_boxed_slice())),
        };
        if coef == 1.0 {
            core
        } else {
            self.sum(0.0, &[(core, coef)])
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        self.sum(0.0, &[(a, 1.0), (b, 1.0)])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        self.sum(0.0, &[(a, 1.0), (b, -1.0)])
    }

    /// `c·a`.
    pub fn scale(&mut self, a: Id, c: f64) -> Id {
        self.sum(0.0, &[(a, c)])
    }

    /// `a·b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        self.product(&[(a, 1), (b, 1)])
    }

    /// `aᵏ`.
    pub fn pow(&mut self, a: Id, k: i32) -> Id {
        self.product(&[(a, k)])
    }

    /// `atan2(y, x)`, folded when both are constants.
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        match (self.as_const(y), self.as_const(x)) {
            (Some(a), Some(b)) => self.constant(a.atan2(b)),
            _ => self.intern(Node::Atan2(y, x)),
        }
    }

    /// `√x`, folded when `x` is a constant.
    pub fn sqrt(&mut self, x: Id) -> Id {
        match self.as_const(x) {
            Some(a) => self.constant(a.sqrt()),
            None => self.intern(Node::Sqrt(x)),
        }
    }

    /// `Σ aᵢ·bᵢ`, the dot product of two expression vectors.
    pub fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        let terms: Vec<(Id, f64)> = a
            .iter()
            .zip(b)
            .map(|(&x, &y)| (self.mul(x, y), 1.0))
            .collect();
        self.sum(0.0, &terms)
    }
}

#[cfg(test)]
mod tests;
