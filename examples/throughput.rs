//! One benchmark case per process, for `cargo xtask bench`:
//! `cargo run --release --example throughput -- CASE PARTICLES STEPS` prints one JSON line (particle-steps
//! per second, pair interactions per second, peak resident bytes per particle, seconds per phase).
//! Cases: fluid3d, dambreak2d, taylor3d_iform0, taylor3d_iform1, taylor3d_jc (see benches/common/mod.rs).
//! The process counts its heap allocations (`stats_alloc` as the global allocator), so the JSON line also says how
//! many allocations the timed steps made. With a fourth argument `--digest` it prints only the digest of the
//! state after the timed steps (`cargo xtask fingerprint`).

#[path = "../benches/common/mod.rs"]
mod common;
#[path = "../benches/common/counting.rs"]
mod counting;

use counting::allocations;

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let (Some(case), Some(n), Some(steps)) = (
        args.get(1),
        args.get(2).and_then(|v| v.parse::<usize>().ok()),
        args.get(3).and_then(|v| v.parse::<usize>().ok()),
    ) else {
        eprintln!("usage: throughput CASE PARTICLES STEPS");
        return std::process::ExitCode::from(2);
    };
    match common::measure(case, n, steps, &allocations) {
        Ok(m) if args.get(4).is_some_and(|a| a == "--digest") => {
            println!("{case} {n} {steps}: {:016x}", m.digest);
            std::process::ExitCode::SUCCESS
        }
        Ok(m) => {
            println!("{}", m.json(rayon::current_num_threads()));
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{case}: {e}");
            std::process::ExitCode::from(1)
        }
    }
}
