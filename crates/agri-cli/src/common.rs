//! What the subcommands share: reading inputs, atomic output, errors to exit codes.

use agri_core::field::{parse_field_geojson, FieldInput, ParseOptions};
use agri_core::AgriError;
use agri_formats::{detect_format, import_field, Format, ImportError, ImportOptions, Input};
use anyhow::{Context, Result};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU8, Ordering};

/// An error the CLI reports with a given exit code.
#[derive(Debug)]
pub struct Exit {
    /// Exit code.
    pub code: u8,
    /// Message, one line.
    pub message: String,
}

impl std::fmt::Display for Exit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Exit {}

/// How much goes to stderr besides errors: 0 (`--quiet`) nothing, 1 notes, warnings and the
/// summary lines (the default), 2 (`--verbose`) also each stage and its time.
static VERBOSITY: AtomicU8 = AtomicU8::new(1);

/// Sets the verbosity (see [`verbosity`]); `main` sets it once from `--quiet` / `--verbose`.
pub fn set_verbosity(v: u8) {
    VERBOSITY.store(v, Ordering::Relaxed);
}

/// 0 quiet, 1 normal, 2 verbose.
pub fn verbosity() -> u8 {
    VERBOSITY.load(Ordering::Relaxed)
}

/// A note, warning or summary line on stderr, left out with `--quiet`.
#[macro_export]
macro_rules! info {
    ($($t:tt)*) => {
        if $crate::common::verbosity() >= 1 {
            eprintln!($($t)*);
        }
    };
}

/// A stage and its time on stderr, with `--verbose` only.
#[macro_export]
macro_rules! detail {
    ($($t:tt)*) => {
        if $crate::common::verbosity() >= 2 {
            eprintln!("agri-cli: {}", format_args!($($t)*));
        }
    };
}

/// The exit code of a core error.
pub fn core_exit(e: &AgriError) -> u8 {
    e.kind().exit_code()
}

/// Prints an error on stderr and gives its exit code.
pub fn report(e: anyhow::Error) -> ExitCode {
    if let Some(io) = e.downcast_ref::<std::io::Error>() {
        if io.kind() == std::io::ErrorKind::BrokenPipe {
            return ExitCode::SUCCESS;
        }
    }
    let (code, msg) = exit_and_message(&e);
    eprintln!("agri-cli: error: {msg}");
    ExitCode::from(code)
}

/// The exit code of an error (its [`Exit`], the core error's, else 2: bad input) and its message
/// on one line, the causes joined with ": ".
pub fn exit_and_message(e: &anyhow::Error) -> (u8, String) {
    let code = if let Some(x) = e.downcast_ref::<Exit>() {
        x.code
    } else if let Some(c) = e.downcast_ref::<AgriError>() {
        core_exit(c)
    } else {
        2
    };
    let mut msg = format!("{e}");
    for cause in e.chain().skip(1) {
        msg.push_str(&format!(": {cause}"));
    }
    (code, msg.replace('\n', " "))
}

/// True for the file name `-`: standard input where a file is read, standard output where one is
/// written.
pub fn is_std(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Refuses standard input (`-`) for more than one of `inputs`: it can be read once.
pub fn one_stdin(inputs: &[&Path]) -> Result<()> {
    if inputs.iter().filter(|p| is_std(p)).count() > 1 {
        return Err(
            Exit { code: 2, message: "standard input (-) given for two inputs: it can be read once".into() }.into()
        );
    }
    Ok(())
}

/// The bytes of `path`, or of standard input for `-`, naming the file in the error.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    if is_std(path) {
        let mut bytes = Vec::new();
        std::io::stdin().lock().read_to_end(&mut bytes).context("cannot read standard input")?;
        return Ok(bytes);
    }
    std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))
}

/// Reads a text file (standard input for `-`), naming it in the error.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
    String::from_utf8(bytes).map_err(|_| {
        anyhow::Error::new(AgriError::field("the file is not UTF-8 text (not GeoJSON)", path.display().to_string()))
    })
}

/// Reads and parses a field file of any format `import` takes (see [`field_text`]); errors
/// name the file.
pub fn read_field(path: &Path, origin: Option<[f64; 2]>) -> Result<FieldInput> {
    read_field_from(path, &ParseOptions::default().with_origin(origin), None)
        .map(|(input, _)| input)
        .map_err(|e| e.context(format!("{}", path.display())))
}

/// Reads and parses a field file of any format `import` takes, the field chosen by `partfield`
/// where the file holds several; errors do not name the file (the caller does). Returns the
/// field and the import's notes (what it left out or assumed). `opts`: the origin and how far
/// from the field it may lie.
pub fn read_field_from(path: &Path, opts: &ParseOptions, partfield: Option<&str>) -> Result<(FieldInput, Vec<String>)> {
    let (text, notes) = field_text(path, partfield)?;
    Ok((parse_field_geojson(&text, opts)?, notes))
}

/// A lookup of the files beside an input by name (see [`siblings_of`]).
pub type SiblingLookup = Box<dyn Fn(&str) -> Option<Vec<u8>>>;

/// The sibling lookup of `path` ([`agri_formats::sibling_files`]), none for standard input
/// (`-`: there is no folder; a shapefile needs its .dbf and .shx beside it, so it is read from a
/// folder or a zip).
pub fn siblings_of(path: &Path) -> SiblingLookup {
    if is_std(path) {
        Box::new(|_: &str| None)
    } else {
        Box::new(agri_formats::sibling_files(path))
    }
}

/// The file to read: the path itself, or TASKDATA.XML inside a folder.
pub fn main_file(p: &Path) -> Result<PathBuf> {
    if !p.is_dir() {
        return Ok(p.to_path_buf());
    }
    let rd = std::fs::read_dir(p).with_context(|| format!("cannot read the folder {}", p.display()))?;
    for e in rd.flatten() {
        if e.file_name().to_string_lossy().eq_ignore_ascii_case("TASKDATA.XML") {
            return Ok(e.path());
        }
    }
    Err(Exit { code: 2, message: format!("{} is a folder without TASKDATA.XML: give the field file", p.display()) }
        .into())
}

/// A field file as field GeoJSON text, whatever format `import` takes: the format is detected
/// from the content (agri-formats); GeoJSON, and text that is none of the formats (so that its
/// JSON errors are reported as before), are read as they are; any other format is imported, the
/// field chosen by `partfield` where the file holds several (refused with the list, exit 2, as
/// `import` refuses it). Errors do not name the file: the caller does. Returns the text and the
/// import's notes.
pub fn field_text(path: &Path, partfield: Option<&str>) -> Result<(String, Vec<String>)> {
    // `-`: the field's bytes from standard input, the format read from them.
    let file = if is_std(path) { path.to_path_buf() } else { main_file(path)? };
    let bytes = read_bytes(&file)?;
    let name = file.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let sib = siblings_of(&file);
    let input = Input::with_siblings(&name, &bytes, &*sib);
    let bad = |m: String| anyhow::Error::new(Exit { code: 2, message: m });
    match detect_format(&input) {
        Ok(Format::GeoJson) | Err(ImportError::UnknownFormat(_)) => {
            if let Some(p) = partfield {
                return Err(bad(format!(
                    "--partfield {p}: a GeoJSON field file holds one field (--partfield chooses in ISOXML, KML or shapefiles)"
                )));
            }
            let text = String::from_utf8(bytes).map_err(|_| {
                anyhow::Error::new(AgriError::field(
                    "the file is not UTF-8 text (not GeoJSON)",
                    path.display().to_string(),
                ))
            })?;
            Ok((text, vec![]))
        }
        Ok(_) | Err(_) => {
            let opts = ImportOptions { partfield: partfield.map(str::to_string), ..Default::default() };
            let imported = import_field(&input, &opts).map_err(|e| bad(e.to_string()))?;
            Ok((serde_json::to_string(&imported.geojson)?, imported.notes))
        }
    }
}

/// Parses "a,b" into two finite numbers.
pub fn parse_pair(s: &str) -> std::result::Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!("expected two numbers as lon,lat (or x,y), got {s:?}"));
    }
    let mut out = [0.0; 2];
    for (i, p) in parts.iter().enumerate() {
        let v: f64 = p.parse().map_err(|_| format!("{p:?} is not a number"))?;
        if !v.is_finite() {
            return Err(format!("{p:?} is not a finite number"));
        }
        out[i] = v;
    }
    Ok(out)
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, then a rename, so an
/// interrupted run never leaves a half-written file (and, with [`crate::interrupt`], no
/// temporary file either).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, true, |w| w.write_all(bytes))
}

/// [`write_atomic`] of what `write` writes, for an output too large to hold in memory first
/// (`write` gets a buffered writer). With `sync` the file's data reach the disk (fsync) before
/// the rename, so that even a power cut leaves it whole or absent; without, an interrupted run
/// still does, but a power cut may leave the last files written empty.
pub fn write_atomic_with(
    path: &Path,
    sync: bool,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    if is_std(path) {
        let mut out = std::io::stdout().lock();
        write(&mut out).and_then(|()| out.flush()).context("cannot write standard output")?;
        return Ok(());
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    // Created and registered under the lock, so that the signal handler removes it should the
    // run be interrupted before the rename (see `crate::interrupt`).
    let mut tmp = {
        let mut pending = crate::interrupt::lock();
        let tmp = tempfile::NamedTempFile::new_in(dir)
            .with_context(|| format!("cannot create a temporary file in {}", dir.display()))?;
        pending.push(tmp.path().to_path_buf());
        tmp
    };
    let tmp_path = tmp.path().to_path_buf();
    let unregister = |pending: &mut Vec<PathBuf>| pending.retain(|p| *p != tmp_path);
    let written = {
        let mut w = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut w).and_then(|()| w.flush())
    }
    .with_context(|| format!("cannot write {}", path.display()));
    if let Err(e) = written {
        unregister(&mut crate::interrupt::lock());
        return Err(e); // dropping `tmp` removes the file
    }
    if sync {
        tmp.as_file().sync_all().ok();
    }
    // tempfile creates the file readable by its owner only; an output file is an ordinary one.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = tmp.as_file().set_permissions(std::fs::Permissions::from_mode(0o644));
    }
    // Renamed and unregistered under the lock: the handler either waits for the rename or has
    // removed the file (and then never lets the lock go).
    let mut pending = crate::interrupt::lock();
    let done = tmp.persist(path).map_err(|e| e.error);
    unregister(&mut pending);
    drop(pending);
    done.with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
