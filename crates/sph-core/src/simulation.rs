//! The simulation driver: one explicit time step in named phases.
//!
//! Time integration is the leapfrog of Monaghan (1989) in its kick–drift–kick form, with the rates of the
//! previous evaluation used to predict the state at which the new rates are evaluated:
//!
//! ```text
//! v½ = vⁿ + dt/2 aⁿ,   ρ½ = ρⁿ + dt/2 ρ̇ⁿ,   e½ = eⁿ + dt/2 ėⁿ
//! xⁿ⁺¹ = xⁿ + dt v½,   hⁿ⁺¹ = law(hⁿ, ∇·vⁿ, dt) bounded by [HMIN, HMAX]·h₀
//! predicted vⁿ⁺¹, ρⁿ⁺¹, eⁿ⁺¹ = half-step values + dt/2 × old rates  →  new rates aⁿ⁺¹, ρ̇ⁿ⁺¹, ėⁿ⁺¹
//! vⁿ⁺¹ = v½ + dt/2 aⁿ⁺¹,  ρⁿ⁺¹ = ρ½ + dt/2 ρ̇ⁿ⁺¹,  eⁿ⁺¹ = e½ + dt/2 ėⁿ⁺¹
//! ```
//!
//! one force evaluation per step, second order, time-reversible for pressure forces. The half-step v½, ρ½
//! and e½ are not stored: the start of the step is kept anyway (a failed step is rolled back to it), and
//! since the prediction adds the same dt/2 × old rates twice, v½ = (vⁿ + predicted vⁿ⁺¹)/2 (equal to
//! round-off; likewise ρ½ and e½). Only a particle that a rigid wall reflected in the prediction keeps its
//! reflected v½. The time step is the
//! CFL condition of LS-DYNA with Monaghan's viscous correction and a force criterion:
//! `dt = TSSFAC · minᵢ min( hᵢ / (cᵢ + |vᵢ| + 0.6 (α cᵢ + β max|μᵢⱼ|)), √(hᵢ/|aᵢ|) )`.
//!
//! Solids integrate their deviatoric stress S (and the back stress α of kinematic hardening) in the same
//! way, S½ = Sⁿ + dt/2 Ṡⁿ, …, and return it to the yield surface after the prediction (without committing
//! plastic strain) and after the correction (committing plastic strain, temperature and failure); see
//! [`crate::solid`].
//!
//! Phases of [`Simulation::evaluate`]: equation of state → ghosts → neighbours → (summation density) →
//! gradients (renormalisation matrices, velocity gradient → stress rates, viscous stress, artificial
//! stress from the neighbourhood's averaged pressure; only when the model needs them) → interactions →
//! time step. With the density from the continuity equation the lists are half lists, and the gradient
//! pass and the pair loop take each pair of real particles once and add it to both, slab by slab
//! ([`slab_waves`]); the summation density reads full lists, and its pair loop gathers, each particle
//! writing only its own rates. Both are rayon-parallel, and nothing in a step depends on the number of
//! threads.

use std::marker::PhantomData;
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::diagnostics::Diagnostics;
use crate::error::{CoreError, Result};
use crate::extrema::larger;
use crate::formulation::{DensityUpdate, Iform};
use crate::kernel::{CubicSpline, Kernel};
use crate::memory::{keep_room, room_for};
use crate::model::Model;
use crate::neighbours::{task_len, CellList, Exact, RowBuf, Rows, Within, ROW_BUF};
use crate::packed::{SymSliceMut, SymTensors};
use crate::permutation::Cycles;
use crate::smoothing_length::HState;
use crate::state::{Rates, State};
use crate::{Tensor, Vector};

/// Time spent in each phase since the start.
#[derive(Debug, Clone, Copy, Default)]
pub struct PhaseTimes {
    /// Equation of state and ghost particles.
    pub eos_ghosts: Duration,
    /// Neighbour search.
    pub neighbours: Duration,
    /// Pair interactions.
    pub interactions: Duration,
    /// Integration and checks.
    pub update: Duration,
}

/// The rates of the pair loops, for every particle.
#[derive(Debug, Clone, Copy)]
struct Rate<const D: usize> {
    a: Vector<D>,
    drho: f64,
    de: f64,
    div_v: f64,
    mu_max: f64,
}

impl<const D: usize> Default for Rate<D> {
    fn default() -> Self {
        Self {
            a: Vector::<D>::zeros(),
            drho: 0.0,
            de: 0.0,
            div_v: 0.0,
            mu_max: 0.0,
        }
    }
}

impl<const D: usize> Rate<D> {
    /// Adds the sums `s` of one particle's pairs (μ: the larger of the two).
    #[inline(always)]
    fn accumulate(&mut self, s: &Rate<D>) {
        self.a += s.a;
        self.drho += s.drho;
        self.de += s.de;
        self.div_v += s.div_v;
        self.mu_max = larger(self.mu_max, s.mu_max);
    }
}

/// The rates of the gradient pass: Ṡ and the effective strain rate of solids (`ds` carries the viscous
/// stress of `*MAT_NULL` MU to the particles). Kept only when a part is solid or viscous; α̇ is kept apart,
/// only when a part hardens kinematically.
#[derive(Debug, Clone, Copy)]
struct StressRate<const D: usize> {
    ds: Tensor<D>,
    eps_rate: f64,
}

impl<const D: usize> Default for StressRate<D> {
    fn default() -> Self {
        Self {
            ds: Tensor::<D>::zeros(),
            eps_rate: 0.0,
        }
    }
}

/// The fewest directed pairs (of real particles, in the last evaluation) for which a step splits its passes
/// among rayon's threads. Below it a step runs on the calling thread alone: a pass then takes a few hundred
/// microseconds or less, and handing half of it to a sleeping thread and waiting for it costs about what the
/// second thread gains (on a machine whose two threads share a core, more). About 5,000 particles of a
/// 2-D fluid or 2,000 of a 3-D solid.
pub const PARALLEL_PAIRS: usize = 100_000;

/// The smallest chunk of particles the step's updates (the predictor, the corrector, the EOS of the
/// prediction) give a thread.
const UPDATE_CHUNK: usize = 512;

/// Runs `f(i, corrᵢ, Rᵢ, rateᵢ)` for the particles `base..base + len` in parallel (in the chunks of
/// [`for_chunks`], of at least `min_len` particles), each output either of length `len` or empty (then its
/// slot is `None`; Rᵢ is packed), and returns the sum of what `f` returns.
fn for_each_slot<const D: usize, F>(
    base: usize,
    len: usize,
    min_len: usize,
    out: (&mut [Tensor<D>], SymSliceMut<D>, &mut [StressRate<D>]),
    f: &F,
) -> usize
where
    F: Fn(usize, Option<&mut Tensor<D>>, Option<&mut [f64]>, Option<&mut StressRate<D>>) -> usize
        + Sync,
{
    let chunk =
        |base: usize,
         len: usize,
         (corr, mut art, rates): (&mut [Tensor<D>], SymSliceMut<D>, &mut [StressRate<D>])| {
            let (mut corr, mut rates, mut art) =
                (corr.iter_mut(), rates.iter_mut(), art.slots_mut());
            (base..base + len)
                .map(|i| f(i, corr.next(), art.next(), rates.next()))
                .sum()
        };
    for_chunks(base, len, min_len, out, &chunk)
}

/// The per-particle outputs of a pass over consecutive particles, which [`for_chunks`] splits among the
/// threads: a slice, a run of packed tensors, or a tuple of them. An empty one (an array the model does not
/// carry) splits into two empty ones.
trait Chunk: Sized + Send {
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

/// What limits a particle's time step besides its own state.
#[derive(Debug, Clone, Copy)]
struct StepLimits<'a> {
    visc: crate::monaghan_viscosity::MonaghanViscosity,
    /// Whether some part has a viscosity (`*MAT_NULL` MU).
    viscous: bool,
    tssfac: f64,
    parts: &'a [crate::Part],
}

impl<'a> StepLimits<'a> {
    /// The limits of a model's `control` and `parts`; `viscous`: whether some part has a viscosity.
    fn of(control: &crate::Control, parts: &'a [crate::Part], viscous: bool) -> Self {
        Self {
            visc: control.viscosity,
            viscous,
            tssfac: control.tssfac,
            parts,
        }
    }

    /// The time step (before TSSFAC) a particle of sound speed c, velocity v, smoothing length h and
    /// density ρ allows (`state`), of part `part`, with its rates `r` and renormalisation correction `corr`
    /// if it has one: h over the signal speed, the viscous diffusion limit and √(h/|a|).
    #[inline(always)]
    fn dt<const D: usize>(
        &self,
        (c, v, h, rho): (f64, &Vector<D>, f64, f64),
        part: usize,
        r: &Rate<D>,
        corr: Option<&Tensor<D>>,
    ) -> f64 {
        // a renormalised gradient stiffens the particle by up to the size of its correction Cᵢ
        let stiffening = match corr {
            Some(corr) => (corr.norm() / (D as f64).sqrt()).max(1.0),
            None => 1.0,
        };
        let visc = self.visc;
        let signal = c * stiffening + v.norm() + 0.6 * (visc.alpha * c + visc.beta * r.mu_max);
        let mut dt = h / signal;
        // (only `*MAT_NULL` has a viscosity)
        let mu = if self.viscous {
            self.parts[part].material.viscosity()
        } else {
            0.0
        };
        if mu > 0.0 {
            // viscous diffusion limit (Morris, Fox & Zhu 1997), before the TSSFAC factor
            dt = dt.min(0.125 * h * h * rho / mu / self.tssfac.max(1e-300));
        }
        let a = r.a.norm();
        if a > 0.0 {
            dt = dt.min((h / a).sqrt());
        }
        dt
    }
}

/// The first `n` renormalisation corrections Cᵢ of `corr` with a renormalised form of `control`, which
/// stiffen the particles (see [`StepLimits::dt`]); none otherwise (nor before the first evaluation).
fn kept_corrections<'a, const D: usize>(
    control: &crate::Control,
    corr: &'a [Tensor<D>],
    n: usize,
) -> &'a [Tensor<D>] {
    if control.iform.is_renormalised() && corr.len() >= n {
        &corr[..n]
    } else {
        &[]
    }
}

/// What a chunk of [`for_chunks`] returns, merged over the chunks in the order of their particles.
trait Merge: Send {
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

/// What the corrector finds besides the particles' new state: whether it deactivated a particle, and the
/// smallest time step a particle allows (before TSSFAC) with the first particle that allows it.
#[derive(Debug, Clone, Copy)]
struct Corrected {
    deactivated: bool,
    dt: f64,
    who: usize,
}

impl Default for Corrected {
    fn default() -> Self {
        Self {
            deactivated: false,
            dt: f64::INFINITY,
            who: 0,
        }
    }
}

impl Corrected {
    /// Particle `i`'s time step `dt`, taken if it is below the smallest so far (the first of equal ones
    /// stays, and a NaN is passed over).
    #[inline(always)]
    fn offer(&mut self, dt: f64, i: usize) {
        if dt < self.dt {
            self.dt = dt;
            self.who = i;
        }
    }
}

impl Merge for Corrected {
    fn merge(self, later: Self) -> Self {
        // (the earlier chunk's particle wins a tie, as it does in one pass)
        let (dt, who) = if later.dt < self.dt {
            (later.dt, later.who)
        } else {
            (self.dt, self.who)
        };
        Self {
            deactivated: self.deactivated | later.deactivated,
            dt,
            who,
        }
    }
}

/// Runs `f(base, len, outputs)` over the particles `base..base + len` in chunks of consecutive particles, in
/// parallel (halving every chunk of more than `min_len` particles), each call getting its chunk's outputs
/// (output k is particle base + k's), and returns the chunks' results merged in order. Each particle's
/// outputs depend on that particle alone, and the merges are exact, so nothing depends on the number of
/// threads.
fn for_chunks<T: Chunk, R: Merge, F>(base: usize, len: usize, min_len: usize, out: T, f: &F) -> R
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

/// What the predictor writes, per particle: x, v, ρ, e, h; S, S½, α, α½ (see [`for_chunks`]).
type PredictorOut<'a, const D: usize> = (
    (
        &'a mut [Vector<D>],
        &'a mut [Vector<D>],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
    ),
    (
        SymSliceMut<'a, D>,
        SymSliceMut<'a, D>,
        SymSliceMut<'a, D>,
        SymSliceMut<'a, D>,
    ),
);

/// What the corrector writes, per particle: v, ρ, e, p, c, whether active; εₚ, T, damage, whether failed;
/// S, α.
type CorrectorOut<'a, const D: usize> = (
    (
        &'a mut [Vector<D>],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [bool],
    ),
    (&'a mut [f64], &'a mut [f64], &'a mut [f64], &'a mut [bool]),
    (SymSliceMut<'a, D>, SymSliceMut<'a, D>),
);

/// `s[base..base + len]`, or `s` itself when it is empty (an array the model does not carry).
#[inline]
fn chunk_of<T>(s: &[T], base: usize, len: usize) -> &[T] {
    if s.is_empty() {
        s
    } else {
        &s[base..base + len]
    }
}

/// Pressure and sound speed of a particle; failed material carries no tension.
#[inline]
fn eos_of(material: &crate::Material, rho: f64, e: f64, failed: bool) -> (f64, f64) {
    let (p, c) = material.pressure(rho, e);
    if failed {
        (p.max(0.0), c)
    } else {
        (p, c)
    }
}

/// The stress at the end of a step from its half-step value and the rates `r` (and the back stress at the
/// end, `alpha`), returned to the yield surface at the particle's plastic strain, temperature and failure
/// state.
#[inline]
fn stress_at_end<const D: usize>(
    material: &crate::Material,
    s_half: Tensor<D>,
    alpha: Tensor<D>,
    r: &StressRate<D>,
    (eps_p, temperature, failed): (f64, f64, bool),
    dt: f64,
) -> crate::solid::Returned<D> {
    material.return_map(
        s_half + r.ds * (0.5 * dt),
        alpha,
        eps_p,
        r.eps_rate,
        temperature,
        failed,
    )
}

/// The half-step velocity v + dt/2 a, constrained (bit a of `mask`).
#[inline]
fn half_kick<const D: usize>(v: &Vector<D>, a: &Vector<D>, dt: f64, mask: u8) -> Vector<D> {
    let mut v_half = v + a * (0.5 * dt);
    constrain(&mut v_half, mask);
    v_half
}

/// Zeroes the constrained components (bit a of `mask`) of a vector.
#[inline]
fn constrain<const D: usize>(v: &mut Vector<D>, mask: u8) {
    if mask != 0 {
        for a in 0..D {
            if mask & (1 << a) != 0 {
                v[a] = 0.0;
            }
        }
    }
}

#[derive(Debug, Clone)]
struct Saved<const D: usize> {
    /// The time at the step's start (t + Δt − Δt need not give t back).
    time: f64,
    x: Vec<Vector<D>>,
    v: Vec<Vector<D>>,
    rho: Vec<f64>,
    e: Vec<f64>,
    h: Vec<f64>,
    active: Vec<bool>,
    s: SymTensors<D>,
    alpha: SymTensors<D>,
    eps_p: Vec<f64>,
    temperature: Vec<f64>,
    damage: Vec<f64>,
    failed: Vec<bool>,
}

/// An explicit SPH simulation of a [`Model`] with kernel `K`.
#[derive(Debug)]
pub struct Simulation<const D: usize, K: Kernel = CubicSpline> {
    model: Model<D>,
    n_real: usize,
    ghost_of: Vec<usize>,
    ghost_reflection: Vec<Tensor<D>>,
    /// For every ghost, the normal (into the body) of the rigid wall it images, if it images one.
    ghost_wall: Vec<Option<Vector<D>>>,
    walls: bool,
    viscous: bool,
    cells: CellList<D>,
    rates: Vec<Rate<D>>,
    /// The gradient pass's rates of the real particles (empty unless a part is solid or viscous or the form
    /// is renormalised: the half lists' pass sums L₀ in them first).
    stress_rates: Vec<StressRate<D>>,
    /// The gradient pass's Cᵢ, the renormalisation of the kernel gradient (empty for the plain forms, unless
    /// the half lists' pass sums M in it), and Monaghan's artificial stress Rᵢ, packed (empty without one),
    /// for every particle and ghost (ghosts take their source's, reflected).
    corr: Vec<Tensor<D>>,
    art: SymTensors<D>,
    /// Whether each particle's and ghost's Rᵢ is not zero (empty without an artificial stress): a pair whose
    /// two are zero skips the artificial stress without reading either tensor, as most pairs of a body in
    /// compression do.
    art_on: Vec<bool>,
    /// Whether any part is a solid / has artificial stress / the form is renormalised.
    solid: bool,
    artificial: bool,
    fallbacks: usize,
    /// The half-step deviatoric stresses (and below, α̇ and the half-step α), packed (symmetric tensors).
    s_half: SymTensors<D>,
    /// Whether a part hardens kinematically: only then are α̇, the half-step α and α's rollback copy kept.
    kinematic: bool,
    /// Whether a part heats with plastic work (Johnson–Cook) and whether one accumulates damage: only then
    /// does the rollback copy keep temperatures and damage.
    heats: bool,
    damages: bool,
    dalpha: SymTensors<D>,
    alpha_half: SymTensors<D>,
    /// The particles a rigid wall reflected in the current step, in order, with their reflected half-step
    /// velocities.
    reflected: Vec<(usize, Vector<D>)>,
    saved: Saved<D>,
    time: f64,
    step: u64,
    dt: f64,
    dt_particle: u64,
    pairs: usize,
    times: PhaseTimes,
    /// The cell order of a resumed state, applied at the first step if it sorts by cell.
    pending_order: Option<Vec<u32>>,
    /// Reused buffers of the cell sort (so that a step allocates nothing once they have grown): the
    /// order and its listed cycles.
    order: Vec<u32>,
    cycles: Cycles,
    /// Reused scratch, empty in meaning between evaluations: the summation density's output.
    summed: Vec<f64>,
    /// The inverses the pair loops read.
    inv: Inverses,
    /// Verlet lists: the skin as a fraction of the largest support radius, the skin of the current lists
    /// (absolute), and the positions and smoothing lengths of the real particles when the lists were built
    /// (empty: no lists to reuse). `lists_built` is false when the lists must be rebuilt from those saved
    /// positions (a resumed run).
    skin_fraction: f64,
    list_skin: f64,
    /// Neighbour-list builds so far.
    list_builds: u64,
    list_x: Vec<Vector<D>>,
    list_h: Vec<f64>,
    lists_built: bool,
    /// For every ghost: the particle it images (real or ghost), the plane, and whether it is in the range of
    /// the plane now (a ghost made for the skin but out of range interacts with nothing).
    ghost_parent: Vec<usize>,
    ghost_plane: Vec<usize>,
    ghost_live: Vec<bool>,
    /// Whether each particle and ghost takes part in the pairs (the reals and the ghosts in range).
    interacts: Vec<bool>,
    /// Whether an evaluation whose only pass over the lists is the plain-fluid half loop skips refining the
    /// exact lists (see [`Self::loop_narrows`]). That loop narrows the Verlet lists itself either way (the
    /// exact lists mark the same pairs in the same order), so the results are the same to the bit. On by
    /// default; off for the tests that compare the two.
    narrow_in_loop: bool,
    /// Whether the current evaluation's pair loop narrows the Verlet lists (no exact lists refined).
    narrowing: bool,
    /// Half-pair evaluation (the lists hold each pair of reals once when `cells.is_half()`): the slabs of
    /// the last build's lists (empty for full lists). The half-pair loops count the neighbours straight into
    /// the particles' counts.
    slabs: Vec<usize>,
    /// Whether the current step runs its passes on the calling thread alone (see [`PARALLEL_PAIRS`]), and
    /// the fewest pairs for which it splits them.
    serial: bool,
    parallel_pairs: usize,
    /// The smallest chunk of particles the step's updates give a thread ([`UPDATE_CHUNK`]; the tests make
    /// small models split).
    update_chunk: usize,
    _kernel: PhantomData<K>,
}

/// The default Verlet skin: a tenth of the largest support radius.
pub const DEFAULT_SKIN_FRACTION: f64 = 0.1;

/// The factors Fᵢ, Fⱼ that turn xᵢⱼ into the kernel gradients ∇ᵢW as particles i and j see them: W′(r, hᵢ)/r
/// and W′(r, hⱼ)/r, or both with h̄ᵢⱼ for the symmetric form (IFORM 2/3). Each particle comes with its 1/h
/// and its [`Kernel::gradient_scale`].
#[inline(always)]
fn gradient_factors<K: Kernel, const D: usize>(
    form: Iform,
    r: f64,
    inv_r: f64,
    (inv_hi, gi): (f64, f64),
    (inv_hj, gj): (f64, f64),
    h_bar: f64,
) -> (f64, f64) {
    match form {
        Iform::Symmetric => {
            let f = K::dw_dr_over_r(r, inv_r, 1.0 / h_bar, D);
            (f, f)
        }
        _ => (
            K::dw_dr_over_r_scaled(r, inv_r, inv_hi, gi),
            K::dw_dr_over_r_scaled(r, inv_r, inv_hj, gj),
        ),
    }
}

/// The per-particle arrays the pair loops read (the plain-fluid and general loops, the gradient pass, the
/// averaged pressure), reals and ghosts, all cut to one length: one bounds check on a neighbour's index
/// then serves every array (the compiler sees the lengths are equal only where this is built, so build it
/// inside the loops, per slab or per particle).
#[derive(Debug, Clone, Copy)]
struct FluidArrays<'a, const D: usize> {
    x: &'a [Vector<D>],
    v: &'a [Vector<D>],
    h: &'a [f64],
    inv_h: &'a [f64],
    /// [`Kernel::gradient_scale`] of 1/h.
    g: &'a [f64],
    inv_rho: &'a [f64],
    p: &'a [f64],
    mass: &'a [f64],
    c: &'a [f64],
    rho: &'a [f64],
}

impl<'a, const D: usize> FluidArrays<'a, D> {
    /// The particles' arrays and the evaluation's inverses (filled for every particle and ghost), cut.
    #[inline(always)]
    fn of(p: &'a crate::Particles<D>, inv: &'a Inverses) -> Self {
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
    fn cut(&self) -> Self {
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

/// 1/h, the kernel's gradient scale of 1/h ([`Kernel::gradient_scale`]) and 1/ρ of every particle and ghost,
/// for the pair loops.
#[derive(Debug, Default)]
struct Inverses {
    h: Vec<f64>,
    grad: Vec<f64>,
    rho: Vec<f64>,
}

/// A particle's own values in the plain-fluid pair loops.
#[derive(Debug, Clone, Copy)]
struct FluidSide<const D: usize> {
    x: Vector<D>,
    v: Vector<D>,
    h: f64,
    inv_h: f64,
    /// [`Kernel::gradient_scale`] of 1/h.
    g: f64,
    inv_rho: f64,
    p: f64,
}

impl<const D: usize> FluidSide<D> {
    #[inline(always)]
    fn of(a: &FluidArrays<D>, i: usize) -> Self {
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
/// pairs' terms are. A pair's square root and the division after it take some 30 cycles, one after the
/// other; in a loop that does a hundred cycles of other work on every pair, the next pair's cannot start
/// early enough to hide them (about a third of the plain-fluid half loop's time waited on them), while
/// over a row of independent entries they overlap, two to a register. Each value is the one the pair
/// would have computed itself, to the bit.
struct RowDistances {
    r2: [f64; ROW_BUF],
    r: [f64; ROW_BUF],
    inv_r: [f64; ROW_BUF],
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
    fn fill<const D: usize>(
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
    fn fill_mean_h<const D: usize>(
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
fn distance(r2: f64) -> (f64, f64) {
    let r = r2.sqrt();
    (r, if r > 0.0 { 1.0 / r } else { 0.0 })
}

/// What both plain-fluid pair loops compute first for a pair i, j: the separation xᵢⱼ, r², vᵢⱼ · xᵢⱼ, h̄,
/// the gradient factors Fᵢ, Fⱼ (∇ᵢW = xᵢⱼ F), the pressure factors qᵢ = −pᵢ/ρᵢ² and qⱼ (or −p/(ρᵢρⱼ) for
/// IFORM 5), mⱼ and 1/ρⱼ, from the pair's r², r and 1/r (see [`RowDistances`]).
struct FluidPair<const D: usize> {
    xij: Vector<D>,
    r2: f64,
    vr: f64,
    h_bar: f64,
    fi: f64,
    fj: f64,
    qi: f64,
    qj: f64,
    mj: f64,
    inv_rhoj: f64,
}

#[inline(always)]
fn fluid_pair<K: Kernel, const D: usize>(
    form: Iform,
    me: &FluidSide<D>,
    p: &FluidArrays<D>,
    j: usize,
    (r2, r, inv_r): (f64, f64, f64),
) -> FluidPair<D> {
    let xij = me.x - p.x[j];
    let vij = me.v - p.v[j];
    let vr = vij.dot(&xij);
    let h_bar = 0.5 * (me.h + p.h[j]);
    let mj = p.mass[j];
    let inv_rhoj = p.inv_rho[j];
    let (i_h, j_h) = ((me.inv_h, me.g), (p.inv_h[j], p.g[j]));
    let (fi, fj) = gradient_factors::<K, D>(form, r, inv_r, i_h, j_h, h_bar);
    // φᵢ = −pᵢ ∇ᵢW / ρᵢ² (or / ρᵢρⱼ for IFORM 5) = xᵢⱼ qᵢ Fᵢ, the same for j
    let (qi, qj) = match form {
        Iform::Fluid => {
            let f = me.inv_rho * inv_rhoj;
            (-me.p * f, -p.p[j] * f)
        }
        _ => (
            -me.p * (me.inv_rho * me.inv_rho),
            -p.p[j] * (inv_rhoj * inv_rhoj),
        ),
    };
    FluidPair {
        xij,
        r2,
        vr,
        h_bar,
        fi,
        fj,
        qi,
        qj,
        mj,
        inv_rhoj,
    }
}

/// The outputs of one slab of [`slab_waves`]: three per-particle arrays, from the slab's first particle to
/// the end of the next slab.
type SlabOut<'a, A, B, C> = (&'a mut [A], &'a mut [B], &'a mut [C]);

/// Runs `slab(s, base, outputs)` for every slab s of half lists (`slabs`, see
/// [`crate::neighbours::NeighbourList::slabs`]): the even slabs in parallel, then the odd ones. Every pair
/// lies within one slab or two neighbouring ones, so a slab writes only into itself and the next: the
/// outputs hold particles 0..n, and each call gets them from `base`, its slab's first particle, to the end
/// of the next slab (or further). Every sum is taken in an order fixed by the lists, whatever the number of
/// threads; `serial` runs the slabs on the calling thread, in the same order. (A pass with fewer outputs
/// passes slices of `()`: zero-sized, they cost nothing.)
fn slab_waves<A: Send, B: Send, C: Send, F>(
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
fn slab_tasks<A: Send, B: Send, C: Send, F>(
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

/// Where the general pair loops put the plain velocity gradient L₀ = Σⱼ Vⱼ (vⱼ − vᵢ) ⊗ ∇ᵢW of solids: the
/// stress rates' `ds`, which [`Simulation::finish_stress_rates`] then turns into Ṡ; or nowhere (`()`, the
/// sums compiled out: models without solids, and the renormalised forms, whose gradient pass sums L₀ with M).
trait VelocityGradient<const D: usize>: Send {
    const SUMS: bool;
    fn put(&mut self, l0: Tensor<D>);
    fn add(&mut self, l0: Tensor<D>);
}

impl<const D: usize> VelocityGradient<D> for StressRate<D> {
    const SUMS: bool = true;
    #[inline(always)]
    fn put(&mut self, l0: Tensor<D>) {
        self.ds = l0;
    }
    #[inline(always)]
    fn add(&mut self, l0: Tensor<D>) {
        self.ds += l0;
    }
}

impl<const D: usize> VelocityGradient<D> for () {
    const SUMS: bool = false;
    #[inline(always)]
    fn put(&mut self, _: Tensor<D>) {}
    #[inline(always)]
    fn add(&mut self, _: Tensor<D>) {}
}

/// What the half-pair loop of plain fluids reads.
struct HalfPairs<'a, const D: usize, K: Kernel> {
    p: &'a crate::Particles<D>,
    inv: &'a Inverses,
    list: &'a crate::neighbours::NeighbourList,
    /// The test that narrows `list`, the Verlet lists, to the pairs within the support as the loop reads
    /// them; none when `list` holds exactly those pairs.
    within: Option<Within<'a>>,
    form: Iform,
    visc: crate::monaghan_viscosity::MonaghanViscosity,
    n: usize,
    walls: bool,
    ghost_wall: &'a [Option<Vector<D>>],
    slabs: &'a [usize],
    _kernel: PhantomData<K>,
}

impl<const D: usize, K: Kernel> HalfPairs<'_, D, K> {
    /// The pairs of slab `s`, whose first particle is `base`: `rates` and `counts` hold slabs s and s + 1.
    fn slab(&self, s: usize, base: usize, rates: &mut [Rate<D>], counts: &mut [u32]) {
        // (a copy of the loop that tests the candidates, and one that reads exact lists)
        match self.within {
            Some(within) => self.slab_forms::<true>(s, base, (rates, counts), within),
            None => {
                let none = Within::new(0.0, &[]);
                self.slab_forms::<false>(s, base, (rates, counts), none)
            }
        }
    }

    /// [`Self::slab`], testing each candidate with `within` if `TESTS`.
    #[inline(always)]
    fn slab_forms<const TESTS: bool>(
        &self,
        s: usize,
        base: usize,
        out: (&mut [Rate<D>], &mut [u32]),
        within: Within,
    ) {
        // one copy of the loop for each form and for walls or none (as the general loop's), so that none of
        // them tests either per pair
        let fixed = |form, walls| Self {
            form,
            walls,
            ..*self
        };
        let (sym, fluid, standard) = (Iform::Symmetric, Iform::Fluid, Iform::Standard);
        let w = within;
        match (self.form, self.walls) {
            (Iform::Symmetric, false) => fixed(sym, false).slab_of::<TESTS>(s, base, out, w),
            (Iform::Symmetric, true) => fixed(sym, true).slab_of::<TESTS>(s, base, out, w),
            (Iform::Fluid, false) => fixed(fluid, false).slab_of::<TESTS>(s, base, out, w),
            (Iform::Fluid, true) => fixed(fluid, true).slab_of::<TESTS>(s, base, out, w),
            (_, false) => fixed(standard, false).slab_of::<TESTS>(s, base, out, w),
            (_, true) => fixed(standard, true).slab_of::<TESTS>(s, base, out, w),
        }
    }

    /// [`Self::slab`], for one form.
    #[inline(always)]
    fn slab_of<const TESTS: bool>(
        &self,
        s: usize,
        base: usize,
        (rates, counts): (&mut [Rate<D>], &mut [u32]),
        within: Within,
    ) {
        let p = FluidArrays::of(self.p, self.inv);
        let within = if TESTS { within.cut(p.x.len()) } else { within };
        let (form, visc, n) = (self.form, self.visc, self.n);
        let mut buf = RowBuf::default();
        let mut dist = RowDistances::default();
        for i in self.slabs[s]..self.slabs[s + 1] {
            let me = FluidSide::of(&p, i);
            let (mi, rhoi, ci) = (p.mass[i], p.rho[i], p.c[i]);
            let mut a = Vector::<D>::zeros();
            let mut drho = 0.0;
            let mut de = 0.0;
            let mut div_v = 0.0;
            let mut mu_max: f64 = 0.0;
            let mut count = 0;
            let mut cursor = self.list.start(i);
            while let Some(row) = self.list.next_chunk(&mut cursor, &mut buf) {
                let (r2s, rs, inv_rs) = dist.fill(row, p.x, &me.x);
                for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                    let j = j as usize;
                    if TESTS && !within.admits(p.h, me.h, j, r2) {
                        continue;
                    }
                    count += 1;
                    let t = fluid_pair::<K, D>(form, &me, &p, j, (r2, r, inv_r));
                    // the pressure scalar, the same for both particles (each times the other's mass)
                    let sp = t.qi * t.fi + t.qj * t.fj;
                    let (mut visc_term, mut mu) = (0.0, 0.0);
                    if t.vr < 0.0 {
                        let (pi, m) = visc.pi(
                            t.vr,
                            t.r2,
                            t.h_bar,
                            0.5 * (ci + p.c[j]),
                            0.5 * (rhoi + p.rho[j]),
                        );
                        visc_term = 0.5 * (t.fi + t.fj) * pi;
                        mu = m.abs();
                    }
                    mu_max = larger(mu_max, mu);
                    // a ghost is one-sided, with the rigid wall's rule
                    let pulls_to_wall = self.walls
                        && j >= n
                        && self.ghost_wall[j - n].is_some_and(|w| sp * t.xij.dot(&w) < 0.0);
                    let mut scale = 0.0;
                    if !pulls_to_wall {
                        scale = sp * t.mj;
                        de -= t.mj * t.qi * t.fi * t.vr;
                    }
                    drho += match form {
                        Iform::Fluid => rhoi * t.mj * t.inv_rhoj * (t.fi * t.vr),
                        _ => t.mj * (t.fi * t.vr),
                    };
                    div_v -= t.mj * t.inv_rhoj * (t.fi * t.vr);
                    scale -= visc_term * t.mj;
                    de += 0.5 * t.mj * visc_term * t.vr;
                    a += t.xij * scale;
                    if j < n {
                        // j sees xⱼᵢ = −xᵢⱼ and the same vᵢⱼ · xᵢⱼ
                        let inv_rhoi = me.inv_rho;
                        let rj = &mut rates[j - base];
                        let scale_j = sp * mi - visc_term * mi;
                        rj.a -= t.xij * scale_j;
                        rj.de += 0.5 * mi * visc_term * t.vr - mi * t.qj * t.fj * t.vr;
                        rj.drho += match form {
                            Iform::Fluid => p.rho[j] * mi * inv_rhoi * (t.fj * t.vr),
                            _ => mi * (t.fj * t.vr),
                        };
                        rj.div_v -= mi * inv_rhoi * (t.fj * t.vr);
                        rj.mu_max = larger(rj.mu_max, mu);
                        counts[j - base] += 1;
                    }
                }
            }
            rates[i - base].accumulate(&Rate {
                a,
                drho,
                de,
                div_v,
                mu_max,
            });
            counts[i - base] += count;
        }
    }
}

/// What the general pair loops read: every model (deviatoric stress, renormalised gradients, artificial
/// stress, artificial viscosity, rigid walls).
struct GeneralPairs<'a, const D: usize, K: Kernel> {
    p: &'a crate::Particles<D>,
    /// The particles' arrays and the inverses (see [`Self::cut`]).
    a: FluidArrays<'a, D>,
    /// Each particle's part.
    part: &'a [usize],
    list: Exact<'a>,
    corr: &'a [Tensor<D>],
    /// The Rᵢ, packed, and whether each is not zero.
    art: &'a SymTensors<D>,
    art_on: &'a [bool],
    /// Every particle's h₀ and, when every part has the same, the CSLH (at least 1e-300): the initial
    /// spacing Δp = h₀ / CSLH of the artificial stress (see [`Self::spacing`]).
    h0: &'a [f64],
    cslh: Option<f64>,
    parts: &'a [crate::Part],
    /// The artificial stress's exponent n when every part has the same one (the mean of a pair's is then
    /// n itself, to the bit), so that no pair looks up its neighbour's part.
    art_n: Option<f64>,
    form: Iform,
    renorm: bool,
    visc: crate::monaghan_viscosity::MonaghanViscosity,
    n: usize,
    artificial: bool,
    walls: bool,
    ghost_wall: &'a [Option<Vector<D>>],
    slabs: &'a [usize],
    _kernel: PhantomData<K>,
}

/// A particle's own values in the general pair loops.
struct GeneralSide<const D: usize> {
    x: Vector<D>,
    v: Vector<D>,
    h: f64,
    inv_h: f64,
    /// [`Kernel::gradient_scale`] of 1/h.
    g: f64,
    rho: f64,
    inv_rho: f64,
    mass: f64,
    c: f64,
    p: f64,
    /// σᵢ = Sᵢ − pᵢ I (zero unless deviatoric).
    sigma: Tensor<D>,
    /// Cᵢ (identity for the plain forms).
    corr: Tensor<D>,
    /// The artificial stress's exponent n of its part, its Rᵢ and its initial spacing (zero without an
    /// artificial stress).
    art_n: f64,
    art: Tensor<D>,
    art_on: bool,
    spacing: f64,
}

/// One pair's terms, as particle i sees them; j's are the same with the two swapped:
/// - `force`: i's acceleration per unit mⱼ (stress, artificial stress, artificial viscosity); j's is
///   −`force` per unit mᵢ;
/// - `wi`, `wj`: the energy rates per unit mⱼ and per unit mᵢ;
/// - `vg_i`, `vg_j`: vᵢⱼ · tᵢ and vᵢⱼ · tⱼ (tᵢ = Cᵢ ∇ᵢW with i's smoothing length), the continuity terms;
/// - `mu`: |μᵢⱼ| of the artificial viscosity (0 if it does not act);
/// - `vij`, `gi`, `gj`: vᵢⱼ and the plain kernel gradients as i and j see them at xᵢⱼ (∇ⱼW(xⱼᵢ) = −`gj`),
///   for the velocity gradient.
struct PairTerms<const D: usize> {
    force: Vector<D>,
    wi: f64,
    wj: f64,
    vg_i: f64,
    vg_j: f64,
    mu: f64,
    vij: Vector<D>,
    gi: Vector<D>,
    gj: Vector<D>,
}

impl<const D: usize, K: Kernel> GeneralPairs<'_, D, K> {
    #[inline(always)]
    fn side<const DEVIATORIC: bool>(&self, i: usize) -> GeneralSide<D> {
        let p = &self.a;
        GeneralSide {
            x: p.x[i],
            v: p.v[i],
            h: p.h[i],
            inv_h: p.inv_h[i],
            g: p.g[i],
            rho: p.rho[i],
            inv_rho: p.inv_rho[i],
            mass: p.mass[i],
            c: p.c[i],
            p: p.p[i],
            sigma: if DEVIATORIC {
                self.p.s.get(i) - Tensor::<D>::identity() * p.p[i]
            } else {
                Tensor::<D>::zeros()
            },
            corr: if self.renorm {
                self.corr[i]
            } else {
                Tensor::<D>::identity()
            },
            art_n: self.parts[self.part[i]].section.artificial_stress_n,
            art: if self.artificial {
                self.art.get(i)
            } else {
                Tensor::<D>::zeros()
            },
            art_on: self.artificial && self.art_on[i],
            spacing: if self.artificial {
                self.spacing(i)
            } else {
                0.0
            },
        }
    }

    /// Particle j's initial spacing Δp = h₀ / CSLH (its part's), for the artificial stress.
    #[inline(always)]
    fn spacing(&self, j: usize) -> f64 {
        let cslh = match self.cslh {
            Some(c) => c,
            None => self.parts[self.part[j]].section.cslh.max(1e-300),
        };
        self.h0[j] / cslh
    }

    /// The terms of pair i, j ([`PairTerms`]); `me` is i's side.
    #[inline(always)]
    fn pair<const DEVIATORIC: bool>(
        &self,
        me: &GeneralSide<D>,
        j: usize,
        (r2, r, inv_r): (f64, f64, f64),
    ) -> PairTerms<D> {
        let p = &self.a;
        let xij = me.x - p.x[j];
        let vij = me.v - p.v[j];
        let h_bar = 0.5 * (me.h + p.h[j]);
        let inv_rhoj = p.inv_rho[j];
        let (i_h, j_h) = ((me.inv_h, me.g), (p.inv_h[j], p.g[j]));
        let (fi, fj) = gradient_factors::<K, D>(self.form, r, inv_r, i_h, j_h, h_bar);
        let (gi, gj) = (xij * fi, xij * fj);
        // the gradients as each particle sees them (renormalised for IFORM 1/3/6)
        let (ti, tj) = if self.renorm {
            (me.corr * gi, self.corr[j] * gj)
        } else {
            (gi, gj)
        };
        // σᵢ·tᵢ and σⱼ·tⱼ
        let (st_i, st_j) = if DEVIATORIC {
            // σⱼ·tⱼ = Sⱼ·tⱼ − pⱼ tⱼ, without forming σⱼ
            (me.sigma * ti, self.p.s.mul_vec(j, &tj) - tj * p.p[j])
        } else {
            (ti * -me.p, tj * -p.p[j])
        };
        let (phi_i, phi_j) = match self.form {
            Iform::Fluid => {
                let f = me.inv_rho * inv_rhoj;
                (st_i * f, st_j * f)
            }
            _ => (
                st_i * (me.inv_rho * me.inv_rho),
                st_j * (inv_rhoj * inv_rhoj),
            ),
        };
        // a ghost is one-sided, with the rigid wall's rule
        let pulls_to_wall = self.walls
            && j >= self.n
            && self.ghost_wall[j - self.n].is_some_and(|w| (phi_i + phi_j).dot(&w) < 0.0);
        let mut t = PairTerms {
            force: Vector::<D>::zeros(),
            wi: 0.0,
            wj: 0.0,
            vg_i: vij.dot(&ti),
            vg_j: vij.dot(&tj),
            mu: 0.0,
            vij,
            gi,
            gj,
        };
        if !pulls_to_wall {
            t.force = phi_i + phi_j;
            t.wi = -vij.dot(&phi_i);
            t.wj = -vij.dot(&phi_j);
        }
        let g_bar = (gi + gj) * 0.5;
        if self.artificial && (me.art_on || self.art_on[j]) {
            // Monaghan (2000): (Rᵢ + Rⱼ) fⁿ, f = W(r)/W(Δp), with Δp the initial spacing
            let rsum = me.art + self.art.get(j);
            if rsum != Tensor::<D>::zeros() {
                let dp = 0.5 * (me.spacing + self.spacing(j));
                let f = K::w_ratio(r, dp, h_bar, D);
                let nn = match self.art_n {
                    Some(n) => n,
                    None => 0.5 * (me.art_n + self.parts[self.part[j]].section.artificial_stress_n),
                };
                let fnn = if nn == 4.0 {
                    (f * f) * (f * f)
                } else {
                    f.powf(nn)
                };
                let phi = rsum * g_bar * fnn;
                t.force += phi;
                let w = 0.5 * vij.dot(&phi);
                t.wi -= w;
                t.wj -= w;
            }
        }
        let vr = vij.dot(&xij);
        if vr < 0.0 {
            let (pi, mu) = self.visc.pi(
                vr,
                r2,
                h_bar,
                0.5 * (me.c + p.c[j]),
                0.5 * (me.rho + p.rho[j]),
            );
            t.force -= g_bar * pi;
            let w = 0.5 * pi * vij.dot(&g_bar);
            t.wi += w;
            t.wj += w;
            t.mu = mu.abs();
        }
        t
    }

    /// Adds pair i, j's terms to i's sums (and, if `G` sums them, to its plain velocity gradient).
    #[inline(always)]
    fn add_to_i<G: VelocityGradient<D>>(
        &self,
        (sum, l0): (&mut Rate<D>, &mut Tensor<D>),
        me: &GeneralSide<D>,
        t: &PairTerms<D>,
        j: usize,
    ) {
        let mj = self.a.mass[j];
        let inv_rhoj = self.a.inv_rho[j];
        if G::SUMS {
            *l0 -= t.vij * (t.gi.transpose() * (mj * inv_rhoj));
        }
        sum.a += t.force * mj;
        sum.de += mj * t.wi;
        sum.drho += match self.form {
            Iform::Fluid => me.rho * mj * inv_rhoj * t.vg_i,
            _ => mj * t.vg_i,
        };
        sum.div_v -= mj * inv_rhoj * t.vg_i;
        sum.mu_max = larger(sum.mu_max, t.mu);
    }

    /// Particle i's rates (and into `l`, its plain velocity gradient) gathered over its full list (`buf` and
    /// `dist`: the row buffers of the caller's task).
    #[inline(always)]
    fn gather<const DEVIATORIC: bool, G: VelocityGradient<D>>(
        &self,
        i: usize,
        gravity: Vector<D>,
        out: &mut Rate<D>,
        l: &mut G,
        (buf, dist): &mut (RowBuf, RowDistances),
    ) {
        let this = self.cut();
        let me = this.side::<DEVIATORIC>(i);
        let mut sum = Rate::default();
        let mut l0 = Tensor::<D>::zeros();
        let mut cursor = this.list.start(i);
        while let Some(row) = this.list.next_chunk(&mut cursor, buf) {
            let (r2s, rs, inv_rs) = dist.fill(row, this.a.x, &me.x);
            for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                let j = j as usize;
                let t = this.pair::<DEVIATORIC>(&me, j, (r2, r, inv_r));
                this.add_to_i::<G>((&mut sum, &mut l0), &me, &t, j);
            }
        }
        sum.a += gravity;
        *out = sum;
        l.put(l0);
    }

    /// These pairs with every per-particle array the pairs read cut to one length, the particles' and
    /// ghosts' number (the arrays of unused terms stay as they are): built in a loop's function, one bounds
    /// check on a neighbour's index then serves every array, as in [`FluidArrays`].
    #[inline(always)]
    fn cut(&self) -> Self {
        let n = self.a.x.len();
        Self {
            a: self.a.cut(),
            part: &self.part[..n],
            art_on: if self.artificial {
                &self.art_on[..n]
            } else {
                self.art_on
            },
            corr: if self.renorm {
                &self.corr[..n]
            } else {
                self.corr
            },
            h0: &self.h0[..n],
            ..*self
        }
    }

    /// These pairs with the plain form `form`, renormalised if `renorm`, and cut ([`Self::cut`]): called
    /// with constants, the copy's tests of both fold away.
    #[inline(always)]
    fn with_form(&self, form: Iform, renorm: bool) -> Self {
        Self {
            form,
            renorm,
            ..self.cut()
        }
    }

    /// The pairs of slab `s`, whose first particle is `base`: `rates`, `counts` and `l` (the plain velocity
    /// gradients) hold slabs s and s + 1.
    fn slab<const DEVIATORIC: bool, G: VelocityGradient<D>>(
        &self,
        s: usize,
        base: usize,
        out: SlabOut<Rate<D>, u32, G>,
    ) {
        // one copy of the loop for each plain form, renormalised or not, so that none of them tests either
        // per pair
        let fixed = |form, renorm| self.with_form(form, renorm);
        let (sym, fluid, standard) = (Iform::Symmetric, Iform::Fluid, Iform::Standard);
        match (self.form, self.renorm) {
            (Iform::Symmetric, false) => fixed(sym, false).slab_of::<DEVIATORIC, G>(s, base, out),
            (Iform::Symmetric, true) => fixed(sym, true).slab_of::<DEVIATORIC, G>(s, base, out),
            (Iform::Fluid, false) => fixed(fluid, false).slab_of::<DEVIATORIC, G>(s, base, out),
            (Iform::Fluid, true) => fixed(fluid, true).slab_of::<DEVIATORIC, G>(s, base, out),
            (_, false) => fixed(standard, false).slab_of::<DEVIATORIC, G>(s, base, out),
            (_, true) => fixed(standard, true).slab_of::<DEVIATORIC, G>(s, base, out),
        }
    }

    /// [`Self::slab`], for one form.
    #[inline(always)]
    fn slab_of<const DEVIATORIC: bool, G: VelocityGradient<D>>(
        &self,
        s: usize,
        base: usize,
        (rates, counts, l): SlabOut<Rate<D>, u32, G>,
    ) {
        let (p, n) = (&self.a, self.n);
        let mut buf = RowBuf::default();
        let mut dist = RowDistances::default();
        for i in self.slabs[s]..self.slabs[s + 1] {
            let me = self.side::<DEVIATORIC>(i);
            let vol_i = me.mass * me.inv_rho;
            let mut sum = Rate::default();
            let mut l0 = Tensor::<D>::zeros();
            let mut listed = 0;
            let mut cursor = self.list.start(i);
            while let Some(row) = self.list.next_chunk(&mut cursor, &mut buf) {
                listed += row.len();
                let (r2s, rs, inv_rs) = dist.fill(row, p.x, &me.x);
                for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                    let j = j as usize;
                    let t = self.pair::<DEVIATORIC>(&me, j, (r2, r, inv_r));
                    self.add_to_i::<G>((&mut sum, &mut l0), &me, &t, j);
                    if j < n {
                        if G::SUMS {
                            l[j - base].add(-(t.vij * (t.gj.transpose() * vol_i)));
                        }
                        // j sees xⱼᵢ = −xᵢⱼ, vⱼᵢ = −vᵢⱼ and its own gradient −tⱼ
                        let rj = &mut rates[j - base];
                        rj.a -= t.force * me.mass;
                        rj.de += me.mass * t.wj;
                        rj.drho += match self.form {
                            Iform::Fluid => p.rho[j] * me.mass * me.inv_rho * t.vg_j,
                            _ => me.mass * t.vg_j,
                        };
                        rj.div_v -= me.mass * me.inv_rho * t.vg_j;
                        rj.mu_max = larger(rj.mu_max, t.mu);
                        counts[j - base] += 1;
                    }
                }
            }
            rates[i - base].accumulate(&sum);
            counts[i - base] += listed as u32;
            l[i - base].add(l0);
        }
    }
}

/// The smallest slab of the half-pair loop, in particles: slabs are the units of its parallel work.
const SLAB_MIN: usize = 2048;

/// Which pair loop [`Simulation`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PairLoop {
    /// The fastest loop that is exact for the model.
    Fastest,
    /// The general loop (every term as a vector or tensor), the reference of the others.
    #[cfg_attr(not(test), allow(dead_code))]
    General,
}

/// The smallest time step any run accepts, as a fraction of its end time (a run never needs 1e12 steps).
pub const MIN_DT_FRACTION_OF_END_TIME: f64 = 1e-12;

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Validates the model, evaluates the initial rates and the first time step.
    pub fn new(model: Model<D>) -> Result<Self> {
        let mut sim = Self::prepare(model)?;
        sim.check_coincident()?;
        sim.evaluate();
        sim.dt = sim.next_dt()?;
        // LS-DYNA's DTMIN: a fraction of the first time step; from here on an absolute floor (a resumed run
        // carries the absolute value in its control)
        let c = &mut sim.model.control;
        if c.dt_min_factor > 0.0 {
            c.dt_min = c.dt_min.max(c.dt_min_factor * sim.dt);
        }
        sim.check_finite()?;
        Ok(sim)
    }

    /// Continues from a saved [`State`] of a run of `model` (whose particles are replaced by the state's):
    /// the next step is bit for bit the one the saved run would have taken.
    pub fn resume(mut model: Model<D>, state: State<D>) -> Result<Self> {
        let n = state.particles.len();
        let lens = [
            ("rate_a", state.rates.acceleration.len()),
            ("rate_rho", state.rates.density.len()),
            ("rate_e", state.rates.energy.len()),
            ("rate_div_v", state.rates.velocity_divergence.len()),
            ("rate_mu_max", state.rates.mu_max.len()),
            ("rate_s", state.rates.stress.len()),
            ("rate_alpha", state.rates.back_stress.len()),
            ("rate_eps", state.rates.strain_rate.len()),
        ];
        for (field, len) in lens {
            if len != n {
                return Err(CoreError::LengthMismatch {
                    field,
                    len,
                    expected: n,
                });
            }
        }
        model.particles = state.particles;
        let mut sim = Self::prepare(model)?;
        let r = &state.rates;
        for i in 0..n {
            sim.rates[i] = Rate {
                a: r.acceleration[i],
                drho: r.density[i],
                de: r.energy[i],
                div_v: r.velocity_divergence[i],
                mu_max: r.mu_max[i],
            };
        }
        for (i, sr) in sim.stress_rates.iter_mut().enumerate() {
            *sr = StressRate {
                ds: r.stress[i],
                eps_rate: r.strain_rate[i],
            };
        }
        for i in 0..sim.dalpha.len() {
            sim.dalpha.set(i, &r.back_stress[i]);
        }
        sim.time = state.time;
        sim.step = state.step;
        sim.dt = state.dt;
        if state.next_order.len() == n {
            sim.pending_order = Some(state.next_order.clone());
        }
        // the lists of the saved run are rebuilt from the positions they were built at, so the resumed run
        // reuses the same lists for as long as the saved run would have
        if state.list_x.len() == n && state.list_h.len() == n {
            let h_max = state.list_h.iter().cloned().fold(0.0_f64, f64::max);
            // the skin the saved run's lists were built with (the same arithmetic as at a build)
            sim.list_skin = sim.skin_fraction * K::SUPPORT * h_max;
            sim.list_x = state.list_x;
            sim.list_h = state.list_h;
            sim.lists_built = false;
        }
        sim.check_finite()?;
        Ok(sim)
    }

    /// The complete state (real particles, last rates, time, step, next time step), from which
    /// [`Simulation::resume`] continues exactly.
    pub fn state(&self) -> State<D> {
        let n = self.n_real;
        let mut particles = self.model.particles.clone();
        particles.truncate(n);
        let r = &self.rates[..n];
        State {
            particles,
            rates: Rates {
                acceleration: r.iter().map(|r| r.a).collect(),
                density: r.iter().map(|r| r.drho).collect(),
                energy: r.iter().map(|r| r.de).collect(),
                velocity_divergence: r.iter().map(|r| r.div_v).collect(),
                mu_max: r.iter().map(|r| r.mu_max).collect(),
                stress: (0..n).map(|i| self.stress_rate(i).ds).collect(),
                back_stress: (0..n)
                    .map(|i| {
                        if i < self.dalpha.len() {
                            self.dalpha.get(i)
                        } else {
                            Tensor::<D>::zeros()
                        }
                    })
                    .collect(),
                strain_rate: (0..n).map(|i| self.stress_rate(i).eps_rate).collect(),
            },
            next_order: match &self.pending_order {
                Some(order) => order.clone(),
                None => self.cell_order_iter().collect(),
            },
            time: self.time,
            step: self.step,
            dt: self.dt,
            list_x: self.list_x.clone(),
            list_h: self.list_h.clone(),
        }
    }

    /// Validates the model and allocates the solver's arrays (no evaluation).
    fn prepare(model: Model<D>) -> Result<Self> {
        if !(1..=3).contains(&D) {
            return Err(CoreError::InvalidParameter {
                what: "dimension".into(),
                message: format!("{D} (must be 1, 2 or 3)"),
            });
        }
        model.validate()?;
        let n = model.particles.len();
        let mut cells = CellList::new();
        cells.reserve(n, model.control.nnei);
        let mut sim = Self {
            model,
            n_real: n,
            ghost_of: Vec::new(),
            ghost_reflection: Vec::new(),
            ghost_wall: Vec::new(),
            walls: false,
            viscous: false,
            cells,
            rates: vec![Rate::default(); n],
            stress_rates: Vec::new(),
            corr: Vec::new(),
            art: SymTensors::new(),
            art_on: Vec::new(),
            solid: false,
            artificial: false,
            fallbacks: 0,
            s_half: SymTensors::new(),
            kinematic: false,
            heats: false,
            damages: false,
            dalpha: SymTensors::new(),
            alpha_half: SymTensors::new(),
            reflected: Vec::new(),
            saved: Saved {
                time: 0.0,
                x: Vec::new(),
                v: Vec::new(),
                rho: Vec::new(),
                e: Vec::new(),
                h: Vec::new(),
                active: Vec::new(),
                s: SymTensors::new(),
                alpha: SymTensors::new(),
                eps_p: Vec::new(),
                temperature: Vec::new(),
                damage: Vec::new(),
                failed: Vec::new(),
            },
            time: 0.0,
            step: 0,
            dt: 0.0,
            dt_particle: 0,
            pairs: 0,
            times: PhaseTimes::default(),
            pending_order: None,
            // (sized here, so that the first sort by cell, some steps into the run, allocates nothing)
            order: Vec::with_capacity(n),
            cycles: Cycles::with_capacity(n),
            summed: Vec::new(),
            inv: Inverses::default(),
            skin_fraction: DEFAULT_SKIN_FRACTION,
            list_skin: 0.0,
            list_builds: 0,
            list_x: Vec::new(),
            list_h: Vec::new(),
            lists_built: false,
            ghost_parent: Vec::new(),
            ghost_plane: Vec::new(),
            ghost_live: Vec::new(),
            interacts: Vec::new(),
            narrow_in_loop: true,
            narrowing: false,
            slabs: Vec::new(),
            serial: false,
            parallel_pairs: PARALLEL_PAIRS,
            update_chunk: UPDATE_CHUNK,
            _kernel: PhantomData,
        };
        sim.viscous = sim.model.parts.iter().any(|p| p.material.viscosity() > 0.0);
        sim.solid = sim.model.parts.iter().any(|p| p.material.is_solid());
        // (and with the renormalised forms: the half lists' gradient pass sums L₀ in them)
        if sim.solid || sim.viscous || sim.model.control.iform.is_renormalised() {
            sim.stress_rates = vec![StressRate::default(); n];
        }
        if sim.solid {
            // the half-step stresses are only ever read for solid particles
            sim.s_half = SymTensors::zeros(n);
        }
        sim.kinematic = sim.model.parts.iter().any(|p| p.material.has_back_stress());
        for part in &sim.model.parts {
            if let crate::Material::JohnsonCook(m) = &part.material {
                sim.heats = true;
                sim.damages |= m.has_damage();
            }
        }
        if sim.kinematic {
            sim.dalpha = SymTensors::zeros(n);
            sim.alpha_half = SymTensors::zeros(n);
        }
        // the particles carry a deviatoric stress only where a part can have one, and a back stress only
        // where one hardens kinematically (empty arrays stand for zero)
        let p = &mut sim.model.particles;
        if sim.solid || sim.viscous {
            p.s.resize(n);
        } else {
            p.s = SymTensors::new();
        }
        if sim.kinematic {
            p.alpha.resize(n);
        } else {
            p.alpha = SymTensors::new();
        }
        sim.walls = sim.model.planes.iter().any(|p| p.wall);
        sim.artificial = sim
            .model
            .parts
            .iter()
            .any(|p| p.section.artificial_stress > 0.0);
        Ok(sim)
    }

    /// The model with the current particle state. Its particle arrays hold the real particles first
    /// (`0..n_particles()`) and then the ghosts of the last evaluation.
    pub fn model(&self) -> &Model<D> {
        &self.model
    }

    /// The particle arrays: real particles, then ghosts.
    pub fn particles(&self) -> &crate::Particles<D> {
        &self.model.particles
    }

    /// Limits the next time step to at most `max_dt` (to land exactly on an end time).
    pub fn limit_dt(&mut self, max_dt: f64) {
        if max_dt > 0.0 && max_dt < self.dt {
            self.dt = max_dt;
        }
    }

    /// Current time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// The time step the next step will take.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of real particles.
    pub fn n_particles(&self) -> usize {
        self.n_real
    }

    /// Directed neighbour pairs of the last evaluation.
    pub fn pairs(&self) -> usize {
        self.pairs
    }

    /// Number of ghost particles of the last evaluation.
    pub fn n_ghosts(&self) -> usize {
        self.ghost_of.len()
    }

    /// Particles whose renormalisation matrix was near-singular in the last evaluation (they used the plain
    /// kernel gradient; see [`crate::formulation`]).
    pub fn renormalisation_fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// The heap bytes the simulation's buffers use (their lengths), by group: the particles (reals and
    /// ghosts), the neighbour lists, the neighbour search, the pair loops' rates and per-particle inputs, the
    /// leapfrog's half-step state (the solids' stresses, the reflected velocities), the copy of the step's
    /// start state that a failed step is rolled back to, the Verlet lists' reference positions, and the
    /// ghosts' bookkeeping.
    pub fn memory(&self) -> crate::memory::MemoryUse {
        use crate::memory::used;
        let (lists, search) = self.cells.heap_bytes();
        let s = &self.saved;
        let saved = used(&s.x)
            + used(&s.v)
            + used(&s.rho)
            + used(&s.e)
            + used(&s.h)
            + used(&s.active)
            + s.s.bytes()
            + s.alpha.bytes()
            + used(&s.eps_p)
            + used(&s.temperature)
            + used(&s.damage)
            + used(&s.failed);
        let groups = vec![
            ("particles", self.model.particles.heap_bytes()),
            ("neighbour lists", lists),
            ("neighbour search", search),
            ("rates", used(&self.rates)),
            ("stress rates", used(&self.stress_rates)),
            (
                "gradients",
                used(&self.corr) + self.art.bytes() + used(&self.art_on),
            ),
            (
                "pair inputs",
                used(&self.inv.h)
                    + used(&self.inv.grad)
                    + used(&self.inv.rho)
                    + used(&self.interacts)
                    + used(&self.summed),
            ),
            (
                "half step",
                self.s_half.bytes()
                    + self.alpha_half.bytes()
                    + self.dalpha.bytes()
                    + used(&self.reflected),
            ),
            ("saved step", saved),
            ("list positions", used(&self.list_x) + used(&self.list_h)),
            (
                "ghosts and order",
                used(&self.ghost_of)
                    + used(&self.ghost_reflection)
                    + used(&self.ghost_wall)
                    + used(&self.ghost_parent)
                    + used(&self.ghost_plane)
                    + used(&self.ghost_live)
                    + used(&self.order)
                    + self.cycles.bytes()
                    + used(&self.slabs),
            ),
        ];
        crate::memory::MemoryUse { groups }
    }

    /// Time per phase so far.
    pub fn phase_times(&self) -> PhaseTimes {
        self.times
    }

    /// Diagnostics of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        Diagnostics::compute(
            &self.model.particles,
            self.n_real,
            &self.model.gravity_at(self.time),
            self.time,
            self.step,
            self.dt,
        )
    }

    /// Particles closer than 1e-6 of their smoothing length are an input error.
    fn check_coincident(&mut self) -> Result<()> {
        self.invalidate_lists();
        self.cells.set_skin(0.0);
        // half lists hold every pair once, and touch half the memory a full list would (memory the
        // lists would otherwise keep for the whole run)
        self.cells.set_half(true);
        let p = &self.model.particles;
        self.cells.build_all(&p.x, &p.h, K::SUPPORT, self.n_real);
        let (list, mut buf) = (&self.cells.list, RowBuf::default());
        for i in 0..self.n_real {
            let mut cursor = list.start(i);
            while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                for &j in row {
                    let j = j as usize;
                    let r = (p.x[i] - p.x[j]).norm();
                    if r < 1e-6 * 0.5 * (p.h[i] + p.h[j]) {
                        return Err(CoreError::Coincident {
                            a: p.id[i],
                            b: p.id[j],
                            distance: r,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Sorts the real particles by the cells of the last neighbour build (`*CONTROL_SPH` NCBS), so that
    /// neighbours are near each other in memory. Ids stay with their particles; the rates of the last
    /// evaluation are permuted with them, so the next step is the same up to round-off.
    fn reorder_by_cell(&mut self, pending: Option<Vec<u32>>) {
        let n = self.n_real;
        let mut order = std::mem::take(&mut self.order);
        match pending {
            Some(p) => order = p,
            None => {
                order.clear();
                order.extend(self.cell_order_iter());
            }
        }
        if order.len() == n && order.iter().enumerate().any(|(k, &i)| k != i as usize) {
            self.invalidate_lists();
            self.model.particles.truncate(n);
            self.ghost_of.clear();
            let cycles = &mut self.cycles;
            cycles.plan(&mut order);
            self.model.particles.permute_along(cycles);
            cycles.apply(&mut self.rates);
            if !self.stress_rates.is_empty() {
                cycles.apply(&mut self.stress_rates);
            }
            self.dalpha.permute_along(cycles);
        }
        self.order = order;
    }

    /// The real particles in the cell order of the last neighbour build.
    fn cell_order_iter(&self) -> impl Iterator<Item = u32> + '_ {
        let n = self.n_real;
        self.cells
            .cell_order()
            .iter()
            .copied()
            .filter(move |&k| (k as usize) < n)
    }

    /// Advances one time step. On error the state of the last good step is restored.
    ///
    /// A step splits its passes among rayon's threads when the last evaluation had at least
    /// [`Self::set_parallel_pairs`] pairs and there is more than one thread; otherwise it runs on the
    /// calling thread alone. Either way every sum is taken in the same order: the results do not depend on
    /// the number of threads.
    pub fn step(&mut self) -> Result<Diagnostics> {
        self.set_serial(self.pairs < self.parallel_pairs || rayon::current_num_threads() == 1);
        if self.serial {
            self.step_in_pool()
        } else {
            // the whole step on one of rayon's threads: its parallel passes then start from inside the
            // pool, instead of each handing its work to the pool and sleeping until it is done
            rayon::scope(|_| self.step_in_pool())
        }
    }

    /// Sets the fewest directed pairs of real particles (counted in the last evaluation) for which a step
    /// splits its work among rayon's threads (default [`PARALLEL_PAIRS`]; 0: always, when there are
    /// several). The results are the same either way, to the bit.
    pub fn set_parallel_pairs(&mut self, pairs: usize) {
        self.parallel_pairs = pairs;
    }

    /// Runs the passes, the neighbour search's too, on the calling thread alone (`serial`) or split among
    /// rayon's threads.
    fn set_serial(&mut self, serial: bool) {
        self.serial = serial;
        self.cells.set_serial(serial);
    }

    /// [`Self::step`], on a thread of the pool.
    fn step_in_pool(&mut self) -> Result<Diagnostics> {
        let t0 = Instant::now();
        let ncbs = self.model.control.ncbs.max(1) as u64;
        let pending = self.pending_order.take();
        // sorting renumbers the particles and so discards the neighbour lists: sort only when they are about
        // to be rebuilt anyway
        if self.step > 0 && self.step.is_multiple_of(ncbs) && self.rebuild_due_soon() {
            self.reorder_by_cell(pending);
        }
        self.save();
        let dt = self.dt;
        let n = self.n_real;
        let summation = self.model.control.density == DensityUpdate::Summation;
        {
            // the particle arrays, taken apart: the outputs cut to the real particles, for the threads'
            // chunks
            let crate::Particles {
                x,
                v,
                rho,
                e,
                h,
                h0,
                part,
                active,
                constraint,
                s,
                alpha,
                eps_p,
                temperature,
                failed,
                ..
            } = &mut self.model.particles;
            let (h0, part, active, constraint) =
                (&h0[..n], &part[..n], &active[..n], &constraint[..n]);
            let (eps_p, temperature, failed) = (&eps_p[..n], &temperature[..n], &failed[..n]);
            let (rates, stress_rates) = (&self.rates[..n], &self.stress_rates[..]);
            let (parts, kinematic, time) = (&self.model.parts, self.kinematic, self.time);
            let dalpha = &self.dalpha;
            let first = |base: usize, len: usize, out: PredictorOut<D>| {
                let ((x, v, rho, e, h), (mut s, mut s_half, mut alpha, mut alpha_half)) = out;
                // the chunk's particles base..base + len, particle k of the chunk at k in every array
                let (x, v, rho, e, h) = (
                    &mut x[..len],
                    &mut v[..len],
                    &mut rho[..len],
                    &mut e[..len],
                    &mut h[..len],
                );
                let (h0, part) = (&h0[base..base + len], &part[base..base + len]);
                let (active, constraint) =
                    (&active[base..base + len], &constraint[base..base + len]);
                let (eps_p, temperature, failed) = (
                    &eps_p[base..base + len],
                    &temperature[base..base + len],
                    &failed[base..base + len],
                );
                let rates = &rates[base..base + len];
                let stress_rates = chunk_of(stress_rates, base, len);
                let dalpha = dalpha.chunk(base, len);
                for k in 0..len {
                    if !active[k] {
                        continue;
                    }
                    let r = &rates[k];
                    // (the half-step velocity, density and energy are not kept: the corrector takes them
                    // as the means of the start's, kept for a rollback, and the predicted end's)
                    let v_half = half_kick(&v[k], &r.a, dt, constraint[k]);
                    let rho_half = rho[k] + 0.5 * dt * r.drho;
                    let e_half = e[k] + 0.5 * dt * r.de;
                    x[k] += v_half * dt;
                    let part = &parts[part[k]];
                    let section = &part.section;
                    let hs = HState {
                        h: h[k],
                        h0: h0[k],
                        rho: rho[k],
                        rho0: part.material.rho0(),
                        div_v: r.div_v,
                        dim: D,
                        time,
                    };
                    let h_new = section.law.advance(&hs, dt);
                    h[k] = h_new.clamp(section.hmin * h0[k], section.hmax * h0[k]);
                    v[k] = v_half + r.a * (0.5 * dt);
                    constrain(&mut v[k], constraint[k]);
                    if !summation {
                        rho[k] = rho_half + 0.5 * dt * r.drho;
                    }
                    e[k] = e_half + 0.5 * dt * r.de;
                    let material = &part.material;
                    if material.is_solid() {
                        let sr = &stress_rates[k];
                        let s_mid = s.get(k) + sr.ds * (0.5 * dt);
                        s_half.set(k, &s_mid);
                        // (α̇ and α are zero without kinematic hardening)
                        let alpha_end = if kinematic {
                            let da = dalpha.get(k) * (0.5 * dt);
                            let alpha_mid = alpha.get(k) + da;
                            alpha_half.set(k, &alpha_mid);
                            alpha_mid + da
                        } else {
                            Tensor::<D>::zeros()
                        };
                        // the predicted stress, returned to the yield surface without committing plastic
                        // strain
                        let state = (eps_p[k], temperature[k], failed[k]);
                        let ret = stress_at_end(material, s_mid, alpha_end, sr, state, dt);
                        s.set(k, &ret.s);
                        if kinematic {
                            alpha.set(k, &ret.alpha);
                        }
                    }
                }
            };
            let out = (
                (
                    &mut x[..n],
                    &mut v[..n],
                    &mut rho[..n],
                    &mut e[..n],
                    &mut h[..n],
                ),
                (
                    s.first_mut(n),
                    self.s_half.first_mut(n),
                    alpha.first_mut(n),
                    self.alpha_half.first_mut(n),
                ),
            );
            for_chunks(0, n, task_len(self.serial, self.update_chunk), out, &first);
            let (x, v) = (&mut x[..n], &mut v[..n]);
            // rigid walls: particles that crossed a plane are reflected back, each plane in turn; the
            // corrector cannot take a reflected half-step velocity from the start's, so it is kept
            self.reflected.clear();
            let planes = &self.model.planes;
            if !planes.is_empty() {
                let saved_v = &self.saved.v[..n];
                for i in 0..n {
                    let mut v_half = None;
                    for plane in planes {
                        if plane.distance(&x[i]) < 0.0 {
                            x[i] = plane.reflect_point(&x[i]);
                            v[i] = plane.reflect_vector(&v[i]);
                            // (the predictor's, as it computed it from the same start)
                            let vh = v_half.unwrap_or_else(|| {
                                half_kick(&saved_v[i], &rates[i].a, dt, constraint[i])
                            });
                            v_half = Some(plane.reflect_vector(&vh));
                        }
                    }
                    if let Some(vh) = v_half {
                        self.reflected.push((i, vh));
                    }
                }
            }
        }
        self.time += dt;
        self.times.update += t0.elapsed();
        self.evaluate();
        let t1 = Instant::now();
        let corrected: Corrected = {
            // (taken apart as in the first half step)
            let crate::Particles {
                v,
                rho,
                e,
                h,
                p: pressure,
                c: sound_speed,
                part,
                active,
                constraint,
                s,
                alpha,
                eps_p,
                temperature,
                damage,
                failed,
                ..
            } = &mut self.model.particles;
            let (part, constraint, h) = (&part[..n], &constraint[..n], &h[..n]);
            let (rates, stress_rates) = (&self.rates[..n], &self.stress_rates[..]);
            let saved = &self.saved;
            let (v0, rho0, e0) = (&saved.v[..n], &saved.rho[..n], &saved.e[..n]);
            let (s_half, alpha_half, dalpha) = (&self.s_half, &self.alpha_half, &self.dalpha);
            let reflected = &self.reflected[..];
            let (parts, kinematic) = (&self.model.parts, self.kinematic);
            let maxvel = self.model.control.maxvel;
            let (control, viscous) = (&self.model.control, self.viscous);
            let limits = StepLimits::of(control, &self.model.parts, viscous);
            let corr = kept_corrections(control, &self.corr, n);
            let last = |base: usize, len: usize, out: CorrectorOut<D>| {
                let (
                    (v, rho, e, pressure, sound_speed, active),
                    (eps_p, temperature, damage, failed),
                    (mut s, mut alpha),
                ) = out;
                // the chunk's particles base..base + len, particle k of the chunk at k in every array
                let (v, rho, e) = (&mut v[..len], &mut rho[..len], &mut e[..len]);
                let (pressure, sound_speed) = (&mut pressure[..len], &mut sound_speed[..len]);
                let active = &mut active[..len];
                let (eps_p, temperature) = (&mut eps_p[..len], &mut temperature[..len]);
                let (damage, failed) = (&mut damage[..len], &mut failed[..len]);
                let (part, constraint) = (&part[base..base + len], &constraint[base..base + len]);
                let (h, corr) = (&h[base..base + len], chunk_of(corr, base, len));
                let rates = &rates[base..base + len];
                let stress_rates = chunk_of(stress_rates, base, len);
                let (v0, rho0, e0) = (
                    &v0[base..base + len],
                    &rho0[base..base + len],
                    &e0[base..base + len],
                );
                let (s_half, alpha_half) = (s_half.chunk(base, len), alpha_half.chunk(base, len));
                let dalpha = dalpha.chunk(base, len);
                // the chunk's reflected particles, in the order of their (whole-model) indices
                let from = reflected.partition_point(|&(i, _)| i < base);
                let to = reflected.partition_point(|&(i, _)| i < base + len);
                let mut reflected = reflected[from..to].iter().peekable();
                let mut found = Corrected::default();
                for k in 0..len {
                    if !active[k] {
                        continue;
                    }
                    let r = &rates[k];
                    // the half step's values, the means of the start's and the predicted end's (vₙ + Δt/2 aₙ
                    // = (vₙ + ṽₙ₊₁)/2 with ṽₙ₊₁ = vₙ + Δt aₙ), but where a wall reflected the particle
                    let i = base + k;
                    while reflected.next_if(|&&(j, _)| j < i).is_some() {}
                    let v_half = match reflected.next_if(|&&(j, _)| j == i) {
                        Some(&(_, vh)) => vh,
                        None => {
                            let mut vh = (v0[k] + v[k]) * 0.5;
                            constrain(&mut vh, constraint[k]);
                            vh
                        }
                    };
                    v[k] = v_half + r.a * (0.5 * dt);
                    constrain(&mut v[k], constraint[k]);
                    if !summation {
                        rho[k] = 0.5 * (rho0[k] + rho[k]) + 0.5 * dt * r.drho;
                    }
                    e[k] = 0.5 * (e0[k] + e[k]) + 0.5 * dt * r.de;
                    let material = &parts[part[k]].material;
                    if material.is_solid() {
                        let sr = &stress_rates[k];
                        let alpha_end = if kinematic {
                            alpha_half.get(k) + dalpha.get(k) * (0.5 * dt)
                        } else {
                            Tensor::<D>::zeros()
                        };
                        let state = (eps_p[k], temperature[k], failed[k]);
                        let ret = stress_at_end(material, s_half.get(k), alpha_end, sr, state, dt);
                        s.set(k, &ret.s);
                        if kinematic {
                            alpha.set(k, &ret.alpha);
                        }
                        if ret.d_eps_p > 0.0 {
                            eps_p[k] += ret.d_eps_p;
                            match material {
                                crate::Material::PlasticKinematic(m) if eps_p[k] > m.fs => {
                                    failed[k] = true;
                                }
                                crate::Material::JohnsonCook(m) => {
                                    // adiabatic: all plastic work heats the material
                                    temperature[k] +=
                                        ret.yield_stress * ret.d_eps_p / (rho[k] * m.cp);
                                    if m.has_damage() {
                                        // the triaxiality from the step's start pressure (none in
                                        // molten material, which has no flow stress)
                                        let triaxiality = if ret.yield_stress > 0.0 {
                                            -pressure[k] / ret.yield_stress
                                        } else {
                                            0.0
                                        };
                                        let eps_f = m.failure_strain(
                                            triaxiality,
                                            sr.eps_rate,
                                            temperature[k],
                                        );
                                        damage[k] += ret.d_eps_p / eps_f;
                                        if damage[k] >= 1.0 {
                                            failed[k] = true;
                                        }
                                    }
                                }
                                _ => {}
                            }
                        }
                    }
                    let (mut pr, c) = eos_of(material, rho[k], e[k], failed[k]);
                    if let crate::Material::JohnsonCook(m) = material {
                        let spalls = match m.spall {
                            2 => crate::solid::max_principal_reaches(&s.get(k), pr, -m.pc),
                            3 => pr < m.pc,
                            _ => false,
                        };
                        if spalls && !failed[k] {
                            failed[k] = true;
                            pr = pr.max(0.0);
                        }
                    }
                    if failed[k] {
                        s.set_if_carried(k, &Tensor::<D>::zeros());
                        alpha.set_if_carried(k, &Tensor::<D>::zeros());
                    }
                    pressure[k] = pr;
                    sound_speed[k] = c;
                    if v[k].norm() > maxvel && active[k] {
                        active[k] = false;
                        found.deactivated = true;
                    } else {
                        // the time step it allows at its new state (the rates are this evaluation's)
                        let state = (c, &v[k], h[k], rho[k]);
                        found.offer(limits.dt(state, part[k], r, corr.get(k)), base + k);
                    }
                }
                found
            };
            let out = (
                (
                    &mut v[..n],
                    &mut rho[..n],
                    &mut e[..n],
                    &mut pressure[..n],
                    &mut sound_speed[..n],
                    &mut active[..n],
                ),
                (
                    &mut eps_p[..n],
                    &mut temperature[..n],
                    &mut damage[..n],
                    &mut failed[..n],
                ),
                (s.first_mut(n), alpha.first_mut(n)),
            );
            for_chunks(0, n, task_len(self.serial, self.update_chunk), out, &last)
        };
        if corrected.deactivated {
            // the lists were built for the active particles only
            self.invalidate_lists();
        }
        self.step += 1;
        let result = self
            .check_finite()
            .and_then(|_| self.check_h_collapse())
            .and_then(|_| self.finish_dt(corrected));
        self.times.update += t1.elapsed();
        match result {
            Ok(dt_next) => {
                self.dt = dt_next;
                Ok(self.diagnostics())
            }
            Err(e) => {
                self.restore();
                Err(e)
            }
        }
    }

    fn save(&mut self) {
        let (heats, damages) = (self.heats, self.damages);
        let p = &self.model.particles;
        let n = self.n_real;
        let s = &mut self.saved;
        s.time = self.time;
        s.x.clear();
        s.x.extend_from_slice(&p.x[..n]);
        s.v.clear();
        s.v.extend_from_slice(&p.v[..n]);
        s.rho.clear();
        s.rho.extend_from_slice(&p.rho[..n]);
        s.e.clear();
        s.e.extend_from_slice(&p.e[..n]);
        s.h.clear();
        s.h.extend_from_slice(&p.h[..n]);
        s.active.clear();
        s.active.extend_from_slice(&p.active[..n]);
        // (pressure and sound speed are the equation of state's at the saved density, energy and failure
        // state: [`Self::restore`] evaluates it again)
        // inviscid fluids carry no deviatoric stress, only solids a back stress and plastic strain, only
        // Johnson–Cook heats, and only its damage constants damage
        let copy = |to: &mut Vec<f64>, from: &[f64], when: bool| {
            to.clear();
            if when {
                to.extend_from_slice(&from[..n]);
            }
        };
        // (the stress tensors are empty where the model carries none)
        s.s.assign_first(&p.s, n);
        s.alpha.assign_first(&p.alpha, n);
        copy(&mut s.eps_p, &p.eps_p, self.solid);
        copy(&mut s.temperature, &p.temperature, heats);
        copy(&mut s.damage, &p.damage, damages);
        s.failed.clear();
        s.failed.extend_from_slice(&p.failed[..n]);
    }

    fn restore(&mut self) {
        let n = self.n_real;
        self.invalidate_lists();
        let p = &mut self.model.particles;
        p.truncate(n);
        self.ghost_of.clear();
        let s = &self.saved;
        p.x.copy_from_slice(&s.x);
        p.v.copy_from_slice(&s.v);
        p.rho.copy_from_slice(&s.rho);
        p.e.copy_from_slice(&s.e);
        p.h.copy_from_slice(&s.h);
        p.active.copy_from_slice(&s.active);
        p.s.assign_first(&s.s, n);
        p.alpha.assign_first(&s.alpha, n);
        for (to, from) in [
            (&mut p.eps_p, &s.eps_p),
            (&mut p.temperature, &s.temperature),
            (&mut p.damage, &s.damage),
        ] {
            if !from.is_empty() {
                to.copy_from_slice(from);
            }
        }
        p.failed.copy_from_slice(&s.failed);
        let parts = &self.model.parts;
        for i in 0..n {
            (p.p[i], p.c[i]) = eos_of(&parts[p.part[i]].material, p.rho[i], p.e[i], p.failed[i]);
        }
        self.time = self.saved.time;
        self.step -= 1;
    }

    fn check_finite(&self) -> Result<()> {
        let p = &self.model.particles;
        let n = self.n_real;
        // first all at once: a finite value times zero is ±0, an infinite or NaN one NaN, so the sum of
        // these products is zero exactly when every value is finite; only then is it worth looking for the
        // culprit
        let (x, v, h) = (&p.x[..n], &p.v[..n], &p.h[..n]);
        let (rho, e, pressure) = (&p.rho[..n], &p.e[..n], &p.p[..n]);
        let mut probe = 0.0;
        for i in 0..n {
            let mut s = rho[i] * 0.0 + e[i] * 0.0 + h[i] * 0.0 + pressure[i] * 0.0;
            for a in 0..D {
                s += x[i][a] * 0.0 + v[i][a] * 0.0;
            }
            probe += s;
        }
        if probe == 0.0 {
            return Ok(());
        }
        for i in 0..n {
            let bad = if !p.x[i].iter().all(|c| c.is_finite()) {
                Some("position")
            } else if !p.v[i].iter().all(|c| c.is_finite()) {
                Some("velocity")
            } else if !p.rho[i].is_finite() {
                Some("density")
            } else if !p.e[i].is_finite() {
                Some("internal energy")
            } else if !p.h[i].is_finite() {
                Some("smoothing length")
            } else if !p.p[i].is_finite() {
                Some("pressure")
            } else {
                None
            };
            if let Some(field) = bad {
                return Err(CoreError::NonFinite {
                    field,
                    id: p.id[i],
                    step: self.step,
                    time: self.time,
                });
            }
        }
        Ok(())
    }

    /// Fails when every active particle whose h may vary sits at its lower bound HMIN·h₀: the body has been
    /// compressed (or its h law driven) past what the section allows everywhere, and h no longer follows it.
    fn check_h_collapse(&self) -> Result<()> {
        let p = &self.model.particles;
        let mut first = None;
        for i in 0..self.n_real {
            if !p.active[i] {
                continue;
            }
            let s = &self.model.parts[p.part[i]].section;
            if s.hmin >= s.hmax {
                continue;
            }
            if p.h[i] > s.hmin * p.h0[i] * (1.0 + 1e-12) {
                return Ok(());
            }
            first.get_or_insert((i, s.hmin));
        }
        match first {
            Some((i, hmin)) => Err(CoreError::SmoothingLengthCollapse {
                id: p.id[i],
                hmin,
                step: self.step,
                time: self.time,
            }),
            None => Ok(()),
        }
    }

    /// The CFL time step of the current state (a step's corrector finds it as it updates the particles,
    /// [`Corrected`]; this pass serves the first step).
    fn next_dt(&mut self) -> Result<f64> {
        let p = &self.model.particles;
        let limits = StepLimits::of(&self.model.control, &self.model.parts, self.viscous);
        let mut best = Corrected::default();
        // (cut to one length, so that one bounds check serves every array)
        let n = self.n_real;
        let (active, c, v, h) = (&p.active[..n], &p.c[..n], &p.v[..n], &p.h[..n]);
        let (rho, part, rates) = (&p.rho[..n], &p.part[..n], &self.rates[..n]);
        let corr = kept_corrections(&self.model.control, &self.corr, n);
        for i in 0..n {
            if active[i] {
                let state = (c[i], &v[i], h[i], rho[i]);
                best.offer(limits.dt(state, part[i], &rates[i], corr.get(i)), i);
            }
        }
        self.finish_dt(best)
    }

    /// The next time step from the smallest that a particle allows, `best` (before TSSFAC), and that
    /// particle: TSSFAC times it, or an error if it is below the floor.
    fn finish_dt(&mut self, best: Corrected) -> Result<f64> {
        let dt = self.model.control.tssfac * best.dt;
        self.dt_particle = self.model.particles.id.get(best.who).copied().unwrap_or(0);
        let c = &self.model.control;
        if !dt.is_finite() {
            // nothing limits the step (no active particle, no signal): cover the remaining time at once
            return Ok((c.end_time - self.time).max(f64::MIN_POSITIVE));
        }
        // besides the case's floor, no run may need more than 1e12 steps: a step below 1e-12 of the end
        // time means the run has collapsed (or a particle is absurdly fast) and would never finish
        let floor = c.dt_min.max(MIN_DT_FRACTION_OF_END_TIME * c.end_time);
        if dt < floor || dt <= 0.0 {
            return Err(CoreError::TimeStepTooSmall {
                dt,
                dt_min: floor,
                step: self.step,
                time: self.time,
                id: self.dt_particle,
            });
        }
        Ok(dt)
    }

    /// Rates at the current (predicted) state: EOS → ghosts → neighbours → interactions.
    fn evaluate(&mut self) {
        let t0 = Instant::now();
        let n = self.n_real;
        {
            let parts = &self.model.parts;
            let p = &mut self.model.particles;
            // (cut to one length, so that one bounds check serves every array)
            let (part, rho, e, failed) = (&p.part[..n], &p.rho[..n], &p.e[..n], &p.failed[..n]);
            let eos =
                |base: usize, len: usize, (pressure, sound_speed): (&mut [f64], &mut [f64])| {
                    // (the chunk's particles, cut to one length)
                    let (pressure, sound_speed) = (&mut pressure[..len], &mut sound_speed[..len]);
                    let (part, rho) = (&part[base..base + len], &rho[base..base + len]);
                    let (e, failed) = (&e[base..base + len], &failed[base..base + len]);
                    for k in 0..len {
                        let (pr, c) = eos_of(&parts[part[k]].material, rho[k], e[k], failed[k]);
                        pressure[k] = pr;
                        sound_speed[k] = c;
                    }
                };
            let out = (&mut p.p[..n], &mut p.c[..n]);
            for_chunks(0, n, task_len(self.serial, self.update_chunk), out, &eos);
        }
        let interacting =
            self.time >= self.model.control.start && self.time <= self.model.control.death;
        let t1;
        let stale = self.lists_stale();
        if self.lists_built && !stale {
            // the lists hold every pair within the support: the ghosts follow their parents
            self.refresh_ghosts();
            t1 = Instant::now();
            self.times.eos_ghosts += t1 - t0;
        } else if !self.lists_built && !self.list_x.is_empty() && !stale {
            // a resumed run: the saved run's lists, rebuilt from the positions they were built at
            let n = self.n_real;
            let p = &mut self.model.particles;
            p.truncate(n);
            std::mem::swap(&mut p.x, &mut self.list_x);
            std::mem::swap(&mut p.h, &mut self.list_h);
            let skin = self.list_skin;
            self.make_ghosts(skin);
            self.build_lists(skin, self.halves_pairs());
            let p = &mut self.model.particles;
            std::mem::swap(&mut p.x, &mut self.list_x);
            std::mem::swap(&mut p.h, &mut self.list_h);
            self.list_x.truncate(n);
            self.list_h.truncate(n);
            let ghosts = self.ghost_of.len();
            // the ghosts' own slots, refreshed below from their parents' current values
            p.x.resize(n + ghosts, Vector::<D>::zeros());
            p.h.resize(n + ghosts, 1.0);
            self.lists_built = true;
            self.refresh_ghosts();
            t1 = Instant::now();
            self.times.neighbours += t1 - t0;
        } else {
            let n = self.n_real;
            self.model.particles.truncate(n);
            let h_max = self.model.particles.h[..n]
                .iter()
                .cloned()
                .fold(0.0_f64, f64::max);
            let skin = self.skin_fraction * K::SUPPORT * h_max;
            self.make_ghosts(skin);
            let tg = Instant::now();
            self.times.eos_ghosts += tg - t0;
            self.build_lists(skin, self.halves_pairs());
            let p = &self.model.particles;
            self.list_x.clear();
            self.list_x.extend_from_slice(&p.x[..n]);
            self.list_h.clear();
            self.list_h.extend_from_slice(&p.h[..n]);
            self.list_skin = skin;
            self.lists_built = true;
            t1 = Instant::now();
            self.times.neighbours += t1 - tg;
        }
        // the exact lists of the current positions, from the Verlet lists; or none, where the pair loop
        // tests the Verlet lists' candidates itself
        self.narrowing = self.loop_narrows(interacting);
        if self.narrowing {
            self.fill_interacts();
            // (their memory, from the check for coincident particles or an evaluation that refined)
            self.cells.free_exact_lists();
        } else {
            self.refine_lists();
        }
        let t2 = Instant::now();
        self.times.neighbours += t2 - t1;
        let control = &self.model.control;
        if interacting && control.density == DensityUpdate::Summation {
            self.summation_density();
        }
        if interacting {
            self.fill_inverses();
            self.gradients();
        }
        let gravity = self.model.gravity_at(self.time);
        if interacting {
            self.pair_loop(PairLoop::Fastest);
        } else {
            for r in self.rates.iter_mut() {
                *r = Rate {
                    a: gravity,
                    ..Rate::default()
                };
            }
            for sr in self.stress_rates.iter_mut() {
                *sr = StressRate::default();
            }
            self.dalpha.fill_zero();
        }
        let p = &mut self.model.particles;
        if self.cells.is_half() && !interacting {
            // the half-pair loop did not run to count them
            let counts = &mut p.neighbours[..n];
            counts.fill(0);
            let mut buf = RowBuf::default();
            for i in 0..n {
                let exact = self.cells.exact();
                counts[i] += exact.count(i) as u32;
                let mut cursor = exact.start(i);
                while let Some(row) = exact.next_chunk(&mut cursor, &mut buf) {
                    for &j in row {
                        if (j as usize) < n {
                            counts[j as usize] += 1;
                        }
                    }
                }
            }
        }
        if self.cells.is_half() {
            // (the half-pair loops counted them; directed pairs, as the full lists count them)
            self.pairs = p.neighbours[..n].iter().map(|&c| c as usize).sum();
        } else {
            let exact = self.cells.exact();
            self.pairs = exact.pairs();
            for i in 0..n {
                p.neighbours[i] = exact.count(i) as u32;
            }
        }
        for i in 0..n {
            if !p.active[i] {
                self.rates[i] = Rate::default();
                if let Some(sr) = self.stress_rates.get_mut(i) {
                    *sr = StressRate::default();
                }
                if i < self.dalpha.len() {
                    self.dalpha.set(i, &Tensor::<D>::zeros());
                }
            }
        }
        self.times.interactions += t2.elapsed();
    }

    /// The gradient pass's rates of real particle `i` (zero for models that have none).
    fn stress_rate(&self, i: usize) -> StressRate<D> {
        self.stress_rates.get(i).copied().unwrap_or_default()
    }

    /// 1/h, its gradient scale and 1/ρ of every particle and ghost, for the pair loops.
    fn fill_inverses(&mut self) {
        let p = &self.model.particles;
        let inv = &mut self.inv;
        let total = p.len();
        for v in [&mut inv.h, &mut inv.grad, &mut inv.rho] {
            v.clear();
            room_for(v, total);
        }
        inv.h.extend(p.h.iter().map(|&h| 1.0 / h));
        inv.grad
            .extend(inv.h.iter().map(|&inv_h| K::gradient_scale(inv_h, D)));
        inv.rho.extend(p.rho.iter().map(|&rho| 1.0 / rho));
    }

    /// Sets the Verlet skin of the neighbour lists as a fraction of the largest support radius (default
    /// [`DEFAULT_SKIN_FRACTION`]; 0 rebuilds the lists at every evaluation). The lists then hold every pair
    /// within the support plus the skin and are rebuilt once the particles have moved (or their smoothing
    /// lengths grown) by more than the skin allows; at every evaluation they are narrowed to the pairs within
    /// the support (refined to exact lists, or tested pair by pair in the plain-fluid half loop), so the
    /// results are those of lists rebuilt at every step up to round-off (the summation order differs).
    pub fn set_neighbour_skin(&mut self, fraction: f64) {
        self.skin_fraction = if fraction.is_finite() {
            fraction.max(0.0)
        } else {
            0.0
        };
        self.invalidate_lists();
    }

    /// The lists must be rebuilt at the next evaluation (particles renumbered, deactivated or restored).
    fn invalidate_lists(&mut self) {
        self.lists_built = false;
        self.list_x.clear();
        self.list_h.clear();
        self.slabs.clear();
    }

    /// Whether the pair loops evaluate each pair of real particles once (Newton's third law, pair by
    /// pair): with the density from the continuity equation (the summation reads full lists).
    fn halves_pairs(&self) -> bool {
        self.model.control.density != DensityUpdate::Summation
    }

    /// Whether the model takes the scalar pair loop ([`Self::interactions_plain_fluid`]).
    fn scalar_pair_loop(&self) -> bool {
        !(self.solid
            || self.viscous
            || self.model.control.iform.is_renormalised()
            || self.artificial)
    }

    /// Whether the pair loop of an evaluation (`interacting` or not) tests the Verlet lists' candidates
    /// itself rather than reading refined exact lists: the plain-fluid half loop, the only pass that reads
    /// lists in its models, with lists that have a skin. It reads the candidates once, which a refinement
    /// would read and copy first, and needs no exact lists.
    fn loop_narrows(&self, interacting: bool) -> bool {
        interacting
            && self.narrow_in_loop
            && self.cells.is_half()
            && self.scalar_pair_loop()
            && self.cells.candidates().is_some()
    }

    /// Which particles and ghosts take part in the pairs: every real, and the ghosts in range.
    fn fill_interacts(&mut self) {
        let n = self.n_real;
        self.interacts.clear();
        room_for(&mut self.interacts, n + self.ghost_live.len());
        self.interacts.resize(n, true);
        self.interacts.extend_from_slice(&self.ghost_live);
    }

    /// Refines the Verlet lists to the exact lists of the current positions (half lists if they are).
    fn refine_lists(&mut self) {
        self.fill_interacts();
        let p = &self.model.particles;
        self.cells.refine(&p.x, &p.h, K::SUPPORT, &self.interacts);
    }

    /// The largest displacement of an active real particle since the lists were built, and the largest
    /// growth of a smoothing length.
    fn list_drift(&self) -> (f64, f64) {
        let p = &self.model.particles;
        let mut d2: f64 = 0.0;
        let mut dh: f64 = 0.0;
        let n = self.n_real.min(self.list_x.len()).min(self.list_h.len());
        let (x, h, active) = (&p.x[..n], &p.h[..n], &p.active[..n]);
        let (list_x, list_h) = (&self.list_x[..n], &self.list_h[..n]);
        for i in 0..n {
            if active[i] {
                d2 = larger(d2, (x[i] - list_x[i]).norm_squared());
                dh = larger(dh, h[i] - list_h[i]);
            }
        }
        (d2.sqrt(), dh)
    }

    /// Whether the lists may miss a pair now: a pair within the support now was within the support plus the
    /// skin when the lists were built as long as 2 · (largest displacement) + SUPPORT · (largest growth of h)
    /// stays below the skin.
    fn lists_stale(&self) -> bool {
        self.skin_used_up(0.0)
    }

    /// Whether 2 · (largest displacement + `lookahead`) + SUPPORT · (largest growth of h) reaches the skin (or
    /// there are no lists to reuse).
    fn skin_used_up(&self, lookahead: f64) -> bool {
        if self.list_x.len() != self.n_real || self.list_skin <= 0.0 {
            return true;
        }
        let (d, dh) = self.list_drift();
        2.0 * (d + lookahead) + K::SUPPORT * dh >= self.list_skin
    }

    /// Whether the lists will (probably) be rebuilt in the coming step: stale already, or within twice the
    /// coming step's largest displacement of it. Sorting by cell waits for this, since it discards the lists.
    fn rebuild_due_soon(&self) -> bool {
        let p = &self.model.particles;
        let v_max = (0..self.n_real)
            .filter(|&i| p.active[i])
            .map(|i| p.v[i].norm())
            .fold(0.0_f64, f64::max);
        // (stale already implies this: the lookahead only adds)
        self.skin_used_up(2.0 * v_max * self.dt)
    }

    /// How many times the neighbour lists have been built (the lists are reused between builds).
    pub fn neighbour_builds(&self) -> u64 {
        self.list_builds
    }

    /// Builds the neighbour lists of the real particles among all particles and ghosts, with `skin`; half
    /// lists (each pair of reals once) with their slabs if `half`.
    fn build_lists(&mut self, skin: f64, half: bool) {
        self.list_builds += 1;
        let n = self.n_real;
        let control = &self.model.control;
        let p = &self.model.particles;
        let parts_interact = control.parts_interact;
        let active = &p.active;
        let part = &p.part;
        self.cells.set_skin(skin);
        self.cells.set_half(half);
        // the filter costs a call per pair: skip it when it would keep every pair
        let one_part = part
            .first()
            .is_none_or(|&first| part.iter().all(|&q| q == first));
        if active.iter().all(|&a| a) && (parts_interact || one_part) {
            self.cells.build_all(&p.x, &p.h, K::SUPPORT, n);
        } else {
            self.cells.build(&p.x, &p.h, K::SUPPORT, n, |i, j| {
                active[i] && active[j] && (parts_interact || part[i] == part[j])
            });
        }
        if self.cells.is_half() {
            self.cells.built_lists().slabs(n, SLAB_MIN, &mut self.slabs);
        } else {
            self.slabs.clear();
        }
    }

    /// Moves every ghost to the image of its parent's current state (lists reused), and marks the ghosts
    /// whose parents are out of the plane's range (made for the skin) as not interacting.
    fn refresh_ghosts(&mut self) {
        let n = self.n_real;
        let p = &mut self.model.particles;
        for g in 0..self.ghost_parent.len() {
            let k = self.ghost_parent[g];
            let plane = &self.model.planes[self.ghost_plane[g]];
            let d = plane.distance(&p.x[k]);
            let x = plane.reflect_point(&p.x[k]);
            let v = plane.reflect_vector(&p.v[k]);
            // (no reflection of a stress the particles do not carry: set_image keeps none)
            let s = if p.s.is_empty() {
                Tensor::<D>::zeros()
            } else {
                plane.reflect_tensor(&p.s.get(k))
            };
            p.set_image(n + g, k, x, v, s);
            self.ghost_live[g] = p.active[k]
                && d >= 0.0
                && d < K::SUPPORT * p.h[k]
                && (k < n || self.ghost_live[k - n]);
        }
    }

    /// Mirrors every particle within the support (plus `margin`) of each plane (ghosts of ghosts at
    /// corners).
    fn make_ghosts(&mut self, margin: f64) {
        let before = [
            self.ghost_of.capacity(),
            self.ghost_reflection.capacity(),
            self.ghost_wall.capacity(),
            self.ghost_parent.capacity(),
            self.ghost_plane.capacity(),
            self.ghost_live.capacity(),
        ];
        self.ghost_of.clear();
        self.ghost_reflection.clear();
        self.ghost_wall.clear();
        self.ghost_parent.clear();
        self.ghost_plane.clear();
        self.ghost_live.clear();
        let n = self.n_real;
        let p = &mut self.model.particles;
        for (plane_index, plane) in self.model.planes.iter().enumerate() {
            let m = p.len();
            for k in 0..m {
                if !p.active[k] {
                    continue;
                }
                let d = plane.distance(&p.x[k]);
                // with a margin, also the particles just behind the plane (one may come back in front before
                // the lists are rebuilt); a ghost interacts only while its parent is in front and in range
                if d >= -margin && d < K::SUPPORT * p.h[k] + margin {
                    self.ghost_parent.push(k);
                    self.ghost_plane.push(plane_index);
                    self.ghost_live.push(
                        d >= 0.0 && d < K::SUPPORT * p.h[k] && (k < n || self.ghost_live[k - n]),
                    );
                    let src = if k < n { k } else { self.ghost_of[k - n] };
                    let parent = if k < n {
                        Tensor::<D>::identity()
                    } else {
                        self.ghost_reflection[k - n]
                    };
                    let r = Tensor::<D>::identity() - plane.normal * plane.normal.transpose() * 2.0;
                    self.ghost_reflection.push(r * parent);
                    let x = plane.reflect_point(&p.x[k]);
                    let v = plane.reflect_vector(&p.v[k]);
                    let s = plane.reflect_tensor(&p.deviatoric_stress(k));
                    p.push_image(k, x, v, s);
                    self.ghost_of.push(src);
                    let wall = if plane.wall {
                        Some(plane.normal)
                    } else if k >= n {
                        self.ghost_wall[k - n].map(|w| plane.reflect_vector(&w))
                    } else {
                        None
                    };
                    self.ghost_wall.push(wall);
                }
            }
        }
        // room for the builds that make more ghosts (one more layer of a lattice within the support of a
        // plane, as a bar upsets on a wall, or a body spreading along it)
        keep_room(&mut self.ghost_of, before[0]);
        keep_room(&mut self.ghost_reflection, before[1]);
        keep_room(&mut self.ghost_wall, before[2]);
        keep_room(&mut self.ghost_parent, before[3]);
        keep_room(&mut self.ghost_plane, before[4]);
        keep_room(&mut self.ghost_live, before[5]);
    }

    /// The gradient pass, run when the model needs it (renormalised form, solids, `*MAT_NULL` MU, artificial
    /// stress). Per real particle i:
    /// - the renormalisation Cᵢ = Mᵢ⁻ᵀ, Mᵢ = Σⱼ (mⱼ/ρⱼ) (xⱼ − xᵢ) ⊗ ∇ᵢWᵢⱼ (IFORM 1/3/6; the plain gradient,
    ///   counted as a fallback, where det Mᵢ < [`crate::formulation::RENORMALISATION_MIN_DET`]);
    /// - the velocity gradient Lᵢ = Σⱼ (mⱼ/ρⱼ) (vⱼ − vᵢ) ⊗ Cᵢ∇ᵢWᵢⱼ, D = sym L, Ω = skew L;
    /// - solids: the stress rates Ṡ = 2G dev D + Ω S − S Ω and α̇ = Ω α − α Ω, and the effective strain rate;
    /// - `*MAT_NULL` MU: the viscous stress S = 2μ dev D (plane strain in 2-D);
    /// - the artificial stress Rᵢ of Monaghan (2000) from σᵢ = −pᵢ I + Sᵢ.
    ///
    /// Ghosts take R C Rᵀ, R S Rᵀ and R Rᵢ Rᵀ of their source (R the reflection that made them).
    fn gradients(&mut self) {
        let n = self.n_real;
        let form = self.model.control.iform;
        let renorm = form.is_renormalised();
        if !(renorm || self.solid || self.viscous || self.artificial) {
            return;
        }
        let symmetric = form.base() == Iform::Symmetric;
        let half = self.cells.is_half();
        // the half lists' pass below sums M into `corr` and L₀ into the stress rates, and the averaged
        // pressure's sums into the rates when the model needs them (one sweep over the pairs for both)
        let accumulate = half && (renorm || self.viscous);
        let fused = accumulate && self.artificial;
        if self.artificial && !fused {
            self.smoothed_pressure();
        }
        let list = self.cells.exact();
        let p = &self.model.particles;
        let parts = &self.model.parts;
        let inv = &self.inv;
        let (inv_h, inv_rho) = (&inv.h, &inv.rho);
        let total = p.len();
        self.corr.clear();
        if renorm || accumulate {
            room_for(&mut self.corr, total);
            self.corr.resize(total, Tensor::<D>::identity());
        }
        self.art.clear();
        if self.artificial {
            self.art.room_for(total);
            self.art.resize(total);
        }
        // 1/h of the kernel gradient of pair i, j as i sees it
        let inv_h_of = |i: usize, j: usize| {
            if symmetric {
                1.0 / (0.5 * (p.h[i] + p.h[j]))
            } else {
                inv_h[i]
            }
        };
        // M = Σ V (xⱼ − xᵢ) ⊗ ∇W and the plain velocity gradient L₀ = Σ V (vⱼ − vᵢ) ⊗ ∇W of viscous fluids
        // (their forces need it now) and of solids with the renormalised forms (along with M); the
        // renormalised gradient is L = L₀ Cᵀ. With the plain forms the pair loop sums the solids' L₀ itself:
        // their forces need only the stress they have.
        let needs_l_of = |i: usize| {
            let material = &parts[p.part[i]].material;
            if material.is_solid() {
                renorm
            } else {
                material.viscosity() > 0.0
            }
        };
        let sums = |i: usize| -> (Tensor<D>, Tensor<D>) {
            let mut m = Tensor::<D>::zeros();
            let mut l0 = Tensor::<D>::zeros();
            let needs_l = needs_l_of(i);
            if renorm || needs_l {
                let xi = p.x[i];
                let mut buf = RowBuf::default();
                let mut cursor = list.start(i);
                while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                    for &j in row {
                        let j = j as usize;
                        let xij = xi - p.x[j];
                        let (r, inv_r) = distance(xij.norm_squared());
                        let grad = xij * K::dw_dr_over_r(r, inv_r, inv_h_of(i, j), D);
                        let gt = grad.transpose() * (p.mass[j] * inv_rho[j]);
                        if renorm {
                            m += (p.x[j] - xi) * gt;
                        }
                        if needs_l {
                            l0 += (p.v[j] - p.v[i]) * gt;
                        }
                    }
                }
            }
            (m, l0)
        };
        if accumulate {
            // half lists: each pair once, added to both, M into `corr` and L₀ into the stress rates' `ds`
            // until the per-particle pass below turns them into Cᵢ and the rates (j sees xⱼᵢ = −xᵢⱼ,
            // vⱼᵢ = −vᵢⱼ and its own gradient, ∇ⱼW = −xᵢⱼ W′(r, hⱼ)/r)
            // (both sums for every pair: a branch per sum in this loop costs more than the sum)
            let n_sums = |i: usize| renorm || needs_l_of(i);
            let slab =
                |s: usize,
                 base: usize,
                 (out_m, out_l, out_p): SlabOut<Tensor<D>, StressRate<D>, Rate<D>>| {
                    let a = FluidArrays::of(p, inv);
                    let mut buf = RowBuf::default();
                    let mut dist = RowDistances::default();
                    for i in self.slabs[s]..self.slabs[s + 1] {
                        let (xi, vi) = (a.x[i], a.v[i]);
                        // i's 1/h and gradient scale (the pair's mean h instead for the symmetric form)
                        let (inv_hi, gi) = (a.inv_h[i], a.g[i]);
                        let vol_i = a.mass[i] * a.inv_rho[i];
                        let (mut m, mut l0) = (Tensor::<D>::zeros(), Tensor::<D>::zeros());
                        let (mut p_sum, mut w_sum) = (0.0, 0.0);
                        let mut cursor = list.start(i);
                        while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                            let (_, rs, inv_rs) = dist.fill(row, a.x, &xi);
                            for (&j, (&r, &inv_r)) in row.iter().zip(rs.iter().zip(inv_rs)) {
                                let j = j as usize;
                                if fused {
                                    // the averaged pressure's sums, as [`Self::smoothed_pressure`] takes
                                    // them (the same numbers, to the bit)
                                    let w = K::w_of_inv_h(r, 2.0 / (a.h[i] + a.h[j]), D);
                                    let own = (&mut p_sum, &mut w_sum);
                                    let theirs = (n, base, &mut *out_p);
                                    Self::pressure_pair(&a, (i, j), (vol_i, w), own, theirs);
                                }
                                let xij = xi - a.x[j];
                                let vij = vi - a.v[j];
                                let fi = if symmetric {
                                    K::dw_dr_over_r(r, inv_r, 1.0 / (0.5 * (a.h[i] + a.h[j])), D)
                                } else {
                                    K::dw_dr_over_r_scaled(r, inv_r, inv_hi, gi)
                                };
                                let gt = (xij * fi).transpose() * (a.mass[j] * a.inv_rho[j]);
                                m -= xij * gt;
                                l0 -= vij * gt;
                                if j < n && n_sums(j) {
                                    let fj = if symmetric {
                                        fi
                                    } else {
                                        K::dw_dr_over_r_scaled(r, inv_r, a.inv_h[j], a.g[j])
                                    };
                                    let gt_j = (xij * fj).transpose() * vol_i;
                                    out_m[j - base] -= xij * gt_j;
                                    out_l[j - base].ds -= vij * gt_j;
                                }
                            }
                        }
                        out_m[i - base] += m;
                        out_l[i - base].ds += l0;
                        if fused {
                            out_p[i - base].drho += p_sum;
                            out_p[i - base].de += w_sum;
                        }
                    }
                };
            self.corr[..n].fill(Tensor::<D>::zeros());
            for r in self.stress_rates[..n].iter_mut() {
                r.ds = Tensor::<D>::zeros();
            }
            if fused {
                Self::begin_pressure_sums(p, inv, &mut self.rates[..n]);
            }
            slab_waves(
                &self.slabs,
                n,
                self.serial,
                (&mut self.corr, &mut self.stress_rates, &mut self.rates),
                &slab,
            );
            if fused {
                Self::end_pressure_sums(&mut self.rates[..n]);
            }
        }
        let rates = &self.rates;
        // particle i's Cᵢ, Rᵢ, stress rates (the viscous stress for `*MAT_NULL` MU, moved to the particles
        // below; L₀ of solids with the renormalised forms; zero otherwise: the solids' rates come after the
        // pair loop) and whether its renormalisation fell back, from its sums
        let eval = |i: usize,
                    (m, l0): (Tensor<D>, Tensor<D>)|
         -> (Tensor<D>, Tensor<D>, StressRate<D>, bool) {
            let part = &parts[p.part[i]];
            let material = &part.material;
            let mu = material.viscosity();
            let needs_l = needs_l_of(i);
            let mut corr = Tensor::<D>::identity();
            let mut fallback = false;
            if renorm {
                match crate::formulation::renormalisation(&m) {
                    Some(c) => corr = c,
                    None => fallback = true,
                }
            }
            let mut s_out = Tensor::<D>::zeros();
            if needs_l && material.is_solid() {
                // L₀, for the stress rates after the pair loop
                s_out = l0;
            } else if needs_l {
                let l = if renorm { l0 * corr.transpose() } else { l0 };
                let d = (l + l.transpose()) * 0.5;
                s_out = crate::solid::deviator(&d) * (2.0 * mu);
            }
            let eps = part.section.artificial_stress;
            let art = if eps > 0.0 {
                // with the neighbourhood's pressure: see [`Self::smoothed_pressure`]
                let sigma =
                    p.deviatoric_stress(i) - Tensor::<D>::identity() * Self::p_bar(rates, i);
                crate::solid::artificial_stress(&sigma, p.rho[i], eps)
            } else {
                Tensor::<D>::zeros()
            };
            (
                corr,
                art,
                StressRate {
                    ds: s_out,
                    ..StressRate::default()
                },
                fallback,
            )
        };
        // written in place, into the outputs the model has (the half lists' sums are read from them first)
        let write = |i: usize,
                     c: Option<&mut Tensor<D>>,
                     a: Option<&mut [f64]>,
                     r: Option<&mut StressRate<D>>| {
            let summed = match (accumulate, c.as_deref(), r.as_deref()) {
                (true, Some(&m), Some(r)) => (m, r.ds),
                _ => sums(i),
            };
            let (corr, art, rate, fallback) = eval(i, summed);
            if let Some(c) = c {
                *c = corr;
            }
            if let Some(a) = a {
                crate::packed::pack(&art, a);
            }
            if let Some(r) = r {
                *r = rate;
            }
            fallback as usize
        };
        let rates_len = self.stress_rates.len().min(n);
        let corr_len = self.corr.len().min(n);
        self.fallbacks = for_each_slot(
            0,
            n,
            task_len(self.serial, 512),
            (
                &mut self.corr[..corr_len],
                self.art.first_mut(n),
                &mut self.stress_rates[..rates_len],
            ),
            &write,
        );
        let p = &mut self.model.particles;
        if self.viscous {
            for (i, rate) in self.stress_rates[..n].iter_mut().enumerate() {
                let material = &parts[p.part[i]].material;
                if !material.is_solid() && material.viscosity() > 0.0 {
                    p.s.set(i, &std::mem::replace(&mut rate.ds, Tensor::<D>::zeros()));
                }
            }
        }
        for (g, &src) in self.ghost_of.iter().enumerate() {
            let r = self.ghost_reflection[g];
            let k = n + g;
            if !self.corr.is_empty() {
                self.corr[k] = r * self.corr[src] * r.transpose();
            }
            if !self.art.is_empty() {
                self.art.set(k, &(r * self.art.get(src) * r.transpose()));
            }
            if parts[p.part[src]].material.viscosity() > 0.0 {
                p.s.set(k, &(r * p.s.get(src) * r.transpose()));
            }
        }
        self.art_on.clear();
        if self.artificial {
            room_for(&mut self.art_on, total);
            self.art_on.extend(self.art.nonzero());
        }
    }

    /// The pressure the artificial stress of particle i is computed with: the Shepard average over i and its
    /// neighbours (ghosts included), p̄ᵢ = Σⱼ Vⱼ pⱼ Wᵢⱼ / Σⱼ Vⱼ Wᵢⱼ, with W at the pair's mean smoothing
    /// length (so that a pair weighs the same both ways), kept until the pair loop in the rates (see
    /// [`Self::p_bar`]).
    ///
    /// Monaghan's Rᵢ acts on the tensile principal stresses of σᵢ = −pᵢ I + Sᵢ. In a dense solid under
    /// impact the particle pressures scatter about their mean (a 1 % scatter of the density is 1.4 GPa in
    /// copper), so with pᵢ itself Rᵢ switches on and off from particle to particle in material that is in
    /// compression, and the time-varying repulsion pumps energy into the lattice: the copper Taylor bar's
    /// plastic work came out at 166 % of its kinetic energy. The averaged pressure keeps the remedy for
    /// tension on the scale of the kernel, which is what the tensile instability is, and leaves the
    /// particle-scale scatter alone (`validation/taylor_bar.md`).
    fn smoothed_pressure(&mut self) {
        let n = self.n_real;
        let p = &self.model.particles;
        let (inv, list) = (&self.inv, self.cells.exact());
        let inv_rho = &inv.rho;
        // the sums in the rates' `drho` (Σⱼ Vⱼ pⱼ Wᵢⱼ) and `de` (Σⱼ Vⱼ Wᵢⱼ), which hold nothing until the pair
        // loop writes them: see [`Self::p_bar`]
        let mut sums = std::mem::take(&mut self.rates);
        Self::begin_pressure_sums(p, inv, &mut sums[..n]);
        // W of each pair at the mean smoothing length, from r and 1/h̄ (the row's, see
        // [`RowDistances::fill_mean_h`]: no division in the pair's own chain)
        if self.cells.is_half() {
            // each pair once, added to both (a ghost's sums are not needed)
            let slab = |s: usize, base: usize, (sums, _, _): SlabOut<Rate<D>, (), ()>| {
                // (cut to one length: one bounds check on j for every array)
                let q = FluidArrays::of(p, inv);
                let mut buf = RowBuf::default();
                let mut dist = RowDistances::default();
                for i in self.slabs[s]..self.slabs[s + 1] {
                    let vol_i = q.mass[i] * q.inv_rho[i];
                    let (mut a, mut b) = (0.0, 0.0);
                    let mut cursor = list.start(i);
                    while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                        let (rs, inv_hs) = dist.fill_mean_h(row, (q.x, q.h), (&q.x[i], q.h[i]));
                        for (&j, (&r, &inv_h)) in row.iter().zip(rs.iter().zip(inv_hs)) {
                            let j = j as usize;
                            let w = K::w_of_inv_h(r, inv_h, D);
                            let theirs = (n, base, &mut *sums);
                            Self::pressure_pair(&q, (i, j), (vol_i, w), (&mut a, &mut b), theirs);
                        }
                    }
                    sums[i - base].drho += a;
                    sums[i - base].de += b;
                }
            };
            let (mut none_b, mut none_c) = (vec![(); n], vec![(); n]);
            slab_waves(
                &self.slabs,
                n,
                self.serial,
                (&mut sums, &mut none_b, &mut none_c),
                &slab,
            );
        } else {
            sums[..n]
                .par_iter_mut()
                .with_min_len(task_len(self.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |(buf, dist), (i, r)| {
                    let mut cursor = list.start(i);
                    while let Some(row) = list.next_chunk(&mut cursor, buf) {
                        let dist: &mut RowDistances = dist;
                        let (rs, inv_hs) = dist.fill_mean_h(row, (&p.x, &p.h), (&p.x[i], p.h[i]));
                        for (&j, (&rij, &inv_h)) in row.iter().zip(rs.iter().zip(inv_hs)) {
                            let j = j as usize;
                            let vw = p.mass[j] * inv_rho[j] * K::w_of_inv_h(rij, inv_h, D);
                            r.drho += vw * p.p[j];
                            r.de += vw;
                        }
                    }
                });
        }
        Self::end_pressure_sums(&mut sums[..n]);
        self.rates = sums;
    }

    /// Pair i, j's terms of the averaged pressure's sums over half lists, from i's volume `vol_i` and the
    /// pair's W: Vⱼ pⱼ W and Vⱼ W into i's running sums `own`, and, when j is real (below `n`), Vᵢ pᵢ W and
    /// Vᵢ W into j's `drho` and `de` in `sums`, which start at particle `base`. Both passes that take the
    /// sums (their own sweep, or the gradient pass's) add them here, so they give the same numbers.
    #[inline(always)]
    fn pressure_pair(
        q: &FluidArrays<D>,
        (i, j): (usize, usize),
        (vol_i, w): (f64, f64),
        (p_sum, w_sum): (&mut f64, &mut f64),
        (n, base, sums): (usize, usize, &mut [Rate<D>]),
    ) {
        let vw = q.mass[j] * q.inv_rho[j] * w;
        *p_sum += vw * q.p[j];
        *w_sum += vw;
        if j < n {
            let sj = &mut sums[j - base];
            sj.drho += vol_i * w * q.p[i];
            sj.de += vol_i * w;
        }
    }

    /// The averaged pressure's sums of [`Self::smoothed_pressure`] started with each particle's own weight:
    /// `drho` = Vᵢ pᵢ W(0, hᵢ) and `de` = Vᵢ W(0, hᵢ) for the real particles `sums` holds.
    fn begin_pressure_sums(p: &crate::Particles<D>, inv: &Inverses, sums: &mut [Rate<D>]) {
        for (i, r) in sums.iter_mut().enumerate() {
            let own = p.mass[i] * inv.rho[i] * K::w(0.0, p.h[i], D);
            r.drho = own * p.p[i];
            r.de = own;
        }
    }

    /// p̄ᵢ = Σⱼ Vⱼ pⱼ Wᵢⱼ / Σⱼ Vⱼ Wᵢⱼ from the finished sums, into `drho` (the weight includes i's own, which
    /// is positive).
    fn end_pressure_sums(sums: &mut [Rate<D>]) {
        for r in sums.iter_mut() {
            r.drho /= r.de;
        }
    }

    /// p̄ᵢ of [`Self::smoothed_pressure`], between it and the pair loop (which overwrites the rates it is
    /// kept in).
    #[inline]
    fn p_bar(rates: &[Rate<D>], i: usize) -> f64 {
        rates[i].drho
    }

    /// ρᵢ = Σⱼ mⱼ W(|xᵢ − xⱼ|, hᵢ) including i itself; then the EOS again, and the ghosts copy their sources.
    fn summation_density(&mut self) {
        let n = self.n_real;
        let list = self.cells.exact();
        let p = &self.model.particles;
        let mut rho = std::mem::take(&mut self.summed);
        rho.clear();
        rho.resize(n, 0.0);
        rho.par_iter_mut()
            .with_min_len(task_len(self.serial, 256))
            .enumerate()
            .for_each_init(Default::default, |(buf, dist), (i, out)| {
                let dist: &mut RowDistances = dist;
                let mut s = p.mass[i] * K::w(0.0, p.h[i], D);
                // (W from 1/hᵢ: no division per pair)
                let inv_h = 1.0 / p.h[i];
                let mut cursor = list.start(i);
                while let Some(row) = list.next_chunk(&mut cursor, buf) {
                    let (_, rs, _) = dist.fill(row, &p.x, &p.x[i]);
                    for (&j, &r) in row.iter().zip(rs) {
                        s += p.mass[j as usize] * K::w_of_inv_h(r, inv_h, D);
                    }
                }
                *out = s;
            });
        let parts = &self.model.parts;
        let p = &mut self.model.particles;
        for i in 0..n {
            p.rho[i] = rho[i];
            let (pr, c) = eos_of(&parts[p.part[i]].material, p.rho[i], p.e[i], p.failed[i]);
            p.p[i] = pr;
            p.c[i] = c;
        }
        for (g, &src) in self.ghost_of.iter().enumerate() {
            p.rho[n + g] = p.rho[src];
            p.p[n + g] = p.p[src];
            p.c[n + g] = p.c[src];
        }
        self.summed = rho;
    }

    /// Runs the pair loop: the fastest one that is exact for the model, or the general one.
    fn pair_loop(&mut self, choice: PairLoop) {
        let plain = !(self.solid || self.viscous);
        let scalar = self.scalar_pair_loop();
        let half = self.cells.is_half();
        debug_assert!(
            !half || choice == PairLoop::Fastest,
            "the reference loop reads full lists"
        );
        match choice {
            PairLoop::Fastest if half && scalar => self.interactions_plain_fluid_half(),
            PairLoop::Fastest if half && plain => self.interactions_half::<false>(),
            PairLoop::Fastest if half => self.interactions_half::<true>(),
            PairLoop::Fastest if scalar => self.interactions_plain_fluid(),
            PairLoop::Fastest if plain => self.interactions::<false>(),
            _ if plain => {
                // the reference loop reads every particle's S, which an inviscid model does not carry: zero
                // for the loop's length
                let total = self.model.particles.len();
                self.model.particles.s.resize(total);
                self.interactions::<true>();
                self.model.particles.s = SymTensors::new();
            }
            _ => self.interactions::<true>(),
        }
        if self.solid {
            self.finish_stress_rates();
        }
    }

    /// Whether the general pair loops sum the solids' plain velocity gradients (with the plain forms; the
    /// renormalised ones sum them with M in the gradient pass).
    fn pair_loop_sums_l(&self) -> bool {
        self.solid && !self.model.control.iform.is_renormalised()
    }

    /// The stress rates of solid particles from the plain velocity gradients L₀ left in `ds` (by the pair
    /// loop, or by the gradient pass for the renormalised forms):
    /// L = L₀ Cᵀ (renormalised forms), D = ½ (L + Lᵀ), Ω = ½ (L − Lᵀ), Ṡ = 2G dev D + (Ω S − S Ω), α̇ its
    /// Jaumann part, the effective strain rate; the other particles' slots go back to zero.
    fn finish_stress_rates(&mut self) {
        let n = self.n_real;
        let renorm = self.model.control.iform.is_renormalised();
        let (p, parts, corr) = (&self.model.particles, &self.model.parts, &self.corr);
        // particle i's Ṡ and ε̄̇ into `rate`, and α̇ into `dalpha` where the model keeps it
        let finish = |i: usize, rate: &mut StressRate<D>, dalpha: Option<&mut [f64]>| {
            let material = &parts[p.part[i]].material;
            let l0 = rate.ds;
            *rate = StressRate::default();
            let mut da = Tensor::<D>::zeros();
            if material.is_solid() {
                let l = if renorm { l0 * corr[i].transpose() } else { l0 };
                let d = (l + l.transpose()) * 0.5;
                let w = (l - l.transpose()) * 0.5;
                rate.eps_rate = crate::solid::effective_strain_rate(&d);
                if !p.failed[i] {
                    rate.ds = crate::solid::deviator(&d) * (2.0 * material.shear_modulus())
                        + crate::solid::jaumann(&p.s.get(i), &w);
                    if dalpha.is_some() {
                        da = crate::solid::jaumann(&p.alpha.get(i), &w);
                    }
                }
            }
            if let Some(out) = dalpha {
                crate::packed::pack(&da, out);
            }
        };
        if self.kinematic {
            self.stress_rates[..n]
                .par_iter_mut()
                .zip(
                    self.dalpha.as_mut_slice()[..n * SymTensors::<D>::STRIDE]
                        .par_chunks_mut(SymTensors::<D>::STRIDE),
                )
                .with_min_len(task_len(self.serial, 256))
                .enumerate()
                .for_each(|(i, (rate, da))| finish(i, rate, Some(da)));
        } else {
            self.stress_rates[..n]
                .par_iter_mut()
                .with_min_len(task_len(self.serial, 256))
                .enumerate()
                .for_each(|(i, rate)| finish(i, rate, None));
        }
    }

    /// The pair loop of [`Self::interactions`] for the commonest model: stress −p I only, the plain kernel
    /// gradient (IFORM 0, 2, 5) and no artificial stress. Every pair vector is then xᵢⱼ times a scalar
    /// (∇ᵢWᵢⱼ = xᵢⱼ Fᵢ with Fᵢ = W′(r, hᵢ)/r), so the loop works on scalars and multiplies by xᵢⱼ once per
    /// sum: the same terms as the general loop, equal to round-off.
    fn interactions_plain_fluid(&mut self) {
        // the evaluation's inverses (filled before the gradient pass)
        let (particles, inv) = (&self.model.particles, &self.inv);
        let list = self.cells.exact();
        let form = self.model.control.iform.base();
        let visc = self.model.control.viscosity;
        let gravity = self.model.gravity_at(self.time);
        let n = self.n_real;
        let walls = self.walls;
        let ghost_wall = &self.ghost_wall;
        self.rates[..n]
            .par_iter_mut()
            .with_min_len(task_len(self.serial, 256))
            .enumerate()
            .for_each_init(RowBuf::default, |buf, (i, out)| {
                let p = FluidArrays::of(particles, inv);
                let me = FluidSide::of(&p, i);
                let (rhoi, ci) = (p.rho[i], p.c[i]);
                // a = Σ xᵢⱼ × (the pair's pressure and viscous scalar)
                let mut a = Vector::<D>::zeros();
                let mut drho = 0.0;
                let mut de = 0.0;
                let mut div_v = 0.0;
                let mut mu_max: f64 = 0.0;
                let mut cursor = list.start(i);
                while let Some(row) = list.next_chunk(&mut cursor, buf) {
                    for &j in row {
                        let j = j as usize;
                        let r2 = (me.x - p.x[j]).norm_squared();
                        let (r, inv_r) = distance(r2);
                        let t = fluid_pair::<K, D>(form, &me, &p, j, (r2, r, inv_r));
                        let s = t.qi * t.fi + t.qj * t.fj;
                        let pulls_to_wall = walls
                            && j >= n
                            && ghost_wall[j - n].is_some_and(|w| s * t.xij.dot(&w) < 0.0);
                        let mut scale = 0.0;
                        if !pulls_to_wall {
                            scale = s * t.mj;
                            de -= t.mj * t.qi * t.fi * t.vr;
                        }
                        let vg = t.fi * t.vr;
                        drho += match form {
                            Iform::Fluid => rhoi * t.mj * t.inv_rhoj * vg,
                            _ => t.mj * vg,
                        };
                        div_v -= t.mj * t.inv_rhoj * vg;
                        if t.vr < 0.0 {
                            let (pi, mu) = visc.pi(
                                t.vr,
                                t.r2,
                                t.h_bar,
                                0.5 * (ci + p.c[j]),
                                0.5 * (rhoi + p.rho[j]),
                            );
                            let f_bar = 0.5 * (t.fi + t.fj);
                            scale -= f_bar * t.mj * pi;
                            de += 0.5 * t.mj * pi * f_bar * t.vr;
                            mu_max = larger(mu_max, mu.abs());
                        }
                        a += t.xij * scale;
                    }
                }
                out.a = a + gravity;
                out.drho = drho;
                out.de = de;
                out.div_v = div_v;
                out.mu_max = mu_max;
            });
    }

    /// [`Self::interactions_plain_fluid`] with each pair of real particles evaluated once, from its lower
    /// index, and added to both (the pair terms of j are those of i with the two swapped; ghosts stay
    /// one-sided), slab by slab as [`slab_waves`] runs them.
    fn interactions_plain_fluid_half(&mut self) {
        let n = self.n_real;
        self.start_half_pass();
        let mut counts = std::mem::take(&mut self.model.particles.neighbours);
        let p = &self.model.particles;
        // the Verlet lists, narrowed pair by pair (also where exact lists were refined for other passes:
        // the same pairs in the same order, and the loop then reads plain slices), or the built lists,
        // which are exact without a skin
        let (list, within) = match self.cells.candidates() {
            Some(candidates) => (candidates, Some(Within::new(K::SUPPORT, &self.interacts))),
            None => (self.cells.built_lists(), None),
        };
        let pass = HalfPairs::<D, K> {
            p,
            inv: &self.inv,
            list,
            within,
            form: self.model.control.iform.base(),
            visc: self.model.control.viscosity,
            n,
            walls: self.walls,
            ghost_wall: &self.ghost_wall,
            slabs: &self.slabs,
            _kernel: PhantomData,
        };
        let mut none = vec![(); n];
        slab_waves(
            &self.slabs,
            n,
            self.serial,
            (&mut self.rates, &mut counts, &mut none),
            &|s, base, (rates, counts, _)| pass.slab(s, base, rates, counts),
        );
        self.model.particles.neighbours = counts;
        self.add_gravity();
    }

    /// The general pair loop reading full lists: each real particle gathers the pair terms of its
    /// neighbours. `DEVIATORIC = false` is only for models whose deviatoric stress is zero everywhere: σ·t
    /// is then −p t.
    fn interactions<const DEVIATORIC: bool>(&mut self) {
        // (the outputs are moved out for the pass, which borrows the rest)
        let (mut rates, mut l) = (
            std::mem::take(&mut self.rates),
            std::mem::take(&mut self.stress_rates),
        );
        let pass = self.general_pairs();
        let n = pass.n;
        let gravity = self.model.gravity_at(self.time);
        if self.pair_loop_sums_l() {
            rates[..n]
                .par_iter_mut()
                .zip(l[..n].par_iter_mut())
                .with_min_len(task_len(self.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |bufs, (i, (out, l))| {
                    pass.gather::<DEVIATORIC, _>(i, gravity, out, l, bufs)
                });
        } else {
            rates[..n]
                .par_iter_mut()
                .with_min_len(task_len(self.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |bufs, (i, out)| {
                    pass.gather::<DEVIATORIC, ()>(i, gravity, out, &mut (), bufs)
                });
        }
        (self.rates, self.stress_rates) = (rates, l);
    }

    /// The half-pair passes add into the rates and the real particles' neighbour counts: both start at zero.
    fn start_half_pass(&mut self) {
        let n = self.n_real;
        for r in self.rates[..n].iter_mut() {
            *r = Rate::default();
        }
        self.model.particles.neighbours[..n].fill(0);
    }

    /// Adds the body force to the rates the half-pair passes summed.
    fn add_gravity(&mut self) {
        let gravity = self.model.gravity_at(self.time);
        for r in self.rates[..self.n_real].iter_mut() {
            r.a += gravity;
        }
    }

    /// [`Self::interactions`] over half lists: each pair of real particles evaluated once, from its lower
    /// index, and added to both (ghosts stay one-sided), slab by slab as [`slab_waves`] runs them.
    fn interactions_half<const DEVIATORIC: bool>(&mut self) {
        let n = self.n_real;
        self.start_half_pass();
        let (mut rates, mut counts, mut l) = (
            std::mem::take(&mut self.rates),
            std::mem::take(&mut self.model.particles.neighbours),
            std::mem::take(&mut self.stress_rates),
        );
        let sums_l = self.pair_loop_sums_l();
        let pass = self.general_pairs();
        if sums_l {
            for r in l[..n].iter_mut() {
                r.ds = Tensor::<D>::zeros();
            }
            slab_waves(
                pass.slabs,
                n,
                self.serial,
                (&mut rates, &mut counts, &mut l),
                &|s, base, out| pass.slab::<DEVIATORIC, StressRate<D>>(s, base, out),
            );
        } else {
            let mut none = vec![(); n];
            slab_waves(
                pass.slabs,
                n,
                self.serial,
                (&mut rates, &mut counts, &mut none),
                &|s, base, out| pass.slab::<DEVIATORIC, ()>(s, base, out),
            );
        }
        (
            self.rates,
            self.model.particles.neighbours,
            self.stress_rates,
        ) = (rates, counts, l);
        self.add_gravity();
    }

    /// The artificial stress's exponent n if every part has the same one and the mean of n and n is n.
    fn uniform_artificial_stress_n(&self) -> Option<f64> {
        self.shared_by_every_part(|s| s.artificial_stress_n)
            .filter(|&n| 0.5 * (n + n) == n)
    }

    /// The CSLH of every part if all have the same (at least 1e-300, as [`GeneralPairs::spacing`] takes it).
    fn uniform_cslh(&self) -> Option<f64> {
        self.shared_by_every_part(|s| s.cslh).map(|c| c.max(1e-300))
    }

    /// A section value if every part has it, to the bit.
    fn shared_by_every_part(&self, of: impl Fn(&crate::Section) -> f64) -> Option<f64> {
        let mut values = self.model.parts.iter().map(|part| of(&part.section));
        let first = values.next()?;
        values
            .all(|v| v.to_bits() == first.to_bits())
            .then_some(first)
    }

    /// What the general pair loops read (the inverses filled before the gradient pass).
    fn general_pairs(&self) -> GeneralPairs<'_, D, K> {
        let p = &self.model.particles;
        GeneralPairs {
            p,
            a: FluidArrays::of(p, &self.inv),
            part: &p.part,
            list: self.cells.exact(),
            corr: &self.corr,
            art: &self.art,
            art_on: &self.art_on,
            h0: &p.h0,
            cslh: self.uniform_cslh(),
            parts: &self.model.parts,
            art_n: self.uniform_artificial_stress_n(),
            form: self.model.control.iform.base(),
            renorm: self.model.control.iform.is_renormalised(),
            visc: self.model.control.viscosity,
            n: self.n_real,
            artificial: self.artificial,
            walls: self.walls,
            ghost_wall: &self.ghost_wall,
            slabs: &self.slabs,
            _kernel: PhantomData,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::{Eos, IdealGas};
    use crate::{Control, Material, NullMaterial, Part, Particles, Section, SymmetryPlane};

    /// Two gas blocks of different density and smoothing length running into each other (the artificial
    /// viscosity acts) next to a rigid wall (ghosts, the wall-pair rule), a few steps in.
    fn colliding_blocks<const D: usize>(iform: Iform) -> Simulation<D> {
        colliding_blocks_at::<D>(iform, 1.0, Fill::Gas)
    }

    /// What the colliding blocks are made of.
    #[derive(Clone, Copy)]
    enum Fill {
        Gas,
        /// `*EOS_LINEAR_POLYNOMIAL` p = C1 μ, no pressure at rest.
        Liquid(f64),
        /// `*MAT_PLASTIC_KINEMATIC` with the artificial stress, yielding on impact.
        Solid,
    }

    /// A free 2-D block of Johnson–Cook material (plane strain) in simple shear v_x = γ̇ y, without
    /// viscosity, heating or artificial stress, yielding at once (A = 0.01, B = 0): its inside shears
    /// plastically at ε̄̇ = γ̇ / √3 with almost no pressure, so the damage constants `d` set a known failure
    /// strain.
    fn sheared_johnson_cook_block(d: [f64; 5], steps: usize) -> Simulation<2> {
        let spacing = 1.0;
        let mut p = Particles::<2>::new();
        let mut id = 1;
        for i in 0..14 {
            for j in 0..14 {
                let x = Vector::<2>::new((i as f64 + 0.5) * spacing, (j as f64 - 6.5) * spacing);
                p.push(id, 0, x, 1.0, 1.0, 1.2 * spacing);
                let q = p.len() - 1;
                p.v[q][0] = 0.1 * x[1];
                p.temperature[q] = 300.0;
                id += 1;
            }
        }
        let material = Material::JohnsonCook(crate::solid::JohnsonCook {
            rho0: 1.0,
            g: 100.0,
            a: 0.01,
            b: 0.0,
            n: 1.0,
            c: 0.0,
            m: 1.0,
            tm: 1e6,
            tr: 300.0,
            epso: 0.01,
            cp: 1e30,
            pc: -1e20,
            spall: 1,
            d,
            efmin: 1e-6,
            eos: Eos::LinearPolynomial(crate::eos::LinearPolynomial {
                c: [0.0, 200.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                e0: 0.0,
                v0: 1.0,
            }),
        });
        let model = Model {
            particles: p,
            parts: vec![Part {
                id: 1,
                name: "sheared block".into(),
                material,
                section: Section {
                    artificial_stress: 0.0,
                    ..Section::default()
                },
            }],
            control: Control {
                end_time: 100.0,
                viscosity: crate::monaghan_viscosity::MonaghanViscosity {
                    alpha: 0.0,
                    beta: 0.0,
                },
                ..Control::default()
            },
            planes: vec![],
            gravity: Vector::<2>::zeros(),
            gravity_curve: vec![],
        };
        let mut sim = Simulation::<2>::new(model).expect("valid model");
        for _ in 0..steps {
            sim.step().expect("step");
        }
        sim
    }

    /// The particles at least three spacings inside the sheared block.
    fn inside(p: &Particles<2>, i: usize) -> bool {
        p.x[i][0] > 3.0 && p.x[i][0] < 11.0 && p.x[i][1].abs() < 4.0
    }

    /// Johnson–Cook damage: the particles fail when their plastic strain reaches the failure strain, here
    /// D1 + D2 with the rate term 1 + D4 ln(ε̇/EPSO) (D3 = 0: the yield stress is so small that the
    /// block's slight pressure would move the triaxiality term; `failure_strain_follows_johnson_cook_1985`
    /// checks that term); failed particles carry no deviatoric stress; without damage constants nothing
    /// fails.
    #[test]
    fn johnson_cook_damage_fails_particles_at_the_failure_strain() {
        // ε̄̇ = 0.1/√3 against EPSO = 0.01: ε_f = (0.04 + 0.06) (1 + 0.5 ln 5.77) = 0.1877
        let eps_f = 0.1 * (1.0 + 0.5 * (0.1 / 3f64.sqrt() / 0.01).ln());
        // about 3.25 time units of shear to fail
        let mut sim = sheared_johnson_cook_block([0.04, 0.06, 0.0, 0.5, 0.0], 0);
        let (mut first, mut last) = (None, 0.0);
        for _ in 0..400 {
            let before: Vec<f64> = sim.particles().eps_p.clone();
            sim.step().expect("step");
            let p = sim.particles();
            for i in (0..sim.n_particles()).filter(|&i| inside(p, i)) {
                if p.failed[i] && first.is_none() {
                    first = Some((before[i], p.eps_p[i], p.damage[i]));
                }
            }
            last = sim.time();
            if first.is_some() {
                break;
            }
        }
        let (before, at, damage) = first.expect("an inside particle fails");
        assert!(
            before < eps_f && at >= eps_f * (1.0 - 1e-3),
            "failed between plastic strains {before} and {at}, failure strain {eps_f} (t = {last})"
        );
        assert!(damage >= 1.0 && damage < 1.0 + (at - before) / eps_f * 1.01);
        let p = sim.particles();
        for i in (0..sim.n_particles()).filter(|&i| inside(p, i)) {
            // the same failure strain throughout: D = ε̄ / ε_f (the triaxiality stays near zero)
            assert!(
                (p.damage[i] - p.eps_p[i] / eps_f).abs() < 0.01,
                "particle {i}: D {} vs {}",
                p.damage[i],
                p.eps_p[i] / eps_f
            );
            if p.failed[i] {
                assert_eq!(p.deviatoric_stress(i), Tensor::<2>::zeros());
            }
        }
        // no damage constants: the block shears on, nothing fails
        let sim = sheared_johnson_cook_block([0.0; 5], 200);
        let p = sim.particles();
        assert!(p.eps_p.iter().cloned().fold(0.0, f64::max) > eps_f);
        assert!(p.failed.iter().all(|&f| !f) && p.damage.iter().all(|&d| d == 0.0));
    }

    /// A step that fails (here: below DTMIN) leaves the real particles as they were before it, bit for bit
    /// (pressure and sound speed, which the rollback evaluates again, included): a plastically sheared,
    /// damaging Johnson–Cook block, and solid and gas blocks hitting a rigid wall (ghosts).
    #[test]
    fn a_failed_step_leaves_the_state_it_started_from() {
        let sims = [
            sheared_johnson_cook_block([0.5, 0.0, 0.0, 0.0, 0.0], 60),
            colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Solid),
            colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Gas),
        ];
        for (k, mut sim) in sims.into_iter().enumerate() {
            let n = sim.n_particles();
            let mut before = sim.particles().clone();
            before.truncate(n);
            if k < 2 {
                assert!(before.eps_p.iter().any(|&e| e > 0.0), "sim {k}: yields");
            }
            if k == 0 {
                assert!(before.damage.iter().any(|&d| d > 0.0), "damages");
            }
            let (time, step) = (sim.time(), sim.step_count());
            sim.model.control.dt_min = 1e30;
            assert!(matches!(
                sim.step(),
                Err(CoreError::TimeStepTooSmall { .. })
            ));
            let mut after = sim.particles().clone();
            after.truncate(n);
            // (the step may have sorted the particles by cell before it failed)
            for p in [&mut before, &mut after] {
                let mut order: Vec<usize> = (0..n).collect();
                order.sort_by_key(|&i| p.id[i]);
                p.permute(&order);
            }
            // (the neighbour counts are the failed step's)
            after.neighbours.clone_from(&before.neighbours);
            assert!(after == before, "sim {k}: the state moved");
            assert_eq!((sim.time(), sim.step_count()), (time, step));
        }
    }

    /// The memory report counts every particle field of the reals and ghosts, and only the buffers the
    /// model needs: no stress rates or gradient-pass outputs for an inviscid fluid, no renormalisation for
    /// IFORM 0, and both for a renormalised solid.
    #[test]
    fn memory_report_counts_what_the_model_holds() {
        // in 2-D: id, part, mass, ρ, e, h, h₀, p, c, ε̄, T, D (8 bytes each), x and v (16), failed,
        // constraint, active (1), the neighbour count (4); an inviscid fluid carries neither S nor α
        let per_particle = 12 * 8 + 2 * 16 + 3 + 4;
        let tensor = 4 * 8;
        let packed = 3 * 8;
        let all = |s: &Simulation<2>| s.n_particles() + s.n_ghosts();
        let gas = colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Gas);
        let m = gas.memory();
        assert!(gas.n_ghosts() > 0);
        assert_eq!(m.of("particles"), all(&gas) * per_particle);
        // (the lists hold each pair once or twice, in 16 bits at least, besides the Verlet lists)
        assert!(m.of("neighbour lists") >= 2 * gas.pairs() / 2);
        assert_eq!(m.of("stress rates") + m.of("gradients"), 0);
        assert!(m.total() > m.of("particles") + m.of("neighbour lists"));
        // the artificial stress Rᵢ, packed, with its flag of a nonzero Rᵢ, and no Cᵢ (the initial spacings
        // are h₀ / CSLH, and the averaged pressure is kept in the rates until the pair loop)
        let solid = colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Solid);
        // a kinematically hardening solid carries S and α, each packed
        assert_eq!(
            solid.memory().of("particles"),
            all(&solid) * (per_particle + 2 * packed)
        );
        // Johnson–Cook hardens isotropically: S only
        let jc = sheared_johnson_cook_block([0.0; 5], 0);
        assert_eq!(
            jc.memory().of("particles"),
            all(&jc) * (per_particle + packed)
        );
        assert_eq!(solid.memory().of("gradients"), all(&solid) * (packed + 1));
        // Cᵢ too
        let mut renormalised = colliding_blocks_at::<2>(Iform::FluidRenormalised, 1.0, Fill::Solid);
        renormalised.step().expect("step");
        assert_eq!(
            renormalised.memory().of("gradients"),
            all(&renormalised) * (tensor + packed + 1)
        );
    }

    /// The pair loops take the artificial stress's exponent n without a neighbour's part only when every
    /// part has the same n (the pair's mean is then n to the bit).
    #[test]
    fn a_shared_artificial_stress_exponent_is_taken_only_when_every_part_has_it() {
        let mut sim = colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Solid);
        assert_eq!(sim.uniform_artificial_stress_n(), Some(4.0));
        sim.model.parts[1].section.artificial_stress_n = 3.0;
        assert_eq!(sim.uniform_artificial_stress_n(), None);
        sim.model.parts[0].section.artificial_stress_n = 3.0;
        assert_eq!(sim.uniform_artificial_stress_n(), Some(3.0));
        // (n + n)/2 overflows for the largest exponents: the pairs then take the mean as before
        for part in &mut sim.model.parts {
            part.section.artificial_stress_n = f64::MAX;
        }
        assert_eq!(sim.uniform_artificial_stress_n(), None);
    }

    /// The artificial stress reads the kernel-averaged pressure: a block at rest, compressed by 1 % on
    /// average with a checkerboard of ±2 % in its density, has tensile particle pressures in every other
    /// particle but no tension on the scale of the kernel, so its inside carries no Rᵢ; a block in uniform
    /// tension carries the Rᵢ of its particles' own stress.
    #[test]
    fn artificial_stress_ignores_particle_scale_pressure_scatter() {
        let block = |rho_of: &dyn Fn(usize, usize) -> f64| {
            let mut p = Particles::<2>::new();
            let mut id = 1;
            for i in 0..14 {
                for j in 0..14 {
                    let x = Vector::<2>::new(i as f64 + 0.5, j as f64 + 0.5);
                    p.push(id, 0, x, 1.0, rho_of(i, j), 1.2);
                    id += 1;
                }
            }
            let model = Model {
                particles: p,
                parts: vec![Part {
                    id: 1,
                    name: "block".into(),
                    material: Material::Elastic(crate::ElasticMaterial {
                        rho0: 1.0,
                        e: 100.0,
                        pr: 0.3,
                    }),
                    section: Section {
                        artificial_stress: 0.3,
                        ..Section::default()
                    },
                }],
                control: Control {
                    end_time: 1.0,
                    ..Control::default()
                },
                planes: vec![],
                gravity: Vector::<2>::zeros(),
                gravity_curve: vec![],
            };
            let mut sim = Simulation::<2>::new(model).expect("valid model");
            // p̄ again, as the evaluation computed it before the pair loop took its place
            sim.smoothed_pressure();
            sim
        };
        let inside = |sim: &Simulation<2>, i: usize| {
            let x = sim.particles().x[i];
            (3.0..11.0).contains(&x[0]) && (3.0..11.0).contains(&x[1])
        };
        let scattered = block(&|i, j| 1.01 + if (i + j) % 2 == 0 { 0.02 } else { -0.02 });
        let p = scattered.particles();
        let n = scattered.n_particles();
        let (mut tensile, mut count) = (0, 0);
        for i in (0..n).filter(|&i| inside(&scattered, i)) {
            count += 1;
            // the particle's own stress is tensile in every other particle...
            let own = Tensor::<2>::identity() * -p.p[i];
            if crate::solid::artificial_stress(&own, p.rho[i], 0.3) != Tensor::<2>::zeros() {
                tensile += 1;
            }
            // ...its neighbourhood's is compressive
            let p_bar = Simulation::<2>::p_bar(&scattered.rates, i);
            assert!(p_bar > 0.0, "{p_bar}");
            assert_eq!(scattered.art.get(i), Tensor::<2>::zeros(), "particle {i}");
        }
        assert!(2 * tensile >= count && count > 0, "{tensile} of {count}");
        // uniform tension: the averaged pressure is the particles' own to round-off, and so is Rᵢ
        let stretched = block(&|_, _| 0.99);
        let p = stretched.particles();
        for i in (0..stretched.n_particles()).filter(|&i| inside(&stretched, i)) {
            assert!(p.p[i] < 0.0);
            assert!((Simulation::<2>::p_bar(&stretched.rates, i) / p.p[i] - 1.0).abs() < 1e-12);
            let own = crate::solid::artificial_stress(
                &(Tensor::<2>::identity() * -p.p[i]),
                p.rho[i],
                0.3,
            );
            assert!(
                (stretched.art.get(i) - own).norm() < 1e-12 * own.norm(),
                "particle {i}"
            );
        }
    }

    /// [`colliding_blocks`] with the velocities scaled by `speed`, and optionally of a liquid (`*EOS_LINEAR_POLYNOMIAL`
    /// p = C1 μ, no pressure at rest) instead of the gas.
    fn colliding_blocks_at<const D: usize>(iform: Iform, speed: f64, fill: Fill) -> Simulation<D> {
        let d = 0.05;
        let mut p = Particles::<D>::new();
        let mut id = 1;
        let layers = if D == 3 { 4 } else { 1 };
        for (part, x0, nx, rho, vx, h) in [(0, 0.0, 8, 1.0, 1.0, 1.2), (1, 0.42, 6, 2.0, -0.6, 1.5)]
        {
            for i in 0..nx {
                for j in 0..8 {
                    for k in 0..layers {
                        let mut x = Vector::<D>::zeros();
                        x[0] = x0 + (i as f64 + 0.5) * d;
                        x[1] = (j as f64 + 0.5) * d;
                        if D == 3 {
                            x[2] = (k as f64 + 0.5) * d;
                        }
                        p.push(
                            id,
                            part,
                            x,
                            rho * d.powi(D as i32),
                            rho,
                            h * d * (1.0 + 0.01 * (id % 7) as f64),
                        );
                        let q = p.len() - 1;
                        p.v[q][0] = vx * speed;
                        p.v[q][1] = (-0.3 + 0.05 * (id % 5) as f64) * speed;
                        p.e[q] = (1.0 + 0.1 * (id % 3) as f64) / (0.4 * rho);
                        id += 1;
                    }
                }
            }
        }
        let part = |id: u32, rho0: f64| Part {
            id,
            name: format!("block {id}"),
            material: match fill {
                Fill::Solid => Material::PlasticKinematic(crate::solid::PlasticKinematic {
                    rho0,
                    e: 10.0,
                    pr: 0.3,
                    sigy: 0.3,
                    etan: 1.0,
                    beta: 0.5,
                    src: 0.0,
                    srp: 0.0,
                    fs: 1e20,
                }),
                Fill::Gas | Fill::Liquid(_) => Material::Null(NullMaterial {
                    rho0,
                    pc: f64::NEG_INFINITY,
                    mu: 0.0,
                    eos: match fill {
                        Fill::Liquid(k) => Eos::LinearPolynomial(crate::eos::LinearPolynomial {
                            c: [0.0, k, 0.0, 0.0, 0.0, 0.0, 0.0],
                            e0: 0.0,
                            v0: 1.0,
                        }),
                        _ => Eos::IdealGas(IdealGas { gamma: 1.4 }),
                    },
                }),
            },
            section: Section {
                artificial_stress: if matches!(fill, Fill::Solid) {
                    0.3
                } else {
                    0.0
                },
                ..Section::default()
            },
        };
        let mut head = Vector::<D>::zeros();
        head[1] = 1.0;
        let model = Model {
            particles: p,
            parts: vec![part(1, 1.0), part(2, 2.0)],
            control: Control {
                iform,
                end_time: 1.0,
                viscosity: crate::monaghan_viscosity::MonaghanViscosity {
                    alpha: 1.0,
                    beta: 2.0,
                },
                ..Control::default()
            },
            planes: vec![SymmetryPlane::rigid_wall(Vector::<D>::zeros(), head).expect("plane")],
            gravity: Vector::<D>::zeros(),
            gravity_curve: vec![],
        };
        let mut sim = Simulation::<D>::new(model).expect("valid model");
        for _ in 0..5 {
            sim.step().expect("step");
        }
        sim
    }

    fn same_rates<const D: usize>(iform: Iform) {
        let sim = colliding_blocks::<D>(iform);
        assert!(sim.walls);
        same_rates_of(iform, sim);
        // and by a symmetry plane, whose ghosts have no wall's rule (the loops' copies without walls)
        let mut model = colliding_blocks::<D>(iform).model;
        for plane in &mut model.planes {
            plane.wall = false;
        }
        let mut sim = Simulation::<D>::new(model).expect("valid model");
        for _ in 0..5 {
            sim.step().expect("step");
        }
        assert!(!sim.walls);
        same_rates_of(iform, sim);
    }

    /// The pair loops of `sim` give the general loop's rates (and the gradient pass the full lists'
    /// gradients and stress rates) over full and over half lists, to round-off, and the same neighbour counts.
    fn same_rates_of<const D: usize>(iform: Iform, mut sim: Simulation<D>) {
        // (split among the threads, however small the model: the serial passes are compared at the end)
        sim.set_serial(false);
        // in cell order (as sorting by cell leaves them), so that the half-pair loop has many slabs
        sim.reorder_by_cell(None);
        sim.evaluate();
        assert!(sim.n_ghosts() > 0);
        let n = sim.n_real;
        sim.fill_inverses();
        let skin = sim.list_skin;
        assert!(skin > 0.0);
        sim.build_lists(skin, false);
        sim.refine_lists();
        assert!(!sim.cells.is_half());
        let exact = sim.cells.exact();
        let full_counts: Vec<u32> = (0..n).map(|i| exact.count(i) as u32).collect();
        sim.gradients();
        let full_grads = (sim.corr.clone(), sim.art.clone());
        sim.pair_loop(PairLoop::General);
        // (the pair loop sums the solids' velocity gradients)
        let full_stress_rates = sim.stress_rates.clone();
        let general = sim.rates.clone();
        sim.pair_loop(PairLoop::Fastest);
        let scalar = sim.rates.clone();
        // the half-pair loop, over slabs small enough that there are several: both parities run, and
        // the first writes across a slab boundary
        sim.build_lists(skin, true);
        sim.cells.built_lists().slabs(n, 8, &mut sim.slabs);
        assert!(sim.slabs.len() >= 4, "slabs {:?}", sim.slabs);
        sim.refine_lists();
        assert!(sim.cells.is_half());
        sim.gradients();
        sim.pair_loop(PairLoop::Fastest);
        compare_gradients(
            iform,
            (n, sim.solid),
            ((&full_grads.0, &full_grads.1), &full_stress_rates),
            ((&sim.corr, &sim.art), &sim.stress_rates),
        );
        let half = sim.rates.clone();
        assert_eq!(
            sim.model.particles.neighbours[..n],
            full_counts,
            "{iform:?}: neighbour counts"
        );
        for (name, fastest) in [("scalar", scalar), ("half pairs", half)] {
            compare_rates(iform, name, n, &general, &fastest);
        }
        // the same passes on the calling thread alone, slab after slab: the same bits
        let split = format!("{:?}", (&sim.rates, &sim.corr, &sim.art, &sim.stress_rates));
        sim.set_serial(true);
        sim.build_lists(skin, true);
        sim.cells.built_lists().slabs(n, 8, &mut sim.slabs);
        sim.refine_lists();
        sim.gradients();
        sim.pair_loop(PairLoop::Fastest);
        let serial = format!("{:?}", (&sim.rates, &sim.corr, &sim.art, &sim.stress_rates));
        assert!(split == serial, "{iform:?}: serial passes differ");
    }

    /// The gradient pass's Cᵢ and Rᵢ.
    type GradientSlices<'a, const D: usize> = (&'a [Tensor<D>], &'a SymTensors<D>);

    /// Asserts that the gradient pass and the pair loop over half lists give the full lists' corrections,
    /// artificial stresses and stress rates to 1e-13 of each one's largest value (skipping those the model
    /// does not have).
    fn compare_gradients<const D: usize>(
        iform: Iform,
        (n, solid): (usize, bool),
        full: (GradientSlices<D>, &[StressRate<D>]),
        half: (GradientSlices<D>, &[StressRate<D>]),
    ) {
        type Field<'a, const D: usize> = (&'a str, Vec<Tensor<D>>, Vec<Tensor<D>>);
        let rates = |r: &[StressRate<D>], f: &dyn Fn(&StressRate<D>) -> Tensor<D>| {
            r.iter().take(n).map(f).collect::<Vec<_>>()
        };
        let unpacked = |t: &SymTensors<D>| (0..t.len().min(n)).map(|i| t.get(i)).collect();
        let fields: [Field<D>; 4] = [
            (
                "C",
                full.0 .0.iter().take(n).copied().collect(),
                half.0 .0.iter().take(n).copied().collect(),
            ),
            ("R", unpacked(full.0 .1), unpacked(half.0 .1)),
            ("dS", rates(full.1, &|r| r.ds), rates(half.1, &|r| r.ds)),
            (
                "eps rate",
                rates(full.1, &|r| Tensor::<D>::identity() * r.eps_rate),
                rates(half.1, &|r| Tensor::<D>::identity() * r.eps_rate),
            ),
        ];
        // (the solids of these tests have the artificial stress)
        // (the plain forms have no Cᵢ, the renormalised ones must)
        assert_eq!(
            fields[0].1.is_empty(),
            !iform.is_renormalised(),
            "{iform:?}: C"
        );
        for (name, a, b) in fields {
            // (a model without it: the half lists' pass may keep the buffer it summed M or L₀ in, which
            // nothing reads)
            if a.is_empty() {
                continue;
            }
            assert_eq!(a.len(), b.len(), "{name}");
            let s = a.iter().map(|t| t.norm()).fold(0.0, f64::max);
            assert!(
                !(solid && !a.is_empty() && s == 0.0),
                "{iform:?}: {name} is zero everywhere: the test exercises nothing"
            );
            for i in 0..a.len() {
                let diff = (a[i] - b[i]).norm();
                assert!(
                    diff <= 1e-13 * s,
                    "{iform:?}, half lists: {name} of particle {i}: {diff:e} of {s:e}"
                );
            }
        }
    }

    /// Asserts `fastest` equals `general` to 1e-13 of each rate's largest value.
    fn compare_rates<const D: usize>(
        iform: Iform,
        loop_name: &str,
        n: usize,
        general: &[Rate<D>],
        fastest: &[Rate<D>],
    ) {
        let scale = |f: &dyn Fn(&Rate<D>) -> f64| {
            general[..n].iter().map(|r| f(r).abs()).fold(0.0, f64::max)
        };
        type Field<'a, const D: usize> = (&'a str, &'a dyn Fn(&Rate<D>) -> f64);
        let fields: [Field<D>; 5] = [
            ("|a|", &|r| r.a.norm()),
            ("drho", &|r| r.drho),
            ("de", &|r| r.de),
            ("div v", &|r| r.div_v),
            ("mu max", &|r| r.mu_max),
        ];
        for (name, f) in fields {
            let s = scale(f);
            assert!(
                s > 0.0,
                "{name} is zero everywhere: the test exercises nothing"
            );
            for i in 0..n {
                let diff = if name == "|a|" {
                    (general[i].a - fastest[i].a).norm()
                } else {
                    (f(&general[i]) - f(&fastest[i])).abs()
                };
                assert!(
                    diff <= 1e-13 * s,
                    "{iform:?}, {loop_name} loop: {name} of particle {i}: {diff:e} of {s:e}"
                );
            }
        }
    }

    /// Runs `steps` steps of the colliding blocks with the default skin and with lists rebuilt at every step:
    /// the same particles (by id) to round-off, and the skin's run built its lists fewer times.
    fn skin_changes_nothing_but_round_off<const D: usize>(iform: Iform, steps: usize) {
        // liquid blocks meeting at about Mach 0.1 (a weakly compressible flow): the skin lasts some steps
        let mut reused = colliding_blocks_at::<D>(iform, 0.1, Fill::Liquid(1.0));
        let mut rebuilt = colliding_blocks_at::<D>(iform, 0.1, Fill::Liquid(1.0));
        rebuilt.set_neighbour_skin(0.0);
        reused.set_neighbour_skin(DEFAULT_SKIN_FRACTION);
        let (b0, r0) = (reused.neighbour_builds(), rebuilt.neighbour_builds());
        for _ in 0..steps {
            reused.step().expect("step");
            rebuilt.step().expect("step");
        }
        let builds = reused.neighbour_builds() - b0;
        assert_eq!(rebuilt.neighbour_builds() - r0, steps as u64);
        assert!(
            builds < steps as u64 / 2,
            "{iform:?}: {builds} builds in {steps} steps"
        );
        // (the time steps follow the rates, equal to round-off: the half lists' slabs, and with them the
        // order of the sums, differ between lists reused and rebuilt)
        assert!((reused.time() / rebuilt.time() - 1.0).abs() < 1e-12);
        let (a, b) = (reused.particles(), rebuilt.particles());
        let n = reused.n_particles();
        let by_id = |p: &crate::Particles<D>, id: u64| (0..n).find(|&k| p.id[k] == id).expect("id");
        let scale_v = (0..n).map(|k| b.v[k].norm()).fold(0.0, f64::max);
        let scale_e = (0..n).map(|k| b.e[k].abs()).fold(0.0, f64::max);
        for i in 0..n {
            let j = by_id(a, b.id[i]);
            assert!(
                (a.x[j] - b.x[i]).norm() < 1e-12,
                "{iform:?} x of id {}",
                b.id[i]
            );
            assert!(
                (a.v[j] - b.v[i]).norm() < 1e-10 * scale_v,
                "{iform:?} v of id {}",
                b.id[i]
            );
            assert!(
                (a.rho[j] - b.rho[i]).abs() < 1e-10 * b.rho[i],
                "{iform:?} rho of id {}",
                b.id[i]
            );
            assert!(
                (a.e[j] - b.e[i]).abs() < 1e-10 * scale_e,
                "{iform:?} e of id {}",
                b.id[i]
            );
            assert_eq!(
                a.neighbours[j], b.neighbours[i],
                "{iform:?} neighbours of id {}",
                b.id[i]
            );
        }
    }

    /// Verlet lists (reused while the particles stay within the skin, refined to the exact pairs at every
    /// step, ghosts moved with their parents) give the run of lists rebuilt at every step, to round-off.
    #[test]
    fn verlet_lists_give_the_run_of_lists_rebuilt_every_step() {
        for iform in [Iform::Standard, Iform::FluidRenormalised] {
            skin_changes_nothing_but_round_off::<2>(iform, 40);
            skin_changes_nothing_but_round_off::<3>(iform, 20);
        }
    }

    /// A run of the plain-fluid half loop without exact lists is, to the bit, the run that refines them at
    /// every step: each form, a rigid wall's ghosts and a symmetry plane's (some made for the skin only,
    /// out of range), lists reused and rebuilt. (That the exact lists mark the pairs the loop's own test
    /// keeps, in the same order, is the neighbour search's test.)
    #[test]
    fn narrowing_the_verlet_lists_in_the_loop_changes_no_bit() {
        fn run<const D: usize>(iform: Iform, wall: bool, steps: usize) {
            let model = || {
                let mut model = colliding_blocks_at::<D>(iform, 0.1, Fill::Liquid(1.0)).model;
                for plane in &mut model.planes {
                    plane.wall = wall;
                }
                model
            };
            let mut narrowed = Simulation::<D>::new(model()).expect("valid model");
            let mut refined = Simulation::<D>::new(model()).expect("valid model");
            refined.narrow_in_loop = false;
            let (mut skin_ghosts, b0) = (0, narrowed.neighbour_builds());
            for _ in 0..steps {
                narrowed.step().expect("step");
                refined.step().expect("step");
                assert!(narrowed.narrowing && !refined.narrowing, "{iform:?}");
                // no exact lists kept where the loop narrows
                assert!(narrowed.cells.exact().is_empty());
                assert!(!refined.cells.exact().is_empty());
                skin_ghosts += narrowed.ghost_live.iter().filter(|&&live| !live).count();
                let (a, b) = (narrowed.particles(), refined.particles());
                assert_eq!(
                    narrowed.time().to_bits(),
                    refined.time().to_bits(),
                    "{iform:?}"
                );
                let n = narrowed.n_particles();
                for i in 0..n {
                    assert_eq!(a.id[i], b.id[i]);
                    for k in 0..D {
                        assert_eq!(a.x[i][k].to_bits(), b.x[i][k].to_bits(), "{iform:?} x");
                        assert_eq!(a.v[i][k].to_bits(), b.v[i][k].to_bits(), "{iform:?} v");
                    }
                    assert_eq!(a.rho[i].to_bits(), b.rho[i].to_bits(), "{iform:?} rho");
                    assert_eq!(a.e[i].to_bits(), b.e[i].to_bits(), "{iform:?} e");
                    assert_eq!(a.h[i].to_bits(), b.h[i].to_bits(), "{iform:?} h");
                    assert_eq!(a.p[i].to_bits(), b.p[i].to_bits(), "{iform:?} p");
                    assert_eq!(a.neighbours[i], b.neighbours[i], "{iform:?} neighbours");
                }
                assert_eq!(narrowed.pairs, refined.pairs);
            }
            // the lists were reused (so narrowed) and rebuilt, and some ghosts were out of range
            let builds = narrowed.neighbour_builds() - b0;
            assert!(
                builds > 0 && builds < steps as u64 / 2,
                "{iform:?}: {builds} builds"
            );
            assert!(skin_ghosts > 0, "{iform:?}: no ghost out of range");
        }
        for iform in [Iform::Standard, Iform::Symmetric, Iform::Fluid] {
            for wall in [true, false] {
                run::<2>(iform, wall, 40);
                run::<3>(iform, wall, 15);
            }
        }
    }

    /// The scalar pair loop of the plain fluid forms gives the general loop's rates to round-off.
    #[test]
    fn plain_fluid_pair_loop_matches_the_general_one() {
        for iform in [Iform::Standard, Iform::Symmetric, Iform::Fluid] {
            same_rates::<2>(iform);
            same_rates::<3>(iform);
        }
    }

    /// Over half lists, the general pair loop and the gradient pass of solids (every approximation, the
    /// artificial stress, plastic flow, a rigid wall's ghosts) give what they give over full lists, to
    /// round-off; and renormalised fluids too.
    #[test]
    fn half_lists_give_the_full_lists_rates_for_solids() {
        for iform in [
            Iform::Standard,
            Iform::StandardRenormalised,
            Iform::Symmetric,
            Iform::SymmetricRenormalised,
            Iform::Fluid,
            Iform::FluidRenormalised,
        ] {
            for fill in [Fill::Solid, Fill::Gas] {
                same_rates_of(iform, colliding_blocks_at::<2>(iform, 1.0, fill));
                same_rates_of(iform, colliding_blocks_at::<3>(iform, 1.0, fill));
            }
        }
    }

    /// The general pair loops skip the artificial stress of a pair whose Rᵢ and Rⱼ are both zero without
    /// reading either: the same rates, to the bit, as summing every pair's (Rᵢ + Rⱼ) fⁿ. Colliding blocks of
    /// metal, where some particles have an Rᵢ and others none, plain and renormalised (whose gradient pass
    /// sums the averaged pressure itself).
    #[test]
    fn pairs_without_artificial_stress_skip_it_exactly() {
        fn run<const D: usize>(iform: Iform) {
            let mut sim = colliding_blocks_at::<D>(iform, 1.0, Fill::Solid);
            for _ in 0..20 {
                sim.step().expect("step");
            }
            assert!(sim.cells.is_half());
            sim.gradients();
            let total = sim.art_on.len();
            let on = sim.art_on.iter().filter(|&&on| on).count();
            assert!(
                on > 0 && on < total,
                "{iform:?}: {on} of {total} with an Rᵢ"
            );
            for (k, on) in sim.art.nonzero().enumerate() {
                assert_eq!(sim.art_on[k], on);
            }
            sim.pair_loop(PairLoop::Fastest);
            let skipping = format!("{:?}", (&sim.rates, &sim.stress_rates));
            sim.gradients();
            sim.art_on.fill(true);
            sim.pair_loop(PairLoop::Fastest);
            let summing = format!("{:?}", (&sim.rates, &sim.stress_rates));
            assert!(skipping == summing, "{iform:?}: the skip changed the rates");
        }
        for iform in [Iform::Standard, Iform::StandardRenormalised] {
            run::<2>(iform);
            run::<3>(iform);
        }
    }

    /// The step's updates (the predictor, and the corrector with the stress return, the EOS, the rigid
    /// wall's reflected particles and the next time step) give the same bits in chunks of a few particles
    /// on several threads as in one pass: blocks of kinematically hardening metal and of gas thrown at a
    /// rigid wall. The time step the corrector finds is the one the new state gives.
    #[test]
    fn chunked_updates_give_the_one_pass_bits() {
        fn run<const D: usize>(iform: Iform, fill: Fill, steps: usize) {
            // the blocks moved 3/5 of a spacing through the wall (at y = 0): the bottom row, spread over the
            // whole array, is reflected at once and the rows above it after
            let through_the_wall = || {
                let mut sim = colliding_blocks_at::<D>(iform, 1.0, fill);
                for x in &mut sim.model.particles.x[..sim.n_real] {
                    x[1] -= 0.03;
                }
                sim.invalidate_lists();
                sim
            };
            let mut one = through_the_wall();
            one.set_parallel_pairs(usize::MAX);
            let mut split = through_the_wall();
            split.set_parallel_pairs(0);
            split.update_chunk = 8;
            if matches!(fill, Fill::Solid) {
                assert!(split.kinematic && !split.alpha_half.is_empty());
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(3)
                .build()
                .expect("pool");
            // the reflected particles beyond the first chunk
            let mut reflected = 0;
            for _ in 0..steps {
                one.step().expect("step");
                pool.install(|| split.step().expect("step"));
                reflected += split.reflected.iter().filter(|&&(i, _)| i >= 8).count();
                // the corrector's time step is the one the particles' new state gives
                let dt = split.dt();
                assert_eq!(split.next_dt().expect("dt"), dt);
            }
            assert!(reflected >= 5, "{reflected} reflected");
            assert_eq!(one.time(), split.time());
            assert!(
                format!("{:?}", one.particles()) == format!("{:?}", split.particles()),
                "{D}-D: the particles differ"
            );
        }
        run::<2>(Iform::Standard, Fill::Solid, 40);
        run::<3>(Iform::Standard, Fill::Solid, 20);
        run::<2>(Iform::Standard, Fill::Gas, 40);
        // (a renormalised form's corrections stiffen the time step)
        run::<2>(Iform::StandardRenormalised, Fill::Solid, 40);
    }
}
