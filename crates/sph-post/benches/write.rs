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
        let t = Instant::now();
        let r = sph_post::h5part::H5PartWriter::create(&path).and_then(|mut w| {
            w.write(&fr)?;
            w.finish()
        });
        match r {
            Ok(()) => println!(
                "h5part: {n} particles, 11 fields, {:.3} s",
                t.elapsed().as_secs_f64()
            ),
            Err(e) => eprintln!("h5part: {e}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
