//! Writes generated typical parcels as GeoJSON Lines, the input of the batch throughput
//! measurements (docs/benchmarks.md): `cargo run --release -p agri-testkit --example parcels --
//! N [FIRST_SEED] > parcels.geojsonl` writes parcels FIRST_SEED (default 0) to FIRST_SEED + N - 1,
//! one field document a line, on a grid around 5° E, 52° N.

use std::io::Write;

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: Option<u64>| -> Option<u64> { args.get(i).map_or(default, |a| a.parse().ok()) };
    let (Some(n), Some(first)) = (number(0, None), number(1, Some(0))) else {
        eprintln!("usage: parcels N [FIRST_SEED] > parcels.geojsonl");
        return std::process::ExitCode::from(2);
    };
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for seed in first..first + n {
        if writeln!(out, "{}", agri_testkit::typical_parcel_geojson(seed, [5.0, 52.0])).is_err() {
            return std::process::ExitCode::from(2);
        }
    }
    if out.flush().is_err() {
        return std::process::ExitCode::from(2);
    }
    std::process::ExitCode::SUCCESS
}
