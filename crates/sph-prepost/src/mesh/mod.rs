//! Hexahedral meshes and their conversion into particles.
//!
//! Readers: LS-DYNA `*NODE` + `*ELEMENT_SOLID` ([`keyword_mesh`]), legacy VTK and XML `.vtu` ([`vtk_mesh`]).
//! Conversion ([`hex_to_particles`]): with `per_element = n`, each hexahedron gives n³ particles at the
//! images of the n³ sub-cell centres under its trilinear map, each with the exact volume of its sub-cell.
//!
//! With LS-DYNA's (= VTK's) node order and natural coordinates ξ ∈ [−1, 1]³, the map is
//! x(ξ) = Σₐ Nₐ(ξ) xₐ with Nₐ = (1 + ξξₐ)(1 + ηηₐ)(1 + ζζₐ)/8. det J is of degree ≤ 2 in each natural
//! coordinate, so 2 × 2 × 2 Gauss quadrature integrates it exactly over every sub-cell: the particles'
//! volumes add up to the mesh volume to round-off. Degenerate hexahedra (repeated nodes: wedges,
//! tetrahedra) get their true volume the same way; an element with det J < 0 at a quadrature point or a
//! non-positive volume is an error naming the element and its part.

mod keyword_mesh;
mod vtk_mesh;

pub use keyword_mesh::{read_keyword_mesh, read_keyword_mesh_with};
pub use vtk_mesh::read_vtk_mesh;

use std::path::{Path, PathBuf};

use crate::error::{PrepostError, Result};
use crate::particle_set::ParticleSet;

/// One hexahedron: its id, part and 8 node indices (into [`HexMesh::nodes`]) in LS-DYNA order.
#[derive(Debug, Clone, PartialEq)]
pub struct Hex {
    /// Element id (1-based cell index for VTK files).
    pub id: u64,
    /// Part id (1 for VTK files).
    pub part: u32,
    /// Node indices.
    pub nodes: [usize; 8],
    /// Line of the element card (0 if not from a text file).
    pub line: usize,
}

/// A hexahedral mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HexMesh {
    /// The file it came from.
    pub file: PathBuf,
    /// Node positions.
    pub nodes: Vec<[f64; 3]>,
    /// Elements.
    pub elements: Vec<Hex>,
    /// Things skipped while reading (other cell types, keywords that are not mesh data).
    pub skipped: Vec<String>,
}

/// Reads a mesh by extension: `.k`/`.key`/`.dyn` (LS-DYNA), `.vtk` (legacy VTK), `.vtu` (VTK XML).
pub fn read_mesh(path: &Path) -> Result<HexMesh> {
    read_mesh_with(path, &[])
}

/// [`read_mesh`] with extra folders for the `*INCLUDE` files of LS-DYNA decks.
pub fn read_mesh_with(path: &Path, search: &[PathBuf]) -> Result<HexMesh> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "k" | "key" | "dyn" => read_keyword_mesh_with(path, search),
        "vtk" | "vtu" => read_vtk_mesh(path),
        other => Err(PrepostError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: format!("unknown mesh type `.{other}`; expected .k, .vtk or .vtu"),
        }),
    }
}

const NATURAL: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// The corner positions of one element.
pub fn corners(mesh: &HexMesh, e: &Hex) -> [[f64; 3]; 8] {
    let mut c = [[0.0; 3]; 8];
    for a in 0..8 {
        c[a] = mesh.nodes[e.nodes[a]];
    }
    c
}

/// x(ξ) of the trilinear map.
pub fn map(c: &[[f64; 3]; 8], xi: [f64; 3]) -> [f64; 3] {
    let mut x = [0.0; 3];
    for a in 0..8 {
        let n = 0.125
            * (1.0 + xi[0] * NATURAL[a][0])
            * (1.0 + xi[1] * NATURAL[a][1])
            * (1.0 + xi[2] * NATURAL[a][2]);
        for k in 0..3 {
            x[k] += n * c[a][k];
        }
    }
    x
}

/// det ∂x/∂ξ of the trilinear map.
pub fn det_jacobian(c: &[[f64; 3]; 8], xi: [f64; 3]) -> f64 {
    let mut j = [[0.0; 3]; 3]; // j[k][d] = ∂x_k/∂ξ_d
    for a in 0..8 {
        let s = NATURAL[a];
        let f = [1.0 + xi[0] * s[0], 1.0 + xi[1] * s[1], 1.0 + xi[2] * s[2]];
        let dn = [
            0.125 * s[0] * f[1] * f[2],
            0.125 * f[0] * s[1] * f[2],
            0.125 * f[0] * f[1] * s[2],
        ];
        for k in 0..3 {
            for d in 0..3 {
                j[k][d] += dn[d] * c[a][k];
            }
        }
    }
    j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
}

/// Volume of the part of an element between natural coordinates `lo` and `hi` (2 × 2 × 2 Gauss, exact),
/// and the smallest det J at the quadrature points.
pub fn sub_volume(c: &[[f64; 3]; 8], lo: [f64; 3], hi: [f64; 3]) -> (f64, f64) {
    let g = 1.0 / 3f64.sqrt();
    let mut v = 0.0;
    let mut min_det = f64::INFINITY;
    let half: Vec<f64> = (0..3).map(|d| 0.5 * (hi[d] - lo[d])).collect();
    let mid: Vec<f64> = (0..3).map(|d| 0.5 * (hi[d] + lo[d])).collect();
    for a in [-g, g] {
        for b in [-g, g] {
            for cc in [-g, g] {
                let xi = [
                    mid[0] + half[0] * a,
                    mid[1] + half[1] * b,
                    mid[2] + half[2] * cc,
                ];
                let d = det_jacobian(c, xi);
                min_det = min_det.min(d);
                v += d;
            }
        }
    }
    (v * half[0] * half[1] * half[2], min_det)
}

/// Converts the elements accepted by `keep` into particles: n³ per element, mass = ρ × sub-cell volume.
/// Particle ids run from `first_id` in element order; each particle keeps its element's part.
pub fn hex_to_particles(
    mesh: &HexMesh,
    n: u32,
    density: impl Fn(u32) -> f64,
    first_id: u64,
    keep: impl Fn(&Hex) -> bool,
) -> Result<ParticleSet> {
    let n = n.max(1) as usize;
    let mut set = ParticleSet::new(3);
    let mut id = first_id;
    let step = 2.0 / n as f64;
    for e in mesh.elements.iter().filter(|e| keep(e)) {
        let c = corners(mesh, e);
        let (total, min_det) = sub_volume(&c, [-1.0; 3], [1.0; 3]);
        let at = |message: String| PrepostError::Parse {
            path: mesh.file.clone(),
            line: e.line,
            message,
        };
        if !(total > 0.0) || !total.is_finite() {
            return Err(at(format!(
                "element {} of part {} has volume {total:e}: it is inverted or flat",
                e.id, e.part
            )));
        }
        if min_det < -1e-12 * total {
            return Err(at(format!(
                "element {} of part {} is inverted (negative Jacobian inside it)",
                e.id, e.part
            )));
        }
        let rho = density(e.part);
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let lo = [
                        -1.0 + i as f64 * step,
                        -1.0 + j as f64 * step,
                        -1.0 + k as f64 * step,
                    ];
                    let hi = [lo[0] + step, lo[1] + step, lo[2] + step];
                    let (v, _) = sub_volume(&c, lo, hi);
                    let centre = map(
                        &c,
                        [lo[0] + 0.5 * step, lo[1] + 0.5 * step, lo[2] + 0.5 * step],
                    );
                    set.push(id, e.part, centre, rho * v, v, v.max(0.0).cbrt());
                    id += 1;
                }
            }
        }
    }
    Ok(set)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(c: [[f64; 3]; 8]) -> HexMesh {
        HexMesh {
            file: PathBuf::from("test"),
            nodes: c.to_vec(),
            elements: vec![Hex {
                id: 1,
                part: 1,
                nodes: [0, 1, 2, 3, 4, 5, 6, 7],
                line: 0,
            }],
            skipped: vec![],
        }
    }

    fn unit() -> [[f64; 3]; 8] {
        let mut c = [[0.0; 3]; 8];
        for a in 0..8 {
            for k in 0..3 {
                c[a][k] = 0.5 * (NATURAL[a][k] + 1.0);
            }
        }
        c
    }

    #[test]
    fn affine_hex_volume_is_exact() {
        // a sheared, stretched, rotated box: volume = |det A|
        let a = [[2.0, 0.3, 0.1], [0.2, 1.5, -0.4], [0.0, 0.25, 0.7]];
        let det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        let mut c = unit();
        for p in c.iter_mut() {
            let q = *p;
            for k in 0..3 {
                p[k] = a[k][0] * q[0] + a[k][1] * q[1] + a[k][2] * q[2] + 5.0;
            }
        }
        let (v, _) = sub_volume(&c, [-1.0; 3], [1.0; 3]);
        assert!((v - det).abs() < 1e-14 * det, "{v} vs {det}");
        for n in 1..=4 {
            let set = hex_to_particles(&one(c), n, |_| 2.0, 1, |_| true).unwrap();
            assert_eq!(set.len(), (n * n * n) as usize);
            assert!((set.total_volume() - det).abs() < 1e-12 * det);
            assert!((set.total_mass() - 2.0 * det).abs() < 1e-12 * det);
        }
    }

    #[test]
    fn warped_hex_volume_matches_fine_subdivision() {
        let mut c = unit();
        c[6] = [1.3, 1.2, 1.4]; // pull one corner out: non-planar faces
        c[1][2] = -0.2;
        let (exact, _) = sub_volume(&c, [-1.0; 3], [1.0; 3]);
        // midpoint rule on a fine grid converges to the true volume
        let m = 60;
        let h = 2.0 / m as f64;
        let mut fine = 0.0;
        for i in 0..m {
            for j in 0..m {
                for k in 0..m {
                    let xi = [
                        -1.0 + (i as f64 + 0.5) * h,
                        -1.0 + (j as f64 + 0.5) * h,
                        -1.0 + (k as f64 + 0.5) * h,
                    ];
                    fine += det_jacobian(&c, xi) * h * h * h;
                }
            }
        }
        assert!((exact - fine).abs() < 1e-4 * exact, "{exact} vs {fine}");
        for n in [2, 3, 5] {
            let set = hex_to_particles(&one(c), n, |_| 1.0, 1, |_| true).unwrap();
            assert!((set.total_volume() - exact).abs() < 1e-12 * exact);
        }
    }

    #[test]
    fn degenerate_hexes_have_their_true_volume_and_inverted_ones_are_errors() {
        // wedge: nodes 4=5... use a prism with triangle (0,0),(1,0),(0,1) extruded by 1: volume 1/2
        let w = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let (v, _) = sub_volume(&w, [-1.0; 3], [1.0; 3]);
        assert!((v - 0.5).abs() < 1e-14, "wedge volume {v}");
        // tetrahedron n1 n2 n3 n4 n4 n4 n4 n4: volume 1/6
        let t = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
        ];
        let (v, _) = sub_volume(&t, [-1.0; 3], [1.0; 3]);
        // the collapsed hex n1..n3 + n3 repeated? LS-DYNA's tet is n1 n2 n3 n3 n4 n4 n4 n4
        let t2 = [t[0], t[1], t[2], t[2], t[3], t[3], t[3], t[3]];
        let (v2, _) = sub_volume(&t2, [-1.0; 3], [1.0; 3]);
        assert!(
            (v2 - 1.0 / 6.0).abs() < 1e-14,
            "tet volume {v2} ({v} with the other ordering)"
        );
        let mut inv = unit();
        inv.swap(0, 4);
        inv.swap(1, 5);
        inv.swap(2, 6);
        inv.swap(3, 7);
        let err = hex_to_particles(&one(inv), 1, |_| 1.0, 1, |_| true).unwrap_err();
        assert!(err.to_string().contains("element 1 of part 1"), "{err}");
    }
}
