//! Error messages as the terminal shows them: every message (ours and clap's) passes through
//! [`tidy`] before it is written, so a value the user gave is echoed readably whatever path
//! produced the message — a 309-digit number as `1e308`, a 50 MB argument as its first
//! characters and its length.

/// A number written with more characters than this is shown in short form.
const LONG_NUMBER_CHARS: usize = 20;
/// A word (a run without whitespace) longer than this is cut.
const LONG_WORD_CHARS: usize = 120;
/// Characters kept at the start of a cut word.
const KEPT_CHARS: usize = 48;

/// `message` with over-long numbers shortened and over-long words cut (with their length).
pub fn tidy(message: &str) -> String {
    let shortened = shorten_numbers(message);
    let mut out = String::with_capacity(shortened.len().min(4096));
    let mut word = String::new();
    for c in shortened.chars() {
        if c.is_whitespace() {
            push_word(&mut out, &word);
            word.clear();
            out.push(c);
        } else {
            word.push(c);
        }
    }
    push_word(&mut out, &word);
    out
}

fn push_word(out: &mut String, word: &str) {
    if word.chars().count() <= LONG_WORD_CHARS {
        out.push_str(word);
        return;
    }
    // Punctuation that ends the word belongs to the sentence, not the value.
    let punct = word.chars().last().filter(|c| ":;,)'`\"".contains(*c));
    let value = match punct {
        Some(p) => &word[..word.len() - p.len_utf8()],
        None => word,
    };
    out.extend(value.chars().take(KEPT_CHARS));
    out.push_str(&format!("… ({} characters)", value.chars().count()));
    out.extend(punct);
}

/// Every run of number characters longer than [`LONG_NUMBER_CHARS`] that reads as a
/// decimal number, rewritten as `d.dddde±x`.
fn shorten_numbers(message: &str) -> String {
    let is_num = |c: char| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-');
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::with_capacity(message.len().min(4096));
    let mut i = 0;
    while i < chars.len() {
        // A number starts at a digit that does not continue a name (`x1`, `a_2`).
        let starts = chars[i].is_ascii_digit()
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_'));
        if !starts {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len() && is_num(chars[j]) {
            j += 1;
        }
        let run: String = chars[i..j].iter().collect();
        // A run followed by `…` is the start of a value already cut: its length is not its
        // magnitude.
        let cut = chars.get(j) == Some(&'…');
        match (j - i > LONG_NUMBER_CHARS && !cut)
            .then(|| short_form(&run))
            .flatten()
        {
            Some(s) => out.push_str(&s),
            None => out.push_str(&run),
        }
        i = j;
    }
    out
}

/// A decimal `digits[.digits][e±digits]` in scientific notation with 4 significant digits
/// (computed from the text, so a number beyond f64 keeps its exponent); `None` when `run` is
/// not such a number.
fn short_form(run: &str) -> Option<String> {
    let (mantissa, exp_text) = match run.find(['e', 'E']) {
        Some(k) => (&run[..k], Some(&run[k + 1..])),
        None => (run, None),
    };
    let exp: i64 = match exp_text {
        Some(t) => t.parse().ok()?,
        None => 0,
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if int.is_empty() && frac.is_empty()
        || !int.chars().chain(frac.chars()).all(|c| c.is_ascii_digit())
    {
        return None;
    }
    let digits: String = int.chars().chain(frac.chars()).collect();
    let Some(first) = digits.find(|c: char| c != '0') else {
        return Some("0".into());
    };
    // Value = 0.digits × 10^(int.len() + exp); the first significant digit's power of ten:
    let power = int.len() as i64 - 1 - first as i64 + exp;
    let sig: Vec<char> = digits[first..].chars().take(4).collect();
    let tail: String = sig[1..].iter().collect::<String>();
    let tail = tail.trim_end_matches('0');
    Some(if tail.is_empty() {
        format!("{}e{power}", sig[0])
    } else {
        format!("{}.{tail}e{power}", sig[0])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_become_scientific_with_their_true_exponent() {
        let big = format!("1{}", "0".repeat(308));
        assert_eq!(
            tidy(&format!("--set a.b_kg={big}: out")),
            "--set a.b_kg=1e308: out"
        );
        // Beyond f64 the exponent still comes from the digits.
        let huge = "9".repeat(400);
        assert_eq!(tidy(&huge), "9.999e399");
        assert_eq!(tidy(&format!("0.{}12", "0".repeat(30))), "1.2e-31");
        assert_eq!(tidy(&format!("12.5{}e10", "0".repeat(30))), "1.25e11");
        // Short numbers, names with digits and dates are left alone.
        assert_eq!(
            tidy("1e308 0.0025 x12345678901234567890123 2026-12-16"),
            "1e308 0.0025 x12345678901234567890123 2026-12-16"
        );
    }

    #[test]
    fn long_words_are_cut_with_their_length() {
        let long = format!("--set=k={}", "x".repeat(50_000_000 / 1000));
        let t = tidy(&format!("error: {long} is bad"));
        assert!(t.starts_with("error: --set=k=xxx"), "{t}");
        assert!(t.ends_with("… (50008 characters) is bad"), "{t}");
        let t = tidy(&format!("--set k={}: bad", "x".repeat(200)));
        assert!(t.ends_with("… (202 characters): bad"), "{t}");
        // A number already cut by its producer keeps its digits.
        let cut = format!("found {}… (400 characters)", "9".repeat(80));
        assert_eq!(tidy(&cut), cut);
        assert!(t.len() < 120, "{t}");
        // Line breaks and indentation survive.
        assert_eq!(tidy("a\n  b c"), "a\n  b c");
    }
}
