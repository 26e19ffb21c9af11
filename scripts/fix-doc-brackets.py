#!/usr/bin/env python3
"""Escape the unit brackets and placeholders in doc comments that rustdoc reads as links or tags.

A doc comment writes a unit in brackets, `/// Stroke [m].`, and a path pattern in angle
brackets, `/// DIR/<scenario>/run-<k>.mcap`. For rustdoc, `[m]` is an intra-doc link to an item
`m` (a `broken_intra_doc_links` warning, an error under `RUSTDOCFLAGS="-D warnings"`) and
`<scenario>` an unclosed HTML tag. The markdown escapes `\\[m\\]` and `\\<scenario\\>` render as
the same text, so this script writes those. The texts that are read outside rustdoc are unescaped
where they are read, so what a person sees is unchanged:
- the parameter derive (`crates/params-derive`, `doc_of`) for the schema, `sdu config schema`
  and `config show`;
- the CLI (`crates/cli/src/help_text.rs`) for the `--help` text clap takes from doc comments.

What is escaped, in the prose of `///` and `//!` comments (never inside `code`, fenced or
indented code blocks):
- `[X]` where X is one word that names a unit or a count (UNITS below) or is a number, and the
  brackets are not a link already (`[X](..)`, `[X][..]`, `[X]: ..`) nor escaped;
- `<x>` where x is a lower-case placeholder name that is no HTML element;
- every bracket of a grammar word with optional parts, `bump[:H[:L]]`.
Any other one-word `[X]` is left alone (it may be a real intra-doc link) and listed with
`--verbose`; `cargo doc` with `-D warnings` tells whether it resolves.

Re-runnable: it changes nothing already escaped. Usage:
    scripts/fix-doc-brackets.py [--check] [--verbose] [PATH ...]   (default PATH: crates)
--check writes nothing and exits 1 when a file would change (for a pre-merge check).
"""

import argparse
import pathlib
import re
import subprocess
import sys

# Units and counts written in brackets after a quantity. One word each: a bracket text with
# `/`, `·`, `%` or a space (`[m/s]`, `[N·m]`) is no intra-doc link for rustdoc and needs nothing.
UNITS = {
    # SI and derived
    "m", "mm", "cm", "km", "s", "ms", "us", "µs", "ns", "min", "h",
    "kg", "g", "N", "kN", "Pa", "kPa", "MPa", "bar", "J", "kJ", "W", "kW",
    "V", "mV", "A", "mA", "Ω", "K", "Hz", "kHz", "rad", "deg", "rpm",
    "m²", "m³", "mm²", "mm³", "l", "cc",
    # counts
    "bytes", "bits", "steps", "samples", "cycles", "counts", "px", "words", "registers",
}

# HTML elements rustdoc should keep reading as HTML (a placeholder never has these names).
HTML = {
    "a", "b", "i", "p", "br", "hr", "em", "code", "pre", "sub", "sup", "span", "div", "img",
    "table", "thead", "tbody", "tr", "td", "th", "ul", "ol", "li", "details", "summary",
    "strong", "small", "kbd", "var", "dl", "dt", "dd", "h1", "h2", "h3", "h4", "h5", "h6",
}

DOC = re.compile(r"^(\s*//[/!])(?!/)(.*)$")
BRACKET = re.compile(r"(?<![\\\]])\[(\w+)\](?![(\[])")
PLACEHOLDER = re.compile(r"(?<![\\\w])<([a-z][a-z0-9_-]*)>")
GRAMMAR = re.compile(r"\S*(?<!\\)\[:\S*")
UNESCAPED_BRACKET = re.compile(r"(?<!\\)([\[\]])")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
FENCE = re.compile(r"^\s*(```|~~~)")


def fix_prose(text, leftovers, where):
    """Escape in one line of doc prose, outside its code spans."""
    out = []
    pos = 0
    for m in CODE_SPAN.finditer(text):
        out.append(fix_plain(text[pos : m.start()], leftovers, where, at_start=(pos == 0)))
        out.append(m.group(0))
        pos = m.end()
    out.append(fix_plain(text[pos:], leftovers, where, at_start=(pos == 0)))
    return "".join(out)


def fix_plain(text, leftovers, where, at_start):
    def bracket(m):
        word = m.group(1)
        # `[X]: url` at the start of a line is a link reference definition.
        if at_start and text[: m.start()].strip() == "" and text[m.end() : m.end() + 1] == ":":
            return m.group(0)
        if word in UNITS or word.isdigit():
            return "\\[" + word + "\\]"
        leftovers.append(f"{where}: [{word}]")
        return m.group(0)

    def placeholder(m):
        name = m.group(1)
        if name in HTML:
            return m.group(0)
        return "\\<" + name + "\\>"

    text = GRAMMAR.sub(lambda m: UNESCAPED_BRACKET.sub(r"\\\1", m.group(0)), text)
    text = BRACKET.sub(bracket, text)
    # A closing tag `</x>` is real HTML; only an opening-only placeholder is escaped.
    return PLACEHOLDER.sub(placeholder, text)


def fix_file(path, name, leftovers):
    lines = path.read_text(encoding="utf-8").split("\n")
    in_fence = False
    prev_blank = True
    prev_code = False
    prefix_of_block = None
    for i, line in enumerate(lines):
        m = DOC.match(line)
        if not m:
            in_fence = False
            prev_blank = True
            prev_code = False
            prefix_of_block = None
            continue
        prefix, body = m.group(1), m.group(2)
        if prefix != prefix_of_block:
            in_fence = False
            prev_blank = True
            prev_code = False
            prefix_of_block = prefix
        content = body[1:] if body.startswith(" ") else body
        if FENCE.match(content):
            in_fence = not in_fence
            prev_blank = False
            continue
        if in_fence:
            continue
        if content.strip() == "":
            prev_blank = True
            continue
        # An indented code block: four spaces after a blank line (or after such a line).
        if content.startswith("    ") and (prev_blank or prev_code):
            prev_code = True
            prev_blank = False
            continue
        prev_code = False
        prev_blank = False
        fixed = fix_prose(body, leftovers, f"{name}:{i + 1}")
        if fixed != body:
            lines[i] = prefix + fixed
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("paths", nargs="*", default=["crates"])
    ap.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file would change")
    ap.add_argument("--verbose", action="store_true", help="list the one-word brackets left alone")
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    files = subprocess.run(
        ["git", "ls-files", "-z", "--", *[p if p.endswith(".rs") else f"{p}/*.rs" for p in args.paths]],
        cwd=root,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split("\0")
    changed = []
    leftovers = []
    for name in filter(None, files):
        path = root / name
        old = path.read_text(encoding="utf-8")
        new = fix_file(path, name, leftovers)
        if new != old:
            changed.append(name)
            if not args.check:
                path.write_text(new, encoding="utf-8")
    verb = "would change" if args.check else "changed"
    print(f"fix-doc-brackets: {verb} {len(changed)} file(s)")
    for name in changed:
        print(f"  {name}")
    if args.verbose:
        for line in leftovers:
            print(f"  left alone: {line}")
    return 1 if args.check and changed else 0


if __name__ == "__main__":
    sys.exit(main())
