//! `sph convert`: particles between formats; hexahedral meshes to particles (not supported yet).

use anyhow::anyhow;

use crate::cli::ConvertArgs;
use crate::failure::{bad_input, CmdResult};
use crate::particle_io::{read_particles, write_particles};

/// Entry point of `sph convert`.
pub fn convert(a: &ConvertArgs, quiet: bool) -> CmdResult {
    if let Some(rho) = a.density {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(bad_input(anyhow!(
                "--density {rho}: expected a positive density"
            )));
        }
    }
    let ext = a
        .input
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ext == "vtk" {
        return Err(bad_input(anyhow!(
            "{}: not supported yet: hexahedral meshes from legacy VTK files",
            a.input.display()
        )));
    }
    if !a.input.is_file() {
        return Err(bad_input(anyhow!(
            "{}: file does not exist",
            a.input.display()
        )));
    }
    let set = read_particles(&a.input, a.density)?;
    if a.per_element != 1 {
        log::warn!(
            "--per-element applies to meshes only; {} holds particles",
            a.input.display()
        );
    }
    write_particles(&a.output, &set, 1.2, "sph convert")?;
    if !quiet {
        println!("{} particles written to {}", set.len(), a.output.display());
    }
    Ok(())
}
