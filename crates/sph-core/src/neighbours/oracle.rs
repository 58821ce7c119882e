//! The brute-force neighbour search, the test oracle of the cell list.

use crate::types::Vector;

/// The test oracle: every j ≠ i with `|xᵢ − xⱼ| < support · (hᵢ + hⱼ)/2`, in increasing j.
pub fn brute_force<const D: usize>(x: &[Vector<D>], h: &[f64], support: f64, i: usize) -> Vec<u32> {
    brute_force_with_skin(x, h, support, 0.0, i)
}

/// [`brute_force`] with a skin: every j ≠ i with `|xᵢ − xⱼ| < support · (hᵢ + hⱼ)/2 + skin`.
pub fn brute_force_with_skin<const D: usize>(
    x: &[Vector<D>],
    h: &[f64],
    support: f64,
    skin: f64,
    i: usize,
) -> Vec<u32> {
    (0..x.len())
        .filter(|&j| {
            j != i && {
                let rmax = support * 0.5 * (h[i] + h[j]) + skin;
                (x[j] - x[i]).norm_squared() < rmax * rmax
            }
        })
        .map(|j| j as u32)
        .collect()
}
