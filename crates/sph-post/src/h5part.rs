//! HDF5 output in the H5Part layout (feature `hdf5`): one file per run, a group `/Step#N` per output time
//! with the attribute `TimeValue`, datasets `x`, `y`, `z`, `id` and one dataset per field (vectors and
//! tensors as N × components), chunked and deflate-compressed. h5py and ParaView's H5Part reader open it.
//! The file is written under a temporary name and renamed when the run closes it, so an interrupted run
//! never leaves a truncated `particles.h5`.

use std::path::{Path, PathBuf};

use crate::atomic::temp_name;
use crate::error::{PostError, Result};
use crate::frame::{FieldValues, Frame};

/// An open H5Part file.
pub struct H5PartWriter {
    file: Option<hdf5::File>,
    tmp: PathBuf,
    path: PathBuf,
    steps: usize,
}

fn h5err(path: &Path, e: hdf5::Error) -> PostError {
    PostError::Format {
        path: path.to_path_buf(),
        message: format!("HDF5: {e}"),
    }
}

impl H5PartWriter {
    /// Starts a new file at `path` (written as a temporary file until [`H5PartWriter::finish`]).
    pub fn create(path: &Path) -> Result<Self> {
        let tmp = temp_name(path);
        let file = hdf5::File::create(&tmp).map_err(|e| h5err(path, e))?;
        Ok(Self {
            file: Some(file),
            tmp,
            path: path.to_path_buf(),
            steps: 0,
        })
    }

    /// Appends one output time as `/Step#N`.
    pub fn write(&mut self, frame: &Frame) -> Result<()> {
        let path = self.path.clone();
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
        let n = frame.points.len();
        for (a, name) in ["x", "y", "z"].iter().enumerate() {
            let v: Vec<f64> = frame.points.iter().map(|p| p[a]).collect();
            dataset_1d(&g, name, &v).map_err(|e| h5err(&path, e))?;
        }
        for f in &frame.fields {
            let r = match &f.values {
                FieldValues::I64(v) => dataset_1d(&g, &f.name, v),
                FieldValues::I32(v) => dataset_1d(&g, &f.name, v),
                FieldValues::U8(v) => dataset_1d(&g, &f.name, v),
                FieldValues::F64 {
                    components: 1,
                    data,
                } => dataset_1d(&g, &f.name, data),
                FieldValues::F64 { components, data } => {
                    let arr = ndarray_2d(data, n, *components);
                    let mut b = g.new_dataset_builder();
                    if n > 0 {
                        b = b.chunk((n.min(1 << 16), *components)).shuffle().deflate(1);
                    }
                    b.with_data(&arr).create(f.name.as_str()).map(|_| ())
                }
            };
            r.map_err(|e| h5err(&path, e))?;
        }
        file.flush().map_err(|e| h5err(&path, e))?;
        self.steps += 1;
        Ok(())
    }

    /// Closes the file and moves it to its final name.
    pub fn finish(mut self) -> Result<()> {
        if let Some(f) = self.file.take() {
            f.close().map_err(|e| h5err(&self.path, e))?;
        }
        std::fs::rename(&self.tmp, &self.path).map_err(|e| PostError::io(&self.path, e))
    }
}

fn ndarray_2d(data: &[f64], n: usize, c: usize) -> ndarray::Array2<f64> {
    ndarray::Array2::from_shape_fn((n, c), |(i, k)| data[i * c + k])
}

fn dataset_1d<T: hdf5::H5Type>(g: &hdf5::Group, name: &str, v: &[T]) -> hdf5::Result<()> {
    let mut b = g.new_dataset_builder();
    if !v.is_empty() {
        b = b.chunk(v.len().min(1 << 16)).shuffle().deflate(1);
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
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
