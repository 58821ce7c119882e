//! LS-DYNA decks as cases: one hand-written deck that uses every keyword sph translates, written out in
//! fixed columns (values touching), free (comma) format and long format, with Fortran exponents,
//! comments inside blocks, parameters and an include; what each field becomes in the case and the model;
//! malformed decks that must be errors naming file and line; and the round trip deck → case → deck → case.

use std::path::{Path, PathBuf};

use sph_core::Model;
use sph_prepost::case::schema::*;
use sph_prepost::case::{build_model, checked_case};
use sph_prepost::keyword::{deck_to_case, write_case_deck, DeckCase, NoteKind};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-decks-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("sub")).expect("temp dir");
    d
}

/// One card: raw text (a title) or fields with their fixed widths.
enum C {
    Text(&'static str),
    Fields(Vec<&'static str>, Vec<usize>),
}

fn f10(v: &[&'static str]) -> C {
    C::Fields(v.to_vec(), vec![10; v.len()])
}

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Fixed,
    Free,
    Long,
}

fn emit(keywords: &[(&str, Vec<C>)], style: Style) -> String {
    let mut s = String::from("$ a comment before *KEYWORD\n");
    s.push_str(if style == Style::Long {
        "*KEYWORD LONG=Y\n"
    } else {
        "*KEYWORD\n"
    });
    for (kw, cards) in keywords {
        s.push_str(&format!("*{kw}\n"));
        for (k, card) in cards.iter().enumerate() {
            if k == 1 {
                s.push_str("$ a comment inside the block\n");
            }
            match card {
                C::Text(t) => s.push_str(t),
                C::Fields(v, w) => match style {
                    Style::Free => s.push_str(&v.join(",")),
                    _ => {
                        for (x, &w) in v.iter().zip(w) {
                            let w = if style == Style::Long { w.max(20) } else { w };
                            s.push_str(&format!("{x:>w$}"));
                        }
                    }
                },
            }
            s.push('\n');
        }
    }
    s.push_str("*END\nanything after *END is not read\n");
    s
}

/// The deck; `ro` of the steel is a parameter and touches the next field in fixed format.
fn keywords() -> Vec<(&'static str, Vec<C>)> {
    vec![
        ("TITLE", vec![C::Text("parser test deck")]),
        (
            "PARAMETER",
            vec![C::Fields(
                vec!["R rho", "7.8500e-9", "I ncbs", "3"],
                vec![10, 10, 10, 10],
            )],
        ),
        ("INCLUDE_PATH", vec![C::Text("sub")]),
        ("INCLUDE", vec![C::Text("nodes.k")]),
        (
            "CONTROL_SPH",
            vec![
                f10(&["&ncbs", "0", "1.0+3", "3", "200", "1", "0.0", "5.0D3"]),
                f10(&["1", "0", "0", "0", "0", "0", "0", "100"]),
                f10(&["0", "0", "0.0", "0", "0", "0"]),
            ],
        ),
        (
            "CONTROL_TERMINATION",
            vec![f10(&["2.5e-3", "100000", "0.05"])],
        ),
        ("CONTROL_TIMESTEP", vec![f10(&["0.0", "0.25"])]),
        ("CONTROL_BULK_VISCOSITY", vec![f10(&["1.0", "0.1"])]),
        ("DATABASE_BINARY_D3PLOT", vec![f10(&["1.0e-4"])]),
        ("DATABASE_GLSTAT", vec![f10(&["1.0e-5"])]),
        (
            "PART",
            vec![
                C::Text("steel"),
                f10(&["1", "1", "1", "0"]),
                C::Text("water"),
                f10(&["2", "2", "2", "2"]),
                C::Text(""),
                f10(&["3", "2", "3", "0", "1"]),
                C::Text("copper"),
                f10(&["4", "2", "4", "4"]),
                C::Text("copper with a polynomial EOS"),
                f10(&["5", "2", "5", "5"]),
            ],
        ),
        (
            "HOURGLASS",
            vec![f10(&["1", "0", "0.0", "0", "1.0", "0.1"])],
        ),
        ("MAT_ELASTIC", vec![f10(&["3", "2.7e-9", "7.0e4", "0.33"])]),
        (
            "MAT_JOHNSON_COOK",
            vec![
                f10(&["4", "8.96e-9", "4.6e4", "1.24e5", "0.34"]),
                f10(&[
                    "90.0", "292.0", "0.31", "0.025", "1.09", "1356.0", "294.0", "1.0e-3",
                ]),
                // Johnson & Cook's (1985) damage constants of OFHC copper; EFMIN 0 is the default
                f10(&[
                    "3.83e8", "-1.0+3", "3.0", "0", "0.54", "4.89", "-3.03", "0.014",
                ]),
                f10(&["1.12", "0.0", "0", "0.0"]),
            ],
        ),
        (
            "MAT_015_TITLE",
            vec![
                C::Text("second copper"),
                f10(&["5", "8.96e-9", "4.6e4"]),
                f10(&[
                    "90.0", "292.0", "0.31", "0.025", "1.09", "1356.0", "294.0", "1.0e-3",
                ]),
                f10(&["3.83e8"]),
            ],
        ),
        (
            "EOS_GRUNEISEN_TITLE",
            vec![
                C::Text("copper Hugoniot"),
                f10(&["4", "3940.0", "1.49", "0.0", "0.0", "2.0", "0.47", "0.0"]),
                f10(&["0.0"]),
            ],
        ),
        (
            "EOS_001",
            vec![
                f10(&["5", "0.0", "1.4e5", "2.0e5", "0.0", "0.5", "0.5"]),
                f10(&["0.1", "1.0"]),
            ],
        ),
        (
            "SECTION_SPH",
            vec![
                f10(&["1", "1.3", "0.5", "1.5", "0.0", "0.0", "0.0", "0"]),
                f10(&["2", "1.2"]),
            ],
        ),
        (
            "MAT_PLASTIC_KINEMATIC_TITLE",
            vec![
                C::Text("steel title"),
                f10(&["1", "&rho", "2.0000e+05", "0.3", "250.0", "1000.0", "1.0"]),
                f10(&["40.0", "5.0", "0.75"]),
            ],
        ),
        ("MAT_009", vec![f10(&["2", "1.0e-9", "-1.0e-2", "1.0e-9"])]),
        ("EOS_MURNAGHAN", vec![f10(&["2", "7.0", "2200.0"])]),
        ("SET_NODE_LIST", vec![f10(&["10"]), f10(&["1", "2", "3"])]),
        (
            "SET_NODE_LIST_GENERATE",
            vec![f10(&["11"]), f10(&["1", "4"])],
        ),
        ("SET_PART_LIST", vec![f10(&["20"]), f10(&["2"])]),
        // node 99 is no particle; set 11 holds particles 1 to 4 (NEND of the first *ELEMENT_SPH)
        ("DATABASE_HISTORY_NODE", vec![f10(&["5", "1", "99"])]),
        ("DATABASE_HISTORY_NODE_SET", vec![f10(&["11"])]),
        (
            "DEFINE_BOX",
            vec![f10(&["5", "-1.0", "0.5", "-1.0", "1.0", "-1.0", "1.0"])],
        ),
        (
            "INITIAL_VELOCITY",
            vec![f10(&["10", "0", "5"]), f10(&["1.0", "2.0", "3.0"])],
        ),
        (
            "INITIAL_VELOCITY_GENERATION",
            vec![
                f10(&["20", "1", "2.0", "0.0", "0.0", "-1.0"]),
                f10(&["0.0", "0.0", "0.0", "0.0", "0.0", "1.0"]),
            ],
        ),
        (
            "INITIAL_VELOCITY_NODE",
            vec![f10(&["4", "7.0", "8.0", "9.0"])],
        ),
        (
            "BOUNDARY_SPH_SYMMETRY_PLANE",
            vec![f10(&["0.0", "0.0", "0.0", "1.0", "0.0", "0.0"])],
        ),
        (
            "RIGIDWALL_PLANAR",
            vec![
                f10(&["0"]),
                f10(&["0.0", "-5.0", "0.0", "0.0", "-4.0", "0.0"]),
            ],
        ),
        ("LOAD_BODY_Y", vec![f10(&["7", "9.81"])]),
        (
            "DEFINE_CURVE",
            vec![
                f10(&["7", "0", "2.0", "1.0", "0.0", "0.0"]),
                C::Fields(vec!["0.0", "0.0"], vec![20, 20]),
                C::Fields(vec!["1.0", "1.0"], vec![20, 20]),
            ],
        ),
        (
            "ELEMENT_SPH",
            vec![
                C::Fields(vec!["1", "1", "0.5", "3"], vec![8, 8, 16, 8]),
                C::Fields(vec!["4", "1", "-0.25"], vec![8, 8, 16]),
                C::Fields(vec!["5", "2", "1.0e-3"], vec![8, 8, 16]),
                C::Fields(vec!["6", "2", "1.0e-3"], vec![8, 8, 16]),
                C::Fields(vec!["7", "4", "1.0e-9"], vec![8, 8, 16]),
                C::Fields(vec!["8", "5", "1.0e-9"], vec![8, 8, 16]),
            ],
        ),
        (
            "ELEMENT_SPH_VOLUME",
            vec![C::Fields(vec!["9", "3", "2.0e-2"], vec![8, 8, 16])],
        ),
    ]
}

fn nodes() -> Vec<(&'static str, Vec<C>)> {
    let n = |v: &[&'static str]| C::Fields(v.to_vec(), vec![8, 16, 16, 16, 8]);
    vec![(
        "NODE",
        vec![
            n(&["1", "0.0", "0.0", "0.0", "1"]),
            n(&["2", "1.0", "0.0", "0.0", "4"]),
            n(&["3", "0.0", "1.0", "0.0"]),
            n(&["4", "1.0", "1.0", "0.0", "7"]),
            n(&["5", "0.0", "0.0", "3.0"]),
            n(&["6", "1.0", "0.0", "3.0"]),
            n(&["7", "5.0", "0.0", "0.0"]),
            n(&["8", "5.0", "1.0", "0.0"]),
            n(&["9", "5.0", "2.0", "0.0"]),
        ],
    )]
}

fn write_deck(d: &Path, style: Style) -> PathBuf {
    let path = d.join("deck.k");
    std::fs::write(&path, emit(&keywords(), style)).expect("deck");
    std::fs::write(d.join("sub").join("nodes.k"), emit(&nodes(), style)).expect("nodes");
    path
}

fn model(dc: &DeckCase, path: &Path) -> Model<3> {
    let loaded = checked_case(dc.case.clone(), path).expect("case checks");
    build_model::<3>(&loaded).expect("model").model
}

#[test]
fn every_translated_keyword_in_fixed_free_and_long_format() {
    let mut first: Option<Case> = None;
    for (style, name) in [
        (Style::Fixed, "fixed"),
        (Style::Free, "free"),
        (Style::Long, "long"),
    ] {
        let d = dir(name);
        let path = write_deck(&d, style);
        let dc = deck_to_case(&path, None).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            !dc.has(NoteKind::Unsupported) && !dc.has(NoteKind::Fatal),
            "{name}: {:?}",
            dc.report(&[NoteKind::Unsupported, NoteKind::Fatal])
        );
        let c = &dc.case;
        assert_eq!(c.title, "parser test deck");
        let k = &c.control;
        assert_eq!((k.ncbs, k.idim, k.nnei, k.iform, k.cont), (3, 3, 200, 1, 1));
        assert_eq!((k.death_time, k.maxvel, k.start), (1000.0, 5000.0, 0.0));
        assert_eq!((k.end_time, k.dtmin, k.tssfac), (2.5e-3, 0.05, 0.25));
        assert_eq!(k.end_cycle, 100_000);
        assert_eq!((k.viscosity.q1, k.viscosity.q2), (1.0, 0.1));
        assert_eq!(c.output.interval, Some(1e-4));
        assert_eq!(c.output.history_interval, 1e-5);
        assert_eq!(
            c.output.history_particles,
            vec![5, 1, 2, 3, 4],
            "each once, in the deck's order"
        );
        assert!(
            dc.report(&[NoteKind::Ignored])
                .iter()
                .any(|l| l.contains("DATABASE_HISTORY_NODE")
                    && l.contains("node 99 holds no SPH particle")),
            "{:?}",
            dc.report(&[NoteKind::Ignored])
        );
        assert_eq!(k.gravity, vec![0.0, -9.81, 0.0]);
        assert_eq!(
            k.gravity_curve,
            vec![[0.0, 0.0], [2.0, 1.0]],
            "SFA scales time"
        );
        assert_eq!(c.parts.len(), 5);
        assert_eq!(c.parts[2].name, "", "a blank heading");
        assert_eq!(
            c.parts[2].material,
            MaterialSpec::Elastic(ElasticSpec {
                ro: 2.7e-9,
                e: 7e4,
                pr: 0.33
            })
        );
        let jc = |pc: f64, spall: f64, d: [f64; 5]| {
            MaterialSpec::JohnsonCook(JohnsonCookSpec {
                ro: 8.96e-9,
                g: 4.6e4,
                e: if spall > 0.0 { 1.24e5 } else { 0.0 },
                pr: if spall > 0.0 { 0.34 } else { 0.0 },
                a: 90.0,
                b: 292.0,
                n: 0.31,
                c: 0.025,
                m: 1.09,
                tm: 1356.0,
                tr: 294.0,
                epso: 1e-3,
                cp: 3.83e8,
                pc,
                spall,
                d1: d[0],
                d2: d[1],
                d3: d[2],
                d4: d[3],
                d5: d[4],
                efmin: 1e-6,
            })
        };
        assert_eq!(
            c.parts[3].material,
            jc(-1e3, 3.0, [0.54, 4.89, -3.03, 0.014, 1.12])
        );
        assert_eq!(
            c.parts[4].material,
            jc(-1e20, 0.0, [0.0; 5]),
            "PC 0 is no cut-off"
        );
        assert_eq!(
            c.parts[3].eos,
            Some(EosSpec::Gruneisen(GruneisenSpec {
                c: 3940.0,
                s1: 1.49,
                s2: 0.0,
                s3: 0.0,
                gamma0: 2.0,
                a: 0.47,
                e0: 0.0,
                v0: 1.0
            })),
            "V0 0 is 1"
        );
        assert_eq!(
            c.parts[4].eos,
            Some(EosSpec::LinearPolynomial(LinearPolynomialSpec {
                c0: 0.0,
                c1: 1.4e5,
                c2: 2e5,
                c3: 0.0,
                c4: 0.5,
                c5: 0.5,
                c6: 0.0,
                e0: 0.1,
                v0: 1.0
            }))
        );
        let (steel, water) = (&c.parts[0], &c.parts[1]);
        assert_eq!((steel.id, steel.name.as_str()), (1, "steel"));
        assert_eq!(
            (steel.section.cslh, steel.section.hmin, steel.section.hmax),
            (1.3, 0.5, 1.5)
        );
        assert_eq!(
            (water.section.cslh, water.section.hmin, water.section.hmax),
            (1.2, 0.2, 2.0),
            "blank fields take LS-DYNA's defaults"
        );
        assert_eq!(
            steel.material,
            MaterialSpec::PlasticKinematic(PlasticKinematicSpec {
                ro: 7.85e-9,
                e: 2e5,
                pr: 0.3,
                sigy: 250.0,
                etan: 1000.0,
                beta: 1.0,
                src: 40.0,
                srp: 5.0,
                fs: 0.75,
            })
        );
        assert_eq!(steel.eos, None);
        assert_eq!(
            water.material,
            MaterialSpec::Null(NullSpec {
                ro: 1e-9,
                pc: -1e-2,
                mu: 1e-9
            })
        );
        assert_eq!(
            water.eos,
            Some(EosSpec::Murnaghan(MurnaghanSpec {
                gamma: 7.0,
                k0: Some(2200.0),
                c0: None
            }))
        );
        assert_eq!(
            c.boundaries,
            vec![
                BoundarySpec::SymmetryPlane(SymmetryPlaneSpec {
                    tail: vec![0.0; 3],
                    head: vec![1.0, 0.0, 0.0],
                    no_slip: false,
                    velocity: None,
                }),
                BoundarySpec::RigidWall(SymmetryPlaneSpec {
                    tail: vec![0.0, -5.0, 0.0],
                    head: vec![0.0, -4.0, 0.0],
                    no_slip: false,
                    velocity: None,
                }),
            ]
        );
        assert_eq!(dc.particle_counts.values().sum::<usize>(), 9);
        // the particles, with NEND, a volume, TC codes and the three initial-velocity keywords
        let m = model(&dc, &path);
        let p = &m.particles;
        let at = |id: u64| p.id.iter().position(|&i| i == id).expect("particle");
        let mass: Vec<f64> = (1..=6).map(|id| p.mass[at(id)]).collect();
        assert_eq!(mass, vec![0.5, 0.5, 0.5, 0.25 * 7.85e-9, 1e-3, 1e-3]);
        assert_eq!(
            p.mass[at(9)],
            2e-2 * 2.7e-9,
            "*ELEMENT_SPH_VOLUME gives a volume"
        );
        let v = |id: u64| {
            let k = at(id);
            [p.v[k][0], p.v[k][1], p.v[k][2]]
        };
        assert_eq!(v(1), [1.0, 2.0, 3.0], "node set and box");
        assert_eq!(v(2), [0.0; 3], "outside the box");
        assert_eq!(v(3), [1.0, 2.0, 3.0]);
        assert_eq!(v(4), [7.0, 8.0, 9.0], "*INITIAL_VELOCITY_NODE");
        assert_eq!(v(5), [0.0, 0.0, -1.0], "on the rotation axis");
        assert_eq!(v(6), [0.0, 2.0, -1.0], "ω × r about z");
        let tc: Vec<u8> = (1..=6).map(|id| p.constraint[at(id)]).collect();
        assert_eq!(tc, vec![1, 3, 0, 7, 0, 0], "TC 1 = x, 4 = x+y, 7 = all");
        let h0 = 1.3 * (0.5f64 / 7.85e-9).cbrt();
        assert!(
            (p.h[at(1)] / h0 - 1.0).abs() < 1e-14,
            "h0 = CSLH (m/ρ)^(1/3)"
        );
        let mut same = c.clone();
        match &first {
            None => first = Some(same),
            Some(f) => {
                same.title.clone_from(&f.title);
                assert_eq!(&same, f, "{name} format gives another case");
            }
        }
    }
}

fn expect_error(name: &str, deck: &str, line: usize, needle: &str) {
    let d = dir(name);
    let path = d.join(format!("{name}.k"));
    std::fs::write(&path, deck).expect("deck");
    let e = deck_to_case(&path, None)
        .err()
        .unwrap_or_else(|| panic!("{name}: accepted"))
        .to_string();
    assert!(
        e.contains(&format!("{name}.k:{line}")) && e.contains(needle),
        "{name}: `{e}`"
    );
}

const BASE: &str = "*KEYWORD\n*CONTROL_TERMINATION\n      1e-3\n*PART\nbar\n         1         1         1\n*SECTION_SPH\n         1\n*MAT_ELASTIC\n         1    7.8e-9    2.0e+5       0.3\n*NODE\n       1             0.0             0.0             0.0\n";

#[test]
fn malformed_decks_name_file_and_line() {
    expect_error(
        "letter",
        &format!("{BASE}*ELEMENT_SPH\n       1       1         1.0x\n"),
        14,
        "MASS",
    );
    expect_error(
        "unknown_part",
        &format!("{BASE}*ELEMENT_SPH\n       1       9             1.0\n"),
        14,
        "part 9",
    );
    expect_error(
        "missing_include",
        &format!("{BASE}*INCLUDE\nnot_there.k\n"),
        14,
        "not_there.k",
    );
    expect_error(
        "short_card",
        &format!(
            "{BASE}*ELEMENT_SPH\n       1       1             1.0\n*RIGIDWALL_PLANAR\n         0\n"
        ),
        15,
        "card 2",
    );
    expect_error(
        "parameter",
        &format!("{BASE}*ELEMENT_SPH\n       1       1           &mass\n"),
        14,
        "&mass",
    );
    expect_error(
        "no_node",
        &format!("{BASE}*ELEMENT_SPH\n       2       1             1.0\n"),
        14,
        "no *NODE",
    );
    expect_error(
        "zero_mass",
        &format!("{BASE}*ELEMENT_SPH\n       1       1             0.0\n"),
        14,
        "MASS is 0",
    );
    expect_error(
        "negative_density",
        &format!(
            "{}*ELEMENT_SPH\n       1       1             1.0\n",
            BASE.replace("    7.8e-9", "   -7.8e-9")
        ),
        10,
        "RO = -",
    );
    expect_error(
        "jc_short",
        &format!("{BASE}*ELEMENT_SPH\n       1       1             1.0\n*MAT_JOHNSON_COOK\n         2    8.9e-9\n"),
        15,
        "card",
    );
}

#[test]
fn what_sph_does_not_have_is_listed_by_kind() {
    let d = dir("kinds");
    let path = d.join("kinds.k");
    let deck = format!(
        "{BASE}*ELEMENT_SPH\n       1       1             1.0\n*ELEMENT_SHELL\n       1       2       1       1       1       1\n\
         *CONTACT_AUTOMATIC_SINGLE_SURFACE\n         0\n*DATABASE_MATSUM\n   1.0e-5\n*CONTROL_SPH\n         1         0       0.0         3       150         9\n\n         0         0       0.0         0         0         1\n\n"
    );
    std::fs::write(&path, deck).expect("deck");
    let dc = deck_to_case(&path, None).expect("translates");
    let kind = |kw: &str| {
        dc.notes
            .iter()
            .find(|n| n.keyword == kw)
            .map(|n| (n.kind, n.line))
    };
    assert_eq!(kind("ELEMENT_SHELL"), Some((NoteKind::Ignored, 15)));
    assert_eq!(
        kind("CONTACT_AUTOMATIC_SINGLE_SURFACE"),
        Some((NoteKind::Unsupported, 17))
    );
    assert_eq!(kind("DATABASE_MATSUM"), Some((NoteKind::Ignored, 19)));
    assert_eq!(kind("CONTROL_SPH"), Some((NoteKind::Fatal, 22)), "FORM 9");
    // a blank card 2 still counts: ISHIFT is read from card 3
    assert!(
        dc.notes
            .iter()
            .any(|n| n.line == 24 && n.kind == NoteKind::Unsupported && n.what.contains("ISHIFT")),
        "{:?}",
        dc.notes
    );
    let report = dc.report(&[NoteKind::Fatal, NoteKind::Unsupported, NoteKind::Ignored]);
    assert!(
        report[0].starts_with("[cannot run] *CONTROL_SPH at"),
        "{report:?}"
    );
}

#[test]
fn deck_case_deck_case_gives_the_same_model() {
    let d = dir("roundtrip");
    let path = write_deck(&d, Style::Fixed);
    let dc1 = deck_to_case(&path, None).expect("deck 1");
    let loaded1 = checked_case(dc1.case.clone(), &path).expect("case 1");
    let m1 = build_model::<3>(&loaded1).expect("model 1").model;
    let deck2 = d.join("deck2.k");
    let warnings = write_case_deck(&deck2, &path, &loaded1.case, &m1).expect("deck 2");
    assert!(warnings.is_empty(), "{warnings:?}");
    let dc2 = deck_to_case(&deck2, None).expect("deck 2 reads");
    assert!(
        dc2.notes.is_empty(),
        "{:?}",
        dc2.report(&[NoteKind::Ignored])
    );
    let loaded2 = checked_case(dc2.case.clone(), &deck2).expect("case 2");
    let m2 = build_model::<3>(&loaded2).expect("model 2").model;
    // the cases differ only in the file the particles come from (and the wall's tail and head, which
    // stay the same points)
    let mut c2 = loaded2.case.clone();
    for (a, b) in c2.parts.iter_mut().zip(&loaded1.case.parts) {
        a.geometry = b.geometry.clone();
    }
    assert_eq!(c2, loaded1.case);
    let (p1, p2) = (&m1.particles, &m2.particles);
    assert_eq!(p1.id, p2.id);
    assert_eq!(p1.part, p2.part);
    assert_eq!(p1.x, p2.x);
    assert_eq!(p1.v, p2.v);
    assert_eq!(p1.mass, p2.mass);
    assert_eq!(p1.h, p2.h);
    assert_eq!(p1.e, p2.e);
    assert_eq!(p1.constraint, p2.constraint);
    assert_eq!(format!("{:?}", m1.control), format!("{:?}", m2.control));
    assert_eq!(format!("{:?}", m1.planes), format!("{:?}", m2.planes));
    assert_eq!(m1.gravity, m2.gravity);
    assert_eq!(m1.gravity_curve, m2.gravity_curve);
}
