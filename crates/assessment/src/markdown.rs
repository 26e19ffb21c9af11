//! The list items of a Markdown section: how the report reads the assumption lists the
//! crates own (`ASSUMPTIONS.md`), so that a list is written once, in Markdown, and shown
//! both on GitHub and in the report.

/// The list items of the Markdown section(s) whose heading starts with `heading` (up to the
/// next heading): items start with `- `, `* ` or `N. `; indented lines continue an item;
/// backticks are dropped.
pub fn markdown_items(doc: &str, heading: &str) -> Vec<String> {
    let mut items: Vec<String> = Vec::new();
    let mut inside = false;
    for line in doc.lines() {
        if line.starts_with("## ") || line.starts_with("# ") {
            inside = line.trim_end().starts_with(heading);
            continue;
        }
        if !inside {
            continue;
        }
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        let numbered = t
            .split_once(". ")
            .filter(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
            .map(|(_, rest)| rest);
        let start = t.strip_prefix("- ").or(t.strip_prefix("* ")).or(numbered);
        match (start, items.last_mut()) {
            (Some(text), _) if !line.starts_with(' ') => items.push(text.to_string()),
            (_, Some(last)) => {
                last.push(' ');
                last.push_str(t);
            }
            (_, None) => items.push(t.to_string()),
        }
    }
    items.into_iter().map(|s| s.replace('`', "")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_items_stop_at_the_next_heading_and_join_wrapped_lines() {
        let doc = "# T\n## A\n\n1. one\n   more\n2. two\n## B\n- other\n";
        assert_eq!(markdown_items(doc, "## A"), vec!["one more", "two"]);
        assert_eq!(markdown_items(doc, "## B"), vec!["other"]);
        assert!(markdown_items(doc, "## C").is_empty());
        assert_eq!(markdown_items("## A (x)\n- y\n", "## A"), vec!["y"]);
    }
}
