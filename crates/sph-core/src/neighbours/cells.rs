//! The cell-linked list: particles binned by counting sort, lists built block by block in parallel and
//! joined in order, Verlet lists refined to the exact pairs.

use rayon::prelude::*;

use super::coded::{decode_one, encode, NeighbourList};
use super::exact::{Exact, Within};
use crate::exec::task_len;
use crate::memory::{keep_room, room_for};
use crate::types::Vector;

pub(super) const BLOCK: usize = 512;

/// Words of the exact lists' bits that one task of a refinement fills (64 candidates each).
pub(super) const MASK_RUN: usize = 256;

/// Blocks filled at once before they are appended to the lists (at least; more with many threads): the
/// scratch then holds the lists of one wave of blocks, not a second copy of all of them.
pub(super) const WAVE: usize = 32;

/// Neighbours a block's row buffer has room for before it grows.
pub(super) const ROW_RESERVE: usize = 1024;

/// The blocks' buffers of a build, reused from build to build, and the room every block's codes have (see
/// [`gather`]).
#[derive(Debug, Default)]
pub(super) struct Scratch {
    pub(super) blocks: Vec<BlockRows>,
    pub(super) room: usize,
}

/// One block's share of a build: the row being filled and the block's coded rows.
#[derive(Debug, Default)]
pub(super) struct BlockRows {
    pub(super) row: Vec<u32>,
    pub(super) codes: Vec<u16>,
    pub(super) pairs: usize,
}

/// Fills `out` with the lists of `n_query` particles, `fill(i, row)` appending the neighbours of i to an
/// empty `row`: in parallel over blocks of particles, each block coding its rows into its own reused buffer,
/// a wave of blocks at a time, each wave appended in block order (so the lists do not depend on the number
/// of threads); `serial`: the blocks one after the other on the calling thread.
pub(super) fn gather<F>(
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

/// Cells per support length.
pub(super) const SUBDIVISION: usize = 2;

/// Cell-linked-list search with its scratch buffers, reused from step to step.
#[derive(Debug)]
pub struct CellList<const D: usize> {
    pub(super) origin: [f64; D],
    pub(super) cell_size: f64,
    /// How many cells along each axis a neighbour can be away.
    pub(super) reach: usize,
    /// The margin added to every pair's range (a Verlet skin; 0 by default).
    pub(super) skin: f64,
    /// Half lists: each pair of query particles once (see [`Self::set_half`]), from the next build on, and
    /// in the last build.
    pub(super) half: bool,
    pub(super) built_half: bool,
    /// Builds and refines on the calling thread alone (see [`Self::set_serial`]).
    pub(super) serial: bool,
    /// Whether the last build made Verlet lists (it had a skin), and whether they were refined since.
    pub(super) built_verlet: bool,
    pub(super) refined: bool,
    pub(super) dims: [usize; D],
    /// The cell of every particle (fewer than 2³² cells: see [`Self::bin`]).
    pub(super) cell_of: Vec<u32>,
    pub(super) cell_start: Vec<usize>,
    pub(super) sorted: Vec<u32>,
    pub(super) counts: Vec<usize>,
    pub(super) scratch: Scratch,
    /// The neighbour lists of the last build: the exact lists without a skin, the Verlet lists with one.
    pub list: NeighbourList,
    /// With a skin, the bits of the pairs in `list` within the support at the last refinement (see
    /// [`Exact`]).
    pub(super) mask: Vec<u64>,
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

    pub(super) fn build_inner<F>(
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
    pub(super) fn bin(&mut self, x: &[Vector<D>], h: &[f64], support: f64) {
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
    pub(super) fn coords(&self, p: &Vector<D>) -> [usize; D] {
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
    pub(super) fn cell_index(&self, p: &Vector<D>) -> usize {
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
    pub(super) fn visit(
        &self,
        (x, h): (&[Vector<D>], &[f64]),
        support: f64,
        i: usize,
        out: &mut Vec<u32>,
    ) {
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
