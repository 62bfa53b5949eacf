//! `agri-cli`: plan, check and export spray missions for agricultural drones.
//!
//! Exit codes: 0 success (and a closed output pipe), 1 a check that found errors, 2 bad input
//! (invalid field or option, a limit exceeded, unreadable file), 3 a valid input that cannot be
//! planned, 70 an internal error, 130 interrupted (Ctrl-C, SIGTERM: no output half-written).

mod cmd_batch;
mod cmd_check;
mod cmd_export;
mod cmd_import;
mod cmd_plan;
mod cmd_render;
mod common;
mod interrupt;
mod plan_opts;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Coverage path planning for agricultural spraying drones.
#[derive(Parser, Debug)]
#[command(name = "agri-cli", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a spray mission over a field.
    Plan(cmd_plan::PlanArgs),
    /// Check a plan against its field with the independent checker.
    Check(cmd_check::CheckArgs),
    /// Draw a plan over its field as a picture (SVG or PNG).
    Render(cmd_render::RenderArgs),
    /// Export a plan as mission files for real aircraft (QGroundControl .plan, MAVLink .waypoints, KML, CSV).
    Export(cmd_export::ExportArgs),
    /// Import a field from farm software (KML/KMZ, ISOXML, Shapefile, WKT) as field GeoJSON.
    Import(cmd_import::ImportArgs),
    /// Plan many fields (a folder, or GeoJSON Lines) in parallel across the cores.
    Batch(cmd_batch::BatchArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    interrupt::install();
    let result = match cli.command {
        Command::Plan(a) => cmd_plan::run(a),
        Command::Check(a) => cmd_check::run(a),
        Command::Render(a) => cmd_render::run(a),
        Command::Export(a) => cmd_export::run(a),
        Command::Import(a) => cmd_import::run(a),
        Command::Batch(a) => cmd_batch::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => common::report(e),
    }
}
