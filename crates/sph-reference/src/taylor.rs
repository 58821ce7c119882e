//! How the Taylor bar's test and study measure a bar that has come to rest (shared by
//! `tests/taylor_bar.rs` and `examples/taylor_study.rs`).

use sph_core::{Material, Simulation, Vector};

/// What a bar at rest measures, in metres (the bar's axis along y, the wall at the low end).
pub struct Shape {
    /// Final length: the extent along y plus half a spacing at each end (particles sit half a spacing
    /// inside the body).
    pub length: f64,
    /// Mushroom diameter: twice the largest radius near either end plus a spacing, over particles still
    /// embedded in the material (at least 8 neighbours), not the odd particle thrown off the rim.
    pub diameter: f64,
    /// The largest effective plastic strain.
    pub eps_max: f64,
    /// The profile: the largest radius (plus half a spacing) of the particles in slices of one spacing along
    /// y; (z, r) pairs, z from the impact face as the length counts it (half a spacing below the lowest
    /// particle) to the middle of the slice.
    pub profile: Vec<(f64, f64)>,
}

/// The distance from the bar's axis y: of a 3-D particle, or x of an axisymmetric model's.
fn radius<const D: usize>(x: &Vector<D>) -> f64 {
    if D == 3 {
        (x[0] * x[0] + x[2] * x[2]).sqrt()
    } else {
        x[0].abs()
    }
}

/// Measures the bar of `sim`, made at lattice `spacing`.
pub fn measure<const D: usize>(sim: &Simulation<D>, spacing: f64) -> Shape {
    let p = sim.particles();
    let n = sim.n_particles();
    let (ymin, ymax) = (0..n).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), i| {
        (a.min(p.x[i][1]), b.max(p.x[i][1]))
    });
    let face = |near: f64| {
        (0..n)
            .filter(|&i| (p.x[i][1] - near).abs() < 1.5 * spacing && p.neighbours[i] >= 8)
            .map(|i| radius(&p.x[i]))
            .fold(0.0, f64::max)
    };
    let r = face(ymin).max(face(ymax));
    let slices = ((ymax - ymin) / spacing).floor() as usize + 1;
    let mut widest = vec![0.0_f64; slices];
    for i in 0..n {
        let k = (((p.x[i][1] - ymin) / spacing) as usize).min(slices - 1);
        widest[k] = widest[k].max(radius(&p.x[i]));
    }
    Shape {
        length: ymax - ymin + spacing,
        diameter: 2.0 * r + spacing,
        eps_max: p.eps_p[..n].iter().cloned().fold(0.0, f64::max),
        profile: widest
            .iter()
            .enumerate()
            .map(|(k, &w)| ((k as f64 + 1.0) * spacing, w + 0.5 * spacing))
            .collect(),
    }
}

/// The root-mean-square difference between `profile` and a measured one, `(r, z)` points, at the measured
/// points that lie within the simulated bar (the profile interpolated linearly in z).
pub fn profile_rms(profile: &[(f64, f64)], measured: &[(f64, f64)]) -> Option<f64> {
    let at = |z: f64| {
        let k = profile.iter().position(|&(zk, _)| zk >= z)?;
        if k == 0 {
            return Some(profile[0].1);
        }
        let ((z0, r0), (z1, r1)) = (profile[k - 1], profile[k]);
        Some(r0 + (r1 - r0) * (z - z0) / (z1 - z0))
    };
    let d: Vec<f64> = measured
        .iter()
        .filter(|&&(r, _)| r > 0.0)
        .filter_map(|&(r, z)| at(z).map(|rs| rs - r))
        .collect();
    if d.is_empty() {
        return None;
    }
    Some((d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt())
}

/// The digitised profile of the recovered copper bar (Zerilli & Armstrong 1987) in the repository's
/// validation data, as (r, z) in metres; None where the data are not present, an error naming the line where a line
/// is not `r_mm,z_mm`.
pub fn read_profile(path: &std::path::Path) -> Result<Option<Vec<(f64, f64)>>, String> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    let mut points = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let mut cols = line.split(',').map(|c| c.trim().parse::<f64>());
        match (cols.next(), cols.next()) {
            (Some(Ok(r)), Some(Ok(z))) => points.push((r * 1e-3, z * 1e-3)),
            _ => {
                return Err(format!(
                    "{}: line {}: expected r_mm,z_mm",
                    path.display(),
                    k + 1
                ))
            }
        }
    }
    Ok(Some(points))
}

/// Where the repository keeps the digitised profile (`tests/data/validation/`), from its root.
pub fn profile_path(root: &std::path::Path) -> std::path::PathBuf {
    root.join("tests/data/validation/taylor_cu_190ms_profile.csv")
}

/// The bar's kinetic energy (J; per radian in an axisymmetric model).
pub fn kinetic_energy<const D: usize>(sim: &Simulation<D>) -> f64 {
    let p = sim.particles();
    (0..sim.n_particles())
        .map(|i| 0.5 * p.mass[i] * p.v[i].norm_squared())
        .sum()
}

/// The plastic work that the adiabatic temperature rise of particle i counts, m CP (T − TR) (J): all of
/// its plastic work in Johnson–Cook's model; zero for materials that do not heat.
fn particle_heat<const D: usize>(sim: &Simulation<D>, i: usize) -> f64 {
    let p = sim.particles();
    match &sim.model().parts[p.part[i]].material {
        Material::JohnsonCook(m) => p.mass[i] * m.cp * (p.temperature[i] - m.tr),
        _ => 0.0,
    }
}

/// The bar's plastic work as its temperature counts it, Σ m CP (T − TR) (J).
pub fn plastic_heat<const D: usize>(sim: &Simulation<D>) -> f64 {
    (0..sim.n_particles()).map(|i| particle_heat(sim, i)).sum()
}

/// The plastic heat ([`plastic_heat`]) of 0.5 mm slices of the bar from its impact face: where the work
/// was done. (The study prints it; the test does not.)
#[allow(dead_code)]
pub fn plastic_heat_by_slice<const D: usize>(sim: &Simulation<D>, slices: usize) -> Vec<f64> {
    let p = sim.particles();
    let n = sim.n_particles();
    let ymin = (0..n).map(|i| p.x[i][1]).fold(f64::INFINITY, f64::min);
    let mut out = vec![0.0; slices];
    for i in 0..n {
        let k = (((p.x[i][1] - ymin) / 0.5e-3) as usize).min(slices.saturating_sub(1));
        if let Some(w) = out.get_mut(k) {
            *w += particle_heat(sim, i);
        }
    }
    out
}
