//! Joint names short enough for a table column, told apart: a robot's own names where they
//! fit, else shortened the way an engineer would write them.
//!
//! Method, for names longer than the column ([`short`]):
//! 1. a part every name shares at its end or start, cut at `_` (the UR5's `_joint`), is left
//!    out, where every name keeps something;
//! 2. a name still too long keeps its last word and the first letters of the others, as many
//!    as fit (`shoulder_lift` → `sh_lift`);
//! 3. if the names are still too long or two are alike, each is the start of its name with its
//!    number in the chain after it (`wris1`, `wris2`), all numbers written with as many digits.

/// The width joint names are shortened to in the session's columns, margins and legends.
pub const JOINT_NAME_WIDTH: usize = 7;

/// The names of `names` in at most `width` characters each, no two alike (see the
/// [module documentation](self)); the names as they are when they all fit.
pub fn short<S: AsRef<str>>(names: &[S], width: usize) -> Vec<String> {
    let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
    let fits = |v: &[String]| v.iter().all(|n| n.chars().count() <= width) && distinct(v);
    let given: Vec<String> = names.iter().map(|n| (*n).to_string()).collect();
    if fits(&given) {
        return given;
    }
    let stripped = without_shared_ends(&names);
    let abbreviated: Vec<String> = stripped.iter().map(|n| abbreviate(n, width)).collect();
    if fits(&abbreviated) {
        return abbreviated;
    }
    let digits = names.len().to_string().len();
    let head = width.saturating_sub(digits).max(1);
    names
        .iter()
        .enumerate()
        .map(|(j, n)| {
            let start: String = n.chars().take(head).collect();
            format!("{start}{:0digits$}", j + 1)
        })
        .collect()
}

/// Whether no two of `names` are alike.
fn distinct(names: &[String]) -> bool {
    names
        .iter()
        .enumerate()
        .all(|(i, a)| names[..i].iter().all(|b| b != a))
}

/// `names` without the part all of them share at the end (from a `_`) and at the start (up to
/// a `_`), where every name keeps something.
fn without_shared_ends<'a>(names: &[&'a str]) -> Vec<&'a str> {
    let Some(first) = names.first() else {
        return Vec::new();
    };
    let suffix = first
        .match_indices('_')
        .map(|(i, _)| &first[i..])
        .find(|s| names.iter().all(|n| n.ends_with(s) && n.len() > s.len()))
        .unwrap_or("");
    let prefix = first
        .match_indices('_')
        .map(|(i, _)| &first[..=i])
        .rev()
        .find(|p| {
            names
                .iter()
                .all(|n| n.starts_with(p) && n.len() > p.len() + suffix.len())
        })
        .unwrap_or("");
    names
        .iter()
        .map(|n| &n[prefix.len()..n.len() - suffix.len()])
        .collect()
}

/// `name` in at most `width` characters: as it is, or its last `_` word after the first
/// letters of the others, as many letters as fit (cut to `width` when even one does not).
fn abbreviate(name: &str, width: usize) -> String {
    if name.chars().count() <= width {
        return name.to_string();
    }
    let words: Vec<&str> = name.split('_').collect();
    if let Some((last, rest)) = words.split_last()
        && !rest.is_empty()
    {
        let longest = rest.iter().map(|w| w.chars().count()).max().unwrap_or(0);
        for k in (1..=longest).rev() {
            let mut parts: Vec<String> = rest.iter().map(|w| w.chars().take(k).collect()).collect();
            parts.push((*last).to_string());
            let candidate = parts.join("_");
            if candidate.chars().count() <= width {
                return candidate;
            }
        }
    }
    name.chars().take(width).collect()
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn names_that_fit_are_kept() {
        assert_eq!(short(&["q1", "q2", "q3"], 7), ["q1", "q2", "q3"]);
    }

    #[test]
    fn the_ur5_joints_are_shortened_apart() {
        let ur5 = [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint",
        ];
        assert_eq!(
            short(&ur5, 7),
            [
                "sho_pan", "sh_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"
            ]
        );
        assert_eq!(
            short(&ur5, 13),
            [
                "shoulder_pan",
                "shoulder_lift",
                "elbow",
                "wrist_1",
                "wrist_2",
                "wrist_3"
            ]
        );
    }

    #[test]
    fn names_alike_after_shortening_get_their_numbers() {
        let names = ["left_arm_joint_a", "left_arm_joint_b", "left_arm_joint_c"];
        // The shared start goes: a, b, c.
        assert_eq!(short(&names, 4), ["a", "b", "c"]);
        let alike = ["verylongname_x", "verylongname_y"];
        assert_eq!(short(&alike, 4), ["x", "y"]);
        let same = ["abcdefgh", "abcdefgi"];
        assert_eq!(short(&same, 4), ["abc1", "abc2"]);
    }
}
