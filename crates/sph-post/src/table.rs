//! A numeric CSV table whose first column is the time: `rigid_walls.csv` and `particles_history.csv`. Kept
//! in memory, rewritten atomically with every output (the file on disk is always complete), and read back
//! by a restart that continues the series.

use std::io::Write;
use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::{PostError, Result};

/// Rows of numbers under named columns; the columns named in `integers` are written without exponent, and
/// a value that is not a number (a probe no particle reaches) as an empty cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The header's names, `time` first.
    pub columns: Vec<String>,
    /// Which columns hold integers (steps, ids).
    pub integers: Vec<bool>,
    /// The rows, in time order.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// An empty table of `columns`, of which those in `integers` hold integers.
    pub fn new(columns: &[&str], integers: &[&str]) -> Self {
        Self {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            integers: columns.iter().map(|c| integers.contains(c)).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (one value per column).
    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Keeps the rows at or before time `t` (to round-off of the output times); whether any went.
    pub fn keep_until(&mut self, t: f64) -> bool {
        let before = self.rows.len();
        let limit = t + 1e-12 * t.abs().max(f64::MIN_POSITIVE);
        self.rows.retain(|r| r[0] <= limit);
        self.rows.len() < before
    }

    /// Writes the table to `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, |w| {
            writeln!(w, "{}", self.columns.join(","))?;
            for row in &self.rows {
                for (k, v) in row.iter().enumerate() {
                    if k > 0 {
                        w.write_all(b",")?;
                    }
                    if v.is_nan() {
                        // (empty: no value)
                    } else if self.integers[k] {
                        write!(w, "{}", *v as i64)?;
                    } else {
                        write!(w, "{v:e}")?;
                    }
                }
                w.write_all(b"\n")?;
            }
            Ok(())
        })
    }

    /// Reads `path` into a table of the same columns as `self` (the header must be the same).
    pub fn read_like(&self, path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
        let bad = |line: usize, message: String| PostError::Format {
            path: path.to_path_buf(),
            message: format!("line {line}: {message}"),
        };
        let mut lines = text.lines();
        let header = self.columns.join(",");
        if lines.next().map(str::trim) != Some(header.as_str()) {
            return Err(bad(1, format!("expected the header {header}")));
        }
        let mut out = Self {
            rows: Vec::new(),
            ..self.clone()
        };
        for (k, line) in lines.enumerate() {
            let row = line
                .split(',')
                .map(|cell| {
                    if cell.trim().is_empty() {
                        return Ok(f64::NAN);
                    }
                    cell.trim()
                        .parse::<f64>()
                        .map_err(|_| bad(k + 2, format!("'{cell}' is not a number")))
                })
                .collect::<Result<Vec<f64>>>()?;
            if row.len() != self.columns.len() {
                return Err(bad(
                    k + 2,
                    format!("{} values, expected {}", row.len(), self.columns.len()),
                ));
            }
            out.rows.push(row);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_reads_back_what_was_written_and_keeps_its_past() {
        let dir = std::env::temp_dir().join(format!("sph-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let mut t = Table::new(&["time", "step", "value"], &["step"]);
        for k in 0..4 {
            t.push(vec![0.1 * k as f64, (k * 7) as f64, 1.0 / 3.0 - k as f64]);
        }
        t.push(vec![0.35, 30.0, f64::NAN]);
        t.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("time,step,value\n0e0,0,3.333"), "{text}");
        assert!(text.ends_with("\n3.5e-1,30,\n"), "{text}");
        let mut back = t.read_like(&path).unwrap();
        // (NaN is not equal to itself: compare the missing cell apart)
        assert!(back.rows[4][2].is_nan());
        back.rows[4][2] = 0.0;
        t.rows[4][2] = 0.0;
        assert_eq!(back, t);
        assert!(back.keep_until(0.3));
        assert!(back.keep_until(0.2));
        assert_eq!(back.rows.len(), 3);
        assert!(!back.keep_until(0.2));
        std::fs::write(&path, "time,step,value\n1,2\n").unwrap();
        let e = t.read_like(&path).unwrap_err().to_string();
        assert!(
            e.contains("line 2") && e.contains("2 values, expected 3"),
            "{e}"
        );
        std::fs::write(&path, "time,value\n").unwrap();
        let e = t.read_like(&path).unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("time,step,value"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
