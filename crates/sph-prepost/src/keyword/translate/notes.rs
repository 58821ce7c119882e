//! What a translation leaves out, keyword by keyword: [`DeckNote`]s of three kinds, and the report that
//! lists them for the user.

use std::path::PathBuf;

use super::super::cards::{Card, Keyword};
use super::super::fields::CardFields;
use crate::error::Result;

/// How a keyword of the deck was treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum NoteKind {
    /// Left out; cannot change the SPH parts.
    Ignored,
    /// Left out, and it would change the physics of the SPH parts: a run needs the user's consent.
    Unsupported,
    /// The deck cannot be run without it.
    Fatal,
}

impl NoteKind {
    /// The report's tag for notes of this kind.
    pub fn tag(self) -> &'static str {
        match self {
            NoteKind::Fatal => "cannot run",
            NoteKind::Unsupported => "changes the physics",
            NoteKind::Ignored => "ignored",
        }
    }
}

/// A keyword, or a value in one, that is not translated.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckNote {
    /// How it is treated.
    pub kind: NoteKind,
    /// The keyword, without `*`.
    pub keyword: String,
    /// Where it is.
    pub file: PathBuf,
    /// Its line.
    pub line: usize,
    /// What is left out and why.
    pub what: String,
}

/// The notes of a translation, in the order the deck gave rise to them.
#[derive(Debug, Default)]
pub(super) struct Notes(pub(super) Vec<DeckNote>);

impl Notes {
    /// A note on keyword `kw` at `line`.
    pub(super) fn at(
        &mut self,
        kind: NoteKind,
        kw: &Keyword,
        line: usize,
        what: impl Into<String>,
    ) {
        self.0.push(DeckNote {
            kind,
            keyword: kw.name.clone(),
            file: kw.file.clone(),
            line,
            what: what.into(),
        });
    }

    /// A note on keyword `kw`, at its own line.
    pub(super) fn kw(&mut self, kind: NoteKind, kw: &Keyword, what: impl Into<String>) {
        self.at(kind, kw, kw.line, what);
    }

    /// A note on a card of keyword `kw`.
    pub(super) fn card(
        &mut self,
        kind: NoteKind,
        kw: &Keyword,
        card: &Card,
        what: impl Into<String>,
    ) {
        self.at(kind, kw, card.line, what);
    }

    /// A note on the deck as a whole (line 0 of `file`), under `keyword`.
    pub(super) fn deck(&mut self, kind: NoteKind, keyword: &str, file: PathBuf, what: String) {
        self.0.push(DeckNote {
            kind,
            keyword: keyword.into(),
            file,
            line: 0,
            what,
        });
    }

    /// Reads the fields `(index, NAME, why)` of a card and notes, as `kind`, each one that is not 0:
    /// "NAME value: why" (or "NAME value" without a reason).
    pub(super) fn nonzero(
        &mut self,
        kind: NoteKind,
        kw: &Keyword,
        f: &CardFields,
        fields: &[(usize, &str, &str)],
    ) -> Result<()> {
        for &(k, name, why) in fields {
            let v = f.real(k, name, 0.0)?;
            if v != 0.0 {
                let what = if why.is_empty() {
                    format!("{name} {v}")
                } else {
                    format!("{name} {v}: {why}")
                };
                self.card(kind, kw, f.card(), what);
            }
        }
        Ok(())
    }
}

/// The notes of `kinds`, one line per keyword and reason (the first place it occurs, and how often), the
/// fatal ones first.
pub(super) fn report(notes: &[DeckNote], kinds: &[NoteKind]) -> Vec<String> {
    let mut seen: Vec<(&DeckNote, usize)> = Vec::new();
    for n in notes.iter().filter(|n| kinds.contains(&n.kind)) {
        match seen
            .iter_mut()
            .find(|(s, _)| s.kind == n.kind && s.keyword == n.keyword && s.what == n.what)
        {
            Some((_, count)) => *count += 1,
            None => seen.push((n, 1)),
        }
    }
    seen.sort_by_key(|(n, _)| std::cmp::Reverse(n.kind));
    seen.iter()
        .map(|(n, count)| {
            let times = if *count > 1 {
                format!(" (and {} more)", count - 1)
            } else {
                String::new()
            };
            format!(
                "[{}] *{} at {}:{}{times}: {}",
                n.kind.tag(),
                n.keyword,
                n.file.display(),
                n.line,
                n.what
            )
        })
        .collect()
}
