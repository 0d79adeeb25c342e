//! Small edits of a `toml_edit` document that keep what the file's author wrote around them:
//! the decor (spaces, comments) of replaced values, the order of keys, the layout of arrays,
//! and the order of tables in the text (their document positions).

use toml_edit::{Array, ArrayOfTables, DocumentMut, Item, Table, Value};

/// The keys of the top level of a job, in the order new ones are placed.
pub(super) const ROOT_KEYS: [&str; 8] = [
    "robot",
    "tip",
    "planner",
    "space",
    "sample_rate",
    "seed",
    "start_joints",
    "hold_joints",
];

/// The keys of a `[[waypoints]]` table, in the order new ones are placed.
pub(super) const WAYPOINT_KEYS: [&str; 7] = [
    "position",
    "cylindrical",
    "joints",
    "rpy",
    "blend",
    "transition",
    "events",
];

/// The keys of `[limits.cartesian]`, in the order new ones are placed.
pub(super) const CARTESIAN_KEYS: [&str; 4] = ["velocity", "acceleration", "jerk", "norm"];

/// The keys of `[limits.joint]`, in the order new ones are placed.
pub(super) const JOINT_KEYS: [&str; 3] = ["velocity", "acceleration", "jerk"];

/// A float value, written as TOML writes an `f64` (always with a `.` or an exponent).
pub(super) fn float(v: f64) -> Value {
    Value::from(if v == 0.0 { 0.0 } else { v })
}

/// An inline array of floats, `[a, b, c]`.
pub(super) fn floats(values: &[f64]) -> Value {
    let mut array: Array = values.iter().map(|&v| float(v)).collect();
    array.fmt();
    Value::Array(array)
}

/// The number an item holds (float or integer).
pub(super) fn number_of(item: &Item) -> Option<f64> {
    match item.as_value()? {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

/// The numbers of an array item, if every element is a number.
pub(super) fn numbers_of(item: &Item) -> Option<Vec<f64>> {
    item.as_array()?
        .iter()
        .map(|v| match v {
            Value::Float(f) => Some(*f.value()),
            Value::Integer(i) => Some(*i.value() as f64),
            _ => None,
        })
        .collect()
}

/// Replace the value of `item` by `new`, keeping the old value's decor (the space before it
/// and a comment after it).
pub(super) fn replace_value(item: &mut Item, new: Value) {
    match item.as_value_mut() {
        Some(old) => {
            let decor = old.decor().clone();
            *old = new;
            *old.decor_mut() = decor;
        }
        None => *item = Item::Value(new),
    }
}

/// Set `key` of `table` to `new`: in place (keeping its decor) when it is there, else a new
/// key placed after the last present key that comes before it in `order`.
pub(super) fn set_value(table: &mut Table, key: &str, new: Value, order: &[&str]) {
    match table.get_mut(key) {
        Some(item) => replace_value(item, new),
        None => insert_ordered(table, key, Item::Value(new), order),
    }
}

/// Set `key` of `table` to the number `v`, unless it holds that number already (so "0.20"
/// stays as written when 0.2 is entered).
pub(super) fn set_number(table: &mut Table, key: &str, v: f64, order: &[&str]) {
    if table.get(key).and_then(number_of) == Some(v) {
        return;
    }
    set_value(table, key, float(v), order);
}

/// Insert `key` into `table` after the last present key that precedes it in `order` (at the
/// end of the table's values when none does or the key is not in `order`). Keys after the
/// insertion point keep their order and formatting.
pub(super) fn insert_ordered(table: &mut Table, key: &str, item: Item, order: &[&str]) {
    let anchor = order
        .iter()
        .position(|k| *k == key)
        .and_then(|p| order[..p].iter().rev().find(|k| table.contains_key(k)));
    let keys: Vec<String> = table.iter().map(|(k, _)| k.to_string()).collect();
    let after = anchor.and_then(|a| keys.iter().position(|k| k == a));
    let Some(after) = after else {
        table.insert(key, item);
        return;
    };
    let moved: Vec<_> = keys[after + 1..]
        .iter()
        .filter_map(|k| table.remove_entry(k))
        .collect();
    table.insert(key, item);
    for (k, v) in moved {
        table.insert_formatted(&k, v);
    }
}

/// Replace `old` by `new` (holding `value`) at the same place in `table`, keeping the key's
/// and the value's decor.
pub(super) fn rename_key(table: &mut Table, old: &str, new: &str, value: Value) {
    let keys: Vec<String> = table.iter().map(|(k, _)| k.to_string()).collect();
    let Some(at) = keys.iter().position(|k| k == old) else {
        table.insert(new, Item::Value(value));
        return;
    };
    let moved: Vec<_> = keys[at..]
        .iter()
        .filter_map(|k| table.remove_entry(k))
        .collect();
    for (k, mut v) in moved {
        if k.get() == old {
            replace_value(&mut v, value.clone());
            let key = toml_edit::Key::new(new).with_leaf_decor(k.leaf_decor().clone());
            table.insert_formatted(&key, v);
        } else {
            table.insert_formatted(&k, v);
        }
    }
}

/// Set element `index` of the array in `item` to `v`, keeping the element's decor (and the
/// rest of the array as written). `false` if `item` is no array or too short.
pub(super) fn set_element(item: &mut Item, index: usize, v: Value) -> bool {
    let Some(array) = item.as_array_mut() else {
        return false;
    };
    if index >= array.len() {
        return false;
    }
    array.replace(index, v);
    true
}

/// Set element `index` of the array of numbers in `item` to `v`, unless it holds `v`
/// already. `false` if `item` is no array or too short.
pub(super) fn set_number_element(item: &mut Item, index: usize, v: f64) -> bool {
    let current = item
        .as_array()
        .and_then(|a| a.get(index))
        .and_then(|e| match e {
            Value::Float(f) => Some(*f.value()),
            Value::Integer(i) => Some(*i.value() as f64),
            _ => None,
        });
    if current == Some(v) {
        return true;
    }
    set_element(item, index, float(v))
}

/// Call `f` on every table of `table`, nested ones and arrays of tables included (not on
/// `table` itself).
fn for_each_table(table: &mut Table, f: &mut dyn FnMut(&mut Table)) {
    for (_, item) in table.iter_mut() {
        match item {
            Item::Table(t) => {
                f(t);
                for_each_table(t, f);
            }
            Item::ArrayOfTables(a) => {
                for t in a.iter_mut() {
                    f(t);
                    for_each_table(t, f);
                }
            }
            _ => {}
        }
    }
}

/// Move every table at document position `from` or later one place down, to make room for a
/// new table at `from`.
pub(super) fn make_room(doc: &mut DocumentMut, from: isize) {
    for_each_table(doc.as_table_mut(), &mut |t| {
        if let Some(p) = t.position()
            && p >= from
        {
            t.set_position(Some(p + 1));
        }
    });
}

/// The position after every table of the document.
pub(super) fn end_position(doc: &mut DocumentMut) -> isize {
    let mut last = 0;
    for_each_table(doc.as_table_mut(), &mut |t| {
        if let Some(p) = t.position() {
            last = last.max(p);
        }
    });
    last + 1
}

/// The first position of the tables under the top-level `keys` (tables and arrays of
/// tables), if any.
pub(super) fn first_position(doc: &DocumentMut, keys: &[&str]) -> Option<isize> {
    let mut first: Option<isize> = None;
    let mut note = |p: Option<isize>| {
        if let Some(p) = p {
            first = Some(first.map_or(p, |f| f.min(p)));
        }
    };
    for key in keys {
        match doc.get(key) {
            Some(Item::Table(t)) => note(t.position()),
            Some(Item::ArrayOfTables(a)) => a.iter().for_each(|t| note(t.position())),
            _ => {}
        }
    }
    first
}

/// Place `table` at position `at` of the document (the tables from there on move down).
pub(super) fn place(doc: &mut DocumentMut, table: &mut Table, at: isize) {
    make_room(doc, at);
    table.set_position(Some(at));
}

/// A standard table under `[parent.name]` (`parent` a top-level key, or the top level when
/// empty); `None` if there is none. An error if it is written inline or dotted.
pub(super) fn table_mut<'d>(
    doc: &'d mut DocumentMut,
    parent: &str,
    name: &str,
) -> Result<Option<&'d mut Table>, String> {
    let dotted = if parent.is_empty() {
        name.to_string()
    } else {
        format!("{parent}.{name}")
    };
    let container = if parent.is_empty() {
        Some(doc.as_table_mut())
    } else {
        match doc.get_mut(parent) {
            None => None,
            Some(Item::Table(t)) => Some(t),
            Some(_) => return Err(inline(parent)),
        }
    };
    let Some(container) = container else {
        return Ok(None);
    };
    match container.get_mut(name) {
        None => Ok(None),
        Some(Item::Table(t)) if !t.is_dotted() => Ok(Some(t)),
        Some(_) => Err(inline(&dotted)),
    }
}

/// The message for a table the session does not edit because it is written inline.
pub(super) fn inline(key: &str) -> String {
    format!(
        "{key}: written inline or as dotted keys; the session edits [{key}] tables only (edit \
         the file by hand)"
    )
}

/// The standard table `[parent.name]`, created (at position `at`) when missing.
pub(super) fn table_or_create<'d>(
    doc: &'d mut DocumentMut,
    parent: &str,
    name: &str,
    at: isize,
) -> Result<&'d mut Table, String> {
    if table_mut(doc, parent, name)?.is_none() {
        let mut table = Table::new();
        place(doc, &mut table, at);
        let container = if parent.is_empty() {
            doc.as_table_mut()
        } else {
            if doc.get(parent).is_none() {
                let mut implicit = Table::new();
                implicit.set_implicit(true);
                implicit.set_position(Some(at));
                doc.insert(parent, Item::Table(implicit));
            }
            match doc.get_mut(parent) {
                Some(Item::Table(t)) => t,
                _ => return Err(inline(parent)),
            }
        };
        container.insert(name, Item::Table(table));
    }
    table_mut(doc, parent, name)?.ok_or_else(|| inline(name))
}

/// Remove `[parent.name]`, and `parent` too when it is left empty.
pub(super) fn remove_table(doc: &mut DocumentMut, parent: &str, name: &str) {
    if parent.is_empty() {
        doc.as_table_mut().remove(name);
        return;
    }
    let empty = match doc.get_mut(parent) {
        Some(Item::Table(t)) => {
            t.remove(name);
            t.is_empty()
        }
        _ => false,
    };
    if empty {
        doc.as_table_mut().remove(parent);
    }
}

/// Waypoints written as an inline array of inline tables (`waypoints = [{ ... }, ...]`)
/// rewritten as `[[waypoints]]` tables, in their order, after everything else in the file
/// (the values and keys as they were; comments inside the inline array are not kept). Nothing
/// happens to `[[waypoints]]` tables or a job without waypoints.
pub(super) fn waypoints_as_tables(doc: &mut DocumentMut) -> Result<(), String> {
    let inline = matches!(doc.get("waypoints"), Some(Item::Value(Value::Array(a)))
        if a.iter().all(Value::is_inline_table));
    if !inline {
        return match doc.get("waypoints") {
            None | Some(Item::ArrayOfTables(_)) => Ok(()),
            Some(_) => Err(
                "waypoints: neither [[waypoints]] tables nor an inline array of tables".to_string(),
            ),
        };
    }
    let Some(item) = doc.remove("waypoints") else {
        return Ok(());
    };
    let mut list = item
        .into_array_of_tables()
        .map_err(|_| "waypoints: cannot be written as [[waypoints]] tables".to_string())?;
    for table in list.iter_mut() {
        *table.decor_mut() = toml_edit::Decor::new("\n", "");
    }
    doc.insert("waypoints", Item::ArrayOfTables(list));
    Ok(())
}

/// The `[[waypoints]]` array of tables (an inline array is rewritten as tables first, see
/// [`waypoints_as_tables`]); `None` when the job has no waypoints.
pub(super) fn waypoints_mut(doc: &mut DocumentMut) -> Result<Option<&mut ArrayOfTables>, String> {
    waypoints_as_tables(doc)?;
    match doc.get_mut("waypoints") {
        Some(Item::ArrayOfTables(a)) => Ok(Some(a)),
        _ => Ok(None),
    }
}

/// The table of waypoint `i`.
pub(super) fn waypoint_mut(doc: &mut DocumentMut, i: usize) -> Result<&mut Table, String> {
    let Some(list) = waypoints_mut(doc)? else {
        return Err(format!(
            "waypoints[{i}]: no such waypoint (the job has none)"
        ));
    };
    let count = list.len();
    list.get_mut(i)
        .ok_or_else(|| format!("waypoints[{i}]: no such waypoint (the job has {count})"))
}

/// Insert `table` as waypoint `index` (0..=count), placed in the text where that index
/// belongs.
pub(super) fn insert_waypoint(
    doc: &mut DocumentMut,
    index: usize,
    mut table: Table,
) -> Result<(), String> {
    let at = match waypoints_mut(doc)? {
        Some(list) if !list.is_empty() => {
            let n = list.len();
            let at = if index < n {
                list.get(index).and_then(Table::position)
            } else {
                list.get(n - 1).and_then(Table::position).map(|p| p + 1)
            };
            at.unwrap_or(0)
        }
        _ => first_position(doc, &["path", "pcm"]).unwrap_or_else(|| end_position(doc)),
    };
    place(doc, &mut table, at);
    match waypoints_mut(doc)? {
        Some(list) => {
            let index = index.min(list.len());
            list.insert(index, table);
        }
        None => {
            let mut list = ArrayOfTables::new();
            list.push(table);
            doc.insert("waypoints", Item::ArrayOfTables(list));
        }
    }
    Ok(())
}

/// Swap waypoints `i` and `j` (both present), each taking the other's place in the text.
pub(super) fn swap_waypoints(doc: &mut DocumentMut, i: usize, j: usize) -> Result<(), String> {
    let Some(list) = waypoints_mut(doc)? else {
        return Err("waypoints: the job has none".to_string());
    };
    let (Some(a), Some(b)) = (list.get(i).cloned(), list.get(j).cloned()) else {
        return Err(format!("waypoints[{}]: no such waypoint", i.max(j)));
    };
    let (pa, pb) = (a.position(), b.position());
    let (mut a, mut b) = (a, b);
    b.set_position(pa);
    a.set_position(pb);
    list.replace(i, b);
    list.replace(j, a);
    Ok(())
}

/// Remove waypoint `i` (the whole `waypoints` key with the last one).
pub(super) fn remove_waypoint(doc: &mut DocumentMut, i: usize) -> Result<(), String> {
    let Some(list) = waypoints_mut(doc)? else {
        return Err(format!(
            "waypoints[{i}]: no such waypoint (the job has none)"
        ));
    };
    if i >= list.len() {
        return Err(format!(
            "waypoints[{i}]: no such waypoint (the job has {})",
            list.len()
        ));
    }
    list.remove(i);
    if list.is_empty() {
        doc.as_table_mut().remove("waypoints");
    }
    Ok(())
}

/// Set the top-level string `key` to `value` (in place, or placed after the keys before it).
pub(super) fn set_root_string(doc: &mut DocumentMut, key: &str, value: &str) {
    if doc.get(key).and_then(Item::as_str) == Some(value) {
        return;
    }
    set_value(doc.as_table_mut(), key, Value::from(value), &ROOT_KEYS);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str) -> DocumentMut {
        match text.parse::<DocumentMut>() {
            Ok(d) => d,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn replaced_numbers_keep_their_comments_and_arrays_their_layout() {
        let mut d = doc("a = 1.0   # one\nb = [ 1.0,  2.0 ,3.0 ]  # three\n");
        set_number(d.as_table_mut(), "a", 0.25, &[]);
        if let Some(item) = d.get_mut("b") {
            assert!(set_number_element(item, 1, -0.5));
            assert!(!set_number_element(item, 3, -0.5));
        }
        assert_eq!(
            d.to_string(),
            "a = 0.25   # one\nb = [ 1.0,  -0.5 ,3.0 ]  # three\n"
        );
    }

    #[test]
    fn new_keys_follow_their_predecessors_and_renamed_keys_stay_in_place() {
        let mut d = doc("robot = \"r\"\nplanner = \"ptp\"\nseed = 1\n");
        set_value(d.as_table_mut(), "space", Value::from("joint"), &ROOT_KEYS);
        assert_eq!(
            d.to_string(),
            "robot = \"r\"\nplanner = \"ptp\"\nspace = \"joint\"\nseed = 1\n"
        );
        let mut d = doc("[[w]]\nposition = [1.0, 2.0, 3.0] # p\nblend = 0.1\n");
        if let Some(Item::ArrayOfTables(a)) = d.get_mut("w")
            && let Some(t) = a.get_mut(0)
        {
            rename_key(t, "position", "joints", floats(&[0.5, 0.25]));
        }
        assert_eq!(
            d.to_string(),
            "[[w]]\njoints = [0.5, 0.25] # p\nblend = 0.1\n"
        );
    }

    #[test]
    fn documents_read_back_byte_for_byte_but_for_crlf_and_bom() {
        let text = "x = 'y'\n\n\n[[w]]\n\tz = 1.50e3 # q\n# end";
        assert_eq!(doc(text).to_string(), text);
        // Line ends are read as \n and a byte order mark is dropped (the document puts both
        // back for such files).
        assert_eq!(doc(&format!("\u{feff}{text}")).to_string(), text);
        let crlf = "a = 1\r\n# c\r\n\r\n[t]   # t\r\nb = [1,\r\n  2,]\r\n";
        assert_eq!(doc(crlf).to_string(), crlf.replace("\r\n", "\n"));
    }

    #[test]
    fn tables_are_placed_where_they_belong() {
        let mut d = doc("a = 1\n\n[[waypoints]]\nx = 1\n\n[[waypoints]]\nx = 2\n");
        let result = table_or_create(&mut d, "limits", "joint", 1).map(|t| {
            t.insert("jerk", Item::Value(float(5.0)));
        });
        assert!(result.is_ok());
        let mut t = Table::new();
        t.insert("x", Item::Value(Value::from(3)));
        assert!(insert_waypoint(&mut d, 1, t).is_ok());
        assert!(swap_waypoints(&mut d, 0, 2).is_ok());
        assert_eq!(
            d.to_string(),
            "a = 1\n\n[limits.joint]\njerk = 5.0\n\n[[waypoints]]\nx = 2\n\n[[waypoints]]\nx = 3\n\n\
             [[waypoints]]\nx = 1\n"
        );
        assert!(remove_waypoint(&mut d, 0).is_ok());
        remove_table(&mut d, "limits", "joint");
        assert_eq!(
            d.to_string(),
            "a = 1\n\n[[waypoints]]\nx = 3\n\n[[waypoints]]\nx = 1\n"
        );
    }
}
