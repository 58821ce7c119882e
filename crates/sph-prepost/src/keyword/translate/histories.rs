//! The history requests: `*DATABASE_HISTORY_NODE` (ID1 … ID8 per card: nodes) and
//! `*DATABASE_HISTORY_NODE_SET` (ID1 … ID8 per card: node sets) → `output.history_particles`, the particles
//! whose state `particles_history.csv` holds. An SPH particle is a node in LS-DYNA, so the ids are the
//! particles' node ids; nodes that are not SPH particles are noted and left out. The sets are resolved once
//! the SPH parts are known ([`resolve_histories`]).

use super::super::cards::positional;
use super::builder::{Builder, HistoryRequest, Kw};
use super::notes::NoteKind;
use crate::error::Result;

/// The nonzero ids of every card of `at` (eight to a card).
fn ids(at: &Kw, name: &str) -> Result<Vec<(i64, usize)>> {
    let mut out = Vec::new();
    for c in positional(&at.kw.cards) {
        let f = at.fields(c, 8);
        for k in 0..8 {
            let id = f.int(k, &format!("{name}{}", k + 1), 0)?;
            if id != 0 {
                out.push((id, c.line));
            }
        }
    }
    Ok(out)
}

/// `*DATABASE_HISTORY_NODE`: nodes by id.
pub(super) fn history_node(b: &mut Builder, at: &Kw) -> Result<()> {
    request_histories(b, at, false)
}

/// `*DATABASE_HISTORY_NODE_SET`: node sets by id.
pub(super) fn history_node_set(b: &mut Builder, at: &Kw) -> Result<()> {
    request_histories(b, at, true)
}

/// The ids of a history keyword's cards, as nodes or (`set`) node sets, resolved once the parts stand.
fn request_histories(b: &mut Builder, at: &Kw, set: bool) -> Result<()> {
    for (id, line) in ids(at, "ID")? {
        b.histories.push(HistoryRequest {
            id,
            set,
            kw: at.index,
            line,
        });
    }
    Ok(())
}

/// The requested nodes that are SPH particles (`sph_ids`) into `output.history_particles`, in the deck's
/// order (a set's in ascending id), each once; the rest are noted.
pub(super) fn resolve_histories(b: &mut Builder, sph_ids: &[i64]) {
    let mut sorted = sph_ids.to_vec();
    sorted.sort_unstable();
    let mut taken = std::collections::HashSet::new();
    for HistoryRequest { id, set, kw, line } in std::mem::take(&mut b.histories) {
        let keyword = b.keyword(kw);
        let chosen: Vec<i64> = if set {
            match b.index.node_sets.get(&id) {
                Some(s) => sorted.iter().copied().filter(|&n| s.contains(n)).collect(),
                None => {
                    b.notes.at(
                        NoteKind::Ignored,
                        keyword,
                        line,
                        format!("node set {id} is not defined"),
                    );
                    continue;
                }
            }
        } else if sorted.binary_search(&id).is_ok() {
            vec![id]
        } else {
            Vec::new()
        };
        if chosen.is_empty() {
            let what = if set { "node set" } else { "node" };
            b.notes.at(
                NoteKind::Ignored,
                keyword,
                line,
                format!("{what} {id} holds no SPH particle"),
            );
        }
        for n in chosen {
            if taken.insert(n) {
                b.output.history_particles.push(n as u64);
            }
        }
    }
}
