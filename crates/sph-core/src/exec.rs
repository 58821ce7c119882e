//! How the passes share the threads (the solver's and the neighbour search's): chunks of consecutive particles ([`for_chunks`]) and the slabs of
//! the half-pair loops ([`slab_waves`]), merged in a fixed order so that no result depends on the number of
//! threads.

use crate::packed::SymSliceMut;

/// The fewest directed pairs (of real particles, in the last evaluation) for which a step splits its passes
/// among rayon's threads. Below it a step runs on the calling thread alone: a pass then takes a few hundred
/// microseconds or less, and handing half of it to a sleeping thread and waiting for it costs about what the
/// second thread gains (on a machine whose two threads share a core, more). About 5,000 particles of a
/// 2-D fluid or 2,000 of a 3-D solid.
pub const PARALLEL_PAIRS: usize = 100_000;

/// The smallest chunk of particles the step's updates (the predictor, the corrector, the EOS of the
/// prediction) give a thread.
pub(crate) const UPDATE_CHUNK: usize = 512;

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

/// The per-particle outputs of a pass over consecutive particles, which [`for_chunks`] splits among the
/// threads: a slice, a run of packed tensors, or a tuple of them. An empty one (an array the model does not
/// carry) splits into two empty ones.
pub(crate) trait Chunk: Sized + Send {
    /// The first `k` particles' outputs and the rest's.
    fn split_at(self, k: usize) -> (Self, Self);
}

impl<T: Send> Chunk for &mut [T] {
    fn split_at(self, k: usize) -> (Self, Self) {
        if self.is_empty() {
            (&mut [], &mut [])
        } else {
            self.split_at_mut(k)
        }
    }
}

impl<const D: usize> Chunk for SymSliceMut<'_, D> {
    fn split_at(self, k: usize) -> (Self, Self) {
        SymSliceMut::split_at(self, k)
    }
}

macro_rules! chunk_tuple {
    ($($t:ident $a:ident),+) => {
        impl<$($t: Chunk),+> Chunk for ($($t,)+) {
            fn split_at(self, k: usize) -> (Self, Self) {
                let ($($a,)+) = self;
                $(let $a = $a.split_at(k);)+
                (($($a.0,)+), ($($a.1,)+))
            }
        }
    };
}
chunk_tuple!(A a, B b);
chunk_tuple!(A a, B b, C c);
chunk_tuple!(A a, B b, C c, E e);
chunk_tuple!(A a, B b, C c, E e, F f);
chunk_tuple!(A a, B b, C c, E e, F f, G g);

/// What a chunk of [`for_chunks`] returns, merged over the chunks in the order of their particles.
pub(crate) trait Merge: Send {
    /// This chunk's result, then that of the chunk after it.
    fn merge(self, later: Self) -> Self;
}

impl Merge for () {
    fn merge(self, _: Self) -> Self {}
}

impl Merge for usize {
    fn merge(self, later: Self) -> Self {
        self + later
    }
}

/// Runs `f(base, len, outputs)` over the particles `base..base + len` in chunks of consecutive particles, in
/// parallel (halving every chunk of more than `min_len` particles), each call getting its chunk's outputs
/// (output k is particle base + k's), and returns the chunks' results merged in order. Each particle's
/// outputs depend on that particle alone, and the merges are exact, so nothing depends on the number of
/// threads.
pub(crate) fn for_chunks<T: Chunk, R: Merge, F>(
    base: usize,
    len: usize,
    min_len: usize,
    out: T,
    f: &F,
) -> R
where
    F: Fn(usize, usize, T) -> R + Sync,
{
    if len <= min_len {
        return f(base, len, out);
    }
    let mid = len / 2;
    let (a, b) = out.split_at(mid);
    let (x, y) = rayon::join(
        || for_chunks(base, mid, min_len, a, f),
        || for_chunks(base + mid, len - mid, min_len, b, f),
    );
    x.merge(y)
}

/// `s[base..base + len]`, or `s` itself when it is empty (an array the model does not carry).
#[inline]
pub(crate) fn chunk_of<T>(s: &[T], base: usize, len: usize) -> &[T] {
    if s.is_empty() {
        s
    } else {
        &s[base..base + len]
    }
}

/// The outputs of one slab of [`slab_waves`]: three per-particle arrays, from the slab's first particle to
/// the end of the next slab.
pub(crate) type SlabOut<'a, A, B, C> = (&'a mut [A], &'a mut [B], &'a mut [C]);

/// Runs `slab(s, base, outputs)` for every slab s of half lists (`slabs`, see
/// [`crate::neighbours::NeighbourList::slabs`]): the even slabs in parallel, then the odd ones. Every pair
/// lies within one slab or two neighbouring ones, so a slab writes only into itself and the next: the
/// outputs hold particles 0..n, and each call gets them from `base`, its slab's first particle, to the end
/// of the next slab (or further). Every sum is taken in an order fixed by the lists, whatever the number of
/// threads; `serial` runs the slabs on the calling thread, in the same order. (A pass with fewer outputs
/// passes slices of `()`: zero-sized, they cost nothing.)
pub(crate) fn slab_waves<A: Send, B: Send, C: Send, F>(
    slabs: &[usize],
    n: usize,
    serial: bool,
    out: SlabOut<A, B, C>,
    slab: &F,
) where
    F: Fn(usize, usize, SlabOut<A, B, C>) + Sync,
{
    let (a, b, c) = out;
    let count = slabs.len().saturating_sub(1);
    if count == 0 {
        return;
    }
    let mut waves = || {
        for parity in 0..2 {
            // the tasks s = parity, parity + 2, …: task t is slab parity + 2t
            let tasks = (count + 1 - parity.min(count)) / 2;
            if serial {
                for t in 0..tasks {
                    let base = slabs[parity + 2 * t];
                    slab(
                        parity + 2 * t,
                        base,
                        (&mut a[base..n], &mut b[base..n], &mut c[base..n]),
                    );
                }
                continue;
            }
            let base = slabs[parity.min(count)];
            let out = (&mut a[base..n], &mut b[base..n], &mut c[base..n]);
            slab_tasks(slabs, parity, (0, tasks), base, out, slab);
        }
    };
    if serial {
        waves();
    } else {
        // both waves inside the pool (one entry into it, as a parallel loop makes)
        rayon::scope(|_| waves());
    }
}

/// Runs tasks `t0..t1` of one parity of [`slab_waves`], splitting them in halves for the threads; the
/// outputs start at particle `base`, the first slab of task `t0`, and end after the last slab the tasks
/// write into.
pub(crate) fn slab_tasks<A: Send, B: Send, C: Send, F>(
    slabs: &[usize],
    parity: usize,
    (t0, t1): (usize, usize),
    base: usize,
    (a, b, c): SlabOut<A, B, C>,
    slab: &F,
) where
    F: Fn(usize, usize, SlabOut<A, B, C>) + Sync,
{
    if t1 <= t0 {
        return;
    }
    if t1 - t0 == 1 {
        slab(parity + 2 * t0, base, (a, b, c));
        return;
    }
    let mid = t0 + (t1 - t0) / 2;
    let split = slabs[parity + 2 * mid] - base;
    let (a0, a1) = a.split_at_mut(split);
    let (b0, b1) = b.split_at_mut(split);
    let (c0, c1) = c.split_at_mut(split);
    rayon::join(
        || slab_tasks(slabs, parity, (t0, mid), base, (a0, b0, c0), slab),
        || slab_tasks(slabs, parity, (mid, t1), base + split, (a1, b1, c1), slab),
    );
}

/// The smallest slab of the half-pair loop, in particles: slabs are the units of its parallel work.
pub(crate) const SLAB_MIN: usize = 2048;
