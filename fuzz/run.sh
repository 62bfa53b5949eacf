#!/usr/bin/env bash
# Builds the fuzz targets with cargo-fuzz (libFuzzer, AddressSanitizer) and runs each for a while.
#
# Usage: fuzz/run.sh smoke | SECONDS_PER_TARGET [TARGET...]
#   fuzz/run.sh smoke        # the CI smoke run: a fixed seed and a fixed number of runs per
#                            # target (a few seconds each), so that it is the same on every run
#   fuzz/run.sh 600          # ten minutes of every target
#   fuzz/run.sh 600 formats  # ten minutes of one target
#
# Needs cargo-fuzz (installed here with `cargo install cargo-fuzz --locked` when missing) and a
# compiler that takes -Z flags (-Zsanitizer=address and the coverage instrumentation): the
# machine's one stable toolchain with RUSTC_BOOTSTRAP=1, which is what the project's machines
# have; AGRI_FUZZ_TOOLCHAIN=nightly uses a nightly toolchain instead where rustup has one.
# Seeds: fuzz/seeds/TARGET plus the repository's own inputs (sample fields, the bad-input corpus,
# the import samples); the corpus grows in fuzz/corpus/TARGET, crashes land in
# fuzz/artifacts/TARGET (both ignored by git). A crash makes the script exit non-zero: copy the
# input to fuzz/regressions/TARGET/ and add a test named after the bug to tests/regression.rs.
# AGRI_FUZZ_KEEP_GOING=1 runs libFuzzer in fork mode, which goes on after a crash (or a timeout)
# and keeps every one found, for long runs.
set -euo pipefail
cd "$(dirname "$0")"

secs="${1:-smoke}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(field_geojson plan_geojson formats plan_field)
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "== installing cargo-fuzz"
    cargo install cargo-fuzz --locked
fi

toolchain=()
if [ -n "${AGRI_FUZZ_TOOLCHAIN:-}" ]; then
    toolchain=(+"$AGRI_FUZZ_TOOLCHAIN")
else
    export RUSTC_BOOTSTRAP=1
fi

# Runs of each target in the smoke run: about 3 s of each on one core.
runs_of() {
    case "$1" in
        field_geojson) echo 4000 ;;
        plan_geojson) echo 30000 ;;
        formats) echo 4000 ;;
        plan_field) echo 300 ;;
    esac
}

# Per target: its seed folders (relative to fuzz/), and the largest input the fuzzer makes.
seeds_of() {
    case "$1" in
        field_geojson) echo "seeds/field_geojson ../tests/bad_inputs" ;;
        plan_geojson) echo "seeds/plan_geojson" ;;
        formats) echo "seeds/formats ../crates/agri-formats/tests/data" ;;
        plan_field) echo "seeds/plan_field" ;;
    esac
}

echo "== cargo fuzz build ${toolchain[*]:-(stable, RUSTC_BOOTSTRAP=1)}"
cargo "${toolchain[@]}" fuzz build
extra=()
if [ -n "${AGRI_FUZZ_KEEP_GOING:-}" ]; then
    extra=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
fi
status=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    # The smoke run starts from the committed seeds alone (a fresh corpus folder), so that it is
    # the same run everywhere; long runs grow fuzz/corpus/TARGET.
    out="corpus/$t"
    if [ "$secs" = smoke ]; then
        out="$(mktemp -d)"
    fi
    if [ "$secs" = smoke ]; then
        budget=(-seed=1 -runs="$(runs_of "$t")")
        echo "== fuzz $t: $(runs_of "$t") runs"
    else
        budget=(-max_total_time="$secs")
        echo "== fuzz $t for ${secs}s"
    fi
    # shellcheck disable=SC2046
    if ! cargo "${toolchain[@]}" fuzz run "$t" "$out" $(seeds_of "$t") -- \
        "${budget[@]}" -timeout=30 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 "${extra[@]}" \
        2>"artifacts/$t/log.txt"; then
        echo "!! $t: crash or error, see fuzz/artifacts/$t/log.txt" >&2
        tail -n 40 "artifacts/$t/log.txt" >&2
        status=1
    fi
    if [ "$secs" = smoke ]; then
        rm -rf "$out"
    fi
    grep -E "^stat::number_of_executed_units|^Done|^#[0-9]+.*DONE" "artifacts/$t/log.txt" | tail -n 2 || true
    ls "artifacts/$t" | grep -E "^(crash|timeout|oom|leak)-" || true
done
exit $status
