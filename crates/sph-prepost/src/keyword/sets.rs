//! The deck's look-up tables: node sets (`*SET_NODE_LIST`, `*SET_NODE_LIST_GENERATE`), part sets
//! (`*SET_PART_LIST`, `*SET_PART_LIST_GENERATE`), boxes (`*DEFINE_BOX`) and load curves (`*DEFINE_CURVE`),
//! and the initial velocities they select (`*INITIAL_VELOCITY`, `*INITIAL_VELOCITY_GENERATION`,
//! `*INITIAL_VELOCITY_NODE`).
//!
//! Card layouts (fields of 10 columns, 20 in long format):
//! - `*SET_NODE_LIST` / `*SET_PART_LIST`: SID DA1 DA2 DA3 DA4 SOLVER / ids, eight to a card.
//! - `*SET_…_LIST_GENERATE`: SID … / B1BEG B1END B2BEG B2END …, four ranges to a card.
//! - `*DEFINE_BOX`: BOXID XMN XMX YMN YMX ZMN ZMX.
//! - `*DEFINE_CURVE`: LCID SIDR SFA SFO OFFA OFFO DATTYP / A O (2 × 20 columns) per point. The curve is
//!   `SFO · (O + OFFO)` at abscissa `SFA · (A + OFFA)` (SFA, SFO: 0 means 1).
//! - `_TITLE` on any of them adds a title card first.
//!
//! Initial velocities are applied in this order, later ones replacing earlier ones for the nodes they
//! select: `*INITIAL_VELOCITY` (NSID NSIDEX BOXID IRIGID ICID / VX VY VZ VXR VYR VZR / VXE VYE VZE … for the
//! exempted set; NSID = 0 is every node), then `*INITIAL_VELOCITY_GENERATION` (ID STYP OMEGA VX VY VZ IVATN
//! ICID / XC YC ZC NX NY NZ PHASE IRIGID; STYP 1 part set, 2 part, 3 node set; v = (VX, VY, VZ) + OMEGA n̂ ×
//! (x − xc)), then `*INITIAL_VELOCITY_NODE` (NID VX VY VZ VXR VYR VZR ICID). Rotational velocities of nodes
//! mean nothing to a particle and are ignored; local coordinate systems (ICID ≠ 0) are not supported.

use std::collections::{HashMap, HashSet};

use super::cards::{positional, untitled, Card, Keyword};
use super::deck::Deck;
use super::fields::{CardFields, Params};
use crate::error::{PrepostError, Result};

/// A set of ids: listed ids and inclusive ranges.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IdSet {
    /// Listed ids.
    pub ids: HashSet<i64>,
    /// Inclusive ranges.
    pub ranges: Vec<(i64, i64)>,
}

impl IdSet {
    /// Whether `id` is in the set.
    pub fn contains(&self, id: i64) -> bool {
        self.ids.contains(&id) || self.ranges.iter().any(|&(a, b)| a <= id && id <= b)
    }
}

/// A load curve: points (abscissa, ordinate) with the scale factors and offsets applied.
pub type Curve = Vec<[f64; 2]>;

/// Sets, boxes and curves of a deck by id.
#[derive(Debug, Clone, Default)]
pub struct DeckIndex {
    /// Node sets.
    pub node_sets: HashMap<i64, IdSet>,
    /// Part sets.
    pub part_sets: HashMap<i64, IdSet>,
    /// Boxes: xmin, xmax, ymin, ymax, zmin, zmax.
    pub boxes: HashMap<i64, [f64; 6]>,
    /// Load curves.
    pub curves: HashMap<i64, Curve>,
}

fn duplicate(f: &CardFields, what: &str, id: i64) -> PrepostError {
    f.error(format!("{what} {id} is defined twice"))
}

impl DeckIndex {
    /// Reads every set, box and curve of `deck`.
    pub fn new(deck: &Deck) -> Result<Self> {
        let mut out = DeckIndex::default();
        let params = &deck.params;
        for kw in &deck.keywords {
            let (name, cards) = untitled(kw);
            let (is_node, generate) = match name {
                "SET_NODE" | "SET_NODE_LIST" => (true, false),
                "SET_NODE_LIST_GENERATE" => (true, true),
                "SET_PART" | "SET_PART_LIST" => (false, false),
                "SET_PART_LIST_GENERATE" => (false, true),
                "DEFINE_BOX" => {
                    for card in cards.iter().take(1) {
                        let f = CardFields::new(card, &kw.name, &[10; 7], kw.long, params);
                        let id = f.id(0, "BOXID")?;
                        let mut b = [0.0; 6];
                        for (k, v) in b.iter_mut().enumerate() {
                            *v =
                                f.real(k + 1, ["XMN", "XMX", "YMN", "YMX", "ZMN", "ZMX"][k], 0.0)?;
                        }
                        if out.boxes.insert(id, b).is_some() {
                            return Err(duplicate(&f, "box", id));
                        }
                    }
                    continue;
                }
                "DEFINE_CURVE" => {
                    let Some(head) = cards.first() else {
                        return Err(PrepostError::Parse {
                            path: kw.file.clone(),
                            line: kw.line,
                            message: format!("*{}: the card with LCID is missing", kw.name),
                        });
                    };
                    let f = CardFields::new(head, &kw.name, &[10; 8], kw.long, params);
                    let id = f.id(0, "LCID")?;
                    let sfa = f.real_nz(2, "SFA", 1.0)?;
                    let sfo = f.real_nz(3, "SFO", 1.0)?;
                    let offa = f.real(4, "OFFA", 0.0)?;
                    let offo = f.real(5, "OFFO", 0.0)?;
                    let mut pts: Curve = Vec::new();
                    for card in &cards[1..] {
                        if card.text.trim().is_empty() {
                            continue;
                        }
                        let g = CardFields::new(card, &kw.name, &[20, 20], kw.long, params);
                        let a = g.real(0, "A1", 0.0)?;
                        let o = g.real(1, "O1", 0.0)?;
                        let x = sfa * (a + offa);
                        if let Some(last) = pts.last() {
                            if x < last[0] {
                                return Err(g.error(format!(
                                    "curve {id}: abscissa {a} is smaller than the one before"
                                )));
                            }
                        }
                        pts.push([x, sfo * (o + offo)]);
                    }
                    if pts.is_empty() {
                        return Err(f.error(format!("curve {id} has no points")));
                    }
                    if out.curves.insert(id, pts).is_some() {
                        return Err(duplicate(&f, "curve", id));
                    }
                    continue;
                }
                _ => continue,
            };
            let Some(head) = cards.first() else {
                return Err(PrepostError::Parse {
                    path: kw.file.clone(),
                    line: kw.line,
                    message: format!("*{}: the card with SID is missing", kw.name),
                });
            };
            let f = CardFields::new(head, &kw.name, &[10; 6], kw.long, params);
            let sid = f.id(0, "SID")?;
            let mut set = IdSet::default();
            for card in &cards[1..] {
                let g = CardFields::new(card, &kw.name, &[10; 8], kw.long, params);
                if generate {
                    for r in 0..4 {
                        let a = g.int_opt(2 * r, &format!("B{}BEG", r + 1))?;
                        let b = g.int_opt(2 * r + 1, &format!("B{}END", r + 1))?;
                        match (a, b) {
                            (Some(a), Some(b)) if a != 0 || b != 0 => {
                                if b < a {
                                    return Err(g.error(format!("range {a}..{b} is empty")));
                                }
                                set.ranges.push((a, b));
                            }
                            (Some(_), None) | (None, Some(_)) => {
                                return Err(g.error("a range needs a first and a last id"))
                            }
                            _ => {}
                        }
                    }
                } else {
                    for k in 0..8 {
                        if let Some(id) = g.int_opt(k, &format!("ID{}", k + 1))? {
                            if id != 0 {
                                set.ids.insert(id);
                            }
                        }
                    }
                }
            }
            let table = if is_node {
                &mut out.node_sets
            } else {
                &mut out.part_sets
            };
            match table.get_mut(&sid) {
                // a set continued in a second keyword of the same kind is merged, as LS-DYNA does not;
                // reject it instead so the deck's meaning is never guessed
                Some(_) => return Err(duplicate(&f, "set", sid)),
                None => {
                    table.insert(sid, set);
                }
            }
        }
        Ok(out)
    }

    /// The node set `sid`, or an error at `f`.
    pub fn node_set(&self, sid: i64, f: &CardFields) -> Result<&IdSet> {
        self.node_sets
            .get(&sid)
            .ok_or_else(|| f.error(format!("node set {sid} is not defined")))
    }

    /// The part set `sid`, or an error at `f`.
    pub fn part_set(&self, sid: i64, f: &CardFields) -> Result<&IdSet> {
        self.part_sets
            .get(&sid)
            .ok_or_else(|| f.error(format!("part set {sid} is not defined")))
    }

    /// The box `id`, or an error at `f`.
    pub fn get_box(&self, id: i64, f: &CardFields) -> Result<[f64; 6]> {
        self.boxes
            .get(&id)
            .copied()
            .ok_or_else(|| f.error(format!("box {id} is not defined by a *DEFINE_BOX")))
    }

    /// The curve `id`, or an error at `f`.
    pub fn curve(&self, id: i64, f: &CardFields) -> Result<&Curve> {
        self.curves
            .get(&id)
            .ok_or_else(|| f.error(format!("curve {id} is not defined by a *DEFINE_CURVE")))
    }
}

/// Whether `x` lies in the box `b` (bounds included).
pub fn in_box(b: &[f64; 6], x: &[f64; 3]) -> bool {
    (0..3).all(|a| b[2 * a] <= x[a] && x[a] <= b[2 * a + 1])
}

/// Particles the initial velocities are applied to.
pub struct VelocityTarget<'a> {
    /// Node ids.
    pub ids: &'a [u64],
    /// Part ids.
    pub parts: &'a [u32],
    /// Positions.
    pub x: &'a [[f64; 3]],
}

fn no_local_system(f: &CardFields, k: usize) -> Result<()> {
    match f.int(k, "ICID", 0)? {
        0 => Ok(()),
        c => Err(f.error(format!(
            "not supported yet: velocities in a local coordinate system (ICID = {c})"
        ))),
    }
}

/// The initial velocity of every target particle, from the deck's initial-velocity keywords (zero where
/// none applies). Other initial-velocity keywords (`_RIGID_BODY`, `_START_TIME`, …) are errors.
pub fn initial_velocities(
    deck: &Deck,
    index: &DeckIndex,
    t: &VelocityTarget,
) -> Result<Vec<[f64; 3]>> {
    let mut v = vec![[0.0; 3]; t.ids.len()];
    let mut by_id: Option<HashMap<u64, usize>> = None;
    let order = [
        "INITIAL_VELOCITY",
        "INITIAL_VELOCITY_GENERATION",
        "INITIAL_VELOCITY_NODE",
    ];
    for (pass, which) in order.iter().enumerate() {
        for kw in deck.keywords.iter().filter(|k| k.name == *which) {
            // card by card for *INITIAL_VELOCITY and _GENERATION (a blank card counts); a list of
            // nodes for _NODE
            let cards: Vec<_> = if pass == 2 {
                kw.cards
                    .iter()
                    .filter(|c| !c.text.trim().is_empty())
                    .collect()
            } else {
                positional(&kw.cards)
            };
            let at = VelocityKeyword {
                kw,
                cards: &cards,
                params: &deck.params,
            };
            match pass {
                0 => at.by_set(index, t, &mut v)?,
                1 => at.generation(index, t, &mut v)?,
                _ => {
                    let map = by_id.get_or_insert_with(|| {
                        t.ids.iter().enumerate().map(|(i, &id)| (id, i)).collect()
                    });
                    at.by_node(map, &mut v)?
                }
            }
        }
    }
    Ok(v)
}

/// One initial-velocity keyword and its cards.
struct VelocityKeyword<'a> {
    kw: &'a Keyword,
    cards: &'a [&'a Card],
    params: &'a Params,
}

impl VelocityKeyword<'_> {
    /// `*INITIAL_VELOCITY`: NSID NSIDEX BOXID IRIGID ICID / VX VY VZ … / VXE VYE VZE: the velocity of the
    /// nodes of the set (all without one) inside the box, the exempted ones' own.
    fn by_set(&self, index: &DeckIndex, t: &VelocityTarget, v: &mut [[f64; 3]]) -> Result<()> {
        let (kw, cards, params) = (self.kw, self.cards, self.params);
        let n = t.ids.len();
        if cards.len() < 2 {
            return Err(PrepostError::Parse {
                path: kw.file.clone(),
                line: kw.line,
                message: "*INITIAL_VELOCITY needs two cards (NSID … / VX VY VZ …)".into(),
            });
        }
        let f = CardFields::new(cards[0], &kw.name, &[10; 5], kw.long, params);
        no_local_system(&f, 4)?;
        let nsid = f.int(0, "NSID", 0)?;
        let nsidex = f.int(1, "NSIDEX", 0)?;
        let boxid = f.int(2, "BOXID", 0)?;
        let set = if nsid != 0 {
            Some(index.node_set(nsid, &f)?)
        } else {
            None
        };
        let exempt = if nsidex != 0 {
            Some(index.node_set(nsidex, &f)?)
        } else {
            None
        };
        let bx = if boxid != 0 {
            Some(index.get_box(boxid, &f)?)
        } else {
            None
        };
        let g = CardFields::new(cards[1], &kw.name, &[10; 6], kw.long, params);
        let vel = [
            g.real(0, "VX", 0.0)?,
            g.real(1, "VY", 0.0)?,
            g.real(2, "VZ", 0.0)?,
        ];
        let vex = match (exempt, cards.get(2)) {
            (Some(_), Some(c)) => {
                let h = CardFields::new(c, &kw.name, &[10; 6], kw.long, params);
                Some([
                    h.real(0, "VXE", 0.0)?,
                    h.real(1, "VYE", 0.0)?,
                    h.real(2, "VZE", 0.0)?,
                ])
            }
            (Some(_), None) => Some([0.0; 3]),
            _ => None,
        };
        for i in 0..n {
            let id = t.ids[i] as i64;
            if !set.is_none_or(|s| s.contains(id))
                || !bx.as_ref().is_none_or(|b| in_box(b, &t.x[i]))
            {
                continue;
            }
            v[i] = match (exempt, vex) {
                (Some(e), Some(ve)) if e.contains(id) => ve,
                _ => vel,
            };
        }

        Ok(())
    }

    /// `*INITIAL_VELOCITY_GENERATION`: ID STYP OMEGA VX VY VZ IVATN ICID / XC YC ZC NX NY NZ …: a
    /// translation and a rotation about an axis, of a part set, a part or a node set.
    fn generation(&self, index: &DeckIndex, t: &VelocityTarget, v: &mut [[f64; 3]]) -> Result<()> {
        let (kw, cards, params) = (self.kw, self.cards, self.params);
        let n = t.ids.len();
        for pair in cards.chunks(2) {
            let f = CardFields::new(pair[0], &kw.name, &[10; 8], kw.long, params);
            let Some(second) = pair.get(1) else {
                return Err(f.error("the second card (XC YC ZC NX NY NZ …) is missing"));
            };
            no_local_system(&f, 7)?;
            let id = f.int(0, "ID", 0)?;
            let styp = f.int(1, "STYP", 0)?;
            let omega = f.real(2, "OMEGA", 0.0)?;
            let vel = [
                f.real(3, "VX", 0.0)?,
                f.real(4, "VY", 0.0)?,
                f.real(5, "VZ", 0.0)?,
            ];
            let g = CardFields::new(second, &kw.name, &[10; 8], kw.long, params);
            let xc = [
                g.real(0, "XC", 0.0)?,
                g.real(1, "YC", 0.0)?,
                g.real(2, "ZC", 0.0)?,
            ];
            let mut axis = [
                g.real(3, "NX", 0.0)?,
                g.real(4, "NY", 0.0)?,
                g.real(5, "NZ", 0.0)?,
            ];
            let len = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
            if omega != 0.0 {
                if len == 0.0 {
                    return Err(g.error("OMEGA is given but the axis NX NY NZ is zero"));
                }
                axis.iter_mut().for_each(|a| *a /= len);
            }
            let selects: Box<dyn Fn(usize) -> bool> = match styp {
                1 => {
                    let s = index.part_set(id, &f)?;
                    Box::new(move |i| s.contains(t.parts[i] as i64))
                }
                2 => Box::new(move |i| t.parts[i] as i64 == id),
                3 => {
                    let s = index.node_set(id, &f)?;
                    Box::new(move |i| s.contains(t.ids[i] as i64))
                }
                other => {
                    return Err(f.error(format!(
                        "STYP {other}: expected 1 (part set), 2 (part) or 3 (node set)"
                    )))
                }
            };
            for i in 0..n {
                if !selects(i) {
                    continue;
                }
                let r = [t.x[i][0] - xc[0], t.x[i][1] - xc[1], t.x[i][2] - xc[2]];
                let w = [omega * axis[0], omega * axis[1], omega * axis[2]];
                v[i] = [
                    vel[0] + w[1] * r[2] - w[2] * r[1],
                    vel[1] + w[2] * r[0] - w[0] * r[2],
                    vel[2] + w[0] * r[1] - w[1] * r[0],
                ];
            }
        }

        Ok(())
    }

    /// `*INITIAL_VELOCITY_NODE`: NID VX VY VZ … per card (`map`: node id → particle).
    fn by_node(&self, map: &HashMap<u64, usize>, v: &mut [[f64; 3]]) -> Result<()> {
        let (kw, cards, params) = (self.kw, self.cards, self.params);
        for card in cards {
            let f = CardFields::new(card, &kw.name, &[10; 8], kw.long, params);
            no_local_system(&f, 7)?;
            let nid = f.id(0, "NID")?;
            let vel = [
                f.real(1, "VX", 0.0)?,
                f.real(2, "VY", 0.0)?,
                f.real(3, "VZ", 0.0)?,
            ];
            if let Some(&i) = u64::try_from(nid).ok().and_then(|id| map.get(&id)) {
                v[i] = vel;
            }
        }

        Ok(())
    }
}
