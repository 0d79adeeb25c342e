//! Contractions of the kinematic derivative tensors with joint-space vectors.
//!
//! The tensors are stored by their unique entries (`j ≤ k`, `j ≤ k ≤ l`, see
//! [`TaskDerivatives`]); the forms below sum over the full symmetric tensors by weighting each
//! unique entry with its multiplicity, walking a coordinate's entries in their storage order
//! (looking each entry's index up anew made sampling an IK trajectory 5–23 % slower, most for
//! six joints; `benches/plan.rs`, same results bit for bit).

use crate::TaskDerivatives;

/// `H(a, b)ᵢ = Σⱼₖ Hᵢⱼₖ aⱼ bₖ` over the full symmetric second-derivative tensor.
pub(crate) fn hessian_form(d: &TaskDerivatives, i: usize, a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    // The loops visit the unique entries in their storage order.
    let mut h = d.hessian_row(i).iter();
    let mut next = || h.next().copied().unwrap_or(0.0);
    let mut sum = 0.0;
    for j in 0..n {
        sum += next() * a[j] * b[j];
        for k in j + 1..n {
            sum += next() * (a[j] * b[k] + a[k] * b[j]);
        }
    }
    sum
}

/// `T(a, a, a)ᵢ = Σⱼₖₗ Tᵢⱼₖₗ aⱼ aₖ aₗ` over the full symmetric third-derivative tensor (each
/// unique entry `j ≤ k ≤ l` counted 1, 3 or 6 times).
pub(crate) fn third_form(d: &TaskDerivatives, i: usize, a: &[f64]) -> f64 {
    let n = a.len();
    // The loops visit the unique entries in their storage (lexicographic) order.
    let mut t = d.third_row(i).iter();
    let mut sum = 0.0;
    for j in 0..n {
        for k in j..n {
            for l in k..n {
                let mult = if j == l {
                    1.0
                } else if j == k || k == l {
                    3.0
                } else {
                    6.0
                };
                sum += mult * t.next().copied().unwrap_or(0.0) * a[j] * a[k] * a[l];
            }
        }
    }
    sum
}
