//! The project's own binary restart file (`.sphstate`): a complete [`sph_core::State`] plus the resolved case
//! it belongs to, readable without HDF5. Used for checkpoints and `sph run --restart` in the default build.
//!
//! Layout (all integers little-endian):
//!
//! ```text
//! b"SPHSTATE"  u32 format version (1)  u64 header length  header (UTF-8 JSON)
//! column data, in the header's order, each `rows × components` values of its type, little-endian
//! u64 FNV-1a hash of every byte before it
//! ```
//!
//! The header holds the dimension, the time, step and time step (floats as their IEEE-754 bit patterns, so
//! they survive exactly), the case as JSON text, the writer's version and the columns' names, types and
//! shapes. The reader checks every size against the file's length before it allocates, and the hash before
//! it returns, so a truncated or corrupted file is a clear error and never a huge allocation.

use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};
use sph_core::state::{Column, ColumnData};

use crate::error::{PostError, Result};

const MAGIC: &[u8; 8] = b"SPHSTATE";
const FORMAT_VERSION: u32 = 1;

/// A saved state: scalars, the case it belongs to, and the columns of [`sph_core::State::columns`].
#[derive(Debug, Clone, PartialEq)]
pub struct SavedState {
    /// Spatial dimension of the state.
    pub dimension: usize,
    /// Time.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The next time step.
    pub dt: f64,
    /// The resolved case (JSON text) the run was started from.
    pub case: String,
    /// The state's columns.
    pub columns: Vec<Column>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    dimension: usize,
    time_bits: u64,
    step: u64,
    dt_bits: u64,
    version: String,
    case: String,
    columns: Vec<ColumnHeader>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ColumnHeader {
    name: String,
    kind: String,
    rows: u64,
    components: u64,
}

/// FNV-1a, 64 bit, continued over several slices.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn feed(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

struct Hashing<W: Write> {
    inner: W,
    hash: Fnv,
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.feed(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

fn column_bytes(data: &ColumnData, out: &mut impl Write) -> std::io::Result<()> {
    // in blocks, so that a large column does not need a second copy of itself
    const BLOCK: usize = 1 << 14;
    let mut buf = Vec::with_capacity(8 * BLOCK);
    macro_rules! put {
        ($v:expr) => {
            for chunk in $v.chunks(BLOCK) {
                buf.clear();
                for x in chunk {
                    buf.extend_from_slice(&x.to_le_bytes());
                }
                out.write_all(&buf)?;
            }
        };
    }
    match data {
        ColumnData::F64 { data, .. } => put!(data),
        ColumnData::U64(v) => put!(v),
        ColumnData::U32(v) => put!(v),
        ColumnData::U8(v) => out.write_all(v)?,
    }
    Ok(())
}

/// Writes `state` to `path` (atomically: a temporary file renamed when complete).
pub fn write_state(path: &Path, state: &SavedState) -> Result<()> {
    let header = Header {
        dimension: state.dimension,
        time_bits: state.time.to_bits(),
        step: state.step,
        dt_bits: state.dt.to_bits(),
        version: sph_core::VERSION.to_string(),
        case: state.case.clone(),
        columns: state
            .columns
            .iter()
            .map(|c| ColumnHeader {
                name: c.name.clone(),
                kind: c.data.kind().to_string(),
                rows: c.data.rows() as u64,
                components: match &c.data {
                    ColumnData::F64 { components, .. } => *components as u64,
                    _ => 1,
                },
            })
            .collect(),
    };
    let text = serde_json::to_vec(&header).map_err(|e| PostError::Json {
        path: path.to_path_buf(),
        source: e,
    })?;
    crate::atomic::write_atomic(path, |w| {
        let mut h = Hashing {
            inner: w,
            hash: Fnv::new(),
        };
        h.write_all(MAGIC)?;
        h.write_all(&FORMAT_VERSION.to_le_bytes())?;
        h.write_all(&(text.len() as u64).to_le_bytes())?;
        h.write_all(&text)?;
        for c in &state.columns {
            column_bytes(&c.data, &mut h)?;
        }
        let sum = h.hash.0;
        h.inner.write_all(&sum.to_le_bytes())
    })
}

/// Reads a state written by [`write_state`].
pub fn read_state(path: &Path) -> Result<SavedState> {
    let bytes = std::fs::read(path).map_err(|e| PostError::io(path, e))?;
    parse_state(&bytes, path)
}

/// Parses the bytes of a state file (`path` only names it in errors).
pub fn parse_state(bytes: &[u8], path: &Path) -> Result<SavedState> {
    let bad = |message: String| PostError::Format {
        path: path.to_path_buf(),
        message,
    };
    if bytes.len() < 8 || &bytes[..8] != MAGIC {
        return Err(bad(
            "not an sph state file (it does not start with SPHSTATE)".into(),
        ));
    }
    let mut at = 8usize;
    let take = |at: &mut usize, n: usize, what: &str| -> Result<&[u8]> {
        let end = at
            .checked_add(n)
            .filter(|&e| e <= bytes.len())
            .ok_or_else(|| {
                bad(format!(
                    "truncated at byte {} ({what} needs {n} bytes, the file has {})",
                    *at,
                    bytes.len()
                ))
            })?;
        let s = &bytes[*at..end];
        *at = end;
        Ok(s)
    };
    let version = u32::from_le_bytes(
        take(&mut at, 4, "the format version")?
            .try_into()
            .unwrap_or([0; 4]),
    );
    if version != FORMAT_VERSION {
        return Err(bad(format!(
            "format version {version}; this sph reads version {FORMAT_VERSION}"
        )));
    }
    let len = u64::from_le_bytes(
        take(&mut at, 8, "the header length")?
            .try_into()
            .unwrap_or([0; 8]),
    );
    let len = usize::try_from(len).map_err(|_| bad(format!("header length {len} is too large")))?;
    let text = take(&mut at, len, "the header")?;
    let header: Header = serde_json::from_slice(text).map_err(|e| bad(format!("header: {e}")))?;
    if !(1..=3).contains(&header.dimension) {
        return Err(bad(format!(
            "header: dimension {} (expected 1, 2 or 3)",
            header.dimension
        )));
    }
    let mut columns = Vec::with_capacity(header.columns.len().min(64));
    for c in &header.columns {
        let width = match c.kind.as_str() {
            "f64" | "u64" => 8,
            "u32" => 4,
            "u8" => 1,
            other => return Err(bad(format!("column `{}`: unknown type `{other}`", c.name))),
        };
        if c.components == 0 || (c.kind != "f64" && c.components != 1) {
            return Err(bad(format!(
                "column `{}`: {} components",
                c.name, c.components
            )));
        }
        let n = c
            .rows
            .checked_mul(c.components)
            .and_then(|v| v.checked_mul(width))
            .and_then(|v| usize::try_from(v).ok())
            .ok_or_else(|| bad(format!("column `{}`: size overflows", c.name)))?;
        let raw = take(&mut at, n, &format!("column `{}`", c.name))?;
        let data = match c.kind.as_str() {
            "f64" => ColumnData::F64 {
                components: c.components as usize,
                data: raw
                    .chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
                    .collect(),
            },
            "u64" => ColumnData::U64(
                raw.chunks_exact(8)
                    .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
                    .collect(),
            ),
            "u32" => ColumnData::U32(
                raw.chunks_exact(4)
                    .map(|b| u32::from_le_bytes(b.try_into().unwrap_or([0; 4])))
                    .collect(),
            ),
            _ => ColumnData::U8(raw.to_vec()),
        };
        columns.push(Column {
            name: c.name.clone(),
            data,
        });
    }
    let body_end = at;
    let sum = u64::from_le_bytes(
        take(&mut at, 8, "the checksum")?
            .try_into()
            .unwrap_or([0; 8]),
    );
    if at != bytes.len() {
        return Err(bad(format!(
            "{} bytes after the checksum",
            bytes.len() - at
        )));
    }
    let mut h = Fnv::new();
    h.feed(&bytes[..body_end]);
    if h.0 != sum {
        return Err(bad("checksum mismatch: the file is corrupted".into()));
    }
    Ok(SavedState {
        dimension: header.dimension,
        time: f64::from_bits(header.time_bits),
        step: header.step,
        dt: f64::from_bits(header.dt_bits),
        case: header.case,
        columns,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> SavedState {
        SavedState {
            dimension: 2,
            time: 0.1 + 0.2,
            step: 12,
            dt: 1.0 / 3.0,
            case: r#"{"title": "ö"}"#.into(),
            columns: vec![
                Column {
                    name: "x".into(),
                    data: ColumnData::F64 {
                        components: 2,
                        data: (0..40_000).map(|k| (k as f64).sin()).collect(),
                    },
                },
                Column {
                    name: "id".into(),
                    data: ColumnData::U64((0..20_000).map(|k| k * 7).collect()),
                },
                Column {
                    name: "n".into(),
                    data: ColumnData::U32((0..20_000).collect()),
                },
                Column {
                    name: "active".into(),
                    data: ColumnData::U8((0..20_000).map(|k| (k % 2) as u8).collect()),
                },
            ],
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let dir = std::env::temp_dir().join(format!("sph-state-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.sphstate");
        let s = sample();
        write_state(&path, &s).unwrap();
        assert_eq!(read_state(&path).unwrap(), s);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn damaged_files_are_errors_not_panics() {
        let dir = std::env::temp_dir().join(format!("sph-state-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.sphstate");
        write_state(&path, &sample()).unwrap();
        let good = std::fs::read(&path).unwrap();
        let p = Path::new("a.sphstate");
        // every truncation
        for cut in (0..good.len()).step_by(997).chain([good.len() - 1]) {
            let e = parse_state(&good[..cut], p).unwrap_err();
            assert!(e.to_string().starts_with("a.sphstate: "), "{e}");
        }
        // flipped bytes anywhere: an error (header, sizes or checksum), never a panic or a wrong state
        for k in (0..good.len()).step_by(1031) {
            let mut b = good.clone();
            b[k] ^= 0x5a;
            assert!(parse_state(&b, p).is_err(), "flip at {k} went unnoticed");
        }
        // a header announcing 4e9 rows must not allocate them
        let mut b = good.clone();
        let len = u64::from_le_bytes(b[12..20].try_into().unwrap()) as usize;
        let header = String::from_utf8(b[20..20 + len].to_vec()).unwrap();
        assert!(header.contains("\"rows\":20000"), "{header}");
        let patched = header.replacen("\"rows\":20000", "\"rows\":4000000000", 1);
        let mut out = b[..12].to_vec();
        out.extend_from_slice(&(patched.len() as u64).to_le_bytes());
        out.extend_from_slice(patched.as_bytes());
        out.extend_from_slice(&b.split_off(20 + len));
        let e = parse_state(&out, p).unwrap_err();
        assert!(e.to_string().contains("truncated"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
