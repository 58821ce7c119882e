//! HDF5 output in the H5Part layout (feature `hdf5`): one file per run, a group `/Step#N` per output time
//! with the attribute `TimeValue`, datasets `x`, `y`, `z`, `id` and one dataset per field (vectors and
//! tensors as N × components), chunked and deflate-compressed. h5py and ParaView's H5Part reader open it.
//! The file is written under a temporary name and renamed when the run closes it, so an interrupted run
//! never leaves a truncated `particles.h5`.
//!
//! The file is also a restart file: the root attribute `sph_case` holds the resolved case, and each
//! `/Step#N` may hold a group `restart` with the solver's complete state — one dataset per column of
//! [`sph_core::State::columns`] (floats with several components as N × components) and the attributes
//! `dimension`, `time`, `step`, `dt`. Viewers ignore the subgroup; [`read_state`] reads it back exactly.

use std::path::{Path, PathBuf};

use crate::atomic::temp_name;
use crate::error::{PostError, Result};
use crate::frame::{FieldValues, Frame};
use crate::state_file::SavedState;
use hdf5::types::VarLenUnicode;
use sph_core::state::{Column, ColumnData};

/// An open H5Part file.
pub struct H5PartWriter {
    file: Option<hdf5::File>,
    tmp: PathBuf,
    path: PathBuf,
    steps: usize,
    deflate: Option<u8>,
}

fn h5err(path: &Path, e: hdf5::Error) -> PostError {
    PostError::Format {
        path: path.to_path_buf(),
        message: format!("HDF5: {e}"),
    }
}

impl H5PartWriter {
    /// Starts a new file at `path` (written as a temporary file until [`H5PartWriter::finish`]) whose
    /// frame datasets are shuffled and deflated at level 1.
    pub fn create(path: &Path) -> Result<Self> {
        Self::create_with(path, Some(1))
    }

    /// Like [`H5PartWriter::create`], with the deflate level of the frame datasets (`None`: chunked but
    /// uncompressed, several times faster to write because HDF5's filters run on one thread).
    pub fn create_with(path: &Path, deflate: Option<u8>) -> Result<Self> {
        let tmp = temp_name(path);
        let file = hdf5::File::create(&tmp).map_err(|e| h5err(path, e))?;
        Ok(Self {
            file: Some(file),
            tmp,
            path: path.to_path_buf(),
            steps: 0,
            deflate: deflate.map(|l| l.min(9)),
        })
    }

    /// Continues the series of the file at `path`: a copy of it is written under the temporary name with
    /// its first `keep` steps (those after are left out), and new steps follow them. The file at `path`
    /// stays as it was until [`H5PartWriter::finish`] moves the continued copy over it.
    pub fn continue_from(path: &Path, deflate: Option<u8>, keep: usize) -> Result<Self> {
        let tmp = temp_name(path);
        std::fs::copy(path, &tmp).map_err(|e| PostError::io(path, e))?;
        let file = hdf5::File::open_rw(&tmp).map_err(|e| h5err(path, e))?;
        for (k, _) in step_groups(&file, path)? {
            if k >= keep {
                file.unlink(&format!("Step#{k}"))
                    .map_err(|e| h5err(path, e))?;
            }
        }
        if file.attr("sph_case").is_ok() {
            file.delete_attr("sph_case").map_err(|e| h5err(path, e))?;
        }
        Ok(Self {
            file: Some(file),
            tmp,
            path: path.to_path_buf(),
            steps: keep,
            deflate: deflate.map(|l| l.min(9)),
        })
    }

    /// Appends one output time as `/Step#N`.
    pub fn write(&mut self, frame: &Frame) -> Result<()> {
        let path = self.path.clone();
        let z = self.deflate;
        let file = self.file.as_ref().ok_or_else(|| PostError::Format {
            path: path.clone(),
            message: "file already closed".into(),
        })?;
        let g = file
            .create_group(&format!("Step#{}", self.steps))
            .map_err(|e| h5err(&path, e))?;
        g.new_attr::<f64>()
            .create("TimeValue")
            .and_then(|a| a.write_scalar(&frame.time))
            .map_err(|e| h5err(&path, e))?;
        g.new_attr::<u64>()
            .create("Step")
            .and_then(|a| a.write_scalar(&frame.step))
            .map_err(|e| h5err(&path, e))?;
        for (a, name) in ["x", "y", "z"].iter().enumerate() {
            let v: Vec<f64> = frame.points.iter().map(|p| p[a]).collect();
            dataset_1d(&g, name, &v, z).map_err(|e| h5err(&path, e))?;
        }
        for f in &frame.fields {
            let r = match &f.values {
                FieldValues::I64(v) => dataset_1d(&g, &f.name, v, z),
                FieldValues::I32(v) => dataset_1d(&g, &f.name, v, z),
                FieldValues::U8(v) => dataset_1d(&g, &f.name, v, z),
                FieldValues::F64 {
                    components: 1,
                    data,
                } => dataset_1d(&g, &f.name, data, z),
                FieldValues::F64 { components, data } => {
                    dataset_2d(&g, &f.name, data, *components, z)
                }
            };
            r.map_err(|e| h5err(&path, e))?;
        }
        file.flush().map_err(|e| h5err(&path, e))?;
        self.steps += 1;
        Ok(())
    }

    /// Stores the resolved case (JSON text) as the root attribute `sph_case`, once, before the first state.
    pub fn set_case(&mut self, case_json: &str) -> Result<()> {
        let path = self.path.clone();
        let file = self.open_file()?;
        let text: VarLenUnicode = case_json.parse().map_err(|e| PostError::Format {
            path: path.clone(),
            message: format!("the case text cannot be stored: {e}"),
        })?;
        file.new_attr::<VarLenUnicode>()
            .shape(())
            .create("sph_case")
            .and_then(|a| a.write_scalar(&text))
            .map_err(|e| h5err(&path, e))
    }

    /// Adds the solver state to the step written last, as its `restart` group.
    pub fn write_state(&mut self, state: &SavedState) -> Result<()> {
        let path = self.path.clone();
        let steps = self.steps;
        let file = self.open_file()?;
        if steps == 0 {
            return Err(PostError::Format {
                path,
                message: "a state needs a step written before it".into(),
            });
        }
        let r = (|| -> hdf5::Result<()> {
            let g = file
                .group(&format!("Step#{}", steps - 1))?
                .create_group("restart")?;
            g.new_attr::<u64>()
                .create("dimension")?
                .write_scalar(&(state.dimension as u64))?;
            g.new_attr::<f64>()
                .create("time")?
                .write_scalar(&state.time)?;
            g.new_attr::<u64>()
                .create("step")?
                .write_scalar(&state.step)?;
            g.new_attr::<f64>().create("dt")?.write_scalar(&state.dt)?;
            // restart data is written uncompressed: HDF5's filters run on one thread and would make
            // the state several times slower to write than the frame itself
            for c in &state.columns {
                match &c.data {
                    ColumnData::F64 {
                        components: 1,
                        data,
                    } => plain_1d(&g, &c.name, data)?,
                    ColumnData::F64 { components, data } => {
                        let n = data.len() / (*components).max(1);
                        let arr = ndarray::ArrayView2::from_shape((n, *components), data)
                            .map_err(|e| hdf5::Error::from(e.to_string().as_str()))?;
                        g.new_dataset_builder()
                            .with_data(&arr)
                            .create(c.name.as_str())
                            .map(|_| ())?
                    }
                    ColumnData::U64(v) => plain_1d(&g, &c.name, v)?,
                    ColumnData::U32(v) => plain_1d(&g, &c.name, v)?,
                    ColumnData::U8(v) => plain_1d(&g, &c.name, v)?,
                }
            }
            file.flush()
        })();
        r.map_err(|e| h5err(&path, e))
    }

    fn open_file(&self) -> Result<&hdf5::File> {
        self.file.as_ref().ok_or_else(|| PostError::Format {
            path: self.path.clone(),
            message: "file already closed".into(),
        })
    }

    /// Closes the file and moves it to its final name.
    pub fn finish(mut self) -> Result<()> {
        if let Some(f) = self.file.take() {
            f.close().map_err(|e| h5err(&self.path, e))?;
        }
        std::fs::rename(&self.tmp, &self.path).map_err(|e| PostError::io(&self.path, e))
    }
}

fn dataset_2d(
    g: &hdf5::Group,
    name: &str,
    data: &[f64],
    c: usize,
    deflate: Option<u8>,
) -> hdf5::Result<()> {
    let n = data.len() / c.max(1);
    let arr = ndarray::ArrayView2::from_shape((n, c), data)
        .map_err(|e| hdf5::Error::from(e.to_string().as_str()))?;
    let mut b = g.new_dataset_builder();
    if n > 0 {
        b = b.chunk((n.min(1 << 16), c));
        if let Some(level) = deflate {
            b = b.shuffle().deflate(level);
        }
    }
    b.with_data(&arr).create(name).map(|_| ())
}

/// The `/Step#N` groups of an open file with their N, in order of N.
fn step_groups(file: &hdf5::File, path: &Path) -> Result<Vec<(usize, hdf5::Group)>> {
    let mut out = Vec::new();
    for name in file.member_names().map_err(|e| h5err(path, e))? {
        let Some(k) = name
            .strip_prefix("Step#")
            .and_then(|k| k.parse::<usize>().ok())
        else {
            continue;
        };
        out.push((k, file.group(&name).map_err(|e| h5err(path, e))?));
    }
    out.sort_by_key(|s| s.0);
    Ok(out)
}

/// The `/Step#N` groups of an H5Part file, as (N, TimeValue), in order.
pub fn steps(path: &Path) -> Result<Vec<(usize, f64)>> {
    let file = hdf5::File::open(path).map_err(|e| h5err(path, e))?;
    step_groups(&file, path)?
        .into_iter()
        .map(|(k, g)| {
            g.attr("TimeValue")
                .and_then(|a| a.read_scalar())
                .map(|t: f64| (k, t))
                .map_err(|e| h5err(path, e))
        })
        .collect()
}

/// Reads `/Step#N` (`step = Some(N)`, default the last) as a frame: points from `x`, `y`, `z` and every
/// other dataset as a field (floats with several components from N × components datasets).
pub fn read_frame(path: &Path, step: Option<usize>) -> Result<Frame> {
    let bad = |message: String| PostError::Format {
        path: path.to_path_buf(),
        message,
    };
    let all = steps(path)?;
    let (k, time) = match step {
        Some(k) => *all
            .iter()
            .find(|s| s.0 == k)
            .ok_or_else(|| bad(format!("no /Step#{k}; the file has {}", list_steps(&all))))?,
        None => *all
            .last()
            .ok_or_else(|| bad("no /Step#N groups: not an H5Part particle file".into()))?,
    };
    let file = hdf5::File::open(path).map_err(|e| h5err(path, e))?;
    let r = (|| -> hdf5::Result<Frame> {
        let g = file.group(&format!("Step#{k}"))?;
        let step: u64 = g.attr("Step").and_then(|a| a.read_scalar()).unwrap_or(0);
        let coord = |name: &str| -> hdf5::Result<Vec<f64>> {
            match g.dataset(name) {
                Ok(ds) => ds.read_raw::<f64>(),
                Err(_) => Ok(Vec::new()),
            }
        };
        let x = coord("x")?;
        if x.is_empty() && !g.member_names()?.iter().any(|m| m == "x") {
            return Err("dataset `x` is missing".into());
        }
        let n = x.len();
        let (y, z) = (coord("y")?, coord("z")?);
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        let points = (0..n).map(|i| [x[i], at(&y, i), at(&z, i)]).collect();
        let mut fields = Vec::new();
        for name in g.member_names()? {
            if ["x", "y", "z"].contains(&name.as_str()) {
                continue;
            }
            let Ok(ds) = g.dataset(&name) else { continue };
            let dtype = ds.dtype()?;
            let shape = ds.shape();
            if shape.first().copied() != Some(n) {
                return Err(format!(
                    "dataset `{name}` has {:?} rows, the points {n}",
                    shape.first()
                )
                .as_str()
                .into());
            }
            let values = if dtype.is::<f64>() {
                FieldValues::F64 {
                    components: if shape.len() == 2 { shape[1] } else { 1 },
                    data: ds.read_raw::<f64>()?,
                }
            } else if dtype.is::<i64>() {
                FieldValues::I64(ds.read_raw::<i64>()?)
            } else if dtype.is::<i32>() {
                FieldValues::I32(ds.read_raw::<i32>()?)
            } else if dtype.is::<u8>() {
                FieldValues::U8(ds.read_raw::<u8>()?)
            } else {
                continue;
            };
            fields.push(crate::frame::Field { name, values });
        }
        Ok(Frame {
            time,
            step,
            points,
            fields,
        })
    })();
    r.map_err(|e| bad(format!("/Step#{k}: {e}")))
}

/// The steps of an H5Part file that carry a restart state, as (index N of `/Step#N`, time).
pub fn restart_steps(path: &Path) -> Result<Vec<(usize, f64)>> {
    let file = hdf5::File::open(path).map_err(|e| h5err(path, e))?;
    let mut out = Vec::new();
    for (k, g) in step_groups(&file, path)? {
        if let Ok(r) = g.group("restart") {
            let t: f64 = r
                .attr("time")
                .and_then(|a| a.read_scalar())
                .map_err(|e| h5err(path, e))?;
            out.push((k, t));
        }
    }
    Ok(out)
}

/// Reads the restart state of `/Step#N` (`step = Some(N)`), or of the last step that has one.
pub fn read_state(path: &Path, step: Option<usize>) -> Result<SavedState> {
    let bad = |message: String| PostError::Format {
        path: path.to_path_buf(),
        message,
    };
    let steps = restart_steps(path)?;
    let k = match step {
        Some(k) => {
            if !steps.iter().any(|s| s.0 == k) {
                return Err(bad(format!(
                    "no restart state at Step#{k}; the file has states at {}",
                    list_steps(&steps)
                )));
            }
            k
        }
        None => steps.last().map(|s| s.0).ok_or_else(|| {
            bad("the file holds no restart state (no /Step#N/restart group)".into())
        })?,
    };
    let file = hdf5::File::open(path).map_err(|e| h5err(path, e))?;
    let case: VarLenUnicode = file
        .attr("sph_case")
        .and_then(|a| a.read_scalar())
        .map_err(|e| bad(format!("attribute `sph_case` (the resolved case): {e}")))?;
    let r = (|| -> hdf5::Result<SavedState> {
        let g = file.group(&format!("Step#{k}"))?.group("restart")?;
        let dimension: u64 = g.attr("dimension")?.read_scalar()?;
        let time: f64 = g.attr("time")?.read_scalar()?;
        let step: u64 = g.attr("step")?.read_scalar()?;
        let dt: f64 = g.attr("dt")?.read_scalar()?;
        let mut columns = Vec::new();
        for name in g.member_names()? {
            let ds = g.dataset(&name)?;
            let dtype = ds.dtype()?;
            let shape = ds.shape();
            let data = if dtype.is::<f64>() {
                let components = if shape.len() == 2 { shape[1] } else { 1 };
                ColumnData::F64 {
                    components,
                    data: ds.read_raw::<f64>()?,
                }
            } else if dtype.is::<u64>() {
                ColumnData::U64(ds.read_raw::<u64>()?)
            } else if dtype.is::<u32>() {
                ColumnData::U32(ds.read_raw::<u32>()?)
            } else if dtype.is::<u8>() {
                ColumnData::U8(ds.read_raw::<u8>()?)
            } else {
                return Err(format!("dataset `{name}` has an unexpected type")
                    .as_str()
                    .into());
            };
            columns.push(Column { name, data });
        }
        Ok(SavedState {
            dimension: dimension as usize,
            time,
            step,
            dt,
            case: case.as_str().to_string(),
            columns,
        })
    })();
    r.map_err(|e| bad(format!("/Step#{k}/restart: {e}")))
}

fn list_steps(steps: &[(usize, f64)]) -> String {
    if steps.is_empty() {
        return "none".into();
    }
    steps
        .iter()
        .map(|(k, t)| format!("Step#{k} (t = {t:e})"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn plain_1d<T: hdf5::H5Type>(g: &hdf5::Group, name: &str, v: &[T]) -> hdf5::Result<()> {
    g.new_dataset_builder()
        .with_data(v)
        .create(name)
        .map(|_| ())
}

fn dataset_1d<T: hdf5::H5Type>(
    g: &hdf5::Group,
    name: &str,
    v: &[T],
    deflate: Option<u8>,
) -> hdf5::Result<()> {
    let mut b = g.new_dataset_builder();
    if !v.is_empty() {
        b = b.chunk(v.len().min(1 << 16));
        if let Some(level) = deflate {
            b = b.shuffle().deflate(level);
        }
    }
    b.with_data(v).create(name).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Field;

    #[test]
    fn round_trip_is_bit_exact() {
        let dir = std::env::temp_dir().join(format!("sph-h5-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("particles.h5");
        let n = 5000;
        let frame = |t: f64| Frame {
            time: t,
            step: 7,
            points: (0..n).map(|i| [i as f64 * 0.1, -(i as f64), t]).collect(),
            fields: vec![
                Field {
                    name: "id".into(),
                    values: FieldValues::I64((0..n as i64).collect()),
                },
                Field {
                    name: "velocity".into(),
                    values: FieldValues::F64 {
                        components: 3,
                        data: (0..3 * n).map(|k| (k as f64).sqrt() * t).collect(),
                    },
                },
            ],
        };
        let mut w = H5PartWriter::create(&path).unwrap();
        w.write(&frame(0.0)).unwrap();
        w.write(&frame(0.5)).unwrap();
        assert!(
            !path.exists(),
            "final name appears only when the file is complete"
        );
        w.finish().unwrap();
        let f = hdf5::File::open(&path).unwrap();
        for (k, t) in [0.0f64, 0.5].into_iter().enumerate() {
            let g = f.group(&format!("Step#{k}")).unwrap();
            let tv: f64 = g.attr("TimeValue").unwrap().read_scalar().unwrap();
            assert_eq!(tv.to_bits(), t.to_bits());
            let want = frame(t);
            let x: Vec<f64> = g.dataset("x").unwrap().read_raw().unwrap();
            assert_eq!(x, want.points.iter().map(|p| p[0]).collect::<Vec<_>>());
            let id: Vec<i64> = g.dataset("id").unwrap().read_raw().unwrap();
            assert_eq!(FieldValues::I64(id), want.fields[0].values);
            let v: Vec<f64> = g.dataset("velocity").unwrap().read_raw().unwrap();
            assert_eq!(
                FieldValues::F64 {
                    components: 3,
                    data: v
                },
                want.fields[1].values
            );
            // the generic reader gives the frame back, fields in name order
            let mut back = read_frame(&path, Some(k)).unwrap();
            back.fields.sort_by(|a, b| a.name.cmp(&b.name));
            let mut want = want;
            want.fields.sort_by(|a, b| a.name.cmp(&b.name));
            assert_eq!(back, want);
        }
        assert_eq!(read_frame(&path, None).unwrap().time, 0.5);
        assert!(read_frame(&path, Some(7)).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn restart_states_round_trip_exactly() {
        let dir = std::env::temp_dir().join(format!("sph-h5-state-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("particles.h5");
        let state = |t: f64| SavedState {
            dimension: 2,
            time: t,
            step: 40,
            dt: 1.0 / 7.0,
            case: r#"{"title": "tank ü"}"#.into(),
            columns: vec![
                Column {
                    name: "x".into(),
                    data: ColumnData::F64 {
                        components: 2,
                        data: (0..200).map(|k| (k as f64 * t).cos()).collect(),
                    },
                },
                Column {
                    name: "rho".into(),
                    data: ColumnData::F64 {
                        components: 1,
                        data: (0..100).map(|k| k as f64 / 3.0).collect(),
                    },
                },
                Column {
                    name: "id".into(),
                    data: ColumnData::U64((0..100).collect()),
                },
                Column {
                    name: "neighbours".into(),
                    data: ColumnData::U32((0..100).collect()),
                },
                Column {
                    name: "active".into(),
                    data: ColumnData::U8(vec![1; 100]),
                },
                Column {
                    name: "next_order".into(),
                    data: ColumnData::U32(vec![]),
                },
            ],
        };
        let frame = |t: f64| Frame {
            time: t,
            step: 1,
            points: vec![[0.0; 3]; 100],
            fields: vec![],
        };
        let mut w = H5PartWriter::create(&path).unwrap();
        assert!(w.write_state(&state(0.0)).is_err(), "a state needs a step");
        w.set_case(r#"{"title": "tank ü"}"#).unwrap();
        w.write(&frame(0.0)).unwrap();
        w.write_state(&state(0.0)).unwrap();
        w.write(&frame(0.5)).unwrap();
        w.write(&frame(1.0)).unwrap();
        w.write_state(&state(1.0)).unwrap();
        w.finish().unwrap();
        assert_eq!(restart_steps(&path).unwrap(), vec![(0, 0.0), (2, 1.0)]);
        let sorted = |mut s: SavedState| {
            s.columns.sort_by(|a, b| a.name.cmp(&b.name));
            s
        };
        assert_eq!(sorted(read_state(&path, None).unwrap()), sorted(state(1.0)));
        assert_eq!(
            sorted(read_state(&path, Some(0)).unwrap()),
            sorted(state(0.0))
        );
        let e = read_state(&path, Some(1)).unwrap_err().to_string();
        assert!(
            e.contains("no restart state at Step#1") && e.contains("Step#2"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
