//! Neighbour lists in compressed sparse row form with each index a 16-bit difference from the one before
//! it where it fits, and the rows read a piece at a time ([`Rows`], [`RowBuf`]).

use super::exact::Exact;

/// The code that marks an index written out in full, in the two codes after it (low half first).
pub(super) const FAR: u16 = 0x8000;

/// Neighbour lists in compressed sparse row form, each index coded as its difference from the one before it
/// in the row (the first: from the query particle's own), in one 16-bit code when that difference is
/// within ±32767, else as `FAR` (0x8000) and the index in two more codes. Particles are renumbered in cell order
/// and a row lists its candidates cell by cell, so nearly all differences are small: a row takes a little
/// more than half the memory of 32-bit indices. Rows are read with [`Rows`].
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// `n_query + 1` offsets into `codes`.
    pub(super) offsets: Vec<usize>,
    pub(super) codes: Vec<u16>,
    /// Number of entries (pairs).
    pub(super) pairs: usize,
}

/// Row `i` of `rows`, collected.
pub(super) fn row_of<R: Rows>(rows: R, i: usize) -> Vec<u32> {
    let (mut out, mut buf) = (Vec::new(), RowBuf::default());
    let mut cursor = rows.start(i);
    while let Some(row) = rows.next_chunk(&mut cursor, &mut buf) {
        out.extend_from_slice(row);
    }
    out
}

/// Appends row `i`'s neighbours `row` to `out`, coded.
#[inline]
pub(super) fn encode(i: usize, row: &[u32], out: &mut Vec<u16>) {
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
pub(super) fn decode_one(codes: &[u16], next: usize, prev: u32) -> (u32, usize) {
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
    pub(super) fn heap_bytes(&self) -> usize {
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
pub struct RowBuf(pub(super) [u32; ROW_BUF]);

impl Default for RowBuf {
    fn default() -> Self {
        Self([0; ROW_BUF])
    }
}

/// Where a loop is in a row of [`Rows`]: the next code of the lists, the row's end, and the entry before
/// the next (the query particle at the row's start).
#[derive(Debug, Clone, Copy)]
pub struct Cursor {
    pub(super) next: usize,
    pub(super) end: usize,
    pub(super) prev: u32,
}

impl Cursor {
    /// The start of row `i` of lists with these offsets.
    #[inline(always)]
    pub(super) fn of(offsets: &[usize], i: usize) -> Self {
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
pub(super) fn near_four(c: [u16; 4], prev: u32) -> [u32; 4] {
    let d = c.map(|c| c as i16 as i32 as u32);
    let j0 = prev.wrapping_add(d[0]);
    let j1 = j0.wrapping_add(d[1]);
    let j2 = j1.wrapping_add(d[2]);
    [j0, j1, j2, j2.wrapping_add(d[3])]
}

/// Whether one of four codes is [`FAR`]: a 16-bit lane of `c ^ FAR…` is zero.
#[inline(always)]
pub(super) fn any_far(c: [u16; 4]) -> bool {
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
pub(super) fn decode(
    codes: &[u16],
    mask: Option<&[u64]>,
    cursor: &mut Cursor,
    buf: &mut RowBuf,
) -> usize {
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
