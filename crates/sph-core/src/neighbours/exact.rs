//! The exact lists inside Verlet lists: a bit per candidate marks the pairs within the support now
//! ([`Exact`]), or a pass tests each candidate as it reads it ([`Within`]).

use super::coded::{decode, row_of, Cursor, NeighbourList, RowBuf, Rows};
use crate::types::Vector;

/// The exact lists of the current positions: the lists of the last build with, for lists with a skin, the
/// bit of every listed pair that is within the support now ([`super::CellList::refine`]); without a skin every
/// listed pair is. Rows keep the built lists' order.
#[derive(Debug, Clone, Copy)]
pub struct Exact<'a> {
    pub(super) list: &'a NeighbourList,
    /// Whether there are rows (none before a refinement of lists with a skin).
    pub(super) rows: bool,
    /// The bit of entry k is bit c % 64 of word c / 64, c its first code; none: every entry is marked.
    pub(super) mask: Option<&'a [u64]>,
}

impl<'a> Exact<'a> {
    /// Number of query particles.
    pub fn len(&self) -> usize {
        if self.rows {
            self.list.len()
        } else {
            0
        }
    }

    /// Whether there are no query particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours of `i`, in the built lists' order (a copy: the passes read them with
    /// [`Rows::next_chunk`]).
    pub fn of(&self, i: usize) -> Vec<u32> {
        row_of(*self, i)
    }

    /// Word `w` of the mask, cut to the codes before `end` (the codes after an entry's first have no bit).
    #[inline(always)]
    pub(super) fn word_at(mask: &[u64], w: usize, end: usize) -> u64 {
        let word = mask[w];
        let left = end - w * 64;
        if left >= 64 {
            word
        } else {
            word & ((1u64 << left) - 1)
        }
    }

    /// Number of neighbours of `i`.
    pub fn count(&self, i: usize) -> usize {
        match self.mask {
            None if self.rows => self.list.count(i),
            None => panic!("no exact lists before a refinement"),
            Some(mask) => {
                let (start, end) = (self.list.offsets[i], self.list.offsets[i + 1]);
                let (first, last) = (start / 64, end.div_ceil(64));
                let mut c = 0;
                for w in first..last {
                    let mut word = Self::word_at(mask, w, end);
                    if w == first {
                        word &= !0u64 << (start % 64);
                    }
                    c += word.count_ones() as usize;
                }
                c
            }
        }
    }

    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        match (self.rows, self.mask) {
            (false, _) => 0,
            (true, None) => self.list.pairs(),
            (true, Some(mask)) => {
                let n = self.list.codes.len();
                (0..n.div_ceil(64))
                    .map(|w| Self::word_at(mask, w, n).count_ones() as usize)
                    .sum()
            }
        }
    }
}

impl Rows for Exact<'_> {
    #[inline(always)]
    fn start(self, i: usize) -> Cursor {
        let offsets: &[usize] = if self.rows { &self.list.offsets } else { &[] };
        Cursor::of(offsets, i)
    }

    #[inline(always)]
    fn next_chunk<'b>(self, cursor: &mut Cursor, buf: &'b mut RowBuf) -> Option<&'b [u32]>
    where
        Self: 'b,
    {
        if cursor.next >= cursor.end {
            return None;
        }
        let n = decode(&self.list.codes, self.mask, cursor, buf);
        Some(&buf.0[..n])
    }
}

/// The test that narrows a Verlet list's candidates to the pairs within the support now, `support · (hᵢ +
/// hⱼ)/2`, of particles that interact: [`super::CellList::refine`] applies it to make the exact lists, and a pass
/// that reads the candidates itself applies it pair by pair (the same pairs in the same order, at the cost of
/// the test instead of the copy, and without the exact lists' memory).
#[derive(Debug, Clone, Copy)]
pub struct Within<'a> {
    pub(super) interacts: &'a [bool],
    pub(super) half: f64,
}

impl<'a> Within<'a> {
    /// The test for a kernel of `support` (in units of h) among particles of which those with `interacts`
    /// interact.
    pub fn new(support: f64, interacts: &'a [bool]) -> Self {
        Self {
            interacts,
            half: 0.5 * support,
        }
    }

    /// The test with `interacts` cut to `n`, the length of the positions it is given: cut where the loop
    /// over the candidates is compiled, so that one bounds check on a candidate serves them all.
    #[inline(always)]
    pub fn cut(self, n: usize) -> Self {
        Self {
            interacts: &self.interacts[..n],
            ..self
        }
    }

    /// For particle i at `xi` with `hi` and candidate k among particles at `x` with `h`: xₖ − xᵢ, its
    /// square and whether k is a neighbour.
    #[inline(always)]
    pub fn test<const D: usize>(
        &self,
        (x, h): (&[Vector<D>], &[f64]),
        xi: &Vector<D>,
        hi: f64,
        k: usize,
    ) -> (Vector<D>, f64, bool) {
        let d = x[k] - xi;
        let r2 = d.norm_squared();
        (d, r2, self.admits(h, hi, k, r2))
    }

    /// [`Self::test`]'s answer for candidate k (among particles with smoothing lengths `h`) of particle i
    /// with `hi`, from their distance squared `r2`.
    #[inline(always)]
    pub fn admits(&self, h: &[f64], hi: f64, k: usize, r2: f64) -> bool {
        let rmax = self.half * (hi + h[k]);
        r2 < rmax * rmax && self.interacts[k]
    }
}
