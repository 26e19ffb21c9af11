//! `configs/thesis-unit.toml` generated from the declarations: every key's
//! `#[param(default = …)]` value ([`SduParams::THESIS`]), with its doc, unit and source as
//! comments, in the order `sdu config show` prints (each table where its first key is
//! declared), a banner where each part of the tree (the unit, the design tools, the
//! controller, the SIL, the sensors as built, the I/O) begins.
//!
//! The file is output, not a source: a test fails when it differs from [`thesis_unit_toml`],
//! and `scripts/regen-thesis-unit.sh` writes it anew.

use sdu_params::{Item, KeyPath, Params, Schema, Value, visit};

use crate::tree::SduParams;
use crate::{Kind, toml_float};

/// The opening comment of the generated file.
const HEADER: &str = "\
# SDU default unit: the suspension-drive unit of the thesis
# (\"Modular Electric AGV Suspension-Drive Unit\", NMMU 2016), as corrected by SPEC.md §1.
#
# GENERATED from the `#[param(default = …, source = …)]` declarations of the parameter
# structs (sdu-model, sdu-design, sdu-control, sdu-sil, sdu-io): do not edit it here.
# Change a default at its declaration and run scripts/regen-thesis-unit.sh; a test of
# sdu-config fails while this file and the declarations differ.
#
# This file is compiled into the `sdu` binary. Copy it, edit it, and pass it with
# `--config FILE`; a file may give any subset of keys (the rest keep these defaults).
# Override single values with `--set key=value`. `sdu config schema` lists every key
# with its unit, allowed range and source.
#
# Units are SI and named in every key (`_kg`, `_m`, `_n_per_m`, `_pa`, ...).
# Pressures ending in `_gauge_pa` are relative to the atmosphere, `_abs_pa` absolute.
# \"assumed\" marks values the thesis does not give. Each key: its meaning above it, then
# `key = value  # [unit] source`.
";

/// A value as TOML writes it (a real always with a point or an exponent).
fn toml_value(v: Value, kind: Kind) -> String {
    match (v, kind) {
        (Value::Real(x), _) => toml_float(x),
        (Value::Integer(i), _) => i.to_string(),
        (Value::Boolean(b), _) => b.to_string(),
        (Value::Choice(i), Kind::Choice(names)) => {
            format!("\"{}\"", names.get(i).copied().unwrap_or("?"))
        }
        (Value::Choice(i), _) => i.to_string(),
    }
}

/// One key of the generated file: its table and its lines (the doc, then
/// `name = value  # [unit] source`).
struct Line {
    table: String,
    text: String,
    /// Index of the part of the tree (the top-level field of [`SduParams`]) it is in.
    part: usize,
}

/// The text of `configs/thesis-unit.toml`: the declared defaults of every key.
pub fn thesis_unit_toml() -> String {
    let tree = SduParams::THESIS;
    let mut lines = Vec::new();
    for (part, top) in SduParams::FIELDS.iter().enumerate() {
        let Item::Group(_) = top.item else { continue };
        let Some(node) = tree.child(part) else {
            continue;
        };
        let root = KeyPath::ROOT.child(top.key);
        visit(node, &mut |path, field, leaf, v| {
            let mut key = root;
            for s in path.segments() {
                key = key.child(s);
            }
            let key = key.to_string();
            let (table, name) = key.rsplit_once('.').unwrap_or(("", &key));
            let mut text = String::new();
            for doc_line in wrap(field.doc, 88) {
                text.push_str(&format!("# {doc_line}\n"));
            }
            text.push_str(&format!(
                "{name} = {}  # [{}] {}\n",
                toml_value(v, leaf.kind),
                leaf.unit,
                leaf.source
            ));
            lines.push(Line {
                table: table.to_string(),
                text,
                part,
            });
        });
    }
    // One table per section, in the order of each section's first key (as `config show`).
    let mut tables: Vec<(&str, usize, Vec<&str>)> = Vec::new();
    for l in &lines {
        match tables.iter_mut().find(|(t, _, _)| *t == l.table) {
            Some((_, _, v)) => v.push(&l.text),
            None => tables.push((&l.table, l.part, vec![&l.text])),
        }
    }
    let mut out = String::from(HEADER);
    let mut part = usize::MAX;
    for (table, p, keys) in tables {
        if p != part {
            part = p;
            out.push_str("\n# ");
            out.push_str(&"-".repeat(87));
            out.push('\n');
            let doc = SduParams::FIELDS.get(p).map_or("", |f| f.doc);
            for doc_line in wrap(doc, 88) {
                out.push_str(&format!("# {doc_line}\n"));
            }
        }
        out.push_str(&format!("\n[{table}]\n"));
        for text in keys {
            out.push_str(text);
        }
    }
    out
}

/// `text` in lines of at most `width` characters (words are not split).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}
