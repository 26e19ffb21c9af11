//! The timed-script grammar every SDU script shares, and its errors:
//!
//! ```text
//! script := item (';' item)*
//! item   := TIME ':' action (',' action)*
//! TIME   := number ('s' | 'ms')          e.g. 0.5s, 250ms
//! action := KEY ('=' VALUE)?             what a key means is the script's own
//! ```
//!
//! Why a crate: the twin's actuator and load scripts (`sdu simulate --actuate/--load`) and
//! the runtime's command script (`sdu run --commands`) are one grammar with one error
//! format (the 1-based column and a caret under it); each script gives meaning to its keys.

/// A script that does not follow its grammar.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{what} \"{}\": {}", self.excerpt, self.detail())]
pub struct ScriptError {
    /// Which script, e.g. `actuation script`.
    pub what: &'static str,
    /// The whole string.
    pub input: String,
    /// 1-based column of the problem.
    pub column: usize,
    /// What is wrong and what is allowed.
    pub message: String,
    /// The part of the string shown in messages: all of it when short, else a window of
    /// [`EXCERPT_CHARS`] characters around the column, cut ends marked `…`.
    pub excerpt: String,
    /// A caret under the column, aligned with [`ScriptError::excerpt`].
    pub caret: String,
}

/// Characters of a script a message shows at most (a longer one is cut around the column,
/// so a 50 MB argument is not echoed into the terminal).
pub const EXCERPT_CHARS: usize = 80;

/// Characters of one token (a time, a key, a value) a message quotes at most: a longer one
/// is cut and its length given (the excerpt already shows where it stands), so a message
/// stays short however long the token (assumed: 32 characters hold every valid token).
pub const TOKEN_CHARS: usize = 32;

/// `token` as a message quotes it: whole when at most [`TOKEN_CHARS`] characters, else its
/// first [`TOKEN_CHARS`] characters, `…` and its length.
pub fn token(token: &str) -> std::borrow::Cow<'_, str> {
    let n = token.chars().count();
    if n <= TOKEN_CHARS {
        return std::borrow::Cow::Borrowed(token);
    }
    let head: String = token.chars().take(TOKEN_CHARS).collect();
    std::borrow::Cow::Owned(format!("{head}… ({n} characters)"))
}

/// The window of `input` shown for a problem at 1-based `column` and the caret's offset in
/// it (in characters).
fn excerpt(input: &str, column: usize) -> (String, usize) {
    let total = input.chars().count();
    if total <= EXCERPT_CHARS {
        return (input.to_string(), column - 1);
    }
    let half = EXCERPT_CHARS / 2;
    let first = (column - 1).saturating_sub(half).min(total - EXCERPT_CHARS);
    let last = first + EXCERPT_CHARS;
    let mut shown = String::new();
    let mut caret = column - 1 - first;
    if first > 0 {
        shown.push('…');
        caret += 1;
    }
    shown.extend(input.chars().skip(first).take(EXCERPT_CHARS));
    if last < total {
        shown.push('…');
    }
    (shown, caret)
}

impl ScriptError {
    /// An error in `input` at byte offset `byte`.
    pub fn at(what: &'static str, input: &str, byte: usize, message: String) -> Self {
        let column = input[..byte.min(input.len())].chars().count() + 1;
        let (excerpt, caret_at) = excerpt(input, column);
        ScriptError {
            what,
            input: input.to_string(),
            column,
            message,
            excerpt,
            caret: format!("{}^", " ".repeat(caret_at)),
        }
    }

    /// Where and what is wrong, with the string and a caret under the column, without naming
    /// the script: for a caller that names it itself (the binary names its option).
    pub fn detail(&self) -> String {
        format!(
            "at column {}: {}\n  {}\n  {}",
            self.column, self.message, self.excerpt, self.caret
        )
    }
}

/// Split `s` at `sep`: (byte offset from `base`, piece) with surrounding whitespace trimmed.
pub fn pieces(s: &str, base: usize, sep: char) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in s.char_indices().chain(core::iter::once((s.len(), sep))) {
        if c == sep {
            let raw = &s[start..i];
            let lead = raw.len() - raw.trim_start().len();
            out.push((base + start + lead, raw.trim()));
            start = i + c.len_utf8();
        }
    }
    out
}

/// A `TIME` (`0.5s`, `250ms`) in seconds.
pub fn parse_time(what: &'static str, input: &str, at: usize, t: &str) -> Result<f64, ScriptError> {
    let (num, scale) = if let Some(n) = t.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix('s') {
        (n, 1.0)
    } else {
        return Err(ScriptError::at(
            what,
            input,
            at,
            format!("time `{}` needs a unit: e.g. 0.5s or 250ms", token(t)),
        ));
    };
    match num.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v * scale),
        _ => Err(ScriptError::at(
            what,
            input,
            at,
            format!(
                "time `{}` is not a non-negative number of seconds",
                token(t)
            ),
        )),
    }
}

/// `on` or `off`.
pub fn on_off(what: &'static str, input: &str, at: usize, v: &str) -> Result<bool, ScriptError> {
    match v {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(ScriptError::at(
            what,
            input,
            at,
            format!("expected `on` or `off`, found `{}`", token(v)),
        )),
    }
}

/// One action of an item: its key and value, each with its byte offset in the script.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Action<'s> {
    /// Offset of the key.
    pub at: usize,
    /// The key.
    pub key: &'s str,
    /// The value after `=` and its offset, if there is one.
    pub value: Option<(usize, &'s str)>,
}

/// Every item of `input`: its time and its actions (empty items are skipped). `example` is
/// what a malformed item is told to look like.
pub fn items<'s>(
    what: &'static str,
    input: &'s str,
    example: &str,
) -> Result<Vec<(f64, usize, Vec<Action<'s>>)>, ScriptError> {
    let mut out = Vec::new();
    for (at, item) in pieces(input, 0, ';') {
        if item.is_empty() {
            continue;
        }
        let Some(colon) = item.find(':') else {
            return Err(ScriptError::at(
                what,
                input,
                at,
                format!("expected TIME:ACTION, e.g. {example}"),
            ));
        };
        let t = parse_time(what, input, at, item[..colon].trim())?;
        let actions = pieces(&item[colon + 1..], at + colon + 1, ',')
            .into_iter()
            .map(|(a_at, action)| match action.find('=') {
                Some(eq) => {
                    let raw = &action[eq + 1..];
                    let v_at = a_at + eq + 1 + (raw.len() - raw.trim_start().len());
                    Action {
                        at: a_at,
                        key: action[..eq].trim(),
                        value: Some((v_at, raw.trim())),
                    }
                }
                None => Action {
                    at: a_at,
                    key: action,
                    value: None,
                },
            })
            .collect();
        out.push((t, at, actions));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_keys_values_and_columns() {
        let s = "0.5s:fill=on; 250ms: start , vx = 0.3";
        let it = items("script", s, "1s:x").expect("valid");
        assert_eq!(it.len(), 2);
        assert_eq!(it[0].0, 0.5);
        assert_eq!(it[0].2[0].key, "fill");
        assert_eq!(it[0].2[0].value, Some((10, "on")));
        assert!((it[1].0 - 0.25).abs() < 1e-15);
        assert_eq!(it[1].2[0].key, "start");
        assert_eq!(it[1].2[0].value, None);
        assert_eq!(it[1].2[1].key, "vx");
        assert_eq!(it[1].2[1].value.map(|v| v.1), Some("0.3"));
        let e = items("script", "1s:a; 2x:b", "1s:x").expect_err("no unit");
        assert_eq!(e.column, 7, "{e}");
        assert!(e.detail().contains("needs a unit"));
        let e = items("script", "oops", "1s:start").expect_err("no colon");
        assert!(e.message.contains("e.g. 1s:start"));
    }

    #[test]
    fn a_long_token_is_quoted_cut_with_its_length() {
        assert_eq!(token("0.5s"), "0.5s");
        let exact = "é".repeat(TOKEN_CHARS);
        assert_eq!(token(&exact), exact.as_str(), "at the limit: whole");
        let long = format!("{exact}x");
        assert_eq!(
            token(&long),
            format!("{exact}… ({} characters)", TOKEN_CHARS + 1)
        );
        // In a message: a 10 000-character time is not echoed whole.
        let input = format!("{}x:a", "9".repeat(10_000));
        let e = items("script", &input, "1s:x").expect_err("no unit");
        assert!(e.to_string().chars().count() < 400, "{e}");
        assert!(e.message.contains("(10001 characters)"), "{}", e.message);
    }

    #[test]
    fn a_long_script_is_shown_as_a_window_with_the_caret_under_the_column() {
        // 2000 well-formed items, then a bad one: the message shows 80 characters around it.
        let good = "1s:a;".repeat(2000);
        let input = format!("{good}2x:b;{good}");
        let e = items("script", &input, "1s:x").expect_err("no unit");
        assert_eq!(e.column, good.len() + 1);
        let shown: Vec<char> = e.excerpt.chars().collect();
        assert!(shown.len() <= EXCERPT_CHARS + 2, "{}", e.excerpt);
        assert_eq!(shown[0], '…');
        assert_eq!(*shown.last().expect("chars"), '…');
        // The caret points at the `2` of `2x`.
        let caret = e.caret.chars().count() - 1;
        assert_eq!(shown[caret], '2', "{}\n{}", e.excerpt, e.caret);
        assert_eq!(shown[caret + 1], 'x');
        assert!(e.to_string().len() < 400, "{e}");
        // A short script is shown whole.
        let e = items("script", "1s:a; 2x:b", "1s:x").expect_err("no unit");
        assert_eq!(e.excerpt, "1s:a; 2x:b");
        assert_eq!(e.caret, "      ^");
        // At the very end of a long one, the window ends there (no trailing mark).
        let input = format!("{good}2x");
        let e = items("script", &input, "1s:x").expect_err("no unit");
        assert!(!e.excerpt.ends_with('…'), "{}", e.excerpt);
        let shown: Vec<char> = e.excerpt.chars().collect();
        assert_eq!(shown[e.caret.chars().count() - 1], '2');
    }
}
