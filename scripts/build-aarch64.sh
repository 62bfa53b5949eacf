#!/usr/bin/env bash
# Cross-builds the C library (crates/agri-capi) for aarch64 companion computers and checks that
# both libraries are aarch64 objects. Installs what it needs where it can: the target's standard
# library with rustup, the linker gcc-aarch64-linux-gnu with apt-get (Debian). Where neither can
# be installed (no rustup, no apt-get, no network) it says how and exits 0: the step needs the
# registries, not the project. A failed build once both are there fails.
# Usage: scripts/build-aarch64.sh [--release]
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET=aarch64-unknown-linux-gnu
PROFILE=debug
ARGS=()
if [ "${1:-}" = "--release" ]; then
    PROFILE=release
    ARGS=(--release)
fi

how() {
    echo "aarch64 build skipped: $1" >&2
    echo "  to build it: rustup target add $TARGET && apt-get install gcc-aarch64-linux-gnu &&" >&2
    echo "  CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc cargo build -p agri-capi --target $TARGET" >&2
    exit 0
}

# apt-get install PACKAGE, quietly, as root or with sudo; after an apt-get update if need be.
apt_install() {
    command -v apt-get >/dev/null 2>&1 || return 1
    local sudo=""
    [ "$(id -u)" = 0 ] || sudo="sudo -n"
    $sudo apt-get install -y -q "$1" >/dev/null 2>&1 \
        || { $sudo apt-get update -q >/dev/null 2>&1 && $sudo apt-get install -y -q "$1" >/dev/null 2>&1; }
}

if ! rustc --print sysroot >/dev/null 2>&1 || [ ! -d "$(rustc --print sysroot)/lib/rustlib/$TARGET" ]; then
    command -v rustup >/dev/null 2>&1 || how "no rustup to add the target's standard library"
    rustup target add "$TARGET" || how "rustup could not add $TARGET"
fi
if ! command -v aarch64-linux-gnu-gcc >/dev/null 2>&1; then
    apt_install gcc-aarch64-linux-gnu || how "no apt-get, or it could not install gcc-aarch64-linux-gnu"
fi

export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
cargo build --quiet -p agri-capi --target "$TARGET" "${ARGS[@]}"
OUT=target/$TARGET/$PROFILE
for lib in libagri_capi.so libagri_capi.a; do
    [ -f "$OUT/$lib" ] || { echo "aarch64: $OUT/$lib was not built" >&2; exit 1; }
done
# ELF e_machine (bytes 18-19, little-endian) is 183 (0xb7) for AArch64.
machine=$(od -An -tu2 -j18 -N2 "$OUT/libagri_capi.so" | tr -d ' ')
if [ "$machine" != 183 ]; then
    echo "aarch64: $OUT/libagri_capi.so is not an AArch64 object (e_machine $machine)" >&2
    exit 1
fi
# The static library holds the C API's symbols (nm reads it all: no early exit under pipefail).
if ! aarch64-linux-gnu-nm "$OUT/libagri_capi.a" 2>/dev/null | grep " T agri_plan$" >/dev/null; then
    echo "aarch64: $OUT/libagri_capi.a has no agri_plan" >&2
    exit 1
fi
echo "aarch64: $OUT/libagri_capi.so ($(du -h "$OUT/libagri_capi.so" | cut -f1)) and libagri_capi.a built"

# The C example linked statically for the board and run under qemu's user-mode emulation, where
# it can be installed: it plans a public field as the CLI does here (scripts/same-plan.py).
command -v qemu-aarch64 >/dev/null 2>&1 || apt_install qemu-user || true
if ! command -v qemu-aarch64 >/dev/null 2>&1; then
    echo "aarch64: no qemu-aarch64 (apt-get install qemu-user): the example is built, not run" >&2
fi
aarch64-linux-gnu-gcc -std=c11 -O1 -Wall -Werror -I crates/agri-capi/include examples/c/plan.c \
    "$OUT/libagri_capi.a" -lpthread -ldl -lm -o "$OUT/plan"
if command -v qemu-aarch64 >/dev/null 2>&1; then
    FIELD=fields/fiboa_at_withhole_4p0ha.geojson
    WORK=$(mktemp -d)
    trap 'rm -rf "$WORK"' EXIT
    qemu-aarch64 -L /usr/aarch64-linux-gnu "$OUT/plan" "$FIELD" '{"width": 5, "vehicles": 2}' "$WORK/board.geojson" \
        >"$WORK/log" 2>&1 || { cat "$WORK/log" >&2; echo "aarch64: the example failed under qemu" >&2; exit 1; }
    # The CLI of the workspace's test build (scripts/test-all.sh builds it first).
    [ -x target/debug/agri-cli ] || cargo build --quiet --workspace
    target/debug/agri-cli plan "$FIELD" --width 5 --vehicles 2 -o "$WORK/host.geojson" -q
    if ! scripts/same-plan.py "$WORK/board.geojson" "$WORK/host.geojson"; then
        echo "aarch64: the plan on aarch64 differs from the CLI's on this machine" >&2
        exit 1
    fi
    echo "aarch64: examples/c/plan.c under qemu-aarch64 planned $FIELD as agri-cli here" \
        "(the same path; the summary's figures equal within 1e-8, the libm's last bits)"
fi
