//! The keys of the parameter tree, generated once from the declarations: lookup, renamed
//! keys, tables, and "did you mean" suggestions.

use sdu_params::{Field, Key, Leaf, Schema};
use std::collections::BTreeMap;
use std::sync::OnceLock;

use crate::tree::SduParams;

/// The typed key of a field of the tree by its Rust path, `key!(unit.oleo.outer_radius_m)`
/// ([`SduParams::KEYS`]): a misspelt path does not compile. A constant (evaluated once, at
/// compile time).
macro_rules! key {
    ($($f:ident).+) => {{
        const K: ::sdu_params::Key = $crate::SduParams::KEYS.$($f).+;
        K
    }};
}
pub(crate) use key;

/// A value of the typed tree and its key, by the field's Rust path:
/// `at!(params, unit.vehicle.mass_kg)` is `(params.unit.vehicle.mass_kg as f64,
/// key!(unit.vehicle.mass_kg))` — the value read and the key named from the same path.
macro_rules! at {
    ($root:expr, $($f:ident).+) => {
        (
            $crate::keys::Number::number($root.$($f).+),
            $crate::keys::key!($($f).+),
        )
    };
}
pub(crate) use at;

/// A number of the tree as the rules compute with it (a whole number as a real).
pub(crate) trait Number: Copy {
    /// The value as an `f64`.
    fn number(self) -> f64;
}

impl Number for f64 {
    fn number(self) -> f64 {
        self
    }
}

impl Number for i64 {
    fn number(self) -> f64 {
        self as f64
    }
}

impl Number for u32 {
    fn number(self) -> f64 {
        f64::from(self)
    }
}

/// The full key of `k`, with the index's lifetime (a key of [`SduParams::KEYS`] is always in
/// the index: a test).
pub fn name(k: &Key) -> &'static str {
    find(&k.to_string()).map_or("", |i| i.key.as_str())
}

/// The full keys of `ks`, as [`name`].
pub fn names(ks: &[Key]) -> Vec<&'static str> {
    ks.iter().map(name).collect()
}

/// One key of the tree and its declaration.
#[derive(Clone, Debug)]
pub struct KeyInfo {
    /// The full key, e.g. `strut.oleo.orifice_radius_m`.
    pub key: String,
    /// The declared field (doc, renames).
    pub field: &'static Field,
    /// Unit, kind, range, source.
    pub leaf: &'static Leaf,
}

struct Index {
    keys: Vec<KeyInfo>,
    by_key: BTreeMap<String, usize>,
    renamed: BTreeMap<&'static str, usize>,
    tables: Vec<String>,
}

fn index() -> &'static Index {
    static INDEX: OnceLock<Index> = OnceLock::new();
    INDEX.get_or_init(|| build(SduParams::FIELDS))
}

fn build(fields: &'static [Field]) -> Index {
    let mut keys = Vec::new();
    sdu_params::visit_schema(fields, &mut |path, field, leaf| {
        keys.push(KeyInfo {
            key: path.to_string(),
            field,
            leaf,
        })
    });
    let by_key = keys
        .iter()
        .enumerate()
        .map(|(i, k)| (k.key.clone(), i))
        .collect();
    let renamed = keys
        .iter()
        .enumerate()
        .flat_map(|(i, k)| k.field.renamed_from.iter().map(move |old| (*old, i)))
        .collect();
    let mut tables: Vec<String> = Vec::new();
    for k in &keys {
        let mut end = 0;
        while let Some(i) = k.key[end..].find('.') {
            let t = &k.key[..end + i];
            if !tables.iter().any(|x| x == t) {
                tables.push(t.to_string());
            }
            end += i + 1;
        }
    }
    Index {
        keys,
        by_key,
        renamed,
        tables,
    }
}

/// Every key, in declaration order (the order of `configs/thesis-unit.toml`'s sections is
/// free; this is the order `config show` and `config schema` print).
pub fn all() -> &'static [KeyInfo] {
    &index().keys
}

/// The declaration of `key`.
pub fn find(key: &str) -> Option<&'static KeyInfo> {
    let ix = index();
    ix.by_key.get(key).map(|&i| &ix.keys[i])
}

/// The key that `old` was renamed to.
pub fn renamed(old: &str) -> Option<&'static KeyInfo> {
    let ix = index();
    ix.renamed.get(old).map(|&i| &ix.keys[i])
}

/// Every renamed key: `(old, new)`.
pub fn renames() -> Vec<(&'static str, &'static str)> {
    let ix = index();
    ix.renamed
        .iter()
        .map(|(old, &i)| (*old, ix.keys[i].key.as_str()))
        .collect()
}

/// Every table (section), each prefix level included (`strut`, `strut.oleo`).
pub fn tables() -> &'static [String] {
    &index().tables
}

/// The key closest to `key` by edit distance, if it is close.
pub fn suggest(key: &str) -> Option<&'static str> {
    closest(key, all().iter().map(|k| k.key.as_str()), 3)
}

/// The table closest to `table` by edit distance, if it is close.
pub fn suggest_table(table: &str) -> Option<&'static str> {
    closest(table, tables().iter().map(String::as_str), 2)
}

fn closest<'a>(
    word: &str,
    candidates: impl Iterator<Item = &'a str>,
    min_allowed: usize,
) -> Option<&'a str> {
    // A word far longer than every key cannot be close: skip the quadratic distance.
    if word.len() > 200 {
        return None;
    }
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        let d = edit_distance(word, c);
        if best.is_none_or(|(b, _)| d < b) {
            best = Some((d, c));
        }
    }
    best.filter(|(d, k)| *d <= (k.len() / 3).max(min_allowed))
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_snake_case_documented_and_shallow() {
        let mut seen = std::collections::BTreeSet::new();
        for k in all() {
            assert!(seen.insert(k.key.clone()), "duplicate key {}", k.key);
            assert!(
                k.key
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '.'),
                "{}",
                k.key
            );
            assert!(
                !k.field.doc.is_empty() && !k.leaf.source.is_empty(),
                "{}",
                k.key
            );
            assert!(k.leaf.range.min <= k.leaf.range.max, "{}", k.key);
            assert!(
                k.key.split('.').count() < sdu_params::MAX_DEPTH,
                "{} is deeper than a KeyPath holds",
                k.key
            );
            // Lookup through the generic path walk agrees with the index.
            let (path, _, leaf) = sdu_params::lookup(SduParams::FIELDS, &k.key).expect("walk");
            assert!(path.is(&k.key) && leaf == k.leaf, "{}", k.key);
        }
        assert!(seen.len() > 200);
        for (old, new) in renames() {
            assert!(find(old).is_none(), "renamed {old} is still a key");
            assert!(find(new).is_some(), "{new}");
        }
    }

    #[test]
    fn suggestions() {
        assert_eq!(suggest("unit.sprung_mas_kg"), Some("unit.sprung_mass_kg"));
        assert_eq!(suggest("completely.unrelated.thing_that_is_long"), None);
        assert_eq!(suggest_table("strut.oleoo"), Some("strut.oleo"));
        assert_eq!(suggest_table("unti"), Some("unit"));
        assert!(
            tables().iter().any(|t| t == "strut") && tables().iter().any(|t| t == "unit.roller")
        );
    }
}
