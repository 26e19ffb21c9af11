//! Typed parameters, each declared once.
//!
//! Why: a parameter of SDU (a spring rate, a controller gain, a sensor's noise) must come
//! with its unit, its allowed range, the source of its default and a doc, and every path
//! that accepts it — a configuration file, `--set`, a sweep, the controller's own
//! validation — must apply the same range. So the declaration lives on the struct field
//! (`#[derive(Params)]`, see `sdu-params-derive`) in the crate whose domain it is, and
//! everything else is generated from it: the schema ([`Schema::FIELDS`]), key lookup and
//! typed `set` by key ([`set`]), the range check of a whole tree ([`check_ranges`]), and the
//! printed documentation (`sdu config schema`), and the typed keys ([`Key`]: each struct's
//! `KEYS` constant names every field's full key, declaration and range, so code names a key
//! without a string and a misspelt one does not compile).
//!
//! Keys: a field's key is its name, or `#[param(key = "...")]` (one or more dotted segments,
//! relative to the parent; `""` mounts a group's fields in the parent's table). A key of the
//! tree is the parent keys joined with `.`, e.g. `strut.oleo.orifice_radius_m`.
//!
//! `no_std`, no allocation: the controller's parameters use it on a microcontroller too.

#![no_std]

pub use sdu_params_derive::{Choice, Params};

use core::fmt;

/// What kind of value a parameter holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A finite real number.
    Real,
    /// A whole number (the field's integer type).
    Integer,
    /// `true` or `false`.
    Boolean,
    /// One name out of a fixed list (a [`Choice`] enum); the value is the name's index.
    Choice(&'static [&'static str]),
}

impl Kind {
    /// What a value of this kind is, for messages ("a number", "a whole number", ...).
    pub const fn expected(&self) -> &'static str {
        match self {
            Kind::Real => "a number",
            Kind::Integer => "a whole number",
            Kind::Boolean => "true or false",
            Kind::Choice(_) => "a name (TOML string)",
        }
    }
}

/// The allowed values of a number: an interval, each end open or closed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// The lower bound itself is not allowed (`min < value`).
    pub min_exclusive: bool,
    /// Upper bound.
    pub max: f64,
    /// The upper bound itself is not allowed (`value < max`).
    pub max_exclusive: bool,
}

impl Range {
    /// `min <= value <= max`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            min_exclusive: false,
            max,
            max_exclusive: false,
        }
    }

    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let lo = if self.min_exclusive {
            v > self.min
        } else {
            v >= self.min
        };
        let hi = if self.max_exclusive {
            v < self.max
        } else {
            v <= self.max
        };
        lo && hi
    }
}

/// A number compactly, as messages print it (`250`, `0.0025`, `1e-5`, `5e6`).
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-3) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

impl fmt::Display for Range {
    /// `0 < value <= 1`, `1e-5 <= value <= 0.1`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lo = if self.min_exclusive { "<" } else { "<=" };
        let hi = if self.max_exclusive { "<" } else { "<=" };
        write!(f, "{} {lo} value {hi} {}", Num(self.min), Num(self.max))
    }
}

/// What a leaf parameter is: unit, kind, allowed range, source of its default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leaf {
    /// Unit as printed (SI), `-` for dimensionless.
    pub unit: &'static str,
    /// The kind of value.
    pub kind: Kind,
    /// Allowed values (a choice: `0 ..= names − 1`; a boolean: 0 ..= 1).
    pub range: Range,
    /// Where the default comes from: a thesis section, a datasheet, a standard, or
    /// "assumed: why".
    pub source: &'static str,
}

impl Leaf {
    /// The allowed values as a message prints them: the interval, or the names.
    pub fn allowed(&self) -> Allowed<'_> {
        Allowed(self)
    }
}

/// [`Leaf::allowed`] for display.
pub struct Allowed<'a>(&'a Leaf);

impl fmt::Display for Allowed<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.kind {
            Kind::Boolean => f.write_str("one of false, true"),
            Kind::Choice(names) => {
                f.write_str("one of ")?;
                for (i, n) in names.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    f.write_str(n)?;
                }
                Ok(())
            }
            Kind::Real | Kind::Integer => self.0.range.fmt(f),
        }
    }
}

/// A field of a parameter struct: a leaf value or a nested group.
#[derive(Clone, Copy, Debug)]
pub enum Item {
    /// A value.
    Leaf(Leaf),
    /// A nested parameter struct.
    Group(&'static [Field]),
}

/// One declared field.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    /// The Rust field name.
    pub name: &'static str,
    /// The key relative to the parent (dotted segments; empty: mounted in the parent).
    pub key: &'static str,
    /// What the value means (the field's doc comment).
    pub doc: &'static str,
    /// Leaf or group.
    pub item: Item,
    /// Full keys this field had before (still accepted, with a warning).
    pub renamed_from: &'static [&'static str],
}

/// A value of any kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Real(f64),
    /// A whole number.
    Integer(i64),
    /// A boolean.
    Boolean(bool),
    /// The index of a choice's name.
    Choice(usize),
}

impl Value {
    /// The value as a number (a boolean 0 or 1, a choice its index).
    pub fn as_f64(&self) -> f64 {
        match *self {
            Value::Real(v) => v,
            Value::Integer(v) => v as f64,
            Value::Boolean(b) => {
                if b {
                    1.0
                } else {
                    0.0
                }
            }
            Value::Choice(i) => i as f64,
        }
    }

    /// `v` as a whole number when it is one, else as a real (for an `f64` field that holds
    /// a whole number: a fraction then fails the integer kind's check).
    pub fn whole_or_real(v: f64) -> Value {
        if whole(v) {
            Value::Integer(v as i64)
        } else {
            Value::Real(v)
        }
    }

    /// The value `v` as the kind `kind` holds it, when it is one: a whole number for an
    /// integer, 0/1 for a boolean, an index for a choice.
    pub fn from_f64(kind: Kind, v: f64) -> Option<Value> {
        match kind {
            Kind::Real => Some(Value::Real(v)),
            Kind::Integer if whole(v) => Some(Value::Integer(v as i64)),
            Kind::Boolean if v == 0.0 || v == 1.0 => Some(Value::Boolean(v == 1.0)),
            Kind::Choice(names) if whole(v) && v >= 0.0 && (v as usize) < names.len() => {
                Some(Value::Choice(v as usize))
            }
            _ => None,
        }
    }
}

/// A whole number that an `i64` holds exactly (`f64::fract` needs `std`).
fn whole(v: f64) -> bool {
    v.abs() < 9.0e15 && (v as i64) as f64 == v
}

/// Why a struct refused a value for one of its fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueError {
    /// The value is of another kind than the field.
    WrongKind,
    /// A whole number that does not fit the field's integer type, or an index beyond the
    /// choice's names.
    DoesNotFit,
    /// The index names a group, not a value.
    NotALeaf,
}

/// A named enum whose variants are the allowed names of a choice parameter.
pub trait Choice: Copy + Sized {
    /// The names, in index order.
    const NAMES: &'static [&'static str];
    /// What each name means (the variants' doc comments), in index order.
    const DOCS: &'static [&'static str];
    /// The index of this variant.
    fn index(self) -> usize;
    /// The variant with this index.
    fn from_index(index: usize) -> Option<Self>;
    /// The name of this variant.
    fn name(self) -> &'static str {
        Self::NAMES.get(self.index()).copied().unwrap_or("?")
    }
}

/// A parameter struct, walked by index (object-safe; [`Schema`] has the static fields).
pub trait Params {
    /// The declared fields, in order (the indices of the other methods).
    fn fields(&self) -> &'static [Field];
    /// The value of leaf field `index`.
    fn get(&self, index: usize) -> Option<Value>;
    /// Store `value` in leaf field `index` (no range check here: see [`set`]).
    fn set(&mut self, index: usize, value: Value) -> Result<(), ValueError>;
    /// The group field `index`.
    fn child(&self, index: usize) -> Option<&dyn Params>;
    /// The group field `index`, mutably.
    fn child_mut(&mut self, index: usize) -> Option<&mut dyn Params>;
}

/// The static schema of a parameter struct.
pub trait Schema: Params {
    /// The declared fields, in order.
    const FIELDS: &'static [Field];
    /// The typed keys of the struct's fields: a struct with one [`Key`] per leaf field and
    /// the group fields' `Keys` per group, under the Rust field names (generated as
    /// `<Name>Keys`; the struct's `KEYS` constant is rooted at the struct itself).
    type Keys: Copy + 'static;
}

/// The deepest nesting of key segments a tree may have.
pub const MAX_DEPTH: usize = 12;

/// A full key, as the segments of the fields leading to it (no allocation). `Display` joins
/// the non-empty segments with `.`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeyPath {
    segments: [&'static str; MAX_DEPTH],
    len: usize,
}

impl KeyPath {
    /// The root (empty key).
    pub const ROOT: KeyPath = KeyPath {
        segments: [""; MAX_DEPTH],
        len: 0,
    };

    /// This path with `segment` appended (ignored beyond [`MAX_DEPTH`], which a test of
    /// every tree rules out).
    pub const fn child(&self, segment: &'static str) -> KeyPath {
        let mut p = *self;
        if segment.is_empty() {
            return p;
        }
        if p.len < MAX_DEPTH {
            p.segments[p.len] = segment;
            p.len += 1;
        }
        p
    }

    /// The non-empty segments.
    pub fn segments(&self) -> &[&'static str] {
        &self.segments[..self.len]
    }

    /// The bytes of the full key, `.` between the segments.
    fn bytes(&self) -> impl Iterator<Item = u8> + '_ {
        self.segments()
            .iter()
            .enumerate()
            .flat_map(|(i, s)| (i > 0).then_some(b'.').into_iter().chain(s.bytes()))
    }

    /// Whether `table` is a proper dotted prefix of this key (`drive.motor` of
    /// `drive.motor.voltage_v`).
    pub fn has_table(&self, table: &str) -> bool {
        if table.is_empty() {
            return false;
        }
        let mut key = self.bytes();
        table.bytes().all(|b| key.next() == Some(b)) && key.next() == Some(b'.')
    }

    /// Whether this path spells `key`.
    pub fn is(&self, key: &str) -> bool {
        let mut rest = key;
        for (i, s) in self.segments().iter().enumerate() {
            if i > 0 {
                match rest.strip_prefix('.') {
                    Some(r) => rest = r,
                    None => return false,
                }
            }
            match rest.strip_prefix(s) {
                Some(r) => rest = r,
                None => return false,
            }
        }
        rest.is_empty()
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.segments().iter().enumerate() {
            if i > 0 {
                f.write_str(".")?;
            }
            f.write_str(s)?;
        }
        Ok(())
    }
}

impl PartialEq<str> for KeyPath {
    fn eq(&self, other: &str) -> bool {
        self.is(other)
    }
}

/// A typed key: the full path of one leaf of a tree and its declaration, named in code
/// through the generated `KEYS` constants (`SduParams::KEYS.unit.oleo.outer_radius_m`), so
/// a misspelt key does not compile. `Display` writes the full key.
#[derive(Clone, Copy, Debug)]
pub struct Key {
    path: KeyPath,
    field: &'static Field,
    leaf: &'static Leaf,
}

impl Key {
    /// The key of leaf `field` at `path` (the derive's constructor; `field` must be a leaf,
    /// which is checked at compile time where the key is a constant).
    pub const fn new(path: KeyPath, field: &'static Field) -> Key {
        let leaf = match &field.item {
            Item::Leaf(l) => l,
            Item::Group(_) => panic!("a key names a leaf, not a group"),
        };
        Key { path, field, leaf }
    }

    /// The full path.
    pub const fn path(&self) -> &KeyPath {
        &self.path
    }

    /// The declared field (name, doc, renames).
    pub const fn field(&self) -> &'static Field {
        self.field
    }

    /// Unit, kind, range, source.
    pub const fn leaf(&self) -> &'static Leaf {
        self.leaf
    }

    /// The declared range.
    pub const fn range(&self) -> Range {
        self.leaf.range
    }

    /// The declared unit.
    pub const fn unit(&self) -> &'static str {
        self.leaf.unit
    }

    /// Whether this key spells `key`.
    pub fn is(&self, key: &str) -> bool {
        self.path.is(key)
    }
}

impl PartialEq for Key {
    fn eq(&self, other: &Key) -> bool {
        self.path == other.path
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.path.fmt(f)
    }
}

/// What remains of `key` below the field key `seg`: `Some("")` when `key` is `seg`,
/// `Some(rest)` when it is `seg.rest` (or `seg` is empty), `None` otherwise.
fn below<'k>(key: &'k str, seg: &str) -> Option<&'k str> {
    if seg.is_empty() {
        return Some(key);
    }
    let rest = key.strip_prefix(seg)?;
    if rest.is_empty() {
        Some(rest)
    } else {
        // `seg.` with nothing after the dot is no key.
        rest.strip_prefix('.').filter(|r| !r.is_empty())
    }
}

/// The declaration of leaf `key` in `fields` (and the field's full path).
pub fn lookup(
    fields: &'static [Field],
    key: &str,
) -> Option<(KeyPath, &'static Field, &'static Leaf)> {
    fn walk(
        fields: &'static [Field],
        key: &str,
        path: KeyPath,
    ) -> Option<(KeyPath, &'static Field, &'static Leaf)> {
        for f in fields {
            let Some(rest) = below(key, f.key) else {
                continue;
            };
            match &f.item {
                Item::Leaf(l) if rest.is_empty() && !f.key.is_empty() => {
                    return Some((path.child(f.key), f, l));
                }
                Item::Group(g) if !rest.is_empty() => {
                    if let Some(found) = walk(g, rest, path.child(f.key)) {
                        return Some(found);
                    }
                }
                _ => {}
            }
        }
        None
    }
    walk(fields, key, KeyPath::ROOT)
}

/// Whether `prefix` names a table of the tree (a proper dotted prefix of some key).
pub fn is_table(fields: &'static [Field], prefix: &str) -> bool {
    let mut found = false;
    visit_schema(fields, &mut |path, _, _| {
        found = found || path.has_table(prefix);
    });
    found
}

/// Call `f` for every leaf declaration of `fields`, depth first in declaration order.
pub fn visit_schema(
    fields: &'static [Field],
    f: &mut dyn FnMut(&KeyPath, &'static Field, &'static Leaf),
) {
    fn walk(
        fields: &'static [Field],
        path: KeyPath,
        f: &mut dyn FnMut(&KeyPath, &'static Field, &'static Leaf),
    ) {
        for field in fields {
            match &field.item {
                Item::Leaf(l) => f(&path.child(field.key), field, l),
                Item::Group(g) => walk(g, path.child(field.key), f),
            }
        }
    }
    walk(fields, KeyPath::ROOT, f)
}

/// Call `f` for every leaf of the tree `root` with its value, depth first in declaration order.
pub fn visit(root: &dyn Params, f: &mut dyn FnMut(&KeyPath, &'static Field, &'static Leaf, Value)) {
    fn walk(
        node: &dyn Params,
        path: KeyPath,
        f: &mut dyn FnMut(&KeyPath, &'static Field, &'static Leaf, Value),
    ) {
        for (i, field) in node.fields().iter().enumerate() {
            match &field.item {
                Item::Leaf(l) => {
                    if let Some(v) = node.get(i) {
                        f(&path.child(field.key), field, l, v)
                    }
                }
                Item::Group(_) => {
                    if let Some(c) = node.child(i) {
                        walk(c, path.child(field.key), f)
                    }
                }
            }
        }
    }
    walk(root, KeyPath::ROOT, f)
}

/// The value of leaf `key` of the tree `root`.
pub fn get(root: &dyn Params, key: &str) -> Option<Value> {
    for (i, f) in root.fields().iter().enumerate() {
        let Some(rest) = below(key, f.key) else {
            continue;
        };
        match &f.item {
            Item::Leaf(_) if rest.is_empty() && !f.key.is_empty() => return root.get(i),
            Item::Group(_) if !rest.is_empty() => {
                if let Some(v) = root.child(i).and_then(|c| get(c, rest)) {
                    return Some(v);
                }
            }
            _ => {}
        }
    }
    None
}

/// Why [`set`] refused a value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SetError {
    /// The tree has no leaf with this key.
    UnknownKey,
    /// The value is of another kind than the key's.
    WrongKind {
        /// The key's declaration.
        leaf: &'static Leaf,
    },
    /// NaN or infinity.
    NotFinite {
        /// The key's declaration.
        leaf: &'static Leaf,
    },
    /// Outside the declared range (or a whole number that does not fit the field).
    OutOfRange {
        /// The key's declaration.
        leaf: &'static Leaf,
    },
}

/// Set leaf `key` of the tree `root` to `value`, checked against the key's declared kind and
/// range. On error the tree is unchanged.
pub fn set(root: &mut dyn Params, key: &str, value: Value) -> Result<(), SetError> {
    let fields = root.fields();
    for (i, f) in fields.iter().enumerate() {
        let Some(rest) = below(key, f.key) else {
            continue;
        };
        match &f.item {
            Item::Leaf(leaf) if rest.is_empty() && !f.key.is_empty() => {
                check(leaf, value)?;
                return root.set(i, value).map_err(|e| match e {
                    ValueError::WrongKind | ValueError::NotALeaf => SetError::WrongKind { leaf },
                    ValueError::DoesNotFit => SetError::OutOfRange { leaf },
                });
            }
            Item::Group(g) if !rest.is_empty() => {
                if lookup(g, rest).is_none() {
                    continue;
                }
                if let Some(c) = root.child_mut(i) {
                    return set(c, rest, value);
                }
            }
            _ => {}
        }
    }
    Err(SetError::UnknownKey)
}

/// Store `value` in leaf `key` without the range check (the kind must still fit): for
/// building a tree in code that [`check_ranges`] or a validation is to reject, e.g. in a
/// test. Loaded values go through [`set`].
pub fn set_unchecked(root: &mut dyn Params, key: &str, value: Value) -> Result<(), SetError> {
    for (i, f) in root.fields().iter().enumerate() {
        let Some(rest) = below(key, f.key) else {
            continue;
        };
        match &f.item {
            Item::Leaf(leaf) if rest.is_empty() && !f.key.is_empty() => {
                return root.set(i, value).map_err(|e| match e {
                    ValueError::DoesNotFit => SetError::OutOfRange { leaf },
                    _ => SetError::WrongKind { leaf },
                });
            }
            Item::Group(g) if !rest.is_empty() && lookup(g, rest).is_some() => {
                if let Some(c) = root.child_mut(i) {
                    return set_unchecked(c, rest, value);
                }
            }
            _ => {}
        }
    }
    Err(SetError::UnknownKey)
}

/// Whether `value` is of the kind of `leaf` and inside its range.
pub fn check(leaf: &'static Leaf, value: Value) -> Result<(), SetError> {
    let kind_ok = matches!(
        (leaf.kind, value),
        (Kind::Real, Value::Real(_))
            | (Kind::Integer, Value::Integer(_))
            | (Kind::Boolean, Value::Boolean(_))
            | (Kind::Choice(_), Value::Choice(_))
    );
    if !kind_ok {
        return Err(SetError::WrongKind { leaf });
    }
    let v = value.as_f64();
    if !v.is_finite() {
        return Err(SetError::NotFinite { leaf });
    }
    if !leaf.range.contains(v) {
        return Err(SetError::OutOfRange { leaf });
    }
    Ok(())
}

/// A value of a tree outside its declared range (from [`check_ranges`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeError {
    /// The key (relative to the tree checked).
    pub key: KeyPath,
    /// The value.
    pub value: f64,
    /// The declaration.
    pub leaf: &'static Leaf,
}

impl fmt::Display for RangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` = {} [{}] is out of range; allowed: {}",
            self.key,
            Num(self.value),
            self.leaf.unit,
            self.leaf.allowed()
        )
    }
}

/// Check every leaf of `root` against its declared range; the first violation in
/// declaration order. This is how a parameter struct built in code (not loaded) is held to
/// the same ranges as a loaded one.
// The key is held inline (no allocation on the controller's target); a RangeError is built
// at most once per failed check, never in a loop, so its size does not matter.
#[allow(clippy::result_large_err)]
pub fn check_ranges(root: &dyn Params) -> Result<(), RangeError> {
    let mut first = None;
    visit(root, &mut |path, _, leaf, value| {
        if first.is_none() && check(leaf, value).is_err() {
            first = Some(RangeError {
                key: *path,
                value: value.as_f64(),
                leaf,
            });
        }
    });
    first.map_or(Ok(()), Err)
}
