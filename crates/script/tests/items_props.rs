//! Property tests of the shared timed-script grammar (`TIME:KEY=VALUE,...;...`): any text
//! is split or refused with a column inside it and a short message, every offset it
//! reports points at the key or value it names, and a script written from items parses
//! back to them.

use proptest::prelude::*;
use sdu_script::{ScriptError, items};
use sdu_testkit::strings::grammar_input;

/// A bound on the message (assumed: the 80-character excerpt twice, the caret line and a
/// one-line message; see `EXCERPT_CHARS`).
const MAX_MESSAGE_CHARS: usize = 400;

const TOKENS: &[&str] = &["0.5s:", "250ms:", "1s", "ms", "s", "a=1", "key", "=", "on"];

fn check_error(e: &ScriptError, input: &str) -> Result<(), TestCaseError> {
    let chars = input.chars().count();
    prop_assert!((1..=chars + 1).contains(&e.column), "column {}", e.column);
    prop_assert_eq!(&e.input, input);
    let n = e.to_string().chars().count();
    prop_assert!(n <= MAX_MESSAGE_CHARS, "{} characters: {}", n, e);
    Ok(())
}

proptest! {
    // 256 cases each (proptest's default; PROPTEST_CASES=N runs N).
    #[test]
    fn any_text_splits_into_items_whose_offsets_point_at_their_keys(
        input in grammar_input(TOKENS),
    ) {
        match items("script", &input, "1s:x") {
            Ok(list) => {
                for (t_s, at, actions) in list {
                    prop_assert!(t_s.is_finite() && t_s >= 0.0);
                    prop_assert!(input.is_char_boundary(at));
                    for a in actions {
                        // The offset is the key's (a key is never empty after its offset).
                        prop_assert!(input[a.at..].starts_with(a.key), "{:?}", a);
                        if let Some((v_at, v)) = a.value {
                            prop_assert!(input[v_at..].starts_with(v), "{:?}", a);
                            prop_assert!(v_at > a.at, "the value follows its key");
                        }
                    }
                }
            }
            Err(e) => check_error(&e, &input)?,
        }
    }

    #[test]
    fn a_script_written_from_items_parses_back_to_them(
        written in prop::collection::vec(
            (
                prop_oneof![
                    (0u32..10_000).prop_map(|n| (f64::from(n), format!("{n}s"))),
                    (0u32..10_000).prop_map(|n| (f64::from(n) * 1e-3, format!("{n}ms"))),
                    (0.0f64..1e3).prop_map(|v| (v, format!("{v}s"))),
                ],
                prop::collection::vec(("[a-z_]{1,8}", prop::option::of("[a-z0-9.+-]{1,8}")), 1..4),
                "[ \t]{0,2}",
            ),
            0..6,
        ),
    ) {
        let text = written
            .iter()
            .map(|((_, t), acts, pad)| {
                let acts: Vec<String> = acts
                    .iter()
                    .map(|(k, v)| match v {
                        Some(v) => format!("{pad}{k}{pad}={pad}{v}{pad}"),
                        None => format!("{pad}{k}{pad}"),
                    })
                    .collect();
                format!("{pad}{t}{pad}:{}", acts.join(","))
            })
            .collect::<Vec<_>>()
            .join(";");
        let parsed = items("script", &text, "1s:x").map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(parsed.len(), written.len(), "{}", text);
        for ((t_s, _, actions), ((want_t, _), want, _)) in parsed.iter().zip(&written) {
            prop_assert_eq!(*t_s, *want_t, "{}", text);
            let got: Vec<(&str, Option<&str>)> =
                actions.iter().map(|a| (a.key, a.value.map(|v| v.1))).collect();
            let want: Vec<(&str, Option<&str>)> =
                want.iter().map(|(k, v)| (k.as_str(), v.as_deref())).collect();
            prop_assert_eq!(got, want, "{}", text);
        }
    }
}
