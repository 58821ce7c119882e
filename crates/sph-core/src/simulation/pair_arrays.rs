//! The per-particle arrays the pair loops read, cut to one length, and the distances of a row of pairs.

use crate::neighbours::ROW_BUF;
use crate::types::Vector;

/// The per-particle arrays the pair loops read (the plain-fluid and general loops, the gradient pass, the
/// averaged pressure), reals and ghosts, all cut to one length: one bounds check on a neighbour's index
/// then serves every array (the compiler sees the lengths are equal only where this is built, so build it
/// inside the loops, per slab or per particle).
#[derive(Debug, Clone, Copy)]
pub(super) struct FluidArrays<'a, const D: usize> {
    pub(super) x: &'a [Vector<D>],
    pub(super) v: &'a [Vector<D>],
    pub(super) h: &'a [f64],
    pub(super) inv_h: &'a [f64],
    /// [`crate::kernel::Kernel::gradient_scale`] of 1/h.
    pub(super) g: &'a [f64],
    pub(super) inv_rho: &'a [f64],
    pub(super) p: &'a [f64],
    pub(super) mass: &'a [f64],
    pub(super) c: &'a [f64],
    pub(super) rho: &'a [f64],
}

impl<'a, const D: usize> FluidArrays<'a, D> {
    /// The particles' arrays and the evaluation's inverses (filled for every particle and ghost), cut.
    #[inline(always)]
    pub(super) fn of(p: &'a crate::particles::Particles<D>, inv: &'a Inverses) -> Self {
        Self {
            x: &p.x,
            v: &p.v,
            h: &p.h,
            inv_h: &inv.h,
            g: &inv.grad,
            inv_rho: &inv.rho,
            p: &p.p,
            mass: &p.mass,
            c: &p.c,
            rho: &p.rho,
        }
        .cut()
    }

    /// These arrays cut to the length of the positions.
    #[inline(always)]
    pub(super) fn cut(&self) -> Self {
        let n = self.x.len();
        Self {
            x: self.x,
            v: &self.v[..n],
            h: &self.h[..n],
            inv_h: &self.inv_h[..n],
            g: &self.g[..n],
            inv_rho: &self.inv_rho[..n],
            p: &self.p[..n],
            mass: &self.mass[..n],
            c: &self.c[..n],
            rho: &self.rho[..n],
        }
    }
}

/// 1/h, the kernel's gradient scale of 1/h ([`crate::kernel::Kernel::gradient_scale`]) and 1/ρ of every particle and ghost,
/// for the pair loops.
#[derive(Debug, Default)]
pub(super) struct Inverses {
    pub(super) h: Vec<f64>,
    pub(super) grad: Vec<f64>,
    pub(super) rho: Vec<f64>,
}

/// A particle's own values in the plain-fluid pair loops.
#[derive(Debug, Clone, Copy)]
pub(super) struct FluidSide<const D: usize> {
    pub(super) x: Vector<D>,
    pub(super) v: Vector<D>,
    pub(super) h: f64,
    pub(super) inv_h: f64,
    /// [`crate::kernel::Kernel::gradient_scale`] of 1/h.
    pub(super) g: f64,
    pub(super) inv_rho: f64,
    pub(super) p: f64,
}

impl<const D: usize> FluidSide<D> {
    #[inline(always)]
    pub(super) fn of(a: &FluidArrays<D>, i: usize) -> Self {
        Self {
            x: a.x[i],
            v: a.v[i],
            h: a.h[i],
            inv_h: a.inv_h[i],
            g: a.g[i],
            inv_rho: a.inv_rho[i],
            p: a.p[i],
        }
    }
}

/// The distances of a row of pairs i, j: r², r and 1/r of every entry, computed for the whole row before the
/// pairs' terms are. A pair's square root and the division after it depend on each other; inside a loop
/// that does much other work on every pair the next pair's cannot start early enough to hide them, while
/// over a row of independent entries they overlap (BENCH.md's log has the measurement). Each value is the
/// one the pair would have computed itself, to the bit.
pub(super) struct RowDistances {
    pub(super) r2: [f64; ROW_BUF],
    pub(super) r: [f64; ROW_BUF],
    pub(super) inv_r: [f64; ROW_BUF],
}

impl Default for RowDistances {
    fn default() -> Self {
        Self {
            r2: [0.0; ROW_BUF],
            r: [0.0; ROW_BUF],
            inv_r: [0.0; ROW_BUF],
        }
    }
}

impl RowDistances {
    /// Fills the first `row.len()` entries with the distances from `xi` of the particles of `row` (at `x`),
    /// and returns r², r and 1/r of the row, each `row.len()` long.
    #[inline(always)]
    pub(super) fn fill<const D: usize>(
        &mut self,
        row: &[u32],
        x: &[Vector<D>],
        xi: &Vector<D>,
    ) -> (&[f64], &[f64], &[f64]) {
        let m = row.len().min(ROW_BUF);
        for (r2, &j) in self.r2[..m].iter_mut().zip(row) {
            *r2 = (xi - x[j as usize]).norm_squared();
        }
        for ((&r2, r), inv_r) in self.r2[..m]
            .iter()
            .zip(&mut self.r[..m])
            .zip(&mut self.inv_r[..m])
        {
            (*r, *inv_r) = distance(r2);
        }
        (&self.r2[..m], &self.r[..m], &self.inv_r[..m])
    }

    /// For a kernel at the pairs' mean smoothing length, as [`Self::fill`] with the smoothing lengths `h`
    /// and i's `hi`: r and 1/h̄ = 2/(hᵢ + hⱼ) of the row (1/r is not computed).
    #[inline(always)]
    pub(super) fn fill_mean_h<const D: usize>(
        &mut self,
        row: &[u32],
        (x, h): (&[Vector<D>], &[f64]),
        (xi, hi): (&Vector<D>, f64),
    ) -> (&[f64], &[f64]) {
        let m = row.len().min(ROW_BUF);
        for ((r2, h_sum), &j) in self.r2[..m].iter_mut().zip(&mut self.inv_r[..m]).zip(row) {
            let j = j as usize;
            *r2 = (xi - x[j]).norm_squared();
            *h_sum = hi + h[j];
        }
        for ((&r2, r), h_sum) in self.r2[..m]
            .iter()
            .zip(&mut self.r[..m])
            .zip(&mut self.inv_r[..m])
        {
            *r = r2.sqrt();
            *h_sum = 2.0 / *h_sum;
        }
        (&self.r[..m], &self.inv_r[..m])
    }
}

/// r and 1/r (zero for coincident particles) of a pair from r².
#[inline(always)]
pub(super) fn distance(r2: f64) -> (f64, f64) {
    let r = r2.sqrt();
    (r, if r > 0.0 { 1.0 / r } else { 0.0 })
}
