//! `sph generate cube | revolve`.

use anyhow::anyhow;
use sph_prepost::lattice::BoxLattice;

use crate::cli::{Axis, CubeArgs, GenerateCommand, RevolveArgs};
use crate::failure::{bad_input, CmdResult};
use crate::particle_io::{write_and_report, write_particles};

/// Entry point of `sph generate`.
pub fn generate(cmd: &GenerateCommand, quiet: bool) -> CmdResult {
    match cmd {
        GenerateCommand::Cube(a) => cube(a, quiet),
        GenerateCommand::Revolve(a) => revolve(a, quiet),
    }
}

fn cube(a: &CubeArgs, quiet: bool) -> CmdResult {
    if a.min.len() != a.max.len() {
        return Err(bad_input(anyhow!(
            "--min has {} coordinates but --max has {}",
            a.min.len(),
            a.max.len()
        )));
    }
    if !(a.density.is_finite() && a.density > 0.0) {
        return Err(bad_input(anyhow!(
            "--density {}: expected a positive density",
            a.density
        )));
    }
    if !(a.cslh.is_finite() && a.cslh > 0.0) {
        return Err(bad_input(anyhow!(
            "--cslh {}: expected a positive factor",
            a.cslh
        )));
    }
    if a.part == 0 {
        return Err(bad_input(anyhow!("--part must be a positive part id")));
    }
    let dim = a.min.len();
    if !(1..=3).contains(&dim) {
        return Err(bad_input(anyhow!(
            "--min and --max need 1, 2 or 3 coordinates, got {dim}"
        )));
    }
    let mut min = [0.0; 3];
    let mut max = [0.0; 3];
    min[..dim].copy_from_slice(&a.min);
    max[..dim].copy_from_slice(&a.max);
    let mut lattice =
        BoxLattice::with_spacing(dim, min, max, a.spacing).map_err(|e| bad_input(anyhow!(e)))?;
    if let (Some(axis), Some(p)) = (a.fill_axis, a.fill_percent) {
        let k = match axis {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        };
        lattice = lattice.fill(k, p).map_err(|e| bad_input(anyhow!(e)))?;
    }
    let d = lattice.spacing();
    for (axis, da) in d.iter().take(dim).enumerate() {
        if ((da - a.spacing) / a.spacing).abs() > 1e-9 {
            log::warn!(
                "spacing along axis {axis} adjusted from {} to {da} so that {} cells fill the box",
                a.spacing,
                lattice.counts[axis]
            );
        }
    }
    let set = lattice.generate(a.density, a.part, a.first_id);
    write_particles(&a.output, &set, a.cslh, "sph generate cube")?;
    if !quiet {
        println!(
            "{} particles ({}), total mass {}, written to {}",
            sph_prepost::human::count(set.len() as u128),
            lattice.counts[..dim]
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(" x "),
            sph_prepost::human::number(set.total_mass()),
            a.output.display()
        );
    }
    Ok(())
}

fn revolve(a: &RevolveArgs, quiet: bool) -> CmdResult {
    if !(a.density.is_finite() && a.density > 0.0) {
        return Err(bad_input(anyhow!(
            "--density {}: expected a positive density",
            a.density
        )));
    }
    let text = std::fs::read_to_string(&a.profile)
        .map_err(|e| bad_input(anyhow!("{}: {e}", a.profile.display())))?;
    let profile = sph_prepost::revolve::parse_profile(&text)
        .map_err(|(line, m)| bad_input(anyhow!("{}:{line}: {m}", a.profile.display())))?;
    let axis = match a.axis {
        Axis::X => sph_prepost::revolve::Axis::X,
        Axis::Y => sph_prepost::revolve::Axis::Y,
        Axis::Z => sph_prepost::revolve::Axis::Z,
    };
    if a.part == 0 {
        return Err(bad_input(anyhow!("--part must be a positive part id")));
    }
    let set = if a.axisymmetric {
        if !matches!(a.axis, Axis::Y) || a.angle != 360.0 {
            return Err(bad_input(anyhow!(
                "--axisymmetric: an axisymmetric model's axis is y over the whole revolution (--axis y, \
                 --angle 360)"
            )));
        }
        sph_prepost::revolve::profile_lattice(&profile, a.spacing, a.density, a.part, a.first_id)
    } else {
        sph_prepost::revolve::revolve(
            &profile, axis, a.spacing, a.angle, a.density, a.part, a.first_id,
        )
    }
    .map_err(|e| bad_input(anyhow!("{}: {e}", a.profile.display())))?;
    if set.is_empty() {
        return Err(bad_input(anyhow!(
            "{}: no lattice cell centre of spacing {} lies inside the profile",
            a.profile.display(),
            a.spacing
        )));
    }
    write_and_report(&a.output, &set, a.cslh, "sph generate revolve", quiet)
}
