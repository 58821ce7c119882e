//! Reading a keyword deck into keywords and cards.
//!
//! Rules (see the keyword reference notes): `*` in column 1 starts a keyword, `$` a comment line (anywhere,
//! also inside data blocks); text after the keyword name (`*ELEMENT_SOLID (ten nodes format)`) is a hint;
//! keywords are case-insensitive; `*KEYWORD LONG=Y` or a `+` suffix selects long format, `-` forces standard.
//! `*INCLUDE` files are read in place, relative to the including file, then to the directories named by
//! `*INCLUDE_PATH` (and `*INCLUDE_PATH_RELATIVE`); include cycles are an error. Files may lack `*KEYWORD`,
//! `*END` or a final newline. `*END` ends the file it is in.

use std::path::{Path, PathBuf};

use super::cards::{Card, Keyword};
use crate::error::{PrepostError, Result};

/// A whole deck, includes expanded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Deck {
    /// Keywords in reading order.
    pub keywords: Vec<Keyword>,
    /// Numeric `*PARAMETER` values by upper-case name (for `&name` fields).
    pub params: super::fields::Params,
}

impl Deck {
    /// The line after `*TITLE`, trimmed (empty if there is none).
    pub fn title(&self) -> String {
        self.keywords
            .iter()
            .find(|k| k.name == "TITLE")
            .and_then(|k| k.cards.first())
            .map(|c| c.text.trim().to_string())
            .unwrap_or_default()
    }

    /// Keywords whose name is `name` or starts with `name_` (options such as `_TITLE`).
    pub fn find<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Keyword> + 'a {
        self.keywords.iter().filter(move |k| {
            k.name == name || (k.name.starts_with(name) && k.name[name.len()..].starts_with('_'))
        })
    }
}

/// Reads `path` and everything it includes.
pub fn read_deck(path: &Path) -> Result<Deck> {
    read_deck_with(path, &[])
}

/// Reads `path` and everything it includes, looking for included files also in `search` (after the
/// including file's folder and before the `*INCLUDE_PATH` folders of the deck).
pub fn read_deck_with(path: &Path, search_paths: &[PathBuf]) -> Result<Deck> {
    let mut deck = Deck::default();
    let mut search = search_paths.to_vec();
    let mut stack = Vec::new();
    let mut long = false;
    read_into(path, &mut deck, &mut search, &mut stack, &mut long)?;
    deck.params = super::fields::read_parameters(&deck.keywords)?;
    Ok(deck)
}

const MAX_INCLUDE_DEPTH: usize = 32;

fn read_into(
    path: &Path,
    deck: &mut Deck,
    search: &mut Vec<PathBuf>,
    stack: &mut Vec<PathBuf>,
    long_default: &mut bool,
) -> Result<()> {
    let canon = path.canonicalize().map_err(|e| PrepostError::io(path, e))?;
    if stack.contains(&canon) {
        return Err(PrepostError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: "include cycle: this file includes itself".into(),
        });
    }
    if stack.len() >= MAX_INCLUDE_DEPTH {
        return Err(PrepostError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: format!("includes nested deeper than {MAX_INCLUDE_DEPTH}"),
        });
    }
    let bytes = std::fs::read(path).map_err(|e| PrepostError::io(path, e))?;
    let text = String::from_utf8_lossy(&bytes);
    let dir = path.parent().map(|p| p.to_path_buf()).unwrap_or_default();
    stack.push(canon);
    let mut current: Option<Keyword> = None;
    let flush = |current: &mut Option<Keyword>, deck: &mut Deck| {
        if let Some(k) = current.take() {
            deck.keywords.push(k);
        }
    };
    for (k, raw) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = raw.trim_end_matches('\r');
        if line.starts_with('$') {
            continue;
        }
        if let Some(rest) = line.strip_prefix('*') {
            flush(&mut current, deck);
            let mut words = rest.split_whitespace();
            let word = words.next().unwrap_or("");
            let mut name = word.to_ascii_uppercase();
            let mut long = *long_default;
            // `*NODE +` (a separate `+` word) is taken like `*NODE+`
            match words.next() {
                Some("+") => name.push('+'),
                Some("-") => name.push('-'),
                _ => {}
            }
            if let Some(n) = name.strip_suffix('+') {
                name = n.to_string();
                long = true;
            } else if let Some(n) = name.strip_suffix('-') {
                name = n.to_string();
                long = false;
            }
            if name == "KEYWORD" {
                let upper = rest.to_ascii_uppercase();
                if upper.contains("LONG=Y") || upper.contains("LONG=S") {
                    *long_default = true;
                    long = true;
                }
            }
            if name == "END" {
                break;
            }
            current = Some(Keyword {
                name,
                long,
                file: path.to_path_buf(),
                line: line_no,
                cards: Vec::new(),
            });
            continue;
        }
        let Some(kw) = current.as_mut() else {
            // text before the first keyword is ignored (LS-DYNA does the same before *KEYWORD)
            continue;
        };
        let is_include = kw.name == "INCLUDE";
        let is_path = kw.name == "INCLUDE_PATH" || kw.name == "INCLUDE_PATH_RELATIVE";
        if is_include && !line.trim().is_empty() {
            let file = line.trim().to_string();
            let target = resolve_include(&dir, search, &file).ok_or_else(|| PrepostError::Parse {
                path: path.to_path_buf(),
                line: line_no,
                message: format!(
                    "*INCLUDE `{file}` not found (looked beside this file and in {} *INCLUDE_PATH folder(s))",
                    search.len()
                ),
            })?;
            flush(&mut current, deck);
            read_into(&target, deck, search, stack, long_default)?;
            continue;
        }
        if is_path && !line.trim().is_empty() {
            let p = PathBuf::from(line.trim());
            search.push(if p.is_absolute() { p } else { dir.join(p) });
        }
        kw.cards.push(Card {
            file: path.to_path_buf(),
            line: line_no,
            text: line.to_string(),
        });
    }
    flush(&mut current, deck);
    stack.pop();
    Ok(())
}

fn resolve_include(dir: &Path, search: &[PathBuf], name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(name);
    if p.is_absolute() {
        return p.is_file().then_some(p);
    }
    std::iter::once(dir.to_path_buf())
        .chain(search.iter().cloned())
        .map(|d| d.join(&p))
        .find(|c| c.is_file())
}
