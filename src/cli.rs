//! The command line (clap derive). Every option says its unit and default.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Explicit SPH in the way LS-DYNA does it: generate particles, run cases, write ParaView output.
#[derive(Debug, Parser)]
#[command(name = "sph", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// More log output (-v: info, -vv: debug).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    /// No progress bar and no summary line; only errors and warnings.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case file (.json) or an LS-DYNA deck (.k). Writes particles.pvd + particles_NNNNN.vtu,
    /// history.csv, resolved_case.json and summary.json into the output folder.
    Run(RunArgs),
    /// Generate a particle lattice and write it to a file.
    #[command(subcommand)]
    Generate(GenerateCommand),
    /// Convert a mesh or particle file into particles (.k or .vtu by the output's extension); an LS-DYNA deck
    /// into a case (-o CASE.json); a case into an LS-DYNA deck (CASE.json -o DECK.k).
    Convert(ConvertArgs),
    /// Describe a file: particle count, mass, bounding box and regularity; or a run folder's summary.
    Info(InfoArgs),
    /// Draw a run's particles coloured by a field: one frame as PNG, or the series as an animated GIF.
    Plot(PlotArgs),
}

/// `sph plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A run folder (its particles.pvd), a .pvd series or one .vtu frame.
    pub input: PathBuf,
    /// The field: a scalar (pressure, density, plastic_strain, …), a vector's size (velocity) or component
    /// (velocity_x), the von Mises stress (stress, von_mises) or a stress component (stress_xy)
    /// [default: plastic_strain where a body yielded, else von Mises where one carries shear, else pressure].
    #[arg(long)]
    pub field: Option<String>,
    /// Which frame: a time (the nearest frame), `last`, or `all` for an animation (-o …gif).
    #[arg(long, default_value = "last", value_name = "T|last|all")]
    pub time: String,
    /// The view of a 3-D run: along z (xy), along y (xz), along x (yz) or isometric.
    #[arg(long, value_enum, default_value_t = ViewArg::Iso)]
    pub view: ViewArg,
    /// A cut through a 3-D run, e.g. z=0.001: the particles within a spacing of the plane, seen along
    /// its normal, the nearest to the plane on top.
    #[arg(long, value_name = "AXIS=VALUE")]
    pub slice: Option<String>,
    /// The colour range [default: the field's over the frames drawn].
    #[arg(long, value_name = "MIN,MAX", allow_hyphen_values = true)]
    pub range: Option<String>,
    /// Milliseconds between the frames of a GIF.
    #[arg(long, default_value_t = 200, value_name = "MS")]
    pub delay: u32,
    /// The picture (.png or .gif) [default: plot_FIELD.png, or .gif for --time all, in the run folder].
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `sph plot --view`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// Along z: x to the right, y up.
    Xy,
    /// Along y: x to the right, z up.
    Xz,
    /// Along x: y to the right, z up.
    Yz,
    /// From (1, 1, 1), y up.
    Iso,
}

/// `sph run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The case file (JSON, schema version 1; see docs/case-file.md), or an LS-DYNA keyword deck (.k,
    /// .key, .dyn; see docs/lsdyna-decks.md).
    #[arg(required_unless_present = "restart", conflicts_with = "restart")]
    pub case: Option<PathBuf>,
    /// Run a deck even though it uses keywords that would change the physics of its SPH parts and that sph
    /// does not have; they are left out, and listed.
    #[arg(long)]
    pub allow_unsupported: bool,
    /// Continue from a restart state instead: a checkpoint (.sphstate) or a run's particles.h5 (needs the
    /// hdf5 feature). The case is read from the file; the run's series goes on in the file's folder.
    #[arg(long, value_name = "FILE")]
    pub restart: Option<PathBuf>,
    /// With --restart on an HDF5 file: continue from its /Step#N [default: the last step with a state].
    #[arg(long, value_name = "N", requires = "restart")]
    pub step: Option<usize>,
    /// Output folder [default: a folder named after the case, next to it].
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Replace the earlier run's output in the output folder (other files there are kept).
    #[arg(long)]
    pub overwrite: bool,
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Simulated end time, in the case's time unit [default: control.end_time of the case].
    #[arg(long, value_name = "T")]
    pub end_time: Option<f64>,
}

/// `sph generate`.
#[derive(Debug, Subcommand)]
pub enum GenerateCommand {
    /// A box (cube) lattice with particles at cell centres; mass = density × spacing^D each.
    Cube(CubeArgs),
    /// A closed r,z profile revolved about an axis: rings of particles with exact (Pappus) masses.
    Revolve(RevolveArgs),
}

/// `sph generate cube`.
#[derive(Debug, Args)]
pub struct CubeArgs {
    /// Lower corner, 1 to 3 comma-separated coordinates (length unit); their number sets the dimension.
    #[arg(
        long,
        value_name = "X,Y,Z",
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub min: Vec<f64>,
    /// Upper corner, as many coordinates as --min (length unit).
    #[arg(
        long,
        value_name = "X,Y,Z",
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub max: Vec<f64>,
    /// Particle spacing (length unit); rounded to a whole number of cells per axis.
    #[arg(long, value_name = "D")]
    pub spacing: f64,
    /// Density (mass / length^D).
    #[arg(long, value_name = "RHO")]
    pub density: f64,
    /// Part id of the particles.
    #[arg(long, value_name = "ID", default_value_t = 1)]
    pub part: u32,
    /// Id of the first particle.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub first_id: u64,
    /// CSLH written to *SECTION_SPH and used for h = CSLH × spacing.
    #[arg(long, value_name = "CSLH", default_value_t = 1.2)]
    pub cslh: f64,
    /// Fill only part of the box along this axis (LS-PrePost's fill percentage) [default: none].
    #[arg(long, value_enum, value_name = "AXIS", requires = "fill_percent")]
    pub fill_axis: Option<Axis>,
    /// Percentage of the box filled along --fill-axis, from --min (0 < P <= 100).
    #[arg(long, value_name = "P", requires = "fill_axis")]
    pub fill_percent: Option<f64>,
    /// Output file: .k (LS-DYNA *NODE + *ELEMENT_SPH) or .vtu.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
}

/// `sph generate revolve`.
#[derive(Debug, Args)]
pub struct RevolveArgs {
    /// CSV of r,z points (an optional header line): a closed polygon in r >= 0.
    #[arg(long, value_name = "FILE.csv")]
    pub profile: PathBuf,
    /// Axis of revolution.
    #[arg(long, value_enum)]
    pub axis: Axis,
    /// Particle spacing (length unit).
    #[arg(long, value_name = "D")]
    pub spacing: f64,
    /// Density (mass / length³).
    #[arg(long, value_name = "RHO")]
    pub density: f64,
    /// Sector angle in degrees.
    #[arg(long, value_name = "DEG", default_value_t = 360.0)]
    pub angle: f64,
    /// Part id of the particles.
    #[arg(long, value_name = "ID", default_value_t = 1)]
    pub part: u32,
    /// Id of the first particle.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub first_id: u64,
    /// CSLH written to *SECTION_SPH and used for h = CSLH × spacing.
    #[arg(long, value_name = "CSLH", default_value_t = 1.2)]
    pub cslh: f64,
    /// The profile's own lattice for an axisymmetric model (IDIM = -2: x the radius, y the axis, masses
    /// per radian) instead of the revolved body; needs --axis y and the whole revolution.
    #[arg(long)]
    pub axisymmetric: bool,
    /// Output file: .k or .vtu.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
}

/// A coordinate axis.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

/// `sph convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input: a hexahedral mesh (.vtk, .vtu, .k with *ELEMENT_SOLID), particles (.k with *ELEMENT_SPH, sph
    /// .vtu), an LS-DYNA deck (with -o CASE.json) or a case (.json, with -o DECK.k).
    pub input: PathBuf,
    /// With a deck and -o CASE.json: write the case even though the deck uses keywords that would change
    /// the physics of its SPH parts and that sph does not have (they are left out, and listed).
    #[arg(long)]
    pub allow_unsupported: bool,
    /// Density (mass / length^3), for meshes and for particles given by volume.
    #[arg(long, value_name = "RHO")]
    pub density: Option<f64>,
    /// n: n³ particles per hexahedron, each with the exact volume of its sub-cell (1: the element centre).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub per_element: u32,
    /// Extra folder to look for *INCLUDE files of a .k mesh in (repeatable).
    #[arg(long, value_name = "DIR")]
    pub include_path: Vec<PathBuf>,
    /// CSLH for h = CSLH × particle spacing in the output.
    #[arg(long, value_name = "CSLH", default_value_t = 1.2)]
    pub cslh: f64,
    /// Output file: .k or .vtu.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
}

/// `sph info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// A particle file (.k, .vtu), a case (.json) or a run folder.
    pub file: PathBuf,
    /// CSLH (h = CSLH × spacing) for the neighbour and Shepard measures [default: a run frame's own h,
    /// else 1.2].
    #[arg(long, value_name = "CSLH")]
    pub cslh: Option<f64>,
    /// Density of a .k particle file's parts (which hold masses only), for the particles' volumes.
    #[arg(long, value_name = "RHO")]
    pub density: Option<f64>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}
