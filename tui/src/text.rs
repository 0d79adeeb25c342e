//! Plain-text rendering of numbers, vectors and matrices for terminals and logs.

use std::fmt::Write as _;

/// A number in a fixed-width column: 6 decimals, right-aligned in 11 characters.
pub fn num(v: f64) -> String {
    // Print -0 as 0: a sign on a zero only distracts in a table.
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v:>11.6}")
}

/// The numbers of `values` side by side.
pub fn row(values: &[f64]) -> String {
    values.iter().map(|&v| num(v)).collect::<Vec<_>>().join(" ")
}

/// A labelled matrix: a title line, a header of column names, then one line per row with its
/// label. Columns are 11 characters wide, or as wide as their name.
pub fn matrix(title: &str, columns: &[String], labels: &[String], rows: &[Vec<f64>]) -> String {
    let width = labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0)
        .max(2);
    let widths: Vec<usize> = columns.iter().map(|c| c.chars().count().max(11)).collect();
    let mut out = format!("{title}\n");
    let header: Vec<String> = columns
        .iter()
        .zip(&widths)
        .map(|(c, &w)| format!("{c:>w$}"))
        .collect();
    let _ = writeln!(out, "  {:width$} {}", "", header.join(" "));
    for (label, values) in labels.iter().zip(rows) {
        let cells: Vec<String> = values
            .iter()
            .zip(&widths)
            .map(|(&v, &w)| format!("{:>w$}", num(v)))
            .collect();
        let _ = writeln!(out, "  {label:width$} {}", cells.join(" "));
    }
    out
}

/// A limit or parameter, short: at most 4 decimals, trailing zeros dropped (6.2832, -2.2, 50).
pub fn short(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// A quantity that may be tiny (a singular value): fixed 6 decimals from 1e-3 on, else
/// scientific with 3 decimals; 0 stays 0.
pub fn general(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        format!("{v:.6}")
    } else {
        format!("{v:.3e}")
    }
}

/// Names of the task coordinates: x, y, z, then roll, pitch, yaw for a pose task.
pub fn task_labels(m: usize) -> Vec<String> {
    ["x", "y", "z", "roll", "pitch", "yaw"]
        .iter()
        .take(m)
        .map(|s| (*s).to_string())
        .collect()
}

/// Row names of the geometric Jacobian: linear then angular velocity.
pub fn twist_labels() -> Vec<String> {
    ["vx", "vy", "vz", "wx", "wy", "wz"]
        .iter()
        .map(|s| (*s).to_string())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_line_up() {
        assert_eq!(num(1.5), "   1.500000");
        assert_eq!(num(-0.0), "   0.000000");
        assert_eq!(row(&[1.0, -2.0]), "   1.000000   -2.000000");
        let m = matrix(
            "J",
            &["a".into(), "b".into()],
            &["x".into()],
            &[vec![1.0, 2.0]],
        );
        assert_eq!(
            m,
            "J\n               a           b\n  x     1.000000    2.000000\n"
        );
    }
}
