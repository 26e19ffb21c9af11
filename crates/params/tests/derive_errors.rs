//! The derive's errors, each a compile error with its message (trybuild; the expected
//! output is beside each case in `tests/compile_fail/`): a missing default, a default
//! outside the declared range (a literal, and a constant checked by a constant assertion),
//! a fraction in an integer field, a range that does not parse or is empty, a missing unit
//! or source, and a misspelt typed key. Regenerate the expected output after a deliberate
//! change of a message with `TRYBUILD=overwrite cargo test -p sdu-params --test
//! derive_errors`.

#[test]
fn bad_declarations_do_not_compile() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
