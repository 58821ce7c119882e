//! The small shared types every module uses: vectors and tensors of the space dimension `D`.

/// A D-dimensional vector of f64.
pub type Vector<const D: usize> = nalgebra::SVector<f64, D>;
/// A D×D matrix of f64 (stress, velocity gradient).
pub type Tensor<const D: usize> = nalgebra::SMatrix<f64, D, D>;
