//! How `--prescription FILE` is read, for `plan`, `batch`, `check` and `render`: the format
//! detected from the content (GeoJSON, Shapefile, ISOXML TASKDATA.XML, its folder or zip) and
//! converted by `agri_formats::rx` to the prescription GeoJSON the core reads. The flags here
//! say how to read the file, not how to plan: they are not plan options (not in the core's
//! `PLAN_OPTIONS`).

use crate::common::{is_std, main_file, read_bytes, siblings_of};
use agri_core::field::LocalFrame;
use agri_core::prescription::{parse_prescription_geojson, Prescription};
use agri_core::AgriError;
use agri_formats::rx::{import_prescription, RxOptions};
use agri_formats::Input;
use clap::Args;
use std::path::Path;

/// The flags of [`RxFileArgs`], which the plan options' table test leaves out.
pub const RX_FILE_FLAGS: &[&str] =
    &["rate-attribute", "product-density-kg-l", "product-ml-per-1000", "prescription-task"];

/// How the prescription file is read.
#[derive(Args, Debug, Clone, Default, PartialEq)]
pub struct RxFileArgs {
    /// With --prescription: the attribute with the rate in litres per hectare (Shapefile .dbf
    /// field or GeoJSON property). Default rate_l_ha.
    #[arg(long, value_name = "NAME")]
    pub rate_attribute: Option<String>,
    /// With --prescription: the product's density, kg/L, to convert an ISOXML mass per area
    /// (kg/ha, fertilizer) to litres per hectare; without it such a prescription is refused.
    #[arg(long, value_name = "KG_L", allow_negative_numbers = true)]
    pub product_density_kg_l: Option<f64>,
    /// With --prescription: the volume of a thousand seeds (or plants) of the product, ml, to
    /// convert an ISOXML count per area (seeds/m², a seeding map) to litres per hectare
    /// (seeds/m² × ml ÷ 100); without it, or the product's own, such a prescription is refused.
    #[arg(long, value_name = "ML", allow_negative_numbers = true)]
    pub product_ml_per_1000: Option<f64>,
    /// With --prescription: the ISOXML task (id or designator) whose treatment zones or grid to
    /// read, when the file holds several (default: the task on --partfield).
    #[arg(long, value_name = "ID")]
    pub prescription_task: Option<String>,
    /// The field's partfield (`plan --partfield`), which chooses the task.
    #[arg(skip)]
    pub partfield: Option<String>,
}

impl RxFileArgs {
    /// Refuses these flags without `--prescription`.
    pub fn check_used(&self, prescription: Option<&Path>) -> Result<(), AgriError> {
        if prescription.is_some() {
            return Ok(());
        }
        let given = [
            self.rate_attribute.is_some(),
            self.product_density_kg_l.is_some(),
            self.product_ml_per_1000.is_some(),
            self.prescription_task.is_some(),
        ];
        match RX_FILE_FLAGS.iter().zip(given).find(|(_, g)| *g) {
            Some((name, _)) => Err(AgriError::option(*name, "is used only with --prescription")),
            None => Ok(()),
        }
    }

    /// Reads the prescription at `path` for a field in `frame`; every error is an invalid
    /// `--prescription` (exit 2) naming the zone or what is wrong.
    pub fn read(&self, path: &Path, frame: &LocalFrame) -> Result<Prescription, AgriError> {
        let bad = |m: String| AgriError::option("prescription", m);
        let file =
            if is_std(path) { path.to_path_buf() } else { main_file(path).map_err(|e| bad(format!("{e:#}")))? };
        let bytes = read_bytes(&file).map_err(|e| bad(format!("{e:#}")))?;
        let name = file.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        let sib = siblings_of(&file);
        let opts = RxOptions {
            rate_attribute: self.rate_attribute.clone(),
            product_density_kg_l: self.product_density_kg_l,
            product_ml_per_1000: self.product_ml_per_1000,
            task: self.prescription_task.clone(),
            partfield: self.partfield.clone(),
            local: !frame.is_geodetic(),
        };
        let rx = import_prescription(&Input::with_siblings(&name, &bytes, &*sib), &opts)
            .map_err(|e| bad(format!("{}: {e}", path.display())))?;
        for n in &rx.notes {
            crate::detail!("prescription: {n}");
        }
        parse_prescription_geojson(&rx.geojson, frame)
    }
}
