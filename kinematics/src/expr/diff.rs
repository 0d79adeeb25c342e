//! Exact differentiation of graph nodes with respect to a joint variable.

use super::{Graph, Id, Node, Var, val};

impl Graph {
    /// ∂(id)/∂qⱼ, exact and memoised.
    pub fn diff(&mut self, id: Id, joint: u32) -> Id {
        if self.deps(id) & (1u64 << joint) == 0 {
            return self.constant(0.0);
        }
        if let Some(&d) = self.derivatives.get(&(id, joint)) {
            return d;
        }
        let d = match self.node(id).clone() {
            Node::Const(_) => self.constant(0.0),
            Node::Var(Var::Q(_)) => self.constant(1.0),
            Node::Var(Var::Sin(j)) => self.var(Var::Cos(j)),
            Node::Var(Var::Cos(j)) => {
                let s = self.var(Var::Sin(j));
                self.scale(s, -1.0)
            }
            Node::Sum { terms, .. } => {
                let parts: Vec<(Id, f64)> = terms
                    .iter()
                    .map(|&(t, c)| (self.diff(t, joint), val(c)))
                    .collect();
                self.sum(0.0, &parts)
            }
            Node::Product(factors) => {
                // Σₖ eₖ·fₖ^(eₖ-1)·∂fₖ·Π_{l≠k} f_l^e_l
                let mut parts = Vec::new();
                for (k, &(f, e)) in factors.iter().enumerate() {
                    if self.deps(f) & (1u64 << joint) == 0 {
                        continue;
                    }
                    let df = self.diff(f, joint);
                    let mut rest: Vec<(Id, i32)> = factors.to_vec();
                    rest[k].1 = e - 1;
                    rest.push((df, 1));
                    let term = self.product(&rest);
                    parts.push((term, f64::from(e)));
                }
                self.sum(0.0, &parts)
            }
            Node::Atan2(y, x) => {
                // ∂atan2(y, x) = (x·∂y − y·∂x) / (x² + y²)
                let dy = self.diff(y, joint);
                let dx = self.diff(x, joint);
                let xdy = self.mul(x, dy);
                let ydx = self.mul(y, dx);
                let num = self.sub(xdy, ydx);
                let x2 = self.pow(x, 2);
                let y2 = self.pow(y, 2);
                let den = self.add(x2, y2);
                self.product(&[(num, 1), (den, -1)])
            }
            Node::Sqrt(x) => {
                // ∂√x = ∂x / (2√x)
                let dx = self.diff(x, joint);
                let prod = self.product(&[(dx, 1), (id, -1)]);
                self.scale(prod, 0.5)
            }
        };
        self.derivatives.insert((id, joint), d);
        d
    }
}
