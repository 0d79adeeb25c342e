//! The multi-criteria analysis of Appendix G: the worked example (Table G.4, (G.4), (G.7),
//! (G.11)), Table 6.7 from Tables 6.5-6.6, and the weight files.

use std::path::Path;

use trajgen_dynamics::mca::{Alternative, McaError, WeightSet, analyse, pluses, standardise};

fn alt(name: &str, quantitative: &[f64], qualitative: &[&str]) -> Alternative {
    Alternative {
        name: name.into(),
        quantitative: quantitative.to_vec(),
        qualitative: qualitative.iter().map(|q| pluses(q).unwrap_or(0)).collect(),
    }
}

#[test]
fn appendix_g_example_reproduces_exactly() {
    // Table G.4 with the weights of Table G.2 (8, 10, 10; 3, 5, 5).
    let weights = WeightSet::builtin("path").unwrap_or_else(|e| panic!("{e}"));
    let alternatives = [
        alt("Algorithm 1", &[1.5, 0.01, 0.005], &["+++", "+++", "++++"]),
        alt("Algorithm 2", &[2.0, 0.005, 0.001], &["++++", "+++", "+++"]),
    ];
    let out = analyse(&weights, &alternatives).unwrap_or_else(|e| panic!("{e}"));
    // Table G.5.
    assert_eq!(
        out.standardised,
        vec![vec![1.0, 0.0], vec![0.0, 1.0], vec![0.0, 1.0]]
    );
    assert_eq!(out.quantitative[0][1], -12.0); // (G.4)
    assert_eq!(out.qualitative[0][1], 2.0); // (G.7)
    assert_eq!(out.overall[0][1], -7.5); // (G.11): 28 (-12/24) + 13 (2/4)
    assert_eq!(out.overall[1][0], 7.5);
    assert_eq!(out.ranks, vec![2, 1]);
}

/// Table 6.5 (pick and place simulation) and Table 6.6, with the weights of Table G.1, path
/// following and settling one criterion per axis (absolute settling errors).
fn table_6_5() -> (WeightSet, Vec<Alternative>) {
    let weights = WeightSet::builtin("pick-and-place")
        .unwrap_or_else(|e| panic!("{e}"))
        .per_axis("path_accuracy", 3)
        .per_axis("settling", 3);
    let alternatives = vec![
        alt(
            "LSwB",
            &[5.8325, 2.8193, 1.7661, 3.005, 0.0712, 0.3636, 1.1864],
            &["+++", "+++", "++++"],
        ),
        alt(
            "quintic",
            &[6.0750, 2.5139, 1.6710, 2.8094, 0.0791, 0.4096, 1.3385],
            &["++++", "+++", "++++"],
        ),
        alt(
            "industrial",
            &[4.0315, 2.9167, 2.3662, 3.4479, 0.0533, 0.2612, 0.8537],
            &["+++", "++", "+++"],
        ),
    ];
    (weights, alternatives)
}

/// Table 6.7 does not reproduce (docs/eval.md shows the computation): the formulas give
/// m(LSwB, quintic) = +1.2216, the thesis -2.0388 — LSwB, faster and settling better on every
/// axis, dominates the quintic here; the industrial algorithm is best in both.
#[test]
fn table_6_7_from_tables_6_5_and_6_6() {
    let (weights, alternatives) = table_6_5();
    assert_eq!(weights.quantitative_total(), 34.0);
    let out = analyse(&weights, &alternatives).unwrap_or_else(|e| panic!("{e}"));
    let m = &out.overall;
    let round = |x: f64| (x * 1e4).round() / 1e4;
    // Qualitative: a(LSwB, quintic) = -3, a(LSwB, ind) = 10, a(quintic, ind) = 13; sum |a| = 52.
    assert_eq!(out.qualitative[0][1], -3.0);
    assert_eq!(out.qualitative[0][2], 10.0);
    assert_eq!(out.qualitative[1][2], 13.0);
    assert_eq!(round(out.quantitative[0][1]), 6.4947);
    assert_eq!(round(out.quantitative[0][2]), -21.5053);
    assert_eq!(round(out.quantitative[1][2]), -28.0);
    assert_eq!(
        [round(m[0][1]), round(m[0][2]), round(m[1][2])],
        [1.2216, -4.0284, -5.25]
    );
    // The thesis: -2.0388, -6, -3.9612. Its sign of m(LSwB, quintic) is the opposite.
    assert!(m[0][1] > 0.0);
    assert_eq!(out.ranks, vec![2, 3, 1]);
    for (i, row) in m.iter().enumerate() {
        for (j, mij) in row.iter().enumerate() {
            assert_eq!(*mij, -m[j][i], "antisymmetric");
        }
    }
}

#[test]
fn standardisation_handles_ties_and_direction() {
    assert_eq!(standardise(&[3.0, 1.0, 2.0]), vec![0.0, 1.0, 0.5]);
    assert_eq!(standardise(&[2.0, 2.0]), vec![0.0, 0.0]);
}

#[test]
fn builtin_sets_follow_tables_g1_to_g3() {
    let w = |name: &str| {
        let s = WeightSet::builtin(name).unwrap_or_else(|e| panic!("{e}"));
        let q: Vec<f64> = s
            .quantitative
            .iter()
            .chain(&s.qualitative)
            .map(|c| c.weight)
            .collect();
        q
    };
    assert_eq!(w("pick-and-place"), [10.0, 1.0, 7.0, 3.0, 5.0, 5.0]);
    assert_eq!(w("path"), [8.0, 10.0, 10.0, 3.0, 5.0, 5.0]);
    assert_eq!(w("line"), [1.0; 6]);
    assert_eq!(
        WeightSet::builtin("fast").err().map(|e| e.to_string()),
        Some(
            "unknown weight set \"fast\" (built in: pick-and-place, path, line; or a TOML file)"
                .into()
        )
    );
}

#[test]
fn weight_files_are_read_in_order_with_clear_errors() {
    let path = Path::new("w.toml");
    let text = "name = \"mine\"\n[quantitative]\nsettling = 2\nmotion_time = 1.5\n[qualitative]\nusability = 4\n";
    let s = WeightSet::from_toml(text, path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name, "mine");
    let names: Vec<&str> = s.quantitative.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["settling", "motion_time"]);
    assert_eq!(s.quantitative[1].weight, 1.5);
    assert_eq!(s.qualitative_total(), 4.0);
    let err = |t: &str| {
        WeightSet::from_toml(t, path)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    let negative = err("[quantitative]\nmotion_time = -1\n");
    assert!(
        negative.starts_with("w.toml:2: `quantitative.motion_time`:"),
        "{negative}"
    );
    assert!(err("[quantitative]\nmotion_time = \"high\"\n").starts_with("w.toml:2:"));
    assert!(err("colour = 1\n").contains("unknown field `colour`"));
    assert!(err("name = \"x\"\n").contains("no criteria"));
    // Scores that do not fit the set.
    let short = analyse(&s, &[alt("a", &[1.0], &["+"])]);
    assert!(matches!(short, Err(McaError::Data(ref m)) if m.contains("has 1 quantitative")));
    let nan = analyse(&s, &[alt("a", &[1.0, f64::NAN], &["+"])]);
    assert!(matches!(nan, Err(McaError::Data(ref m)) if m.contains("motion_time = NaN")));
    assert!(pluses("++x").is_err() && pluses("").is_err() && pluses("++++++").is_err());
}

/// Table 6.6's smoothness and constraint scores from the facts Sec. 6.3.1 gives: LSwB and the
/// industrial algorithm second-order continuous, the quintic fourth-order; all three handle the
/// limits of one domain; only the industrial algorithm cannot guarantee its path in advance.
#[test]
fn qualitative_scores_from_measured_facts_match_table_6_6() {
    use trajgen_dynamics::mca::{constraint_score, smoothness_score};
    assert_eq!(
        [
            smoothness_score(2),
            smoothness_score(4),
            smoothness_score(2)
        ],
        [
            pluses("+++").unwrap_or(0),
            pluses("++++").unwrap_or(0),
            pluses("+++").unwrap_or(0)
        ]
    );
    assert_eq!(
        [
            constraint_score(1, true),
            constraint_score(1, true),
            constraint_score(1, false)
        ],
        [3, 3, 2]
    );
    assert_eq!(constraint_score(2, true), 5);
    assert_eq!(constraint_score(0, false), 1);
    let scale: Vec<u8> = (0..8).map(smoothness_score).collect();
    assert!(scale.windows(2).all(|w| w[0] <= w[1]) && scale[0] == 1 && scale[7] == 5);
}
