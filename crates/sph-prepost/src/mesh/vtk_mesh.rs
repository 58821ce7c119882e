//! Hexahedra from VTK files: legacy `.vtk` (ASCII or binary, versions 1.0 to 5.1) and XML `.vtu`, read with
//! `vtkio`, plus what vtkio cannot read itself:
//!
//! - legacy files: only the geometry is needed, so everything after `CELL_TYPES` (point and cell data, FIELD
//!   sections with types such as `vtktypeint64` that vtkio rejects) is cut off before parsing; the counts
//!   in the `POINTS` and `CELLS` headers are checked against the file size first, so a corrupt header
//!   cannot make the reader allocate billions of entries;
//! - `.vtu` with raw appended binary data (vtkio: "unknown variant raw"): read here, with UInt32 or UInt64
//!   headers, optional zlib compression, Float32/Float64 points and Int32/Int64/UInt32/UInt64 cells.
//!
//! VTK_HEXAHEDRON (12) has LS-DYNA's node order; VTK_VOXEL (11) is reordered. Other cell types are counted
//! in `skipped`. vtkio runs behind `catch_unwind`: a panic inside it on a malformed file becomes an error.

use std::path::Path;

use super::{Hex, HexMesh};
use crate::error::{PrepostError, Result};

fn bad(path: &Path, message: impl Into<String>) -> PrepostError {
    PrepostError::Parse {
        path: path.to_path_buf(),
        line: 0,
        message: message.into(),
    }
}

/// Reads the hexahedra of a `.vtk` or `.vtu` file.
pub fn read_vtk_mesh(path: &Path) -> Result<HexMesh> {
    let bytes = std::fs::read(path).map_err(|e| PrepostError::io(path, e))?;
    let xml = bytes.trim_ascii_start().starts_with(b"<");
    let (points, connectivity, offsets, types) = if xml {
        if bytes.windows(13).any(|w| w == b"encoding=\"raw") {
            read_raw_vtu(path, &bytes)?
        } else {
            with_vtkio(path, || {
                vtkio::Vtk::parse_xml(std::io::BufReader::new(&bytes[..]))
            })?
        }
    } else {
        let cut = legacy_geometry(path, &bytes)?;
        with_vtkio(path, || vtkio::Vtk::parse_legacy_be(cut))?
    };
    build(path, points, connectivity, offsets, types)
}

type Geometry = (Vec<f64>, Vec<u64>, Vec<u64>, Vec<u8>);

fn with_vtkio<F>(path: &Path, parse: F) -> Result<Geometry>
where
    F: FnOnce() -> std::result::Result<vtkio::Vtk, vtkio::Error>,
{
    // vtkio may panic on malformed data, while parsing or while converting cells: both run inside here,
    // with the panic message silenced (the user gets the error below instead)
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| -> Result<Geometry> {
        let vtk = parse().map_err(|e| bad(path, format!("not a readable VTK file: {e}")))?;
        geometry_of(path, vtk)
    }));
    std::panic::set_hook(hook);
    result.map_err(|_| bad(path, "the VTK reader failed on this file (malformed data)"))?
}

fn geometry_of(path: &Path, vtk: vtkio::Vtk) -> Result<Geometry> {
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(bad(path, "expected an UNSTRUCTURED_GRID data set"));
    };
    let mut out: Geometry = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for piece in pieces {
        let vtkio::model::Piece::Inline(p) = piece else {
            return Err(bad(path, "pieces in other files are not read"));
        };
        let base = (out.0.len() / 3) as u64;
        let pts = p
            .points
            .cast_into::<f64>()
            .ok_or_else(|| bad(path, "points are not numbers"))?;
        out.0.extend(pts);
        let n_cells = p.cells.types.len();
        let (conn, mut offs) = p.cells.cell_verts.into_xml();
        if offs.len() == n_cells + 1 && offs.first() == Some(&0) {
            offs.remove(0);
        }
        let conn_base = out.1.len() as u64;
        out.1.extend(conn.into_iter().map(|c| c + base));
        out.2.extend(offs.into_iter().map(|o| o + conn_base));
        out.3.extend(p.cells.types.iter().map(|t| *t as u8));
    }
    Ok(out)
}

/// The geometry part of a legacy file: everything before the point/cell data after `CELL_TYPES`, with the
/// header counts checked against the file size.
fn legacy_geometry<'a>(path: &Path, bytes: &'a [u8]) -> Result<&'a [u8]> {
    let find = |pat: &[u8], from: usize| -> Option<usize> {
        bytes
            .get(from..)?
            .windows(pat.len())
            .position(|w| w == pat)
            .map(|k| k + from)
    };
    let count_after = |kw: &[u8]| -> Option<(usize, u64, u64)> {
        let k = find(kw, 0)?;
        let end = find(b"\n", k)?;
        let line = std::str::from_utf8(&bytes[k..end]).ok()?;
        let mut it = line.split_whitespace().skip(1);
        let a = it.next()?.parse().ok()?;
        let b = it.next().and_then(|s| s.parse().ok()).unwrap_or(0);
        Some((k, a, b))
    };
    let size = bytes.len() as u64;
    if let Some((_, n, _)) = count_after(b"POINTS ") {
        if n.saturating_mul(3) > size {
            return Err(bad(
                path,
                format!("POINTS {n} cannot fit in a file of {size} bytes"),
            ));
        }
    }
    if let Some((_, n, m)) = count_after(b"CELLS ") {
        if n > size || m > size {
            return Err(bad(
                path,
                format!("CELLS {n} {m} cannot fit in a file of {size} bytes"),
            ));
        }
    }
    let Some((k, n, _)) = count_after(b"CELL_TYPES ") else {
        return Ok(bytes);
    };
    if n > size {
        return Err(bad(
            path,
            format!("CELL_TYPES {n} cannot fit in a file of {size} bytes"),
        ));
    }
    let mut end = bytes.len();
    for kw in [&b"POINT_DATA"[..], b"CELL_DATA"] {
        if let Some(p) = find(kw, k + 11) {
            end = end.min(p);
        }
    }
    Ok(&bytes[..end])
}

fn build(
    path: &Path,
    points: Vec<f64>,
    conn: Vec<u64>,
    offsets: Vec<u64>,
    types: Vec<u8>,
) -> Result<HexMesh> {
    let n_points = points.len() / 3;
    let mut mesh = HexMesh {
        file: path.to_path_buf(),
        nodes: points.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        ..HexMesh::default()
    };
    if offsets.len() != types.len() {
        return Err(bad(
            path,
            format!(
                "{} cell offsets for {} cell types",
                offsets.len(),
                types.len()
            ),
        ));
    }
    let mut other = std::collections::BTreeMap::<u8, usize>::new();
    let mut start = 0usize;
    for (c, (&end, &ty)) in offsets.iter().zip(&types).enumerate() {
        let end = end as usize;
        if end < start || end > conn.len() {
            return Err(bad(path, format!("cell {c}: offsets out of range")));
        }
        let ids = &conn[start..end];
        start = end;
        let order: [usize; 8] = match ty {
            12 => [0, 1, 2, 3, 4, 5, 6, 7],
            11 => [0, 1, 3, 2, 4, 5, 7, 6],
            _ => {
                *other.entry(ty).or_default() += 1;
                continue;
            }
        };
        if ids.len() != 8 {
            return Err(bad(
                path,
                format!("cell {c}: a hexahedron with {} nodes", ids.len()),
            ));
        }
        let mut nodes = [0usize; 8];
        for a in 0..8 {
            let id = ids[order[a]] as usize;
            if id >= n_points {
                return Err(bad(
                    path,
                    format!("cell {c} refers to point {id}, but there are {n_points}"),
                ));
            }
            nodes[a] = id;
        }
        mesh.elements.push(Hex {
            id: c as u64 + 1,
            part: 1,
            nodes,
            line: 0,
        });
    }
    for (ty, n) in other {
        mesh.skipped
            .push(format!("{n} cells of VTK type {ty} (not hexahedra)"));
    }
    Ok(mesh)
}

/// Reads points and cells of an XML UnstructuredGrid with raw appended data.
fn read_raw_vtu(path: &Path, bytes: &[u8]) -> Result<Geometry> {
    let file = sph_vtu::Appended::parse(bytes).map_err(|m| bad(path, m))?;
    let mut points = None;
    let (mut conn, mut offs, mut types) = (None, None, None);
    for array in file.arrays().map_err(|m| bad(path, m))? {
        if array.section != "Points" && array.section != "Cells" {
            continue;
        }
        let raw = file.bytes(array.offset).map_err(|m| bad(path, m))?;
        let values = sph_vtu::numbers(&raw, array.ty).map_err(|m| bad(path, m))?;
        match (array.section, array.name) {
            ("Points", _) => points = Some(values),
            ("Cells", "connectivity") => conn = Some(values),
            ("Cells", "offsets") => offs = Some(values),
            ("Cells", "types") => types = Some(values),
            _ => {}
        }
    }
    let miss = |what: &str| bad(path, format!("no {what} array"));
    let to_u64 = |v: Vec<f64>| {
        v.into_iter()
            .map(|x| x.max(0.0) as u64)
            .collect::<Vec<u64>>()
    };
    Ok((
        points.ok_or_else(|| miss("Points"))?,
        to_u64(conn.ok_or_else(|| miss("connectivity"))?),
        to_u64(offs.ok_or_else(|| miss("offsets"))?),
        types
            .ok_or_else(|| miss("types"))?
            .into_iter()
            .map(|t| t as u8)
            .collect(),
    ))
}
