//! LS-DYNA decks on the command line: `sph run DECK.k`, `sph convert DECK.k -o CASE.json` and
//! `sph convert CASE.json -o DECK.k`.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use sph_prepost::case::{build_model, checked_case, load_case, LoadedCase};
use sph_prepost::keyword::{deck_to_case, write_case_deck, write_particle_file, NoteKind};

use crate::failure::input_error;
use crate::failure::{bad_input, CmdResult};

/// Whether `path` names an LS-DYNA keyword file.
pub fn is_deck(path: &Path) -> bool {
    let ext = crate::paths::extension(path);
    matches!(ext.as_str(), "k" | "key" | "dyn")
}

/// A deck's error, with what to do when the deck is empty or holds a mesh rather than particles.
pub fn explained(path: &Path, e: sph_prepost::PrepostError) -> crate::failure::Failure {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    if !text.lines().any(|l| l.starts_with('*')) {
        return bad_input(anyhow!(
            "{}: the deck is empty: it has no keyword (a line starting with `*`, such as *KEYWORD)",
            path.display()
        ));
    }
    let upper = text.to_ascii_uppercase();
    if upper.contains("*ELEMENT_SOLID") && !upper.contains("*ELEMENT_SPH") {
        return bad_input(anyhow!(
            "{e}\n  {} holds hexahedra (*ELEMENT_SOLID), not SPH particles: convert it with \
             `sph convert {} --density RHO -o particles.k`, or use it as a part's `mesh` geometry in a \
             case",
            path.display(),
            path.display()
        ));
    }
    input_error(e)
}

/// Translates a deck into a checked case. Lists what is not used in one warning; refuses (exit 2, with
/// the list) what cannot run, and what would change the physics unless `allow_unsupported`.
pub fn load_deck(
    path: &Path,
    end_time: Option<f64>,
    allow_unsupported: bool,
) -> CmdResult<LoadedCase> {
    if !path.is_file() {
        return Err(bad_input(anyhow!("{}: no such file", path.display())));
    }
    let dc = deck_to_case(path, end_time).map_err(|e| explained(path, e))?;
    let ignored = dc.report(&[NoteKind::Ignored]);
    let fatal = dc.has(NoteKind::Fatal);
    let unsupported = dc.report(&[NoteKind::Unsupported]);
    if fatal || (!unsupported.is_empty() && !allow_unsupported) {
        let list = dc.report(&[NoteKind::Fatal, NoteKind::Unsupported, NoteKind::Ignored]);
        let hint = if fatal {
            "these cannot be run by sph yet"
        } else {
            "sph would run it without them: give --allow-unsupported to accept that"
        };
        return Err(bad_input(anyhow!(
            "{}: this deck uses what sph does not have ({hint}):\n  {}",
            path.display(),
            list.join("\n  ")
        )));
    }
    if !ignored.is_empty() {
        log::warn!(
            "{}: {} keyword(s) or value(s) not used by sph:\n  {}",
            path.display(),
            ignored.len(),
            ignored.join("\n  ")
        );
    }
    if !unsupported.is_empty() {
        log::warn!(
            "{}: running WITHOUT (--allow-unsupported):\n  {}",
            path.display(),
            unsupported.join("\n  ")
        );
    }
    for (pid, n) in &dc.particle_counts {
        log::info!("{}: SPH part {pid}: {n} particles", path.display());
    }
    checked_case(dc.case, path).map_err(input_error)
}

fn side_file(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into());
    out.with_file_name(format!("{stem}.particles.k"))
}

fn deck_to_json_dim<const D: usize>(loaded: &LoadedCase, out: &Path, quiet: bool) -> CmdResult {
    let built = build_model::<D>(loaded).map_err(input_error)?;
    for w in &built.warnings {
        log::warn!("{w}");
    }
    let side = side_file(out);
    write_particle_file(&side, &built.model, &loaded.case.title).map_err(input_error)?;
    let mut case = loaded.case.clone();
    let side_name = side
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    for p in case.parts.iter_mut() {
        if let sph_prepost::case::schema::GeometrySpec::Particles(g) = &mut p.geometry {
            g.file = side_name.clone();
        }
    }
    let text = serde_json::to_string_pretty(&case)
        .map_err(|e| bad_input(anyhow!("{}: {e}", out.display())))?;
    sph_post::atomic::write_bytes(out, format!("{text}\n").as_bytes())
        .map_err(|e| bad_input(anyhow!(e)))?;
    if !quiet {
        println!(
            "{} particles in {} part(s): case written to {}, particles to {}",
            built.model.particles.len(),
            case.parts.len(),
            out.display(),
            side.display()
        );
    }
    Ok(())
}

fn json_to_deck_dim<const D: usize>(loaded: &LoadedCase, out: &Path, quiet: bool) -> CmdResult {
    let built = build_model::<D>(loaded).map_err(input_error)?;
    for w in &built.warnings {
        log::warn!("{w}");
    }
    let warnings =
        write_case_deck(out, &loaded.path, &loaded.case, &built.model).map_err(input_error)?;
    for w in &warnings {
        log::warn!("{}: {w}", loaded.path.display());
    }
    if !quiet {
        println!(
            "{} particles in {} part(s): deck written to {}",
            built.model.particles.len(),
            loaded.case.parts.len(),
            out.display()
        );
    }
    Ok(())
}

/// `sph convert DECK.k -o CASE.json`: the case, with the particles in `CASE.particles.k` beside it.
pub fn deck_to_json(input: &Path, out: &Path, allow_unsupported: bool, quiet: bool) -> CmdResult {
    let loaded = load_deck(input, None, allow_unsupported)?;
    match loaded.case.control.dimension() {
        1 => deck_to_json_dim::<1>(&loaded, out, quiet),
        2 => deck_to_json_dim::<2>(&loaded, out, quiet),
        _ => deck_to_json_dim::<3>(&loaded, out, quiet),
    }
}

/// `sph convert CASE.json -o DECK.k`: a deck LS-DYNA reads for the SPH parts.
pub fn json_to_deck(input: &Path, out: &Path, quiet: bool) -> CmdResult {
    let loaded = load_case(input).map_err(input_error)?;
    match loaded.case.control.dimension() {
        1 => json_to_deck_dim::<1>(&loaded, out, quiet),
        2 => json_to_deck_dim::<2>(&loaded, out, quiet),
        _ => json_to_deck_dim::<3>(&loaded, out, quiet),
    }
}
