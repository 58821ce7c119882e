//! Every real input file of `tests/data/inputs/` (written by LS-PrePost, meshio, pyvista, VTK) is read and
//! converted.

use std::path::{Path, PathBuf};

use sph_prepost::keyword::{read_deck, read_deck_with, read_sph_particles};
use sph_prepost::mesh::{hex_to_particles, read_keyword_mesh, read_mesh, HexMesh};

/// A real input file of `tests/data/inputs/` (its source and licence in `tests/data/SOURCES.md`).
fn input(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/inputs")
        .join(name);
    assert!(
        p.is_file(),
        "{} is missing from the repository",
        p.display()
    );
    p
}

fn particles(mesh: &HexMesh, n: u32) -> sph_prepost::ParticleSet {
    hex_to_particles(mesh, n, |_| 1.0, 1, |_| true).expect("converts")
}

fn count_part(set: &sph_prepost::ParticleSet, part: u32) -> usize {
    set.parts.iter().filter(|&&p| p == part).count()
}

#[test]
fn taylor_bar_mesh_from_ls_prepost() {
    let p = input("taylor_bar_mesh.k");
    let mesh = read_mesh(&p).expect("reads");
    assert_eq!(mesh.elements.len(), 768);
    assert_eq!(mesh.nodes.len(), 1122);
    let one = particles(&mesh, 1);
    assert_eq!(one.len(), 768);
    let v = one.total_volume();
    assert!((v - 374.573).abs() < 1e-4 * 374.573, "volume {v}");
    let two = particles(&mesh, 2);
    assert_eq!(two.len(), 6144);
    assert!(
        (two.total_volume() - v).abs() < 1e-12 * v,
        "per_element 2 changes the volume"
    );
    let three = particles(&mesh, 3);
    assert!((three.total_volume() - v).abs() < 1e-12 * v);
    // the quarter bar: radius 4, y from 10 to 40, x >= 0, z <= 0
    let (lo, hi) = two.bounding_box().expect("bbox");
    assert!(
        lo[0] >= 0.0 && hi[2] <= 0.0 && lo[1] > 10.0 && hi[1] < 40.0 && hi[0] < 4.0,
        "{lo:?} {hi:?}"
    );
}

#[test]
fn legacy_and_xml_vtk_meshes() {
    for (name, cells) in [
        ("hexa.vtk", 10_648),
        ("cavity.vtk", 400),
        ("06_unstructured.vtk", 12),
        ("Hexahedron.vtu", 7),
        ("hexbeam.vtk", 40),
    ] {
        let p = input(name);
        let mesh = read_mesh(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(mesh.elements.len(), cells, "{name}");
        let set = particles(&mesh, 1);
        assert_eq!(set.len(), cells, "{name}");
        assert!(set.total_volume() > 0.0, "{name}");
    }
    // hexa.vtk fills [0, 0.9565]^3 and Hexahedron.vtu [-1, 1]^3
    let p = input("hexa.vtk");
    let v = particles(&read_mesh(&p).expect("reads"), 1).total_volume();
    assert!(
        (v - 0.9565f64.powi(3)).abs() < 1e-3 * v,
        "hexa.vtk volume {v}"
    );
    let p = input("Hexahedron.vtu");
    let mesh = read_mesh(&p).expect("reads");
    for node in &mesh.nodes {
        assert!(node.iter().all(|c| (-1.0..=1.0).contains(c)), "{node:?}");
    }
}

#[test]
fn birdball_keeps_its_parts() {
    let p = input("birdball.k");
    let mesh = read_keyword_mesh(&p).expect("reads");
    let set = particles(&mesh, 1);
    assert_eq!(count_part(&set, 1), 216);
    assert_eq!(count_part(&set, 3), 600);
    assert!(
        mesh.skipped.iter().any(|s| s.contains("ELEMENT_SHELL")),
        "{:?}",
        mesh.skipped
    );
}

#[test]
fn include_chain_with_a_search_path() {
    let p = input("expand_test/bird_B.k");
    // mesh.k sits in fol/: without a search path the include is an error naming file and line
    let err = read_deck(&p).expect_err("mesh.k is not beside control_cards.k");
    let msg = err.to_string();
    assert!(
        msg.contains("control_cards.k:") && msg.contains("mesh.k"),
        "{msg}"
    );
    let fol = p.parent().expect("dir").join("fol");
    let deck = read_deck_with(&p, std::slice::from_ref(&fol)).expect("reads with the search path");
    assert!(deck.keywords.iter().any(|k| k.name == "ELEMENT_SOLID"));
    let mesh = sph_prepost::mesh::read_keyword_mesh_with(&p, &[fol]).expect("mesh");
    assert_eq!(mesh.elements.len(), 729);
    assert_eq!(mesh.nodes.len(), 1781);
    let set = particles(&mesh, 1);
    assert_eq!(count_part(&set, 4), 648);
    assert_eq!(count_part(&set, 5), 81);
}

#[test]
fn bird_sph_particles_with_their_mass() {
    let p = input("bird.k");
    let deck = read_deck(&p).expect("reads");
    let raw = read_sph_particles(&deck).expect("particles");
    let set = raw.into_set(|_| Some(1000.0)).expect("masses");
    assert_eq!(set.len(), 4160);
    assert!(set.parts.iter().all(|&p| p == 101));
    assert_eq!(set.ids.first(), Some(&1_000_001));
    assert_eq!(set.ids.last(), Some(&1_004_160));
    assert!(set.mass.iter().all(|&m| (m - 9.9999997e-5).abs() < 1e-12));
}

#[test]
fn isph_deck_reads_without_particles() {
    let p = input("isph.k");
    let deck = read_deck(&p).expect("reads");
    assert!(deck.keywords.iter().any(|k| k.name == "CONTROL_SPH"));
    let raw = read_sph_particles(&deck).expect("no *ELEMENT_SPH is not an error here");
    assert!(raw.ids.is_empty());
}
