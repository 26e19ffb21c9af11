//! Section ids: sanitised to `[a-z0-9-]` and made unique (see the crate docs).

use std::collections::HashSet;

use crate::{Report, Section};

/// Ids the page itself uses; a section that asks for one gets a suffix.
const RESERVED: [&str; 2] = ["top", "toc"];

/// The fallback when neither a section's id nor its title has a letter or digit.
const FALLBACK: &str = "section";

/// Sanitises `raw` to `[a-z0-9-]`: ASCII letters are lowercased, ASCII digits
/// kept, every other character becomes `-`, runs of `-` collapse to one and
/// leading and trailing `-` are removed. The result may be empty.
///
/// ```
/// assert_eq!(sdu_report::sanitize_id("  Rating check: FL/FR (§4.7) "), "rating-check-fl-fr-4-7");
/// assert_eq!(sdu_report::sanitize_id("Über"), "ber");
/// assert_eq!(sdu_report::sanitize_id("--"), "");
/// ```
pub fn sanitize_id(raw: &str) -> String {
    let mut out = String::with_capacity(raw.len());
    for c in raw.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('-') {
            out.push('-');
        }
    }
    while out.ends_with('-') {
        out.pop();
    }
    out
}

/// The ids of all sections and subsections as they appear in the rendered
/// page, in document order (depth first): sanitised and made unique by the
/// rule in the crate docs.
///
/// ```
/// use sdu_report::{section_ids, Report, Section};
///
/// let report = Report::new("r", "")
///     .with_section(Section::new("Results", "Results").with_subsection(Section::new("", "FL wheel")))
///     .with_section(Section::new("results", "More results"));
/// assert_eq!(section_ids(&report), ["results", "fl-wheel", "results-2"]);
/// ```
pub fn section_ids(report: &Report) -> Vec<String> {
    fn flatten(nodes: &[Resolved<'_>], out: &mut Vec<String>) {
        for node in nodes {
            out.push(node.id.clone());
            flatten(&node.children, out);
        }
    }
    let mut out = Vec::new();
    flatten(&resolve(&report.sections), &mut out);
    out
}

/// A section with its final id and its number ("2.1").
#[derive(Debug)]
pub(crate) struct Resolved<'a> {
    pub(crate) section: &'a Section,
    pub(crate) id: String,
    pub(crate) number: String,
    pub(crate) children: Vec<Resolved<'a>>,
}

/// Gives every section its final id and number, in document order.
pub(crate) fn resolve(sections: &[Section]) -> Vec<Resolved<'_>> {
    let mut used: HashSet<String> = RESERVED.iter().map(|s| (*s).to_owned()).collect();
    resolve_level(sections, "", &mut used)
}

fn resolve_level<'a>(
    sections: &'a [Section],
    prefix: &str,
    used: &mut HashSet<String>,
) -> Vec<Resolved<'a>> {
    sections
        .iter()
        .enumerate()
        .map(|(i, section)| {
            let number = format!("{prefix}{}", i + 1);
            let id = unique_id(section, used);
            let children = resolve_level(&section.subsections, &format!("{number}."), used);
            Resolved {
                section,
                id,
                number,
                children,
            }
        })
        .collect()
}

fn unique_id(section: &Section, used: &mut HashSet<String>) -> String {
    let mut base = sanitize_id(&section.id);
    if base.is_empty() {
        base = sanitize_id(&section.title);
    }
    if base.is_empty() {
        base = FALLBACK.to_owned();
    }
    let mut candidate = base.clone();
    let mut n = 2_u64;
    while used.contains(&candidate) {
        candidate = format!("{base}-{n}");
        n += 1;
    }
    used.insert(candidate.clone());
    candidate
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(sections: Vec<Section>) -> Vec<String> {
        section_ids(&Report {
            title: String::new(),
            subtitle: String::new(),
            sections,
        })
    }

    #[test]
    fn sanitises_to_lowercase_ascii_digits_and_dashes() {
        assert_eq!(sanitize_id("Static_Sag 2"), "static-sag-2");
        assert_eq!(sanitize_id("a--b__c"), "a-b-c");
        assert_eq!(sanitize_id("-x-"), "x");
        assert_eq!(sanitize_id("\"><script>"), "script");
        assert_eq!(sanitize_id("ÄÖÜ"), "");
        assert_eq!(sanitize_id(""), "");
    }

    #[test]
    fn sanitised_ids_use_only_the_allowed_characters() {
        for raw in ["A b", "x/y#z?", "ñ-1", "\u{0}\t\n", "ok-id", "9"] {
            let id = sanitize_id(raw);
            assert!(
                id.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{raw:?} -> {id:?}"
            );
            assert!(!id.starts_with('-') && !id.ends_with('-'), "{id:?}");
        }
    }

    #[test]
    fn duplicates_get_a_numeric_suffix_in_document_order() {
        let got = ids(vec![
            Section::new("a", "A").with_subsection(Section::new("a", "A again")),
            Section::new("A", "A upper"),
            Section::new("a-2", "explicit a-2"),
        ]);
        assert_eq!(got, ["a", "a-2", "a-3", "a-2-2"]);
    }

    #[test]
    fn empty_id_falls_back_to_title_then_to_section() {
        let got = ids(vec![
            Section::new("", "Rating Check"),
            Section::new("!!", "§"),
            Section::new("", ""),
        ]);
        assert_eq!(got, ["rating-check", "section", "section-2"]);
    }

    #[test]
    fn reserved_page_ids_are_not_given_to_sections() {
        assert_eq!(
            ids(vec![Section::new("toc", "t"), Section::new("top", "t")]),
            ["toc-2", "top-2"]
        );
    }

    #[test]
    fn numbers_follow_the_tree() {
        let sections = vec![
            Section::new("a", "A")
                .with_subsection(Section::new("b", "B"))
                .with_subsection(Section::new("c", "C").with_subsection(Section::new("d", "D"))),
            Section::new("e", "E"),
        ];
        let tree = resolve(&sections);
        assert_eq!(tree[0].number, "1");
        assert_eq!(tree[0].children[1].number, "1.2");
        assert_eq!(tree[0].children[1].children[0].number, "1.2.1");
        assert_eq!(tree[1].number, "2");
    }
}
