//! Axisymmetric bodies from a 2-D profile revolved about an axis (LS-PrePost's "axis of revolution").
//!
//! The profile is a closed polygon of (r, z) points in the half plane r ≥ 0. A regular lattice of spacing d
//! is laid over it with cell edges on r = 0 (cell centres at r = (i + ½) d) and on the profile's lowest z;
//! every cell whose centre lies inside the polygon becomes a ring. A ring at radius r carries
//! n = max(1, round(θ r / d)) particles evenly spaced over the sector angle θ, each with the exact share of
//! the revolved cell's volume (Pappus: V = d² θ r, the cell's centroid radius being r). Successive rings of
//! a full revolution are turned by half a step so that no radial lines of particles form. A rectangle
//! [0, R] × [0, L] with R/d whole therefore gets exactly the volume π R² L.

use crate::particle_set::ParticleSet;

/// Axis of revolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis {
    /// About x (radial directions y, z).
    X,
    /// About y (radial directions z, x).
    Y,
    /// About z (radial directions x, y).
    Z,
    /// About the line through `point` along `direction` (need not be unit length).
    Line {
        /// A point on the axis: z = 0 of the profile.
        point: [f64; 3],
        /// The axis direction: +z of the profile.
        direction: [f64; 3],
    },
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (n.is_finite() && n > 0.0).then(|| [v[0] / n, v[1] / n, v[2] / n])
}

impl Axis {
    /// Origin and right-handed orthonormal frame (axis, first radial, second radial).
    fn frame(self) -> Option<([f64; 3], [[f64; 3]; 3])> {
        let e = |k: usize| {
            let mut v = [0.0; 3];
            v[k] = 1.0;
            v
        };
        Some(match self {
            Axis::X => ([0.0; 3], [e(0), e(1), e(2)]),
            Axis::Y => ([0.0; 3], [e(1), e(2), e(0)]),
            Axis::Z => ([0.0; 3], [e(2), e(0), e(1)]),
            Axis::Line { point, direction } => {
                if !point.iter().all(|c| c.is_finite()) {
                    return None;
                }
                let a = unit(direction)?;
                // the coordinate axis least aligned with a, made orthogonal to it
                let k = (0..3)
                    .min_by(|&i, &j| a[i].abs().total_cmp(&a[j].abs()))
                    .unwrap_or(0);
                let h = e(k);
                let d = h[0] * a[0] + h[1] * a[1] + h[2] * a[2];
                let b = unit([h[0] - d * a[0], h[1] - d * a[1], h[2] - d * a[2]])?;
                let c = [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ];
                (point, [a, b, c])
            }
        })
    }
}

/// Why a profile cannot be revolved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RevolveError {
    /// Fewer than 3 distinct points.
    #[error("a closed profile needs at least 3 points, got {0}")]
    TooFewPoints(usize),
    /// A point with r < 0 or non-finite coordinates.
    #[error("profile point {index} = ({r}, {z}) must be finite with r >= 0")]
    BadPoint { index: usize, r: f64, z: f64 },
    /// Bad spacing or angle.
    #[error("{0}")]
    BadParameter(String),
    /// The lattice would be too large.
    #[error("the profile would make {0:.3e} particles (more than the 1e8 a generator makes; about 1 kB each in a run)")]
    TooMany(f64),
}

/// Whether (r, z) lies inside the polygon (even–odd rule).
fn inside(poly: &[[f64; 2]], r: f64, z: f64) -> bool {
    let mut c = false;
    let n = poly.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > z) != (b[1] > z) {
            let t = (z - a[1]) / (b[1] - a[1]);
            if r < a[0] + t * (b[0] - a[0]) {
                c = !c;
            }
        }
        j = i;
    }
    c
}

/// Revolves `profile` about `axis` by `angle_deg` degrees with lattice spacing `d`, density `rho`.
pub fn revolve(
    profile: &[[f64; 2]],
    axis: Axis,
    d: f64,
    angle_deg: f64,
    rho: f64,
    part: u32,
    first_id: u64,
) -> Result<ParticleSet, RevolveError> {
    let poly = checked_profile(profile, d)?;
    if !(angle_deg > 0.0 && angle_deg <= 360.0) {
        return Err(RevolveError::BadParameter(format!(
            "angle {angle_deg} must be in (0, 360] degrees"
        )));
    }
    let theta = angle_deg.to_radians();
    let full = angle_deg == 360.0;
    let (nr, nz, _) = lattice_over(&poly, d);
    let r_max = nr as f64 * d;
    let estimate = nr as f64 * nz as f64 * (theta * r_max / d + 1.0);
    if estimate > crate::MAX_GENERATED_PARTICLES {
        return Err(RevolveError::TooMany(estimate));
    }
    let (origin, [ea, eb, ec]) = axis.frame().ok_or_else(|| {
        RevolveError::BadParameter("the axis needs a finite point and a non-zero direction".into())
    })?;
    let mut set = ParticleSet::new(3);
    let mut id = first_id;
    for (i, r, z) in cells_inside(&poly, d) {
        let n = ((theta * r / d).round() as usize).max(1);
        let dtheta = theta / n as f64;
        let offset = if full && i % 2 == 1 { 0.5 } else { 0.0 };
        let volume = d * d * theta * r / n as f64;
        for k in 0..n {
            let phi = (k as f64 + 0.5 + offset) * dtheta;
            let (u, w) = (r * phi.cos(), r * phi.sin());
            let mut x = [0.0; 3];
            for k in 0..3 {
                x[k] = origin[k] + z * ea[k] + u * eb[k] + w * ec[k];
            }
            set.push(id, part, x, rho * volume, volume, d);
            id += 1;
        }
    }
    Ok(set)
}

/// The profile as an open polygon of at least 3 finite points at r ≥ 0, checked with the spacing `d`.
fn checked_profile(profile: &[[f64; 2]], d: f64) -> Result<Vec<[f64; 2]>, RevolveError> {
    let mut poly: Vec<[f64; 2]> = profile.to_vec();
    if poly.len() > 1 && poly.first() == poly.last() {
        poly.pop();
    }
    if poly.len() < 3 {
        return Err(RevolveError::TooFewPoints(poly.len()));
    }
    for (index, p) in poly.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite() && p[0] >= 0.0) {
            return Err(RevolveError::BadPoint {
                index,
                r: p[0],
                z: p[1],
            });
        }
    }
    if !(d.is_finite() && d > 0.0) {
        return Err(RevolveError::BadParameter(format!(
            "spacing {d} must be positive"
        )));
    }
    Ok(poly)
}

/// The cells of the lattice over the polygon whose centres lie inside it, row by row from the lowest z:
/// (column, r, z) of each centre.
fn cells_inside(poly: &[[f64; 2]], d: f64) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
    let (nr, nz, z_min) = lattice_over(poly, d);
    (0..nz).flat_map(move |j| {
        let z = z_min + (j as f64 + 0.5) * d;
        (0..nr)
            .map(move |i| (i, (i as f64 + 0.5) * d, z))
            .filter(move |&(_, r, z)| inside(poly, r, z))
    })
}

/// The lattice over the polygon: its cells along r and z and the lowest z (cell edges on r = 0 and there).
fn lattice_over(poly: &[[f64; 2]], d: f64) -> (usize, usize, f64) {
    let r_max = poly.iter().map(|p| p[0]).fold(0.0, f64::max);
    let z_min = poly.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let z_max = poly.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    (
        (r_max / d).ceil() as usize,
        ((z_max - z_min) / d).ceil() as usize,
        z_min,
    )
}

/// The profile's lattice itself, for an axisymmetric model (IDIM = −2): a particle at (x, y) = (r, z) for
/// every cell of the lattice [`revolve`] lays whose centre is inside, with its mass per radian
/// ρ ∫ r dr dz = ρ d² r (exact: r is the cell's centroid radius) and that volume per radian.
pub fn profile_lattice(
    profile: &[[f64; 2]],
    d: f64,
    rho: f64,
    part: u32,
    first_id: u64,
) -> Result<ParticleSet, RevolveError> {
    let poly = checked_profile(profile, d)?;
    let (nr, nz, _) = lattice_over(&poly, d);
    if nr as f64 * nz as f64 > crate::MAX_GENERATED_PARTICLES {
        return Err(RevolveError::TooMany(nr as f64 * nz as f64));
    }
    let mut set = ParticleSet::new(2);
    for (id, (_, r, z)) in (first_id..).zip(cells_inside(&poly, d)) {
        let volume = d * d * r;
        set.push(id, part, [r, z, 0.0], rho * volume, volume, d);
    }
    Ok(set)
}

/// Reads a profile CSV: `r,z` per line, an optional header line, `#` comments and blank lines skipped.
/// Errors name the line.
pub fn parse_profile(text: &str) -> Result<Vec<[f64; 2]>, (usize, String)> {
    let mut pts = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = t
            .split([',', ';', '\t', ' '])
            .filter(|s| !s.is_empty())
            .collect();
        let nums: Option<Vec<f64>> = f.iter().map(|s| s.parse::<f64>().ok()).collect();
        match nums {
            Some(v) if v.len() == 2 => pts.push([v[0], v[1]]),
            _ if pts.is_empty() && k == 0 => continue, // header
            _ => return Err((k + 1, format!("expected two numbers `r,z`, got `{t}`"))),
        }
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn cylinder_volume_is_exact_and_converges() {
        let (r, l) = (1.0, 2.0);
        let rect = [[0.0, 0.0], [r, 0.0], [r, l], [0.0, l]];
        for n in [10, 20] {
            let d = r / n as f64;
            let set = revolve(&rect, Axis::Z, d, 360.0, 3.0, 1, 1).unwrap();
            let exact = PI * r * r * l;
            assert!((set.total_volume() - exact).abs() < 1e-12 * exact);
            assert!((set.total_mass() - 3.0 * exact).abs() < 1e-12 * 3.0 * exact);
            let (lo, hi) = set.bounding_box().unwrap();
            assert!(hi[2] < l && lo[2] > 0.0 && hi[0] <= r && lo[0] >= -r);
        }
        // a partial sector keeps its share and stays inside the sector
        let set = revolve(&rect, Axis::Y, 0.1, 90.0, 1.0, 1, 1).unwrap();
        assert!((set.total_volume() - 0.25 * PI * 2.0).abs() < 1e-12);
        assert!(
            set.x.iter().all(|p| p[2] >= 0.0 && p[0] >= 0.0),
            "axis y: radial directions z and x"
        );
    }

    #[test]
    fn the_profile_lattice_carries_the_rings_exact_masses_per_radian() {
        // a tube r = 1..3, z = 0..2 at d = 0.25: 2π Σ m = ρ π (3² − 1²) 2 exactly
        let tube = [[1.0, 0.0], [3.0, 0.0], [3.0, 2.0], [1.0, 2.0]];
        let set = profile_lattice(&tube, 0.25, 2.0, 1, 1).expect("lattice");
        assert_eq!((set.dim, set.len()), (2, 8 * 8));
        let ring_mass = 2.0 * std::f64::consts::PI * set.total_mass();
        let exact = 2.0 * std::f64::consts::PI * (9.0 - 1.0) * 2.0;
        assert!(
            (ring_mass / exact - 1.0).abs() < 1e-14,
            "{ring_mass} vs {exact}"
        );
        // every particle in the half-plane, at its cell's centre, mass ρ d² r
        for (x, m) in set.x.iter().zip(&set.mass) {
            assert!(x[0] > 1.0 && x[0] < 3.0 && x[2] == 0.0);
            assert!((m - 2.0 * 0.0625 * x[0]).abs() < 1e-15);
        }
    }

    #[test]
    fn sphere_from_a_half_disc_converges() {
        let rr = 1.0;
        let half: Vec<[f64; 2]> = (0..=200)
            .map(|k| {
                let a = -PI / 2.0 + PI * k as f64 / 200.0;
                [rr * a.cos().max(0.0), rr * a.sin()]
            })
            .collect();
        let exact = 4.0 / 3.0 * PI;
        let mut prev = f64::INFINITY;
        for n in [10, 20, 40] {
            let set = revolve(&half, Axis::X, rr / n as f64, 360.0, 1.0, 1, 1).unwrap();
            let err = ((set.total_volume() - exact) / exact).abs();
            assert!(err < 0.03, "R/d = {n}: error {err}");
            assert!(
                err < prev + 1e-3,
                "R/d = {n}: error {err} does not shrink from {prev}"
            );
            prev = err;
        }
        assert!(prev < 0.01);
    }

    #[test]
    fn an_axis_through_a_point_and_direction() {
        let rect = [[0.0, 0.0], [0.5, 0.0], [0.5, 3.0], [0.0, 3.0]];
        let axis = Axis::Line {
            point: [1.0, 2.0, 3.0],
            direction: [1.0, 1.0, 0.0],
        };
        let set = revolve(&rect, axis, 0.05, 360.0, 1.0, 1, 1).unwrap();
        assert!((set.total_volume() - PI * 0.25 * 3.0).abs() < 1e-12);
        let a = [0.5f64.sqrt(), 0.5f64.sqrt(), 0.0];
        for p in &set.x {
            let q = [p[0] - 1.0, p[1] - 2.0, p[2] - 3.0];
            let along = q[0] * a[0] + q[1] * a[1] + q[2] * a[2];
            let radial =
                ((q[0] - along * a[0]).powi(2) + (q[1] - along * a[1]).powi(2) + q[2].powi(2))
                    .sqrt();
            assert!((0.0..3.0).contains(&along) && radial < 0.5, "{p:?}");
        }
        let bad = Axis::Line {
            point: [0.0; 3],
            direction: [0.0; 3],
        };
        assert!(revolve(&rect, bad, 0.05, 360.0, 1.0, 1, 1).is_err());
    }

    #[test]
    fn hollow_tube_and_bad_profiles() {
        let tube = [[0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 1.0]];
        let set = revolve(&tube, Axis::Z, 0.05, 360.0, 1.0, 1, 1).unwrap();
        let exact = PI * (1.0 - 0.25);
        assert!((set.total_volume() - exact).abs() < 1e-12 * exact);
        assert!(set
            .x
            .iter()
            .all(|p| (p[0] * p[0] + p[1] * p[1]).sqrt() > 0.5));
        assert!(matches!(
            revolve(&[[0.0, 0.0], [1.0, 0.0]], Axis::Z, 0.1, 360.0, 1.0, 1, 1),
            Err(RevolveError::TooFewPoints(2))
        ));
        assert!(matches!(
            revolve(
                &[[0.0, 0.0], [-1.0, 0.0], [0.0, 1.0]],
                Axis::Z,
                0.1,
                360.0,
                1.0,
                1,
                1
            ),
            Err(RevolveError::BadPoint { index: 1, .. })
        ));
        assert!(revolve(&tube, Axis::Z, 0.1, 0.0, 1.0, 1, 1).is_err());
        assert_eq!(
            parse_profile("r_mm,z_mm\n0,0\n1,0\n1,2\n").unwrap().len(),
            3
        );
        assert_eq!(parse_profile("0,0\n1,x\n").unwrap_err().0, 2);
    }
}
