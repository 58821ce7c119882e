//! After its first steps a time step allocates nothing (BENCH.md's allocations per step): the benchmark
//! cases stepped under a counting global allocator. This binary runs without the test harness, so that
//! nothing else allocates while the steps are counted.

// (this binary reads only some of what a case measures)
#[allow(dead_code)]
#[path = "../benches/common/mod.rs"]
mod common;
#[path = "../benches/common/counting.rs"]
mod counting;

use counting::allocations;

fn main() {
    // one thread: rayon's own queues may allocate now and then when work is split among threads (the
    // benchmark's 2-thread lines count that too), and the counts here are the solver's
    if let Err(e) = sph::join_thread_pool(Some(1)) {
        panic!("thread pool: {e}");
    }
    // (case, particles, timed steps): the solids rebuild their lists, and sort their particles by cell, in
    // the timed steps; the fluids start at rest and stay within their lists' skin
    let cases = [
        ("taylor3d_jc", 2000, 30, true),
        ("taylor3d_iform1", 2000, 30, true),
        ("taylor3d_iform0+rebuild", 2000, 10, true),
        ("dambreak2d", 3000, 40, false),
        ("fluid3d", 2000, 20, false),
    ];
    for (case, n, steps, rebuilds) in cases {
        let m = match common::measure(case, n, steps, &allocations) {
            Ok(m) => m,
            Err(e) => panic!("{case}: {e}"),
        };
        println!(
            "{case}: {} particles, {steps} steps, {} list builds, {} allocations",
            m.particles, m.builds, m.allocations
        );
        if rebuilds {
            assert!(
                m.builds > 0,
                "{case}: the timed steps must rebuild the lists"
            );
        }
        assert_eq!(m.allocations, 0, "{case}: the time steps allocated");
    }
}
