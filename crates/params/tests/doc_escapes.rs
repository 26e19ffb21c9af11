//! A doc comment's markdown escapes for rustdoc (`\[m\]`, `\<name\>`, written by
//! scripts/fix-doc-brackets.py) are not part of the parameter's doc: the schema, `sdu config
//! schema` and `config show` print the brackets plain.

use sdu_params::{Params, Schema, lookup};

/// A strut.
#[derive(Clone, Copy, Debug, PartialEq, Default, Params)]
struct Strut {
    /// Stroke at the static position \[m\], d\[mm\] = 5·V, under DIR/\<unit\>.
    #[param(default = 0.1, unit = "m", range = "[0, 1]", source = "assumed")]
    stroke_m: f64,
}

#[test]
fn the_schema_doc_has_no_escapes() {
    let (_, field, _) = lookup(Strut::FIELDS, "stroke_m").expect("declared");
    assert_eq!(
        field.doc,
        "Stroke at the static position [m], d[mm] = 5·V, under DIR/<unit>."
    );
}
