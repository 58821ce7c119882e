//! Reading a case file: syntax and schema errors with JSON path, line and column; then semantic checks that
//! name the path of the offending value; then the defaults that depend on other values are resolved.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::schema::*;
use crate::error::{PrepostError, Result};

/// A case read from disk, with the folder its relative paths start from.
#[derive(Debug, Clone)]
pub struct LoadedCase {
    /// The resolved case (every default filled in).
    pub case: Case,
    /// The case file.
    pub path: PathBuf,
    /// Its folder.
    pub dir: PathBuf,
}

impl LoadedCase {
    /// A path in the case, relative to the case file's folder.
    pub fn resolve_path(&self, p: &str) -> PathBuf {
        self.dir.join(p)
    }
}

/// Reads, checks and resolves a case file.
pub fn load_case(path: &Path) -> Result<LoadedCase> {
    let text = std::fs::read_to_string(path).map_err(|e| PrepostError::io(path, e))?;
    checked(parse_case(&text, path)?, path, true)
}

/// A resolved case stored inside a restart file at `path` (its JSON text `text`): parsed and checked like
/// a case file, except that the files it names need not exist (the particles come from the saved state).
pub fn saved_case(text: &str, path: &Path) -> Result<LoadedCase> {
    checked(parse_case(text, path)?, path, false)
}

/// Checks and resolves a case made in memory (from an LS-DYNA deck at `path`) like a case file; the files it
/// names are relative to `path`'s folder.
pub fn checked_case(case: Case, path: &Path) -> Result<LoadedCase> {
    checked(case, path, true)
}

/// Checks (the files it names too, if `check_files`) and resolves a parsed case that belongs at `path`.
fn checked(mut case: Case, path: &Path, check_files: bool) -> Result<LoadedCase> {
    let dir = path.parent().map(|p| p.to_path_buf()).unwrap_or_default();
    validate(&case, path, &dir, check_files)?;
    resolve(&mut case);
    Ok(LoadedCase {
        case,
        path: path.to_path_buf(),
        dir,
    })
}

/// Parses case JSON; errors name `path`, the JSON path, line and column.
pub fn parse_case(text: &str, path: &Path) -> Result<Case> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let json_path = e.path().to_string();
        let inner = e.into_inner();
        let message = inner
            .to_string()
            .split(" at line ")
            .next()
            .unwrap_or("")
            .to_string();
        let (line, column) = unknown_key_position(text, &json_path, &message)
            .unwrap_or((inner.line(), inner.column()));
        PrepostError::Json {
            path: path.to_path_buf(),
            json_path: if json_path.is_empty() {
                ".".into()
            } else {
                json_path
            },
            line,
            column,
            message,
        }
    })
}

/// Where the key of an "unknown field" error is: serde points at the end of a tagged object instead.
fn unknown_key_position(text: &str, json_path: &str, message: &str) -> Option<(usize, usize)> {
    let key = message.strip_prefix("unknown field `")?.split('`').next()?;
    let path = if json_path.is_empty() { "." } else { json_path };
    super::json_keys::key_position(text, path, key).or_else(|| {
        let parent = path.strip_suffix(key)?.strip_suffix('.').unwrap_or(".");
        super::json_keys::key_position(text, if parent.is_empty() { "." } else { parent }, key)
    })
}

struct Checker<'a> {
    path: &'a Path,
    /// Whether files the case names must exist (not for a case saved in a restart file, whose
    /// particles come from the saved state).
    check_files: bool,
    /// Whether the case is axisymmetric (IDIM = −2).
    axisymmetric: bool,
}

impl Checker<'_> {
    /// "not supported yet" at `json_path`.
    fn not_yet(&self, json_path: impl Into<String>, what: impl Into<String>) -> PrepostError {
        PrepostError::NotSupported {
            path: self.path.to_path_buf(),
            json_path: json_path.into(),
            what: what.into(),
        }
    }

    fn invalid(&self, json_path: impl Into<String>, message: impl Into<String>) -> PrepostError {
        PrepostError::Invalid {
            path: self.path.to_path_buf(),
            json_path: json_path.into(),
            message: message.into(),
        }
    }

    /// An axis name (`x`, `y`, `z`) that the case's `idim` axes include.
    fn axis(&self, json_path: &str, name: &str, idim: usize) -> Result<()> {
        match ["x", "y", "z"].iter().position(|a| *a == name) {
            Some(a) if a < idim => Ok(()),
            _ => Err(self.invalid(
                json_path,
                format!(
                    "expected one of the case's {idim} axes ({}), got `{name}`",
                    &"xyz"[..idim]
                ),
            )),
        }
    }

    fn positive(&self, json_path: &str, v: f64) -> Result<()> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.invalid(
                json_path,
                format!("expected a positive finite number, got {v}"),
            ))
        }
    }

    fn non_negative(&self, json_path: &str, v: f64) -> Result<()> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.invalid(json_path, format!("expected a finite number >= 0, got {v}")))
        }
    }

    /// A load curve `[[t, value], …]`: finite points, times that do not decrease.
    fn curve(&self, json_path: &str, curve: &[[f64; 2]]) -> Result<()> {
        for (k, pt) in curve.iter().enumerate() {
            self.finite(&format!("{json_path}[{k}]"), pt)?;
            if k > 0 && pt[0] < curve[k - 1][0] {
                return Err(self.invalid(format!("{json_path}[{k}][0]"), "times must not decrease"));
            }
        }
        Ok(())
    }

    fn finite(&self, json_path: &str, v: &[f64]) -> Result<()> {
        match v.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(k) => Err(self.invalid(format!("{json_path}[{k}]"), "expected a finite number")),
        }
    }

    fn vector(&self, json_path: &str, v: &[f64], idim: usize, allow_empty: bool) -> Result<()> {
        if v.is_empty() && allow_empty {
            return Ok(());
        }
        if v.len() != idim && v.len() != 3 {
            let expected = if idim == 3 {
                "3 components".to_string()
            } else {
                format!("{idim} components (or 3, the last {} zero)", 3 - idim)
            };
            return Err(self.invalid(json_path, format!("expected {expected}, got {}", v.len())));
        }
        self.finite(json_path, v)?;
        if v.len() == 3 && idim < 3 {
            if let Some(k) = (idim..3).find(|&k| v[k] != 0.0) {
                return Err(self.invalid(
                    format!("{json_path}[{k}]"),
                    format!("must be 0 in a {idim}-D case"),
                ));
            }
        }
        Ok(())
    }

    fn file(&self, dir: &Path, json_path: &str, file: &str) -> Result<()> {
        let p = dir.join(file);
        if !self.check_files || p.is_file() {
            Ok(())
        } else {
            Err(self.invalid(json_path, format!("file `{}` does not exist", p.display())))
        }
    }
}

fn validate(case: &Case, path: &Path, dir: &Path, check_files: bool) -> Result<()> {
    let ck = Checker {
        path,
        check_files,
        axisymmetric: case.control.axisymmetric(),
    };
    if case.schema_version != SCHEMA_VERSION {
        return Err(ck.invalid(
            "schema_version",
            format!(
                "this sph reads schema version {SCHEMA_VERSION}, the file has {}",
                case.schema_version
            ),
        ));
    }
    let idim = validate_control(&ck, case)?;
    if case.parts.is_empty() {
        return Err(ck.invalid("parts", "expected at least one part"));
    }
    let mut seen: HashMap<u32, usize> = HashMap::new();
    for (k, p) in case.parts.iter().enumerate() {
        if let Some(first) = seen.insert(p.id, k) {
            return Err(ck.invalid(
                format!("parts[{k}].id"),
                format!("duplicate part id {} (also at parts[{first}].id)", p.id),
            ));
        }
        validate_part(&ck, dir, k, p, idim)?;
    }
    validate_boundaries(&ck, case, idim)?;
    validate_output(&ck, &case.output)?;
    validate_probes(&ck, &case.output.probes, idim)?;
    if let Some(units) = case.units {
        super::units::check_plausible(case, units)
            .map_err(|(json_path, message)| ck.invalid(json_path, message))?;
    }
    Ok(())
}

/// Checks `control`; returns the dimension.
fn validate_control(ck: &Checker, case: &Case) -> Result<usize> {
    let path = ck.path;
    let c = &case.control;
    let idim = match c.idim {
        1..=3 | -2 => c.dimension(),
        v => return Err(ck.invalid("control.idim", format!("expected 1, 2, 3 or -2, got {v}"))),
    };
    if let Err(e) = sph_core::Iform::try_from(c.iform) {
        return Err(match e {
            sph_core::CoreError::NotSupported(what) => PrepostError::NotSupported {
                path: path.to_path_buf(),
                json_path: "control.iform".into(),
                what,
            },
            other => ck.invalid("control.iform", other.to_string()),
        });
    }
    ck.positive("control.end_time", c.end_time)?;
    ck.positive("control.tssfac", c.tssfac)?;
    ck.non_negative("control.dt_min", c.dt_min)?;
    ck.non_negative("control.dtmin", c.dtmin)?;
    if c.dtmin >= 1.0 {
        return Err(ck.invalid(
            "control.dtmin",
            format!(
                "{}: a fraction of the first time step, expected below 1",
                c.dtmin
            ),
        ));
    }
    ck.non_negative("control.start", c.start)?;
    ck.positive("control.death_time", c.death_time)?;
    ck.positive("control.maxvel", c.maxvel)?;
    if let Some(b) = &c.active_box {
        ck.vector("control.box.min", &b.min, idim, false)?;
        ck.vector("control.box.max", &b.max, idim, false)?;
        if let Some(a) = (0..idim).find(|&a| b.max[a] <= b.min[a]) {
            return Err(ck.invalid(
                format!("control.box.max[{a}]"),
                format!(
                    "{} is not above min[{a}] = {}: expected a box with a positive extent",
                    b.max[a], b.min[a]
                ),
            ));
        }
    }
    if c.ncbs == 0 {
        return Err(ck.invalid("control.ncbs", "expected at least 1"));
    }
    if c.nnei == 0 {
        return Err(ck.invalid("control.nnei", "expected at least 1"));
    }
    if c.cont != 0 && c.cont != 1 {
        return Err(ck.invalid("control.cont", format!("expected 0 or 1, got {}", c.cont)));
    }
    ck.vector("control.gravity", &c.gravity, idim, true)?;
    ck.curve("control.gravity_curve", &c.gravity_curve)?;
    if let Some(v) = c.output_interval {
        ck.positive("control.output_interval", v)?;
        if let Some(w) = case.output.interval {
            if v != w {
                return Err(ck.invalid(
                    "control.output_interval",
                    format!("{v} disagrees with output.interval = {w}; give one of them"),
                ));
            }
        }
    }
    let v = &c.viscosity;
    ck.non_negative("control.viscosity.q1", v.q1)?;
    ck.non_negative("control.viscosity.q2", v.q2)?;
    if let Some(a) = v.alpha {
        ck.non_negative("control.viscosity.alpha", a)?;
    }
    if let Some(b) = v.beta {
        ck.non_negative("control.viscosity.beta", b)?;
    }
    if let Some(r) = &c.rotation {
        check_rotation(ck, r, idim, c.axisymmetric())?;
    }
    if c.axisymmetric() && c.density_update == DensityUpdateSpec::Summation {
        return Err(ck.not_yet(
            "control.density_update",
            "summation density in an axisymmetric case (idim = -2)",
        ));
    }
    Ok(idim)
}

/// Checks part `k`, `p`, of a case of dimension `idim`.
/// `control.rotation`: a coordinate axis, a finite centre and ω, a curve as `gravity_curve`; about the
/// axis itself (`"y"` through x = 0) in an axisymmetric case.
fn check_rotation(ck: &Checker, r: &RotationSpec, idim: usize, axisymmetric: bool) -> Result<()> {
    if r.axis_index().is_none() {
        return Err(ck.invalid(
            "control.rotation.axis",
            format!("\"{}\": expected \"x\", \"y\" or \"z\"", r.axis),
        ));
    }
    ck.vector("control.rotation.centre", &r.centre, idim, true)?;
    ck.finite("control.rotation.omega", &[r.omega])?;
    ck.curve("control.rotation.curve", &r.curve)?;
    if axisymmetric && (r.axis != "y" || r.centre.first().is_some_and(|&x| x != 0.0)) {
        return Err(ck.invalid(
            "control.rotation",
            "an axisymmetric case (idim = -2) spins about its own axis only: expected \"y\" through x = 0",
        ));
    }
    Ok(())
}

fn validate_part(ck: &Checker, dir: &Path, k: usize, p: &PartSpec, idim: usize) -> Result<()> {
    let at = |s: &str| format!("parts[{k}].{s}");
    let axisymmetric = ck.axisymmetric;
    if p.id == 0 {
        return Err(ck.invalid(at("id"), "part ids must be positive"));
    }
    validate_geometry(ck, dir, &p.geometry, idim, &at("geometry"))?;
    validate_section(ck, &p.section, &at)?;
    if axisymmetric {
        // (what the axisymmetric terms do not cover yet; the model refuses the rest)
        if p.section.artificial_stress.is_some_and(|a| a > 0.0) {
            return Err(ck.not_yet(
                at("section.artificial_stress"),
                "the artificial stress in an axisymmetric case (idim = -2)",
            ));
        }
        if p.section.h_law == "density" {
            return Err(ck.not_yet(
                at("section.h_law"),
                "the smoothing-length law `density` in an axisymmetric case (idim = -2)",
            ));
        }
    }
    if let Some(c) = &p.initial_velocity_curve {
        validate_velocity_curve(ck, c, idim, &at)?;
    }
    if let Some(bad) = p.fixed.chars().find(|c| !"xyz"[..idim].contains(*c)) {
        return Err(ck.invalid(
            at("fixed"),
            format!(
                "`{bad}` is not an axis of this {idim}-D case; expected letters of `{}`",
                &"xyz"[..idim]
            ),
        ));
    }
    if !["divergence", "constant", "density"].contains(&p.section.h_law.as_str()) {
        return Err(ck.invalid(
            at("section.h_law"),
            format!(
                "unknown law `{}`; expected divergence, constant or density",
                p.section.h_law
            ),
        ));
    }
    validate_material(ck, &p.material, &at("material"))?;
    match (&p.material, &p.eos) {
        (MaterialSpec::Null(_), None) => {
            return Err(ck.invalid(at("eos"), "a null material needs an equation of state"))
        }
        (_, Some(e)) => validate_eos(ck, e, &at("eos"))?,
        _ => {}
    }
    ck.vector(&at("initial_velocity"), &p.initial_velocity, idim, true)?;
    if p.initial_pressure.is_some() && p.initial_internal_energy.is_some() {
        return Err(ck.invalid(
            at("initial_pressure"),
            "give initial_pressure or initial_internal_energy, not both",
        ));
    }
    if let Some(e) = p.initial_internal_energy {
        ck.finite(&at("initial_internal_energy"), &[e])?;
    }
    if let Some(pr) = p.initial_pressure {
        ck.finite(&at("initial_pressure"), &[pr])?;
    }
    Ok(())
}

/// Checks a part's section (`at` its JSON path maker).
fn validate_section(ck: &Checker, s: &SectionSpec, at: &dyn Fn(&str) -> String) -> Result<()> {
    ck.positive(&at("section.cslh"), s.cslh)?;
    if !(s.hmin > 0.0 && s.hmin <= 1.0) {
        return Err(ck.invalid(
            at("section.hmin"),
            format!("expected 0 < HMIN <= 1, got {}", s.hmin),
        ));
    }
    if !(s.hmax >= 1.0 && s.hmax.is_finite()) {
        return Err(ck.invalid(
            at("section.hmax"),
            format!("expected HMAX >= 1, got {}", s.hmax),
        ));
    }
    ck.non_negative(&at("section.sphini"), s.sphini)?;
    if let Some(eps) = s.artificial_stress {
        ck.non_negative(&at("section.artificial_stress"), eps)?;
    }
    ck.positive(&at("section.artificial_stress_n"), s.artificial_stress_n)?;
    if !["neighbourhood", "particle"].contains(&s.artificial_stress_pressure.as_str()) {
        return Err(ck.invalid(
            at("section.artificial_stress_pressure"),
            format!(
                "unknown pressure `{}`; expected neighbourhood or particle",
                s.artificial_stress_pressure
            ),
        ));
    }
    Ok(())
}

/// Checks a part's initial velocity curve (`at` its JSON path maker).
fn validate_velocity_curve(
    ck: &Checker,
    c: &VelocityCurveSpec,
    idim: usize,
    at: &dyn Fn(&str) -> String,
) -> Result<()> {
    let axes = &"xyz"[..idim];
    for (name, v) in [("along", &c.along), ("component", &c.component)] {
        if v.len() != 1 || !axes.contains(v.as_str()) {
            return Err(ck.invalid(
                at(&format!("initial_velocity_curve.{name}")),
                format!("expected one of the axes `{axes}`, got `{v}`"),
            ));
        }
    }
    if c.points.is_empty() {
        return Err(ck.invalid(
            at("initial_velocity_curve.points"),
            "expected at least one point",
        ));
    }
    for (k, w) in c.points.iter().enumerate() {
        ck.finite(&at(&format!("initial_velocity_curve.points[{k}]")), w)?;
        if k > 0 && !(w[0] > c.points[k - 1][0]) {
            return Err(ck.invalid(
                at(&format!("initial_velocity_curve.points[{k}][0]")),
                "coordinates must increase",
            ));
        }
    }

    Ok(())
}

/// Checks the symmetry planes and rigid walls.
fn validate_boundaries(ck: &Checker, case: &Case, idim: usize) -> Result<()> {
    for (k, b) in case.boundaries.iter().enumerate() {
        match b {
            BoundarySpec::SymmetryPlane(s) | BoundarySpec::RigidWall(s) => {
                let kind = match b {
                    BoundarySpec::RigidWall(_) => "rigid_wall",
                    _ => "symmetry_plane",
                };
                let at = format!("boundaries[{k}].{kind}");
                ck.vector(&format!("{at}.tail"), &s.tail, idim, false)?;
                ck.vector(&format!("{at}.head"), &s.head, idim, false)?;
                if s.tail == s.head {
                    return Err(ck.invalid(format!("{at}.head"), "head must differ from tail"));
                }
                if let Some(v) = &s.velocity {
                    ck.vector(&format!("{at}.velocity"), v, idim, false)?;
                    if !s.no_slip {
                        return Err(ck.invalid(
                            format!("{at}.velocity"),
                            "only a no-slip plane slides: give \"no_slip\": true",
                        ));
                    }
                    let normal: Vec<f64> = (0..idim).map(|a| s.head[a] - s.tail[a]).collect();
                    let along: f64 = v.iter().zip(&normal).map(|(a, b)| a * b).sum();
                    let scale = v.iter().map(|a| a * a).sum::<f64>().sqrt()
                        * normal.iter().map(|a| a * a).sum::<f64>().sqrt();
                    if along.abs() > 1e-12 * scale {
                        return Err(ck.invalid(
                            format!("{at}.velocity"),
                            "a plane slides along itself: the velocity must be normal to tail → head",
                        ));
                    }
                }
                if s.no_slip && kind == "rigid_wall" {
                    return Err(ck.invalid(
                        format!("{at}.no_slip"),
                        "a no-slip rigid wall is not supported yet; no_slip is for symmetry planes",
                    ));
                }
            }
            BoundarySpec::Periodic(s) => {
                let at = format!("boundaries[{k}].periodic");
                ck.axis(&format!("{at}.axis"), &s.axis, idim)?;
                ck.finite(&format!("{at}.min"), &[s.min])?;
                ck.finite(&format!("{at}.max"), &[s.max])?;
                if s.max <= s.min {
                    return Err(ck.invalid(
                        format!("{at}.max"),
                        format!("must be greater than min = {}", s.min),
                    ));
                }
                let twice = case.boundaries[..k]
                    .iter()
                    .any(|b| matches!(b, BoundarySpec::Periodic(o) if o.axis == s.axis));
                if twice {
                    return Err(ck.invalid(
                        format!("{at}.axis"),
                        format!("axis {} is already periodic", s.axis),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Checks `output`.
fn validate_output(ck: &Checker, o: &OutputSpec) -> Result<()> {
    if let Some(i) = o.interval {
        ck.positive("output.interval", i)?;
    }
    ck.non_negative("output.history_interval", o.history_interval)?;
    ck.non_negative("output.checkpoint_wall_seconds", o.checkpoint_wall_seconds)?;
    for (k, f) in o.formats.iter().enumerate() {
        if f != "vtu" && f != "h5" {
            return Err(ck.invalid(
                format!("output.formats[{k}]"),
                format!("unknown format `{f}`; expected vtu or h5"),
            ));
        }
    }
    if let Some(fields) = &o.fields {
        for (k, f) in fields.iter().enumerate() {
            if !sph_fields().contains(&f.as_str()) {
                return Err(ck.invalid(
                    format!("output.fields[{k}]"),
                    format!(
                        "unknown field `{f}`; expected one of {}",
                        sph_fields().join(", ")
                    ),
                ));
            }
        }
    }
    if o.compression != "zlib" && o.compression != "none" {
        return Err(ck.invalid(
            "output.compression",
            format!("expected zlib or none, got `{}`", o.compression),
        ));
    }
    if o.h5_compression != "deflate" && o.h5_compression != "none" {
        return Err(ck.invalid(
            "output.h5_compression",
            format!("expected deflate or none, got `{}`", o.h5_compression),
        ));
    }
    Ok(())
}

/// Checks `output.probes`: a unique name that a CSV header can hold, a point with fields it knows or a
/// line of two distinct points, in the case's dimension.
fn validate_probes(ck: &Checker, probes: &[ProbeSpec], idim: usize) -> Result<()> {
    let mut names = std::collections::HashSet::new();
    for (k, pr) in probes.iter().enumerate() {
        let at = format!("output.probes[{k}]");
        if pr.name.is_empty() || pr.name.contains([',', '"', '\n', '\r']) {
            return Err(ck.invalid(
                format!("{at}.name"),
                "a probe needs a name without commas, quotes or line breaks",
            ));
        }
        if !names.insert(pr.name.as_str()) {
            return Err(ck.invalid(
                format!("{at}.name"),
                format!("another probe is called `{}`", pr.name),
            ));
        }
        match (&pr.point, &pr.line) {
            (Some(x), None) => ck.vector(&format!("{at}.point"), x, idim, false)?,
            (None, Some(l)) => {
                if pr.fields.is_some() {
                    return Err(ck.invalid(
                        format!("{at}.fields"),
                        "a line probe reads the free surface's height; fields are for a point",
                    ));
                }
                ck.vector(&format!("{at}.line.from"), &l.from, idim, false)?;
                ck.vector(&format!("{at}.line.to"), &l.to, idim, false)?;
                if l.from == l.to {
                    return Err(ck.invalid(format!("{at}.line.to"), "the line's ends must differ"));
                }
            }
            _ => return Err(ck.invalid(
                at,
                "a probe has either a `point` (with `fields`) or a `line` (a free-surface gauge)",
            )),
        }
        for (m, f) in pr.fields.iter().flatten().enumerate() {
            if !PROBE_FIELDS_ALL.contains(&f.as_str()) {
                return Err(ck.invalid(
                    format!("{at}.fields[{m}]"),
                    format!(
                        "unknown field `{f}`; expected one of {}",
                        PROBE_FIELDS_ALL.join(", ")
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Field names a case may ask for.
pub fn sph_fields() -> &'static [&'static str] {
    sph_core::particles::FIELD_NAMES
}

fn validate_geometry(
    ck: &Checker,
    dir: &Path,
    g: &GeometrySpec,
    idim: usize,
    at: &str,
) -> Result<()> {
    match g {
        GeometrySpec::Box(b) => {
            let at = format!("{at}.box");
            for (name, v) in [("min", &b.min), ("max", &b.max)] {
                if v.len() != idim {
                    return Err(ck.invalid(
                        format!("{at}.{name}"),
                        format!("expected {idim} components, got {}", v.len()),
                    ));
                }
                ck.finite(&format!("{at}.{name}"), v)?;
            }
            for a in 0..idim {
                if b.max[a] <= b.min[a] {
                    return Err(ck.invalid(
                        format!("{at}.max[{a}]"),
                        format!("must be greater than min[{a}] = {}", b.min[a]),
                    ));
                }
            }
            if let Some(f) = &b.fill {
                ck.axis(&format!("{at}.fill.axis"), &f.axis, idim)?;
                if !(f.percent > 0.0 && f.percent <= 100.0) {
                    return Err(ck.invalid(
                        format!("{at}.fill.percent"),
                        format!("expected 0 < percent <= 100, got {}", f.percent),
                    ));
                }
            }
            match (&b.spacing, &b.counts) {
                (Some(d), None) => ck.positive(&format!("{at}.spacing"), *d)?,
                (None, Some(n)) => {
                    if n.len() != idim || n.contains(&0) {
                        return Err(ck.invalid(
                            format!("{at}.counts"),
                            format!("expected {idim} counts, each at least 1"),
                        ));
                    }
                }
                _ => return Err(ck.invalid(at, "give exactly one of `spacing` and `counts`")),
            }
        }
        GeometrySpec::Mesh(m) => {
            ck.file(dir, &format!("{at}.mesh.file"), &m.file)?;
            if !(1..=10).contains(&m.per_element) {
                return Err(ck.invalid(format!("{at}.mesh.per_element"), "expected 1 to 10"));
            }
        }
        GeometrySpec::Revolve(r) => {
            let at = format!("{at}.revolve");
            match (&r.profile_file, &r.profile) {
                (Some(f), None) => ck.file(dir, &format!("{at}.profile_file"), f)?,
                (None, Some(p)) => {
                    if p.len() < 3 {
                        return Err(ck.invalid(
                            format!("{at}.profile"),
                            "a closed profile needs at least 3 points",
                        ));
                    }
                }
                _ => return Err(ck.invalid(at, "give exactly one of `profile_file` and `profile`")),
            }
            match &r.axis {
                AxisSpec::Named(a) if !["x", "y", "z"].contains(&a.as_str()) => {
                    return Err(ck.invalid(
                        format!("{at}.axis"),
                        "expected x, y, z or {\"point\": [..], \"direction\": [..]}",
                    ))
                }
                AxisSpec::Line(l) => {
                    ck.finite(&format!("{at}.axis.point"), &l.point)?;
                    ck.finite(&format!("{at}.axis.direction"), &l.direction)?;
                    if l.direction.iter().all(|c| *c == 0.0) {
                        return Err(ck.invalid(format!("{at}.axis.direction"), "must not be zero"));
                    }
                }
                _ => {}
            }
            ck.positive(&format!("{at}.spacing"), r.spacing)?;
            if !(r.angle > 0.0 && r.angle <= 360.0) {
                return Err(ck.invalid(format!("{at}.angle"), "expected 0 < angle <= 360 degrees"));
            }
        }
        GeometrySpec::Particles(p) => ck.file(dir, &format!("{at}.particles.file"), &p.file)?,
        GeometrySpec::Sphere(s) => {
            let at = format!("{at}.sphere");
            if s.centre.len() != idim {
                return Err(ck.invalid(
                    format!("{at}.centre"),
                    format!("expected {idim} components, got {}", s.centre.len()),
                ));
            }
            ck.finite(&format!("{at}.centre"), &s.centre)?;
            ck.positive(&format!("{at}.radius"), s.radius)?;
            ck.positive(&format!("{at}.spacing"), s.spacing)?;
            if !(s.inner_radius >= 0.0 && s.inner_radius < s.radius) {
                return Err(ck.invalid(
                    format!("{at}.inner_radius"),
                    format!("expected 0 <= inner_radius < radius = {}", s.radius),
                ));
            }
        }
    }
    Ok(())
}

fn validate_material(ck: &Checker, m: &MaterialSpec, at: &str) -> Result<()> {
    let ro = match m {
        MaterialSpec::Null(n) => {
            if !(n.pc <= 0.0) {
                return Err(ck.invalid(
                    format!("{at}.pc"),
                    format!("expected PC <= 0, got {}", n.pc),
                ));
            }
            ck.non_negative(&format!("{at}.mu"), n.mu)?;
            n.ro
        }
        MaterialSpec::Elastic(e) => {
            ck.positive(&format!("{at}.e"), e.e)?;
            poisson(ck, at, e.pr)?;
            e.ro
        }
        MaterialSpec::PlasticKinematic(p) => {
            ck.positive(&format!("{at}.e"), p.e)?;
            poisson(ck, at, p.pr)?;
            ck.positive(&format!("{at}.sigy"), p.sigy)?;
            ck.non_negative(&format!("{at}.etan"), p.etan)?;
            if !(0.0..=1.0).contains(&p.beta) {
                return Err(ck.invalid(format!("{at}.beta"), "expected 0 <= BETA <= 1"));
            }
            p.ro
        }
        MaterialSpec::JohnsonCook(j) => {
            ck.positive(&format!("{at}.g"), j.g)?;
            ck.positive(&format!("{at}.tm"), j.tm)?;
            ck.positive(&format!("{at}.cp"), j.cp)?;
            j.ro
        }
    };
    ck.positive(&format!("{at}.ro"), ro)
}

fn poisson(ck: &Checker, at: &str, pr: f64) -> Result<()> {
    if pr > -1.0 && pr < 0.5 {
        Ok(())
    } else {
        Err(ck.invalid(
            format!("{at}.pr"),
            format!("expected -1 < PR < 0.5, got {pr}"),
        ))
    }
}

fn validate_eos(ck: &Checker, e: &EosSpec, at: &str) -> Result<()> {
    match e {
        EosSpec::IdealGas(g) => {
            if !(g.gamma > 1.0 && g.gamma.is_finite()) {
                return Err(ck.invalid(
                    format!("{at}.gamma"),
                    format!("expected gamma > 1, got {}", g.gamma),
                ));
            }
        }
        EosSpec::Murnaghan(m) => {
            if !(m.gamma >= 1.0 && m.gamma.is_finite()) {
                return Err(ck.invalid(
                    format!("{at}.gamma"),
                    format!("expected gamma >= 1, got {}", m.gamma),
                ));
            }
            match (m.k0, m.c0) {
                (Some(k), None) => ck.positive(&format!("{at}.k0"), k)?,
                (None, Some(c)) => ck.positive(&format!("{at}.c0"), c)?,
                _ => return Err(ck.invalid(at, "give exactly one of `k0` and `c0`")),
            }
        }
        EosSpec::LinearPolynomial(l) => {
            ck.finite(at, &[l.c0, l.c1, l.c2, l.c3, l.c4, l.c5, l.c6, l.e0, l.v0])?
        }
        EosSpec::Gruneisen(g) => {
            ck.positive(&format!("{at}.c"), g.c)?;
            ck.finite(at, &[g.s1, g.s2, g.s3, g.gamma0, g.a, g.e0, g.v0])?;
        }
    }
    Ok(())
}

/// Fills in the defaults that depend on other values.
fn resolve(case: &mut Case) {
    let interval = case
        .output
        .interval
        .or(case.control.output_interval)
        .unwrap_or(case.control.end_time / 20.0);
    case.output.interval = Some(interval);
    case.control.output_interval = None;
    let v = &mut case.control.viscosity;
    v.alpha.get_or_insert(v.q2);
    v.beta.get_or_insert(v.q1);
    if case.output.fields.is_none() {
        case.output.fields = Some(sph_fields().iter().map(|s| s.to_string()).collect());
    }
    let axisymmetric = case.control.axisymmetric();
    for p in case.parts.iter_mut() {
        let default = SectionSpec::default_artificial_stress(&p.material, axisymmetric);
        p.section.artificial_stress.get_or_insert(default);
    }
}
