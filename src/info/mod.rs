//! `sph info`: what a file or folder holds, by what it is: a particle file and how regular it is
//! (`particles.rs`), a case or a runnable deck and what it will run (`case.rs`), a run's folder or restart
//! state (`run.rs`), a `.pvd` series and its last frame (`series.rs`).

use std::path::Path;

use anyhow::anyhow;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, CmdResult};

/// Entry point of `sph info`: the report goes to stdout in one write (a closed pipe is not an error).
pub fn info(a: &InfoArgs) -> CmdResult {
    let text = report(a)?;
    let mut out = std::io::stdout().lock();
    let _ = std::io::Write::write_all(&mut out, text.as_bytes());
    Ok(())
}

macro_rules! say {
    ($o:ident, $($t:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($t)*);
    }};
}

mod case;
mod particles;
mod run;
mod series;

fn report(a: &InfoArgs) -> CmdResult<String> {
    let mut o = String::new();
    let path = &a.file;
    if path.is_dir() {
        run::folder(&mut o, a)?;
        return Ok(o);
    }
    if !path.is_file() {
        return Err(bad_input(anyhow!(
            "{}: no such file or folder",
            path.display()
        )));
    }
    if let Some(c) = a.cslh.filter(|c| !(c.is_finite() && *c > 0.0)) {
        return Err(bad_input(anyhow!("--cslh {c}: expected a positive factor")));
    }
    match crate::paths::extension(path).as_str() {
        "json" => case::case_file(&mut o, a)?,
        "sphstate" => run::restart_state(&mut o, a)?,
        "pvd" => series::series(&mut o, a)?,
        "k" | "key" | "dyn" => match runnable_deck(path) {
            Some(deck) => case::deck(&mut o, a, &deck)?,
            None => particles::particle_file(&mut o, a)?,
        },
        _ => particles::particle_file(&mut o, a)?,
    }
    Ok(o)
}

/// The deck at `path` if it is a model to run (it has `*CONTROL_TERMINATION`) rather than a particle or
/// mesh file (whose reader reports what is wrong with a deck that cannot be read).
fn runnable_deck(path: &Path) -> Option<sph_prepost::keyword::Deck> {
    sph_prepost::keyword::read_deck(path)
        .ok()
        .filter(|deck| deck.find("CONTROL_TERMINATION").next().is_some())
}

/// The unit system of the run whose folder holds `file` (its `resolved_case.json`), if it has one.
fn units_beside(file: &Path) -> Option<sph_prepost::case::Units> {
    let dir = match file.parent() {
        Some(d) if d.as_os_str().is_empty() => Path::new("."),
        Some(d) => d,
        None => Path::new("."),
    };
    run::run_units(dir)
}
