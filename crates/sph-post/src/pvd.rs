//! ParaView data collection (`.pvd`): the list of `.vtu` files with their times, so the time controls of
//! ParaView and pyvista (`pv.get_reader("particles.pvd")`) step through the run. Rewritten atomically after
//! every output.

use std::io::Write;
use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::{PostError, Result};

/// Writes a collection of `(time, relative file name)` entries.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
        )?;
        writeln!(w, "<Collection>")?;
        for (t, file) in entries {
            // {:e} with full precision keeps every time distinct and exact
            writeln!(
                w,
                "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            )?;
        }
        writeln!(w, "</Collection>")?;
        writeln!(w, "</VTKFile>")
    })
}

/// Reads the `(time, file)` entries of a collection written by [`write_pvd`] (or any `.pvd` whose
/// `DataSet` elements carry `timestep` and `file` attributes), in file order.
pub fn read_pvd(path: &Path) -> Result<Vec<(f64, String)>> {
    let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
    let bad = |line: usize, message: String| PostError::Format {
        path: path.to_path_buf(),
        message: format!("line {line}: {message}"),
    };
    let mut entries = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if !line.contains("<DataSet") {
            continue;
        }
        let time = attribute(line, "timestep")
            .ok_or_else(|| bad(k + 1, "a DataSet without a timestep".into()))?;
        let time: f64 = time
            .parse()
            .map_err(|_| bad(k + 1, format!("timestep '{time}' is not a number")))?;
        let file =
            attribute(line, "file").ok_or_else(|| bad(k + 1, "a DataSet without a file".into()))?;
        entries.push((time, file.to_string()));
    }
    Ok(entries)
}

/// The value of `name="..."` in an XML element on one line.
fn attribute<'a>(line: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = line.find(&key)? + key.len();
    let len = line[start..].find('"')?;
    Some(&line[start..start + len])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `write_pvd` writes, `read_pvd` reads back exactly.
    #[test]
    fn a_collection_reads_back_what_was_written() {
        let dir = std::env::temp_dir().join(format!("sph-pvd-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("particles.pvd");
        let entries = vec![
            (0.0, "particles_00000.vtu".to_string()),
            (0.1 + 0.2, "particles_00001.vtu".to_string()),
        ];
        write_pvd(&path, &entries).unwrap();
        assert_eq!(read_pvd(&path).unwrap(), entries);
        std::fs::write(&path, "<DataSet timestep=\"x\" file=\"a.vtu\"/>\n").unwrap();
        let e = read_pvd(&path).unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("'x'"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
