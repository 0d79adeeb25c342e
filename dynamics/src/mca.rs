//! The multi-criteria analysis of thesis Appendix G (after [TDO, 2004]): which of several
//! alternatives (planners) dominates, on weighted quantitative and qualitative criteria.
//!
//! Method, for `c` alternatives:
//! 1. Standardise each quantitative criterion over the alternatives (G.1),
//!    `e_i = (n_i − n_lowest) / (n_highest − n_lowest)`, and turn it so that the best (lowest:
//!    every criterion of Table 6.1 is better when smaller) scores 1 (G.2), `e_new,i = 1 − e_i`
//!    ([`standardise`]). A criterion on which all alternatives score the same gives every one
//!    0 (it cannot tell them apart; the thesis leaves 0/0 undefined).
//! 2. Quantitative dominance of `i` over `j` (G.3): `d_ij = Σ_k w_k (e_ki − e_kj)`.
//! 3. Qualitative dominance (G.5)–(G.6): `a_ij = Σ_k w_k sign(n_ki − n_kj)` on the five-point
//!    scores (the number of `+`).
//! 4. Overall dominance (G.8)–(G.10): `m_ij = w_qt D_ij + w_qw A_ij` with `w_qt`, `w_qw` the sums
//!    of the quantitative and qualitative weights, `D_ij = d_ij / Σ_i Σ_j |d_ij|` and
//!    `A_ij = a_ij / Σ_i Σ_j |a_ij|` (all ordered pairs; a zero sum gives zeros).
//! 5. Rank by the overall score `Σ_j m_ij` (highest first; equal scores share a rank). A
//!    negative `m_ij` means `j` performs better than `i` (thesis Sec. 6.3.1).
//!
//! The weight sets of Tables G.1–G.3 are built in ([`WeightSet::builtin`]); others are read from
//! TOML ([`WeightSet::from_toml`]).

use std::path::Path;

use trajgen_kinematics::description::toml_read::{Document, ReadError};

/// One weighted criterion.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// Name (e.g. `motion_time`).
    pub name: String,
    /// Weighing factor, ≥ 0.
    pub weight: f64,
}

/// The weighted criteria of an evaluation matrix (thesis Table 6.1 with the weights of App. G).
#[derive(Debug, Clone, PartialEq)]
pub struct WeightSet {
    /// Name of the set.
    pub name: String,
    /// Quantitative criteria, each better when smaller (G.2).
    pub quantitative: Vec<Criterion>,
    /// Qualitative criteria, five-point scales (more `+` is better).
    pub qualitative: Vec<Criterion>,
}

/// Names of the quantitative criteria of Table 6.1, in the order of the built-in sets.
pub const QUANTITATIVE: [&str; 3] = ["motion_time", "path_accuracy", "settling"];
/// Names of the qualitative criteria of Table 6.1, in the order of the built-in sets.
pub const QUALITATIVE: [&str; 3] = ["smoothness", "constraint_handling", "usability"];
/// Names of the built-in weight sets.
pub const BUILTIN: [&str; 3] = ["pick-and-place", "path", "line"];

/// Errors of the analysis and of weight files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum McaError {
    /// A weight file problem, with file, line and key.
    #[error("{file}{line}: {message}", line = line.map_or(String::new(), |l| format!(":{l}")))]
    Weights {
        /// The file.
        file: String,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// An unknown built-in weight set name.
    #[error("unknown weight set \"{0}\" (built in: pick-and-place, path, line; or a TOML file)")]
    UnknownSet(String),
    /// Alternatives that do not fit the weight set.
    #[error("{0}")]
    Data(String),
}

fn set(name: &str, quantitative: [f64; 3], qualitative: [f64; 3]) -> WeightSet {
    let criteria = |names: [&str; 3], w: [f64; 3]| {
        names
            .iter()
            .zip(w)
            .map(|(n, weight)| Criterion {
                name: n.to_string(),
                weight,
            })
            .collect()
    };
    WeightSet {
        name: name.to_string(),
        quantitative: criteria(QUANTITATIVE, quantitative),
        qualitative: criteria(QUALITATIVE, qualitative),
    }
}

impl WeightSet {
    /// A built-in set: `pick-and-place` (Table G.1: 10, 1, 7; 3, 5, 5), `path` (Table G.2:
    /// 8, 10, 10; 3, 5, 5) or `line` (Table G.3: all 1), criteria in the order of
    /// [`QUANTITATIVE`] and [`QUALITATIVE`].
    ///
    /// # Errors
    /// [`McaError::UnknownSet`] for another name.
    pub fn builtin(name: &str) -> Result<WeightSet, McaError> {
        match name {
            "pick-and-place" => Ok(set(name, [10.0, 1.0, 7.0], [3.0, 5.0, 5.0])),
            "path" => Ok(set(name, [8.0, 10.0, 10.0], [3.0, 5.0, 5.0])),
            "line" => Ok(set(name, [1.0; 3], [1.0; 3])),
            other => Err(McaError::UnknownSet(other.to_string())),
        }
    }

    /// The same set with quantitative criterion `name` split into `axes` criteria
    /// `name[1]`, …, `name[axes]` of the same weight (one per joint, as Table 6.5 reports path
    /// following and settling per axis). Other criteria are kept; an absent name changes nothing.
    pub fn per_axis(&self, name: &str, axes: usize) -> WeightSet {
        let mut out = self.clone();
        out.quantitative = self
            .quantitative
            .iter()
            .flat_map(|c| {
                if c.name == name {
                    (1..=axes)
                        .map(|a| Criterion {
                            name: format!("{}[{a}]", c.name),
                            weight: c.weight,
                        })
                        .collect()
                } else {
                    vec![c.clone()]
                }
            })
            .collect();
        out
    }

    /// Read a weight file: `name = "..."` (optional), `[quantitative]` and `[qualitative]`
    /// tables mapping criterion names to non-negative weights, in document order:
    ///
    /// ```toml
    /// name = "throughput first"
    /// [quantitative]
    /// motion_time = 10
    /// path_accuracy = 1
    /// settling = 7
    /// [qualitative]
    /// smoothness = 3
    /// constraint_handling = 5
    /// usability = 5
    /// ```
    ///
    /// # Errors
    /// [`McaError::Weights`] with the line and key of a malformed, unknown, negative or
    /// non-finite value, or a set without criteria.
    pub fn from_toml(text: &str, path: &Path) -> Result<WeightSet, McaError> {
        let file = path.display().to_string();
        let err = |doc: Option<&Document>, e: ReadError| McaError::Weights {
            file: file.clone(),
            line: e.span.as_ref().and_then(|s| doc.map(|d| d.line(s.start))),
            message: format!("`{}`: {}", e.key, e.message),
        };
        let doc = Document::parse(text).map_err(|e| err(None, e))?;
        let read = || -> Result<WeightSet, ReadError> {
            let root = doc.root();
            root.deny_unknown(&["name", "quantitative", "qualitative"])?;
            let name = match root.get("name") {
                Some(v) => v.str()?.to_string(),
                None => path
                    .file_stem()
                    .map_or_else(|| "weights".into(), |s| s.to_string_lossy().into_owned()),
            };
            let table = |key: &str| -> Result<Vec<Criterion>, ReadError> {
                let Some(v) = root.get(key) else {
                    return Ok(Vec::new());
                };
                let t = v.table()?;
                t.entries()
                    .into_iter()
                    .map(|(name, v)| {
                        let weight = v.f64()?;
                        if !(weight.is_finite() && weight >= 0.0) {
                            return Err(v.type_error("a non-negative weight"));
                        }
                        Ok(Criterion {
                            name: name.to_string(),
                            weight,
                        })
                    })
                    .collect()
            };
            let set = WeightSet {
                name,
                quantitative: table("quantitative")?,
                qualitative: table("qualitative")?,
            };
            if set.quantitative.is_empty() && set.qualitative.is_empty() {
                return Err(root.missing(
                    "quantitative",
                    "the weight set has no criteria: give [quantitative] and/or [qualitative]",
                ));
            }
            Ok(set)
        };
        read().map_err(|e| err(Some(&doc), e))
    }

    /// Sum of the quantitative weights, `w_qt` of (G.8).
    pub fn quantitative_total(&self) -> f64 {
        self.quantitative.iter().map(|c| c.weight).sum()
    }

    /// Sum of the qualitative weights, `w_qw` of (G.8).
    pub fn qualitative_total(&self) -> f64 {
        self.qualitative.iter().map(|c| c.weight).sum()
    }
}

/// One alternative's scores, in the order of the weight set's criteria.
#[derive(Debug, Clone, PartialEq)]
pub struct Alternative {
    /// Name (e.g. `LSwB`).
    pub name: String,
    /// Quantitative scores (smaller is better).
    pub quantitative: Vec<f64>,
    /// Qualitative scores: the number of `+` on the five-point scale, 1–5.
    pub qualitative: Vec<u8>,
}

/// The number of `+` of a five-point score written `"+++"`.
///
/// # Errors
/// [`McaError::Data`] unless `text` is one to five `+`.
pub fn pluses(text: &str) -> Result<u8, McaError> {
    let t = text.trim();
    if (1..=5).contains(&t.len()) && t.chars().all(|c| c == '+') {
        Ok(t.len() as u8)
    } else {
        Err(McaError::Data(format!(
            "qualitative score \"{text}\": expected one to five '+'"
        )))
    }
}

/// The joint acceleration smoothness score (five-point scale, Sec. 6.2) from the profile's
/// order of continuity: the highest derivative of the position that is continuous (1: the
/// velocity is, the acceleration jumps; 2: the acceleration is continuous; ...). Thesis Sec.
/// 6.3.1 and Table 6.6: "the higher the order of the profile, the higher the score", LSwB and
/// the industrial algorithm (second-order continuous) `+++`, the quintic (up to fourth-order
/// continuous) `++++`. Orders in between take the higher score, and five `+` are left for
/// profiles continuous beyond the fourth derivative (the thesis gives none).
pub fn smoothness_score(continuous_derivatives: u32) -> u8 {
    match continuous_derivatives {
        0 => 1,
        1 => 2,
        2 => 3,
        3 | 4 => 4,
        _ => 5,
    }
}

/// The constraint handling score (five-point scale, Sec. 6.2) from which limits the planner
/// enforces: one `+` for none, three for the limits of one domain (joint space or Cartesian
/// space), five for both (all constraints of Sec. 3.2); one less when the path between the given
/// points is not guaranteed in advance (Sec. 6.3.1: the industrial algorithm, which handles one
/// domain's limits, scores `++` because it cannot guarantee that no collisions occur).
pub fn constraint_score(domains_enforced: u32, path_guaranteed: bool) -> u8 {
    let base: u8 = match domains_enforced {
        0 => 1,
        1 => 3,
        _ => 5,
    };
    if path_guaranteed || base == 1 {
        base
    } else {
        base - 1
    }
}

/// The result of an analysis (matrices indexed `[i][j]`, alternative `i` against `j`).
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Alternative names.
    pub names: Vec<String>,
    /// Standardised quantitative scores `e_ki` (G.1)–(G.2), `[criterion][alternative]`.
    pub standardised: Vec<Vec<f64>>,
    /// Quantitative dominance `d_ij` (G.3).
    pub quantitative: Vec<Vec<f64>>,
    /// Qualitative dominance `a_ij` (G.5).
    pub qualitative: Vec<Vec<f64>>,
    /// Overall dominance `m_ij` (G.8).
    pub overall: Vec<Vec<f64>>,
    /// Overall score `Σ_j m_ij` per alternative.
    pub scores: Vec<f64>,
    /// Rank per alternative, 1 = best; equal scores share a rank.
    pub ranks: Vec<usize>,
}

/// Standardised scores of one quantitative criterion, best (lowest) = 1, worst = 0: thesis
/// (G.1)–(G.2). All equal: all 0.
pub fn standardise(values: &[f64]) -> Vec<f64> {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    values
        .iter()
        .map(|&n| {
            if hi > lo {
                1.0 - (n - lo) / (hi - lo)
            } else {
                0.0
            }
        })
        .collect()
}

/// `x / Σ|x|` over the whole matrix, (G.9)–(G.10); a zero sum leaves zeros.
fn normalised(m: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let total: f64 = m.iter().flatten().map(|x| x.abs()).sum();
    m.iter()
        .map(|row| {
            row.iter()
                .map(|x| if total > 0.0 { x / total } else { 0.0 })
                .collect()
        })
        .collect()
}

/// Run the analysis of `alternatives` under `weights` (steps in the module documentation).
///
/// # Errors
/// [`McaError::Data`] if an alternative's scores do not match the criteria in number, a
/// quantitative score is not finite, or a qualitative score is outside 1–5.
pub fn analyse(weights: &WeightSet, alternatives: &[Alternative]) -> Result<Outcome, McaError> {
    for alt in alternatives {
        if alt.quantitative.len() != weights.quantitative.len()
            || alt.qualitative.len() != weights.qualitative.len()
        {
            return Err(McaError::Data(format!(
                "alternative \"{}\" has {} quantitative and {} qualitative scores; the weight set \
                 \"{}\" has {} and {} criteria",
                alt.name,
                alt.quantitative.len(),
                alt.qualitative.len(),
                weights.name,
                weights.quantitative.len(),
                weights.qualitative.len()
            )));
        }
        for (v, c) in alt.quantitative.iter().zip(&weights.quantitative) {
            if !v.is_finite() {
                return Err(McaError::Data(format!(
                    "alternative \"{}\": {} = {v} is not a finite number",
                    alt.name, c.name
                )));
            }
        }
        for (v, c) in alt.qualitative.iter().zip(&weights.qualitative) {
            if !(1..=5).contains(v) {
                return Err(McaError::Data(format!(
                    "alternative \"{}\": {} = {v} is outside the five-point scale 1-5",
                    alt.name, c.name
                )));
            }
        }
    }
    let c = alternatives.len();
    let standardised: Vec<Vec<f64>> = (0..weights.quantitative.len())
        .map(|k| {
            let column: Vec<f64> = alternatives.iter().map(|a| a.quantitative[k]).collect();
            standardise(&column)
        })
        .collect();
    let mut d = vec![vec![0.0; c]; c];
    let mut a = vec![vec![0.0; c]; c];
    for i in 0..c {
        for j in 0..c {
            // (G.3)
            d[i][j] = weights
                .quantitative
                .iter()
                .zip(&standardised)
                .map(|(w, e)| w.weight * (e[i] - e[j]))
                .sum();
            // (G.5)-(G.6)
            a[i][j] = weights
                .qualitative
                .iter()
                .enumerate()
                .map(|(k, w)| {
                    let (x, y) = (
                        alternatives[i].qualitative[k],
                        alternatives[j].qualitative[k],
                    );
                    w.weight * f64::from(x.cmp(&y) as i8)
                })
                .sum();
        }
    }
    let (dn, an) = (normalised(&d), normalised(&a));
    let (wqt, wqw) = (weights.quantitative_total(), weights.qualitative_total());
    // (G.8)
    let overall: Vec<Vec<f64>> = (0..c)
        .map(|i| (0..c).map(|j| wqt * dn[i][j] + wqw * an[i][j]).collect())
        .collect();
    let scores: Vec<f64> = overall.iter().map(|row| row.iter().sum()).collect();
    let ranks = scores
        .iter()
        .map(|s| 1 + scores.iter().filter(|t| *t > s).count())
        .collect();
    Ok(Outcome {
        names: alternatives.iter().map(|a| a.name.clone()).collect(),
        standardised,
        quantitative: d,
        qualitative: a,
        overall,
        scores,
        ranks,
    })
}
