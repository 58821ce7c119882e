//! The JSON case file, schema version 1. Documented field by field in `docs/case-file.md`.
//!
//! Defaults are filled in while reading, so serialising a parsed case gives the fully resolved case that a
//! run writes as `resolved_case.json`. Unknown fields are rejected everywhere.

use serde::{Deserialize, Serialize};
use sph_core::defaults;

/// The current schema version.
pub const SCHEMA_VERSION: u32 = 1;

/// A whole case.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Must be 1.
    pub schema_version: u32,
    /// A title for output headers.
    #[serde(default)]
    pub title: String,
    /// The unit system the numbers are in (`"si"`, `"kg-mm-ms"`, `"t-mm-s"`, `"g-mm-ms"`, `"g-cm-us"`,
    /// `"g-cm-s"`); with it, materials and speeds are checked against real ones. Optional.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<super::units::Units>,
    /// Global controls (`*CONTROL_SPH`, `*CONTROL_TERMINATION`, `*CONTROL_TIMESTEP`).
    pub control: ControlSpec,
    /// The SPH parts.
    pub parts: Vec<PartSpec>,
    /// Boundary conditions.
    #[serde(default)]
    pub boundaries: Vec<BoundarySpec>,
    /// What to write.
    #[serde(default)]
    pub output: OutputSpec,
}

// serde's defaults: LS-DYNA's, from sph_core::defaults (a deck's blank field and a missing key agree)
fn d_iform() -> i32 {
    defaults::IFORM
}
fn d_ncbs() -> u32 {
    defaults::NCBS
}
fn d_nnei() -> usize {
    defaults::NNEI
}
fn d_death_time() -> f64 {
    defaults::DEATH_TIME
}
fn d_maxv() -> f64 {
    defaults::MAXV
}
fn d_tssfac() -> f64 {
    defaults::TSSFAC
}
fn d_v0() -> f64 {
    defaults::EOS_V0
}
fn d_epso() -> f64 {
    1.0
}
fn d_cslh() -> f64 {
    defaults::CSLH
}
fn d_hmin() -> f64 {
    defaults::HMIN
}
fn d_hmax() -> f64 {
    defaults::HMAX
}
fn d_q1() -> f64 {
    defaults::Q1
}
fn d_q2() -> f64 {
    defaults::Q2
}
fn d_no_cutoff() -> f64 {
    defaults::NO_PRESSURE_CUTOFF
}
fn d_fs() -> f64 {
    defaults::PLASTIC_KINEMATIC_FS
}

/// Global controls.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Space dimension: 1, 2 or 3, or −2: axisymmetric, 2-D with x the radius and y the axis, masses per
    /// radian (LS-DYNA IDIM).
    pub idim: i32,
    /// Particle approximation (IFORM): 0 standard, 2 symmetric, 5 fluid.
    #[serde(default = "d_iform")]
    pub iform: i32,
    /// Steps between re-sorting particles by cell (NCBS).
    #[serde(default = "d_ncbs")]
    pub ncbs: u32,
    /// Expected neighbours per particle, sizes the first allocation (NNEI).
    #[serde(default = "d_nnei")]
    pub nnei: usize,
    /// Time at which particle interactions start (START).
    #[serde(default)]
    pub start: f64,
    /// SPH death time (DT of `*CONTROL_SPH`).
    #[serde(default = "d_death_time")]
    pub death_time: f64,
    /// Particles faster than this are deactivated (MAXV of `*CONTROL_SPH`).
    #[serde(default = "d_maxv")]
    pub maxvel: f64,
    /// The box outside which particles are deactivated (BOXID of `*CONTROL_SPH`, `*DEFINE_BOX`).
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub active_box: Option<ActiveBoxSpec>,
    /// CONT: 0 parts interact, 1 they don't.
    #[serde(default)]
    pub cont: i32,
    /// Simulated end time (ENDTIM), required.
    pub end_time: f64,
    /// The run also ends after this many steps (ENDCYC; 0: no limit).
    #[serde(default)]
    pub end_cycle: u64,
    /// Time-step scale factor (TSSFAC).
    #[serde(default = "d_tssfac")]
    pub tssfac: f64,
    /// The run stops if the time step falls below this.
    #[serde(default)]
    pub dt_min: f64,
    /// LS-DYNA's DTMIN: the run also stops if the time step falls below this fraction of the first one
    /// (0: off). The run records the resulting absolute floor in `dt_min` of its resolved case.
    #[serde(default)]
    pub dtmin: f64,
    /// Interval between particle outputs; same as `output.interval` (LS-DYNA's d3plot DT).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_interval: Option<f64>,
    /// Body acceleration, `idim` or 3 components.
    #[serde(default)]
    pub gravity: Vec<f64>,
    /// Time scaling of the body force: `[[t, scale], …]`, linear in between, constant beyond the ends
    /// (LS-DYNA `*LOAD_BODY` with a `*DEFINE_CURVE`). Empty: full gravity from the start.
    #[serde(default)]
    pub gravity_curve: Vec<[f64; 2]>,
    /// A body load of rotation (LS-DYNA's `*LOAD_BODY_RX/RY/RZ`): the centrifugal force of a frame
    /// spinning about a coordinate axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<RotationSpec>,
    /// `continuity` (default) or `summation`.
    #[serde(default)]
    pub density_update: DensityUpdateSpec,
    /// Artificial viscosity.
    #[serde(default)]
    pub viscosity: ViscositySpec,
    /// How `*MAT_NULL` MU enters the momentum equation: `stress` (default) or `morris`.
    #[serde(default)]
    pub viscous_term: ViscousTermSpec,
}

impl ControlSpec {
    /// The dimension of the model's space: `idim`, or 2 for an axisymmetric case.
    pub fn dimension(&self) -> usize {
        if self.axisymmetric() {
            2
        } else {
            self.idim.clamp(1, 3) as usize
        }
    }

    /// Whether the case is axisymmetric (IDIM = −2).
    pub fn axisymmetric(&self) -> bool {
        self.idim == -2
    }
}

/// The frame's spin: ω(t) = `omega` × `curve`(t) about the line through `centre` along `axis`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotationSpec {
    /// `"x"`, `"y"` or `"z"` (a 2-D model's plane spins about `"z"`; an axisymmetric one about `"y"`).
    pub axis: String,
    /// A point of the axis (`idim` or 3 components; default the origin).
    #[serde(default)]
    pub centre: Vec<f64>,
    /// Angular velocity in radians per unit time, at curve scale 1.
    pub omega: f64,
    /// Time scaling `[[t, scale], …]` as `gravity_curve` (empty: ω from the start).
    #[serde(default)]
    pub curve: Vec<[f64; 2]>,
}

impl RotationSpec {
    /// The axis as 0, 1 or 2 (None for any other name).
    pub fn axis_index(&self) -> Option<usize> {
        ["x", "y", "z"].iter().position(|a| *a == self.axis)
    }
}

/// The physical viscosity's term.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ViscousTermSpec {
    /// S = 2μ dev D, as any stress (LS-DYNA's way).
    #[default]
    Stress,
    /// Morris, Fox & Zhu (1997).
    Morris,
}

/// Density update.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum DensityUpdateSpec {
    /// Integrate the continuity equation.
    #[default]
    Continuity,
    /// Kernel summation.
    Summation,
}

/// The active box: particles outside it (at the start, or when they leave it) are deactivated, kept in
/// the output with `active` = 0.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ActiveBoxSpec {
    /// Lower corner (`idim` components).
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
}

/// Monaghan viscosity: LS-DYNA's Q1/Q2 (β = Q1, α = Q2), or α/β directly (which win).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// Quadratic coefficient Q1 (default 1.5).
    #[serde(default = "d_q1")]
    pub q1: f64,
    /// Linear coefficient Q2 (default 0.06).
    #[serde(default = "d_q2")]
    pub q2: f64,
    /// Linear coefficient α (default Q2).
    #[serde(default)]
    pub alpha: Option<f64>,
    /// Quadratic coefficient β (default Q1).
    #[serde(default)]
    pub beta: Option<f64>,
}

impl Default for ViscositySpec {
    fn default() -> Self {
        Self {
            q1: d_q1(),
            q2: d_q2(),
            alpha: None,
            beta: None,
        }
    }
}

/// One SPH part.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    /// Part id (PID), unique, positive.
    pub id: u32,
    /// Part name.
    #[serde(default)]
    pub name: String,
    /// Where the particles come from.
    pub geometry: GeometrySpec,
    /// Smoothing-length parameters (`*SECTION_SPH`).
    #[serde(default)]
    pub section: SectionSpec,
    /// Material.
    pub material: MaterialSpec,
    /// Equation of state (for materials that need one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eos: Option<EosSpec>,
    /// Initial velocity, `idim` or 3 components.
    #[serde(default)]
    pub initial_velocity: Vec<f64>,
    /// A velocity component that varies along an axis, added to `initial_velocity` (e.g. a bending mode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_velocity_curve: Option<VelocityCurveSpec>,
    /// Velocity components held at zero (LS-DYNA's translational constraints): any of `x`, `y`, `z`, e.g.
    /// `"xyz"` for a clamped part.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub fixed: String,
    /// Initial specific internal energy (default: the EOS's E0/ρ₀).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_internal_energy: Option<f64>,
    /// Initial pressure: sets the internal energy that gives it (EOS linear in energy only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_pressure: Option<f64>,
    /// First node id of generated particles (default: after the previous part's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_id: Option<u64>,
}

/// One velocity component as a piecewise-linear function of one coordinate (constant beyond the ends).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VelocityCurveSpec {
    /// The coordinate it varies along: `x`, `y` or `z`.
    pub along: String,
    /// The velocity component it gives: `x`, `y` or `z`.
    pub component: String,
    /// `[[coordinate, velocity], …]`, coordinates increasing.
    pub points: Vec<[f64; 2]>,
}

/// The geometry source of a part.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum GeometrySpec {
    /// A box lattice.
    #[serde(alias = "cube")]
    Box(BoxSpec),
    /// A hexahedral mesh converted to particles.
    Mesh(MeshSpec),
    /// A 2-D profile revolved about an axis.
    Revolve(RevolveSpec),
    /// A sphere, disc or segment (hollow if asked) cut from a lattice.
    #[serde(alias = "disc")]
    Sphere(SphereSpec),
    /// Particles read from a file (.k with `*NODE` + `*ELEMENT_SPH`, or an sph `.vtu`).
    Particles(ParticleFileSpec),
}

/// A box lattice: corners and a spacing or cell counts.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Lower corner (`idim` components).
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
    /// Particle spacing d.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// Cells along each axis (instead of `spacing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counts: Option<Vec<usize>>,
    /// LS-PrePost's fill percentage: only the first part of the box along one axis is filled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fill: Option<FillSpec>,
}

/// Fill a percentage of a box along one axis.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FillSpec {
    /// `x`, `y` or `z`.
    pub axis: String,
    /// Percentage of the box's cells along that axis, counted from `min` (0 < percent ≤ 100).
    pub percent: f64,
}

/// A sphere (a disc in 2-D, a segment in 1-D) of cells of a lattice centred on it, hollow when
/// `inner_radius` > 0.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    /// Centre (`idim` components).
    pub centre: Vec<f64>,
    /// Outer radius.
    pub radius: f64,
    /// Inner radius (0: solid).
    #[serde(default)]
    pub inner_radius: f64,
    /// Lattice spacing d.
    pub spacing: f64,
}

/// A hexahedral mesh file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Path, relative to the case file (.vtk, .vtu, .k).
    pub file: String,
    /// n: n³ particles per hexahedron (1 = element centre).
    #[serde(default = "d_per_element")]
    pub per_element: u32,
    /// Only the elements of this mesh part (default: all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_part: Option<u32>,
    /// Extra folders (relative to the case file) where `*INCLUDE` files of a `.k` mesh are looked for.
    #[serde(default)]
    pub include_paths: Vec<String>,
}

fn d_per_element() -> u32 {
    1
}

/// A profile revolved about an axis.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RevolveSpec {
    /// CSV file of `r,z` points, relative to the case file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile_file: Option<String>,
    /// Inline profile points `[[r, z], …]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<[f64; 2]>>,
    /// `"x"`, `"y"`, `"z"`, or `{"point": [x, y, z], "direction": [dx, dy, dz]}`.
    pub axis: AxisSpec,
    /// Lattice spacing.
    pub spacing: f64,
    /// Sector angle in degrees.
    #[serde(default = "d_angle")]
    pub angle: f64,
}

/// An axis of revolution.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum AxisSpec {
    /// A coordinate axis through the origin: `"x"`, `"y"` or `"z"`.
    Named(String),
    /// A line through a point.
    Line(AxisLineSpec),
}

/// The line through `point` along `direction`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AxisLineSpec {
    /// A point on the axis (z = 0 of the profile).
    pub point: [f64; 3],
    /// Direction of +z of the profile.
    pub direction: [f64; 3],
}

fn d_angle() -> f64 {
    360.0
}

/// A particle file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ParticleFileSpec {
    /// Path, relative to the case file.
    pub file: String,
    /// Only particles of this part id in the file (default: all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file_part: Option<u32>,
}

/// `*SECTION_SPH`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// h₀ = CSLH × spacing.
    #[serde(default = "d_cslh")]
    pub cslh: f64,
    /// Minimum h / h₀.
    #[serde(default = "d_hmin")]
    pub hmin: f64,
    /// Maximum h / h₀.
    #[serde(default = "d_hmax")]
    pub hmax: f64,
    /// If > 0, the initial h of every particle.
    #[serde(default)]
    pub sphini: f64,
    /// Built-in smoothing-length law: `divergence` (default), `constant` or `density`.
    #[serde(default = "d_law")]
    pub h_law: String,
    /// ε of Monaghan's artificial stress against the tensile instability (default 0.3 for solids, 0 for
    /// fluids; 0 turns it off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_stress: Option<f64>,
    /// Its exponent n (default 4).
    #[serde(default = "d_four")]
    pub artificial_stress_n: f64,
    /// The pressure its stress takes: `neighbourhood` (default, the Shepard average) or `particle` (Gray,
    /// Monaghan & Swift's own).
    #[serde(default = "d_neighbourhood")]
    pub artificial_stress_pressure: String,
}

impl SectionSpec {
    /// The artificial stress of a part whose section names none: sph's default for a solid, none for a
    /// fluid or in an axisymmetric case (which has no artificial stress yet).
    pub fn default_artificial_stress(material: &MaterialSpec, axisymmetric: bool) -> f64 {
        if matches!(material, MaterialSpec::Null(_)) || axisymmetric {
            0.0
        } else {
            sph_core::defaults::ARTIFICIAL_STRESS_SOLID
        }
    }
}

fn d_neighbourhood() -> String {
    "neighbourhood".into()
}

fn d_four() -> f64 {
    defaults::ARTIFICIAL_STRESS_N
}

fn d_law() -> String {
    "divergence".into()
}

impl Default for SectionSpec {
    fn default() -> Self {
        Self {
            cslh: d_cslh(),
            hmin: d_hmin(),
            hmax: d_hmax(),
            sphini: 0.0,
            h_law: d_law(),
            artificial_stress: None,
            artificial_stress_n: d_four(),
            artificial_stress_pressure: d_neighbourhood(),
        }
    }
}

/// A material with LS-DYNA's parameter names (lower case).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum MaterialSpec {
    /// `*MAT_NULL` (009).
    Null(NullSpec),
    /// `*MAT_ELASTIC` (001).
    Elastic(ElasticSpec),
    /// `*MAT_PLASTIC_KINEMATIC` (003).
    PlasticKinematic(PlasticKinematicSpec),
    /// `*MAT_JOHNSON_COOK` (015).
    JohnsonCook(JohnsonCookSpec),
}

/// `*MAT_NULL`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NullSpec {
    /// Density RO.
    pub ro: f64,
    /// Pressure cut-off PC (≤ 0).
    #[serde(default = "d_no_cutoff")]
    pub pc: f64,
    /// Dynamic viscosity MU.
    #[serde(default)]
    pub mu: f64,
}

/// `*MAT_ELASTIC`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ElasticSpec {
    /// Density.
    pub ro: f64,
    /// Young's modulus.
    pub e: f64,
    /// Poisson's ratio.
    pub pr: f64,
}

/// `*MAT_PLASTIC_KINEMATIC`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlasticKinematicSpec {
    /// Density.
    pub ro: f64,
    /// Young's modulus.
    pub e: f64,
    /// Poisson's ratio.
    pub pr: f64,
    /// Yield stress.
    pub sigy: f64,
    /// Tangent modulus.
    #[serde(default)]
    pub etan: f64,
    /// Hardening parameter (0 kinematic, 1 isotropic).
    #[serde(default)]
    pub beta: f64,
    /// Cowper–Symonds C.
    #[serde(default)]
    pub src: f64,
    /// Cowper–Symonds P.
    #[serde(default)]
    pub srp: f64,
    /// Failure strain.
    #[serde(default = "d_fs")]
    pub fs: f64,
}

/// `*MAT_JOHNSON_COOK`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JohnsonCookSpec {
    /// Density.
    pub ro: f64,
    /// Shear modulus.
    pub g: f64,
    /// Young's modulus.
    #[serde(default)]
    pub e: f64,
    /// Poisson's ratio.
    #[serde(default)]
    pub pr: f64,
    /// A, B, N, C, M of the flow stress.
    pub a: f64,
    /// See `a`.
    pub b: f64,
    /// See `a`.
    pub n: f64,
    /// See `a`.
    pub c: f64,
    /// See `a`.
    pub m: f64,
    /// Melt temperature.
    pub tm: f64,
    /// Room temperature.
    pub tr: f64,
    /// Reference strain rate.
    #[serde(default = "d_epso")]
    pub epso: f64,
    /// Specific heat.
    pub cp: f64,
    /// Pressure cut-off.
    #[serde(default = "d_no_cutoff")]
    pub pc: f64,
    /// Spall type.
    #[serde(default)]
    pub spall: f64,
    /// Damage constants D1–D5 of the failure strain (all 0: no damage).
    #[serde(default)]
    pub d1: f64,
    /// See `d1`.
    #[serde(default)]
    pub d2: f64,
    /// See `d1`.
    #[serde(default)]
    pub d3: f64,
    /// See `d1`.
    #[serde(default)]
    pub d4: f64,
    /// See `d1`.
    #[serde(default)]
    pub d5: f64,
    /// The smallest failure strain (default 1e-6, LS-DYNA's).
    #[serde(default = "d_efmin")]
    pub efmin: f64,
}

fn d_efmin() -> f64 {
    1e-6
}

/// Equations of state.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum EosSpec {
    /// Ideal gas.
    IdealGas(IdealGasSpec),
    /// Murnaghan / Tait.
    Murnaghan(MurnaghanSpec),
    /// `*EOS_LINEAR_POLYNOMIAL`.
    LinearPolynomial(LinearPolynomialSpec),
    /// `*EOS_GRUNEISEN`.
    Gruneisen(GruneisenSpec),
}

/// Ideal gas.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct IdealGasSpec {
    /// Ratio of specific heats.
    pub gamma: f64,
}

/// Murnaghan: give `k0`, or `c0` (reference sound speed, K₀ = ρ₀c₀²/γ).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MurnaghanSpec {
    /// Exponent γ.
    pub gamma: f64,
    /// Bulk modulus K₀.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k0: Option<f64>,
    /// Reference sound speed c₀.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c0: Option<f64>,
}

/// `*EOS_LINEAR_POLYNOMIAL`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinearPolynomialSpec {
    /// C0 … C6.
    #[serde(default)]
    pub c0: f64,
    /// See `c0`.
    #[serde(default)]
    pub c1: f64,
    /// See `c0`.
    #[serde(default)]
    pub c2: f64,
    /// See `c0`.
    #[serde(default)]
    pub c3: f64,
    /// See `c0`.
    #[serde(default)]
    pub c4: f64,
    /// See `c0`.
    #[serde(default)]
    pub c5: f64,
    /// See `c0`.
    #[serde(default)]
    pub c6: f64,
    /// Initial internal energy per reference volume.
    #[serde(default)]
    pub e0: f64,
    /// Initial relative volume.
    #[serde(default = "d_v0")]
    pub v0: f64,
}

/// `*EOS_GRUNEISEN`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GruneisenSpec {
    /// Bulk sound speed C.
    pub c: f64,
    /// S1.
    pub s1: f64,
    /// S2.
    #[serde(default)]
    pub s2: f64,
    /// S3.
    #[serde(default)]
    pub s3: f64,
    /// γ₀.
    pub gamma0: f64,
    /// a.
    #[serde(default)]
    pub a: f64,
    /// Initial internal energy per reference volume.
    #[serde(default)]
    pub e0: f64,
    /// Initial relative volume.
    #[serde(default = "d_v0")]
    pub v0: f64,
}

/// A boundary condition.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum BoundarySpec {
    /// `*BOUNDARY_SPH_SYMMETRY_PLANE`.
    SymmetryPlane(SymmetryPlaneSpec),
    /// `*RIGIDWALL_PLANAR` (frictionless): like a symmetry plane, but it pushes only.
    RigidWall(SymmetryPlaneSpec),
    /// A periodic pair of faces across one axis (sph's own; LS-DYNA's SPH has no keyword for it).
    Periodic(PeriodicSpec),
}

/// Periodic boundaries along one axis: what leaves through one face comes in through the other, and the
/// particles near either face see those near the other as neighbours.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeriodicSpec {
    /// `x`, `y` or `z`.
    pub axis: String,
    /// The lower face's coordinate.
    pub min: f64,
    /// The upper face's coordinate (the period is max − min).
    pub max: f64,
}

/// A symmetry plane by LS-DYNA's tail and head vectors (normal from tail to head, into the body).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SymmetryPlaneSpec {
    /// VTX, VTY, VTZ: a point on the plane.
    pub tail: Vec<f64>,
    /// VHX, VHY, VHZ.
    pub head: Vec<f64>,
    /// A no-slip plane (sph's own, symmetry planes only): the whole velocity vanishes on it, not only its
    /// normal part.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub no_slip: bool,
    /// A no-slip plane's velocity along itself (`idim` components; default at rest): a Couette flow's lid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
}

fn d_formats() -> Vec<String> {
    vec!["vtu".into()]
}

fn d_compression() -> String {
    "zlib".into()
}
fn d_h5_compression() -> String {
    "deflate".into()
}

/// Output settings.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Time between particle outputs (default: end_time / 20).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interval: Option<f64>,
    /// Time between `history.csv` lines (0: every step).
    #[serde(default)]
    pub history_interval: f64,
    /// Particle formats: `vtu` (and `h5` with the hdf5 feature).
    #[serde(default = "d_formats")]
    pub formats: Vec<String>,
    /// Point-data fields (default: all the model has).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<String>>,
    /// Whether ghost particles are written (flagged by a `ghost` field).
    #[serde(default)]
    pub ghosts: bool,
    /// `zlib` (default) or `none`.
    #[serde(default = "d_compression")]
    pub compression: String,
    /// `deflate` (default: shuffle + deflate level 1) or `none` for the HDF5 datasets.
    #[serde(default = "d_h5_compression")]
    pub h5_compression: String,
    /// Write a checkpoint (`checkpoint_NNNNNNNN.sphstate`, a full restart state) every this many steps
    /// (0: none). The last two are kept.
    #[serde(default)]
    pub checkpoint_steps: u64,
    /// Also write a checkpoint when this many wall-clock seconds have passed since the last (0: never).
    #[serde(default)]
    pub checkpoint_wall_seconds: f64,
    /// Ids of particles whose state is written at the history interval to `particles_history.csv`
    /// (LS-DYNA's `*DATABASE_HISTORY_NODE`).
    #[serde(default)]
    pub history_particles: Vec<u64>,
    /// Probes sampled at the history interval into `probes.csv`.
    #[serde(default)]
    pub probes: Vec<ProbeSpec>,
}

/// The fields a point probe reads by default.
pub const PROBE_FIELDS: [&str; 3] = ["pressure", "density", "velocity"];

/// The fields a point probe can read.
pub const PROBE_FIELDS_ALL: [&str; 7] = [
    "pressure",
    "density",
    "velocity",
    "internal_energy",
    "stress",
    "plastic_strain",
    "temperature",
];

/// A probe: the fields at a `point` (interpolated with the kernel, Shepard-normalised), or the free
/// surface along a `line` (the distance from its start of the last point where the particles' volume
/// fraction is at least ½).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Its name, the prefix of its columns in `probes.csv`.
    pub name: String,
    /// The point (one coordinate per dimension).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<Vec<f64>>,
    /// What a point probe reads (default pressure, density, velocity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<String>>,
    /// The line of a free-surface gauge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<ProbeLineSpec>,
}

/// A gauge's line, from a point below the surface (on the floor, say) to one above it.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProbeLineSpec {
    /// Where the line starts (the height is measured from here).
    pub from: Vec<f64>,
    /// Where it ends.
    pub to: Vec<f64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            interval: None,
            history_interval: 0.0,
            formats: d_formats(),
            fields: None,
            ghosts: false,
            compression: d_compression(),
            h5_compression: d_h5_compression(),
            checkpoint_steps: 0,
            checkpoint_wall_seconds: 0.0,
            history_particles: Vec::new(),
            probes: Vec::new(),
        }
    }
}
