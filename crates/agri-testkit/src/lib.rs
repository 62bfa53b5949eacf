//! What the workspace's top-level tests (`tests/`), benchmarks (`benches/`) and examples share:
//! where the sample fields are (`fields/`) and how to list them. A crate of its own so that the
//! root `Cargo.toml` stays a virtual workspace.

use geo::{Coord, LineString, Polygon};
use std::path::{Path, PathBuf};

/// `f` of every item on `threads` threads (each taking the next item), the results in the items'
/// order: the slow tests that plan every public field use the machine's two cores.
pub fn map_on_threads<T: Sync, R: Send>(items: &[T], threads: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(Vec::with_capacity(items.len()));
    std::thread::scope(|sc| {
        for _ in 0..threads.max(1) {
            sc.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(item) = items.get(i) else { break };
                let r = f(item);
                done.lock().unwrap_or_else(std::sync::PoisonError::into_inner).push((i, r));
            });
        }
    });
    let mut runs = done.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner);
    runs.sort_by_key(|(i, _)| *i);
    runs.into_iter().map(|(_, r)| r).collect()
}

/// A star-shaped polygon around the origin for property tests: one vertex per radius, at even
/// angles, vertex `i` at `size × (inner + spread × radii[i])` (radii in [0, 1]).
pub fn star_polygon(size: f64, radii: &[f64], (inner, spread): (f64, f64)) -> Polygon<f64> {
    let n = radii.len();
    let mut pts: Vec<Coord<f64>> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let r = size * (inner + spread * radii[i]);
            Coord { x: r * a.cos(), y: r * a.sin() }
        })
        .collect();
    pts.push(pts[0]);
    Polygon::new(LineString::from(pts), vec![])
}

/// The repository's root folder.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The folder of sample fields (`fields/`).
pub fn fields_dir() -> PathBuf {
    repo_root().join("fields")
}

/// Every sample field file (`fields/*.geojson`), sorted by name.
pub fn public_fields() -> Vec<PathBuf> {
    geojson_files(&fields_dir())
}

/// Every `*.geojson` file in `dir`, sorted by name (none when `dir` cannot be read).
pub fn geojson_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "geojson"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The file stem of a path, for tables.
pub fn stem(p: &Path) -> String {
    p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

/// A generated typical parcel, local metres: its outer ring (closed, counter-clockwise) and,
/// on some, one round obstacle inside (a tree or a pole: centre and radius).
#[derive(Debug, Clone, PartialEq)]
pub struct TypicalParcel {
    /// Outer ring, closed (first point repeated last), counter-clockwise.
    pub ring: Vec<[f64; 2]>,
    /// One round obstacle inside, on about one parcel in four: (centre, radius m).
    pub tree: Option<([f64; 2], f64)>,
    /// Its area, m² (of the ring).
    pub area_m2: f64,
}

/// A step of the SplitMix64 generator: the parcels are the same on every machine and run.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Typical parcel number `seed` (the fleet's sortie table in docs/results.md uses seeds 0 to
/// 39): a quadrilateral to hexagon of about 0.5 to 20 ha (log-uniform before its corners move), 1 to 4 times as long as wide,
/// turned anywhere, its corners pulled off the rectangle's by up to a tenth of its width, and on
/// about one in four a tree of 1 to 4 m radius inside.
pub fn typical_parcel(seed: u64) -> TypicalParcel {
    let mut st = seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x5DEE_CE66;
    let mut r = || splitmix(&mut st);
    let area = 5_000.0 * (200_000.0f64 / 5_000.0).powf(r());
    let aspect = 1.0 + 3.0 * r();
    let (w, l) = ((area / aspect).sqrt(), (area * aspect).sqrt());
    let turn = std::f64::consts::PI * r();
    let n = 4 + (r() * 3.0) as usize;
    // Corners of the rectangle, and more points on its long sides for 5 and 6 corners.
    let mut pts: Vec<[f64; 2]> = vec![[0.0, 0.0], [l, 0.0]];
    if n >= 5 {
        pts.push([l, w * (0.3 + 0.4 * r())]);
    }
    pts.push([l, w]);
    if n >= 6 {
        pts.push([l * (0.3 + 0.4 * r()), w]);
    }
    pts.push([0.0, w]);
    let jitter = 0.1 * w;
    let (c, s) = (turn.cos(), turn.sin());
    let mut ring: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| {
            let (x, y) = (p[0] + jitter * (2.0 * r() - 1.0), p[1] + jitter * (2.0 * r() - 1.0));
            [x * c - y * s, x * s + y * c]
        })
        .collect();
    ring.push(ring[0]);
    let a2: f64 = ring.windows(2).map(|e| e[0][0] * e[1][1] - e[1][0] * e[0][1]).sum();
    let tree = (r() < 0.25).then(|| {
        let (x, y) = (l * (0.3 + 0.4 * r()), w * (0.3 + 0.4 * r()));
        ([x * c - y * s, x * s + y * c], 1.0 + 3.0 * r())
    });
    TypicalParcel { ring, tree, area_m2: 0.5 * a2.abs() }
}

/// Parcels a row of [`typical_parcel_geojson`]'s grid holds.
const PARCELS_PER_ROW: u64 = 100;
/// Distance between neighbouring parcels of that grid, m: more than the largest parcel's length.
const PARCEL_SPACING_M: f64 = 1_500.0;

/// Typical parcel number `seed` as a one-line GeoJSON field document in WGS84 lon/lat (9
/// decimals), as a GeoJSON Lines file of parcels has them: a FeatureCollection of the field and,
/// when the parcel has one, its tree (a Point obstacle with `radius_m`). Parcels lie on a grid of
/// [`PARCEL_SPACING_M`] around `origin` (`[lon, lat]`), [`PARCELS_PER_ROW`] a row, each placed by
/// the azimuthal equidistant projection at its own grid point (the geodesic destination).
pub fn typical_parcel_geojson(seed: u64, origin: [f64; 2]) -> String {
    use geo::{Destination, Geodesic, Point};
    let p = typical_parcel(seed);
    let (col, row) = ((seed % PARCELS_PER_ROW) as f64, (seed / PARCELS_PER_ROW) as f64);
    let o = Point::new(origin[0], origin[1]);
    let at = |x: f64, y: f64| -> String {
        let (x, y) = (x + col * PARCEL_SPACING_M, y + row * PARCEL_SPACING_M);
        let q = Geodesic.destination(o, x.atan2(y).to_degrees(), x.hypot(y));
        format!("[{:.9},{:.9}]", q.x(), q.y())
    };
    let ring: Vec<String> = p.ring.iter().map(|c| at(c[0], c[1])).collect();
    let mut doc = format!(
        r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","properties":{{"name":"parcel_{seed}"}},"geometry":{{"type":"Polygon","coordinates":[[{}]]}}}}"#,
        ring.join(",")
    );
    if let Some((c, r)) = p.tree {
        doc += &format!(
            r#",{{"type":"Feature","properties":{{"role":"obstacle","radius_m":{r:.2}}},"geometry":{{"type":"Point","coordinates":{}}}}}"#,
            at(c[0], c[1])
        );
    }
    doc + "]}"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typical_parcels_are_repeatable_and_in_range() {
        assert_eq!(typical_parcel(7), typical_parcel(7));
        assert_ne!(typical_parcel(7), typical_parcel(8));
        let mut trees = 0;
        for seed in 0..200 {
            let p = typical_parcel(seed);
            // Corners pulled by up to a tenth of the width change the area by a few tenths.
            assert!(p.area_m2 > 0.35 * 5_000.0 && p.area_m2 < 1.4 * 200_000.0, "{seed}: {}", p.area_m2);
            assert!(p.ring.len() >= 5 && p.ring.first() == p.ring.last(), "{seed}");
            trees += usize::from(p.tree.is_some());
        }
        assert!((20..=80).contains(&trees), "{trees} trees");
    }

    #[test]
    fn typical_parcel_documents_are_one_line_lon_lat_with_the_tree() {
        let origin = [5.0, 52.0];
        let (a, b) = (typical_parcel_geojson(3, origin), typical_parcel_geojson(3, origin));
        assert_eq!(a, b);
        assert!(!a.contains('\n'));
        let with_tree = (0..20).find(|&s| typical_parcel(s).tree.is_some()).unwrap();
        let without = (0..20).find(|&s| typical_parcel(s).tree.is_none()).unwrap();
        assert!(typical_parcel_geojson(with_tree, origin).contains(r#""role":"obstacle","radius_m":"#));
        assert!(!typical_parcel_geojson(without, origin).contains("obstacle"));
        // Near the origin: parcel 0 within a kilometre, parcel 101 about 1.5 km north and east.
        let first = |d: &str| -> [f64; 2] {
            let at = d.find("[[[").unwrap() + 3;
            let v: Vec<f64> = d[at..].split(']').next().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1]]
        };
        let p0 = first(&typical_parcel_geojson(0, origin));
        assert!((p0[0] - 5.0).abs() < 0.02 && (p0[1] - 52.0).abs() < 0.02, "{p0:?}");
        let p = first(&typical_parcel_geojson(101, origin));
        assert!(p[0] > 5.0 && p[1] > 52.005 && p[1] < 52.03, "{p:?}");
    }

    #[test]
    fn the_sample_fields_are_found() {
        let fields = public_fields();
        assert!(fields.len() >= 50, "{} sample fields in {}", fields.len(), fields_dir().display());
        assert!(fields.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(stem(Path::new("fields/a_b.geojson")), "a_b");
    }

    /// tests/Cargo.toml lists its targets by hand (the package lives in `tests/`, where cargo
    /// would look for them in `tests/tests/`): every `tests/*.rs`, `benches/*.rs` and
    /// `examples/*.rs` file must be listed, or it would silently never run.
    #[test]
    fn every_workspace_test_bench_and_example_is_a_target() {
        let manifest = std::fs::read_to_string(repo_root().join("tests/Cargo.toml")).unwrap();
        for (dir, prefix) in [("tests", ""), ("benches", "../benches/"), ("examples", "../examples/")] {
            let mut n = 0;
            for e in std::fs::read_dir(repo_root().join(dir)).unwrap() {
                let p = e.unwrap().path();
                if p.extension().is_some_and(|x| x == "rs") {
                    let file = p.file_name().unwrap().to_string_lossy().into_owned();
                    let entry = format!("path = \"{prefix}{file}\"");
                    assert!(manifest.contains(&entry), "{dir}/{file} is not a target of tests/Cargo.toml ({entry})");
                    n += 1;
                }
            }
            assert!(n > 0, "no .rs file in {dir}/");
        }
    }
}
