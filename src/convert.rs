//! `sph convert`: hexahedral meshes to particles (n³ per element, exact volumes), and particles between
//! formats.

use anyhow::anyhow;

use crate::cli::ConvertArgs;
use crate::failure::{bad_input, CmdResult};
use crate::particle_io::{is_mesh, read_particles, write_and_report};

/// Entry point of `sph convert`.
pub fn convert(a: &ConvertArgs, quiet: bool) -> CmdResult {
    if let Some(rho) = a.density {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(bad_input(anyhow!(
                "--density {rho}: expected a positive density"
            )));
        }
    }
    if !(a.cslh.is_finite() && a.cslh > 0.0) {
        return Err(bad_input(anyhow!(
            "--cslh {}: expected a positive factor",
            a.cslh
        )));
    }
    if !a.input.is_file() {
        return Err(bad_input(anyhow!("{}: no such file", a.input.display())));
    }
    // the output's folder is made if missing, as `sph run -o` makes its folder
    if let Some(parent) = a.output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| {
            bad_input(anyhow!(
                "cannot create the folder {} for {}: {e}",
                parent.display(),
                a.output.display()
            ))
        })?;
    }
    let json = |p: &std::path::Path| crate::paths::extension(p) == "json";
    if crate::deck::is_deck(&a.input) && json(&a.output) {
        return crate::deck::deck_to_json(&a.input, &a.output, a.allow_unsupported, quiet);
    }
    if json(&a.input) {
        if !crate::deck::is_deck(&a.output) {
            return Err(bad_input(anyhow!(
                "{}: a case converts to an LS-DYNA deck; give -o with a .k extension",
                a.output.display()
            )));
        }
        return crate::deck::json_to_deck(&a.input, &a.output, quiet);
    }
    let set = if is_mesh(&a.input)? {
        if !(1..=10).contains(&a.per_element) {
            return Err(bad_input(anyhow!(
                "--per-element {}: expected 1 to 10",
                a.per_element
            )));
        }
        let rho = a.density.ok_or_else(|| {
            bad_input(anyhow!(
                "{}: converting a mesh needs --density",
                a.input.display()
            ))
        })?;
        let mesh = sph_prepost::mesh::read_mesh_with(&a.input, &a.include_path)
            .map_err(|e| bad_input(anyhow!(e)))?;
        for s in &mesh.skipped {
            log::warn!("{}: {s} ignored", a.input.display());
        }
        let set = sph_prepost::mesh::hex_to_particles(&mesh, a.per_element, |_| rho, 1, |_| true)
            .map_err(|e| bad_input(anyhow!(e)))?;
        if set.is_empty() {
            return Err(bad_input(anyhow!(
                "{}: no hexahedra to convert",
                a.input.display()
            )));
        }
        set
    } else {
        if a.per_element != 1 {
            log::warn!(
                "--per-element applies to meshes only; {} holds particles",
                a.input.display()
            );
        }
        read_particles(&a.input, a.density)?
    };
    write_and_report(&a.output, &set, a.cslh, "sph convert", quiet)
}
