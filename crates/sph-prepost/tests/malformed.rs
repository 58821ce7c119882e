//! Keyword-file traps written by hand, malformed inputs that must be errors naming file and line, and seeded
//! mutations of the real reference files that must never panic.

use std::path::{Path, PathBuf};

use sph_prepost::case::{build_model, checked_case, load_case};
use sph_prepost::keyword::{deck_to_case, read_deck, read_sph_particles};
use sph_prepost::mesh::{hex_to_particles, read_mesh};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-malformed-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// A unit cube as one hexahedron, written with every trap the reference inputs show.
const TRAPS: &str = r#"$# a deck with traps
*keyword
*TITLE
traps
*ELEMENT_SOLID (ten nodes format)
$#   eid     pid
      10       3
$ a comment inside the block
     101     102     103     104     105     106     107     108       0       0
*ELEMENT_SOLID
      11,3,105,106,107,108,109,110,111,112
*NODE
     101             0.0             0.0             0.0
     102           1.0+0             0.0             0.0
$#   nid               x               y               z
     103    1.000000e+001.000000e+00             0.0
     104             0.0          1.0D+0             0.0
     105             0.0             0.0           1.0+0
     106,1.0,0.0,1.0
*NODE +
                 107                 1.0                 1.0                 1.0
                 108                 0.0                 1.0                 1.0
*include_path
sub
*INCLUDE
more_nodes.k
*ELEMENT_SPH
     201       9  -1.000000e-03     203
*END
"#;

const MORE_NODES: &str = r#"*NODE
     109             0.0             0.0           2.0-0
     110             1.0             0.0            2e+0
     111             1.0             1.0             2.0
     112             0.0             1.0             2.0
     201             5.0             5.0             5.0
     202             5.1             5.0             5.0
     203             5.2             5.0             5.0"#;

#[test]
fn every_trap_is_read() {
    let d = dir("traps");
    std::fs::create_dir_all(d.join("sub")).expect("sub");
    std::fs::write(d.join("deck.k"), TRAPS).expect("write");
    std::fs::write(d.join("sub/more_nodes.k"), MORE_NODES).expect("write");
    let mesh = read_mesh(&d.join("deck.k")).expect("reads");
    assert_eq!(mesh.elements.len(), 2);
    assert_eq!(mesh.elements[0].id, 10);
    assert_eq!(mesh.elements[0].part, 3);
    let set = hex_to_particles(&mesh, 2, |_| 2.0, 1, |_| true).expect("converts");
    assert_eq!(set.len(), 16);
    assert!(
        (set.total_volume() - 2.0).abs() < 1e-12,
        "volume {}",
        set.total_volume()
    );
    assert!((set.total_mass() - 4.0).abs() < 1e-12);
    // *ELEMENT_SPH with a negative mass (a volume) and NEND, after the include
    let raw = read_sph_particles(&read_deck(&d.join("deck.k")).expect("deck")).expect("particles");
    assert_eq!(raw.ids, vec![201, 202, 203]);
    let set = raw.into_set(|_| Some(1000.0)).expect("masses");
    assert!(
        set.mass.iter().all(|&m| (m - 1.0).abs() < 1e-12),
        "{:?}",
        set.mass
    );
    std::fs::remove_dir_all(&d).ok();
}

fn expect_error(d: &Path, name: &str, text: &str, line: usize, needle: &str) {
    let p = d.join(name);
    std::fs::write(&p, text).expect("write");
    let err = match read_mesh(&p) {
        Ok(m) => match hex_to_particles(&m, 1, |_| 1.0, 1, |_| true) {
            Ok(_) => panic!("{name}: accepted"),
            Err(e) => e,
        },
        Err(e) => e,
    };
    let msg = err.to_string();
    assert!(
        msg.contains(&format!("{name}:{line}")),
        "{name}: `{msg}` does not name line {line}"
    );
    assert!(msg.contains(needle), "{name}: `{msg}` lacks `{needle}`");
}

#[test]
fn malformed_decks_name_file_and_line() {
    let d = dir("bad");
    let nodes = "*NODE\n       1 0.0 0.0 0.0\n";
    let _ = nodes;
    let cube = r#"*NODE
       1             0.0             0.0             0.0
       2             1.0             0.0             0.0
       3             1.0             1.0             0.0
       4             0.0             1.0             0.0
       5             0.0             0.0             1.0
       6             1.0             0.0             1.0
       7             1.0             1.0             1.0
       8             0.0             1.0             1.0
"#;
    expect_error(&d, "letter.k", &format!("{cube}*ELEMENT_SOLID\n       1       1       1       2       3       4       5       6       7       x\n"), 11, "N8");
    expect_error(&d, "missing_node.k", &format!("{cube}*ELEMENT_SOLID\n       1       1       1       2       3       4       5       6       7      99\n"), 11, "node 99");
    expect_error(
        &d,
        "short.k",
        &format!("{cube}*ELEMENT_SOLID\n       1       1\n"),
        11,
        "node card is missing",
    );
    expect_error(
        &d,
        "include.k",
        "*KEYWORD\n*INCLUDE\nnowhere.k\n",
        3,
        "nowhere.k",
    );
    expect_error(
        &d,
        "nan.k",
        &cube.replace("       7             1.0", "       7             nan"),
        8,
        "not a finite number",
    );
    expect_error(
        &d,
        "dup.k",
        &cube.replace("       8 ", "       7 "),
        9,
        "node 7 is defined twice",
    );
    expect_error(
        &d,
        "inverted.k",
        &format!("{cube}*ELEMENT_SOLID\n       4       2       5       6       7       8       1       2       3       4\n"),
        11,
        "element 4 of part 2",
    );
    std::fs::remove_dir_all(&d).ok();
}

fn lcg(s: &mut u64) -> u64 {
    *s = s
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    *s >> 33
}

fn mutate(bytes: &[u8], seed: u64) -> Vec<u8> {
    let mut s = seed;
    let mut b = bytes.to_vec();
    for _ in 0..1 + lcg(&mut s) % 4 {
        if b.is_empty() {
            break;
        }
        let at = (lcg(&mut s) as usize) % b.len();
        match lcg(&mut s) % 6 {
            0 => b[at] ^= 1 << (lcg(&mut s) % 8),
            1 => b.truncate(at),
            2 => {
                let junk: &[u8] = [
                    &b"1e400"[..],
                    b"NaN",
                    b"-",
                    b"4000000000",
                    b"\n*NODE\n",
                    b",",
                ][(lcg(&mut s) % 6) as usize];
                b.splice(at..at, junk.iter().copied());
            }
            3 if lcg(&mut s).is_multiple_of(2) => {
                // swap two 10-column fields of a line
                let start = b[..at]
                    .iter()
                    .rposition(|&c| c == b'\n')
                    .map_or(0, |k| k + 1);
                let end = b[at..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map_or(b.len(), |k| at + k);
                if end - start >= 20 {
                    let k = start + 10 * ((lcg(&mut s) as usize) % ((end - start) / 10 - 1));
                    let (a, c) = b[k..k + 20].split_at_mut(10);
                    a.swap_with_slice(c);
                }
            }
            3 => {
                // drop a line
                let end = b[at..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map(|k| at + k + 1)
                    .unwrap_or(b.len());
                b.drain(at..end);
            }
            4 => {
                // duplicate a line
                let end = b[at..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map(|k| at + k + 1)
                    .unwrap_or(b.len());
                let line: Vec<u8> = b[at..end].to_vec();
                b.splice(at..at, line);
            }
            _ => b[at] = b"0123456789 -+.eE*$"[(lcg(&mut s) % 18) as usize],
        }
    }
    b
}

/// Seeds of the mutation test: `SPH_FUZZ_SEED` shifts them and `SPH_FUZZ_SCALE` (default 2: 3,020 inputs)
/// multiplies their number (`cargo xtask fuzz --minutes N` runs rounds of 10 with new seeds).
fn fuzz_seeds(n: u64) -> std::ops::Range<u64> {
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    let first = env("SPH_FUZZ_SEED").unwrap_or(0);
    first..first + n * env("SPH_FUZZ_SCALE").unwrap_or(2)
}

#[test]
fn mutated_reference_files_never_panic() {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/inputs");
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    assert!(base.is_dir(), "{} is missing", base.display());
    let d = dir("fuzz");
    let mut cases = 0;
    let mut errors = 0;
    for (name, n) in [
        ("taylor_bar_mesh.k", 150),
        ("hexbeam.vtk", 150),
        ("06_unstructured.vtk", 150),
        ("cavity.vtk", 100),
        ("Hexahedron.vtu", 150),
        ("isph.k", 100),
        ("bird.k", 60),
        ("taylor_bar_deck.k", 150),
        ("dam_break_2d.json", 150),
        ("taylor_bar_copper.json", 150),
        ("oscillating_plate.json", 100),
        ("sod_shock_tube.json", 100),
    ] {
        let from = if name.contains("deck") || name.ends_with(".json") {
            &examples
        } else {
            &base
        };
        let bytes = std::fs::read(from.join(name)).expect("read");
        let ext = Path::new(name)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("k");
        for seed in fuzz_seeds(n) {
            let p = d.join(format!("m{seed}.{ext}"));
            std::fs::write(&p, mutate(&bytes, seed * 7919 + name.len() as u64)).expect("write");
            let r = std::panic::catch_unwind(|| check(&p, ext));
            match r {
                Ok(Ok(())) => {}
                Ok(Err(e)) => {
                    errors += 1;
                    assert!(
                        e.to_string().contains(&format!("m{seed}.{ext}")),
                        "error without the file: {e}"
                    );
                }
                Err(_) => {
                    let kept = keep_failure(&p, ext, &format!("{name}-{seed}"));
                    panic!("{name} mutation {seed} panicked; minimised input kept as {kept}");
                }
            }
            cases += 1;
        }
    }
    println!("{cases} mutated files, {errors} rejected with an error, none panicked");
    std::fs::remove_dir_all(&d).ok();
}

/// Every reader an input of this kind goes through; `Err` is the right answer to a bad input, a panic
/// never is.
fn check(p: &Path, ext: &str) -> Result<(), sph_prepost::PrepostError> {
    if ext == "json" {
        // the case loader: parse and check (the particles are not generated: a mutated spacing may ask
        // for more particles than memory holds)
        load_case(p)?;
        return Ok(());
    }
    if ext == "k" {
        // the deck as a case, down to the model (its particles are bounded by its nodes)
        let deck = read_deck(p)?;
        read_sph_particles(&deck)?;
        if let Ok(dc) = deck_to_case(p, None) {
            if let Ok(loaded) = checked_case(dc.case, p) {
                match loaded.case.control.dimension() {
                    1 => build_model::<1>(&loaded).map(|_| ())?,
                    2 => build_model::<2>(&loaded).map(|_| ())?,
                    _ => build_model::<3>(&loaded).map(|_| ())?,
                }
            }
        }
    }
    let mesh = read_mesh(p)?;
    hex_to_particles(&mesh, 1, |_| 1.0, 1, |_| true)?;
    Ok(())
}

fn panics(p: &Path, ext: &str) -> bool {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let r = std::panic::catch_unwind(|| check(p, ext)).is_err();
    std::panic::set_hook(hook);
    r
}

/// Drops lines from a panicking input while it still panics, and keeps the result in
/// `target/fuzz-failures/` (to be added to `tests/regressions/`).
fn keep_failure(p: &Path, ext: &str, name: &str) -> String {
    let text = std::fs::read(p).unwrap_or_default();
    let mut lines: Vec<Vec<u8>> = text.split(|&c| c == b'\n').map(|l| l.to_vec()).collect();
    let mut k = 0;
    while k < lines.len() && lines.len() > 1 {
        let mut trial = lines.clone();
        trial.remove(k);
        if std::fs::write(p, trial.join(&b'\n')).is_ok() && panics(p, ext) {
            lines = trial;
        } else {
            k += 1;
        }
    }
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fuzz-failures");
    let _ = std::fs::create_dir_all(&out);
    let kept = out.join(format!("{name}.{ext}"));
    let _ = std::fs::write(&kept, lines.join(&b'\n'));
    kept.display().to_string()
}

#[test]
fn regression_inputs_never_panic() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/regressions");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    let mut n = 0;
    for e in entries.flatten() {
        let p = e.path();
        let ext = p
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_string();
        if ext.is_empty() || ext == "md" {
            continue;
        }
        assert!(
            std::panic::catch_unwind(|| check(&p, &ext)).is_ok(),
            "{} panics again",
            p.display()
        );
        n += 1;
    }
    println!("{n} regression inputs, none panicked");
}
