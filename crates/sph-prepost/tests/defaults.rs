//! LS-DYNA's defaults from both sides: a deck whose fields are blank and a case that leaves the keys out
//! resolve to the same controls and section, and both to `sph_core::defaults`.

use std::path::Path;

use sph_core::defaults;
use sph_prepost::case::parse_case;
use sph_prepost::keyword::deck_to_case;

/// A deck of one SPH particle whose `*CONTROL_SPH`, `*SECTION_SPH` and `*CONTROL_BULK_VISCOSITY` cards
/// are present with every field blank (0).
const BLANK_DECK: &str = "*KEYWORD
*CONTROL_SPH
         0         0       0.0         0         0         0       0.0       0.0
*CONTROL_TERMINATION
      1e-3
*CONTROL_TIMESTEP
       0.0       0.0
*PART
water
         1         1         1         1
*SECTION_SPH
         1       0.0       0.0       0.0       0.0       0.0       0.0
*MAT_NULL
         1    1000.0
*EOS_MURNAGHAN
         1       7.0    2.2e+9
*NODE
       1             0.0             0.0             0.0
*ELEMENT_SPH
       1       1         1.0
*END
";

/// The same model as a case file that leaves every control and section key out.
const BARE_CASE: &str = r#"{ "schema_version": 1, "control": { "idim": 3, "end_time": 1e-3 },
  "parts": [ { "id": 1, "geometry": { "box": { "min": [0, 0, 0], "max": [1, 1, 1], "spacing": 1.0 } },
    "material": { "model": "null", "ro": 1000.0 }, "eos": { "model": "murnaghan", "gamma": 7.0, "c0": 1.0 } } ] }"#;

#[test]
fn a_blank_deck_and_a_bare_case_take_the_same_defaults() {
    let dir = std::env::temp_dir().join(format!("sph-defaults-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("blank.k");
    std::fs::write(&path, BLANK_DECK).expect("deck written");
    let deck = deck_to_case(&path, None).expect("the deck translates").case;
    let case = parse_case(BARE_CASE, Path::new("bare.json")).expect("the case parses");
    let _ = std::fs::remove_dir_all(&dir);

    for (side, c) in [("deck", &deck.control), ("case", &case.control)] {
        assert_eq!(c.maxvel, defaults::MAXV, "{side}: MAXV");
        assert_eq!(c.maxvel, 1e15, "{side}: the manual's MAXV");
        assert_eq!(c.death_time, defaults::DEATH_TIME, "{side}: DT");
        assert_eq!(c.ncbs, defaults::NCBS, "{side}: NCBS");
        assert_eq!(c.nnei, defaults::NNEI, "{side}: NNEI");
        assert_eq!(c.iform, defaults::IFORM, "{side}: IFORM");
        assert_eq!(c.start, defaults::START, "{side}: START");
        assert_eq!(c.tssfac, defaults::TSSFAC, "{side}: TSSFAC");
        assert_eq!(c.viscosity.q1, defaults::Q1, "{side}: Q1");
        assert_eq!(c.viscosity.q2, defaults::Q2, "{side}: Q2");
    }
    assert_eq!(deck.control.idim, defaults::IDIM);
    for (side, s) in [
        ("deck", &deck.parts[0].section),
        ("case", &case.parts[0].section),
    ] {
        assert_eq!(s.cslh, defaults::CSLH, "{side}: CSLH");
        assert_eq!(s.hmin, defaults::HMIN, "{side}: HMIN");
        assert_eq!(s.hmax, defaults::HMAX, "{side}: HMAX");
        assert_eq!(s.sphini, defaults::SPHINI, "{side}: SPHINI");
        assert_eq!(
            s.artificial_stress_n,
            defaults::ARTIFICIAL_STRESS_N,
            "{side}: the artificial stress's n"
        );
    }
    // the solver's own controls, for a library user who builds a model by hand
    let core = sph_core::Control::default();
    assert_eq!(core.maxvel, defaults::MAXV);
    assert_eq!(core.death, defaults::DEATH_TIME);
    assert_eq!(core.tssfac, defaults::TSSFAC);
}
