//! Errors of the solver. They carry the data needed to find the culprit (particle id, field, step, time).

/// Everything that can go wrong while building or running a simulation.
#[derive(Debug, thiserror::Error)]
pub enum CoreError {
    /// Input arrays of a particle set do not have the same length.
    #[error("particle field `{field}` has {len} entries, expected {expected}")]
    LengthMismatch {
        field: &'static str,
        len: usize,
        expected: usize,
    },
    /// A particle field that must be positive and finite is not.
    #[error("particle {id}: {field} = {value} (must be positive and finite)")]
    NonPositive {
        field: &'static str,
        id: u64,
        value: f64,
    },
    /// A particle field that must be finite is not.
    #[error("particle {id}: {field} is not finite")]
    NonFiniteInput { field: &'static str, id: u64 },
    /// Two particles sit on top of each other (of the parts named, which overlap when they differ).
    #[error(
        "particles {a} (of {part_a}) and {b} (of {part_b}) are {distance:e} apart, closer than 1e-6 of \
         their spacing: {}",
        if part_a == part_b {
            format!("{part_a} has particles on top of each other (a lattice generated twice?)")
        } else {
            format!("{part_a} and {part_b} overlap; move one of them, or cut it where they meet")
        }
    )]
    Coincident {
        a: u64,
        b: u64,
        distance: f64,
        part_a: String,
        part_b: String,
    },
    /// A particle refers to a part that does not exist.
    #[error("particle {id} refers to part index {part}, but the model has {parts} parts")]
    UnknownPart { id: u64, part: usize, parts: usize },
    /// A model parameter is out of range.
    #[error("{what}: {message}")]
    InvalidParameter { what: String, message: String },
    /// Something the model asks for is not implemented.
    #[error("not supported yet: {0}")]
    NotSupported(String),
    /// A field became NaN or infinite during the run.
    #[error("{field} of particle {id} became non-finite at step {step}, time {time:e}")]
    NonFinite {
        field: &'static str,
        id: u64,
        step: u64,
        time: f64,
    },
    /// A field left the range its physics allows (density ≤ 0, an ideal gas's energy < 0, c² < 0).
    #[error("{field} of particle {id} became {value:e} at step {step}, time {time:e}: {why}")]
    Unphysical {
        field: &'static str,
        id: u64,
        value: f64,
        step: u64,
        time: f64,
        why: &'static str,
    },
    /// Every particle with a variable smoothing length sits at HMIN·h₀.
    #[error("the smoothing length of every particle fell to HMIN = {hmin} × h0 at step {step}, time {time:e} (e.g. particle {id}): the body is compressed past what its section allows")]
    SmoothingLengthCollapse {
        id: u64,
        hmin: f64,
        step: u64,
        time: f64,
    },
    /// The time step collapsed.
    #[error("time step {dt:e} fell below the minimum {dt_min:e} at step {step}, time {time:e} (limited by particle {id})")]
    TimeStepTooSmall {
        dt: f64,
        dt_min: f64,
        step: u64,
        time: f64,
        id: u64,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;
