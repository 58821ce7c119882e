//! A step gives the same bits on one thread or several, whether it splits its passes among the threads or
//! (a small model, below `PARALLEL_PAIRS`) runs them on the calling thread alone: the shipped dam break
//! (a 2-D fluid with a rigid-wall tank) and the copper Taylor bar (a 3-D Johnson–Cook solid with symmetry
//! planes and a rigid wall), and the steel bar meshed by LS-PrePost (a 3-D `*MAT_PLASTIC_KINEMATIC` solid
//! with kinematic hardening).

use sph::core::Simulation;
use sph::prepost::case::{build_model, load_case};

fn example(name: &str) -> sph::prepost::case::LoadedCase {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    load_case(&path).expect("example loads")
}

/// Every particle field after `steps` steps (Debug prints each f64 so that it reads back to the same bits).
fn run<const D: usize>(name: &str, steps: usize, threads: usize, parallel_pairs: usize) -> String {
    let loaded = example(name);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let built = build_model::<D>(&loaded).expect("model");
        let mut sim = Simulation::<D>::new(built.model).expect("simulation");
        sim.set_parallel_pairs(parallel_pairs);
        for _ in 0..steps {
            sim.step().expect("step");
        }
        assert!(sim.pairs() > 0);
        format!("{} {:?}", sim.time(), sim.particles())
    })
}

fn same_bits<const D: usize>(name: &str, steps: usize) {
    let one = run::<D>(name, steps, 1, 0);
    let split = run::<D>(name, steps, 3, 0);
    let small = run::<D>(name, steps, 3, usize::MAX);
    assert!(one == split, "{name}: 1 thread and 3 splitting differ");
    assert!(one == small, "{name}: 3 threads not splitting differ");
}

#[test]
fn split_or_serial_steps_give_the_same_bits() {
    same_bits::<2>("dam_break_2d.json", 40);
    same_bits::<3>("taylor_bar_copper.json", 15);
    // *MAT_PLASTIC_KINEMATIC with kinematic hardening (a back stress), 768 particles from a mesh
    same_bits::<3>("taylor_bar_mesh.json", 15);
}
