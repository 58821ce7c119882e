//! The model a simulation runs: particles, parts (material + section), controls, boundaries, body force.
//! Plain parameter types without serde; the JSON case schema in `sph-prepost` converts into these.

use std::sync::Arc;

use crate::defaults;
use crate::error::{CoreError, Result};
use crate::formulation::{DensityUpdate, Iform};
use crate::material::Material;
use crate::monaghan_viscosity::MonaghanViscosity;
use crate::particles::Particles;
use crate::smoothing_length::{DivergenceLaw, SmoothingLengthLaw};
use crate::symmetry_plane::SymmetryPlane;
use crate::types::Vector;

/// `*SECTION_SPH`: smoothing-length parameters of a part.
#[derive(Debug, Clone)]
pub struct Section {
    /// CSLH: h₀ = CSLH × particle spacing.
    pub cslh: f64,
    /// HMIN: lower bound of h as a fraction of h₀.
    pub hmin: f64,
    /// HMAX: upper bound of h as a fraction of h₀.
    pub hmax: f64,
    /// SPHINI: if > 0, the initial smoothing length of every particle of the part (overrides CSLH).
    pub sphini: f64,
    /// The law for h (`*SECTION_SPH_USER`): the divergence law by default.
    pub law: Arc<dyn SmoothingLengthLaw>,
    /// ε of Monaghan's artificial stress against the tensile instability (0: off; 0.3 for solids), computed
    /// from the particle's deviatoric stress and its neighbourhood's averaged pressure.
    pub artificial_stress: f64,
    /// The exponent n of the artificial stress, (W(r)/W(Δp))ⁿ (4).
    pub artificial_stress_n: f64,
    /// Which pressure the artificial stress's σ = −p I + S takes.
    pub artificial_stress_pressure: ArtificialStressPressure,
}

/// The pressure in the stress σ = −p I + S whose tensile principal values Monaghan's artificial stress
/// acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ArtificialStressPressure {
    /// The Shepard average over the particle's neighbourhood (sph's default): the remedy follows tension on
    /// the kernel's scale and ignores the particle-scale scatter of the pressure in a dense solid under
    /// impact.
    #[default]
    Neighbourhood,
    /// The particle's own pressure, as Gray, Monaghan & Swift (2001) and PySPH have it.
    Particle,
}

impl Default for Section {
    fn default() -> Self {
        Self {
            cslh: defaults::CSLH,
            hmin: defaults::HMIN,
            hmax: defaults::HMAX,
            sphini: defaults::SPHINI,
            law: Arc::new(DivergenceLaw),
            artificial_stress: 0.0,
            artificial_stress_n: defaults::ARTIFICIAL_STRESS_N,
            artificial_stress_pressure: ArtificialStressPressure::Neighbourhood,
        }
    }
}

/// A part: a set of particles with one material and one section.
#[derive(Debug, Clone)]
pub struct Part {
    /// The user's part id (PID).
    pub id: u32,
    /// Part name (heading).
    pub name: String,
    /// Material (with its EOS).
    pub material: Material,
    /// Section.
    pub section: Section,
}

/// The box of `*CONTROL_SPH` BOXID (`*DEFINE_BOX`): the SPH approximation is carried out for the
/// particles inside it only; a particle outside it is deactivated, and stays so.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveBox {
    /// The lower corner (components beyond the model's dimension are ignored).
    pub min: [f64; 3],
    /// The upper corner.
    pub max: [f64; 3],
}

impl ActiveBox {
    /// Whether `x` is inside the box or on its faces.
    #[inline]
    pub fn contains<const D: usize>(&self, x: &crate::types::Vector<D>) -> bool {
        (0..D).all(|a| x[a] >= self.min[a] && x[a] <= self.max[a])
    }
}

/// `*CONTROL_SPH` and friends: global controls of the solver.
#[derive(Debug, Clone)]
pub struct Control {
    /// IFORM: particle approximation.
    pub iform: Iform,
    /// NCBS: least number of steps between sorts of the particles by cell (memory locality); a sort waits for
    /// the next rebuild of the neighbour lists (which it would discard).
    pub ncbs: u32,
    /// NNEI: expected neighbours per particle, sizes the first allocation only.
    pub nnei: usize,
    /// START: time at which the particle approximation starts (before it particles only move ballistically).
    pub start: f64,
    /// DT: SPH death time (after it, particles only move ballistically).
    pub death: f64,
    /// MAXVEL: particles faster than this are deactivated.
    pub maxvel: f64,
    /// BOXID's box: particles outside it are deactivated (at the start, and when they leave it).
    pub active_box: Option<ActiveBox>,
    /// CONT = 0: parts interact with each other; CONT = 1: only particles of the same part interact.
    pub parts_interact: bool,
    /// End time (`*CONTROL_TERMINATION` ENDTIM).
    pub end_time: f64,
    /// TSSFAC: scale factor on the CFL time step.
    pub tssfac: f64,
    /// Smallest time step allowed before the run stops.
    pub dt_min: f64,
    /// LS-DYNA's DTMIN: the run also stops when the time step falls below this fraction of the first one
    /// ([`crate::Simulation::new`] turns it into `dt_min`; 0: off).
    pub dt_min_factor: f64,
    /// Continuity or summation density.
    pub density: DensityUpdate,
    /// Artificial viscosity.
    pub viscosity: MonaghanViscosity,
    /// How a fluid's physical viscosity (`*MAT_NULL` MU) enters the momentum equation.
    pub viscous_term: ViscousTerm,
    /// LS-DYNA's IDIM = −2: a 2-D model of a body of revolution, x the radius and y the axis, masses per
    /// radian (see `crate::simulation`'s axisymmetric room).
    pub axisymmetric: bool,
    /// A body load of rotation (LS-DYNA's `*LOAD_BODY_RX/RY/RZ`), or none.
    pub rotation: Option<BodyRotation>,
}

/// The body load of a frame spinning at ω(t) = `omega` × `curve`(t) about the line through `centre` along
/// coordinate axis `axis` (LS-DYNA's `*LOAD_BODY_RX/RY/RZ`): every particle feels the centrifugal
/// acceleration ω² r⊥, r⊥ its arm from that line. Its potential is −½ ω² Σ m |r⊥|².
#[derive(Debug, Clone, PartialEq)]
pub struct BodyRotation {
    /// 0, 1 or 2: x, y or z.
    pub axis: usize,
    pub centre: [f64; 3],
    /// Angular velocity (rad per unit time) at curve scale 1.
    pub omega: f64,
    /// (time, scale) points, as `Model::gravity_curve` (empty: scale 1).
    pub curve: Vec<(f64, f64)>,
}

impl BodyRotation {
    /// ω(t)².
    pub fn omega2_at(&self, t: f64) -> f64 {
        let w = self.omega * curve_value(&self.curve, t);
        w * w
    }

    /// The arm r⊥ of a point `x` of a D-dimensional model from the axis (a 2-D model's z is 0).
    pub fn arm<const D: usize>(&self, x: &Vector<D>) -> Vector<D> {
        Vector::<D>::from_fn(|a, _| {
            if a == self.axis {
                0.0
            } else {
                x[a] - self.centre[a]
            }
        })
    }

    fn validate(&self, axisymmetric: bool) -> Result<()> {
        let bad = |message: String| {
            Err(CoreError::InvalidParameter {
                what: "body rotation".into(),
                message,
            })
        };
        if self.axis > 2 {
            return bad(format!("axis {} is not 0, 1 or 2", self.axis));
        }
        if !self.omega.is_finite() || self.centre.iter().any(|c| !c.is_finite()) {
            return bad("omega and the centre must be finite".into());
        }
        if !curve_is_valid(&self.curve) {
            return bad("curve times must be finite and non-decreasing, values finite".into());
        }
        if axisymmetric && (self.axis != 1 || self.centre[0] != 0.0) {
            return bad(
                "an axisymmetric model spins about its axis only (y, through x = 0)".into(),
            );
        }
        Ok(())
    }
}

/// Whether a (time, value) curve has finite values and times that do not decrease.
fn curve_is_valid(curve: &[(f64, f64)]) -> bool {
    curve.windows(2).all(|w| w[1].0 >= w[0].0)
        && curve.iter().all(|(t, v)| t.is_finite() && v.is_finite())
}

/// The physical viscosity's term in the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ViscousTerm {
    /// As a stress, S = 2μ dev D from the velocity gradient, divided like any stress (LS-DYNA's way for a
    /// material with viscosity): two kernel sums, blind to a velocity alternating particle by particle.
    #[default]
    Stress,
    /// Morris, Fox & Zhu's (1997) pair term, Σⱼ mⱼ (μᵢ + μⱼ) xᵢⱼ·∇Wᵢⱼ vᵢⱼ / (ρᵢρⱼ (rᵢⱼ² + η²)), η = 0.01 h̄:
    /// one kernel sum, which damps every mode.
    Morris,
}

impl Default for Control {
    fn default() -> Self {
        Self {
            iform: Iform::Standard,
            ncbs: defaults::NCBS,
            nnei: defaults::NNEI,
            start: defaults::START,
            death: defaults::DEATH_TIME,
            maxvel: defaults::MAXV,
            active_box: None,
            parts_interact: true,
            end_time: 0.0,
            tssfac: defaults::TSSFAC,
            dt_min: 0.0,
            dt_min_factor: 0.0,
            density: DensityUpdate::Continuity,
            viscosity: MonaghanViscosity::lsdyna_default(),
            rotation: None,
            viscous_term: ViscousTerm::Stress,
            axisymmetric: false,
        }
    }
}

/// Everything a simulation needs.
#[derive(Debug, Clone)]
pub struct Model<const D: usize> {
    /// Particles (real ones only).
    pub particles: Particles<D>,
    /// Parts, indexed by `particles.part`.
    pub parts: Vec<Part>,
    /// Controls.
    pub control: Control,
    /// Symmetry planes / rigid walls.
    pub planes: Vec<SymmetryPlane<D>>,
    /// Body acceleration (gravity), scaled in time by `gravity_curve`.
    pub gravity: Vector<D>,
    /// Load curve of the body force (LS-DYNA `*LOAD_BODY` with `*DEFINE_CURVE`): (time, scale) points,
    /// linear in between, constant beyond the ends. Empty: scale 1 at all times.
    pub gravity_curve: Vec<(f64, f64)>,
}

/// Value of a piecewise-linear curve at `t` (constant beyond the ends; 1 if empty).
pub fn curve_value(curve: &[(f64, f64)], t: f64) -> f64 {
    match curve {
        [] => 1.0,
        [only] => only.1,
        _ => {
            if t <= curve[0].0 {
                return curve[0].1;
            }
            for w in curve.windows(2) {
                let ((t0, v0), (t1, v1)) = (w[0], w[1]);
                if t <= t1 {
                    return if t1 > t0 {
                        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
                    } else {
                        v1
                    };
                }
            }
            curve[curve.len() - 1].1
        }
    }
}

impl<const D: usize> Model<D> {
    /// The body acceleration at time `t`.
    pub fn gravity_at(&self, t: f64) -> Vector<D> {
        self.gravity * curve_value(&self.gravity_curve, t)
    }

    /// Checks the whole model: particle fields, parts, controls.
    pub fn validate(&self) -> Result<()> {
        if self.parts.is_empty() {
            return Err(CoreError::InvalidParameter {
                what: "model".into(),
                message: "has no parts".into(),
            });
        }
        for p in &self.parts {
            p.material.validate(&format!("part {}", p.id))?;
            let s = &p.section;
            if !(s.artificial_stress.is_finite()
                && s.artificial_stress >= 0.0
                && s.artificial_stress_n.is_finite()
                && s.artificial_stress_n > 0.0)
            {
                return Err(CoreError::InvalidParameter {
                    what: format!("part {} artificial stress", p.id),
                    message: format!(
                        "need epsilon >= 0 and n > 0, got {} and {}",
                        s.artificial_stress, s.artificial_stress_n
                    ),
                });
            }
            if !(s.hmin > 0.0 && s.hmin <= 1.0 && s.hmax >= 1.0 && s.hmax.is_finite()) {
                return Err(CoreError::InvalidParameter {
                    what: format!("part {} section", p.id),
                    message: format!(
                        "need 0 < HMIN <= 1 <= HMAX, got HMIN = {}, HMAX = {}",
                        s.hmin, s.hmax
                    ),
                });
            }
        }
        self.particles.validate(self.parts.len())?;
        let c = &self.control;
        let positive = |name: &str, v: f64| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(CoreError::InvalidParameter {
                    what: name.into(),
                    message: format!("{v} must be positive"),
                })
            }
        };
        positive("end time", c.end_time)?;
        positive("TSSFAC", c.tssfac)?;
        if !(c.viscosity.alpha >= 0.0 && c.viscosity.beta >= 0.0) {
            return Err(CoreError::InvalidParameter {
                what: "artificial viscosity".into(),
                message: "alpha and beta must be >= 0".into(),
            });
        }
        if let Some(r) = &c.rotation {
            r.validate(c.axisymmetric)?;
        }
        if !curve_is_valid(&self.gravity_curve) {
            return Err(CoreError::InvalidParameter {
                what: "gravity curve".into(),
                message: "times must be finite and non-decreasing, values finite".into(),
            });
        }
        if c.axisymmetric {
            self.validate_axisymmetric()?;
        }
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(CoreError::InvalidParameter {
                what: "gravity".into(),
                message: "must be finite".into(),
            });
        }
        Ok(())
    }

    /// IDIM = −2: a 2-D model in the (r, z) half-plane x > 0, and only what the axisymmetric terms cover.
    fn validate_axisymmetric(&self) -> Result<()> {
        let unsupported =
            |what: &str| Err(CoreError::NotSupported(format!("{what} with IDIM = -2")));
        if D != 2 {
            return Err(CoreError::InvalidParameter {
                what: "axisymmetric model".into(),
                message: format!("must be 2-D (x the radius, y the axis), is {D}-D"),
            });
        }
        let p = &self.particles;
        if let Some(i) = (0..p.len()).find(|&i| !(p.x[i][0] > 0.0)) {
            return Err(CoreError::InvalidParameter {
                what: format!("particle {}", p.id[i]),
                message: format!(
                    "x = {} is not a radius: an axisymmetric model's particles lie at x > 0 (y is the axis)",
                    p.x[i][0]
                ),
            });
        }
        if self.control.density == DensityUpdate::Summation {
            return unsupported("summation density");
        }
        if self
            .parts
            .iter()
            .any(|part| part.material.viscosity() > 0.0)
        {
            return unsupported("a physical viscosity (*MAT_NULL MU)");
        }
        if self
            .parts
            .iter()
            .any(|part| part.section.artificial_stress > 0.0)
        {
            return unsupported("the artificial stress");
        }
        if self
            .parts
            .iter()
            .any(|part| part.section.law.name() == "density")
        {
            return unsupported("the smoothing-length law `density`");
        }
        if self
            .planes
            .iter()
            .any(|pl| pl.shift.is_some_and(|s| s[0] != 0.0))
        {
            return unsupported("a periodic boundary along the radius");
        }
        Ok(())
    }
}
