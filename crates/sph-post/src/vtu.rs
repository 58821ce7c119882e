//! VTK XML UnstructuredGrid (`.vtu`) of particles as VTK_VERTEX cells, written by the project itself in raw
//! appended binary, optionally zlib-compressed (VTK's `vtkZLibDataCompressor` block layout), with the time as
//! field data `TimeValue`. VTK, ParaView, meshio and pyvista read it. vtkio cannot write raw appended data
//! and its zlib writer is slow (see the reference notes), hence this writer; arrays are compressed in
//! parallel blocks at a fast level.
//!
//! Layout of one appended array, with `header_type="UInt64"`:
//! uncompressed: `[n_bytes: u64][data]`;
//! compressed: `[n_blocks][block_size][last_block_size][c_1 … c_n][zlib block 1] … [zlib block n]`.
//!
//! The reader accepts what this writer produces (raw appended, compressed or not, little-endian) so that
//! `sph info` and `sph convert` work on output files and round trips can be tested bit for bit.

use std::io::{Read, Write};
use std::path::Path;

use flate2::write::ZlibEncoder;
use rayon::prelude::*;

use crate::atomic::write_atomic;
use crate::error::{PostError, Result};
use crate::frame::{Field, FieldValues, Frame};

const BLOCK: usize = 1 << 18;

/// How arrays are encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// Raw bytes.
    Raw,
    /// zlib at the given level (1 fast … 9 small).
    Zlib(u32),
}

impl Default for Encoding {
    fn default() -> Self {
        Encoding::Zlib(1)
    }
}

fn vtk_type(v: &FieldValues) -> &'static str {
    match v {
        FieldValues::I64(_) => "Int64",
        FieldValues::I32(_) => "Int32",
        FieldValues::U8(_) => "UInt8",
        FieldValues::F64 { .. } => "Float64",
    }
}

fn bytes_of(v: &FieldValues) -> Vec<u8> {
    match v {
        FieldValues::I64(d) => d.iter().flat_map(|x| x.to_le_bytes()).collect(),
        FieldValues::I32(d) => d.iter().flat_map(|x| x.to_le_bytes()).collect(),
        FieldValues::U8(d) => d.clone(),
        FieldValues::F64 { data, .. } => data.iter().flat_map(|x| x.to_le_bytes()).collect(),
    }
}

fn encode(raw: &[u8], enc: Encoding) -> std::io::Result<Vec<u8>> {
    match enc {
        Encoding::Raw => {
            let mut out = Vec::with_capacity(raw.len() + 8);
            out.extend_from_slice(&(raw.len() as u64).to_le_bytes());
            out.extend_from_slice(raw);
            Ok(out)
        }
        Encoding::Zlib(level) => {
            let blocks: Vec<&[u8]> = if raw.is_empty() {
                Vec::new()
            } else {
                raw.chunks(BLOCK).collect()
            };
            let compressed: Vec<Vec<u8>> = blocks
                .par_iter()
                .map(|b| {
                    let mut e = ZlibEncoder::new(Vec::new(), flate2::Compression::new(level));
                    e.write_all(b)?;
                    e.finish()
                })
                .collect::<std::io::Result<_>>()?;
            let last = blocks.last().map(|b| b.len()).unwrap_or(0);
            let mut out = Vec::new();
            out.extend_from_slice(&(blocks.len() as u64).to_le_bytes());
            out.extend_from_slice(&(BLOCK as u64).to_le_bytes());
            out.extend_from_slice(&(last as u64).to_le_bytes());
            for c in &compressed {
                out.extend_from_slice(&(c.len() as u64).to_le_bytes());
            }
            for c in &compressed {
                out.extend_from_slice(c);
            }
            Ok(out)
        }
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Writes `frame` to `path` (atomically).
pub fn write_vtu(path: &Path, frame: &Frame, enc: Encoding) -> Result<()> {
    let n = frame.points.len();
    // arrays in appended order: TimeValue, point data, points, connectivity, offsets, types
    let mut arrays: Vec<(String, &'static str, usize, Vec<u8>)> = Vec::new();
    arrays.push((
        "TimeValue".into(),
        "Float64",
        1,
        frame.time.to_le_bytes().to_vec(),
    ));
    for f in &frame.fields {
        arrays.push((
            f.name.clone(),
            vtk_type(&f.values),
            f.values.components(),
            bytes_of(&f.values),
        ));
    }
    let pts: Vec<u8> = frame
        .points
        .iter()
        .flat_map(|p| p.iter().flat_map(|x| x.to_le_bytes()))
        .collect();
    arrays.push(("Points".into(), "Float64", 3, pts));
    let conn: Vec<u8> = (0..n as i64).flat_map(|i| i.to_le_bytes()).collect();
    let offs: Vec<u8> = (1..=n as i64).flat_map(|i| i.to_le_bytes()).collect();
    arrays.push(("connectivity".into(), "Int64", 1, conn));
    arrays.push(("offsets".into(), "Int64", 1, offs));
    arrays.push(("types".into(), "UInt8", 1, vec![1u8; n]));
    let encoded: Vec<Vec<u8>> = arrays
        .iter()
        .map(|a| encode(&a.3, enc))
        .collect::<std::io::Result<_>>()
        .map_err(|e| PostError::io(path, e))?;
    let mut offsets = Vec::with_capacity(encoded.len());
    let mut off = 0usize;
    for e in &encoded {
        offsets.push(off);
        off += e.len();
    }
    let tag = |k: usize, extra: &str| {
        let (name, ty, comps, _) = &arrays[k];
        let comp = if *comps > 1 {
            format!(" NumberOfComponents=\"{comps}\"")
        } else {
            String::new()
        };
        format!(
            "<DataArray type=\"{ty}\" Name=\"{}\"{comp}{extra} format=\"appended\" offset=\"{}\"/>\n",
            xml_escape(name),
            offsets[k]
        )
    };
    let mut head = String::new();
    head.push_str("<?xml version=\"1.0\"?>\n");
    let compressor = match enc {
        Encoding::Raw => "",
        Encoding::Zlib(_) => " compressor=\"vtkZLibDataCompressor\"",
    };
    head.push_str(&format!(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"{compressor}>\n"
    ));
    head.push_str("<UnstructuredGrid>\n<FieldData>\n");
    head.push_str(&tag(0, " NumberOfTuples=\"1\""));
    head.push_str("</FieldData>\n");
    head.push_str(&format!(
        "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData>\n"
    ));
    let nf = frame.fields.len();
    for k in 1..=nf {
        head.push_str(&tag(k, ""));
    }
    head.push_str("</PointData>\n<Points>\n");
    head.push_str(&tag(nf + 1, ""));
    head.push_str("</Points>\n<Cells>\n");
    for k in nf + 2..nf + 5 {
        head.push_str(&tag(k, ""));
    }
    head.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
    write_atomic(path, |w| {
        w.write_all(head.as_bytes())?;
        for e in &encoded {
            w.write_all(e)?;
        }
        w.write_all(b"\n</AppendedData>\n</VTKFile>\n")
    })
}

/// Reads a `.vtu` written by [`write_vtu`] (raw appended binary, compressed or not) back into a frame.
pub fn read_vtu(path: &Path) -> Result<Frame> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|e| PostError::io(path, e))?;
    let bad = |m: String| PostError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    if !bytes
        .windows(29)
        .any(|w| w == b"<AppendedData encoding=\"raw\">")
    {
        return Err(bad(
            "no raw <AppendedData> section (only sph's own .vtu layout is read)".into(),
        ));
    }
    let file = sph_vtu::Appended::parse(&bytes).map_err(bad)?;
    let head = file.head();
    if !file.data().trim_ascii_end().ends_with(b"</VTKFile>") {
        return Err(bad("file is truncated: no closing </VTKFile>".into()));
    }
    if !file.wide() || !head.contains("byte_order=\"LittleEndian\"") {
        return Err(bad(
            "expected header_type=\"UInt64\" and byte_order=\"LittleEndian\"".into(),
        ));
    }
    let n_points: usize = head
        .find("NumberOfPoints=\"")
        .and_then(|k| sph_vtu::attr(&head[k - 1..], "NumberOfPoints"))
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| bad("Piece has no NumberOfPoints".into()))?;
    let mut frame = Frame {
        time: 0.0,
        step: 0,
        points: Vec::new(),
        fields: Vec::new(),
    };
    for array in file.arrays().map_err(bad)? {
        if array.section == "Cells" {
            continue;
        }
        let raw = file.bytes(array.offset).map_err(bad)?;
        read_array(&mut frame, array, raw, n_points).map_err(bad)?;
    }
    if frame.points.len() != n_points {
        return Err(bad("no Points array".into()));
    }
    Ok(frame)
}

/// Puts one decoded array of a `.vtu` into `frame`: the time, the points, or a point field.
fn read_array(
    frame: &mut Frame,
    array: sph_vtu::Array,
    raw: Vec<u8>,
    n_points: usize,
) -> std::result::Result<(), String> {
    let name = array.name;
    let f64s = || -> Vec<f64> {
        raw.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect()
    };
    match array.section {
        "FieldData" if name == "TimeValue" => {
            frame.time = f64s().first().copied().unwrap_or(0.0);
        }
        "Points" => {
            let v = f64s();
            if v.len() != 3 * n_points {
                return Err(format!(
                    "Points has {} values, expected {}",
                    v.len(),
                    3 * n_points
                ));
            }
            frame.points = v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        }
        "PointData" => {
            let values = match array.ty {
                "Float64" => FieldValues::F64 {
                    components: array.components,
                    data: f64s(),
                },
                "Int64" => FieldValues::I64(
                    raw.chunks_exact(8)
                        .map(|c| i64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                        .collect(),
                ),
                "Int32" => FieldValues::I32(
                    raw.chunks_exact(4)
                        .map(|c| i32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
                        .collect(),
                ),
                "UInt8" => FieldValues::U8(raw),
                other => return Err(format!("DataArray {name}: type {other} not read")),
            };
            if values.points() != n_points {
                return Err(format!(
                    "array {name} has {} tuples, expected {n_points}",
                    values.points()
                ));
            }
            frame.fields.push(Field {
                name: name.to_string(),
                values,
            });
        }
        _ => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(n: usize) -> Frame {
        Frame {
            time: 0.125,
            step: 3,
            points: (0..n)
                .map(|i| [i as f64, 0.5 * i as f64, -1.0 / (i as f64 + 1.0)])
                .collect(),
            fields: vec![
                Field {
                    name: "id".into(),
                    values: FieldValues::I64((0..n as i64).map(|i| i * 7 + 1).collect()),
                },
                Field {
                    name: "part".into(),
                    values: FieldValues::I32(vec![3; n]),
                },
                Field {
                    name: "density".into(),
                    values: FieldValues::F64 {
                        components: 1,
                        data: (0..n).map(|i| 1000.0 + (i as f64).sin()).collect(),
                    },
                },
                Field {
                    name: "stress".into(),
                    values: FieldValues::F64 {
                        components: 6,
                        data: (0..6 * n).map(|i| (i as f64).cos() * 1e6).collect(),
                    },
                },
                Field {
                    name: "active".into(),
                    values: FieldValues::U8((0..n).map(|i| (i % 2) as u8).collect()),
                },
            ],
        }
    }

    #[test]
    fn round_trip_is_bit_exact_raw_and_compressed() {
        let dir = std::env::temp_dir().join(format!("sph-vtu-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (k, enc) in [Encoding::Raw, Encoding::Zlib(1), Encoding::Zlib(6)]
            .into_iter()
            .enumerate()
        {
            // more than one compression block
            let f = sample(40_000);
            let path = dir.join(format!("f{k}.vtu"));
            write_vtu(&path, &f, enc).unwrap();
            let g = read_vtu(&path).unwrap();
            assert_eq!(g.time.to_bits(), f.time.to_bits());
            assert_eq!(g.points, f.points);
            assert_eq!(g.fields, f.fields);
        }
        let empty = Frame {
            time: 0.0,
            step: 0,
            points: vec![],
            fields: vec![],
        };
        let path = dir.join("empty.vtu");
        write_vtu(&path, &empty, Encoding::default()).unwrap();
        assert_eq!(read_vtu(&path).unwrap().points.len(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn truncated_file_is_an_error_not_a_panic() {
        let dir = std::env::temp_dir().join(format!("sph-vtu-trunc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.vtu");
        write_vtu(&path, &sample(100), Encoding::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        for cut in [10, bytes.len() / 2, bytes.len() - 40] {
            std::fs::write(&path, &bytes[..cut]).unwrap();
            assert!(read_vtu(&path).is_err(), "cut at {cut}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
