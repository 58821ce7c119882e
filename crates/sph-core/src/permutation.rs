//! Reordering many arrays by one permutation, in place.
//!
//! The sort by cell reorders every particle field by the same permutation. Following its cycles field by
//! field makes each field's walk a chain of dependent loads (the next index is read from where the last one
//! pointed), which at a million particles waits on memory at every link. [`Cycles`] follows the cycles once
//! and lists them; each field is then moved along that list, whose indices come in order, so its loads do not
//! wait on one another.

/// The cycles of a permutation, listed once to reorder any number of arrays by it (see [`Cycles::plan`]).
#[derive(Debug, Clone, Default)]
pub struct Cycles {
    /// Each cycle of two or more indices as `k₀ k₁ … k_m k₀`, with `k_{i+1} = order[k_i]`; fixed points
    /// are left out.
    walk: Vec<u32>,
}

impl Cycles {
    /// An empty plan with room for the cycles of a permutation of `n` indices (at most `n + n/2` entries).
    pub fn with_capacity(n: usize) -> Self {
        Self {
            walk: Vec::with_capacity(n + n / 2),
        }
    }

    /// Lists the cycles of `order`, a permutation of `0..order.len()` (new index `k` is to hold old item
    /// `order[k]`), for [`Cycles::apply`]. The indices visited are marked in `order`'s top bit, which is
    /// cleared again before the call returns, so no other scratch is needed.
    ///
    /// # Panics
    /// If `order` is no permutation, or has 2³¹ entries or more (as many particles would take some 1.3 TB).
    pub fn plan(&mut self, order: &mut [u32]) {
        const SEEN: u32 = 1 << 31;
        assert!(order.len() < SEEN as usize, "too many particles");
        self.walk.clear();
        for start in 0..order.len() {
            let next = order[start];
            if next & SEEN != 0 || next as usize == start {
                continue;
            }
            self.walk.push(start as u32);
            let mut k = start;
            loop {
                let src = order[k];
                // (an index seen before, or one out of range, would make this no permutation)
                assert!((src as usize) < order.len(), "not a permutation");
                order[k] = src | SEEN;
                self.walk.push(src);
                if src as usize == start {
                    break;
                }
                k = src as usize;
            }
        }
        for o in order.iter_mut() {
            *o &= !SEEN;
        }
    }

    /// Reorders `v` by the planned permutation: new `v[k]` is old `v[order[k]]`. `v` must have as many
    /// items as the permutation.
    pub fn apply<T: Copy>(&self, v: &mut [T]) {
        let walk = &self.walk;
        let mut i = 0;
        while i < walk.len() {
            let start = walk[i];
            let first = v[start as usize];
            let mut dst = start as usize;
            i += 1;
            loop {
                let src = walk[i];
                i += 1;
                if src == start {
                    v[dst] = first;
                    break;
                }
                v[dst] = v[src as usize];
                dst = src as usize;
            }
        }
    }

    /// The heap bytes the plan uses.
    pub fn bytes(&self) -> usize {
        crate::memory::used(&self.walk)
    }
}

#[cfg(test)]
mod tests {
    use super::Cycles;

    /// The listed cycles move each array as the plain gather `new[k] = old[order[k]]` does, for
    /// permutations with fixed points, long cycles and many short ones, with one plan reused; and the plan
    /// leaves `order` as it found it.
    #[test]
    fn moving_along_the_cycles_is_the_gather() {
        let mut cycles = Cycles::default();
        // k ↦ k·stride mod n is a permutation when stride and n are coprime
        for (n, stride) in [
            (0usize, 1usize),
            (1, 1),
            (7, 3),
            (100, 37),
            (64, 63),
            (1000, 1),
            (999, 2),
        ] {
            let order: Vec<u32> = (0..n).map(|k| ((k * stride) % n) as u32).collect();
            let mut planned = order.clone();
            cycles.plan(&mut planned);
            assert_eq!(planned, order, "n {n} stride {stride}");
            let old: Vec<u64> = (0..n as u64).map(|k| k * k + 1).collect();
            let want: Vec<u64> = order.iter().map(|&k| old[k as usize]).collect();
            let mut v = old.clone();
            cycles.apply(&mut v);
            assert_eq!(v, want, "n {n} stride {stride}");
            // items of several numbers move whole
            let mut pairs: Vec<[f64; 2]> = old.iter().map(|&k| [k as f64, -(k as f64)]).collect();
            cycles.apply(&mut pairs);
            let want: Vec<[f64; 2]> = want.iter().map(|&k| [k as f64, -(k as f64)]).collect();
            assert_eq!(pairs, want);
        }
        // an involution (pairs swapped) and a cycle of 3 beside a fixed point
        for (order, want) in [
            (
                vec![1, 0, 3, 2, 5, 4, 7, 6, 9, 8],
                vec![1u8, 0, 3, 2, 5, 4, 7, 6, 9, 8],
            ),
            (vec![2, 0, 1, 3], vec![2, 0, 1, 3]),
        ] {
            let mut planned = order.clone();
            cycles.plan(&mut planned);
            let mut v: Vec<u8> = (0..order.len() as u8).collect();
            cycles.apply(&mut v);
            assert_eq!(v, want);
        }
        // the identity lists nothing
        let mut id: Vec<u32> = (0..50).collect();
        cycles.plan(&mut id);
        assert_eq!(cycles.bytes(), 0);
    }
}
