//! A thick-walled elastic cylinder spun up about its axis (`examples/spinning_cylinder.json`: steel,
//! radii 50 and 100 mm, 1000 rad/s, axisymmetric and periodic along the axis, so in plane strain, IFORM 1)
//! against Lamé's solution for a rotating cylinder: the hoop, radial and axial stresses within 3 % of the
//! peak hoop stress (measured: 0.4 %). The spin-up lasts ten periods of the cylinder's breathing mode, so
//! the stress is quasi-static; it is averaged over the hold that follows. The body rotation's energy is
//! booked too: the total energy changes by exactly the work the speeding-up frame does. `cargo xtask
//! validate` (SPH_VALIDATE_FULL) runs it at half the spacing.

use sph::core::Simulation;
use sph::prepost::case::schema::GeometrySpec;
use sph::prepost::case::{build_model, load_case};

const RHO: f64 = 7800.0;
const NU: f64 = 0.3;
const OMEGA: f64 = 1000.0;
const A: f64 = 0.05;
const B: f64 = 0.1;

/// Lamé's stresses (σ_r, σ_θ, σ_z) at radius r of a long cylinder (plane strain) spinning at ω.
fn lame(r: f64) -> [f64; 3] {
    let c = (3.0 - 2.0 * NU) / (8.0 * (1.0 - NU)) * RHO * OMEGA * OMEGA;
    let (a2, b2, r2) = (A * A, B * B, r * r);
    let s_r = c * (a2 + b2 - a2 * b2 / r2 - r2);
    let s_t = c * (a2 + b2 + a2 * b2 / r2 - (1.0 + 2.0 * NU) / (3.0 - 2.0 * NU) * r2);
    [s_r, s_t, NU * (s_r + s_t)]
}

#[test]
fn spinning_cylinder_has_lames_stresses() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/spinning_cylinder.json");
    let mut loaded = load_case(&path).expect("example loads");
    if std::env::var_os("SPH_VALIDATE_FULL").is_some() {
        if let GeometrySpec::Box(b) = &mut loaded.case.parts[0].geometry {
            b.spacing = b.spacing.map(|d| d / 2.0);
        }
    }
    let built = build_model::<2>(&loaded).expect("model");
    let mut sim = Simulation::<2>::new(built.model).expect("simulation");
    let rotation = sim.model().control.rotation.clone().expect("a rotation");
    let end = loaded.case.control.end_time;
    let hold = 1.0e-3;
    let n = sim.n_particles();
    // (σ_r, σ_θ, σ_z) of each particle, summed over the hold's steps, by particle id
    let mut sums = vec![[0.0; 3]; n];
    let mut radius = vec![0.0; n];
    let mut samples = 0;
    let mut last = sim.diagnostics();
    let (e0, mut work) = (last.total, 0.0);
    while sim.time() < end * (1.0 - 1e-12) {
        sim.limit_dt(end - sim.time());
        let d = sim.step().expect("step");
        // the work of the frame's spin-up: −½ Δ(ω²) Σ m |r⊥|²
        let dw2 = rotation.omega2_at(d.time) - rotation.omega2_at(last.time);
        work -= 0.5 * dw2 * 0.5 * (d.spin_moment + last.spin_moment);
        last = d;
        if sim.time() < hold {
            continue;
        }
        let p = sim.particles();
        for i in 0..n {
            let k = p.id[i] as usize - 1;
            let s = p.s.get(i);
            // S_θθ = −(S_rr + S_zz) of the traceless deviator
            let sigma = [s[(0, 0)], -(s[(0, 0)] + s[(1, 1)]), s[(1, 1)]];
            for c in 0..3 {
                sums[k][c] += sigma[c] - p.p[i];
            }
            radius[k] = p.x[i][0];
        }
        samples += 1;
    }
    let peak = lame(A)[1];
    let mut worst = [0.0f64; 3];
    for (k, s) in sums.iter().enumerate() {
        let exact = lame(radius[k]);
        for c in 0..3 {
            let err = (s[c] / samples as f64 - exact[c]).abs() / peak;
            worst[c] = worst[c].max(err);
        }
    }
    println!(
        "largest errors / peak hoop stress {peak:.3e}: σ_r {:.4}, σ_θ {:.4}, σ_z {:.4}",
        worst[0], worst[1], worst[2]
    );
    for (c, name) in ["radial", "hoop", "axial"].iter().enumerate() {
        assert!(
            worst[c] < 0.03,
            "{name} stress {:.3} of the peak off",
            worst[c]
        );
    }
    // the energy: what it started with plus the work put in, to round-off of the sums
    let balance = (last.total - e0 - work) / work;
    println!("energy balance {balance:.2e} of the work put in ({work:.4e} J per radian)");
    assert!(balance.abs() < 1e-6, "energy balance {balance}");
}
