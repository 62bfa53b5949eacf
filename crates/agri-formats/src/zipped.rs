//! Zips: KMZ (a zip holding KML), a zipped TASKDATA folder, a zipped shapefile. The entry is
//! found by content and name inside the zip; its siblings (ISOXML external files, the
//! shapefile's `.dbf` and `.prj`) are the entries in the same folder of the zip.

use crate::model::Parsed;
use crate::{isoxml, kml, shp, text_of, Format, ImportError, ImportOptions, Input};
use std::io::{Cursor, Read};

/// Largest entry read, bytes: a field file is kilobytes; this stops zip bombs.
const MAX_ENTRY_BYTES: u64 = 256 * 1024 * 1024;

struct Zip {
    names: Vec<String>,
    archive: zip::ZipArchive<Cursor<Vec<u8>>>,
}

fn open(bytes: &[u8]) -> Result<Zip, ImportError> {
    let archive = zip::ZipArchive::new(Cursor::new(bytes.to_vec()))
        .map_err(|e| ImportError::invalid("zip", format!("the zip cannot be read: {e}")))?;
    let mut names: Vec<String> = archive.file_names().map(str::to_string).collect();
    names.sort();
    Ok(Zip { names, archive })
}

impl Zip {
    fn read(&mut self, name: &str) -> Result<Vec<u8>, ImportError> {
        let f = self.archive.by_name(name).map_err(|e| ImportError::invalid("zip", format!("entry {name}: {e}")))?;
        if f.size() > MAX_ENTRY_BYTES {
            return Err(ImportError::invalid("zip", format!("entry {name} is larger than {MAX_ENTRY_BYTES} bytes")));
        }
        let mut out = Vec::new();
        f.take(MAX_ENTRY_BYTES + 1)
            .read_to_end(&mut out)
            .map_err(|e| ImportError::invalid("zip", format!("entry {name}: {e}")))?;
        if out.len() as u64 > MAX_ENTRY_BYTES {
            return Err(ImportError::invalid("zip", format!("entry {name} is larger than {MAX_ENTRY_BYTES} bytes")));
        }
        Ok(out)
    }

    /// Entries whose base name ends with `suffix` (case-insensitive), directories and macOS
    /// resource forks left out.
    fn with_suffix(&self, suffix: &str) -> Vec<String> {
        self.names
            .iter()
            .filter(|n| {
                !n.ends_with('/') && !n.starts_with("__MACOSX/") && base(n).to_ascii_lowercase().ends_with(suffix)
            })
            .cloned()
            .collect()
    }

    /// The entry beside `entry` named `name` (case-insensitive).
    fn beside(&mut self, entry: &str, name: &str) -> Option<Vec<u8>> {
        let dir = dir(entry);
        let want = format!("{dir}{name}").to_ascii_lowercase();
        let found = self.names.iter().find(|n| n.to_ascii_lowercase() == want)?.clone();
        self.read(&found).ok()
    }
}

fn base(n: &str) -> &str {
    n.rsplit('/').next().unwrap_or(n)
}

fn dir(n: &str) -> &str {
    match n.rfind('/') {
        Some(i) => &n[..=i],
        None => "",
    }
}

fn taskdata(z: &Zip) -> Vec<String> {
    z.with_suffix("taskdata.xml").into_iter().filter(|n| base(n).eq_ignore_ascii_case("TASKDATA.XML")).collect()
}

fn one(list: Vec<String>, what: &str, format: &str) -> Result<String, ImportError> {
    match list.as_slice() {
        [one] => Ok(one.clone()),
        [] => Err(ImportError::invalid(format, format!("the zip holds no {what}"))),
        many => Err(ImportError::invalid(
            format,
            format!("the zip holds {} {what} files ({}): unzip it and give one", many.len(), many.join(", ")),
        )),
    }
}

/// The format of a zip, from its entries.
pub fn detect(input: &Input) -> Result<Format, ImportError> {
    let z = open(input.bytes)?;
    if !taskdata(&z).is_empty() {
        return Ok(Format::IsoXmlZip);
    }
    if !z.with_suffix(".kml").is_empty() {
        return Ok(Format::Kmz);
    }
    if !z.with_suffix(".shp").is_empty() {
        return Ok(Format::ShapefileZip);
    }
    let shown: Vec<&str> = z.names.iter().take(8).map(String::as_str).collect();
    Err(ImportError::UnknownFormat(format!(
        "{} is a zip without TASKDATA.XML, .kml or .shp (it holds {}{})",
        input.name,
        if shown.is_empty() { "nothing".to_string() } else { shown.join(", ") },
        if z.names.len() > shown.len() { ", ..." } else { "" }
    )))
}

/// Reads the field file inside a zip.
pub fn read(bytes: &[u8], format: Format, opts: &ImportOptions) -> Result<Parsed, ImportError> {
    let fname = format.as_str();
    match format {
        Format::IsoXmlZip => with_taskdata(bytes, |entry, text, sib| {
            let mut p = isoxml::read(text, sib, opts)?;
            p.notes.insert(0, format!("read {entry} from the zip"));
            Ok(p)
        }),
        Format::Kmz => {
            let mut z = open(bytes)?;
            let kmls = z.with_suffix(".kml");
            // KMZ convention: the main document is doc.kml at the root, or else the first .kml.
            let entry = kmls
                .iter()
                .find(|n| n.eq_ignore_ascii_case("doc.kml"))
                .cloned()
                .or_else(|| kmls.first().cloned())
                .unwrap_or_default();
            let data = z.read(&entry)?;
            let text =
                text_of(&data).ok_or_else(|| ImportError::invalid(fname, format!("{entry} is not UTF-8 text")))?;
            let mut p = kml::read(text, opts)?;
            if kmls.len() > 1 {
                p.notes.push(format!("read {entry}; the other KML files of the zip ({}) left out", kmls.len() - 1));
            }
            Ok(p)
        }
        Format::ShapefileZip => {
            let (shp, dbf, prj) = shapefile_parts(bytes)?;
            shp::read_parts(&shp, dbf, prj, opts)
        }
        _ => Err(ImportError::invalid(fname, "not a zip format")),
    }
}

/// Runs `f` on the TASKDATA.XML of an ISOXML zip: its entry name, its text, and the lookup of the
/// entries beside it (the external files and grid binaries), names matched without regard to
/// case.
pub(crate) fn with_taskdata<T>(
    bytes: &[u8],
    f: impl FnOnce(&str, &str, &dyn Fn(&str) -> Option<Vec<u8>>) -> Result<T, ImportError>,
) -> Result<T, ImportError> {
    let fname = Format::IsoXmlZip.as_str();
    let mut z = open(bytes)?;
    let entry = one(taskdata(&z), "TASKDATA.XML", fname)?;
    let data = z.read(&entry)?;
    let text =
        text_of(&data).ok_or_else(|| ImportError::invalid(fname, format!("{entry} is not UTF-8 text")))?.to_string();
    let cell = std::cell::RefCell::new(z);
    let sib = |name: &str| cell.borrow_mut().beside(&entry, name);
    f(&entry, &text, &sib)
}

/// The `.shp` of a zipped shapefile (the zip holds one) and the `.dbf` and `.prj` beside it.
pub(crate) fn shapefile_parts(bytes: &[u8]) -> Result<(Vec<u8>, Option<Vec<u8>>, Option<Vec<u8>>), ImportError> {
    let mut z = open(bytes)?;
    let entry = one(z.with_suffix(".shp"), ".shp", Format::ShapefileZip.as_str())?;
    let data = z.read(&entry)?;
    let stem = base(&entry).rsplit_once('.').map_or(base(&entry), |(s, _)| s).to_string();
    let dbf = z.beside(&entry, &format!("{stem}.dbf"));
    let prj = z.beside(&entry, &format!("{stem}.prj"));
    Ok((data, dbf, prj))
}
