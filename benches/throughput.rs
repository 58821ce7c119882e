//! `cargo bench`: particle-steps per second of the BENCH.md cases at 10⁴ particles, on the threads rayon
//! is given (`RAYON_NUM_THREADS=1 cargo bench` for one). `cargo xtask bench` runs every size and writes
//! BENCH.md.

mod common;

fn main() {
    // `cargo bench` passes `--bench`; a name filter may follow
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let threads = rayon::current_num_threads();
    for &case in common::CASES {
        if filter.as_deref().is_some_and(|f| !case.contains(f)) {
            continue;
        }
        match common::measure(case, 10_000, 20, &|| 0) {
            Ok(m) => {
                println!(
                    "{case:>16}: {:>6} particles, {threads} thread(s): {:.3e} particle-steps/s",
                    m.particles,
                    m.rate()
                );
                println!("{:>16}  {}", "", m.json(threads));
            }
            Err(e) => {
                eprintln!("{case}: {e}");
                std::process::exit(1);
            }
        }
    }
}
