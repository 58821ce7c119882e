//! Two elastic rings colliding head-on (Gray, Monaghan & Swift 2001; the set-up PySPH ships): inner radius
//! 3 cm, outer 4 cm, ν = 0.3975, each at 0.059 c₀ toward the other, 2-D plane strain, each ring a square
//! lattice cut to the annulus (the case file's `sphere` geometry). On contact the rings flatten against each
//! other and bend, which puts their surfaces alternately in hoop tension: the test of a remedy for the
//! tensile instability in bending. The shipped example is run through the first rebound.
//!
//! What "whole" means here, measured on the particles (spacing d) every 10 steps: no clumping, the closest
//! pair stays at least d/2 apart (the instability pairs particles up); no crack, no more than two
//! neighbouring particles that were inside a ring at the start (8 neighbours within 1.5 d) are left with
//! fewer than 5 at once. A lone one next to the staircase of the cut surface may be; a crack is a line of
//! them. Measured (`cargo test --release --test colliding_rings -- --nocapture`; the choices side by side
//! are in `validation/tensile_instability.md`): with the example's ε = 0.5 the closest pair is 0.56 d, the
//! longest line of torn particles 2 (8 with ε = 0.3: a crack at the inner surface next to the contact),
//! the rings leave each other at 0.78 of their impact speed and the energy stays within 7e-6; without
//! the artificial stress they clump within 2 ms (closest pair 2e-4 d).

use sph::core::Simulation;
use sph::prepost::case::{build_model, load_case, LoadedCase};

const SPACING: f64 = 0.001;
const V0: f64 = 7.5234;

fn example() -> LoadedCase {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/colliding_rings.json");
    load_case(&path).expect("example loads")
}

/// Per particle: neighbours within 1.5 d and the distance to the nearest, over a cell grid of side 1.5 d.
fn neighbourhoods(x: &[[f64; 2]]) -> Vec<(usize, f64)> {
    let reach = 1.5 * SPACING;
    let key = |p: &[f64; 2]| ((p[0] / reach).floor() as i64, (p[1] / reach).floor() as i64);
    let mut cells: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, p) in x.iter().enumerate() {
        cells.entry(key(p)).or_default().push(i);
    }
    x.iter()
        .enumerate()
        .map(|(i, p)| {
            let (cx, cy) = key(p);
            let (mut count, mut nearest) = (0, f64::INFINITY);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for &j in cells.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                        if j != i {
                            let r = (x[j][0] - p[0]).hypot(x[j][1] - p[1]);
                            count += usize::from(r <= reach);
                            nearest = nearest.min(r);
                        }
                    }
                }
            }
            (count, nearest)
        })
        .collect()
}

/// The most particles of `torn` joined by steps of at most 1.5 d: the length of the longest crack.
fn largest_cluster(x: &[[f64; 2]], torn: &[usize]) -> usize {
    let mut seen = vec![false; torn.len()];
    let mut largest = 0;
    for start in 0..torn.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let (mut stack, mut size) = (vec![start], 0);
        while let Some(a) = stack.pop() {
            size += 1;
            let i = torn[a];
            for (b, &j) in torn.iter().enumerate() {
                if !seen[b] && (x[j][0] - x[i][0]).hypot(x[j][1] - x[i][1]) <= 1.5 * SPACING {
                    seen[b] = true;
                    stack.push(b);
                }
            }
        }
        largest = largest.max(size);
    }
    largest
}

/// What a run of the rings gives.
#[derive(Debug)]
struct Rings {
    /// The closest pair over the run, in spacings.
    closest: f64,
    /// The largest fraction of the interior particles left with fewer than 5 neighbours.
    torn: f64,
    /// The largest group of torn interior particles, each within 1.5 d of another: a crack's length.
    cracked: usize,
    /// Each ring's mean x-velocity at the end, over v0 (left, right).
    rebound: (f64, f64),
    /// The largest relative change of the total energy.
    drift: f64,
    /// The largest |Σ m vₓ| over m v₀ summed over the particles.
    momentum: f64,
    /// The smallest distance between the rings at the end, in spacings.
    apart: f64,
}

/// Runs the example with artificial stress ε to `t_end`, measuring every 10 steps.
fn run_rings(epsilon: f64, t_end: f64) -> Rings {
    let mut loaded = example();
    for part in loaded.case.parts.iter_mut() {
        part.section.artificial_stress = Some(epsilon);
    }
    let built = build_model::<2>(&loaded).expect("model");
    let mut sim = Simulation::<2>::new(built.model).expect("simulation");
    let positions = |sim: &Simulation<2>| -> Vec<[f64; 2]> {
        let p = sim.particles();
        (0..sim.n_particles())
            .map(|i| [p.x[i][0], p.x[i][1]])
            .collect()
    };
    // the particles inside a ring at the start, by id (the solver renumbers them as it sorts)
    let interior: std::collections::HashSet<u64> = {
        let hood = neighbourhoods(&positions(&sim));
        let ids = &sim.particles().id;
        (0..sim.n_particles())
            .filter(|&i| hood[i].0 == 8)
            .map(|i| ids[i])
            .collect()
    };
    let mv0: f64 = sim.particles().mass[..sim.n_particles()]
        .iter()
        .sum::<f64>()
        * V0;
    let e0 = sim.diagnostics().total;
    let mut out = Rings {
        closest: f64::INFINITY,
        torn: 0.0,
        cracked: 0,
        rebound: (0.0, 0.0),
        drift: 0.0,
        momentum: 0.0,
        apart: 0.0,
    };
    while sim.time() < t_end {
        let d = sim.step().expect("step");
        out.drift = out.drift.max(((d.total - e0) / e0).abs());
        out.momentum = out.momentum.max(d.momentum[0].abs() / mv0);
        if d.step % 10 != 0 {
            continue;
        }
        let x = positions(&sim);
        let hood = neighbourhoods(&x);
        let ids = &sim.particles().id;
        let torn: Vec<usize> = (0..x.len())
            .filter(|&i| interior.contains(&ids[i]) && hood[i].0 < 5)
            .collect();
        let cracked = largest_cluster(&x, &torn);
        out.cracked = out.cracked.max(cracked);
        out.torn = out.torn.max(torn.len() as f64 / interior.len() as f64);
        let nearest = hood.iter().map(|h| h.1).fold(f64::INFINITY, f64::min);
        out.closest = out.closest.min(nearest / SPACING);
    }
    let p = sim.particles();
    let n = sim.n_particles();
    let mean_vx = |part: usize| {
        let of: Vec<usize> = (0..n).filter(|&i| p.part[i] == part).collect();
        of.iter().map(|&i| p.v[i][0]).sum::<f64>() / of.len() as f64 / V0
    };
    out.rebound = (mean_vx(0), mean_vx(1));
    let (left, right): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| p.part[i] == 0);
    out.apart = left
        .iter()
        .flat_map(|&i| right.iter().map(move |&j| (p.x[i] - p.x[j]).norm()))
        .fold(f64::INFINITY, f64::min)
        / SPACING;
    out
}

#[test]
fn the_rings_bounce_apart_and_stay_whole() {
    let loaded = example();
    let t_end = loaded.case.control.end_time;
    let epsilon = loaded.case.parts[0].section.artificial_stress.expect("ε");
    let r = run_rings(epsilon, t_end);
    println!("colliding rings, ε = {epsilon}: {r:?}");
    assert!(
        r.closest > 0.5,
        "particles clump: closest pair {:.3} d",
        r.closest
    );
    assert!(r.cracked <= 2, "a crack of {} torn particles", r.cracked);
    assert!(
        r.torn < 0.01,
        "{:.2} % of the interior torn",
        100.0 * r.torn
    );
    // they have parted (beyond the kernel's reach of 2h = 2.4 d) and move apart at most of their speed;
    // the rest rings on as vibration
    assert!(
        r.apart > 2.4,
        "the rings still touch: {:.2} d apart",
        r.apart
    );
    assert!(
        r.rebound.0 < -0.7 && r.rebound.1 > 0.7,
        "rebound {:?} of v0",
        r.rebound
    );
    assert!((r.rebound.0 + r.rebound.1).abs() < 1e-9, "{:?}", r.rebound);
    assert!(r.drift < 1e-4, "energy drift {:.2e}", r.drift);
    assert!(r.momentum < 1e-12, "momentum {:.2e} of m v0", r.momentum);
}

/// The same collision without the artificial stress: the tension pairs the particles up within 2 ms,
/// which is what the measures above catch.
#[test]
fn without_the_artificial_stress_the_rings_clump() {
    let r = run_rings(0.0, 0.002);
    println!("colliding rings without artificial stress, to 2 ms: {r:?}");
    assert!(r.closest < 0.25, "closest pair {:.3} d", r.closest);
}
