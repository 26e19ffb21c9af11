//! HTML escaping of plain text.

/// Escapes `&`, `<`, `>`, `"` and `'` so that `text` can stand in HTML text
/// content and in quoted attribute values.
///
/// ```
/// assert_eq!(
///     sdu_report::escape_html(r#"<a href="x">R&D's</a>"#),
///     "&lt;a href=&quot;x&quot;&gt;R&amp;D&#39;s&lt;/a&gt;"
/// );
/// ```
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    push_escaped(&mut out, text);
    out
}

/// Appends `text` to `out`, escaped as by [`escape_html`].
pub(crate) fn push_escaped(out: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::escape_html;

    #[test]
    fn escapes_the_five_characters() {
        assert_eq!(escape_html("&<>\"'"), "&amp;&lt;&gt;&quot;&#39;");
    }

    #[test]
    fn leaves_other_text_alone() {
        let s = "Δp = 3.2 bar, ±0.1 mm — ok; #1 50% [a] {b}";
        assert_eq!(escape_html(s), s);
    }

    #[test]
    fn escapes_already_escaped_text_again() {
        assert_eq!(escape_html("&amp;"), "&amp;amp;");
    }

    #[test]
    fn empty_is_empty() {
        assert_eq!(escape_html(""), "");
    }
}
