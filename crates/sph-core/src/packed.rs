//! Symmetric D×D tensors stored as their D(D+1)/2 upper-triangle entries, one after the other in a flat
//! array: 6 numbers instead of 9 in 3-D (3 instead of 4 in 2-D), for the per-particle deviatoric and back
//! stresses (the particles' own and the solver's half-step and rollback copies). Packing keeps the upper
//! triangle; a tensor that is exactly symmetric (as the stress update keeps them: see
//! [`crate::solid::jaumann`]) comes back bit for bit.

use crate::permutation::Cycles;
use crate::types::{Tensor, Vector};

/// Where entry (a, b) of a packed D×D symmetric tensor is stored.
#[inline(always)]
const fn slot_of<const D: usize>(a: usize, b: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    a * D - a * (a + 1) / 2 + b
}

/// A vector of symmetric tensors, packed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SymTensors<const D: usize> {
    data: Vec<f64>,
}

impl<const D: usize> SymTensors<D> {
    /// Numbers per tensor.
    pub const STRIDE: usize = D * (D + 1) / 2;

    /// No tensors.
    pub fn new() -> Self {
        Self { data: Vec::new() }
    }

    /// `n` zero tensors.
    pub fn zeros(n: usize) -> Self {
        Self {
            data: vec![0.0; n * Self::STRIDE],
        }
    }

    /// Number of tensors.
    pub fn len(&self) -> usize {
        self.data.len() / Self::STRIDE
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Removes every tensor (the capacity stays).
    pub fn clear(&mut self) {
        self.data.clear();
    }

    /// Makes this a copy of the first `n` tensors of `from` (none if `from` is empty), keeping the capacity.
    pub fn assign_first(&mut self, from: &Self, n: usize) {
        self.data.clear();
        if !from.is_empty() {
            self.data.extend_from_slice(&from.data[..n * Self::STRIDE]);
        }
    }

    /// Keeps the first `n` tensors.
    pub fn truncate(&mut self, n: usize) {
        self.data.truncate(n * Self::STRIDE);
    }

    /// Makes the length `n`, appending zero tensors or dropping the last ones.
    pub fn resize(&mut self, n: usize) {
        self.data.resize(n * Self::STRIDE, 0.0);
    }

    /// Makes room for `n` tensors, and half as many again when it must grow ([`crate::memory::room_for`]).
    pub(crate) fn room_for(&mut self, n: usize) {
        crate::memory::room_for(&mut self.data, n * Self::STRIDE);
    }

    /// Appends the symmetric tensor `t` (its upper triangle).
    #[inline]
    pub fn push(&mut self, t: &Tensor<D>) {
        let start = self.data.len();
        self.data.resize(start + Self::STRIDE, 0.0);
        pack(t, &mut self.data[start..]);
    }

    /// Appends `t` if these tensors are carried: an empty array stands for zero everywhere and stays empty.
    #[inline]
    pub fn push_if_carried(&mut self, t: &Tensor<D>) {
        if !self.is_empty() {
            self.push(t);
        }
    }

    /// Sets tensor `i` to `t` if these tensors are carried (see [`Self::push_if_carried`]).
    #[inline]
    pub fn set_if_carried(&mut self, i: usize, t: &Tensor<D>) {
        if !self.is_empty() {
            self.set(i, t);
        }
    }

    /// Tensor `i`, or zero when there are none (an empty array stands for all zero).
    #[inline]
    pub fn get_or_zero(&self, i: usize) -> Tensor<D> {
        if self.data.is_empty() {
            Tensor::<D>::zeros()
        } else {
            self.get(i)
        }
    }

    /// Heap bytes used.
    pub fn bytes(&self) -> usize {
        crate::memory::used(&self.data)
    }

    /// Tensor `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Tensor<D> {
        // (sliced to a known length, so that the entries need no bounds checks of their own)
        unpack(&self.data[i * Self::STRIDE..][..Self::STRIDE])
    }

    /// Tensor `i` times `v`, read from the packed entries: bit for bit `self.get(i) * v` (each component
    /// summed over the columns in order, as nalgebra's product does), without forming the tensor.
    #[inline(always)]
    pub fn mul_vec(&self, i: usize, v: &Vector<D>) -> Vector<D> {
        let s = &self.data[i * Self::STRIDE..][..Self::STRIDE];
        Vector::<D>::from_fn(|a, _| {
            let mut y = s[slot_of::<D>(a, 0)] * v[0];
            for b in 1..D {
                y += s[slot_of::<D>(a, b)] * v[b];
            }
            y
        })
    }

    /// Sets tensor `i` to the symmetric tensor `t` (its upper triangle).
    #[inline(always)]
    pub fn set(&mut self, i: usize, t: &Tensor<D>) {
        pack(t, &mut self.data[i * Self::STRIDE..][..Self::STRIDE]);
    }

    /// Appends the symmetric tensors `ts`.
    pub fn extend_from(&mut self, ts: &[Tensor<D>]) {
        let start = self.data.len();
        self.data.resize(start + ts.len() * Self::STRIDE, 0.0);
        for (slot, t) in self.data[start..].chunks_exact_mut(Self::STRIDE).zip(ts) {
            pack(t, slot);
        }
    }

    /// Whether each tensor, in order, has an entry that is not zero (a NaN counts as not zero).
    pub fn nonzero(&self) -> impl Iterator<Item = bool> + '_ {
        self.data
            .chunks_exact(Self::STRIDE)
            .map(|t| t.iter().any(|&v| v != 0.0))
    }

    /// Sets every tensor to zero.
    pub fn fill_zero(&mut self) {
        self.data.fill(0.0);
    }

    /// The packed numbers, `STRIDE` per tensor (to iterate over in chunks with [`pack`] and [`unpack`]).
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// Tensors `base..base + len`, read in place (empty if the tensors are not carried).
    pub fn chunk(&self, base: usize, len: usize) -> SymSlice<'_, D> {
        if self.data.is_empty() {
            SymSlice(&[])
        } else {
            SymSlice(&self.data[base * Self::STRIDE..(base + len) * Self::STRIDE])
        }
    }

    /// The first `n` tensors, written in place (empty if the tensors are not carried).
    pub fn first_mut(&mut self, n: usize) -> SymSliceMut<'_, D> {
        if self.data.is_empty() {
            SymSliceMut(&mut [])
        } else {
            SymSliceMut(&mut self.data[..n * Self::STRIDE])
        }
    }

    /// Reorders the tensors along the listed cycles of a permutation of `0..len` (see
    /// [`Cycles::apply`]), in place. (Tensors that are not carried stay so.)
    pub(crate) fn permute_along(&mut self, cycles: &Cycles) {
        if self.is_empty() {
            return;
        }
        // STRIDE is D(D + 1)/2: 6, 3 or 1
        match Self::STRIDE {
            6 => cycles.apply(self.data.as_chunks_mut::<6>().0),
            3 => cycles.apply(self.data.as_chunks_mut::<3>().0),
            _ => {
                debug_assert_eq!(Self::STRIDE, 1);
                cycles.apply(&mut self.data)
            }
        }
    }
}

/// Tensors `base..base + len` of a [`SymTensors`], read in place: tensor k of the view is tensor base + k
/// (a chunk of consecutive particles for one thread). A view of tensors that are not carried is empty.
#[derive(Debug, Clone, Copy)]
pub struct SymSlice<'a, const D: usize>(&'a [f64]);

impl<'a, const D: usize> SymSlice<'a, D> {
    /// Tensor k of the view.
    #[inline(always)]
    pub fn get(&self, k: usize) -> Tensor<D> {
        let stride = SymTensors::<D>::STRIDE;
        unpack(&self.0[k * stride..][..stride])
    }
}

/// Tensors of a [`SymTensors`], written in place (see [`SymSlice`]): the chunks of one array that a pass
/// hands to its threads, [`Self::split_at`] apart.
#[derive(Debug)]
pub struct SymSliceMut<'a, const D: usize>(&'a mut [f64]);

impl<'a, const D: usize> SymSliceMut<'a, D> {
    /// Tensor k of the view.
    #[inline(always)]
    pub fn get(&self, k: usize) -> Tensor<D> {
        let stride = SymTensors::<D>::STRIDE;
        unpack(&self.0[k * stride..][..stride])
    }

    /// Sets tensor k of the view to the symmetric tensor `t`.
    #[inline(always)]
    pub fn set(&mut self, k: usize, t: &Tensor<D>) {
        let stride = SymTensors::<D>::STRIDE;
        pack(t, &mut self.0[k * stride..][..stride]);
    }

    /// Sets tensor k to `t` if the tensors are carried (see [`SymTensors::push_if_carried`]).
    #[inline]
    pub fn set_if_carried(&mut self, k: usize, t: &Tensor<D>) {
        if !self.0.is_empty() {
            self.set(k, t);
        }
    }

    /// The view's tensors' slots, [`SymTensors::STRIDE`] numbers each (to write with [`pack`]).
    pub fn slots_mut(&mut self) -> std::slice::ChunksExactMut<'_, f64> {
        self.0.chunks_exact_mut(SymTensors::<D>::STRIDE)
    }

    /// The view's first `k` tensors and the rest (an empty view splits into two empty ones).
    pub fn split_at(self, k: usize) -> (Self, Self) {
        if self.0.is_empty() {
            (Self(&mut []), Self(&mut []))
        } else {
            let (a, b) = self.0.split_at_mut(k * SymTensors::<D>::STRIDE);
            (Self(a), Self(b))
        }
    }
}

/// The upper triangle of `t`, row by row, into `slot`.
#[inline(always)]
pub fn pack<const D: usize>(t: &Tensor<D>, slot: &mut [f64]) {
    let mut k = 0;
    for a in 0..D {
        for b in a..D {
            slot[k] = t[(a, b)];
            k += 1;
        }
    }
}

/// The symmetric tensor whose upper triangle `slot` holds.
#[inline(always)]
pub fn unpack<const D: usize>(slot: &[f64]) -> Tensor<D> {
    let mut t = Tensor::<D>::zeros();
    let mut k = 0;
    for a in 0..D {
        for b in a..D {
            t[(a, b)] = slot[k];
            t[(b, a)] = slot[k];
            k += 1;
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn symmetric<const D: usize>(seed: f64) -> Tensor<D> {
        let mut t = Tensor::<D>::zeros();
        for a in 0..D {
            for b in 0..D {
                t[(a, b)] = (seed + (a * b) as f64 + 0.37 * (a + b) as f64).sin();
            }
        }
        t
    }

    fn round_trip<const D: usize>() {
        assert_eq!(SymTensors::<D>::STRIDE, [0, 1, 3, 6][D]);
        let ts: Vec<Tensor<D>> = (0..7).map(|k| symmetric::<D>(k as f64)).collect();
        let mut packed = SymTensors::<D>::new();
        packed.extend_from(&ts);
        assert_eq!(packed.len(), 7);
        assert_eq!(packed.bytes(), 7 * SymTensors::<D>::STRIDE * 8);
        for (i, t) in ts.iter().enumerate() {
            assert_eq!(packed.get(i), *t, "bit for bit");
        }
        for (i, t) in ts.iter().enumerate() {
            let v = Vector::<D>::from_fn(|a, _| 0.3 - 1.7 * a as f64 + i as f64);
            assert_eq!(packed.mul_vec(i, &v), t * v, "bit for bit");
        }
        // a permutation with a cycle of 3, a swap and a fixed point, as the cell sort makes
        let order = [2, 0, 1, 4, 3, 5, 6];
        let mut cycles = Cycles::default();
        cycles.plan(&mut order.map(|k| k as u32));
        packed.permute_along(&cycles);
        for (k, &src) in order.iter().enumerate() {
            assert_eq!(packed.get(k), ts[src]);
        }
        packed.set(5, &Tensor::<D>::identity());
        assert_eq!(packed.get(5), Tensor::<D>::identity());
        packed.fill_zero();
        assert_eq!(packed.get(3), Tensor::<D>::zeros());
    }

    #[test]
    fn symmetric_tensors_pack_and_unpack_exactly() {
        round_trip::<1>();
        round_trip::<2>();
        round_trip::<3>();
    }

    /// Packing keeps the upper triangle: an unsymmetric tensor comes back symmetrised from it.
    #[test]
    fn packing_keeps_the_upper_triangle() {
        let t = Tensor::<2>::new(1.0, 2.0, 3.0, 4.0);
        let mut slot = [0.0; 3];
        pack(&t, &mut slot);
        assert_eq!(slot, [1.0, 2.0, 4.0]);
        assert_eq!(unpack::<2>(&slot), Tensor::<2>::new(1.0, 2.0, 2.0, 4.0));
    }
}
