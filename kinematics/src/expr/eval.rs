//! Direct evaluation of graph nodes, for tests and for checking the back ends.

use super::{Graph, Id, Node, Var, val};

impl Graph {
    /// Evaluate the nodes `outputs` at the joint values `q` by walking the graph.
    ///
    /// This is the slow reference evaluator; the fast ones are the generated code and the tape.
    pub fn eval(&self, outputs: &[Id], q: &[f64]) -> Vec<f64> {
        let mut memo: Vec<Option<f64>> = vec![None; self.len()];
        outputs
            .iter()
            .map(|&id| self.eval_node(id, q, &mut memo))
            .collect()
    }

    fn eval_node(&self, id: Id, q: &[f64], memo: &mut [Option<f64>]) -> f64 {
        if let Some(v) = memo[id.index()] {
            return v;
        }
        let v = match self.node(id) {
            Node::Const(b) => val(*b),
            Node::Var(Var::Q(j)) => q[*j as usize],
            Node::Var(Var::Sin(j)) => q[*j as usize].sin(),
            Node::Var(Var::Cos(j)) => q[*j as usize].cos(),
            Node::Sum { constant, terms } => terms.iter().fold(val(*constant), |acc, &(t, c)| {
                acc + val(c) * self.eval_node(t, q, memo)
            }),
            Node::Product(factors) => factors
                .iter()
                .fold(1.0, |acc, &(f, e)| acc * self.eval_node(f, q, memo).powi(e)),
            Node::Atan2(y, x) => {
                let (y, x) = (*y, *x);
                self.eval_node(y, q, memo).atan2(self.eval_node(x, q, memo))
            }
            Node::Sqrt(x) => self.eval_node(*x, q, memo).sqrt(),
        };
        memo[id.index()] = Some(v);
        v
    }
}
