//! The cell list's lists against the brute-force oracle, coded rows, exact bits, slabs.

use super::cells::{gather, CellList, Scratch, BLOCK, MASK_RUN, WAVE};
use super::coded::Rows;
use super::coded::{NeighbourList, RowBuf, ROW_BUF};
use super::exact::Within;
use super::oracle::{brute_force, brute_force_with_skin};
use crate::types::Vector;

use proptest::prelude::*;

fn check<const D: usize>(x: &[Vector<D>], h: &[f64]) {
    let mut cl = CellList::<D>::new();
    cl.build_all(x, h, 2.0, x.len());
    let mut filtered = CellList::<D>::new();
    filtered.build(x, h, 2.0, x.len(), |i, j| !(i + j).is_multiple_of(3));
    for i in 0..x.len() {
        let mut got = cl.list.of(i).to_vec();
        got.sort_unstable();
        let expected = brute_force(x, h, 2.0, i);
        assert_eq!(got, expected, "particle {i}");
        let mut got = filtered.list.of(i).to_vec();
        got.sort_unstable();
        let kept: Vec<u32> = expected
            .into_iter()
            .filter(|&j| !(i + j as usize).is_multiple_of(3))
            .collect();
        assert_eq!(got, kept, "particle {i}, filtered");
    }
}

/// The rows of `list`, decoded.
fn rows_of(list: &NeighbourList) -> Vec<Vec<u32>> {
    (0..list.len()).map(|i| list.of(i)).collect()
}

/// The lists joined wave by wave equal the lists appended one particle after another, for sizes of one
/// partial block up to several waves with a partial last block, and reused scratch of another size, in
/// parallel and on one thread.
#[test]
fn gathered_lists_join_every_wave_in_order() {
    let fill = |i: usize, buf: &mut Vec<u32>| {
        for k in 0..(i * 7 + 3) % 11 {
            buf.push((i * 13 + k) as u32);
        }
    };
    let mut scratch = Scratch::default();
    let mut counts = Vec::new();
    for (n, serial) in [
        0,
        1,
        700,
        BLOCK * WAVE,
        3 * BLOCK * WAVE + 2 * BLOCK + 17,
        5000,
    ]
    .into_iter()
    .flat_map(|n| [(n, false), (n, true)])
    {
        let mut out = NeighbourList::default();
        gather(&mut scratch, &mut counts, (n, serial), &mut out, fill);
        let expected: Vec<Vec<u32>> = (0..n)
            .map(|i| {
                let mut row = Vec::new();
                fill(i, &mut row);
                row
            })
            .collect();
        assert_eq!(out.len(), n);
        assert_eq!(rows_of(&out), expected, "{n} particles");
        assert_eq!(out.pairs(), expected.iter().map(Vec::len).sum::<usize>());
        for (i, row) in expected.iter().enumerate() {
            assert_eq!(out.count(i), row.len(), "{n} particles, row {i}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any indices come back as they went in: differences of every size either way, indices whose
    /// halves look like the code of a far index, the largest indices, rows longer than a buffer.
    #[test]
    fn coded_rows_decode_to_their_indices(
        rows in proptest::collection::vec(
            proptest::collection::vec(
                prop_oneof![
                    0u32..70_000,
                    any::<u32>(),
                    Just(0x8000u32),
                    Just(0x8000_8000u32),
                    Just(u32::MAX),
                ],
                0..300,
            ),
            1..40,
        )
    ) {
        let mut scratch = Scratch::default();
        let mut counts = Vec::new();
        let mut out = NeighbourList::default();
        gather(&mut scratch, &mut counts, (rows.len(), false), &mut out, |i, buf| {
            buf.extend_from_slice(&rows[i]);
        });
        prop_assert_eq!(rows_of(&out), rows.clone());
        for (i, row) in rows.iter().enumerate() {
            prop_assert_eq!(out.count(i), row.len());
        }
        prop_assert_eq!(out.pairs(), rows.iter().map(Vec::len).sum::<usize>());
    }
}

/// Slabs cover the particles in order, are at least the minimum size (but the last), and keep every
/// pair (i < j) within a slab or two neighbouring ones; a cell-ordered cloud gives many, a shuffled
/// one few.
#[test]
fn slabs_keep_every_pair_within_two_neighbouring_slabs() {
    let mut s = 5;
    let x: Vec<Vector<3>> = (0..4000)
        .map(|_| Vector::<3>::new(lcg(&mut s), lcg(&mut s), 0.2 * lcg(&mut s)))
        .collect();
    let h = vec![0.02; x.len()];
    let mut cl = CellList::<3>::new();
    cl.build_all(&x, &h, 2.0, x.len());
    let order: Vec<usize> = cl.cell_order().iter().map(|&k| k as usize).collect();
    let sorted: Vec<Vector<3>> = order.iter().map(|&k| x[k]).collect();
    let mut out = Vec::new();
    for (cloud, many) in [(&x, false), (&sorted, true)] {
        let mut cl = CellList::<3>::new();
        cl.build_all(cloud, &h, 2.0, cloud.len());
        // the last 500 are not query-side reals (as ghosts would be)
        let n = cloud.len() - 500;
        for min_size in [1, 50, 400] {
            cl.list.slabs(n, min_size, &mut out);
            assert_eq!(out.first(), Some(&0));
            assert_eq!(out.last(), Some(&n));
            let slab_of = |i: usize| out.partition_point(|&b| b <= i) - 1;
            for s in 0..out.len() - 1 {
                assert!(out[s] < out[s + 1]);
                assert!(out[s + 1] - out[s] >= min_size || out[s + 1] == n);
            }
            for i in 0..n {
                for j in cl.list.of(i) {
                    let j = j as usize;
                    if j > i && j < n {
                        let (si, sj) = (slab_of(i), slab_of(j));
                        assert!(sj == si || sj == si + 1, "pair {i} {j}: slabs {si} {sj}");
                    }
                }
            }
            if min_size == 50 {
                let slabs = out.len() - 1;
                assert_eq!(slabs > 5, many, "{slabs} slabs");
            }
        }
    }
    let empty = NeighbourList::default();
    empty.slabs(0, 10, &mut out);
    assert_eq!(out, vec![0]);
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn particles_exactly_on_cell_faces() {
    // a lattice whose spacing equals the cell size: every particle sits on a face
    let mut x = Vec::new();
    for i in 0..6 {
        for j in 0..6 {
            x.push(Vector::<2>::new(i as f64 * 0.2, j as f64 * 0.2));
        }
    }
    let h = vec![0.1; x.len()];
    check(&x, &h);
    let h2: Vec<f64> = (0..x.len()).map(|k| 0.1 + 0.05 * (k % 3) as f64).collect();
    check(&x, &h2);
}

#[test]
fn clustered_cloud_3d() {
    let mut s = 7;
    let mut x = Vec::new();
    for c in 0..4 {
        let centre = Vector::<3>::new(c as f64, 0.5 * c as f64, 0.0);
        for _ in 0..60 {
            x.push(centre + Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.1);
        }
    }
    let h: Vec<f64> = (0..x.len()).map(|_| 0.02 + 0.05 * lcg(&mut s)).collect();
    check(&x, &h);
}

/// Half lists of particles numbered in cell order, of which the search skips the rows of cells that hold
/// only lower indices: what the brute force lists from a higher index, in 2-D and 3-D, with a skin or
/// without, with some particles out of order (as they move between two sorts) and the last ones not
/// query particles (as ghosts).
#[test]
fn half_lists_of_cell_ordered_particles_list_every_higher_neighbour() {
    fn run<const D: usize>(seed: u64) {
        let mut s = seed;
        let x: Vec<Vector<D>> = (0..1500)
            .map(|_| Vector::<D>::from_fn(|a, _| (if a == 2 { 0.3 } else { 1.0 }) * lcg(&mut s)))
            .collect();
        let h: Vec<f64> = (0..x.len()).map(|_| 0.015 + 0.02 * lcg(&mut s)).collect();
        let mut cl = CellList::<D>::new();
        cl.build_all(&x, &h, 2.0, x.len());
        let mut order: Vec<usize> = cl.cell_order().iter().map(|&k| k as usize).collect();
        let len = order.len();
        for k in (0..len).step_by(97) {
            order.swap(k, (k * 31 + 7) % len);
        }
        let xs: Vec<Vector<D>> = order.iter().map(|&k| x[k]).collect();
        let hs: Vec<f64> = order.iter().map(|&k| h[k]).collect();
        let n_query = xs.len() - 100;
        for skin in [0.0, 0.01] {
            let mut cl = CellList::<D>::new();
            cl.set_skin(skin);
            cl.set_half(true);
            cl.build_all(&xs, &hs, 2.0, n_query);
            let built = cl.built_lists();
            for i in 0..n_query {
                let mut got = built.of(i).to_vec();
                got.sort_unstable();
                let want: Vec<u32> = brute_force_with_skin(&xs, &hs, 2.0, skin, i)
                    .into_iter()
                    .filter(|&j| j as usize > i)
                    .collect();
                assert_eq!(got, want, "{D}-D, skin {skin}, particle {i}");
            }
        }
    }
    run::<2>(3);
    run::<3>(4);
}

#[test]
fn a_skin_lists_the_pairs_within_the_range_plus_the_skin() {
    let mut s = 11;
    let x: Vec<Vector<3>> = (0..300)
        .map(|_| Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)))
        .collect();
    let h: Vec<f64> = (0..x.len()).map(|_| 0.04 + 0.03 * lcg(&mut s)).collect();
    // the last 40 are not query particles (as ghosts): half lists keep them whatever their index
    let n_query = x.len() - 40;
    let listed = |half: bool, i: usize, j: u32| !half || j as usize > i;
    for half in [false, true] {
        for skin in [0.0, 0.013, 0.2] {
            let mut cl = CellList::<3>::new();
            cl.set_skin(skin);
            cl.set_half(half);
            cl.build_all(&x, &h, 2.0, n_query);
            assert_eq!(cl.is_half(), half);
            let built = cl.built_lists();
            for i in 0..n_query {
                let mut got = built.of(i).to_vec();
                got.sort_unstable();
                let want: Vec<u32> = brute_force_with_skin(&x, &h, 2.0, skin, i)
                    .into_iter()
                    .filter(|&j| listed(half, i, j))
                    .collect();
                assert_eq!(got, want, "skin {skin}, half {half}, particle {i}");
            }
            // the particles move by less than half the skin, some are excluded: the refined lists are
            // the exact lists of the new positions
            let moved: Vec<Vector<3>> = x
                .iter()
                .map(|p| {
                    p + Vector::<3>::new(lcg(&mut s) - 0.5, lcg(&mut s) - 0.5, lcg(&mut s) - 0.5)
                        * skin
                        * 0.5
                })
                .collect();
            let interacts: Vec<bool> = (0..x.len()).map(|j| j % 7 != 3).collect();
            cl.refine(&moved, &h, 2.0, &interacts);
            if skin > 0.0 {
                for i in 0..n_query {
                    let mut got = cl.exact().of(i);
                    got.sort_unstable();
                    let want: Vec<u32> = brute_force(&moved, &h, 2.0, i)
                        .into_iter()
                        .filter(|&j| interacts[j as usize] && listed(half, i, j))
                        .collect();
                    assert_eq!(got, want, "skin {skin}, half {half}, particle {i}, refined");
                }
            }
        }
    }
}

/// The exact lists' rows are the Verlet rows' candidates within the support, in the Verlet order, with
/// counts and a total to match: rows that start and end inside a word, span words, are empty, or lie
/// across the runs of words the refinement fills in parallel.
#[test]
fn exact_rows_are_the_verlet_rows_filtered_in_order() {
    let mut s = 3;
    // every 97th particle far from the others with a small h (empty rows), most with a few dozen
    // candidates
    let x: Vec<Vector<3>> = (0..3000)
        .map(|k| {
            let p = Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s));
            if k % 97 == 0 {
                p.add_scalar(10.0)
            } else {
                p
            }
        })
        .collect();
    let h: Vec<f64> = (0..x.len())
        .map(|k| {
            if k % 97 == 0 {
                1e-4
            } else {
                0.05 + 0.03 * lcg(&mut s)
            }
        })
        .collect();
    let interacts: Vec<bool> = (0..x.len()).map(|j| j % 11 != 5).collect();
    let n_query = x.len() - 100;
    for half in [false, true] {
        let mut cl = CellList::<3>::new();
        cl.set_skin(0.03);
        cl.set_half(half);
        cl.build_all(&x, &h, 2.0, n_query);
        assert!(cl.exact().is_empty(), "no exact lists before a refinement");
        let moved: Vec<Vector<3>> = x
            .iter()
            .map(|p| p + Vector::<3>::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.01)
            .collect();
        cl.refine(&moved, &h, 2.0, &interacts);
        let verlet = cl.candidates().expect("lists with a skin");
        assert!(
            verlet.pairs() > 2 * MASK_RUN * 64,
            "{} candidates",
            verlet.pairs()
        );
        let exact = cl.exact();
        assert_eq!(exact.len(), n_query);
        let within = Within::new(2.0, &interacts);
        let mut total = 0;
        let mut empty = 0;
        for i in 0..n_query {
            let want: Vec<u32> = verlet
                .of(i)
                .iter()
                .copied()
                .filter(|&j| within.test((&moved, &h), &moved[i], h[i], j as usize).2)
                .collect();
            assert_eq!(exact.of(i), want, "half {half}, particle {i}");
            assert_eq!(exact.count(i), want.len(), "half {half}, particle {i}");
            total += want.len();
            empty += want.is_empty() as usize;
        }
        assert_eq!(exact.pairs(), total);
        assert!(empty > 10 && total > 0, "{empty} empty rows");
        // freeing the bits leaves no rows, as a build does until its refinement
        cl.free_exact_lists();
        assert!(cl.exact().is_empty());
    }
    // without a skin the built lists are the exact ones
    let mut cl = CellList::<3>::new();
    cl.build_all(&x, &h, 2.0, n_query);
    let exact = cl.exact();
    for i in 0..n_query {
        let got = exact.of(i);
        assert_eq!(got, cl.list.of(i), "particle {i}");
        assert_eq!(exact.count(i), got.len());
    }
    assert_eq!(exact.pairs(), cl.list.pairs());
}

/// Particles numbered in no spatial order list neighbours tens of thousands of indices away (coded in
/// full): the exact rows are still the Verlet rows filtered in order, across the refinement's runs.
#[test]
fn exact_rows_of_far_indices_are_the_verlet_rows_filtered_in_order() {
    let (side, mut s) = (300, 17);
    let n = side * side;
    // the lattice sites shuffled: neighbours in space are far apart in index
    let mut sites: Vec<usize> = (0..n).collect();
    for k in (1..n).rev() {
        sites.swap(k, (lcg(&mut s) * (k + 1) as f64) as usize);
    }
    let x: Vec<Vector<2>> = sites
        .iter()
        .map(|&site| {
            Vector::<2>::new(
                (site % side) as f64 + 0.2 * lcg(&mut s),
                (site / side) as f64 + 0.2 * lcg(&mut s),
            )
        })
        .collect();
    let h = vec![1.2; n];
    let interacts: Vec<bool> = (0..n).map(|j| j % 13 != 4).collect();
    for half in [false, true] {
        let mut cl = CellList::<2>::new();
        cl.set_skin(0.3);
        cl.set_half(half);
        cl.build_all(&x, &h, 2.0, n);
        let moved: Vec<Vector<2>> = x
            .iter()
            .map(|p| p + Vector::<2>::new(lcg(&mut s) - 0.5, lcg(&mut s) - 0.5) * 0.1)
            .collect();
        cl.refine(&moved, &h, 2.0, &interacts);
        let verlet = cl.candidates().expect("lists with a skin");
        assert!(
            verlet.codes.len() > verlet.pairs() + verlet.pairs() / 4,
            "many indices are coded in full"
        );
        assert!(verlet.codes.len() > 8 * MASK_RUN * 64);
        let (exact, within) = (cl.exact(), Within::new(2.0, &interacts));
        let mut total = 0;
        for i in 0..n {
            let want: Vec<u32> = verlet
                .of(i)
                .into_iter()
                .filter(|&j| within.test((&moved, &h), &moved[i], h[i], j as usize).2)
                .collect();
            assert_eq!(exact.of(i), want, "half {half}, particle {i}");
            assert_eq!(exact.count(i), want.len());
            total += want.len();
            if i % 997 == 0 {
                let mut all = verlet.of(i);
                all.sort_unstable();
                let listed: Vec<u32> = brute_force_with_skin(&x, &h, 2.0, 0.3, i)
                    .into_iter()
                    .filter(|&j| !half || j as usize > i)
                    .collect();
                assert_eq!(all, listed, "half {half}, particle {i}");
            }
        }
        assert_eq!(exact.pairs(), total);
    }
}

/// A row with more neighbours than a [`RowBuf`] holds comes in several pieces, which join to the row.
#[test]
fn long_exact_rows_come_in_pieces() {
    let x: Vec<Vector<1>> = (0..1500).map(|k| Vector::<1>::new(k as f64)).collect();
    let h = vec![500.0; x.len()];
    let interacts: Vec<bool> = (0..x.len()).map(|j| j % 5 != 2).collect();
    let mut cl = CellList::<1>::new();
    cl.set_skin(40.0);
    cl.build_all(&x, &h, 2.0, x.len());
    cl.refine(&x, &h, 2.0, &interacts);
    let exact = cl.exact();
    let mut buf = RowBuf::default();
    for i in [0, 1, 700, 1499] {
        let want: Vec<u32> = brute_force(&x, &h, 2.0, i)
            .into_iter()
            .filter(|&j| interacts[j as usize])
            .collect();
        assert!(want.len() > 2 * ROW_BUF);
        let mut pieces = Vec::new();
        let mut cursor = exact.start(i);
        while let Some(row) = exact.next_chunk(&mut cursor, &mut buf) {
            pieces.push(row.to_vec());
        }
        assert!(pieces.len() >= 3, "{} pieces", pieces.len());
        let mut got = pieces.concat();
        got.sort_unstable();
        assert_eq!(got, want, "particle {i}");
    }
}

#[test]
fn query_subset_and_filter() {
    let x: Vec<Vector<1>> = (0..20).map(|i| Vector::<1>::new(i as f64 * 0.1)).collect();
    let h = vec![0.11; 20];
    let mut cl = CellList::<1>::new();
    cl.build(&x, &h, 2.0, 5, |_, j| j % 2 == 0);
    assert_eq!(cl.list.len(), 5);
    assert_eq!(cl.list.of(2), &[0, 4]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn same_pairs_as_brute_force_random(
        pts in proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.01..0.15f64), 1..120)
    ) {
        let x: Vec<Vector<2>> = pts.iter().map(|p| Vector::<2>::new(p.0, p.1)).collect();
        let h: Vec<f64> = pts.iter().map(|p| p.2).collect();
        check(&x, &h);
    }

    #[test]
    fn same_pairs_as_brute_force_perturbed_lattice(
        jitter in proptest::collection::vec((-0.3..0.3f64, -0.3..0.3f64, -0.3..0.3f64), 64)
    ) {
        let mut x = Vec::new();
        for (k, j) in jitter.iter().enumerate() {
            let (a, b, c) = (k % 4, (k / 4) % 4, k / 16);
            x.push(Vector::<3>::new(
                (a as f64 + j.0) * 0.1, (b as f64 + j.1) * 0.1, (c as f64 + j.2) * 0.1));
        }
        let h = vec![0.06; x.len()];
        check(&x, &h);
    }
}
