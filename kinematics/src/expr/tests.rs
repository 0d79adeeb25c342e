use super::*;

fn q(g: &mut Graph, j: u32) -> (Id, Id) {
    (g.var(Var::Sin(j)), g.var(Var::Cos(j)))
}

#[test]
fn interning_shares_equal_expressions() {
    let mut g = Graph::new();
    let (s, c) = q(&mut g, 0);
    let a = g.mul(s, c);
    let b = g.mul(c, s);
    assert_eq!(a, b);
    let x = g.add(a, s);
    let y = g.add(s, b);
    assert_eq!(x, y);
}

#[test]
fn like_terms_and_identities_simplify() {
    let mut g = Graph::new();
    let (s, c) = q(&mut g, 0);
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    assert_eq!(g.add(s, zero), s);
    assert_eq!(g.mul(s, one), s);
    assert_eq!(g.mul(s, zero), zero);
    let two_s = g.add(s, s);
    assert_eq!(
        g.node(two_s),
        &Node::Sum {
            constant: 0,
            terms: vec![(s, 2.0f64.to_bits())].into()
        }
    );
    assert_eq!(g.sub(two_s, two_s), zero);
    let ss = g.mul(s, s);
    let cc = g.mul(c, c);
    assert_eq!(g.add(ss, cc), one, "sin² + cos² = 1");
    let (s1, _) = q(&mut g, 1);
    let a = g.product(&[(s, 2), (s1, 1)]);
    let b = g.product(&[(c, 2), (s1, 1)]);
    let a3 = g.scale(a, 3.0);
    let b3 = g.scale(b, 3.0);
    let sum = g.add(a3, b3);
    let s1x3 = g.scale(s1, 3.0);
    assert_eq!(sum, s1x3, "3 sin²q₀ sin q₁ + 3 cos²q₀ sin q₁ = 3 sin q₁");
    let sq = g.pow(s, 2);
    assert_eq!(g.mul(s, s), sq);
    let inv = g.pow(s, -1);
    assert_eq!(g.mul(s, inv), one);
}

#[test]
fn derivatives_match_finite_differences() {
    let mut g = Graph::new();
    let (s0, c0) = q(&mut g, 0);
    let (s1, c1) = q(&mut g, 1);
    let q2 = g.var(Var::Q(2));
    // f = atan2(s0·c1 + q2, c0 + 2) + √(s1² + 3) · q2³
    let a = g.mul(s0, c1);
    let y = g.add(a, q2);
    let x = g.sum(2.0, &[(c0, 1.0)]);
    let at = g.atan2(y, x);
    let s1s = g.pow(s1, 2);
    let r = g.sum(3.0, &[(s1s, 1.0)]);
    let root = g.sqrt(r);
    let q23 = g.pow(q2, 3);
    let tail = g.mul(root, q23);
    let f = g.add(at, tail);
    let qv = [0.3, -0.7, 0.45];
    for j in 0..3u32 {
        let d = g.diff(f, j);
        let h = 1e-6;
        let mut qp = qv;
        qp[j as usize] += h;
        let mut qm = qv;
        qm[j as usize] -= h;
        let fd = (g.eval(&[f], &qp)[0] - g.eval(&[f], &qm)[0]) / (2.0 * h);
        let exact = g.eval(&[d], &qv)[0];
        assert!((fd - exact).abs() < 1e-8, "joint {j}: {fd} vs {exact}");
        for k in 0..3u32 {
            let dd = g.diff(d, k);
            let fdd = (g.eval(&[d], &{
                let mut p = qv;
                p[k as usize] += h;
                p
            })[0]
                - g.eval(&[d], &{
                    let mut p = qv;
                    p[k as usize] -= h;
                    p
                })[0])
                / (2.0 * h);
            let exact = g.eval(&[dd], &qv)[0];
            assert!(
                (fdd - exact).abs() < 1e-7,
                "joints {j},{k}: {fdd} vs {exact}"
            );
        }
    }
    let _ = c1;
}
