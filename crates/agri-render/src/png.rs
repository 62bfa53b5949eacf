//! PNG: the SVG rasterised by resvg (usvg parses it, tiny-skia paints it), with the system fonts
//! for its text.

use agri_core::{AgriError, Result};
use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

/// Font family asked for first (the SVG names it too); installed by Debian's `fonts-dejavu-core`.
const PREFERRED_FAMILY: &str = "DejaVu Sans";

/// The system fonts, loaded once per process (a scan of the font folders takes a while).
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        if db.faces().any(|f| f.families.iter().any(|(n, _)| n == PREFERRED_FAMILY)) {
            db.set_sans_serif_family(PREFERRED_FAMILY);
        }
        Arc::new(db)
    })
    .clone()
}

/// True when at least one system font was found: without one the PNG has no text (the SVG is
/// unaffected). On Debian or Ubuntu, `apt-get install fonts-dejavu-core` provides one.
pub fn fonts_available() -> bool {
    !fonts().is_empty()
}

/// Rasterises SVG text (as written by this crate, or any SVG) to PNG bytes at its own size.
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>> {
    let opt = usvg::Options { font_family: PREFERRED_FAMILY.to_string(), fontdb: fonts(), ..Default::default() };
    let tree = usvg::Tree::from_str(svg, &opt)
        .map_err(|e| AgriError::Internal(format!("the picture's SVG does not parse: {e}")))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| AgriError::Limit(format!("cannot allocate a {}x{} picture", size.width(), size.height())))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| AgriError::Internal(format!("cannot encode the PNG: {e}")))
}
