//! Hexahedra from LS-DYNA decks: `*NODE` + `*ELEMENT_SOLID`, in the one-card form
//! (EID PID N1 … N8, 10 × I8) and LS-PrePost's two-card "ten nodes format" (EID PID / N1 … N10), fixed
//! columns, comma free format or long format, `*INCLUDE`s expanded by the deck reader. Every part keeps its
//! PID; keywords that are not mesh data are listed in `skipped`, once each, with file and line.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::{Hex, HexMesh};
use crate::error::{PrepostError, Result};
use crate::keyword::{parse_int, read_deck_with, split_fields, Card};

const MESH_KEYWORDS: &[&str] = &[
    "KEYWORD",
    "TITLE",
    "NODE",
    "ELEMENT_SOLID",
    "INCLUDE",
    "INCLUDE_PATH",
    "INCLUDE_PATH_RELATIVE",
];

fn err(card: &Card, message: String) -> PrepostError {
    PrepostError::Parse {
        path: card.file.clone(),
        line: card.line,
        message,
    }
}

fn int(card: &Card, f: &str, what: &str) -> Result<i64> {
    parse_int(f)
        .map_err(|m| err(card, format!("{what}: {m}")))?
        .ok_or_else(|| err(card, format!("{what} is blank")))
}

/// Reads the hexahedra of a deck.
pub fn read_keyword_mesh(path: &Path) -> Result<HexMesh> {
    read_keyword_mesh_with(path, &[])
}

/// Reads the hexahedra of a deck, with extra folders to look for `*INCLUDE` files in.
pub fn read_keyword_mesh_with(path: &Path, search: &[PathBuf]) -> Result<HexMesh> {
    let deck = read_deck_with(path, search)?;
    let table = crate::keyword::read_nodes_table(&deck)?;
    let mut index: HashMap<i64, usize> = HashMap::with_capacity(table.len());
    let mut ids: Vec<i64> = table.keys().copied().collect();
    ids.sort_unstable();
    let mut mesh = HexMesh {
        file: path.to_path_buf(),
        ..HexMesh::default()
    };
    for id in ids {
        index.insert(id, mesh.nodes.len());
        mesh.nodes.push(table[&id].x);
    }
    let mut seen_skipped: Vec<String> = Vec::new();
    for kw in &deck.keywords {
        if kw.name == "ELEMENT_SOLID" {
            let mut k = 0;
            let cards: Vec<&Card> = kw
                .cards
                .iter()
                .filter(|c| !c.text.trim().is_empty())
                .collect();
            while k < cards.len() {
                let card = cards[k];
                let f = split_fields(&card.text, &[8; 10], kw.long);
                let eid = int(card, f[0], "EID")?;
                let pid = int(card, f[1], "PID")?;
                let two_card = f[2..].iter().all(|s| s.is_empty());
                let node_fields: Vec<&str> = if two_card {
                    k += 1;
                    let next = cards.get(k).ok_or_else(|| {
                        err(card, format!("element {eid}: the node card is missing"))
                    })?;
                    split_fields(&next.text, &[8; 10], kw.long)[..8].to_vec()
                } else {
                    f[2..10].to_vec()
                };
                let node_card = cards[k];
                let mut nodes = [0usize; 8];
                for (a, s) in node_fields.iter().enumerate() {
                    let nid = int(node_card, s, &format!("N{}", a + 1))?;
                    nodes[a] = *index.get(&nid).ok_or_else(|| {
                        err(
                            node_card,
                            format!("element {eid} refers to node {nid}, which has no *NODE"),
                        )
                    })?;
                }
                if pid <= 0 || pid > u32::MAX as i64 || eid <= 0 {
                    return Err(err(
                        card,
                        format!("element {eid}: PID {pid} and EID must be positive"),
                    ));
                }
                mesh.elements.push(Hex {
                    id: eid as u64,
                    part: pid as u32,
                    nodes,
                    line: card.line,
                });
                k += 1;
            }
        } else if kw.name.starts_with("ELEMENT_SOLID") {
            return Err(PrepostError::Parse {
                path: kw.file.clone(),
                line: kw.line,
                message: format!(
                    "*{} is not supported (only plain *ELEMENT_SOLID hexahedra)",
                    kw.name
                ),
            });
        } else if !MESH_KEYWORDS.contains(&kw.name.as_str()) && !seen_skipped.contains(&kw.name) {
            seen_skipped.push(kw.name.clone());
            mesh.skipped
                .push(format!("*{} ({}:{})", kw.name, kw.file.display(), kw.line));
        }
    }
    Ok(mesh)
}
