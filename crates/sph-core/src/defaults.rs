//! The defaults of the LS-DYNA fields sph reads, in one place: the solver's own controls, the JSON case
//! schema, the deck translator and the deck writer all take them from here, so a deck with a blank field and
//! a case without the key run the same model.
//!
//! Each value is the one the LS-DYNA keyword manual gives for a blank (or 0) field, unless it says "sph's
//! own": those are choices of this solver where LS-DYNA's value serves another scheme.

/// `*CONTROL_SPH` NCBS: steps between sorts of the particles by cell.
pub const NCBS: u32 = 1;
/// `*CONTROL_SPH` DT: the time at which the particle approximation stops ("death time").
pub const DEATH_TIME: f64 = 1e20;
/// `*CONTROL_SPH` IDIM: the space dimension (0 or blank reads as 3).
pub const IDIM: i32 = 3;
/// `*CONTROL_SPH` NMNEIGH (NNEI): neighbours per particle the first allocation makes room for.
pub const NNEI: usize = 150;
/// `*CONTROL_SPH` FORM (IFORM): the particle approximation, 0 the standard one.
pub const IFORM: i32 = 0;
/// `*CONTROL_SPH` START: the time at which the particle approximation starts.
pub const START: f64 = 0.0;
/// `*CONTROL_SPH` MAXV: particles faster than this are deactivated. The keyword manual of the current
/// LS-DYNA releases gives 1.0E+15; the 2004 LS970 talk's table (MAXVEL 1.E20) predates it.
pub const MAXV: f64 = 1e15;
/// `*SECTION_SPH` CSLH: h₀ = CSLH × the particle spacing.
pub const CSLH: f64 = 1.2;
/// `*SECTION_SPH` HMIN: the smallest h as a fraction of h₀.
pub const HMIN: f64 = 0.2;
/// `*SECTION_SPH` HMAX: the largest h as a fraction of h₀.
pub const HMAX: f64 = 2.0;
/// `*SECTION_SPH` SPHINI: 0, h₀ from CSLH.
pub const SPHINI: f64 = 0.0;
/// `*SECTION_SPH` DEATH: a part's death time.
pub const SECTION_DEATH: f64 = 1e20;
/// `*CONTROL_TIMESTEP` TSSFAC, sph's own: with the leapfrog of [`crate::Simulation`] and
/// dt = TSSFAC · h/(c + |v| + …), stability tests of gas and water blocks stay stable up to about 0.6; 0.3
/// keeps a margin for shocks (LS-DYNA's 0.9 is its finite elements').
pub const TSSFAC: f64 = 0.3;
/// `*CONTROL_BULK_VISCOSITY` / `*HOURGLASS` Q1, the quadratic coefficient (Monaghan's β).
pub const Q1: f64 = 1.5;
/// `*CONTROL_BULK_VISCOSITY` / `*HOURGLASS` Q2, the linear coefficient (Monaghan's α).
pub const Q2: f64 = 0.06;
/// `*MAT_PLASTIC_KINEMATIC` FS: the failure strain, 0 or blank for none.
pub const PLASTIC_KINEMATIC_FS: f64 = 1e20;
/// A pressure cut-off that never acts: `*MAT_JOHNSON_COOK` PC for a 0 or blank field, and the case file's
/// default PC of `*MAT_NULL` too (sph's own: a case's fluid takes tension unless it says otherwise).
pub const NO_PRESSURE_CUTOFF: f64 = -1e20;
/// `*MAT_NULL` PC of a deck's 0 or blank field: LS-DYNA's 0, no tension.
pub const NULL_PC: f64 = 0.0;
/// `*MAT_JOHNSON_COOK` EFMIN: the least failure strain.
pub const JOHNSON_COOK_EFMIN: f64 = 1e-6;
/// `*EOS_…` V0: the initial relative volume.
pub const EOS_V0: f64 = 1.0;
/// `*LOAD_BODY_…` SF: the load curve's scale factor.
pub const LOAD_BODY_SF: f64 = 1.0;
/// `*RIGIDWALL_PLANAR` DEATH: the time the wall stops acting.
pub const RIGIDWALL_DEATH: f64 = 1e20;
/// The exponent n of Monaghan's artificial stress, (W(r)/W(Δp))ⁿ, sph's own (Monaghan 2000; Gray, Monaghan
/// & Swift 2001).
pub const ARTIFICIAL_STRESS_N: f64 = 4.0;
/// ε of the artificial stress for solids, sph's own (0 for fluids).
pub const ARTIFICIAL_STRESS_SOLID: f64 = 0.3;
