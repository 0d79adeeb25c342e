//! Typed reading of a TOML document from its spanned parse tree.
//!
//! Robot files ([`dh`](super::dh)) and job files (the planner's `io::job`) are read with this
//! small reader instead of serde's derived `Deserialize`: it walks toml's parse tree
//! ([`toml::de::DeTable`], whose values are [`Spanned`]`<`[`DeValue`]`>`), knows the dotted
//! key path of every value (`waypoints[1].joints[2]`, array indices 0-based) and its byte span,
//! and reports each problem as a [`ReadError`] whose [`ReadErrorKind`] comes from the reader
//! itself — never from matching an error message.
//!
//! ```
//! use trajgen_kinematics::description::toml_read::{Document, ReadErrorKind};
//!
//! let doc = Document::parse("[tool]\nxyz = [0, 0, \"up\"]\n")?;
//! let root = doc.root();
//! root.deny_unknown(&["tool"])?;
//! let tool = root.require("tool")?.table()?;
//! let err = tool.require("xyz")?.f64s().err().ok_or("expected an error")?;
//! assert_eq!(err.kind, ReadErrorKind::Type);
//! assert_eq!(err.key, "tool.xyz[2]");
//! assert_eq!(doc.line(err.span.ok_or("no span")?.start), 2);
//! assert_eq!(err.message, "expected a number, found string");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::error::line_of;

/// What kind of problem the reader found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReadErrorKind {
    /// The text is not valid TOML (including duplicate keys).
    Syntax,
    /// A key the table does not have.
    Unknown,
    /// A required key is missing.
    Missing,
    /// A value of the wrong type.
    Type,
    /// A value of the right type that cannot be used (an integer out of range, a negative
    /// integer where a count belongs, a float that overflows).
    Value,
}

/// A problem found while reading a document: its kind, the dotted key path, the byte span in
/// the text where it applies (`None` for a key missing from the root table) and the message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadError {
    /// The kind of problem.
    pub kind: ReadErrorKind,
    /// Dotted key path, e.g. `joints[0].a`; empty for the document itself.
    pub key: String,
    /// Byte range in the text.
    pub span: Option<Range<usize>>,
    /// What is wrong, e.g. `expected a number, found string`.
    pub message: String,
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.key.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.key, self.message)
        }
    }
}

impl std::error::Error for ReadError {}

/// A parsed TOML document and its text.
#[derive(Debug)]
pub struct Document<'i> {
    text: &'i str,
    root: Spanned<DeTable<'i>>,
}

impl<'i> Document<'i> {
    /// Parse `text`; a malformed document (including a duplicate key) is a
    /// [`ReadErrorKind::Syntax`] error with toml's message and span.
    pub fn parse(text: &'i str) -> Result<Document<'i>, ReadError> {
        match DeTable::parse(text) {
            Ok(root) => Ok(Document { text, root }),
            Err(e) => Err(ReadError {
                kind: ReadErrorKind::Syntax,
                key: String::new(),
                span: e.span(),
                message: e.message().trim().to_string(),
            }),
        }
    }

    /// The root table.
    pub fn root(&self) -> Table<'_, 'i> {
        Table {
            map: self.root.get_ref(),
            span: None,
            path: String::new(),
        }
    }

    /// The text.
    pub fn text(&self) -> &'i str {
        self.text
    }

    /// The 1-based line of byte offset `offset`.
    pub fn line(&self, offset: usize) -> usize {
        line_of(self.text, offset)
    }
}

/// `parent.name`, or `name` at the root.
fn join(parent: &str, name: &str) -> String {
    if parent.is_empty() {
        name.to_string()
    } else {
        format!("{parent}.{name}")
    }
}

/// A table of the document with its key path.
#[derive(Debug, Clone)]
pub struct Table<'a, 'i> {
    map: &'a DeTable<'i>,
    /// `None` for the root table.
    span: Option<Range<usize>>,
    path: String,
}

impl<'a, 'i> Table<'a, 'i> {
    /// The dotted key path of the table (empty for the root).
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The byte span of the table (its header line for `[table]` and `[[array]]` entries);
    /// `None` for the root table.
    pub fn span(&self) -> Option<Range<usize>> {
        self.span.clone()
    }

    /// The dotted key path of key `name` in this table.
    pub fn key_path(&self, name: &str) -> String {
        join(&self.path, name)
    }

    /// The value of key `name`, if the table has it.
    pub fn get(&self, name: &str) -> Option<Value<'a, 'i>> {
        self.map.get(name).map(|value| Value {
            value,
            path: self.key_path(name),
        })
    }

    /// The value of key `name`, or a [`ReadErrorKind::Missing`] error at the table saying
    /// ``missing field `name` ``.
    pub fn require(&self, name: &str) -> Result<Value<'a, 'i>, ReadError> {
        self.get(name)
            .ok_or_else(|| self.missing(name, format!("missing field `{name}`")))
    }

    /// A [`ReadErrorKind::Missing`] error for key `name` of this table, with `message`.
    pub fn missing(&self, name: &str, message: impl Into<String>) -> ReadError {
        self.error(ReadErrorKind::Missing, self.key_path(name), message)
    }

    /// An error at this table (its span), naming `key`.
    pub fn error(
        &self,
        kind: ReadErrorKind,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> ReadError {
        ReadError {
            kind,
            key: key.into(),
            span: self.span.clone(),
            message: message.into(),
        }
    }

    /// Refuse every key not in `known`: the first unknown key in document order is a
    /// [`ReadErrorKind::Unknown`] error at that key, listing the known ones.
    pub fn deny_unknown(&self, known: &[&str]) -> Result<(), ReadError> {
        let unknown = self
            .map
            .iter()
            .filter(|(k, _)| !known.contains(&k.get_ref().as_ref()))
            .min_by_key(|(k, _)| k.span().start);
        let Some((key, _)) = unknown else {
            return Ok(());
        };
        let expected = match known {
            [] => "no keys here".to_string(),
            [one] => format!("expected `{one}`"),
            _ => {
                let names: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
                format!("expected one of {}", names.join(", "))
            }
        };
        Err(ReadError {
            kind: ReadErrorKind::Unknown,
            key: self.key_path(key.get_ref()),
            span: Some(key.span()),
            message: format!("unknown field `{}`, {expected}", key.get_ref()),
        })
    }

    /// Every key of the table with its value, in document order.
    pub fn entries(&self) -> Vec<(&'a str, Value<'a, 'i>)> {
        let mut entries: Vec<_> = self
            .map
            .iter()
            .map(|(k, value)| {
                (
                    k.get_ref().as_ref(),
                    Value {
                        value,
                        path: self.key_path(k.get_ref()),
                    },
                )
            })
            .collect();
        entries.sort_by_key(|(_, v)| v.value.span().start);
        entries
    }
}

/// One value of the document with its key path.
#[derive(Debug, Clone)]
pub struct Value<'a, 'i> {
    value: &'a Spanned<DeValue<'i>>,
    path: String,
}

impl<'a, 'i> Value<'a, 'i> {
    /// The dotted key path, e.g. `waypoints[0].joints[2]`.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The byte span of the value.
    pub fn span(&self) -> Range<usize> {
        self.value.span()
    }

    /// The TOML type of the value: `string`, `integer`, `float`, `boolean`, `datetime`,
    /// `array` or `table`.
    pub fn type_str(&self) -> &'static str {
        self.value.get_ref().type_str()
    }

    /// The value in the parse tree.
    pub fn de(&self) -> &'a DeValue<'i> {
        self.value.get_ref()
    }

    /// An error at this value, naming its key path.
    pub fn error(&self, kind: ReadErrorKind, message: impl Into<String>) -> ReadError {
        ReadError {
            kind,
            key: self.path.clone(),
            span: Some(self.span()),
            message: message.into(),
        }
    }

    /// A [`ReadErrorKind::Type`] error: `expected WHAT, found TYPE`.
    pub fn type_error(&self, expected: &str) -> ReadError {
        self.error(
            ReadErrorKind::Type,
            format!("expected {expected}, found {}", self.type_str()),
        )
    }

    /// A string.
    pub fn str(&self) -> Result<&'a str, ReadError> {
        match self.value.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            _ => Err(self.type_error("a string")),
        }
    }

    /// `true` or `false`.
    pub fn bool(&self) -> Result<bool, ReadError> {
        match self.value.get_ref() {
            DeValue::Boolean(b) => Ok(*b),
            _ => Err(self.type_error("true or false")),
        }
    }

    /// A number: a float, or an integer (converted to the nearest `f64`). `nan` and `inf` are
    /// returned as they are (range checks are the caller's); a float literal too large for an
    /// `f64` is a [`ReadErrorKind::Value`] error.
    pub fn f64(&self) -> Result<f64, ReadError> {
        match self.value.get_ref() {
            DeValue::Float(f) => {
                let text = f.as_str();
                match text.parse::<f64>() {
                    Ok(v) if v.is_infinite() && !text.contains("inf") => Err(self.error(
                        ReadErrorKind::Value,
                        format!("{text} is too large for a 64-bit float"),
                    )),
                    Ok(v) => Ok(v),
                    Err(_) => {
                        Err(self.error(ReadErrorKind::Value, format!("`{text}` is not a number")))
                    }
                }
            }
            DeValue::Integer(_) => self.i64().map(|i| i as f64),
            _ => Err(self.type_error("a number")),
        }
    }

    /// An integer that fits an `i64`.
    pub fn i64(&self) -> Result<i64, ReadError> {
        match self.value.get_ref() {
            DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix()).map_err(|_| {
                self.error(
                    ReadErrorKind::Value,
                    format!("the integer {i} does not fit 64 bits"),
                )
            }),
            _ => Err(self.type_error("an integer")),
        }
    }

    /// An integer >= 0 that fits a `u64`; a negative one is a [`ReadErrorKind::Value`] error.
    pub fn u64(&self) -> Result<u64, ReadError> {
        match self.value.get_ref() {
            DeValue::Integer(i) => {
                let text = i.as_str();
                if text.starts_with('-') && text.trim_start_matches(['-', '0']).is_empty() {
                    return Ok(0);
                }
                if text.starts_with('-') {
                    return Err(self.error(
                        ReadErrorKind::Value,
                        format!("expected an integer >= 0, got {i}"),
                    ));
                }
                u64::from_str_radix(text.trim_start_matches('+'), i.radix()).map_err(|_| {
                    self.error(
                        ReadErrorKind::Value,
                        format!("the integer {i} does not fit 64 bits"),
                    )
                })
            }
            _ => Err(self.type_error("an integer >= 0")),
        }
    }

    /// The elements of an array, each with its key path `key[i]`.
    pub fn array(&self) -> Result<Vec<Value<'a, 'i>>, ReadError> {
        match self.value.get_ref() {
            DeValue::Array(items) => Ok(items
                .iter()
                .enumerate()
                .map(|(i, value)| Value {
                    value,
                    path: format!("{}[{i}]", self.path),
                })
                .collect()),
            _ => Err(self.type_error("an array")),
        }
    }

    /// An array of numbers ([`Value::f64`] each); a wrong element names its index.
    pub fn f64s(&self) -> Result<Vec<f64>, ReadError> {
        self.array()?.iter().map(Value::f64).collect()
    }

    /// A table (a `[table]`, an inline table or an `[[array]]` entry).
    pub fn table(&self) -> Result<Table<'a, 'i>, ReadError> {
        match self.value.get_ref() {
            DeValue::Table(map) => Ok(Table {
                map,
                span: Some(self.span()),
                path: self.path.clone(),
            }),
            _ => Err(self.type_error("a table")),
        }
    }

    /// An array of tables (`[[name]]` entries or inline tables), each with its key path.
    pub fn tables(&self) -> Result<Vec<Table<'a, 'i>>, ReadError> {
        self.array()?.iter().map(Value::table).collect()
    }

    /// The value as a [`toml::Value`] (for tables kept as they are); an integer that does not
    /// fit 64 bits is a [`ReadErrorKind::Value`] error naming it.
    pub fn to_toml(&self) -> Result<toml::Value, ReadError> {
        Ok(match self.value.get_ref() {
            DeValue::String(s) => toml::Value::String(s.to_string()),
            DeValue::Integer(_) => toml::Value::Integer(self.i64()?),
            DeValue::Float(_) => toml::Value::Float(self.f64()?),
            DeValue::Boolean(b) => toml::Value::Boolean(*b),
            DeValue::Datetime(d) => toml::Value::Datetime(*d),
            DeValue::Array(_) => toml::Value::Array(
                self.array()?
                    .iter()
                    .map(Value::to_toml)
                    .collect::<Result<_, _>>()?,
            ),
            DeValue::Table(_) => toml::Value::Table(self.table()?.to_toml()?),
        })
    }
}

impl Table<'_, '_> {
    /// The table as a [`toml::Table`] ([`Value::to_toml`] for each value).
    pub fn to_toml(&self) -> Result<toml::Table, ReadError> {
        self.entries()
            .into_iter()
            .map(|(k, v)| Ok((k.to_string(), v.to_toml()?)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str) -> Document<'_> {
        match Document::parse(text) {
            Ok(d) => d,
            Err(e) => panic!("{e}"),
        }
    }

    fn err<T: std::fmt::Debug>(r: Result<T, ReadError>) -> ReadError {
        match r {
            Ok(v) => panic!("expected an error, got {v:?}"),
            Err(e) => e,
        }
    }

    #[test]
    fn syntax_errors_have_a_span() {
        let e = err(Document::parse("a = 1\na = 2\n"));
        assert_eq!(e.kind, ReadErrorKind::Syntax);
        assert_eq!(
            e.span.clone().map(|s| line_of("a = 1\na = 2\n", s.start)),
            Some(2)
        );
        assert!(e.message.contains("duplicate key"), "{e}");
    }

    #[test]
    fn unknown_keys_in_document_order() {
        let text = "zeta = 1\nalpha = 2\nbeta = 3\n";
        let d = doc(text);
        let e = err(d.root().deny_unknown(&["beta", "gamma"]));
        assert_eq!(
            (
                e.kind,
                e.key.as_str(),
                d.line(e.span.map_or(0, |s| s.start))
            ),
            (ReadErrorKind::Unknown, "zeta", 1)
        );
        assert_eq!(
            e.message,
            "unknown field `zeta`, expected one of `beta`, `gamma`"
        );
        let e = err(d.root().deny_unknown(&["zeta", "beta"]));
        assert_eq!(
            e.message,
            "unknown field `alpha`, expected one of `zeta`, `beta`"
        );
        assert!(d.root().deny_unknown(&["alpha", "beta", "zeta"]).is_ok());
    }

    #[test]
    fn missing_keys_name_the_table_and_its_line() -> Result<(), ReadError> {
        let text = "x = 1\n[[joints]]\na = 1\n[[joints]]\ntype = \"r\"\n";
        let d = doc(text);
        let joints = d.root().require("joints")?.tables()?;
        let e = err(joints[0].require("type"));
        assert_eq!(
            (e.kind, e.key.as_str(), e.message.as_str()),
            (
                ReadErrorKind::Missing,
                "joints[0].type",
                "missing field `type`"
            )
        );
        assert_eq!(e.span.map(|s| d.line(s.start)), Some(2));
        assert_eq!(joints[1].require("type")?.str()?, "r");
        let e = err(d.root().require("name"));
        assert_eq!((e.key.as_str(), e.span), ("name", None));
        Ok(())
    }

    #[test]
    fn types_and_numbers() -> Result<(), ReadError> {
        let text = "f = 1.5\ni = 0x10\nn = -3\nbig = 99999999999999999999\nhuge = 1e400\n\
                    nan = nan\ns = \"x\"\nb = true\na = [1, 2.5, \"z\"]\nneg0 = -0\n";
        let d = doc(text);
        let r = d.root();
        let get = |k: &str| r.require(k);
        assert_eq!(get("f")?.f64()?, 1.5);
        assert_eq!(get("i")?.f64()?, 16.0);
        assert_eq!(get("i")?.u64()?, 16);
        assert_eq!(get("neg0")?.u64()?, 0);
        assert!(get("nan")?.f64()?.is_nan());
        assert_eq!(get("s")?.str()?, "x");
        assert!(get("b")?.bool()?);
        let e = err(get("n")?.u64());
        assert_eq!(
            (e.kind, e.message.as_str()),
            (ReadErrorKind::Value, "expected an integer >= 0, got -3")
        );
        let e = err(get("f")?.u64());
        assert_eq!(
            (e.kind, e.message.as_str()),
            (ReadErrorKind::Type, "expected an integer >= 0, found float")
        );
        assert_eq!(err(get("big")?.f64()).kind, ReadErrorKind::Value);
        assert_eq!(err(get("huge")?.f64()).kind, ReadErrorKind::Value);
        let e = err(get("s")?.f64());
        assert_eq!(
            (e.kind, e.key.as_str(), e.message.as_str()),
            (ReadErrorKind::Type, "s", "expected a number, found string")
        );
        let e = err(get("a")?.f64s());
        assert_eq!(
            (e.key.as_str(), e.message.as_str()),
            ("a[2]", "expected a number, found string")
        );
        assert_eq!(
            err(get("b")?.str()).message,
            "expected a string, found boolean"
        );
        assert_eq!(
            err(get("f")?.array()).message,
            "expected an array, found float"
        );
        assert_eq!(
            err(get("f")?.table()).message,
            "expected a table, found float"
        );
        Ok(())
    }

    #[test]
    fn tables_keep_their_values() -> Result<(), ReadError> {
        let text = "[path]\nshape = \"helix\"\nradius = 0.25\nturns = 2\nsub = { a = [1, true] }\n";
        let d = doc(text);
        let path = d.root().require("path")?.table()?;
        assert_eq!(path.path(), "path");
        let keys: Vec<&str> = path.entries().iter().map(|(k, _)| *k).collect();
        assert_eq!(keys, ["shape", "radius", "turns", "sub"]);
        let t = path.to_toml()?;
        assert_eq!(t.get("radius").and_then(toml::Value::as_float), Some(0.25));
        assert_eq!(t.get("turns").and_then(toml::Value::as_integer), Some(2));
        assert_eq!(
            t.get("sub").map(ToString::to_string).as_deref(),
            Some("{ a = [1, true] }")
        );
        Ok(())
    }
}
