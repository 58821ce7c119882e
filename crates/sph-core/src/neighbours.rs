//! Neighbour search: a cell-linked list built by counting sort, and neighbour lists in CSR form, each index
//! coded as its difference from the one before it (16 bits for nearly all of them: see [`NeighbourList`]).
//!
//! Cells are cubes of edge `SUPPORT · h_max / 2` (h_max for the cubic spline; larger for sparse clouds), so
//! every neighbour of a particle lies in the 5^D cells around its own. Particles j are neighbours of i when
//! `|xᵢ − xⱼ| < SUPPORT · hᵢⱼ` with `hᵢⱼ = (hᵢ + hⱼ)/2`, a symmetric relation, so pair forces can be made
//! antisymmetric and momentum is conserved. The lists are rebuilt each step in parallel over blocks of
//! particles; the order inside a list is the cell order, which does not depend on
//! the number of threads. There is no fixed neighbour limit: the arrays grow as needed and are reused.
//! Each block of 512 query particles writes into its own reused buffer; the buffers are joined in order.
//!
//! With a skin ([`CellList::set_skin`]) a build makes Verlet lists of the pairs within the range plus the
//! skin, and [`CellList::refine`] marks in them the exact lists of the current positions with one distance
//! test per listed pair, at every step until the particles have moved too far for the skin. The exact lists
//! are a bit per Verlet candidate, not a second copy of the indices: at a tenth of the support as skin a
//! solid's exact half lists took about 120 bytes a particle, their bits take 5. A pass reads them as
//! [`Exact`] rows, the marked candidates in the Verlet lists' order. A pass that is the only one to read the
//! lists can instead apply the same test ([`Within`]) to each candidate as it reads it: the same pairs in
//! the same order, without even the bits.
//!
//! The candidates of a row of 5 cells along the first axis are one contiguous range of the cell order. Their
//! positions and smoothing lengths are read through that order, with no copy of them kept in it: the solver
//! renumbers its particles in cell order before a rebuild (every NCBS steps), so these reads are close to
//! contiguous. The distance test writes every candidate and advances the write position only for a
//! neighbour, so it has no data-dependent branch. The same numbering makes consecutive entries of a row
//! close in index, which is what lets the lists store most of them in 16 bits; a row is decoded a piece
//! at a time into a small stack buffer ([`RowBuf`]) that the pass then loops over.

use rayon::prelude::*;

use crate::memory::{keep_room, room_for};
use crate::Vector;

/// The code that marks an index written out in full, in the two codes after it (low half first).
const FAR: u16 = 0x8000;

/// Neighbour lists in compressed sparse row form, each index coded as its difference from the one before it
/// in the row (the first: from the query particle's own), in one 16-bit code when that difference is
/// within ±32767, else as [`FAR`] and the index in two more codes. Particles are renumbered in cell order
/// and a row lists its candidates cell by cell, so nearly all differences are small: a row takes a little
/// more than half the memory of 32-bit indices. Rows are read with [`Rows`].
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// `n_query + 1` offsets into `codes`.
    offsets: Vec<usize>,
    codes: Vec<u16>,
    /// Number of entries (pairs).
    pairs: usize,
}

/// Row `i` of `rows`, collected.
fn row_of<R: Rows>(rows: R, i: usize) -> Vec<u32> {
    let (mut out, mut buf) = (Vec::new(), RowBuf::default());
    let mut cursor = rows.start(i);
    while let Some(row) = rows.next_chunk(&mut cursor, &mut buf) {
        out.extend_from_slice(row);
    }
    out
}

/// Appends row `i`'s neighbours `row` to `out`, coded.
#[inline]
fn encode(i: usize, row: &[u32], out: &mut Vec<u16>) {
    let mut prev = i as u32;
    for &j in row {
        let d = j.wrapping_sub(prev) as i32;
        if (-32767..=32767).contains(&d) {
            out.push(d as i16 as u16);
        } else {
            out.extend_from_slice(&[FAR, j as u16, (j >> 16) as u16]);
        }
        prev = j;
    }
}

/// Decodes the entry whose first code is at `next`, after the entry `prev`: the entry, and where the next
/// one starts.
#[inline(always)]
fn decode_one(codes: &[u16], next: usize, prev: u32) -> (u32, usize) {
    let c = codes[next];
    if c == FAR {
        (
            codes[next + 1] as u32 | (codes[next + 2] as u32) << 16,
            next + 3,
        )
    } else {
        (prev.wrapping_add(c as i16 as i32 as u32), next + 1)
    }
}

impl NeighbourList {
    /// The neighbours of particle `i`, in their order (a copy: the passes read them with
    /// [`Rows::next_chunk`]).
    pub fn of(&self, i: usize) -> Vec<u32> {
        row_of(self, i)
    }

    /// Number of neighbours of `i`.
    pub fn count(&self, i: usize) -> usize {
        let mut cursor = self.start(i);
        let mut c = 0;
        while cursor.next < cursor.end {
            (cursor.prev, cursor.next) = decode_one(&self.codes, cursor.next, cursor.prev);
            c += 1;
        }
        c
    }

    /// Number of query particles.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no query particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.pairs
    }

    /// Heap bytes of the lists.
    fn heap_bytes(&self) -> usize {
        crate::memory::used(&self.offsets) + crate::memory::used(&self.codes)
    }

    /// Splits the first `n_real` query particles into slabs, consecutive index ranges
    /// `out[s]..out[s + 1]` of at least `min_size` particles (the last may be shorter), such that every
    /// neighbour j < `n_real` of a particle of slab s with j > i lies in slab s or s + 1. A pass that
    /// evaluates each pair once, from its lower index, and adds to both particles can then run the even
    /// slabs in parallel, then the odd ones, with no two writing to the same particle: slab s writes only
    /// into slabs s and s + 1. `out` ends with `n_real`. A list in no spatial order gives one slab.
    pub fn slabs(&self, n_real: usize, min_size: usize, out: &mut Vec<usize>) {
        let n = n_real.min(self.len());
        out.clear();
        out.push(0);
        let min_size = min_size.max(1);
        let mut start = 0;
        // the end every slab after the current one must reach: past the neighbours of the slab before
        let mut reach = 0;
        let mut buf = RowBuf::default();
        while start < n {
            let end = (start + min_size).max(reach).min(n);
            reach = end;
            for i in start..end {
                let mut cursor = self.start(i);
                while let Some(row) = self.next_chunk(&mut cursor, &mut buf) {
                    for &j in row {
                        let j = j as usize;
                        if j < n {
                            reach = reach.max(j + 1);
                        }
                    }
                }
            }
            out.push(end);
            start = end;
        }
    }
}

/// Neighbours a [`RowBuf`] holds: a row is decoded into it a piece at a time.
pub const ROW_BUF: usize = 128;

/// The buffer a row is decoded into, made once by a loop over many rows (a stack array: no allocation).
#[derive(Debug, Clone)]
pub struct RowBuf([u32; ROW_BUF]);

impl Default for RowBuf {
    fn default() -> Self {
        Self([0; ROW_BUF])
    }
}

/// Where a loop is in a row of [`Rows`]: the next code of the lists, the row's end, and the entry before
/// the next (the query particle at the row's start).
#[derive(Debug, Clone, Copy)]
pub struct Cursor {
    next: usize,
    end: usize,
    prev: u32,
}

impl Cursor {
    /// The start of row `i` of lists with these offsets.
    #[inline(always)]
    fn of(offsets: &[usize], i: usize) -> Self {
        Self {
            next: offsets[i],
            end: offsets[i + 1],
            prev: i as u32,
        }
    }
}

/// Lists read row by row: the neighbours (or candidates) of query particle `i` in their order, in one or
/// more slices, which a loop reads as it would a plain list:
///
/// ```text
/// let mut cursor = list.start(i);
/// while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
///     for &j in row { … }
/// }
/// ```
///
/// (no closure: the pair loop is compiled in place). A pass written against it reads the built lists and
/// [`Exact`] rows with one loop.
pub trait Rows: Copy + Sync {
    /// The start of the row of particle `i`.
    fn start(self, i: usize) -> Cursor;
    /// The next piece of the row, decoded into `buf`, or none at its end.
    fn next_chunk<'b>(self, cursor: &mut Cursor, buf: &'b mut RowBuf) -> Option<&'b [u32]>
    where
        Self: 'b;
}

/// Four consecutive near entries (no [`FAR`] code among `c`) after `prev`.
#[inline(always)]
fn near_four(c: [u16; 4], prev: u32) -> [u32; 4] {
    let d = c.map(|c| c as i16 as i32 as u32);
    let j0 = prev.wrapping_add(d[0]);
    let j1 = j0.wrapping_add(d[1]);
    let j2 = j1.wrapping_add(d[2]);
    [j0, j1, j2, j2.wrapping_add(d[3])]
}

/// Whether one of four codes is [`FAR`]: a 16-bit lane of `c ^ FAR…` is zero.
#[inline(always)]
fn any_far(c: [u16; 4]) -> bool {
    let x = c
        .iter()
        .rev()
        .fold(0u64, |w, &c| (w << 16) | (c ^ FAR) as u64);
    const LOW: u64 = 0x0001_0001_0001_0001;
    x.wrapping_sub(LOW) & !x & (LOW << 15) != 0
}

/// Decodes into `buf` the entries from the cursor on, up to the row's end or the buffer's, keeping those
/// whose first code's bit is set in `mask` (all of them without one): how many. Four near entries at a
/// time where there are four, one at a time around a far one.
#[inline(never)]
fn decode(codes: &[u16], mask: Option<&[u64]>, cursor: &mut Cursor, buf: &mut RowBuf) -> usize {
    let codes = &codes[..cursor.end];
    let end = codes.len();
    let (mut next, mut prev, mut n) = (cursor.next, cursor.prev, 0);
    match mask {
        None => loop {
            for c in codes[next..].chunks_exact(4).take((ROW_BUF - n) / 4) {
                let c = [c[0], c[1], c[2], c[3]];
                if any_far(c) {
                    break;
                }
                let j = near_four(c, prev);
                if let Some(out) = buf.0.get_mut(n..n + 4) {
                    out.copy_from_slice(&j);
                }
                (prev, next, n) = (j[3], next + 4, n + 4);
            }
            if next >= end || n >= ROW_BUF {
                break;
            }
            (prev, next) = decode_one(codes, next, prev);
            buf.0[n] = prev;
            n += 1;
        },
        Some(mask) => loop {
            for c in codes[next..].chunks_exact(4).take((ROW_BUF - n) / 4) {
                let c = [c[0], c[1], c[2], c[3]];
                if any_far(c) {
                    break;
                }
                // the four codes' bits (the next word's too where they run into it: it exists, as the
                // codes do)
                let (w, shift) = (next / 64, next % 64);
                let mut bits = mask[w] >> shift;
                if shift > 60 {
                    bits |= mask[w + 1] << (64 - shift);
                }
                let j = near_four(c, prev);
                // (each written whether marked or not: no branch on the bits)
                if let Some(out) = buf.0.get_mut(n..n + 4) {
                    // (m ≤ 3 where it is written to: the mask only spares the bounds check)
                    let mut m = 0;
                    for (k, &jk) in j.iter().enumerate() {
                        out[m & 3] = jk;
                        m += ((bits >> k) & 1) as usize;
                    }
                    n += m;
                }
                (prev, next) = (j[3], next + 4);
            }
            if next >= end || n >= ROW_BUF {
                break;
            }
            let bit = (mask[next / 64] >> (next % 64)) & 1;
            (prev, next) = decode_one(codes, next, prev);
            buf.0[n] = prev;
            n += bit as usize;
        },
    }
    (cursor.next, cursor.prev) = (next, prev);
    n
}

impl Rows for &NeighbourList {
    #[inline(always)]
    fn start(self, i: usize) -> Cursor {
        Cursor::of(&self.offsets, i)
    }

    #[inline(always)]
    fn next_chunk<'b>(self, cursor: &mut Cursor, buf: &'b mut RowBuf) -> Option<&'b [u32]>
    where
        Self: 'b,
    {
        // (as the exact rows of lists without a skin: every entry)
        let all = Exact {
            list: self,
            rows: true,
            mask: None,
        };
        all.next_chunk(cursor, buf)
    }
}

/// The exact lists of the current positions: the lists of the last build with, for lists with a skin, the
/// bit of every listed pair that is within the support now ([`CellList::refine`]); without a skin every
/// listed pair is. Rows keep the built lists' order.
#[derive(Debug, Clone, Copy)]
pub struct Exact<'a> {
    list: &'a NeighbourList,
    /// Whether there are rows (none before a refinement of lists with a skin).
    rows: bool,
    /// The bit of entry k is bit c % 64 of word c / 64, c its first code; none: every entry is marked.
    mask: Option<&'a [u64]>,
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
    fn word_at(mask: &[u64], w: usize, end: usize) -> u64 {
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

const BLOCK: usize = 512;

/// Words of the exact lists' bits that one task of a refinement fills (64 candidates each).
const MASK_RUN: usize = 256;

/// Blocks filled at once before they are appended to the lists (at least; more with many threads): the
/// scratch then holds the lists of one wave of blocks, not a second copy of all of them.
const WAVE: usize = 32;

/// Neighbours a block's row buffer has room for before it grows.
const ROW_RESERVE: usize = 1024;

/// The blocks' buffers of a build, reused from build to build, and the room every block's codes have (see
/// [`gather`]).
#[derive(Debug, Default)]
struct Scratch {
    blocks: Vec<BlockRows>,
    room: usize,
}

/// One block's share of a build: the row being filled and the block's coded rows.
#[derive(Debug, Default)]
struct BlockRows {
    row: Vec<u32>,
    codes: Vec<u16>,
    pairs: usize,
}

/// The smallest share of a parallel pass, in items (particles, blocks, words), given the share `parallel`
/// it takes when split; `serial`: the whole pass in one, on the calling thread.
#[inline]
pub(crate) fn task_len(serial: bool, parallel: usize) -> usize {
    if serial {
        usize::MAX
    } else {
        parallel
    }
}

/// Fills `out` with the lists of `n_query` particles, `fill(i, row)` appending the neighbours of i to an
/// empty `row`: in parallel over blocks of particles, each block coding its rows into its own reused buffer,
/// a wave of blocks at a time, each wave appended in block order (so the lists do not depend on the number
/// of threads); `serial`: the blocks one after the other on the calling thread.
fn gather<F>(
    Scratch {
        blocks: scratch,
        room: block_room,
    }: &mut Scratch,
    counts: &mut Vec<usize>,
    (n_query, serial): (usize, bool),
    out: &mut NeighbourList,
    fill: F,
) where
    F: Fn(usize, &mut Vec<u32>) + Sync,
{
    let n_blocks = n_query.div_ceil(BLOCK);
    let wave = WAVE.max(4 * rayon::current_num_threads()).min(n_blocks);
    // (room for a long row from the start: a block's row buffer would otherwise grow in the first steps in
    // which its particles gain neighbours)
    scratch.resize_with(wave.max(scratch.len()), || BlockRows {
        row: Vec::with_capacity(ROW_RESERVE),
        codes: Vec::with_capacity(*block_room),
        ..BlockRows::default()
    });
    counts.clear();
    counts.resize((wave * BLOCK).min(n_query), 0);
    let capacity = out.codes.capacity();
    out.offsets.clear();
    out.offsets.reserve(n_query + 1);
    out.offsets.push(0);
    out.codes.clear();
    out.pairs = 0;
    let mut waves = || {
        let mut total = 0;
        // the most codes a block held
        let mut peak = 0;
        for first_block in (0..n_blocks).step_by(wave.max(1)) {
            let blocks = wave.min(n_blocks - first_block);
            let first = first_block * BLOCK;
            let last = ((first_block + blocks) * BLOCK).min(n_query);
            scratch[..blocks]
                .par_iter_mut()
                .zip(counts[..last - first].par_chunks_mut(BLOCK))
                .with_min_len(task_len(serial, 1))
                .enumerate()
                .for_each(|(b, (block, cnt))| {
                    block.codes.clear();
                    block.pairs = 0;
                    let start = (first_block + b) * BLOCK;
                    for (k, c) in cnt.iter_mut().enumerate() {
                        block.row.clear();
                        fill(start + k, &mut block.row);
                        let before = block.codes.len();
                        encode(start + k, &block.row, &mut block.codes);
                        *c = block.codes.len() - before;
                        block.pairs += block.row.len();
                    }
                });
            for &c in &counts[..last - first] {
                total += c;
                out.offsets.push(total);
            }
            for block in &scratch[..blocks] {
                out.codes.extend_from_slice(&block.codes);
                out.pairs += block.pairs;
                peak = peak.max(block.codes.len());
            }
        }
        // room for the builds in which the particles gain neighbours (a compressed body): in the lists (and
        // so in the refinement's mask, which follows their capacity), and in every block's buffer for twice
        // the most codes a block has held once one has held more than they had room for (the blocks take
        // other particles from wave to wave, and from sort to sort)
        keep_room(&mut out.codes, capacity);
        if peak > *block_room {
            *block_room = 2 * peak;
            for block in scratch.iter_mut() {
                block.codes.reserve_exact(*block_room - block.codes.len());
            }
        }
    };
    if serial {
        waves();
    } else {
        // the waves run inside the pool: a parallel loop started from outside it queues its work through
        // rayon's injector, which allocates a block every few dozen loops
        rayon::scope(|_| waves());
    }
}

/// The test that narrows a Verlet list's candidates to the pairs within the support now, `support · (hᵢ +
/// hⱼ)/2`, of particles that interact: [`CellList::refine`] applies it to make the exact lists, and a pass
/// that reads the candidates itself applies it pair by pair (the same pairs in the same order, at the cost of
/// the test instead of the copy, and without the exact lists' memory).
#[derive(Debug, Clone, Copy)]
pub struct Within<'a> {
    interacts: &'a [bool],
    half: f64,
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

/// Cells per support length.
const SUBDIVISION: usize = 2;

/// Cell-linked-list search with its scratch buffers, reused from step to step.
#[derive(Debug)]
pub struct CellList<const D: usize> {
    origin: [f64; D],
    cell_size: f64,
    /// How many cells along each axis a neighbour can be away.
    reach: usize,
    /// The margin added to every pair's range (a Verlet skin; 0 by default).
    skin: f64,
    /// Half lists: each pair of query particles once (see [`Self::set_half`]), from the next build on, and
    /// in the last build.
    half: bool,
    built_half: bool,
    /// Builds and refines on the calling thread alone (see [`Self::set_serial`]).
    serial: bool,
    /// Whether the last build made Verlet lists (it had a skin), and whether they were refined since.
    built_verlet: bool,
    refined: bool,
    dims: [usize; D],
    /// The cell of every particle (fewer than 2³² cells: see [`Self::bin`]).
    cell_of: Vec<u32>,
    cell_start: Vec<usize>,
    sorted: Vec<u32>,
    counts: Vec<usize>,
    scratch: Scratch,
    /// The neighbour lists of the last build: the exact lists without a skin, the Verlet lists with one.
    pub list: NeighbourList,
    /// With a skin, the bits of the pairs in `list` within the support at the last refinement (see
    /// [`Exact`]).
    mask: Vec<u64>,
}

impl<const D: usize> Default for CellList<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> CellList<D> {
    /// A search with no scratch allocated yet.
    pub fn new() -> Self {
        Self {
            origin: [0.0; D],
            cell_size: 1.0,
            reach: 1,
            skin: 0.0,
            half: false,
            built_half: false,
            serial: false,
            built_verlet: false,
            refined: false,
            dims: [1; D],
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            sorted: Vec::new(),
            counts: Vec::new(),
            scratch: Scratch::default(),
            list: NeighbourList::default(),
            mask: Vec::new(),
        }
    }

    /// Lists, from the next build on, every pair within `support · (hᵢ + hⱼ)/2 + skin` (a Verlet skin: the lists
    /// stay complete while no particle has moved more than half the skin). `skin` must be finite and ≥ 0.
    pub fn set_skin(&mut self, skin: f64) {
        self.skin = if skin.is_finite() { skin.max(0.0) } else { 0.0 };
    }

    /// Builds half lists from the next build on: a query particle i lists only the query particles j > i
    /// (each pair of them once, from its lower index) and, as before, every other particle in range (a
    /// ghost is listed by each of its query neighbours). Full lists (every neighbour) by default.
    pub fn set_half(&mut self, half: bool) {
        self.half = half;
    }

    /// Builds and refines on the calling thread alone from now on (`serial`), or in parallel over blocks of
    /// particles (the default). The lists are the same either way.
    pub fn set_serial(&mut self, serial: bool) {
        self.serial = serial;
    }

    /// Whether the last build's lists are half lists.
    pub fn is_half(&self) -> bool {
        self.built_half
    }

    /// The lists of the last build: the Verlet lists with a skin, the exact lists without.
    pub fn built_lists(&self) -> &NeighbourList {
        &self.list
    }

    /// The exact lists: without a skin the last build's lists, with one the pairs the last
    /// [`Self::refine`] found within the support (no rows before a refinement or after
    /// [`Self::free_exact_lists`]).
    pub fn exact(&self) -> Exact<'_> {
        let (rows, mask) = match (self.built_verlet, self.refined) {
            (false, _) => (true, None),
            (true, true) => (true, Some(&self.mask[..])),
            (true, false) => (false, None),
        };
        Exact {
            list: &self.list,
            rows,
            mask,
        }
    }

    /// Reserves room for `n` particles with about `nnei` neighbours each (at most 1024 each: it is a hint,
    /// the lists grow as needed, and a mistyped NNEI must not reserve all memory).
    pub fn reserve(&mut self, n: usize, nnei: usize) {
        self.list.codes.reserve(n.saturating_mul(nnei.min(1024)));
    }

    /// Heap bytes used: by the neighbour lists (the built lists and the exact lists' bits), and by the
    /// search (cells, the cell order, per-block scratch).
    pub fn heap_bytes(&self) -> (usize, usize) {
        use crate::memory::used;
        let lists = self.list.heap_bytes() + used(&self.mask);
        let search = used(&self.cell_of)
            + used(&self.cell_start)
            + used(&self.sorted)
            + used(&self.counts)
            + used(&self.scratch.blocks)
            + self
                .scratch
                .blocks
                .iter()
                .map(|b| used(&b.row) + used(&b.codes))
                .sum::<usize>();
        (lists, search)
    }

    /// Sorts all particles `x` (positions, all finite) into cells and builds the neighbour lists of the first
    /// `n_query` of them. `keep(i, j)` may reject a candidate pair (inactive particles, non-interacting parts).
    pub fn build<F>(&mut self, x: &[Vector<D>], h: &[f64], support: f64, n_query: usize, keep: F)
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        self.build_inner(x, h, support, n_query, Some(keep));
    }

    /// [`Self::build`] keeping every pair within the support.
    pub fn build_all(&mut self, x: &[Vector<D>], h: &[f64], support: f64, n_query: usize) {
        self.build_inner(x, h, support, n_query, None::<fn(usize, usize) -> bool>);
    }

    fn build_inner<F>(
        &mut self,
        x: &[Vector<D>],
        h: &[f64],
        support: f64,
        n_query: usize,
        keep: Option<F>,
    ) where
        F: Fn(usize, usize) -> bool + Sync,
    {
        self.bin(x, h, support);
        self.built_half = self.half;
        // without a skin the lists are the exact ones; with one they are the Verlet lists, in which
        // [`Self::refine`] marks the exact ones
        self.built_verlet = self.skin > 0.0;
        self.refined = false;
        let mut scratch = std::mem::take(&mut self.scratch);
        let mut counts = std::mem::take(&mut self.counts);
        let mut out = std::mem::take(&mut self.list);
        {
            let this = &*self;
            gather(
                &mut scratch,
                &mut counts,
                (n_query, this.serial),
                &mut out,
                |i, buf| {
                    let before = buf.len();
                    this.visit((x, h), support, i, buf);
                    if let Some(keep) = &keep {
                        let mut w = before;
                        for r in before..buf.len() {
                            let j = buf[r];
                            if keep(i, j as usize) {
                                buf[w] = j;
                                w += 1;
                            }
                        }
                        buf.truncate(w);
                    }
                },
            );
        }
        self.list = out;
        self.scratch = scratch;
        self.counts = counts;
    }

    /// Marks in the Verlet lists of the last build with a skin the pairs within `support · (hᵢ + hⱼ)/2` now
    /// whose neighbour j `interacts[j]`: the exact lists, read through [`Self::exact`] in the Verlet
    /// lists' order (half lists if those are). Without a skin the last build's lists are exact already and
    /// are kept as they are.
    pub fn refine(&mut self, x: &[Vector<D>], h: &[f64], support: f64, interacts: &[bool]) {
        if !self.built_verlet {
            return;
        }
        let within = Within::new(support, interacts);
        let list = &self.list;
        let n_query = list.len();
        let codes = &list.codes[..];
        let mut mask = std::mem::take(&mut self.mask);
        mask.clear();
        // room for as many codes as the lists have room for: the mask then grows only at a build that
        // grew the lists, not at every refinement after it that finds more codes than before
        mask.reserve(list.codes.capacity().div_ceil(64));
        mask.resize(codes.len().div_ceil(64), 0);
        // in parallel over runs of words, each of which finds the particle of its first code: every word is
        // written by one task, whatever rows it spans
        mask.par_chunks_mut(MASK_RUN)
            .with_min_len(task_len(self.serial, 1))
            .enumerate()
            .for_each(|(run, words)| {
                // (cut to one length: one bounds check on a candidate serves the three arrays)
                let (h, within) = (&h[..x.len()], within.cut(x.len()));
                let first = run * MASK_RUN * 64;
                let last = (first + words.len() * 64).min(codes.len());
                // the row holding code `first`: the last i with offsets[i] ≤ first
                let mut i = list.offsets[..n_query].partition_point(|&o| o <= first) - 1;
                // (the row is decoded from its start; its entries before `first` are the run before's)
                let mut next = list.offsets[i];
                while next < last {
                    let end = list.offsets[i + 1];
                    let (xi, hi) = (x[i], h[i]);
                    let mut prev = i as u32;
                    while next < end {
                        let at = next;
                        (prev, next) = decode_one(codes, next, prev);
                        if at >= last {
                            break;
                        }
                        if at >= first {
                            let near = within.test((x, h), &xi, hi, prev as usize).2;
                            words[(at - first) / 64] |= (near as u64) << (at % 64);
                        }
                    }
                    i += 1;
                }
            });
        self.mask = mask;
        self.refined = true;
    }

    /// The Verlet lists of the last build with a skin: the candidates that [`Within`] (or [`Self::refine`])
    /// narrows to the pairs within the support. None without a skin (the built lists are then exact).
    pub fn candidates(&self) -> Option<&NeighbourList> {
        self.built_verlet.then_some(&self.list)
    }

    /// Frees the exact lists' bits, for a solver that narrows the candidates pair by pair instead of
    /// refining them (see [`Within`]).
    pub fn free_exact_lists(&mut self) {
        self.mask = Vec::new();
        self.refined = false;
    }

    /// Counting sort of all particles into cells.
    fn bin(&mut self, x: &[Vector<D>], h: &[f64], support: f64) {
        let n = x.len();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in x {
            for a in 0..D {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        let h_max = h.iter().cloned().fold(0.0_f64, f64::max);
        let range = support * h_max + self.skin;
        // cells of half the largest support (a little more, so that round-off in the cell coordinates
        // cannot put a neighbour three cells away): the 5^D cells around a particle cover less volume than
        // the 3^D cells of a full support, so fewer candidates are tested
        let mut cell = range * (1.0 + 1e-9) / SUBDIVISION as f64;
        if !(cell > 0.0) || n == 0 {
            cell = 1.0;
        }
        // Keep the dense grid no larger than a few cells per particle (sparse clouds, flying particles):
        // larger cells only add candidates, they never lose a neighbour.
        let limit = (4 * n).max(64) as f64;
        loop {
            let cells: f64 = (0..D)
                .map(|a| ((hi[a] - lo[a]).max(0.0) / cell).floor() + 1.0)
                .product();
            if cells <= limit {
                break;
            }
            cell *= 1.5;
        }
        self.origin = lo;
        self.cell_size = cell;
        // a neighbour is closer than `range`, so at most ⌈range / cell⌉ cells away along each axis
        self.reach = if range > 0.0 {
            ((range / cell).ceil() as usize).clamp(1, SUBDIVISION)
        } else {
            1
        };
        for a in 0..D {
            self.dims[a] = if n == 0 {
                1
            } else {
                ((hi[a] - lo[a]).max(0.0) / cell).floor() as usize + 1
            };
        }
        let n_cells: usize = self.dims.iter().product();
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.clear();
        room_for(&mut cell_of, n);
        // (the grid has at most 4 n + 64 cells, and n < 2³² particles are listed by u32)
        cell_of.extend(x.iter().map(|p| self.cell_index(p) as u32));
        self.cell_of = cell_of;
        self.cell_start.clear();
        room_for(&mut self.cell_start, n_cells + 1);
        self.cell_start.resize(n_cells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        room_for(&mut self.sorted, n);
        self.sorted.resize(n, 0);
        // stable fill: use counts as cursors
        let mut cursor = std::mem::take(&mut self.counts);
        cursor.clear();
        room_for(&mut cursor, n_cells);
        cursor.extend_from_slice(&self.cell_start[..n_cells]);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let c = c as usize;
            self.sorted[cursor[c]] = i as u32;
            cursor[c] += 1;
        }
        self.counts = cursor;
    }

    #[inline(always)]
    fn coords(&self, p: &Vector<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for a in 0..D {
            let k = ((p[a] - self.origin[a]) / self.cell_size).floor();
            c[a] = if k <= 0.0 {
                0
            } else {
                (k as usize).min(self.dims[a] - 1)
            };
        }
        c
    }

    #[inline(always)]
    fn cell_index(&self, p: &Vector<D>) -> usize {
        let c = self.coords(p);
        let mut idx = 0;
        for a in (0..D).rev() {
            idx = idx * self.dims[a] + c[a];
        }
        idx
    }

    /// Appends to `out` every j ≠ i within `support · (hᵢ + hⱼ)/2` of particle i, in cell order (`x` and `h`
    /// are the positions and smoothing lengths the cells were binned from).
    #[inline(always)]
    fn visit(&self, (x, h): (&[Vector<D>], &[f64]), support: f64, i: usize, out: &mut Vec<u32>) {
        // (cut to one length: one bounds check on a candidate serves both)
        let h = &h[..x.len()];
        let (xi, hi) = (x[i], h[i]);
        let c = self.coords(&xi);
        let mut lo = [0usize; D];
        let mut hi_c = [0usize; D];
        for a in 0..D {
            lo[a] = c[a].saturating_sub(self.reach);
            hi_c[a] = (c[a] + self.reach).min(self.dims[a] - 1);
        }
        let half = 0.5 * support;
        let skin = self.skin;
        let i = i as u32;
        // the smallest neighbour index listed: i + 1 for half lists (query particles come first, so every
        // non-query particle passes)
        let first_j = if self.half { i + 1 } else { 0 };
        // the rows of cells along the first axis, each one contiguous range of the cell order; the other
        // axes iterate over the box lo..=hi_c, last axis outermost
        let mut cur = lo;
        loop {
            let mut row = 0;
            for a in (1..D).rev() {
                row = row * self.dims[a] + cur[a];
            }
            let first = row * self.dims[0];
            let cells = first + lo[0]..first + hi_c[0] + 1;
            let range = self.cell_start[cells.start]..self.cell_start[cells.end];
            // (half lists: a cell lists its particles in increasing index, the sort being stable, so its
            // last is its largest, and a row whose cells end below `first_j` has nothing to list. With the
            // particles in cell order that is about half the rows. Trimming the cells before `first_j` off
            // the other rows as well was slower: the search costs more than the few candidates it saves.)
            let listable = !self.half
                || cells.into_iter().any(|c| {
                    let end = self.cell_start[c + 1];
                    end > self.cell_start[c] && self.sorted[end - 1] >= first_j
                });
            if listable {
                let len = out.len();
                out.resize(len + range.len(), 0);
                let dst = &mut out[len..];
                let mut w = 0;
                for &j in &self.sorted[range] {
                    let (xj, hj) = (x[j as usize], h[j as usize]);
                    let r2 = (xj - xi).norm_squared();
                    let rmax = half * (hi + hj) + skin;
                    dst[w] = j;
                    w += ((r2 < rmax * rmax) & (j != i) & (j >= first_j)) as usize;
                }
                out.truncate(len + w);
            }
            // advance the multi-index over the axes after the first
            let mut a = 1;
            loop {
                if a >= D {
                    return;
                }
                if cur[a] < hi_c[a] {
                    cur[a] += 1;
                    break;
                }
                cur[a] = lo[a];
                a += 1;
            }
        }
    }

    /// All particles of the last build sorted by cell (stable within a cell): a locality order.
    pub fn cell_order(&self) -> &[u32] {
        &self.sorted
    }
}

/// The test oracle: every j ≠ i with `|xᵢ − xⱼ| < support · (hᵢ + hⱼ)/2`, in increasing j.
pub fn brute_force<const D: usize>(x: &[Vector<D>], h: &[f64], support: f64, i: usize) -> Vec<u32> {
    brute_force_with_skin(x, h, support, 0.0, i)
}

/// [`brute_force`] with a skin: every j ≠ i with `|xᵢ − xⱼ| < support · (hᵢ + hⱼ)/2 + skin`.
pub fn brute_force_with_skin<const D: usize>(
    x: &[Vector<D>],
    h: &[f64],
    support: f64,
    skin: f64,
    i: usize,
) -> Vec<u32> {
    (0..x.len())
        .filter(|&j| {
            j != i && {
                let rmax = support * 0.5 * (h[i] + h[j]) + skin;
                (x[j] - x[i]).norm_squared() < rmax * rmax
            }
        })
        .map(|j| j as u32)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn check<const D: usize>(x: &[Vector<D>], h: &[f64]) {
        let mut cl = CellList::<D>::new();
        cl.build_all(x, h, 2.0, x.len());
        let mut filtered = CellList::<D>::new();
        filtered.build(x, h, 2.0, x.len(), |i, j| !(i + j).is_multiple_of(3));
        for i in 0..x.len() {
            let mut got = cl.list.of(i).to_vec();
            got.sort_unstable();
            let expected = brute_force(x, h, 2.0, i);
            assert_eq!(got, expected, "particle {i}");
            let mut got = filtered.list.of(i).to_vec();
            got.sort_unstable();
            let kept: Vec<u32> = expected
                .into_iter()
                .filter(|&j| !(i + j as usize).is_multiple_of(3))
                .collect();
            assert_eq!(got, kept, "particle {i}, filtered");
        }
    }

    /// The rows of `list`, decoded.
    fn rows_of(list: &NeighbourList) -> Vec<Vec<u32>> {
        (0..list.len()).map(|i| list.of(i)).collect()
    }

    /// The lists joined wave by wave equal the lists appended one particle after another, for sizes of one
    /// partial block up to several waves with a partial last block, and reused scratch of another size, in
    /// parallel and on one thread.
    #[test]
    fn gathered_lists_join_every_wave_in_order() {
        let fill = |i: usize, buf: &mut Vec<u32>| {
            for k in 0..(i * 7 + 3) % 11 {
                buf.push((i * 13 + k) as u32);
            }
        };
        let mut scratch = Scratch::default();
        let mut counts = Vec::new();
        for (n, serial) in [
            0,
            1,
            700,
            BLOCK * WAVE,
            3 * BLOCK * WAVE + 2 * BLOCK + 17,
            5000,
        ]
        .into_iter()
        .flat_map(|n| [(n, false), (n, true)])
        {
            let mut out = NeighbourList::default();
            gather(&mut scratch, &mut counts, (n, serial), &mut out, fill);
            let expected: Vec<Vec<u32>> = (0..n)
                .map(|i| {
                    let mut row = Vec::new();
                    fill(i, &mut row);
                    row
                })
                .collect();
            assert_eq!(out.len(), n);
            assert_eq!(rows_of(&out), expected, "{n} particles");
            assert_eq!(out.pairs(), expected.iter().map(Vec::len).sum::<usize>());
            for (i, row) in expected.iter().enumerate() {
                assert_eq!(out.count(i), row.len(), "{n} particles, row {i}");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Any indices come back as they went in: differences of every size either way, indices whose
        /// halves look like the code of a far index, the largest indices, rows longer than a buffer.
        #[test]
        fn coded_rows_decode_to_their_indices(
            rows in proptest::collection::vec(
                proptest::collection::vec(
                    prop_oneof![
                        0u32..70_000,
                        any::<u32>(),
                        Just(0x8000u32),
                        Just(0x8000_8000u32),
                        Just(u32::MAX),
                    ],
                    0..300,
                ),
                1..40,
            )
        ) {
            let mut scratch = Scratch::default();
            let mut counts = Vec::new();
            let mut out = NeighbourList::default();
            gather(&mut scratch, &mut counts, (rows.len(), false), &mut out, |i, buf| {
                buf.extend_from_slice(&rows[i]);
            });
            prop_assert_eq!(rows_of(&out), rows.clone());
            for (i, row) in rows.iter().enumerate() {
                prop_assert_eq!(out.count(i), row.len());
            }
            prop_assert_eq!(out.pairs(), rows.iter().map(Vec::len).sum::<usize>());
        }
    }

    /// Slabs cover the particles in order, are at least the minimum size (but the last), and keep every
    /// pair (i < j) within a slab or two neighbouring ones; a cell-ordered cloud gives many, a shuffled
    /// one few.
    #[test]
    fn slabs_keep_every_pair_within_two_neighbouring_slabs() {
        let mut s = 5;
        let x: Vec<Vector<3>> = (0..4000)
            .map(|_| Vector::<3>::new(lcg(&mut s), lcg(&mut s), 0.2 * lcg(&mut s)))
            .collect();
        let h = vec![0.02; x.len()];
        let mut cl = CellList::<3>::new();
        cl.build_all(&x, &h, 2.0, x.len());
        let order: Vec<usize> = cl.cell_order().iter().map(|&k| k as usize).collect();
        let sorted: Vec<Vector<3>> = order.iter().map(|&k| x[k]).collect();
        let mut out = Vec::new();
        for (cloud, many) in [(&x, false), (&sorted, true)] {
            let mut cl = CellList::<3>::new();
            cl.build_all(cloud, &h, 2.0, cloud.len());
            // the last 500 are not query-side reals (as ghosts would be)
            let n = cloud.len() - 500;
            for min_size in [1, 50, 400] {
                cl.list.slabs(n, min_size, &mut out);
                assert_eq!(out.first(), Some(&0));
                assert_eq!(out.last(), Some(&n));
                let slab_of = |i: usize| out.partition_point(|&b| b <= i) - 1;
                for s in 0..out.len() - 1 {
                    assert!(out[s] < out[s + 1]);
                    assert!(out[s + 1] - out[s] >= min_size || out[s + 1] == n);
                }
                for i in 0..n {
                    for j in cl.list.of(i) {
                        let j = j as usize;
                        if j > i && j < n {
                            let (si, sj) = (slab_of(i), slab_of(j));
                            assert!(sj == si || sj == si + 1, "pair {i} {j}: slabs {si} {sj}");
                        }
                    }
                }
                if min_size == 50 {
                    let slabs = out.len() - 1;
                    assert_eq!(slabs > 5, many, "{slabs} slabs");
                }
            }
        }
        let empty = NeighbourList::default();
        empty.slabs(0, 10, &mut out);
        assert_eq!(out, vec![0]);
    }

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn particles_exactly_on_cell_faces() {
        // a lattice whose spacing equals the cell size: every particle sits on a face
        let mut x = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                x.push(Vector::<2>::new(i as f64 * 0.2, j as f64 * 0.2));
            }
        }
        let h = vec![0.1; x.len()];
        check(&x, &h);
        let h2: Vec<f64> = (0..x.len()).map(|k| 0.1 + 0.05 * (k % 3) as f64).collect();
        check(&x, &h2);
    }

    #[test]
    fn clustered_cloud_3d() {
        let mut s = 7;
        let mut x = Vec::new();
        for c in 0..4 {
            let centre = Vector::<3>::new(c as f64, 0.5 * c as f64, 0.0);
            for _ in 0..60 {
                x.push(centre + Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.1);
            }
        }
        let h: Vec<f64> = (0..x.len()).map(|_| 0.02 + 0.05 * lcg(&mut s)).collect();
        check(&x, &h);
    }

    /// Half lists of particles numbered in cell order, of which the search skips the rows of cells that hold
    /// only lower indices: what the brute force lists from a higher index, in 2-D and 3-D, with a skin or
    /// without, with some particles out of order (as they move between two sorts) and the last ones not
    /// query particles (as ghosts).
    #[test]
    fn half_lists_of_cell_ordered_particles_list_every_higher_neighbour() {
        fn run<const D: usize>(seed: u64) {
            let mut s = seed;
            let x: Vec<Vector<D>> = (0..1500)
                .map(|_| {
                    Vector::<D>::from_fn(|a, _| (if a == 2 { 0.3 } else { 1.0 }) * lcg(&mut s))
                })
                .collect();
            let h: Vec<f64> = (0..x.len()).map(|_| 0.015 + 0.02 * lcg(&mut s)).collect();
            let mut cl = CellList::<D>::new();
            cl.build_all(&x, &h, 2.0, x.len());
            let mut order: Vec<usize> = cl.cell_order().iter().map(|&k| k as usize).collect();
            let len = order.len();
            for k in (0..len).step_by(97) {
                order.swap(k, (k * 31 + 7) % len);
            }
            let xs: Vec<Vector<D>> = order.iter().map(|&k| x[k]).collect();
            let hs: Vec<f64> = order.iter().map(|&k| h[k]).collect();
            let n_query = xs.len() - 100;
            for skin in [0.0, 0.01] {
                let mut cl = CellList::<D>::new();
                cl.set_skin(skin);
                cl.set_half(true);
                cl.build_all(&xs, &hs, 2.0, n_query);
                let built = cl.built_lists();
                for i in 0..n_query {
                    let mut got = built.of(i).to_vec();
                    got.sort_unstable();
                    let want: Vec<u32> = brute_force_with_skin(&xs, &hs, 2.0, skin, i)
                        .into_iter()
                        .filter(|&j| j as usize > i)
                        .collect();
                    assert_eq!(got, want, "{D}-D, skin {skin}, particle {i}");
                }
            }
        }
        run::<2>(3);
        run::<3>(4);
    }

    #[test]
    fn a_skin_lists_the_pairs_within_the_range_plus_the_skin() {
        let mut s = 11;
        let x: Vec<Vector<3>> = (0..300)
            .map(|_| Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)))
            .collect();
        let h: Vec<f64> = (0..x.len()).map(|_| 0.04 + 0.03 * lcg(&mut s)).collect();
        // the last 40 are not query particles (as ghosts): half lists keep them whatever their index
        let n_query = x.len() - 40;
        let listed = |half: bool, i: usize, j: u32| !half || j as usize > i;
        for half in [false, true] {
            for skin in [0.0, 0.013, 0.2] {
                let mut cl = CellList::<3>::new();
                cl.set_skin(skin);
                cl.set_half(half);
                cl.build_all(&x, &h, 2.0, n_query);
                assert_eq!(cl.is_half(), half);
                let built = cl.built_lists();
                for i in 0..n_query {
                    let mut got = built.of(i).to_vec();
                    got.sort_unstable();
                    let want: Vec<u32> = brute_force_with_skin(&x, &h, 2.0, skin, i)
                        .into_iter()
                        .filter(|&j| listed(half, i, j))
                        .collect();
                    assert_eq!(got, want, "skin {skin}, half {half}, particle {i}");
                }
                // the particles move by less than half the skin, some are excluded: the refined lists are
                // the exact lists of the new positions
                let moved: Vec<Vector<3>> = x
                    .iter()
                    .map(|p| {
                        p + Vector::<3>::new(
                            lcg(&mut s) - 0.5,
                            lcg(&mut s) - 0.5,
                            lcg(&mut s) - 0.5,
                        ) * skin
                            * 0.5
                    })
                    .collect();
                let interacts: Vec<bool> = (0..x.len()).map(|j| j % 7 != 3).collect();
                cl.refine(&moved, &h, 2.0, &interacts);
                if skin > 0.0 {
                    for i in 0..n_query {
                        let mut got = cl.exact().of(i);
                        got.sort_unstable();
                        let want: Vec<u32> = brute_force(&moved, &h, 2.0, i)
                            .into_iter()
                            .filter(|&j| interacts[j as usize] && listed(half, i, j))
                            .collect();
                        assert_eq!(got, want, "skin {skin}, half {half}, particle {i}, refined");
                    }
                }
            }
        }
    }

    /// The exact lists' rows are the Verlet rows' candidates within the support, in the Verlet order, with
    /// counts and a total to match: rows that start and end inside a word, span words, are empty, or lie
    /// across the runs of words the refinement fills in parallel.
    #[test]
    fn exact_rows_are_the_verlet_rows_filtered_in_order() {
        let mut s = 3;
        // every 97th particle far from the others with a small h (empty rows), most with a few dozen
        // candidates
        let x: Vec<Vector<3>> = (0..3000)
            .map(|k| {
                let p = Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s));
                if k % 97 == 0 {
                    p.add_scalar(10.0)
                } else {
                    p
                }
            })
            .collect();
        let h: Vec<f64> = (0..x.len())
            .map(|k| {
                if k % 97 == 0 {
                    1e-4
                } else {
                    0.05 + 0.03 * lcg(&mut s)
                }
            })
            .collect();
        let interacts: Vec<bool> = (0..x.len()).map(|j| j % 11 != 5).collect();
        let n_query = x.len() - 100;
        for half in [false, true] {
            let mut cl = CellList::<3>::new();
            cl.set_skin(0.03);
            cl.set_half(half);
            cl.build_all(&x, &h, 2.0, n_query);
            assert!(cl.exact().is_empty(), "no exact lists before a refinement");
            let moved: Vec<Vector<3>> = x
                .iter()
                .map(|p| p + Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.01)
                .collect();
            cl.refine(&moved, &h, 2.0, &interacts);
            let verlet = cl.candidates().expect("lists with a skin");
            assert!(
                verlet.pairs() > 2 * MASK_RUN * 64,
                "{} candidates",
                verlet.pairs()
            );
            let exact = cl.exact();
            assert_eq!(exact.len(), n_query);
            let within = Within::new(2.0, &interacts);
            let mut total = 0;
            let mut empty = 0;
            for i in 0..n_query {
                let want: Vec<u32> = verlet
                    .of(i)
                    .iter()
                    .copied()
                    .filter(|&j| within.test((&moved, &h), &moved[i], h[i], j as usize).2)
                    .collect();
                assert_eq!(exact.of(i), want, "half {half}, particle {i}");
                assert_eq!(exact.count(i), want.len(), "half {half}, particle {i}");
                total += want.len();
                empty += want.is_empty() as usize;
            }
            assert_eq!(exact.pairs(), total);
            assert!(empty > 10 && total > 0, "{empty} empty rows");
            // freeing the bits leaves no rows, as a build does until its refinement
            cl.free_exact_lists();
            assert!(cl.exact().is_empty());
        }
        // without a skin the built lists are the exact ones
        let mut cl = CellList::<3>::new();
        cl.build_all(&x, &h, 2.0, n_query);
        let exact = cl.exact();
        for i in 0..n_query {
            let got = exact.of(i);
            assert_eq!(got, cl.list.of(i), "particle {i}");
            assert_eq!(exact.count(i), got.len());
        }
        assert_eq!(exact.pairs(), cl.list.pairs());
    }

    /// Particles numbered in no spatial order list neighbours tens of thousands of indices away (coded in
    /// full): the exact rows are still the Verlet rows filtered in order, across the refinement's runs.
    #[test]
    fn exact_rows_of_far_indices_are_the_verlet_rows_filtered_in_order() {
        let (side, mut s) = (300, 17);
        let n = side * side;
        // the lattice sites shuffled: neighbours in space are far apart in index
        let mut sites: Vec<usize> = (0..n).collect();
        for k in (1..n).rev() {
            sites.swap(k, (lcg(&mut s) * (k + 1) as f64) as usize);
        }
        let x: Vec<Vector<2>> = sites
            .iter()
            .map(|&site| {
                Vector::<2>::new(
                    (site % side) as f64 + 0.2 * lcg(&mut s),
                    (site / side) as f64 + 0.2 * lcg(&mut s),
                )
            })
            .collect();
        let h = vec![1.2; n];
        let interacts: Vec<bool> = (0..n).map(|j| j % 13 != 4).collect();
        for half in [false, true] {
            let mut cl = CellList::<2>::new();
            cl.set_skin(0.3);
            cl.set_half(half);
            cl.build_all(&x, &h, 2.0, n);
            let moved: Vec<Vector<2>> = x
                .iter()
                .map(|p| p + Vector::<2>::new(lcg(&mut s) - 0.5, lcg(&mut s) - 0.5) * 0.1)
                .collect();
            cl.refine(&moved, &h, 2.0, &interacts);
            let verlet = cl.candidates().expect("lists with a skin");
            assert!(
                verlet.codes.len() > verlet.pairs() + verlet.pairs() / 4,
                "many indices are coded in full"
            );
            assert!(verlet.codes.len() > 8 * MASK_RUN * 64);
            let (exact, within) = (cl.exact(), Within::new(2.0, &interacts));
            let mut total = 0;
            for i in 0..n {
                let want: Vec<u32> = verlet
                    .of(i)
                    .into_iter()
                    .filter(|&j| within.test((&moved, &h), &moved[i], h[i], j as usize).2)
                    .collect();
                assert_eq!(exact.of(i), want, "half {half}, particle {i}");
                assert_eq!(exact.count(i), want.len());
                total += want.len();
                if i % 997 == 0 {
                    let mut all = verlet.of(i);
                    all.sort_unstable();
                    let listed: Vec<u32> = brute_force_with_skin(&x, &h, 2.0, 0.3, i)
                        .into_iter()
                        .filter(|&j| !half || j as usize > i)
                        .collect();
                    assert_eq!(all, listed, "half {half}, particle {i}");
                }
            }
            assert_eq!(exact.pairs(), total);
        }
    }

    /// A row with more neighbours than a [`RowBuf`] holds comes in several pieces, which join to the row.
    #[test]
    fn long_exact_rows_come_in_pieces() {
        let x: Vec<Vector<1>> = (0..1500).map(|k| Vector::<1>::new(k as f64)).collect();
        let h = vec![500.0; x.len()];
        let interacts: Vec<bool> = (0..x.len()).map(|j| j % 5 != 2).collect();
        let mut cl = CellList::<1>::new();
        cl.set_skin(40.0);
        cl.build_all(&x, &h, 2.0, x.len());
        cl.refine(&x, &h, 2.0, &interacts);
        let exact = cl.exact();
        let mut buf = RowBuf::default();
        for i in [0, 1, 700, 1499] {
            let want: Vec<u32> = brute_force(&x, &h, 2.0, i)
                .into_iter()
                .filter(|&j| interacts[j as usize])
                .collect();
            assert!(want.len() > 2 * ROW_BUF);
            let mut pieces = Vec::new();
            let mut cursor = exact.start(i);
            while let Some(row) = exact.next_chunk(&mut cursor, &mut buf) {
                pieces.push(row.to_vec());
            }
            assert!(pieces.len() >= 3, "{} pieces", pieces.len());
            let mut got = pieces.concat();
            got.sort_unstable();
            assert_eq!(got, want, "particle {i}");
        }
    }

    #[test]
    fn query_subset_and_filter() {
        let x: Vec<Vector<1>> = (0..20).map(|i| Vector::<1>::new(i as f64 * 0.1)).collect();
        let h = vec![0.11; 20];
        let mut cl = CellList::<1>::new();
        cl.build(&x, &h, 2.0, 5, |_, j| j % 2 == 0);
        assert_eq!(cl.list.len(), 5);
        assert_eq!(cl.list.of(2), &[0, 4]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn same_pairs_as_brute_force_random(
            pts in proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.01..0.15f64), 1..120)
        ) {
            let x: Vec<Vector<2>> = pts.iter().map(|p| Vector::<2>::new(p.0, p.1)).collect();
            let h: Vec<f64> = pts.iter().map(|p| p.2).collect();
            check(&x, &h);
        }

        #[test]
        fn same_pairs_as_brute_force_perturbed_lattice(
            jitter in proptest::collection::vec((-0.3..0.3f64, -0.3..0.3f64, -0.3..0.3f64), 64)
        ) {
            let mut x = Vec::new();
            for (k, j) in jitter.iter().enumerate() {
                let (a, b, c) = (k % 4, (k / 4) % 4, k / 16);
                x.push(Vector::<3>::new(
                    (a as f64 + j.0) * 0.1, (b as f64 + j.1) * 0.1, (c as f64 + j.2) * 0.1));
            }
            let h = vec![0.06; x.len()];
            check(&x, &h);
        }
    }
}
