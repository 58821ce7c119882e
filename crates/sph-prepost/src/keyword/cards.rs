//! The keyword deck's data types, a keyword and its cards, and how its cards are read: the title card set
//! apart, card-by-card layouts, data lines.

use std::path::PathBuf;

/// One data line of a keyword, with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Card {
    /// The file the line is in.
    pub file: PathBuf,
    /// 1-based line number.
    pub line: usize,
    /// The line, without its newline.
    pub text: String,
}

/// One keyword and its cards.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyword {
    /// Upper-case name without `*`, trailing hints or the `+`/`-` suffix (e.g. `ELEMENT_SPH`).
    pub name: String,
    /// Whether its cards are in long format (20-column fields).
    pub long: bool,
    /// The file the keyword line is in.
    pub file: PathBuf,
    /// Line of the keyword.
    pub line: usize,
    /// Data cards (comment lines removed).
    pub cards: Vec<Card>,
}

/// The name without `_TITLE`, and the cards after the title card.
pub fn untitled(kw: &Keyword) -> (&str, &[Card]) {
    match kw.name.strip_suffix("_TITLE") {
        Some(base) => (base, kw.cards.get(1..).unwrap_or(&[])),
        None => (&kw.name, &kw.cards),
    }
}

/// The cards of a card-by-card keyword: a blank card that is present counts (its fields take their
/// defaults); blank lines after the last card do not.
pub(crate) fn positional(cards: &[Card]) -> Vec<&Card> {
    let end = cards
        .iter()
        .rposition(|c| !c.text.trim().is_empty())
        .map_or(0, |k| k + 1);
    cards[..end].iter().collect()
}

/// The cards of a keyword that carry data (blank lines dropped, unless `keep_blank`).
pub(crate) fn data_cards(cards: &[Card], keep_blank: bool) -> Vec<&Card> {
    cards
        .iter()
        .filter(|c| keep_blank || !c.text.trim().is_empty())
        .collect()
}
