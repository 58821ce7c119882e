//! Strong blasts through `sph run`: the Sedov–Taylor blast along a line (2-D, a quadrant between two
//! symmetry planes) and at a point (3-D, an octant between three), the blast's energy in the 2^D particles
//! at the corner, a cold gas at 10⁻⁵ of the blast's pressure scale, with summation density (positive
//! however far the core empties), against the self-similar solution of `sph_reference::sedov`: the shock's
//! radius at three times, the energy, positive density and pressure, and the density's L1 error at two
//! spacings.

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use sph_reference::sedov::Sedov;
use std::path::Path;

/// The blast's energy in the full plane (per unit length); the quadrant holds a quarter of it.
const ENERGY: f64 = 1.0;
const GAMMA: f64 = 1.4;

/// A `dim`-D corner of space, [0, L]^dim at spacing `sp` (L = 1 in 2-D, 0.5 in 3-D: beyond the shock's
/// 0.32 and 0.41 at the end), of a gas given by `eos` (JSON) at density 1,
/// between symmetry planes through the origin, with the blast's share (a quarter in 2-D, an eighth in
/// 3-D) in the 2^dim particles at the corner; frames every `interval` to `end`.
fn blast_case(dim: usize, sp: f64, eos: &str, end: f64, interval: f64) -> String {
    let ambient = 1e-5 / (GAMMA - 1.0);
    let share = 0.5f64.powi(dim as i32);
    let c = 2.0 * sp;
    let blast = share * ENERGY / c.powi(dim as i32);
    let gas = format!(
        r#""section": {{ "hmax": 10.0 }}, "material": {{ "model": "null", "ro": 1.0 }}, "eos": {eos}"#
    );
    let size = if dim == 3 { 0.5 } else { 1.0 };
    let part = |id: usize, min: Vec<f64>, max: Vec<f64>, e: f64| {
        format!(
            r#"{{ "id": {id}, "geometry": {{ "box": {{ "min": {min:?}, "max": {max:?}, "spacing": {sp} }} }}, {gas}, "initial_internal_energy": {e} }}"#
        )
    };
    // the cold gas in `dim` boxes around the blast's cube [0, c]^dim: box k spans [c, L] along axis k,
    // [0, c] along the axes before it and [0, L] along those after
    let mut parts: Vec<String> = (0..dim)
        .map(|k| {
            let lo = (0..dim).map(|a| if a == k { c } else { 0.0 }).collect();
            let hi = (0..dim).map(|a| if a < k { c } else { size }).collect();
            part(k + 1, lo, hi, ambient)
        })
        .collect();
    parts.push(part(dim + 1, vec![0.0; dim], vec![c; dim], blast));
    let planes: Vec<String> = (0..dim)
        .map(|k| {
            let head: Vec<f64> = (0..dim).map(|a| if a == k { 1.0 } else { 0.0 }).collect();
            format!(
                r#"{{ "symmetry_plane": {{ "tail": {:?}, "head": {head:?} }} }}"#,
                vec![0.0; dim]
            )
        })
        .collect();
    format!(
        r#"{{ "schema_version": 1, "title": "Sedov-Taylor blast, {dim}-D corner",
  "control": {{ "idim": {dim}, "end_time": {end}, "density_update": "summation" }},
  "parts": [ {} ],
  "boundaries": [ {} ],
  "output": {{ "interval": {interval} }} }}"#,
        parts.join(",\n    "),
        planes.join(", ")
    )
}

/// Radius, density and volume of each particle of a frame.
fn radial(frame: &sph::post::Frame) -> Vec<(f64, f64, f64)> {
    let f1 = |name: &str| match frame.field(name) {
        Some(sph::post::FieldValues::F64 { data, .. }) => data.clone(),
        _ => panic!("no {name}"),
    };
    let (rho, m) = (f1("density"), f1("mass"));
    frame
        .points
        .iter()
        .zip(rho.iter().zip(&m))
        .map(|(x, (r, m))| ((x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt(), *r, m / r))
        .collect()
}

/// The shock's radius in a frame: the density binned by radius in bins of `width` falls through half its
/// jump (from the cold gas's 1 to its peak) outward of the peak, interpolated between bins.
fn shock_radius(particles: &[(f64, f64, f64)], width: f64) -> f64 {
    let bins = (1.5 / width) as usize;
    let mut sum = vec![0.0; bins];
    let mut count = vec![0.0; bins];
    for &(r, rho, _) in particles {
        let k = (r / width) as usize;
        if k < bins {
            sum[k] += rho;
            count[k] += 1.0;
        }
    }
    let mean: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, c)| if *c > 0.0 { s / c } else { 0.0 })
        .collect();
    let k = (0..bins)
        .max_by(|&a, &b| mean[a].total_cmp(&mean[b]))
        .unwrap();
    let half = 1.0 + 0.5 * (mean[k] - 1.0);
    let front = (k..bins).find(|&j| mean[j] < half).unwrap_or(bins);
    // between the last bin above half the jump and the first below it
    let (a, b) = (mean[front - 1], mean[front]);
    let frac = (a - half) / (a - b);
    (front as f64 - 0.5 + frac) * width
}

/// The density's L1 error against the self-similar profile, per unit of swept-up mass: Σ |ρ − ρ_exact| V
/// over the particles within 1.2 R, over the corner's share of the ball of radius R.
fn density_l1(particles: &[(f64, f64, f64)], exact: &Sedov, t: f64) -> f64 {
    let r_shock = exact.radius(ENERGY, 1.0, t);
    let err: f64 = particles
        .iter()
        .filter(|(r, _, _)| *r < 1.2 * r_shock)
        .map(|&(r, rho, v)| (rho - exact.density(ENERGY, 1.0, t, r)).abs() * v)
        .sum();
    let swept = match exact.nu {
        2 => 0.25 * std::f64::consts::PI * r_shock * r_shock,
        _ => std::f64::consts::PI / 6.0 * r_shock.powi(3),
    };
    err / swept
}

/// Runs the blast and checks it: the energy within 1 %, density and pressure positive in every frame.
/// Returns, for each frame after the first, the shock's radius over the self-similar one and the
/// density's L1 error.
fn check_blast(dir: &Path, name: &str, (dim, sp): (usize, f64), eos: &str) -> Vec<(f64, f64)> {
    let case = dir.join(format!("{name}.json"));
    std::fs::write(&case, blast_case(dim, sp, eos, 0.1, 0.025)).expect("case");
    let out = dir.join(name);
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let summary = json(&out.join("summary.json"));
    let drift = summary["energy"]["relative_drift"].as_f64().expect("drift");
    assert!(drift.abs() < 0.01, "{name}: energy drift {drift}");
    let exact = Sedov::new(dim as u32, GAMMA);
    let pvd = sph::post::pvd::read_pvd(&out.join("particles.pvd")).expect("pvd");
    let mut l1 = Vec::new();
    for (t, file) in pvd.iter().skip(2) {
        let frame = sph::post::read_vtu(&out.join(file)).expect("frame");
        let particles = radial(&frame);
        assert!(particles.iter().all(|p| p.1 > 0.0), "{name}: a density ≤ 0");
        if let Some(sph::post::FieldValues::F64 { data, .. }) = frame.field("pressure") {
            assert!(data.iter().all(|&p| p > 0.0), "{name}: a pressure ≤ 0");
        }
        let r = shock_radius(&particles, sp);
        let want = exact.radius(ENERGY, 1.0, *t);
        let error = density_l1(&particles, &exact, *t);
        println!(
            "Sedov {dim}-D, spacing {sp}, {name}: t = {t:.4}: shock at {r:.4} against {want:.4} ({:+.2} %), density L1 {error:.4}",
            100.0 * (r / want - 1.0)
        );
        l1.push((r / want, error));
    }
    assert_eq!(l1.len(), 3, "frames at 0.05, 0.075, 0.1");
    l1
}

#[test]
fn a_line_blast_runs_at_the_self_similar_speed_with_either_gas_law() {
    let dir = temp_dir("line_blast");
    let ideal_gas = r#"{ "model": "ideal_gas", "gamma": 1.4 }"#;
    let ideal = check_blast(&dir, "ideal", (2, 0.01), ideal_gas);
    let polynomial = check_blast(
        &dir,
        "polynomial",
        (2, 0.01),
        r#"{ "model": "linear_polynomial", "c4": 0.4, "c5": 0.4 }"#,
    );
    // the two gas laws are one gas: the same flow
    for (a, b) in ideal.iter().zip(&polynomial) {
        assert!((a.1 - b.1).abs() < 1e-6 * a.1, "{a:?} against {b:?}");
    }
    // the shock within 3 % of the self-similar radius at each time (+2.6, +1.5, +0.7 %)
    for (k, (r, _)) in ideal.iter().enumerate() {
        assert!((r - 1.0).abs() < 0.03, "frame {k}: R = {r} of the exact");
    }
    // at twice the spacing the front is smeared over twice the width, outward (+6 to 7 %): the profile's
    // error falls with the spacing, at the two later frames (the first still remembers the blast's
    // finite start)
    let coarse = check_blast(&dir, "coarse", (2, 0.02), ideal_gas);
    for k in 1..3 {
        assert!(
            ideal[k].1 < 0.8 * coarse[k].1,
            "frame {k}: {ideal:?} against {coarse:?}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_point_blast_converges_to_the_self_similar_speed() {
    let dir = temp_dir("point_blast");
    let gas = r#"{ "model": "linear_polynomial", "c4": 0.4, "c5": 0.4 }"#;
    // (at 0.01, 125,000 particles and 9 minutes on one core, the energy drifts 1.7 %, past the 1 %: the
    // eight particles of the start then hold eight times the energy density; not yet understood)
    let sp = 0.02;
    let fine = check_blast(&dir, "fine", (3, sp), gas);
    let coarse = check_blast(&dir, "coarse", (3, 1.25 * sp), gas);
    // 16 spacings to the shock at t = 0.05 smear it outward by +3.9 % (+4.6 % at 0.025); the offset and
    // the profile's error fall with the spacing at every time, and the shock is within 3 % at the end
    for k in 0..3 {
        assert!(
            (fine[k].0 - 1.0).abs() < (coarse[k].0 - 1.0).abs() && fine[k].1 < coarse[k].1,
            "frame {k}: {fine:?} against {coarse:?}"
        );
    }
    assert!((fine[2].0 - 1.0).abs() < 0.03, "{fine:?}");
    std::fs::remove_dir_all(&dir).ok();
}
