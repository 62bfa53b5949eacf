//! `agri-cli import`: a field from farm software (KML/KMZ, ISOXML TASKDATA or its zip or folder,
//! Shapefile, WKT) as the project's field GeoJSON.
//!
//! `--list` lists the fields a file holds; a file with several and no `--partfield` is refused
//! (exit 2) with the list, never imported at random. The result is checked with the project's
//! own field parser before it is written.

use crate::common::{is_std, main_file, read_bytes, siblings_of, write_atomic, Exit};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::AgriError;
use agri_formats::{import_field, list_fields, ImportError, ImportOptions, Input, DEFAULT_POINT_RADIUS_M};
use anyhow::Result;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Options of `import`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The file: .kml, .kmz, TASKDATA.XML (or its folder, or a zip of it), .shp (with .dbf and
    /// .prj beside it, or zipped), .wkt. The format is read from the content.
    pub file: PathBuf,
    /// The field to import, by id or name (ISOXML partfield, KML placemark, shapefile record).
    #[arg(long)]
    pub partfield: Option<String>,
    /// List the fields the file holds and exit.
    #[arg(long)]
    pub list: bool,
    /// With --list: print the list as JSON.
    #[arg(long)]
    pub json: bool,
    /// A KML placemark or shapefile record (by name) to take as an obstacle; repeatable.
    #[arg(long = "obstacle")]
    pub obstacles: Vec<String>,
    /// A KML placemark or shapefile record (by name) to take as a no-spray zone; repeatable.
    #[arg(long = "no-spray")]
    pub no_spray: Vec<String>,
    /// Radius given to point obstacles that carry none, metres.
    #[arg(long, default_value_t = DEFAULT_POINT_RADIUS_M)]
    pub point_radius: f64,
    /// Coordinates are local metres (x east, y north), not lon/lat (WKT, shapefile without .prj).
    #[arg(long)]
    pub local: bool,
    /// Output field GeoJSON (written atomically); standard output without it.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

fn import_error(path: &Path, e: ImportError) -> anyhow::Error {
    Exit { code: 2, message: format!("{}: {e}", path.display()) }.into()
}

/// Runs `import`.
pub fn run(a: ImportArgs) -> Result<ExitCode> {
    // `-`: the bytes from standard input, the format read from them, no sibling files.
    let path = if is_std(&a.file) { a.file.clone() } else { main_file(&a.file)? };
    let bytes = read_bytes(&path)?;
    let sib = siblings_of(&path);
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let input = Input::with_siblings(&name, &bytes, &*sib);
    let opts = ImportOptions {
        partfield: a.partfield.clone(),
        obstacles: a.obstacles.clone(),
        no_spray: a.no_spray.clone(),
        point_radius_m: a.point_radius,
        local: a.local,
    };
    if a.list {
        let (format, list) = list_fields(&input, &opts).map_err(|e| import_error(&path, e))?;
        if a.json {
            println!("{}", serde_json::to_string(&serde_json::json!({"format": format.as_str(), "fields": list}))?);
        } else {
            println!("{}: {} field(s) ({})", path.display(), list.len(), format.as_str());
            for f in &list {
                println!("{f}");
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    let imported = import_field(&input, &opts).map_err(|e| import_error(&path, e))?;
    let text = serde_json::to_string(&imported.geojson)?;
    // The project's own field parser is the judge of the result: a field it refuses is not
    // written.
    match parse_field_geojson(&text, &ParseOptions::default()) {
        Ok(_) => {}
        Err(AgriError::Internal(m)) => crate::info!("agri-cli: warning: the imported field could not be checked ({m})"),
        Err(e) => {
            return Err(Exit {
                code: 2,
                message: format!("{}: field {}: the imported field is not valid: {e}", path.display(), imported.field),
            }
            .into())
        }
    }
    for n in &imported.notes {
        crate::info!("note: {n}");
    }
    match &a.output {
        Some(out) => {
            write_atomic(out, text.as_bytes())?;
            crate::info!(
                "{}: field {} ({}) written to {}",
                path.display(),
                imported.field,
                imported.format.as_str(),
                out.display()
            );
        }
        None => println!("{text}"),
    }
    Ok(ExitCode::SUCCESS)
}
