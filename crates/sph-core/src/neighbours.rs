//! Neighbour search: a cell-linked list built by counting sort, and neighbour lists in CSR form.
//!
//! Cells are cubes of edge `SUPPORT · h_max` (2 h_max for the cubic spline), so every neighbour of a particle
//! lies in its own cell or one of the 3^D − 1 around it. Particles j are neighbours of i when
//! `|xᵢ − xⱼ| < SUPPORT · hᵢⱼ` with `hᵢⱼ = (hᵢ + hⱼ)/2`, a symmetric relation, so pair forces can be made
//! antisymmetric and momentum is conserved. The lists are rebuilt each step in parallel over blocks of
//! particles; the order inside a list is the cell order, which does not depend on
//! the number of threads. There is no fixed neighbour limit: the arrays grow as needed and are reused.
//! Each block of 512 query particles writes into its own reused buffer; the buffers are joined in order.

use rayon::prelude::*;

use crate::Vector;

/// Neighbour lists in compressed sparse row form: the neighbours of `i` are
/// `indices[offsets[i]..offsets[i + 1]]`.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// `n_query + 1` offsets into `indices`.
    pub offsets: Vec<usize>,
    /// Neighbour indices.
    pub indices: Vec<u32>,
}

impl NeighbourList {
    /// The neighbours of particle `i`.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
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
        self.indices.len()
    }
}

const BLOCK: usize = 512;

/// Cell-linked-list search with its scratch buffers, reused from step to step.
#[derive(Debug)]
pub struct CellList<const D: usize> {
    origin: [f64; D],
    cell_size: f64,
    dims: [usize; D],
    cell_of: Vec<usize>,
    cell_start: Vec<usize>,
    sorted: Vec<u32>,
    counts: Vec<usize>,
    scratch: Vec<Vec<u32>>,
    /// The neighbour lists of the last build.
    pub list: NeighbourList,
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
            dims: [1; D],
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            sorted: Vec::new(),
            counts: Vec::new(),
            scratch: Vec::new(),
            list: NeighbourList::default(),
        }
    }

    /// Reserves room for `n` particles with about `nnei` neighbours each (at most 1024 each: it is a hint,
    /// the lists grow as needed, and a mistyped NNEI must not reserve all memory).
    pub fn reserve(&mut self, n: usize, nnei: usize) {
        self.list.indices.reserve(n.saturating_mul(nnei.min(1024)));
    }

    /// Sorts all particles `x` (positions, all finite) into cells and builds the neighbour lists of the first
    /// `n_query` of them. `keep(i, j)` may reject a candidate pair (inactive particles, non-interacting parts).
    pub fn build<F>(&mut self, x: &[Vector<D>], h: &[f64], support: f64, n_query: usize, keep: F)
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        self.bin(x, h, support);
        let n_blocks = n_query.div_ceil(BLOCK);
        // One pass: each block of query particles fills its own reused buffer, then the buffers are
        // concatenated in block order (so the lists do not depend on the number of threads).
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.resize_with(n_blocks.max(scratch.len()), Vec::new);
        let mut counts = std::mem::take(&mut self.counts);
        counts.clear();
        counts.resize(n_query, 0);
        {
            let this = &*self;
            scratch[..n_blocks]
                .par_iter_mut()
                .zip(counts.par_chunks_mut(BLOCK))
                .enumerate()
                .for_each(|(b, (buf, cnt))| {
                    buf.clear();
                    for (k, c) in cnt.iter_mut().enumerate() {
                        let i = b * BLOCK + k;
                        let before = buf.len();
                        this.visit(x, h, support, i, |j| {
                            if keep(i, j) {
                                buf.push(j as u32);
                            }
                        });
                        *c = buf.len() - before;
                    }
                });
        }
        let mut offsets = std::mem::take(&mut self.list.offsets);
        offsets.clear();
        offsets.reserve(n_query + 1);
        offsets.push(0);
        let mut total = 0;
        for &c in &counts {
            total += c;
            offsets.push(total);
        }
        let mut indices = std::mem::take(&mut self.list.indices);
        indices.clear();
        indices.reserve(total);
        for buf in &scratch[..n_blocks] {
            indices.extend_from_slice(buf);
        }
        self.counts = counts;
        self.scratch = scratch;
        self.list.offsets = offsets;
        self.list.indices = indices;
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
        let mut cell = support * h_max;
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
        cell_of.extend(x.iter().map(|p| self.cell_index(p)));
        self.cell_of = cell_of;
        self.cell_start.clear();
        self.cell_start.resize(n_cells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c + 1] += 1;
        }
        for c in 0..n_cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        // stable fill: use counts as cursors
        let mut cursor = std::mem::take(&mut self.counts);
        cursor.clear();
        cursor.extend_from_slice(&self.cell_start[..n_cells]);
        for (i, &c) in self.cell_of.iter().enumerate() {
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

    /// Calls `f(j)` for every j ≠ i within `support · (hᵢ + hⱼ)/2` of particle i.
    #[inline(always)]
    fn visit(&self, x: &[Vector<D>], h: &[f64], support: f64, i: usize, mut f: impl FnMut(usize)) {
        let xi = x[i];
        let hi = h[i];
        let c = self.coords(&xi);
        let mut lo = [0usize; D];
        let mut hi_c = [0usize; D];
        for a in 0..D {
            lo[a] = c[a].saturating_sub(1);
            hi_c[a] = (c[a] + 1).min(self.dims[a] - 1);
        }
        // iterate over the box lo..=hi_c, last axis outermost
        let mut cur = lo;
        loop {
            let mut idx = 0;
            for a in (0..D).rev() {
                idx = idx * self.dims[a] + cur[a];
            }
            for &j in &self.sorted[self.cell_start[idx]..self.cell_start[idx + 1]] {
                let j = j as usize;
                if j == i {
                    continue;
                }
                let r2 = (x[j] - xi).norm_squared();
                let rmax = support * 0.5 * (hi + h[j]);
                if r2 < rmax * rmax {
                    f(j);
                }
            }
            // advance the multi-index
            let mut a = 0;
            loop {
                if a == D {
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
    (0..x.len())
        .filter(|&j| {
            j != i && {
                let rmax = support * 0.5 * (h[i] + h[j]);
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
        cl.build(x, h, 2.0, x.len(), |_, _| true);
        for i in 0..x.len() {
            let mut got = cl.list.of(i).to_vec();
            got.sort_unstable();
            assert_eq!(got, brute_force(x, h, 2.0, i), "particle {i}");
        }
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
