//! How regular a particle set is. The LS-DYNA SPH talk warns that only regular lattices give correct
//! results (its Taylor bar: regular mesh correct, irregular not); this report says which one you have.
//!
//! Measured: count, total mass and volume, bounding box; nearest-neighbour distance (min/median/max,
//! relative to the median spacing); coefficient of variation and max/min ratio of the masses; neighbours
//! inside 2h with h = CSLH × spacing; and the Shepard sum Σⱼ Vⱼ W(xᵢ − xⱼ, hᵢ) (self included), ≈ 1 for
//! interior particles of a regular lattice. Interior particles are those whose kernel-weighted first moment
//! |Σⱼ Vⱼ (xⱼ − xᵢ) Wᵢⱼ| is below 0.05 h (a free surface makes it one-sided).
//! The set is flagged irregular when max/min nearest-neighbour distance > 1.5, the mass ratio > 2, or the
//! interior Shepard sum leaves [0.95, 1.05].

use sph_core::neighbours::CellList;
use sph_core::{CubicSpline, Kernel, Vector};

use crate::human;
use crate::particle_set::ParticleSet;

/// The regularity report.
#[derive(Debug, Clone, PartialEq)]
pub struct RegularityReport {
    /// Number of particles.
    pub count: usize,
    /// Σ mass.
    pub total_mass: f64,
    /// Σ volume (0 if the volumes are unknown).
    pub total_volume: f64,
    /// Bounding box.
    pub bbox: ([f64; 3], [f64; 3]),
    /// The spacing distances are measured against (median of the particles' spacing, or of the
    /// nearest-neighbour distances when spacing is unknown).
    pub spacing: f64,
    /// Nearest-neighbour distance / spacing: min, median, max.
    pub nn: [f64; 3],
    /// Where the closest pair is.
    pub closest_at: [f64; 3],
    /// Coefficient of variation of the masses.
    pub mass_cv: f64,
    /// Max / min mass.
    pub mass_ratio: f64,
    /// Neighbours inside 2h: min, mean, max.
    pub neighbours: [f64; 3],
    /// Shepard sum over interior particles: min, mean, max (NaN if there are none).
    pub shepard: [f64; 3],
    /// Number of interior particles.
    pub interior: usize,
    /// Why the set is irregular (empty: regular).
    pub reasons: Vec<String>,
}

impl RegularityReport {
    /// Whether no criterion flagged the set.
    pub fn is_regular(&self) -> bool {
        self.reasons.is_empty()
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Computes the report with h = `cslh` × spacing.
pub fn regularity(set: &ParticleSet, cslh: f64) -> RegularityReport {
    let bad = set
        .x
        .iter()
        .filter(|p| p.iter().any(|c| !c.is_finite()))
        .count();
    if bad > 0 {
        // measure the rest; a cell list over infinite coordinates has no size
        let mut finite = ParticleSet::new(set.dim);
        for i in 0..set.len() {
            if set.x[i].iter().all(|c| c.is_finite()) {
                finite.push_from(set, i);
            }
        }
        let mut r = regularity(&finite, cslh);
        r.reasons.push(format!(
            "{bad} particles have non-finite positions (left out of this report)"
        ));
        return r;
    }
    match set.dim {
        1 => report::<1>(set, cslh),
        2 => report::<2>(set, cslh),
        _ => report::<3>(set, cslh),
    }
}

fn report<const D: usize>(set: &ParticleSet, cslh: f64) -> RegularityReport {
    let n = set.len();
    let x: Vec<Vector<D>> = set
        .x
        .iter()
        .map(|p| {
            let mut v = Vector::<D>::zeros();
            for a in 0..D {
                v[a] = p[a];
            }
            v
        })
        .collect();
    let bbox = set.bounding_box().unwrap_or(([0.0; 3], [0.0; 3]));
    let mut reasons = Vec::new();
    let mut sp: Vec<f64> = set.spacing.iter().cloned().filter(|s| *s > 0.0).collect();
    let mut spacing = median(&mut sp);
    if !spacing.is_finite() {
        // unknown spacing: estimate from the bounding box and count
        let ext: f64 = (0..D)
            .map(|a| (bbox.1[a] - bbox.0[a]).max(1e-300))
            .product();
        spacing = (ext / n.max(1) as f64).powf(1.0 / D as f64);
    }
    let mut cells = CellList::<D>::new();
    let nn = nearest_neighbours(&x, spacing, &mut cells);
    let mut nn_sorted: Vec<f64> = nn.iter().cloned().filter(|d| d.is_finite()).collect();
    let nn_med = median(&mut nn_sorted);
    if set.spacing.iter().all(|s| *s <= 0.0) && nn_med.is_finite() {
        spacing = nn_med;
    }
    let (nn_min, nn_max) = nn_sorted
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        });
    let closest = (0..n).min_by(|&a, &b| nn[a].total_cmp(&nn[b])).unwrap_or(0);
    let closest_at = set.x.get(closest).copied().unwrap_or([0.0; 3]);
    if n >= 2 && nn_min > 0.0 && nn_max / nn_min > 1.5 {
        reasons.push(format!(
            "nearest-neighbour distances vary by {:.2}x (more than 1.5x); the closest pair is near {}",
            nn_max / nn_min,
            human::point(&closest_at, D)
        ));
    }
    if n >= 2 && nn_min <= 0.0 {
        reasons.push(format!(
            "coincident particles near {}",
            human::point(&closest_at, D)
        ));
    }
    let (mean_m, var, mass_ratio) = mass_figures(set, &mut reasons);
    let (mut nb, sh, interior) =
        neighbours_and_shepard(set, &x, (spacing, cslh), &mut cells, &mut reasons);
    if n == 0 {
        nb = [0.0; 3];
    }
    RegularityReport {
        count: n,
        total_mass: set.total_mass(),
        total_volume: set.total_volume(),
        bbox,
        spacing,
        nn: [nn_min / spacing, nn_med / spacing, nn_max / spacing],
        closest_at,
        mass_cv: if mean_m > 0.0 {
            var.sqrt() / mean_m
        } else {
            0.0
        },
        mass_ratio,
        neighbours: nb,
        shepard: sh,
        interior,
        reasons,
    }
}

/// Every particle's nearest-neighbour distance: searched within about 2 spacings, the radius widened until
/// every particle has one (infinite for a lone particle).
fn nearest_neighbours<const D: usize>(
    x: &[Vector<D>],
    spacing: f64,
    cells: &mut CellList<D>,
) -> Vec<f64> {
    let n = x.len();
    let mut nn = vec![f64::INFINITY; n];
    let mut radius = 1.5 * spacing;
    for _ in 0..8 {
        let h = vec![radius; n];
        cells.build_all(x, &h, 1.0, n);
        for i in 0..n {
            for j in cells.list.of(i) {
                let r = (x[i] - x[j as usize]).norm();
                nn[i] = nn[i].min(r);
            }
        }
        if nn.iter().all(|d| d.is_finite()) || n < 2 {
            break;
        }
        radius *= 2.0;
    }
    nn
}

/// The mean mass, its variance and the ratio of the largest to the smallest; notes masses that vary by
/// more than 2×.
fn mass_figures(set: &ParticleSet, reasons: &mut Vec<String>) -> (f64, f64, f64) {
    let n = set.len();
    let mean_m = set.total_mass() / n.max(1) as f64;
    let var = set.mass.iter().map(|m| (m - mean_m).powi(2)).sum::<f64>() / n.max(1) as f64;
    let (m_lo, m_hi) = set
        .mass
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &m| {
            (lo.min(m), hi.max(m))
        });
    let mass_ratio = if m_lo > 0.0 {
        m_hi / m_lo
    } else {
        f64::INFINITY
    };
    if n >= 2 && mass_ratio > 2.0 {
        let lightest = (0..n)
            .min_by(|&a, &b| set.mass[a].total_cmp(&set.mass[b]))
            .unwrap_or(0);
        let at = set.x[lightest];
        reasons.push(format!(
            "particle masses vary by {mass_ratio:.2}x (more than 2x); the lightest is near {}",
            human::point(&at, set.dim)
        ));
    }
    (mean_m, var, mass_ratio)
}

/// The neighbour counts (min, mean, max) and the interior particles' Shepard sums (min, mean, max, NaN
/// without interior particles) with h = CSLH × the local spacing, and how many are interior; notes sums
/// outside [0.95, 1.05].
fn neighbours_and_shepard<const D: usize>(
    set: &ParticleSet,
    x: &[Vector<D>],
    (spacing, cslh): (f64, f64),
    cells: &mut CellList<D>,
    reasons: &mut Vec<String>,
) -> ([f64; 3], [f64; 3], usize) {
    let n = set.len();
    // neighbours and Shepard sums with h = cslh × local spacing
    let h: Vec<f64> = (0..n)
        .map(|i| {
            cslh * if set.spacing[i] > 0.0 {
                set.spacing[i]
            } else {
                spacing
            }
        })
        .collect();
    let vol: Vec<f64> = (0..n)
        .map(|i| {
            if set.volume[i] > 0.0 {
                set.volume[i]
            } else {
                spacing.powi(D as i32)
            }
        })
        .collect();
    cells.build_all(x, &h, CubicSpline::SUPPORT, n);
    let mut nb = [f64::INFINITY, 0.0, 0.0];
    let mut sh = [f64::INFINITY, 0.0, f64::NEG_INFINITY];
    let mut interior = 0;
    // the interior particle whose Shepard sum is farthest from 1, to name where the lattice is worst
    let mut worst_shepard = (0.0f64, 0usize);
    for i in 0..n {
        let list = cells.list.of(i);
        let c = list.len() as f64;
        nb[0] = nb[0].min(c);
        nb[1] += c / n as f64;
        nb[2] = nb[2].max(c);
        let mut s = vol[i] * CubicSpline::w(0.0, h[i], D);
        let mut moment = Vector::<D>::zeros();
        for &j in &list {
            let j = j as usize;
            let d = x[j] - x[i];
            let w = vol[j] * CubicSpline::w(d.norm(), h[i], D);
            s += w;
            moment += d * w;
        }
        if moment.norm() < 0.05 * h[i] {
            interior += 1;
            if (s - 1.0).abs() > worst_shepard.0 {
                worst_shepard = ((s - 1.0).abs(), i);
            }
            sh[0] = sh[0].min(s);
            sh[1] += s;
            sh[2] = sh[2].max(s);
        }
    }
    if interior > 0 {
        sh[1] /= interior as f64;
        if sh[0] < 0.95 || sh[2] > 1.05 {
            let at = set.x[worst_shepard.1];
            reasons.push(format!(
                "interior Shepard sum ranges over [{:.3}, {:.3}], outside [0.95, 1.05]; worst near {}",
                sh[0],
                sh[2],
                human::point(&at, D)
            ));
        }
    } else {
        sh = [f64::NAN; 3];
    }
    (nb, sh, interior)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::BoxLattice;

    #[test]
    fn lattice_is_regular_and_distorted_one_is_not() {
        for dim in 1..=3 {
            let n = [30, 14, 8][dim - 1];
            let b = BoxLattice::with_counts(dim, [0.0; 3], [1.0; 3], [n; 3]).unwrap();
            let set = b.generate(1000.0, 1, 1);
            let r = regularity(&set, 1.2);
            assert!(r.is_regular(), "dim {dim}: {:?}", r.reasons);
            assert!((r.nn[0] - 1.0).abs() < 1e-9 && (r.nn[2] - 1.0).abs() < 1e-9);
            assert!(r.interior > 0);
            assert!(
                (r.shepard[1] - 1.0).abs() < 0.02,
                "dim {dim} shepard {:?}",
                r.shepard
            );
        }
        let b = BoxLattice::with_counts(2, [0.0; 3], [1.0; 3], [12; 3]).unwrap();
        let mut set = b.generate(1.0, 1, 1);
        // squeeze one column of particles toward its neighbour
        for k in 0..set.len() {
            if (set.x[k][0] - 0.5 * (1.0 / 12.0) * 13.0).abs() < 1e-9 {
                set.x[k][0] -= 0.6 / 12.0;
            }
        }
        let r = regularity(&set, 1.2);
        assert!(!r.is_regular());
        assert!(
            r.reasons[0].contains("nearest-neighbour"),
            "{:?}",
            r.reasons
        );
    }

    #[test]
    fn reasons_place_what_they_find_in_the_set_s_own_coordinates() {
        // a 2-D lattice of spacing 0.1 whose particle at (0.35, 0.15) is a third as heavy as the rest
        let b = BoxLattice::with_counts(2, [0.0; 3], [1.0; 3], [10; 3]).unwrap();
        let mut set = b.generate(1.0, 1, 1);
        let k = (0..set.len())
            .find(|&k| (set.x[k][0] - 0.35).abs() < 1e-9 && (set.x[k][1] - 0.15).abs() < 1e-9)
            .expect("a particle there");
        set.mass[k] /= 3.0;
        let r = regularity(&set, 1.2);
        let reason = r
            .reasons
            .iter()
            .find(|m| m.contains("masses vary"))
            .expect("the mass reason");
        assert!(reason.ends_with("near (0.35, 0.15)"), "{reason}");
    }
}
