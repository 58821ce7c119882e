//! The benchmark cases of BENCH.md, shared by `cargo bench` (benches/throughput.rs, small sizes) and
//! `cargo xtask bench` (examples/throughput.rs, one case per process so that its peak memory is its own).
//! Each case is a JSON case built in memory; the time counted is that of the time steps (neighbour search,
//! ghosts, interactions, integration, diagnostics), not the set-up and no output.

use std::path::Path;
use std::time::Instant;

use sph::core::Simulation;
use sph::prepost::case::{build_model, saved_case};

/// What one run measured.
pub struct Measured {
    pub case: String,
    pub particles: usize,
    pub steps: usize,
    pub seconds: f64,
    pub pairs_per_step: f64,
    pub peak_rss_bytes: u64,
    pub phases: [f64; 4],
    /// Heap allocations made by the timed steps (0 where the binary does not count them).
    pub allocations: u64,
    /// Neighbour-list builds in the timed steps (the lists are reused while the particles stay within the
    /// skin; a case name ending in `+rebuild` sets the skin to 0, so every step builds).
    pub builds: u64,
    /// The heap bytes the simulation's buffers use after the timed steps, by group ([`Simulation::memory`]).
    pub used: Vec<(&'static str, usize)>,
    /// FNV-1a over the bits of the state after the timed steps (time, step, dt and every column): two
    /// builds that step alike give the same digest (`cargo xtask fingerprint`; the bench binary reads none).
    #[allow(dead_code)]
    pub digest: u64,
}

impl Measured {
    /// Particle-steps per second.
    pub fn rate(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.seconds
    }

    /// One JSON line; `used` holds the bytes per particle of each group of buffers.
    pub fn json(&self, threads: usize) -> String {
        let per = |b: usize| b as f64 / self.particles.max(1) as f64;
        let used: Vec<String> = self
            .used
            .iter()
            .map(|(g, b)| format!("\"{g}\":{:.1}", per(*b)))
            .collect();
        let total: usize = self.used.iter().map(|(_, b)| b).sum();
        format!(
            "{{\"case\":\"{}\",\"particles\":{},\"threads\":{threads},\"steps\":{},\"seconds\":{:.4},\"particle_steps_per_second\":{:.0},\"pairs_per_second\":{:.0},\"bytes_per_particle\":{:.0},\"neighbours\":{:.3},\"interactions\":{:.3},\"update\":{:.3},\"eos_ghosts\":{:.3},\"allocations_per_step\":{:.2},\"list_builds_per_step\":{:.2},\"used_total\":{:.1},\"used\":{{{}}}}}",
            self.case,
            self.particles,
            self.steps,
            self.seconds,
            self.rate(),
            self.pairs_per_step * self.steps as f64 / self.seconds,
            self.peak_rss_bytes as f64 / self.particles.max(1) as f64,
            self.phases[0],
            self.phases[1],
            self.phases[2],
            self.phases[3],
            self.allocations as f64 / self.steps.max(1) as f64,
            self.builds as f64 / self.steps.max(1) as f64,
            per(total),
            used.join(","),
        )
    }
}

/// Peak resident memory of this process (Linux `VmHWM`), 0 where unknown.
pub fn peak_rss() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

const WATER: &str = r#""material": { "model": "null", "ro": 1000.0 }, "eos": { "model": "murnaghan", "gamma": 7.0, "c0": 40.0 }"#;

/// The benchmark cases (each also with the suffix `+rebuild`: lists rebuilt at every step).
#[allow(dead_code)]
pub const CASES: &[&str] = &[
    "fluid3d",
    "dambreak2d",
    "taylor3d_iform0",
    "taylor3d_iform1",
    "taylor3d_jc",
];

/// The case JSON of `name` with about `n` particles.
pub fn case_json(name: &str, n: usize) -> Option<String> {
    let n = n.max(8) as f64;
    Some(match name {
        // a 3-D dam break: a water column 1 × 2 × 1 in the corner of a tank (floor and three walls are
        // symmetry planes with ghosts), IFORM 0, CSLH 1.2, variable h, viscosity, energy equation
        "fluid3d" => {
            let d = (2.0 / n).cbrt();
            format!(
                r#"{{ "schema_version": 1, "title": "bench: 3-D dam break",
  "control": {{ "idim": 3, "end_time": 10.0, "gravity": [0, -9.81, 0] }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": [0, 0, 0], "max": [1, 2, 1], "spacing": {d} }} }}, {WATER} }} ],
  "boundaries": [
    {{ "symmetry_plane": {{ "tail": [0, 0, 0], "head": [1, 0, 0] }} }},
    {{ "symmetry_plane": {{ "tail": [0, 0, 0], "head": [0, 1, 0] }} }},
    {{ "symmetry_plane": {{ "tail": [0, 0, 0], "head": [0, 0, 1] }} }},
    {{ "symmetry_plane": {{ "tail": [4, 0, 0], "head": [3, 0, 0] }} }} ] }}"#
            )
        }
        // PySPH's 2-D dam break: a 1 × 2 column, h = 1.3 dx
        "dambreak2d" => {
            let d = (2.0 / n).sqrt();
            format!(
                r#"{{ "schema_version": 1, "title": "bench: 2-D dam break",
  "control": {{ "idim": 2, "end_time": 10.0, "gravity": [0, -9.81] }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": [0, 0], "max": [1, 2], "spacing": {d} }} }},
    "section": {{ "cslh": 1.3 }}, {WATER} }} ],
  "boundaries": [
    {{ "symmetry_plane": {{ "tail": [0, 0], "head": [1, 0] }} }},
    {{ "symmetry_plane": {{ "tail": [0, 0], "head": [0, 1] }} }},
    {{ "symmetry_plane": {{ "tail": [4, 0], "head": [3, 0] }} }} ] }}"#
            )
        }
        // an elastic-plastic (MAT_003) steel bar, 300 m/s onto a rigid wall, IFORM 0 or 1
        "taylor3d_iform0" | "taylor3d_iform1" => {
            let iform = if name.ends_with('1') { 1 } else { 0 };
            // a bar of radius 4 and length 30 (t, mm, s): volume π·16·30
            let d = (std::f64::consts::PI * 16.0 * 30.0 / n).cbrt();
            format!(
                r#"{{ "schema_version": 1, "title": "bench: Taylor bar",
  "control": {{ "idim": 3, "iform": {iform}, "end_time": 8e-5 }},
  "parts": [ {{ "id": 1,
    "geometry": {{ "revolve": {{ "profile": [[0, 0.05], [4, 0.05], [4, 30.05], [0, 30.05]], "axis": "y", "spacing": {d} }} }},
    "material": {{ "model": "plastic_kinematic", "ro": 7.85e-9, "e": 150000.0, "pr": 0.34, "sigy": 390.0, "etan": 90.0 }},
    "initial_velocity": [0.0, -300e3, 0.0] }} ],
  "boundaries": [ {{ "rigid_wall": {{ "tail": [0, 0, 0], "head": [0, 1, 0] }} }} ] }}"#
            )
        }
        // the Johnson–Cook copper bar of examples/taylor_bar_copper.json (Grüneisen EOS, adiabatic
        // heating), whole, IFORM 0, 190 m/s onto a rigid wall
        "taylor3d_jc" => {
            let d = (std::f64::consts::PI * 0.00381 * 0.00381 * 0.0254 / n).cbrt();
            format!(
                r#"{{ "schema_version": 1, "title": "bench: Johnson-Cook Taylor bar",
  "control": {{ "idim": 3, "iform": 0, "end_time": 8e-5 }},
  "parts": [ {{ "id": 1,
    "geometry": {{ "revolve": {{ "profile": [[0, 0.00001], [0.00381, 0.00001], [0.00381, 0.02541], [0, 0.02541]], "axis": "y", "spacing": {d} }} }},
    "material": {{ "model": "johnson_cook", "ro": 8960.0, "g": 46.27e9, "e": 124e9, "pr": 0.34,
      "a": 90e6, "b": 292e6, "n": 0.31, "c": 0.025, "m": 1.09, "tm": 1356.0, "tr": 294.0, "epso": 1.0, "cp": 383.0 }},
    "eos": {{ "model": "gruneisen", "c": 3940.0, "s1": 1.49, "gamma0": 2.0, "a": 0.47 }},
    "initial_velocity": [0.0, -190.0, 0.0] }} ],
  "boundaries": [ {{ "rigid_wall": {{ "tail": [0, 0, 0], "head": [0, 1, 0] }} }} ] }}"#
            )
        }
        _ => return None,
    })
}

/// Runs `steps` steps of case `name` at about `n` particles (after two warm-up steps); `allocations` reads
/// the process's allocation counter (or returns 0).
pub fn measure(
    name: &str,
    n: usize,
    steps: usize,
    allocations: &dyn Fn() -> u64,
) -> Result<Measured, String> {
    // the thread that steps the model is one of the pool's, as in `sph run` (on the threads
    // RAYON_NUM_THREADS gives; a pool made earlier in the process stays)
    let _ = sph::join_thread_pool(None);
    let base = name.strip_suffix("+rebuild").unwrap_or(name);
    let text = case_json(base, n).ok_or_else(|| format!("no benchmark case `{name}`"))?;
    let loaded = saved_case(&text, Path::new("bench.json")).map_err(|e| e.to_string())?;
    match loaded.case.control.idim {
        2 => run::<2>(name, &loaded, steps, allocations),
        _ => run::<3>(name, &loaded, steps, allocations),
    }
}

fn run<const D: usize>(
    name: &str,
    loaded: &sph::prepost::case::LoadedCase,
    steps: usize,
    allocations: &dyn Fn() -> u64,
) -> Result<Measured, String> {
    let model = build_model::<D>(loaded).map_err(|e| e.to_string())?.model;
    let mut sim = Simulation::<D>::new(model).map_err(|e| e.to_string())?;
    if name.ends_with("+rebuild") {
        sim.set_neighbour_skin(0.0);
    }
    // two warm-up steps: the first sizes the neighbour lists and ghosts, the second the buffers of the
    // cell sort (which starts at step 1)
    sim.step().map_err(|e| e.to_string())?;
    sim.step().map_err(|e| e.to_string())?;
    let before = sim.phase_times();
    let mut pairs = 0usize;
    let allocated = allocations();
    let builds = sim.neighbour_builds();
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.step().map_err(|e| e.to_string())?;
        pairs += sim.pairs();
    }
    let seconds = t0.elapsed().as_secs_f64();
    let allocated = allocations() - allocated;
    let builds = sim.neighbour_builds() - builds;
    let after = sim.phase_times();
    let d = |a: std::time::Duration, b: std::time::Duration| (a - b).as_secs_f64();
    Ok(Measured {
        case: name.to_string(),
        particles: sim.n_particles(),
        steps,
        seconds,
        pairs_per_step: pairs as f64 / steps.max(1) as f64,
        peak_rss_bytes: peak_rss(),
        phases: [
            d(after.neighbours, before.neighbours),
            d(after.interactions, before.interactions),
            d(after.update, before.update),
            d(after.eos_ghosts, before.eos_ghosts),
        ],
        allocations: allocated,
        builds,
        used: sim.memory().groups,
        digest: digest(&sim.state()),
    })
}

/// FNV-1a (64 bit) over the state's scalars and the bits of every column, in column order.
fn digest<const D: usize>(state: &sph::core::State<D>) -> u64 {
    use sph::core::state::ColumnData;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(&state.time.to_le_bytes());
    eat(&state.step.to_le_bytes());
    eat(&state.dt.to_le_bytes());
    for c in state.columns() {
        eat(c.name.as_bytes());
        match &c.data {
            ColumnData::F64 { data, .. } => data.iter().for_each(|x| eat(&x.to_le_bytes())),
            ColumnData::U64(v) => v.iter().for_each(|x| eat(&x.to_le_bytes())),
            ColumnData::U32(v) => v.iter().for_each(|x| eat(&x.to_le_bytes())),
            ColumnData::U8(v) => eat(v),
        }
    }
    h
}
