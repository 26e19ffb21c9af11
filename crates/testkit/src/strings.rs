//! Input strategies for the grammar property tests (`proptest`): arbitrary text, and text
//! biased toward a grammar (its tokens mixed with numbers that break parsers — huge, tiny,
//! NaN, infinities, signed zeros, overflowing integers — separators, units and multi-byte
//! characters), so a property reaches the parser's deep branches, not only its first check.

use proptest::prelude::*;

/// Numbers and near-numbers that parsers get wrong: overflow, subnormals, NaN, infinities,
/// signed zeros, forms Rust's `f64` parser refuses or accepts unexpectedly.
pub const NASTY_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "+0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    ".5",
    "5.",
    "1e308",
    "-1e308",
    "1e309",
    "1.7976931348623157e308",
    "4.9e-324",
    "1e-320",
    "NaN",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "Infinity",
    "18446744073709551615",
    "18446744073709551616",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "99999999999999999999999999999999999999",
    "0x10",
    "1_000",
    "1e",
    "e5",
    "--1",
    "+-1",
    "1..2",
    "0.1",
];

/// Separators, units and characters the SDU grammars give meaning to, plus whitespace and
/// multi-byte characters (byte offsets ≠ character columns).
pub const PUNCTUATION: &[&str] = &[
    ":", ";", ",", "=", "..", "/", "+", "-", "<=", ">=", "<", ">", "s", "ms", "kg", "m", " ", "\t",
    "\n", "\r\n", "#", "\"", "'", "[", "]", "{", "}", ".", "é", "…", "μ", "😀", "\u{0}",
    "\u{feff}", "\u{202e}",
];

/// Text of any Unicode characters (up to 64 of them).
pub fn any_text() -> impl Strategy<Value = String> {
    prop::collection::vec(any::<char>(), 0..64).prop_map(|v| v.into_iter().collect())
}

/// A random mix of `tokens` (the grammar's keywords), [`NASTY_NUMBERS`], [`PUNCTUATION`],
/// short digit runs and arbitrary characters: up to `max_pieces` pieces.
pub fn soup(tokens: &'static [&'static str], max_pieces: usize) -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        3 => prop::sample::select(tokens).prop_map(String::from),
        3 => prop::sample::select(NASTY_NUMBERS).prop_map(String::from),
        4 => prop::sample::select(PUNCTUATION).prop_map(String::from),
        1 => "[0-9]{1,6}",
        1 => any::<char>().prop_map(String::from),
    ];
    prop::collection::vec(piece, 0..max_pieces).prop_map(|v| v.concat())
}

/// A long input: a grammar soup repeated until it is 2 000 to 20 000 bytes long (a long
/// argument or file must not be echoed whole into a message, nor take quadratic time).
pub fn long(tokens: &'static [&'static str]) -> impl Strategy<Value = String> {
    (soup(tokens, 24), 2_000usize..20_000).prop_map(|(s, n)| {
        let unit = if s.is_empty() { "x".to_string() } else { s };
        let mut out = String::with_capacity(n + unit.len());
        while out.len() < n {
            out.push_str(&unit);
        }
        out
    })
}

/// Any of: arbitrary text, a grammar soup, a long soup (weighted toward the soup).
pub fn grammar_input(tokens: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        2 => any_text(),
        6 => soup(tokens, 24),
        1 => long(tokens),
    ]
}

/// A finite number written as the grammars read it: plain decimal or exponent form, any
/// sign, and Rust's shortest round-trip form (so `parse::<f64>()` gives the value back).
pub fn finite_text() -> impl Strategy<Value = (f64, String)> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
        -1e6f64..1e6,
        -1.0f64..1.0,
    ]
    .prop_flat_map(|v| {
        prop_oneof![
            Just(format!("{v}")),
            Just(format!("{v:e}")),
            Just(format!("{v:?}"))
        ]
        .prop_map(move |s| (v, s))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::test_runner::TestRunner;

    #[test]
    fn finite_text_reads_back_as_its_value() {
        let mut runner = TestRunner::default();
        runner
            .run(&finite_text(), |(v, s)| {
                let back: f64 = s.parse().expect("a number");
                prop_assert_eq!(back.to_bits(), v.to_bits(), "{}", s);
                Ok(())
            })
            .expect("round trip");
    }

    #[test]
    fn long_inputs_are_long_and_soups_use_the_tokens() {
        let mut runner = TestRunner::default();
        runner
            .run(&long(&["bump"]), |s| {
                prop_assert!(s.len() >= 2_000);
                Ok(())
            })
            .expect("long");
        // Over many soups every token shows up (the bias works).
        let seen = std::cell::Cell::new(0usize);
        TestRunner::default()
            .run(&soup(&["zz-token"], 24), |s| {
                seen.set(seen.get() + usize::from(s.contains("zz-token")));
                Ok(())
            })
            .expect("soup");
        assert!(seen.get() > 0, "the token never appeared in 256 soups");
    }
}
