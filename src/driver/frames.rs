//! The particle frames of a run: `particles_NNNNN.vtu` listed in `particles.pvd`, and with the `hdf5`
//! feature `particles.h5` (a frame and the full state at every output); the history goes out with each.

use std::path::Path;

use sph_core::Simulation;
use sph_post::{Encoding, Frame, History, PostError};
use sph_prepost::case::schema::Case;

use super::records::Records;
use super::series::Continuation;

/// What a run writes at each output time.
pub(super) struct Frames<'a> {
    dir: &'a Path,
    #[cfg_attr(not(feature = "hdf5"), allow(dead_code))]
    case_json: &'a str,
    vtu: bool,
    #[cfg(feature = "hdf5")]
    h5: Option<sph_post::h5part::H5PartWriter>,
    fields: Vec<&'a str>,
    ghosts: bool,
    encoding: Encoding,
    count: usize,
    pvd: Vec<(f64, String)>,
    /// The history rows recorded so far.
    pub(super) history: History,
    /// The other histories (walls, followed particles).
    pub(super) records: Records,
}

impl<'a> Frames<'a> {
    /// The frames `case` asks for, into `dir` (an HDF5 file is created now), after those of the series a
    /// restart continues.
    pub(super) fn create<const D: usize>(
        dir: &'a Path,
        case: &'a Case,
        case_json: &'a str,
        continuation: Option<&Continuation>,
        sim: &Simulation<D>,
    ) -> Result<Self, PostError> {
        let formats = &case.output.formats;
        let fields: Vec<&str> = case
            .output
            .fields
            .as_ref()
            .map(|f| f.iter().map(|s| s.as_str()).collect())
            .unwrap_or_else(|| sph_post::ALL_FIELDS.to_vec());
        Ok(Self {
            dir,
            case_json,
            vtu: formats.iter().any(|f| f == "vtu"),
            #[cfg(feature = "hdf5")]
            h5: if formats.iter().any(|f| f == "h5") {
                let compression = (case.output.h5_compression != "none").then_some(1);
                let path = dir.join("particles.h5");
                let mut w = match continuation {
                    Some(c) if path.is_file() => sph_post::h5part::H5PartWriter::continue_from(
                        &path,
                        compression,
                        c.h5_steps,
                    )?,
                    _ => sph_post::h5part::H5PartWriter::create_with(&path, compression)?,
                };
                w.set_case(case_json)?;
                Some(w)
            } else {
                None
            },
            fields,
            ghosts: case.output.ghosts,
            encoding: if case.output.compression == "none" {
                Encoding::Raw
            } else {
                Encoding::default()
            },
            count: continuation.map_or(0, |c| c.next_frame),
            pvd: continuation.map_or_else(Vec::new, |c| c.frames.clone()),
            history: continuation.map_or_else(History::default, |c| c.history.clone()),
            records: Records::create(
                sim,
                (&case.output.history_particles, &case.output.probes),
                continuation.map(|c| c.kept.clone()).unwrap_or_default(),
            ),
        })
    }

    /// Records `d` in the history, and the other histories of `sim`'s state, unless the history's last
    /// row is of the same step already.
    pub(super) fn record<const D: usize>(&mut self, sim: &Simulation<D>, d: sph_core::Diagnostics) {
        if self.history.rows.last().map(|r| r.step) != Some(d.step) {
            self.history.record(d);
            self.records.record(sim);
        }
    }

    /// Writes the current state of `sim` as the next frame, and the history so far.
    pub(super) fn write<const D: usize>(&mut self, sim: &Simulation<D>) -> Result<(), PostError> {
        let frame = frame_of(sim, self.ghosts, &self.fields);
        #[cfg(feature = "hdf5")]
        if let Some(h5) = self.h5.as_mut() {
            h5.write(&frame)?;
            h5.write_state(&super::saved_state(sim, self.case_json))?;
        }
        let name = format!("particles_{:05}.vtu", self.count);
        self.count += 1;
        if self.vtu {
            sph_post::write_vtu(&self.dir.join(&name), &frame, self.encoding)?;
            self.pvd.push((sim.time(), name));
            sph_post::pvd::write_pvd(&self.dir.join("particles.pvd"), &self.pvd)?;
        }
        self.history.write(&self.dir.join("history.csv"))?;
        self.records.write(self.dir)
    }

    /// Draws the particles of `sim` as they are now into `particles.png`, coloured by the field that
    /// matters most for the model (see [`sph_post::picture::default_field`]), seen isometrically in 3-D.
    pub(super) fn picture<const D: usize>(
        &self,
        sim: &Simulation<D>,
        case: &Case,
    ) -> Result<String, PostError> {
        let frame = frame_of(sim, false, sph_post::ALL_FIELDS);
        let field = sph_post::picture::default_field(&frame);
        let units = case.units;
        let length = units.map(|u| u.unit(sph_prepost::case::units::LENGTH));
        let spec = sph_post::picture::PictureSpec {
            field: field.to_string(),
            label: super::field_label(field, units),
            title: case.title.clone(),
            x_label: length.map_or_else(|| "x".to_string(), |l| format!("x [{l}]")),
            dimension: D,
            view: sph_post::picture::View::Iso,
            slice: None,
            range: None,
        };
        let time = format!(
            "t = {}",
            sph_prepost::human::time(sim.time(), units.map(|u| u.time_unit()))
        );
        let name = "particles.png";
        sph_post::picture::write_picture(&self.dir.join(name), &[(&frame, time)], &spec, 0)?;
        Ok(name.to_string())
    }

    /// Closes the files that stay open during the run; returns the names of every particle file written.
    pub(super) fn finish(self) -> Result<Vec<String>, PostError> {
        #[allow(unused_mut)]
        let mut outputs: Vec<String> = self.pvd.iter().map(|(_, f)| f.clone()).collect();
        #[cfg(feature = "hdf5")]
        if let Some(h5) = self.h5 {
            h5.finish()?;
            outputs.push("particles.h5".into());
        }
        Ok(outputs)
    }
}

/// The frame of `sim` as it is now with `fields`: the real particles in id order (the solver sorts them
/// by cell), then the ghosts if `ghosts`.
fn frame_of<const D: usize>(sim: &Simulation<D>, ghosts: bool, fields: &[&str]) -> Frame {
    let n_real = sim.n_particles();
    let ids = &sim.particles().id;
    let mut indices: Vec<usize> = (0..n_real).collect();
    indices.sort_by_key(|&i| ids[i]);
    if ghosts {
        indices.extend(n_real..n_real + sim.n_ghosts());
    }
    Frame::from_particles(
        sim.model(),
        sim.particles(),
        &indices,
        n_real,
        sim.time(),
        sim.step_count(),
        fields,
    )
}
