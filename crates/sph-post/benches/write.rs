//! Writing 10⁶ particles with every field: `.vtu` (zlib level 1 and raw) and, with the `hdf5` feature, H5Part.
//! `cargo bench -p sph-post` (add `--features hdf5` for the HDF5 line). Prints seconds per write.

use std::time::Instant;

use sph_post::{write_vtu, Encoding, Field, FieldValues, Frame};

fn frame(n: usize) -> Frame {
    let f = |name: &str, components: usize, seed: f64| Field {
        name: name.into(),
        values: FieldValues::F64 {
            components,
            data: (0..n * components)
                .map(|k| (k as f64 * seed).sin() * 1e3 + 1e3)
                .collect(),
        },
    };
    let side = (n as f64).cbrt().ceil() as usize;
    Frame {
        time: 1.0,
        step: 10,
        points: (0..n)
            .map(|i| {
                [
                    (i % side) as f64 * 0.01,
                    ((i / side) % side) as f64 * 0.01,
                    (i / side / side) as f64 * 0.01,
                ]
            })
            .collect(),
        fields: vec![
            Field {
                name: "id".into(),
                values: FieldValues::I64((0..n as i64).collect()),
            },
            Field {
                name: "part".into(),
                values: FieldValues::I32(vec![1; n]),
            },
            f("mass", 1, 0.1),
            f("density", 1, 0.2),
            f("pressure", 1, 0.3),
            f("velocity", 3, 0.4),
            f("smoothing_length", 1, 0.5),
            f("internal_energy", 1, 0.6),
            f("stress", 6, 0.7),
            Field {
                name: "neighbours".into(),
                values: FieldValues::I32(vec![57; n]),
            },
            Field {
                name: "active".into(),
                values: FieldValues::U8(vec![1; n]),
            },
        ],
    }
}

/// Columns shaped like a 3-D solver state (29 floats and 3 integers per particle).
#[cfg(feature = "hdf5")]
fn fake_state(n: usize) -> Vec<sph_core::state::Column> {
    use sph_core::state::{Column, ColumnData};
    let f = |name: &str, components: usize, seed: f64| Column {
        name: name.into(),
        data: ColumnData::F64 {
            components,
            data: (0..n * components)
                .map(|k| (k as f64 * seed).sin() * 1e3 + 1e3)
                .collect(),
        },
    };
    vec![
        Column {
            name: "id".into(),
            data: ColumnData::U64((0..n as u64).collect()),
        },
        Column {
            name: "part".into(),
            data: ColumnData::U64(vec![0; n]),
        },
        f("x", 3, 0.11),
        f("v", 3, 0.12),
        f("mass", 1, 0.13),
        f("rho", 1, 0.14),
        f("e", 1, 0.15),
        f("h", 1, 0.16),
        f("h0", 1, 0.17),
        f("p", 1, 0.18),
        f("c", 1, 0.19),
        f("s", 9, 0.21),
        Column {
            name: "active".into(),
            data: ColumnData::U8(vec![1; n]),
        },
        Column {
            name: "neighbours".into(),
            data: ColumnData::U32(vec![57; n]),
        },
        f("rate_a", 3, 0.22),
        f("rate_rho", 1, 0.23),
        f("rate_e", 1, 0.24),
        f("rate_div_v", 1, 0.25),
        f("rate_mu_max", 1, 0.26),
        Column {
            name: "next_order".into(),
            data: ColumnData::U32((0..n as u32).collect()),
        },
    ]
}

fn main() {
    let n = 1_000_000;
    let fr = frame(n);
    let dir = std::env::temp_dir().join(format!("sph-bench-write-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).is_err() {
        eprintln!("cannot create {}", dir.display());
        return;
    }
    for (name, enc) in [
        ("vtu zlib-1", Encoding::Zlib(1)),
        ("vtu raw", Encoding::Raw),
    ] {
        let path = dir.join("bench.vtu");
        let t = Instant::now();
        if let Err(e) = write_vtu(&path, &fr, enc) {
            eprintln!("{name}: {e}");
            continue;
        }
        let s = t.elapsed().as_secs_f64();
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        println!(
            "{name}: {n} particles, 11 fields, {s:.3} s, {:.1} MB",
            size as f64 / 1e6
        );
    }
    #[cfg(feature = "hdf5")]
    {
        let path = dir.join("bench.h5");
        for (name, deflate) in [("deflate-1", Some(1)), ("uncompressed", None)] {
            let t = Instant::now();
            let r =
                sph_post::h5part::H5PartWriter::create_with(&path, deflate).and_then(|mut w| {
                    w.write(&fr)?;
                    w.finish()
                });
            match r {
                Ok(()) => println!(
                    "h5part {name}: {n} particles, 11 fields, {:.3} s, {:.1} MB",
                    t.elapsed().as_secs_f64(),
                    std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6
                ),
                Err(e) => eprintln!("h5part {name}: {e}"),
            }
        }
        // the same with the restart state of a 3-D solver beside each frame
        let state = sph_post::state_file::SavedState {
            dimension: 3,
            time: 1.0,
            step: 10,
            dt: 1e-6,
            case: "{}".into(),
            columns: fake_state(n),
        };
        let t = Instant::now();
        let r = sph_post::h5part::H5PartWriter::create(&path).and_then(|mut w| {
            w.write(&fr)?;
            w.write_state(&state)?;
            w.finish()
        });
        match r {
            Ok(()) => println!(
                "h5part with restart state: {n} particles, {:.3} s, {:.1} MB",
                t.elapsed().as_secs_f64(),
                std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6
            ),
            Err(e) => eprintln!("h5part with state: {e}"),
        }
        let t = Instant::now();
        let r = sph_post::state_file::write_state(&dir.join("bench.sphstate"), &state);
        match r {
            Ok(()) => println!(
                "sphstate: {n} particles, {:.3} s",
                t.elapsed().as_secs_f64()
            ),
            Err(e) => eprintln!("sphstate: {e}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
