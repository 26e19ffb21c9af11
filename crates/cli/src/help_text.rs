//! The `--help` text as people read it.
//!
//! clap takes an argument's or a command's help from its doc comment, and rustdoc reads the same
//! comment: a unit in brackets (`[s]`), a grammar's optional part (`bump[:H[:L]]`) or a
//! placeholder in angle brackets (`DIR/<scenario>`) would be a broken intra-doc link or an
//! unclosed HTML tag for rustdoc, so those comments write them escaped (`\[s\]`, `\<scenario\>`,
//! scripts/fix-doc-brackets.py). rustdoc renders the escapes plain; this removes them from every
//! help text of the command tree, so `--help` prints what it printed before.

use clap::builder::StyledStr;

/// The command tree with the markdown escapes of brackets removed from every help text.
pub fn unescaped(cmd: clap::Command) -> clap::Command {
    let about = plain(cmd.get_about());
    let long_about = plain(cmd.get_long_about());
    let mut cmd = cmd.mut_args(|a| {
        let help = plain(a.get_help());
        let long_help = plain(a.get_long_help());
        let a = match help {
            Some(h) => a.help(h),
            None => a,
        };
        match long_help {
            Some(h) => a.long_help(h),
            None => a,
        }
    });
    if let Some(h) = about {
        cmd = cmd.about(h);
    }
    if let Some(h) = long_about {
        cmd = cmd.long_about(h);
    }
    cmd.mut_subcommands(unescaped)
}

/// The text without its escapes, or `None` when it has none (left as clap built it).
fn plain(text: Option<&StyledStr>) -> Option<String> {
    let text = text?.to_string();
    let out = unescape(&text);
    (out != text).then_some(out)
}

/// `\[`, `\]`, `\<`, `\>` to `[`, `]`, `<`, `>`: the escapes scripts/fix-doc-brackets.py writes.
fn unescape(text: &str) -> String {
    text.replace("\\[", "[")
        .replace("\\]", "]")
        .replace("\\<", "<")
        .replace("\\>", ">")
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn all_help(cmd: &mut clap::Command, out: &mut String) {
        out.push_str(&cmd.render_long_help().to_string());
        out.push_str(&cmd.render_help().to_string());
        for s in cmd.get_subcommands_mut() {
            all_help(s, out);
        }
    }

    #[test]
    fn no_help_text_shows_an_escape() {
        let mut cmd = unescaped(crate::Cli::command());
        cmd.build();
        let mut text = String::new();
        all_help(&mut cmd, &mut text);
        for escape in ["\\[", "\\]", "\\<", "\\>"] {
            assert!(!text.contains(escape), "help shows {escape}");
        }
        // The escaped comments do reach the help: a unit and a grammar, as written.
        assert!(text.contains("[s]"), "a unit in brackets");
        assert!(text.contains("bump[:H[:L]]"), "the floor grammar");
        assert!(
            text.contains("DIR/<scenario>/run-<k>.mcap"),
            "a path placeholder"
        );
    }

    #[test]
    fn unescape_removes_only_the_bracket_escapes() {
        assert_eq!(
            unescape(r"Stroke \[m\], d\[mm\] = 5·V, DIR/\<k\>"),
            "Stroke [m], d[mm] = 5·V, DIR/<k>"
        );
        assert_eq!(unescape(r"a \n b"), r"a \n b");
    }
}
