//! `sph-vtu`: the one decoder of VTK XML files with raw appended data (`<AppendedData encoding="raw">`),
//! plain or zlib-compressed (`vtkZLibDataCompressor`), with 32- or 64-bit headers, little-endian. sph's
//! particle reader (`sph-post`) and its mesh reader (`sph-prepost`) both read through it; each checks
//! what its own files must hold. Errors are messages without the file's name, which the callers add.
//!
//! Layout (VTK's file-formats document): the XML header ends where `<AppendedData` starts; after its `_`
//! come the arrays, each at its `offset`: uncompressed, a header word with the byte count and the bytes;
//! compressed, a header of `[blocks, block size, last block size, size of each compressed block…]` and the
//! zlib blocks.

use std::io::Read;

/// A parsed file: its XML header and its appended data.
#[derive(Debug, Clone, Copy)]
pub struct Appended<'a> {
    head: &'a str,
    data: &'a [u8],
    wide: bool,
    compressed: bool,
}

/// One `<DataArray>` of the header, in file order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Array<'a> {
    /// The element it is in: `Points`, `Cells`, `PointData`, `CellData` or `FieldData` (empty before any).
    pub section: &'a str,
    /// Its `Name` (empty if none).
    pub name: &'a str,
    /// Its `type` (`Float64`, `Int32`, …).
    pub ty: &'a str,
    /// Its `NumberOfComponents` (1 if not given).
    pub components: usize,
    /// Its `offset` into the appended data.
    pub offset: usize,
}

/// The value of attribute `name` in an XML `tag`.
pub fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')? + start;
    Some(&tag[start..end])
}

impl<'a> Appended<'a> {
    /// Splits `bytes` into the XML header and the appended data, and reads the header's layout.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, String> {
        let marker = b"<AppendedData";
        let pos = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .ok_or("no <AppendedData> section")?;
        let head = std::str::from_utf8(&bytes[..pos]).map_err(|_| "XML header is not UTF-8")?;
        let underscore = bytes[pos..]
            .iter()
            .position(|&b| b == b'_')
            .ok_or("appended data has no leading '_'")?;
        let data = &bytes[pos + underscore + 1..];
        let vtkfile = head.find("<VTKFile").map(|k| &head[k..]).unwrap_or("");
        if attr(vtkfile, "byte_order") == Some("BigEndian") {
            return Err("big-endian .vtu files are not read".into());
        }
        Ok(Self {
            head,
            data,
            wide: attr(vtkfile, "header_type") == Some("UInt64"),
            compressed: attr(vtkfile, "compressor").is_some(),
        })
    }

    /// The XML header (everything before `<AppendedData`).
    pub fn head(&self) -> &'a str {
        self.head
    }

    /// The appended data after its `_`.
    pub fn data(&self) -> &'a [u8] {
        self.data
    }

    /// Whether the header words are 64-bit (`header_type="UInt64"`).
    pub fn wide(&self) -> bool {
        self.wide
    }

    /// The `<DataArray>` tags of the header, with the element each is in.
    pub fn arrays(&self) -> Result<Vec<Array<'a>>, String> {
        let mut out = Vec::new();
        let mut section = "";
        let mut rest = self.head;
        while let Some(k) = rest.find('<') {
            rest = &rest[k..];
            let end = rest.find('>').ok_or("unterminated XML tag")?;
            let tag = &rest[..=end];
            rest = &rest[end + 1..];
            for s in ["PointData", "CellData", "Points", "Cells", "FieldData"] {
                if tag[1..].starts_with(s) {
                    section = s;
                }
            }
            if !tag.starts_with("<DataArray") {
                continue;
            }
            let name = attr(tag, "Name").unwrap_or("");
            out.push(Array {
                section,
                name,
                ty: attr(tag, "type").ok_or_else(|| format!("DataArray {name} has no type"))?,
                components: attr(tag, "NumberOfComponents")
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(1),
                offset: attr(tag, "offset")
                    .and_then(|s| s.parse().ok())
                    .ok_or_else(|| format!("DataArray {name} is not in appended format"))?,
            });
        }
        Ok(out)
    }

    /// The header word at byte `k` of the appended data.
    fn word(&self, k: usize) -> Result<usize, String> {
        let n = if self.wide { 8 } else { 4 };
        let b = self
            .data
            .get(k..k + n)
            .ok_or_else(|| format!("appended data ends early at byte {k}"))?;
        Ok(if self.wide {
            u64::from_le_bytes(b.try_into().unwrap_or([0; 8])) as usize
        } else {
            u32::from_le_bytes(b.try_into().unwrap_or([0; 4])) as usize
        })
    }

    /// The bytes of the array at `offset`, inflated if the file is compressed.
    pub fn bytes(&self, offset: usize) -> Result<Vec<u8>, String> {
        let w = if self.wide { 8 } else { 4 };
        let past_end = || format!("array at offset {offset} runs past the end of the file");
        if !self.compressed {
            let len = self.word(offset)?;
            return self
                .data
                .get(offset + w..offset + w + len)
                .map(|s| s.to_vec())
                .ok_or_else(past_end);
        }
        let blocks = self.word(offset)?;
        if blocks > self.data.len() / w {
            return Err(format!("array at offset {offset} claims {blocks} blocks"));
        }
        let mut out = Vec::new();
        let mut cur = offset + w * (3 + blocks);
        for b in 0..blocks {
            let c = self.word(offset + w * (3 + b))?;
            let block = self.data.get(cur..cur + c).ok_or_else(|| {
                format!("block {b} of the array at offset {offset} runs past the end of the file")
            })?;
            flate2::read::ZlibDecoder::new(block)
                .read_to_end(&mut out)
                .map_err(|e| format!("array at offset {offset}: {e}"))?;
            cur += c;
        }
        Ok(out)
    }
}

/// Little-endian values of type `ty` in `raw`, as f64 (integers exactly up to 2⁵³).
pub fn numbers(raw: &[u8], ty: &str) -> Result<Vec<f64>, String> {
    fn each<const N: usize>(raw: &[u8], f: impl Fn([u8; N]) -> f64) -> Vec<f64> {
        raw.chunks_exact(N)
            .map(|c| f(c.try_into().unwrap_or([0; N])))
            .collect()
    }
    Ok(match ty {
        "Float64" => each::<8>(raw, f64::from_le_bytes),
        "Float32" => each::<4>(raw, |b| f32::from_le_bytes(b) as f64),
        "Int64" => each::<8>(raw, |b| i64::from_le_bytes(b) as f64),
        "UInt64" => each::<8>(raw, |b| u64::from_le_bytes(b) as f64),
        "Int32" => each::<4>(raw, |b| i32::from_le_bytes(b) as f64),
        "UInt32" => each::<4>(raw, |b| u32::from_le_bytes(b) as f64),
        "UInt8" | "Int8" => raw.iter().map(|&b| b as f64).collect(),
        other => return Err(format!("data type {other} is not read")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// A file with one Float64 array of `values` at offset 0 and a `Cells` array after it, plain or
    /// compressed, with 32- or 64-bit headers.
    fn file(values: &[f64], wide: bool, compressed: bool) -> Vec<u8> {
        let raw: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let word = |n: usize| -> Vec<u8> {
            if wide {
                (n as u64).to_le_bytes().to_vec()
            } else {
                (n as u32).to_le_bytes().to_vec()
            }
        };
        let array = |bytes: &[u8]| -> Vec<u8> {
            if !compressed {
                return [word(bytes.len()), bytes.to_vec()].concat();
            }
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
            z.write_all(bytes).expect("compressed");
            let z = z.finish().expect("compressed");
            [
                word(1),
                word(bytes.len()),
                word(bytes.len()),
                word(z.len()),
                z,
            ]
            .concat()
        };
        let first = array(&raw);
        let second = array(&[7u8, 8, 9]);
        let head = format!(
            "<VTKFile type=\"UnstructuredGrid\" byte_order=\"LittleEndian\" header_type=\"{}\"{}>\n\
             <Points><DataArray type=\"Float64\" Name=\"p\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/></Points>\n\
             <Cells><DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"{}\"/></Cells>\n",
            if wide { "UInt64" } else { "UInt32" },
            if compressed { " compressor=\"vtkZLibDataCompressor\"" } else { "" },
            first.len()
        );
        [
            head.into_bytes(),
            b"<AppendedData encoding=\"raw\">\n_".to_vec(),
            first,
            second,
            b"\n</AppendedData>\n</VTKFile>\n".to_vec(),
        ]
        .concat()
    }

    /// Every layout decodes to the values written, each array found in its element.
    #[test]
    fn plain_and_compressed_32_and_64_bit_files_decode() {
        let values = [1.5, -2.25, 3.0, 1e-300, 4.0, 5.0];
        for wide in [false, true] {
            for compressed in [false, true] {
                let bytes = file(&values, wide, compressed);
                let f = Appended::parse(&bytes).expect("parses");
                let arrays = f.arrays().expect("arrays");
                assert_eq!(arrays.len(), 2);
                assert_eq!(
                    (arrays[0].section, arrays[0].name, arrays[0].components),
                    ("Points", "p", 3)
                );
                assert_eq!((arrays[1].section, arrays[1].ty), ("Cells", "UInt8"));
                let got =
                    numbers(&f.bytes(arrays[0].offset).expect("bytes"), arrays[0].ty).expect("f64");
                assert_eq!(got, values);
                assert_eq!(f.bytes(arrays[1].offset).expect("bytes"), vec![7, 8, 9]);
            }
        }
    }

    /// A cut file, a lying block count and a big-endian file are errors, not panics.
    #[test]
    fn broken_files_are_errors() {
        let bytes = file(&[1.0, 2.0, 3.0], true, true);
        let f = Appended::parse(&bytes[..bytes.len() - 40]).expect("the header parses");
        let arrays = f.arrays().expect("arrays");
        assert!(f.bytes(arrays[1].offset).is_err());
        let mut lying = bytes.clone();
        let at = lying.windows(2).position(|w| w == b"\n_").expect("data") + 2;
        lying[at..at + 8].copy_from_slice(&u64::MAX.to_le_bytes());
        let f = Appended::parse(&lying).expect("the header parses");
        assert!(f.bytes(0).unwrap_err().contains("claims"));
        let big = String::from_utf8_lossy(&bytes).replace("LittleEndian", "BigEndian");
        assert!(Appended::parse(big.as_bytes()).is_err());
        assert!(Appended::parse(b"<VTKFile>").is_err());
    }
}
