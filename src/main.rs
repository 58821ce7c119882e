//! The `sph` command: parses the command line and hands over to one module per subcommand.

mod cli;
mod convert;
mod deck;
mod failure;
mod generate;
mod info;
mod output_dir;
mod particle_io;
mod paths;
mod plot;
mod run;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    let level = match (cli.quiet, cli.verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        _ => "debug",
    };
    env_logger::Builder::from_env(env_logger::Env::default().filter_or("SPH_LOG", level))
        .format_timestamp(None)
        .format_target(false)
        .init();
    let result = match &cli.command {
        cli::Command::Run(a) => run::run(a, cli.quiet),
        cli::Command::Generate(g) => generate::generate(g, cli.quiet),
        cli::Command::Convert(a) => convert::convert(a, cli.quiet),
        cli::Command::Info(a) => info::info(a),
        cli::Command::Plot(a) => plot::plot(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {f}");
            ExitCode::from(f.code)
        }
    }
}
