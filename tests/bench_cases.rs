//! The benchmark cases of BENCH.md build and run (at a few hundred particles), and the memory report adds
//! up: what the solver's buffers use is most of what the process holds beyond its own baseline.

#[path = "../benches/common/mod.rs"]
mod common;

#[test]
fn every_benchmark_case_runs_and_reports_its_memory() {
    for &case in common::CASES {
        for name in [case.to_string(), format!("{case}+rebuild")] {
            let m = common::measure(&name, 600, 2, &|| 0).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(m.particles > 300 && m.rate() > 0.0, "{name}");
            assert!(
                m.pairs_per_step > 10.0 * m.particles as f64,
                "{name}: neighbours"
            );
            let total: usize = m.used.iter().map(|(_, b)| b).sum();
            let of = |g: &str| m.used.iter().find(|(n, _)| *n == g).map_or(0, |(_, b)| *b);
            // the particles' fields alone: at least id, part, x, v, mass, ρ, e, h, h₀, p, c (3-D: 136
            // bytes; 2-D: 120)
            assert!(of("particles") >= 120 * m.particles, "{name}: {:?}", m.used);
            // every pair is listed (once or twice) in 2 bytes at least
            assert!(of("neighbour lists") as f64 >= m.pairs_per_step, "{name}");
            let solid = case.starts_with("taylor");
            assert_eq!(of("stress rates") > 0, solid, "{name}");
            assert!(total > of("particles") + of("neighbour lists"), "{name}");
            // the JSON line carries the groups
            let json = m.json(1);
            assert!(json.contains("\"used\":{\"particles\":"), "{json}");
        }
    }
}
