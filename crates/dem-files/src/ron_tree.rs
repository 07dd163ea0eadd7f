//! RON text as a tree of values that keeps where each value was written, so that a sweep can replace the
//! value at a path (`model.Flexible.youngs_modulus`) in a base scene and report a bad path or value at its
//! line and column. The typed scene is still read by serde from the tree printed back: the tree only moves
//! values around, the scene's own parser checks them.

use std::fmt;

/// Byte range of a value in its text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// Line and column (1-based, columns in characters) of the span's start in `text`.
    pub fn line_column(&self, text: &str) -> (usize, usize) {
        let before = &text[..self.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before[before.rfind('\n').map_or(0, |i| i + 1)..].chars().count() + 1;
        (line, column)
    }
}

/// What a value is.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// A number, string, character or bare identifier (`Rigid`, `true`, `None`), as written.
    Atom(String),
    /// `Name(a: 1, b: 2)` or `(a: 1, b: 2)`.
    Struct(Option<String>, Vec<(String, Node)>),
    /// `Name(1, 2)`, `Name()` or `(1, 2)`.
    Tuple(Option<String>, Vec<Node>),
    /// `[1, 2]`.
    List(Vec<Node>),
    /// `{k: v}`.
    Map(Vec<(Node, Node)>),
}

/// A value and where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The value.
    pub kind: Kind,
    /// Where it was written (in the text it was parsed from).
    pub span: Span,
}

/// A syntax error at a byte offset.
#[derive(Debug, PartialEq, Eq)]
pub struct SyntaxError {
    /// Where.
    pub at: usize,
    /// What was expected.
    pub message: String,
}

impl Node {
    /// The identifier, if this value is a bare identifier.
    pub fn ident(&self) -> Option<&str> {
        match &self.kind {
            Kind::Atom(a) if a.starts_with(|c: char| c.is_alphabetic() || c == '_') => Some(a),
            _ => None,
        }
    }

    /// The string's contents, if this value is a plain string without escapes.
    pub fn string(&self) -> Option<&str> {
        match &self.kind {
            Kind::Atom(a) if a.len() >= 2 && a.starts_with('"') && a.ends_with('"') && !a.contains('\\') => {
                Some(&a[1..a.len() - 1])
            }
            _ => None,
        }
    }

    /// The struct's or tuple's name (`ShearFlow` of `ShearFlow((…))`).
    pub fn name(&self) -> Option<&str> {
        match &self.kind {
            Kind::Struct(name, _) | Kind::Tuple(name, _) => name.as_deref(),
            _ => None,
        }
    }
}

/// Prints the value back as RON (compact; comments and layout are not kept).
impl fmt::Display for Node {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |f: &mut fmt::Formatter<'_>, name: &Option<String>| write!(f, "{}", name.as_deref().unwrap_or(""));
        match &self.kind {
            Kind::Atom(a) => write!(f, "{a}"),
            Kind::Struct(n, fields) => {
                name(f, n)?;
                write!(f, "(")?;
                for (i, (field, value)) in fields.iter().enumerate() {
                    write!(f, "{}{field}: {value}", if i > 0 { ", " } else { "" })?;
                }
                write!(f, ")")
            }
            Kind::Tuple(n, items) => {
                name(f, n)?;
                write!(f, "(")?;
                for (i, item) in items.iter().enumerate() {
                    write!(f, "{}{item}", if i > 0 { ", " } else { "" })?;
                }
                write!(f, ")")
            }
            Kind::List(items) => {
                write!(f, "[")?;
                for (i, item) in items.iter().enumerate() {
                    write!(f, "{}{item}", if i > 0 { ", " } else { "" })?;
                }
                write!(f, "]")
            }
            Kind::Map(entries) => {
                write!(f, "{{")?;
                for (i, (key, value)) in entries.iter().enumerate() {
                    write!(f, "{}{key}: {value}", if i > 0 { ", " } else { "" })?;
                }
                write!(f, "}}")
            }
        }
    }
}

/// Parses one RON value (after any `#![enable(…)]` attributes) that must fill `text`.
pub fn parse(text: &str) -> Result<Node, SyntaxError> {
    let mut parser = Parser { text, at: 0 };
    parser.skip_attributes()?;
    let node = parser.value()?;
    parser.skip_blank()?;
    if parser.at < text.len() {
        return Err(parser.error("the end of the file after the value"));
    }
    Ok(node)
}

struct Parser<'a> {
    text: &'a str,
    at: usize,
}

impl<'a> Parser<'a> {
    fn rest(&self) -> &'a str {
        &self.text[self.at..]
    }

    fn error(&self, expected: &str) -> SyntaxError {
        let found = self.rest().chars().next().map_or("the end of the file".to_string(), |c| format!("`{c}`"));
        SyntaxError { at: self.at, message: format!("expected {expected}, found {found}") }
    }

    fn skip_blank(&mut self) -> Result<(), SyntaxError> {
        loop {
            let rest = self.rest();
            let trimmed = rest.trim_start();
            self.at += rest.len() - trimmed.len();
            if trimmed.starts_with("//") {
                self.at += trimmed.find('\n').unwrap_or(trimmed.len());
            } else if trimmed.starts_with("/*") {
                let end = trimmed.find("*/").ok_or_else(|| self.error("`*/` closing the comment"))?;
                self.at += end + 2;
            } else {
                return Ok(());
            }
        }
    }

    fn skip_attributes(&mut self) -> Result<(), SyntaxError> {
        self.skip_blank()?;
        while self.rest().starts_with("#!") {
            let end = self.rest().find(']').ok_or_else(|| self.error("`]` closing the attribute"))?;
            self.at += end + 1;
            self.skip_blank()?;
        }
        Ok(())
    }

    fn eat(&mut self, c: char) -> bool {
        if self.rest().starts_with(c) {
            self.at += c.len_utf8();
            true
        } else {
            false
        }
    }

    fn identifier(&mut self) -> Option<String> {
        let rest = self.rest();
        let raw = rest.starts_with("r#");
        let body = if raw { &rest[2..] } else { rest };
        if !body.starts_with(|c: char| c.is_alphabetic() || c == '_') {
            return None;
        }
        let length = body.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(body.len());
        let name = body[..length].to_string();
        self.at += length + if raw { 2 } else { 0 };
        Some(name)
    }

    fn value(&mut self) -> Result<Node, SyntaxError> {
        self.skip_blank()?;
        let start = self.at;
        let rest = self.rest();
        let kind = if rest.starts_with('"') || rest.starts_with("r\"") || rest.starts_with("r#\"") {
            Kind::Atom(self.string()?)
        } else if let Some(body) = rest.strip_prefix('\'') {
            let end = body.find('\'').ok_or_else(|| self.error("`'` closing the character"))?;
            self.at += end + 2;
            Kind::Atom(self.text[start..self.at].to_string())
        } else if rest.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.') {
            let length = rest
                .char_indices()
                .find(|&(i, c)| {
                    !(c.is_ascii_alphanumeric()
                        || c == '.'
                        || c == '_'
                        || ((c == '-' || c == '+') && (i == 0 || rest[..i].ends_with(['e', 'E']))))
                })
                .map_or(rest.len(), |(i, _)| i);
            self.at += length;
            Kind::Atom(rest[..length].to_string())
        } else if rest.starts_with('[') {
            self.at += 1;
            Kind::List(self.items(']')?)
        } else if rest.starts_with('{') {
            self.at += 1;
            Kind::Map(self.entries()?)
        } else if rest.starts_with('(') {
            self.parenthesised(None)?
        } else if let Some(name) = self.identifier() {
            // `Name(` directly after the name: a named struct or tuple; else a bare identifier.
            if self.rest().starts_with('(') { self.parenthesised(Some(name))? } else { Kind::Atom(name) }
        } else {
            return Err(self.error("a value"));
        };
        Ok(Node { kind, span: Span { start, end: self.at } })
    }

    fn string(&mut self) -> Result<String, SyntaxError> {
        let start = self.at;
        let rest = self.rest();
        if let Some(after_r) = rest.strip_prefix('r') {
            let hashes = after_r.chars().take_while(|&c| c == '#').count();
            let close = format!("\"{}", "#".repeat(hashes));
            let body = 1 + hashes + 1;
            let end = rest[body..].find(&close).ok_or_else(|| self.error("the end of the raw string"))?;
            self.at += body + end + close.len();
        } else {
            let mut escaped = false;
            let end = rest[1..]
                .char_indices()
                .find(|&(_, c)| {
                    let closing = c == '"' && !escaped;
                    escaped = c == '\\' && !escaped;
                    closing
                })
                .ok_or_else(|| self.error("`\"` closing the string"))?
                .0;
            self.at += end + 2;
        }
        Ok(self.text[start..self.at].to_string())
    }

    /// After an optional name, at `(`: a struct when the first item is `ident:`, else a tuple.
    fn parenthesised(&mut self, name: Option<String>) -> Result<Kind, SyntaxError> {
        self.at += 1;
        self.skip_blank()?;
        let save = self.at;
        let is_struct = self.identifier().is_some() && {
            self.skip_blank()?;
            self.rest().starts_with(':') && !self.rest().starts_with("::")
        };
        self.at = save;
        if !is_struct {
            return Ok(Kind::Tuple(name, self.items(')')?));
        }
        let mut fields = Vec::new();
        loop {
            self.skip_blank()?;
            if self.eat(')') {
                return Ok(Kind::Struct(name, fields));
            }
            let field = self.identifier().ok_or_else(|| self.error("a field name or `)`"))?;
            self.skip_blank()?;
            if !self.eat(':') {
                return Err(self.error("`:` after the field name"));
            }
            fields.push((field, self.value()?));
            self.skip_blank()?;
            if !self.eat(',') && !self.rest().starts_with(')') {
                return Err(self.error("`,` or `)`"));
            }
        }
    }

    fn items(&mut self, close: char) -> Result<Vec<Node>, SyntaxError> {
        let mut items = Vec::new();
        loop {
            self.skip_blank()?;
            if self.eat(close) {
                return Ok(items);
            }
            items.push(self.value()?);
            self.skip_blank()?;
            if !self.eat(',') && !self.rest().starts_with(close) {
                return Err(self.error(&format!("`,` or `{close}`")));
            }
        }
    }

    fn entries(&mut self) -> Result<Vec<(Node, Node)>, SyntaxError> {
        let mut entries = Vec::new();
        loop {
            self.skip_blank()?;
            if self.eat('}') {
                return Ok(entries);
            }
            let key = self.value()?;
            self.skip_blank()?;
            if !self.eat(':') {
                return Err(self.error("`:` after the key"));
            }
            entries.push((key, self.value()?));
            self.skip_blank()?;
            if !self.eat(',') && !self.rest().starts_with('}') {
                return Err(self.error("`,` or `}`"));
            }
        }
    }
}

/// Why a path does not lead to a value of the base.
#[derive(Debug, PartialEq, Eq)]
pub struct PathError(pub String);

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl std::error::Error for PathError {}

/// What a value offers to a path, for messages.
fn offers(node: &Node) -> String {
    match &node.kind {
        Kind::Struct(_, fields) => {
            let names: Vec<String> = fields.iter().map(|(n, _)| format!("`{n}`")).collect();
            format!("its fields are {}", names.join(", "))
        }
        Kind::Tuple(Some(name), items) => format!("it is `{name}` with {} item(s)", items.len()),
        Kind::Tuple(None, items) | Kind::List(items) => {
            format!("it has {} items (0 to {})", items.len(), items.len() - 1)
        }
        Kind::Map(_) => "it is a map".into(),
        Kind::Atom(a) => format!("it is the value `{a}`"),
    }
}

/// How a path segment goes on from a value.
enum Step {
    /// Into field `i` of a struct.
    Field(usize),
    /// The segment names the value itself (its struct or variant name): stay.
    Stay,
    /// Into item `i` of a tuple or list.
    Item(usize),
    /// Into the item of `Some(x)` without using the segment.
    Inside,
    /// Add the field (the path's last segment, not written in the base).
    Insert,
}

fn step(node: &Node, segment: &str, last: bool, here: &str) -> Result<Step, PathError> {
    let index = segment.parse::<usize>().ok();
    let fail = |what: String| Err(PathError(what));
    match &node.kind {
        Kind::Struct(name, fields) => match fields.iter().position(|(n, _)| n == segment) {
            Some(i) => Ok(Step::Field(i)),
            None if name.as_deref() == Some(segment) => Ok(Step::Stay),
            None if last => Ok(Step::Insert),
            None => fail(format!(
                "{here} has no field `{segment}` ({}); only a path's last field may be one the base does not write",
                offers(node)
            )),
        },
        Kind::Tuple(name, items) if name.as_deref() == Some(segment) => {
            Ok(if items.len() == 1 { Step::Item(0) } else { Step::Stay })
        }
        Kind::Tuple(Some(name), items) if name == "Some" && items.len() == 1 => Ok(Step::Inside),
        Kind::Tuple(_, items) | Kind::List(items) if index.is_some_and(|i| i < items.len()) => {
            Ok(Step::Item(index.expect("checked")))
        }
        _ => fail(format!("{here} has no `{segment}` ({})", offers(node))),
    }
}

/// Sets the value at `path` (segments separated by `.`) in `root` to `value`. A segment is a field name, a
/// struct or variant name (`Flexible` in `model.Flexible.youngs_modulus`: it must be the variant the base
/// holds; into a one-item variant such as `Viscous(0.1)` it leads to the item; `Some(x)` is gone through
/// without one), or an index into a list or tuple. A field the base does not write may be the last
/// segment: it is added, and the scene's parser decides whether the field exists.
pub fn set(root: &mut Node, path: &str, value: Node) -> Result<(), PathError> {
    let segments: Vec<&str> = path.split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err(PathError(format!("`{path}` has an empty segment: write names separated by single dots")));
    }
    set_in(root, &segments, 0, value)
}

fn set_in(node: &mut Node, segments: &[&str], walked: usize, value: Node) -> Result<(), PathError> {
    let Some((&segment, after)) = segments[walked..].split_first() else {
        *node = value;
        return Ok(());
    };
    let here = if walked == 0 { "the base".to_string() } else { format!("`{}`", segments[..walked].join(".")) };
    match step(node, segment, after.is_empty(), &here)? {
        Step::Field(i) => match &mut node.kind {
            Kind::Struct(_, fields) => set_in(&mut fields[i].1, segments, walked + 1, value),
            _ => unreachable!("a field of a struct"),
        },
        Step::Stay => set_in(node, segments, walked + 1, value),
        Step::Item(i) => match &mut node.kind {
            Kind::Tuple(_, items) | Kind::List(items) => set_in(&mut items[i], segments, walked + 1, value),
            _ => unreachable!("an item of a tuple or list"),
        },
        Step::Inside => match &mut node.kind {
            Kind::Tuple(_, items) => set_in(&mut items[0], segments, walked, value),
            _ => unreachable!("the item of Some"),
        },
        Step::Insert => match &mut node.kind {
            Kind::Struct(_, fields) => {
                fields.push((segment.to_string(), value));
                Ok(())
            }
            _ => unreachable!("a field of a struct"),
        },
    }
}

/// Where the value at `path` was written (the same segments as [`set`]; a file's outer `Kind((…))` and a
/// variant holding one value, `Flexible((…))`, are gone through without a segment), or `None` when the text
/// does not write it.
pub fn find(root: &Node, path: &str) -> Option<Span> {
    let mut node = match &root.kind {
        Kind::Tuple(Some(_), items) if items.len() == 1 => &items[0],
        _ => root,
    };
    let segments: Vec<&str> = path.split('.').collect();
    let mut walked = 0;
    while let Some(&segment) = segments.get(walked) {
        let Ok(next) = step(node, segment, false, "") else {
            // A variant holding one value (`Flexible((…))`) is gone through without naming it.
            match &node.kind {
                Kind::Tuple(Some(_), items) if items.len() == 1 => {
                    node = &items[0];
                    continue;
                }
                _ => return None,
            }
        };
        node = match (next, &node.kind) {
            (Step::Field(i), Kind::Struct(_, fields)) => &fields[i].1,
            (Step::Stay, _) => node,
            (Step::Item(i), Kind::Tuple(_, items) | Kind::List(items)) => &items[i],
            (Step::Inside, Kind::Tuple(_, items)) => {
                node = &items[0];
                continue;
            }
            _ => return None,
        };
        walked += 1;
    }
    Some(node.span)
}
