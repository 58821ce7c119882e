//! ParaView data collection (`.pvd`): the list of `.vtu` files with their times, so the time controls of
//! ParaView and pyvista (`pv.get_reader("particles.pvd")`) step through the run. Rewritten atomically after
//! every output.

use std::io::Write;
use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::Result;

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
