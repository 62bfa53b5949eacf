//! The fuzz targets as a plain test harness, on the stable compiler (`cargo test` in `fuzz/`):
//! each target gets its seed files, every committed crash (`fuzz/regressions/TARGET/*`) and a
//! stream of pseudo-random inputs (a fixed-seed generator: the same inputs on every run).
//!
//! `AGRI_FUZZ_REPLAY_N` sets how many pseudo-random inputs each target gets (default 200).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Files of `dir` (not recursive), sorted; none when it does not exist.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// xorshift64*: deterministic bytes without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| (self.next() >> 24) as u8).collect()
    }
}

/// Mutates `seed` a little: flips, deletes, duplicates or truncates a few bytes.
fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..1 + rng.next() % 4 {
        if v.is_empty() {
            break;
        }
        let i = (rng.next() as usize) % v.len();
        match rng.next() % 5 {
            0 => v[i] ^= 1 << (rng.next() % 8),
            1 => {
                v.remove(i);
            }
            2 => {
                let b = v[i];
                v.insert(i, b);
            }
            3 => v.truncate(i),
            _ => v[i] = b"0123456789.-e,[]{}\"<>/ "[(rng.next() % 23) as usize],
        }
    }
    v
}

fn replay_n() -> usize {
    std::env::var("AGRI_FUZZ_REPLAY_N").ok().and_then(|s| s.parse().ok()).unwrap_or(200)
}

fn run(target: &str, f: fn(&[u8]), seed_dirs: &[&str]) {
    let mut seeds: Vec<PathBuf> = Vec::new();
    for d in seed_dirs {
        seeds.extend(files(&root().join(d)));
    }
    seeds.extend(files(&root().join("fuzz/regressions").join(target)));
    let mut inputs: Vec<Vec<u8>> = Vec::new();
    for s in &seeds {
        match std::fs::read(s) {
            // Large seeds are replayed as they are, not mutated (each mutation plans them again).
            Ok(b) => inputs.push(b),
            Err(e) => panic!("{}: {e}", s.display()),
        }
    }
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ target.len() as u64);
    let small: Vec<Vec<u8>> = inputs.iter().filter(|b| b.len() <= 16_384).cloned().collect();
    for _ in 0..replay_n() {
        let v = if small.is_empty() || rng.next() % 3 == 0 {
            let n = (rng.next() % 512) as usize;
            rng.bytes(n)
        } else {
            let s = &small[(rng.next() as usize) % small.len()];
            mutate(&mut rng, s)
        };
        inputs.push(v);
    }
    for (i, b) in inputs.iter().enumerate() {
        let r = std::panic::catch_unwind(|| f(b));
        if let Err(e) = r {
            let msg = e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()));
            let dump = std::env::temp_dir().join(format!("agri-fuzz-{target}-{i}.bin"));
            let _ = std::fs::write(&dump, b);
            panic!("{target}: input {i} (written to {}) failed: {msg:?}", dump.display());
        }
    }
}

#[test]
fn field_geojson() {
    run("field_geojson", agri_fuzz::field_geojson, &["tests/bad_inputs", "fuzz/seeds/field_geojson"]);
}

#[test]
fn plan_geojson() {
    run("plan_geojson", agri_fuzz::plan_geojson, &["fuzz/seeds/plan_geojson"]);
}

#[test]
fn formats() {
    run("formats", agri_fuzz::formats, &["fields/raw", "crates/agri-formats/tests/data", "fuzz/seeds/formats"]);
}

#[test]
fn plan_field() {
    run("plan_field", agri_fuzz::plan_field, &["fuzz/seeds/plan_field"]);
}
