//! Writing particles as an LS-DYNA deck: `*KEYWORD`, `*PART` + `*SECTION_SPH` per part, `*NODE` (I8, 3×E16),
//! `*ELEMENT_SPH` (NID I8, PID I8, MASS E16), `*END` — what LS-DYNA itself reads.

use std::io::Write;
use std::path::Path;

use crate::error::{PrepostError, Result};
use crate::particle_set::ParticleSet;

/// The `*SECTION_SPH` values written for every part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeckSection {
    /// CSLH.
    pub cslh: f64,
    /// HMIN.
    pub hmin: f64,
    /// HMAX.
    pub hmax: f64,
    /// SPHINI.
    pub sphini: f64,
}

impl Default for DeckSection {
    fn default() -> Self {
        Self {
            cslh: 1.2,
            hmin: 0.2,
            hmax: 2.0,
            sphini: 0.0,
        }
    }
}

/// A real in at most `w` columns, as `{:>w.ke}` with as many digits as fit.
fn e(v: f64, w: usize) -> String {
    for digits in (1..=w.saturating_sub(7)).rev() {
        let s = format!("{v:.digits$e}");
        if s.len() < w {
            return format!("{s:>w$}");
        }
    }
    format!("{v:>w$e}")
}

/// Writes `set` to `path` (atomically: to a temporary name, then renamed).
pub fn write_particle_deck(
    path: &Path,
    set: &ParticleSet,
    title: &str,
    section: DeckSection,
) -> Result<()> {
    let mut parts: Vec<u32> = set.parts.clone();
    parts.sort_unstable();
    parts.dedup();
    // ids beyond 8 digits need LS-DYNA's long format (20-column fields) for the whole deck
    let long = set.ids.iter().any(|&id| id > 99_999_999) || parts.iter().any(|&p| p > 99_999_999);
    let (wi, wr) = if long { (20, 20) } else { (8, 16) };
    let mut s = String::with_capacity(80 * (2 * set.len() + 20));
    s.push_str(if long {
        "*KEYWORD LONG=Y\n*TITLE\n"
    } else {
        "*KEYWORD\n*TITLE\n"
    });
    s.push_str(&format!("{}\n", title.chars().take(80).collect::<String>()));
    for &pid in &parts {
        s.push_str("*PART\n");
        s.push_str(&format!("SPH part {pid}\n"));
        s.push_str(
            "$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid\n",
        );
        let w = if long { 20 } else { 10 };
        s.push_str(&format!("{pid:>w$}{pid:>w$}{pid:>w$}{:>w$}\n", 0));
        s.push_str("*SECTION_SPH\n");
        s.push_str("$#   secid      cslh      hmin      hmax    sphini     death     start\n");
        s.push_str(&format!(
            "{pid:>w$}{}{}{}{}{}{}\n",
            e(section.cslh, w),
            e(section.hmin, w),
            e(section.hmax, w),
            e(section.sphini, w),
            e(1e20, w),
            e(0.0, w)
        ));
    }
    s.push_str("*NODE\n$#   nid               x               y               z\n");
    for k in 0..set.len() {
        let x = set.x[k];
        s.push_str(&format!(
            "{:>wi$}{}{}{}\n",
            set.ids[k],
            e(x[0], wr),
            e(x[1], wr),
            e(x[2], wr)
        ));
    }
    s.push_str("*ELEMENT_SPH\n$#   nid     pid            mass\n");
    for k in 0..set.len() {
        s.push_str(&format!(
            "{:>wi$}{:>wi$}{}\n",
            set.ids[k],
            set.parts[k],
            e(set.mass[k], wr)
        ));
    }
    s.push_str("*END\n");
    let tmp = path.with_extension(format!("k.tmp-{}", std::process::id()));
    let res = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(s.as_bytes()).and_then(|_| f.sync_data()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if let Err(err) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(PrepostError::io(path, err));
    }
    Ok(())
}
