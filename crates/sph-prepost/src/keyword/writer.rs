//! Writing particles as an LS-DYNA deck: `*KEYWORD`, `*PART` + `*SECTION_SPH` per part, `*NODE` (I8, 3×E16),
//! `*ELEMENT_SPH` (NID I8, PID I8, MASS E16), `*END` — what LS-DYNA itself reads.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use sph_core::defaults;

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
            cslh: defaults::CSLH,
            hmin: defaults::HMIN,
            hmax: defaults::HMAX,
            sphini: defaults::SPHINI,
        }
    }
}

/// Appends a real right-aligned in `w` columns, as `{:.pe}` with the most digits that leave a blank column.
fn e_into(out: &mut String, buf: &mut String, v: f64, w: usize) {
    use std::fmt::Write as _;
    for digits in (1..=w.saturating_sub(7)).rev() {
        buf.clear();
        let _ = write!(buf, "{v:.digits$e}");
        if buf.len() < w {
            let _ = write!(out, "{buf:>w$}");
            return;
        }
    }
    let _ = write!(out, "{v:>w$e}");
}

/// A real in at most `w` columns (see [`e_into`]).
fn e(v: f64, w: usize) -> String {
    let mut out = String::new();
    e_into(&mut out, &mut String::new(), v, w);
    out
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
            e(defaults::SECTION_DEATH, w),
            e(defaults::START, w)
        ));
    }
    s.push_str("*NODE\n$#   nid               x               y               z\n");
    let mut buf = String::new();
    for k in 0..set.len() {
        let _ = write!(s, "{:>wi$}", set.ids[k]);
        for c in set.x[k] {
            e_into(&mut s, &mut buf, c, wr);
        }
        s.push('\n');
    }
    s.push_str("*ELEMENT_SPH\n$#   nid     pid            mass\n");
    for k in 0..set.len() {
        let _ = write!(s, "{:>wi$}{:>wi$}", set.ids[k], set.parts[k]);
        e_into(&mut s, &mut buf, set.mass[k], wr);
        s.push('\n');
    }
    s.push_str("*END\n");
    atomic_write(path, s.as_bytes())
}

/// Writes `bytes` to `path` through a temporary file in the same folder, renamed when complete, so that
/// `path` is never left half-written.
pub(crate) fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let res = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_data()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if let Err(err) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(PrepostError::io(path, err));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::keyword::{read_deck, read_sph_particles};
    use crate::lattice::BoxLattice;

    #[test]
    fn written_decks_read_back_as_the_same_particles() {
        let dir = std::env::temp_dir().join(format!("sph-deck-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (first_id, name) in [(1u64, "short.k"), (123_456_789_000, "long.k")] {
            let set = BoxLattice::with_counts(3, [-1.0, 0.0, 2.0], [1.0, 0.3, 2.5], [7, 3, 4])
                .unwrap()
                .generate(7.85e-9, 4, first_id);
            let path = dir.join(name);
            write_particle_deck(&path, &set, "round trip", DeckSection::default()).unwrap();
            let back = read_sph_particles(&read_deck(&path).unwrap())
                .unwrap()
                .into_set(|_| Some(7.85e-9))
                .unwrap();
            assert_eq!(back.ids, set.ids, "{name}");
            assert_eq!(back.parts, set.parts);
            for k in 0..set.len() {
                for a in 0..3 {
                    assert!((back.x[k][a] - set.x[k][a]).abs() <= 1e-9 * (1.0 + set.x[k][a].abs()));
                }
                assert!((back.mass[k] - set.mass[k]).abs() <= 1e-9 * set.mass[k]);
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn reals_fit_their_columns() {
        for v in [
            0.0,
            1.0,
            -1.0,
            1e-300,
            -1.234567890123e-100,
            6.02e23,
            1.0e308,
            -f64::MIN_POSITIVE,
        ] {
            let s = e(v, 16);
            assert_eq!(s.len(), 16, "`{s}`");
            assert!(s.starts_with(' '), "`{s}` has no separating blank");
            let back: f64 = s.trim().parse().unwrap();
            assert!((back - v).abs() <= 1e-6 * v.abs(), "{v} -> {s}");
        }
    }
}
