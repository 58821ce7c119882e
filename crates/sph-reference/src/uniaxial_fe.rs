//! A finite-element reference for a bar in uniaxial strain striking a rigid wall: a row of two-node
//! Lagrangian elements along x, each strained along x only (the lateral strains held at zero, as between
//! four symmetry planes), evaluated by the same `sph-core` material code as the particles (the return maps,
//! the equations of state). Lumped masses, central differences, the von Neumann–Richtmyer bulk viscosity
//! (LS-DYNA's form). The wall at x = 0 is rigid: the first node stops on it if it would pass it, and leaves
//! it freely once the element above pulls it away. What it gives is the bar's velocity and
//! energies after it has left the wall, for an elastic-plastic bar, whose rebound has no closed form.

use sph_core::{Material, Tensor};

/// The bar: length, impact speed (toward the wall, positive) and material; elements along it.
pub struct UniaxialBar {
    pub length: f64,
    pub speed: f64,
    pub material: Material,
    pub elements: usize,
}

/// What a run gives: the end time, the mean velocity (momentum / mass, positive away from the wall), the
/// kinetic and internal energy per unit area, the impact's kinetic energy per unit area, and the largest
/// plastic strain.
pub struct UniaxialOutcome {
    pub time: f64,
    pub mean_velocity: f64,
    pub kinetic: f64,
    pub internal: f64,
    pub initial_kinetic: f64,
    pub plastic_strain_max: f64,
}

/// Runs the bar to `end` (seconds) with time-step factor `tssfac`.
pub fn run_uniaxial(bar: &UniaxialBar, end: f64, tssfac: f64) -> Result<UniaxialOutcome, String> {
    let n = bar.elements.max(2);
    let dx = bar.length / n as f64;
    let rho0 = bar.material.rho0();
    let shear = bar.material.shear_modulus();
    let (q1, q2) = (1.5, 0.06);
    // nodes at x = 0 .. L; element k between nodes k and k+1
    let mut x: Vec<f64> = (0..=n).map(|k| k as f64 * dx).collect();
    let mut v = vec![-bar.speed; n + 1];
    let mut mass_node = vec![rho0 * dx; n + 1];
    mass_node[0] *= 0.5;
    mass_node[n] *= 0.5;
    let mass_el = rho0 * dx;
    let mut rho = vec![rho0; n];
    let mut e = vec![0.0; n];
    let mut p = vec![0.0; n];
    let mut q = vec![0.0; n];
    let mut s = vec![Tensor::<3>::zeros(); n];
    let mut alpha = vec![Tensor::<3>::zeros(); n];
    let mut eps_p = vec![0.0; n];
    // Johnson–Cook heats adiabatically from its room temperature; the others keep no temperature
    let heating = match &bar.material {
        Material::JohnsonCook(jc) => Some((jc.tr, jc.cp)),
        _ => None,
    };
    let mut temp = vec![heating.map_or(293.0, |(tr, _)| tr); n];
    let c0 = bar.material.pressure(rho0, 0.0).1;
    let mut dt = tssfac * dx / c0.max(1e-300);
    let ke0 = 0.5 * rho0 * bar.length * bar.speed * bar.speed;
    let mut t = 0.0;
    // the stress σ_xx of each element (tension positive): S_xx − p − q
    let sxx = |s: &Tensor<3>, p: f64, q: f64| s[(0, 0)] - p - q;
    let mut force = vec![0.0; n + 1];
    let mut steps = 0usize;
    while t < end {
        steps += 1;
        if steps > 100_000_000 {
            return Err(format!("more than 1e8 steps by t = {t}"));
        }
        let step = dt.min(end - t);
        // nodal forces from the element stresses, then velocities (half step) and positions
        force.iter_mut().for_each(|f| *f = 0.0);
        for k in 0..n {
            let sig = sxx(&s[k], p[k], q[k]);
            // tension pulls the element's nodes toward each other
            force[k] += sig;
            force[k + 1] -= sig;
        }
        for a in 0..=n {
            v[a] += step * force[a] / mass_node[a];
        }
        // the wall: the first node does not pass x = 0; it leaves when pulled away (v > 0)
        if x[0] + step * v[0] < 0.0 {
            v[0] = -x[0] / step;
        }
        for a in 0..=n {
            x[a] += step * v[a];
        }
        // element updates at the new geometry
        let mut dt_next = f64::INFINITY;
        for k in 0..n {
            let len = x[k + 1] - x[k];
            if len <= 0.0 || !len.is_finite() {
                return Err(format!("element {k} inverted at t = {t}"));
            }
            let rate = (v[k + 1] - v[k]) / len;
            let mut d = Tensor::<3>::zeros();
            d[(0, 0)] = rate;
            let rho_new = mass_el / len;
            let rho_mid = 0.5 * (rho[k] + rho_new);
            let c = bar.material.pressure(rho[k], e[k]).1;
            q[k] = if rate < 0.0 {
                rho_new * len * (q1 * q1 * len * rate * rate - q2 * c * rate)
            } else {
                0.0
            };
            let s_old = s[k];
            let trial = s_old + sph_core::solid::deviator(&d) * (2.0 * shear * step);
            let ret = bar.material.return_map::<3>(
                trial,
                alpha[k],
                eps_p[k],
                sph_core::solid::effective_strain_rate(&d),
                temp[k],
                false,
            );
            s[k] = ret.s;
            alpha[k] = ret.alpha;
            if ret.d_eps_p > 0.0 {
                eps_p[k] += ret.d_eps_p;
                if let Some((_, cp)) = heating {
                    temp[k] += ret.yield_stress * ret.d_eps_p / (rho_new * cp);
                }
            }
            // e: deviatoric work at the mean stress, volume work at the mean pressure (one correction)
            let s_mean = (s_old + s[k]) * 0.5;
            let deviatoric = s_mean[(0, 0)] * rate;
            let e_pred = e[k] + step / rho_mid * (deviatoric - (p[k] + q[k]) * rate);
            let p_mean = 0.5 * (p[k] + bar.material.pressure(rho_new, e_pred).0);
            e[k] += step / rho_mid * (deviatoric - (p_mean + q[k]) * rate);
            let (p_new, c_new) = bar.material.pressure(rho_new, e[k]);
            p[k] = p_new;
            rho[k] = rho_new;
            let qv = q1 * q1 * len * (-rate).max(0.0) + q2 * c_new;
            dt_next = dt_next.min(tssfac * len / (qv + (qv * qv + c_new * c_new).sqrt()));
        }
        dt = dt_next;
        t += step;
    }
    let total_mass: f64 = mass_node.iter().sum();
    let momentum: f64 = (0..=n).map(|a| mass_node[a] * v[a]).sum();
    Ok(UniaxialOutcome {
        time: t,
        mean_velocity: momentum / total_mass,
        kinetic: (0..=n).map(|a| 0.5 * mass_node[a] * v[a] * v[a]).sum(),
        internal: (0..n).map(|k| mass_el * e[k]).sum(),
        initial_kinetic: ke0,
        plastic_strain_max: eps_p.iter().cloned().fold(0.0, f64::max),
    })
}

/// The steel bar of the rigid-wall tests on `elements` elements: 0.1 m long at 10 m/s, RO = 7850 kg/m³,
/// E = 210 GPa, PR = 0.3; elastic, or `*MAT_PLASTIC_KINEMATIC` perfectly plastic at `sigy`.
pub fn steel_bar(sigy: Option<f64>, elements: usize) -> UniaxialBar {
    let (rho0, e, pr) = (7850.0, 2.1e11, 0.3);
    let material = match sigy {
        None => Material::Elastic(sph_core::ElasticMaterial { rho0, e, pr }),
        Some(sigy) => Material::PlasticKinematic(sph_core::PlasticKinematic {
            rho0,
            e,
            pr,
            sigy,
            etan: 0.0,
            beta: 1.0,
            src: 0.0,
            srp: 0.0,
            fs: f64::INFINITY,
        }),
    };
    UniaxialBar {
        length: 0.1,
        speed: 10.0,
        material,
        elements,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An elastic bar in uniaxial strain is in contact for 2L/c and leaves stress-free at the speed it
    /// came with: the exact solution of the rigid-wall impact, which the mesh approaches as it is refined
    /// (the smeared unloading front leaves the wall a little early: 0.92, 0.65, 0.46 and 0.32 % slow at 500,
    /// 1000, 2000 and 4000 elements).
    #[test]
    fn an_elastic_bar_leaves_at_its_impact_speed() {
        let c = ((2.1e11 * 0.7 / (1.3 * 0.4)) / 7850.0f64).sqrt();
        let after = 1.2 * 2.0 * 0.1 / c;
        let coarse = run_uniaxial(&steel_bar(None, 1000), after, 0.5).expect("runs");
        let out = run_uniaxial(&steel_bar(None, 2000), after, 0.5).expect("runs");
        println!(
            "elastic bar: v/v0 = {:.5} (1000 elements {:.5}), (K + I)/K0 = {:.5}, I/K0 = {:.2e}",
            out.mean_velocity / 10.0,
            coarse.mean_velocity / 10.0,
            (out.kinetic + out.internal) / out.initial_kinetic,
            out.internal / out.initial_kinetic
        );
        let (deficit, coarse_deficit) = (
            1.0 - out.mean_velocity / 10.0,
            1.0 - coarse.mean_velocity / 10.0,
        );
        assert!(deficit.abs() < 0.005, "{}", out.mean_velocity);
        assert!(
            deficit < 0.8 * coarse_deficit,
            "{deficit} against {coarse_deficit}"
        );
        let energy = (out.kinetic + out.internal) / out.initial_kinetic;
        assert!((energy - 1.0).abs() < 0.001, "{energy}");
        assert!(
            out.internal / out.initial_kinetic < 0.01,
            "{}",
            out.internal
        );
        // still pressed against the wall at L/c: at rest on average
        let mid = run_uniaxial(&steel_bar(None, 2000), 0.1 / c, 0.5).expect("runs");
        assert!(mid.mean_velocity.abs() < 0.05, "{}", mid.mean_velocity);
    }

    /// A bar that yields leaves slower, with the plastic work as heat, and the answer converges with the
    /// mesh: what the SPH bar's rebound is measured against.
    #[test]
    fn a_plastic_bar_leaves_slower_and_converges() {
        let end = 5e-5;
        let coarse = run_uniaxial(&steel_bar(Some(2.0e8), 1000), end, 0.5).expect("runs");
        let fine = run_uniaxial(&steel_bar(Some(2.0e8), 2000), end, 0.5).expect("runs");
        println!(
            "plastic bar: v/v0 = {:.5} (1000 elements {:.5}), (K + I)/K0 = {:.5}, max plastic strain {:.2e}",
            fine.mean_velocity / 10.0,
            coarse.mean_velocity / 10.0,
            (fine.kinetic + fine.internal) / fine.initial_kinetic,
            fine.plastic_strain_max
        );
        assert!(fine.plastic_strain_max > 0.0);
        assert!(
            fine.mean_velocity > 0.0 && fine.mean_velocity < 0.99 * 10.0,
            "{}",
            fine.mean_velocity
        );
        assert!(
            (coarse.mean_velocity / fine.mean_velocity - 1.0).abs() < 0.005,
            "{} against {}",
            coarse.mean_velocity,
            fine.mean_velocity
        );
        let energy = (fine.kinetic + fine.internal) / fine.initial_kinetic;
        assert!((energy - 1.0).abs() < 0.005, "{energy}");
    }
}
