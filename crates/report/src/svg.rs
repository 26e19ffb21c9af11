//! Inlining an SVG document into HTML.

use std::ops::Range;

/// Why an SVG document cannot be inlined into the page.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SvgError {
    /// The text has no `<svg` element at all.
    #[error("not an SVG document: no <svg> element")]
    NoSvgElement,
    /// Something other than an XML declaration, a doctype, a comment or
    /// whitespace comes before the `<svg>` root element.
    #[error("not an SVG document: content before the <svg> root element")]
    ContentBeforeRoot,
    /// A declaration, comment, doctype or tag is not terminated.
    #[error("malformed SVG: unterminated {0}")]
    Unterminated(&'static str),
    /// The `<svg>` root element has no matching `</svg>`.
    #[error("malformed SVG: the <svg> element is not closed")]
    Unclosed,
    /// The SVG contains something that would run code: a `<script>` or
    /// `<foreignObject>` element or an `on…` event handler attribute.
    #[error("SVG contains {0}, which a report does not inline")]
    Forbidden(String),
    /// The SVG refers to something outside itself (a `href`/`src` that is
    /// neither `#fragment` nor `data:`, a `url(…)` likewise, an `@import`, an
    /// `http:`/`https:`/`file:`/`javascript:` value).
    #[error("SVG refers to an external resource: {0}")]
    ExternalReference(String),
}

/// Prepares an SVG document for inlining into HTML and returns the `<svg>`
/// element as text.
///
/// - Whitespace, a byte-order mark, the `<?xml …?>` declaration, a
///   `<!DOCTYPE …>` and comments before the root are dropped; anything else
///   before the root is [`SvgError::ContentBeforeRoot`].
/// - The `<svg>` root element is kept up to its matching `</svg>` (nested
///   `<svg>` elements are counted); anything after it is dropped.
/// - `xmlns` and `xmlns:…` attributes are removed: in HTML the parser places
///   inline SVG in the SVG namespace itself, and the namespace names are
///   `http://` strings a self-contained page should not carry.
/// - Scripts (`<script>`, `<foreignObject>`, `on…` attributes) and external
///   references are rejected, see [`SvgError`]. `href="#id"`, `url(#id)` and
///   `data:` values (plotters embeds bitmaps that way) are allowed.
///
/// Element ids inside the SVG are not rewritten; two inlined figures that use
/// the same id (plotters' SVG backend uses none) would share it.
///
/// ```
/// let svg = "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\"><rect width=\"5\" height=\"5\"/></svg>\n";
/// assert_eq!(
///     sdu_report::inline_svg(svg)?,
///     "<svg width=\"10\" height=\"10\"><rect width=\"5\" height=\"5\"/></svg>"
/// );
/// assert!(sdu_report::inline_svg("<p>not a figure</p>").is_err());
/// # Ok::<(), sdu_report::SvgError>(())
/// ```
pub fn inline_svg(svg: &str) -> Result<String, SvgError> {
    let start = skip_prologue(svg)?;
    let doc = &svg[start..];
    let mut removals = Vec::new();
    let end = scan_root(doc, &mut removals)?;
    let mut out = String::with_capacity(end);
    let mut pos = 0;
    for r in removals {
        out.push_str(&doc[pos..r.start]);
        pos = r.end;
    }
    out.push_str(&doc[pos..end]);
    Ok(out)
}

/// Byte index of `pat` in `s` at or after `from`.
fn find_from(s: &str, from: usize, pat: &str) -> Option<usize> {
    s.get(from..)?.find(pat).map(|i| i + from)
}

fn starts_with_ci(s: &[u8], at: usize, pat: &[u8]) -> bool {
    s.get(at..at + pat.len())
        .is_some_and(|w| w.eq_ignore_ascii_case(pat))
}

fn is_svg_start(b: &[u8], at: usize) -> bool {
    b.get(at..at + 4) == Some(b"<svg".as_slice())
        && b.get(at + 4)
            .is_none_or(|c| c.is_ascii_whitespace() || *c == b'>' || *c == b'/')
}

/// Whether `b` has an `<svg` start tag anywhere.
fn has_svg_start(b: &[u8]) -> bool {
    (0..b.len()).any(|at| is_svg_start(b, at))
}

/// Index of the `<svg` root element, after the prologue.
fn skip_prologue(s: &str) -> Result<usize, SvgError> {
    let b = s.as_bytes();
    let mut i = if s.starts_with('\u{feff}') { 3 } else { 0 };
    loop {
        while b.get(i).is_some_and(u8::is_ascii_whitespace) {
            i += 1;
        }
        if is_svg_start(b, i) {
            return Ok(i);
        } else if starts_with_ci(b, i, b"<?") {
            i = find_from(s, i + 2, "?>").ok_or(SvgError::Unterminated("XML declaration"))? + 2;
        } else if starts_with_ci(b, i, b"<!--") {
            i = find_from(s, i + 4, "-->").ok_or(SvgError::Unterminated("comment"))? + 3;
        } else if starts_with_ci(b, i, b"<!DOCTYPE") {
            i = skip_doctype(b, i).ok_or(SvgError::Unterminated("doctype"))?;
        } else if has_svg_start(b) {
            return Err(SvgError::ContentBeforeRoot);
        } else {
            return Err(SvgError::NoSvgElement);
        }
    }
}

/// Index after the `>` that ends the doctype at `i` (internal subset and
/// quoted strings skipped).
fn skip_doctype(b: &[u8], mut i: usize) -> Option<usize> {
    let mut bracket = 0_usize;
    let mut quote = None;
    while let Some(&c) = b.get(i) {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(c),
            (None, b'[') => bracket += 1,
            (None, b']') => bracket = bracket.saturating_sub(1),
            (None, b'>') if bracket == 0 => return Some(i + 1),
            _ => {}
        }
        i += 1;
    }
    None
}

/// SVG element names (lowercase) that a report inlines: static graphics only.
/// Anything else — `script`, `foreignObject`, the animation elements, and any
/// HTML element name, which would make the HTML parser leave the SVG — is
/// rejected. Prefixed names (`sodipodi:namedview`) are allowed: the HTML
/// parser treats them as unknown SVG elements.
const SVG_ELEMENTS: &[&str] = &[
    "a",
    "circle",
    "clippath",
    "defs",
    "desc",
    "ellipse",
    "feblend",
    "fecolormatrix",
    "fecomponenttransfer",
    "fecomposite",
    "feconvolvematrix",
    "fediffuselighting",
    "fedisplacementmap",
    "fedistantlight",
    "fedropshadow",
    "feflood",
    "fefunca",
    "fefuncb",
    "fefuncg",
    "fefuncr",
    "fegaussianblur",
    "feimage",
    "femerge",
    "femergenode",
    "femorphology",
    "feoffset",
    "fepointlight",
    "fespecularlighting",
    "fespotlight",
    "fetile",
    "feturbulence",
    "filter",
    "g",
    "image",
    "line",
    "lineargradient",
    "marker",
    "mask",
    "metadata",
    "path",
    "pattern",
    "polygon",
    "polyline",
    "radialgradient",
    "rect",
    "stop",
    "style",
    "svg",
    "switch",
    "symbol",
    "text",
    "textpath",
    "title",
    "tspan",
    "use",
    "view",
];

fn check_element(name: &str) -> Result<(), SvgError> {
    let lname = name.to_ascii_lowercase();
    if SVG_ELEMENTS.contains(&lname.as_str()) || (lname.contains(':') && !lname.starts_with(':')) {
        Ok(())
    } else if lname == "script" || lname == "foreignobject" {
        Err(SvgError::Forbidden(format!("a <{name}> element")))
    } else {
        Err(SvgError::Forbidden(format!(
            "a <{}> element, which is not static SVG",
            shorten(name)
        )))
    }
}

/// Walks the document from the root `<svg` and returns the index just after
/// the root's end; records what to remove (namespace attributes, comments,
/// processing instructions, declarations) and rejects what [`inline_svg`]
/// rejects. Tags are split where the HTML tokenizer splits them, and what the
/// two might read differently (comments and the like) is removed.
fn scan_root(doc: &str, removals: &mut Vec<Range<usize>>) -> Result<usize, SvgError> {
    let b = doc.as_bytes();
    let mut i = 0;
    let mut depth = 0_usize;
    let mut in_style = false;
    loop {
        if i >= b.len() {
            return Err(SvgError::Unclosed);
        }
        if b[i] != b'<' {
            let next = find_from(doc, i, "<").unwrap_or(b.len());
            if in_style {
                check_value(&doc[i..next])?;
            }
            i = next;
        } else if starts_with_ci(b, i, b"<!--") {
            let end = find_from(doc, i + 4, "-->").ok_or(SvgError::Unterminated("comment"))? + 3;
            removals.push(i..end);
            i = end;
        } else if starts_with_ci(b, i, b"<![CDATA[") {
            let end =
                find_from(doc, i + 9, "]]>").ok_or(SvgError::Unterminated("CDATA section"))?;
            if in_style {
                check_value(&doc[i + 9..end])?;
            }
            i = end + 3;
        } else if starts_with_ci(b, i, b"<?") || starts_with_ci(b, i, b"<!") {
            let end = find_from(doc, i + 2, ">").ok_or(SvgError::Unterminated("declaration"))? + 1;
            removals.push(i..end);
            i = end;
        } else if starts_with_ci(b, i, b"</") {
            let end = find_from(doc, i + 2, ">").ok_or(SvgError::Unterminated("end tag"))? + 1;
            if !b.get(i + 2).is_some_and(u8::is_ascii_alphabetic) {
                // `</>` or `</ …>`: the HTML tokenizer drops it; so do we.
                removals.push(i..end);
                i = end;
                continue;
            }
            let name_end = doc[i + 2..end]
                .find(|c: char| c.is_ascii_whitespace() || c == '/' || c == '>')
                .map_or(end, |k| i + 2 + k);
            let name = &doc[i + 2..name_end];
            check_element(name)?;
            i = end;
            in_style = false;
            depth = depth.saturating_sub(1);
            if depth == 0 {
                if !name.eq_ignore_ascii_case("svg") {
                    return Err(SvgError::Unclosed);
                }
                return Ok(i);
            }
        } else if b.get(i + 1).is_some_and(u8::is_ascii_alphabetic) {
            let tag = scan_start_tag(doc, i, removals)?;
            i = tag.end;
            if !tag.self_closing {
                depth += 1;
                in_style = tag.name.eq_ignore_ascii_case("style");
            } else if depth == 0 {
                // A self-closing root: `<svg …/>`.
                return Ok(i);
            }
        } else {
            // A lone `<` in text: not well-formed XML, text to the HTML parser.
            i += 1;
        }
    }
}

struct StartTag<'a> {
    name: &'a str,
    end: usize,
    self_closing: bool,
}

/// Parses the start tag at `at` (which is `<` followed by a letter).
fn scan_start_tag<'a>(
    doc: &'a str,
    at: usize,
    removals: &mut Vec<Range<usize>>,
) -> Result<StartTag<'a>, SvgError> {
    let b = doc.as_bytes();
    let unterminated = SvgError::Unterminated("start tag");
    let is_tag_name_end = |c: u8| c.is_ascii_whitespace() || c == b'>' || c == b'/';
    let is_name_end = |c: u8| is_tag_name_end(c) || c == b'=';
    let mut i = at + 1;
    while b.get(i).is_some_and(|c| !is_tag_name_end(*c)) {
        i += 1;
    }
    let name = &doc[at + 1..i];
    check_element(name)?;
    loop {
        let attr_start = i;
        while b.get(i).is_some_and(u8::is_ascii_whitespace) {
            i += 1;
        }
        match b.get(i) {
            None => return Err(unterminated),
            Some(b'>') => {
                return Ok(StartTag {
                    name,
                    end: i + 1,
                    self_closing: false,
                });
            }
            Some(b'/') if b.get(i + 1) == Some(&b'>') => {
                return Ok(StartTag {
                    name,
                    end: i + 2,
                    self_closing: true,
                });
            }
            Some(b'/' | b'=') => {
                i += 1;
                continue;
            }
            Some(_) => {}
        }
        let name_start = i;
        while b.get(i).is_some_and(|c| !is_name_end(*c)) {
            i += 1;
        }
        let attr = &doc[name_start..i];
        let mut j = i;
        while b.get(j).is_some_and(u8::is_ascii_whitespace) {
            j += 1;
        }
        let mut value = "";
        if b.get(j) == Some(&b'=') {
            j += 1;
            while b.get(j).is_some_and(u8::is_ascii_whitespace) {
                j += 1;
            }
            match b.get(j) {
                Some(&q @ (b'"' | b'\'')) => {
                    let close = find_from(doc, j + 1, if q == b'"' { "\"" } else { "'" })
                        .ok_or(SvgError::Unterminated("attribute value"))?;
                    value = &doc[j + 1..close];
                    j = close + 1;
                }
                Some(_) => {
                    let v0 = j;
                    while b
                        .get(j)
                        .is_some_and(|c| !c.is_ascii_whitespace() && *c != b'>')
                    {
                        j += 1;
                    }
                    value = &doc[v0..j];
                }
                None => return Err(unterminated),
            }
            i = j;
        }
        check_attribute(attr, value)?;
        let lattr = attr.to_ascii_lowercase();
        if lattr == "xmlns" || lattr.starts_with("xmlns:") {
            removals.push(attr_start..i);
        }
    }
}

fn check_attribute(name: &str, value: &str) -> Result<(), SvgError> {
    let lname = name.to_ascii_lowercase();
    if lname == "xmlns" || lname.starts_with("xmlns:") {
        // Removed, not checked: a namespace name is not fetched.
        return Ok(());
    }
    if lname.starts_with("on") {
        return Err(SvgError::Forbidden(format!(
            "an event handler attribute ({name})"
        )));
    }
    if lname == "src" || lname == "href" || lname.ends_with(":href") {
        let v = value.trim_start();
        if !(v.starts_with('#') || starts_with_ci(v.as_bytes(), 0, b"data:")) {
            return Err(SvgError::ExternalReference(format!(
                "{name}=\"{}\"",
                shorten(value)
            )));
        }
    }
    check_value(value)
}

/// Rejects external references in an attribute value or CSS text.
fn check_value(value: &str) -> Result<(), SvgError> {
    let lower = value.to_ascii_lowercase();
    for scheme in ["http:", "https:", "file:", "javascript:", "@import"] {
        if lower.contains(scheme) {
            return Err(SvgError::ExternalReference(shorten(value)));
        }
    }
    let mut from = 0;
    while let Some(at) = find_from(&lower, from, "url(") {
        let target = lower[at + 4..]
            .trim_start_matches(|c: char| c.is_whitespace() || c == '"' || c == '\'');
        if !(target.starts_with('#') || target.starts_with("data:")) {
            return Err(SvgError::ExternalReference(shorten(&value[at..])));
        }
        from = at + 4;
    }
    Ok(())
}

/// At most 60 characters of `s`, for error messages.
fn shorten(s: &str) -> String {
    const MAX: usize = 60;
    match s.char_indices().nth(MAX) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLOTTERS_LIKE: &str = "<svg width=\"800\" height=\"600\" viewBox=\"0 0 800 600\" xmlns=\"http://www.w3.org/2000/svg\">\n<rect x=\"0\" y=\"0\" width=\"800\" height=\"600\" opacity=\"1\" fill=\"#FFFFFF\" stroke=\"none\"/>\n<text x=\"400\" y=\"20\" dy=\"0.76em\" text-anchor=\"middle\" font-family=\"DejaVu Sans\" font-size=\"24\" opacity=\"1\" fill=\"#000000\">\nBody heave &amp; pitch\n</text>\n<polyline fill=\"none\" opacity=\"1\" stroke=\"#0000FF\" stroke-width=\"2\" points=\"10,10 20,20 \"/>\n</svg>\n";

    #[test]
    fn keeps_a_plotters_document_without_the_namespace() {
        let out = inline_svg(PLOTTERS_LIKE).expect("inlines");
        assert!(out.starts_with("<svg width=\"800\" height=\"600\" viewBox=\"0 0 800 600\">"));
        assert!(out.ends_with("</svg>"));
        assert!(!out.contains("xmlns"));
        assert!(!out.contains("http"));
        assert!(out.contains("Body heave &amp; pitch"));
        assert!(out.contains("<polyline"));
    }

    #[test]
    fn strips_declaration_doctype_comments_and_bom() {
        let doc = format!(
            "\u{feff}<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n\
             <!-- made by plotters -->\n\
             <!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\" [ <!ENTITY x \"y>\"> ]>\n\
             {PLOTTERS_LIKE}"
        );
        let out = inline_svg(&doc).expect("inlines");
        assert!(out.starts_with("<svg "), "{out}");
        assert!(!out.contains("<?xml"));
        assert!(!out.contains("DOCTYPE"));
        assert!(!out.contains("plotters -->"));
    }

    #[test]
    fn removes_every_namespace_declaration() {
        let out = inline_svg(
            "<svg xmlns='http://www.w3.org/2000/svg' xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
             xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" width=\"4\"><use xlink:href=\"#a\"/></svg>",
        )
        .expect("inlines");
        assert_eq!(out, "<svg width=\"4\"><use xlink:href=\"#a\"/></svg>");
    }

    #[test]
    fn counts_nested_svg_elements_and_drops_trailing_content() {
        let out =
            inline_svg("<svg><svg><g/></svg><g/></svg>\n<!-- end -->trailing").expect("inlines");
        assert_eq!(out, "<svg><svg><g/></svg><g/></svg>");
    }

    #[test]
    fn removes_comments_and_processing_instructions_inside() {
        // The HTML parser ends a comment at `--!>`: removing the whole comment
        // leaves nothing for it to read differently.
        let out =
            inline_svg("<svg><!-- a --!> <img src=x> --><?pi x?><!x><g/></svg>").expect("inlines");
        assert_eq!(out, "<svg><g/></svg>");
        // A processing instruction ends at the first `>`, as in HTML.
        assert!(matches!(
            inline_svg("<svg><?pi > <img src=y> ?></svg>"),
            Err(SvgError::Forbidden(_))
        ));
    }

    #[test]
    fn accepts_prefixed_elements() {
        assert!(inline_svg("<svg><sodipodi:namedview id=\"n\"/></svg>").is_ok());
    }

    #[test]
    fn accepts_a_self_closing_root() {
        assert_eq!(
            inline_svg("<svg width=\"1\"/>"),
            Ok("<svg width=\"1\"/>".to_owned())
        );
    }

    #[test]
    fn allows_fragment_and_data_references() {
        let doc = "<svg><defs><linearGradient id=\"g\"/></defs>\
                   <rect fill=\"url(#g)\" style=\"fill: url( '#g' )\"/>\
                   <image href=\"data:png;base64,AAAA\"/><use href=\"#g\"/></svg>";
        assert!(inline_svg(doc).is_ok());
    }

    #[test]
    fn rejects_text_without_svg() {
        assert_eq!(inline_svg(""), Err(SvgError::NoSvgElement));
        assert_eq!(inline_svg("hello"), Err(SvgError::NoSvgElement));
        assert_eq!(inline_svg("<svgx></svgx>"), Err(SvgError::NoSvgElement));
        assert_eq!(
            inline_svg("<html><svg></svg></html>"),
            Err(SvgError::ContentBeforeRoot)
        );
    }

    #[test]
    fn rejects_malformed_documents() {
        assert_eq!(inline_svg("<svg><g>"), Err(SvgError::Unclosed));
        assert_eq!(
            inline_svg("<svg width=\"3"),
            Err(SvgError::Unterminated("attribute value"))
        );
        assert_eq!(inline_svg("<svg"), Err(SvgError::Unterminated("start tag")));
        assert_eq!(
            inline_svg("<svg><g></p></svg>"),
            Err(SvgError::Forbidden(
                "a <p> element, which is not static SVG".into()
            ))
        );
        assert_eq!(
            inline_svg("<svg><g></g></g></svg>"),
            Err(SvgError::Unclosed)
        );
        assert_eq!(
            inline_svg("<svg "),
            Err(SvgError::Unterminated("start tag"))
        );
        assert_eq!(
            inline_svg("<?xml version=\"1.0\""),
            Err(SvgError::Unterminated("XML declaration"))
        );
        assert_eq!(
            inline_svg("<svg><!-- x"),
            Err(SvgError::Unterminated("comment"))
        );
    }

    #[test]
    fn rejects_scripts() {
        for doc in [
            "<svg><script>alert(1)</script></svg>",
            "<svg><SCRIPT>alert(1)</SCRIPT></svg>",
            "<svg onload=\"alert(1)\"></svg>",
            "<svg><foreignObject><img src=\"x\"/></foreignObject></svg>",
            "<svg><p>breaks out of SVG in HTML</p></svg>",
            "<svg><font color=\"red\">x</font></svg>",
            "<svg><set attributeName=\"href\" to=\"x\"/></svg>",
            "<svg><rect=x/></svg>",
        ] {
            assert!(
                matches!(inline_svg(doc), Err(SvgError::Forbidden(_))),
                "{doc}"
            );
        }
    }

    #[test]
    fn rejects_external_references() {
        for doc in [
            "<svg><image href=\"https://example.invalid/a.png\"/></svg>",
            "<svg><image xlink:href=\"a.png\"/></svg>",
            "<svg><use href=\"other.svg#a\"/></svg>",
            "<svg><rect fill=\"url(other.svg#g)\"/></svg>",
            "<svg><rect style=\"fill:url( 'http://x/y' )\"/></svg>",
            "<svg><style>@import 'x.css';</style></svg>",
            "<svg><style><![CDATA[ rect { fill: url(p.svg#a) } ]]></style></svg>",
            "<svg><a href=\"javascript:alert(1)\"><g/></a></svg>",
        ] {
            assert!(
                matches!(inline_svg(doc), Err(SvgError::ExternalReference(_))),
                "{doc}: {:?}",
                inline_svg(doc)
            );
        }
    }

    #[test]
    fn urls_in_plain_svg_text_are_only_text() {
        assert!(inline_svg("<svg><text>see http://x</text></svg>").is_ok());
    }

    #[test]
    fn never_panics_on_odd_input() {
        let samples = [
            "<",
            "<svg",
            "<svg/",
            "<svg>",
            "<svg><",
            "<svg></",
            "<svg><a b",
            "<svg><a b=",
            "<svg><a b='",
            "<svg>ü<ä/>€</svg>",
            "<!DOCTYPE",
            "<!--",
            "\u{feff}",
            "<svg\u{a0}>",
            "<svg a=ü>é</svg>",
            "<svg><![CDATA[",
            "<svg><?pi",
            "<svg><!x",
        ];
        for s in samples {
            let _ = inline_svg(s);
            for cut in 0..s.len() {
                if let Some(prefix) = s.get(..cut) {
                    let _ = inline_svg(prefix);
                }
            }
        }
    }

    #[test]
    fn shortens_long_values_on_a_char_boundary() {
        let long = "ü".repeat(100);
        let s = shorten(&long);
        assert_eq!(s.chars().count(), 61);
        assert!(s.ends_with('…'));
    }
}
