//! `sph-reference`: what the tests, the examples and `cargo xtask validate` measure the solver against,
//! kept apart from the solver so that neither reads the other's code.
//!
//! - [`riemann`]: the exact solution of the ideal-gas Riemann problem (the Sod shock tube's reference);
//! - [`sedov`]: the self-similar Sedov–Taylor point blast (shock radius and profiles, planar, cylindrical
//!   and spherical);
//! - [`axisym_fe`]: an explicit axisymmetric finite-element solver for Taylor bars, on the same `sph-core`
//!   material code as the particles, which separates the SPH's error from the model's;
//! - [`taylor`]: how a Taylor bar at rest is measured (length, mushroom diameter, profile, plastic heat);
//! - [`uniaxial_fe`]: a bar in uniaxial strain striking a rigid wall, on a row of finite elements: the
//!   rebound of an elastic-plastic bar, which has no closed form.

pub mod axisym_fe;
pub mod riemann;
pub mod sedov;
pub mod taylor;
pub mod uniaxial_fe;
