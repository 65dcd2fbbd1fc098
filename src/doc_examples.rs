//! Every `batwing …` command line in a ```-fenced block of README.md or docs/*.md parses
//! against the CLI, so the documentation cannot drift from the flags. A part written in
//! brackets, `[--reset]`, is optional: it is parsed with the brackets dropped.

use std::path::{Path, PathBuf};

use clap::error::ErrorKind;
use clap::Parser;

use crate::Cli;

/// Splits a shell line into words (single and double quotes, backslash escapes), up to
/// the first unquoted `|`, `&`, `;`, `<`, `>` or a `#` that starts a word.
fn shell_words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    let mut in_word = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                in_word = true;
                for d in chars.by_ref() {
                    if d == '\'' {
                        break;
                    }
                    cur.push(d);
                }
            }
            '"' => {
                in_word = true;
                while let Some(d) = chars.next() {
                    match d {
                        '"' => break,
                        '\\' => {
                            if let Some(e) = chars.next() {
                                cur.push(e);
                            }
                        }
                        _ => cur.push(d),
                    }
                }
            }
            '\\' => {
                in_word = true;
                if let Some(e) = chars.next() {
                    cur.push(e);
                }
            }
            '|' | '&' | ';' | '<' | '>' => break,
            '#' if !in_word => break,
            c if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut cur));
                    in_word = false;
                }
            }
            c => {
                in_word = true;
                cur.push(c);
            }
        }
    }
    if in_word {
        words.push(cur);
    }
    words
}

/// The `batwing` command lines of a Markdown text: (line number, arguments after the
/// program name). Lines inside shell ``` fences whose command (after an optional `$ ` prompt and
/// `VAR=value` assignments) is `batwing` or a path ending in `/batwing`; a trailing `\`
/// continues a line.
fn examples(text: &str) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    // Inside a fence, and whether it is a shell block (no language, or sh, bash, shell,
    // console, zsh); a ```text or ```python block holds no command lines.
    let mut fence: Option<bool> = None;
    let mut pending: Option<(usize, String)> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(lang) = line.strip_prefix("```") {
            fence = match fence {
                Some(_) => None,
                None => Some(matches!(
                    lang.trim(),
                    "" | "sh" | "bash" | "shell" | "console" | "zsh"
                )),
            };
            pending = None;
            continue;
        }
        if fence != Some(true) {
            continue;
        }
        let (start, mut joined) = match pending.take() {
            Some((n, s)) => (n, s + " " + line),
            None => (i + 1, line.to_string()),
        };
        if joined.ends_with('\\') {
            joined.pop();
            pending = Some((start, joined));
            continue;
        }
        // Every command of a line joined by ; && || & |.
        for part in split_commands(&joined) {
            let words = shell_words(&part.replace(['[', ']'], " "));
            let mut w = words.iter().skip_while(|w| *w == "$" || is_assignment(w));
            let Some(program) = w.next() else { continue };
            if program == "batwing" || program.ends_with("/batwing") {
                out.push((start, w.cloned().collect()));
            }
        }
    }
    out
}

fn is_assignment(w: &str) -> bool {
    w.split_once('=').is_some_and(|(k, _)| {
        !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    })
}

/// Splits a shell line at unquoted `;`, `&`, `|` (so `a & b; c | d` gives four parts).
fn split_commands(line: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => {
                quote = None;
                cur.push(c);
            }
            (Some(_), c) => cur.push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                cur.push(c);
            }
            (None, ';' | '&' | '|') => parts.push(std::mem::take(&mut cur)),
            (None, '#') if cur.trim().is_empty() || cur.ends_with(' ') => break,
            (None, c) => cur.push(c),
        }
    }
    parts.push(cur);
    parts
}

/// The Markdown files that document the CLI: README.md and docs/*.md.
fn doc_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("README.md")];
    if let Ok(dir) = std::fs::read_dir(root.join("docs")) {
        let mut md: Vec<PathBuf> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "md"))
            .collect();
        md.sort();
        files.extend(md);
    }
    files
}

/// The examples of `text` that do not parse: "line N: batwing ARGS: the error".
fn failures(text: &str) -> Vec<String> {
    examples(text)
        .into_iter()
        .filter_map(|(line, args)| {
            let argv = std::iter::once("batwing".to_string()).chain(args.iter().cloned());
            match Cli::try_parse_from(argv) {
                Ok(_) => None,
                Err(e)
                    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) =>
                {
                    None
                }
                Err(e) => Some(format!(
                    "line {line}: batwing {}: {}",
                    args.join(" "),
                    e.to_string().lines().next().unwrap_or("")
                )),
            }
        })
        .collect()
}

#[test]
fn every_documented_command_line_parses() {
    let mut bad = Vec::new();
    let mut count = 0;
    for f in doc_files() {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        count += examples(&text).len();
        for e in failures(&text) {
            bad.push(format!("{}: {e}", f.display()));
        }
    }
    assert!(
        count > 0,
        "no `batwing …` example found in README.md or docs/"
    );
    assert!(
        bad.is_empty(),
        "examples that no longer parse:\n{}",
        bad.join("\n")
    );
}

#[test]
fn a_wrong_flag_in_an_example_is_caught() {
    let text = "intro\n```bash\nbatwing trim --speed 5   # fine\n$ ./target/release/batwing trim --sped 5\nRUST_LOG=debug batwing sweep --speeds -1,5 \\\n  --out d & batwing cycle\nbatwing bridge estop --id r [--reset]\n```\nbatwing not-in-a-fence --x\n```text\nbatwing (src/: a diagram) ──> model\n```\n";
    let ex = examples(text);
    assert_eq!(
        ex.iter().map(|e| e.0).collect::<Vec<_>>(),
        vec![3, 4, 5, 5, 7],
        "{ex:?}"
    );
    assert_eq!(ex[2].1, ["sweep", "--speeds", "-1,5", "--out", "d"]);
    let bad = failures(text);
    // --sped is unknown; `cycle` lacks --speed; the rest parse.
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(
        bad[0].starts_with("line 4: batwing trim --sped 5"),
        "{bad:?}"
    );
    assert!(bad[1].starts_with("line 5: batwing cycle"), "{bad:?}");
}
