#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: installs what it needs first.
# Usage: scripts/test-all.sh
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
    echo "cargo is needed (https://rustup.rs)" >&2
    exit 1
fi

echo "== cargo fmt --check, workspace and fuzz/ (rustfmt.toml; run cargo fmt --all to fix)"
if cargo fmt --version >/dev/null 2>&1; then
    cargo fmt --all --check
    # The fuzz targets are a workspace of their own.
    cargo fmt --manifest-path fuzz/Cargo.toml --all --check
else
    echo "rustfmt is not installed: format check skipped (rustup component add rustfmt)" >&2
fi

echo "== cargo test (workspace: unit, integration, property and doc tests)"
cargo test --workspace --all-targets
cargo test --workspace --doc

echo "== onboard: the C library cross-built for aarch64 and its example run under qemu (docs/onboard.md)"
scripts/build-aarch64.sh

echo "== Python wheel: build with maturin, install in a fresh venv, pytest, stubtest"
scripts/test-python.sh

echo "== fuzz targets: build with cargo-fuzz and a short deterministic smoke run of each"
fuzz/run.sh smoke
