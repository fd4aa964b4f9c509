#!/usr/bin/env bash
# Build the no_std / no-alloc Cortex-M4F firmware (release) and run it under QEMU
# (mps2-an386, semihosting).
#
# Exit status: 0 if the firmware ran and reported success. Non-zero on any build, check
# or run failure, including a timeout. It prints "skipping: <reason>" and exits 0 ONLY
# when the Rust target or qemu-system-arm is missing and cannot be installed.
#
# Environment:
#   MCU_TIMEOUT  seconds for the QEMU run (default 60)
#   MCU_JOBS     cargo build jobs (default 1; the machine is small)
#   MCU_NO_APT=1 never try apt-get for qemu-system-arm / binutils-arm-none-eabi
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")"

TARGET=thumbv7em-none-eabihf
MACHINE=mps2-an386
BIN=limbkin-mcu
TIMEOUT_S=${MCU_TIMEOUT:-60}
JOBS=${MCU_JOBS:-1}
ELF="${CARGO_TARGET_DIR:-target}/$TARGET/release/$BIN"
# what the firmware printed, for the host comparison (crates/limbkin-core/examples/mcu_reference.rs)
OUTPUT="${CARGO_TARGET_DIR:-target}/qemu-output.txt"
rm -f "$OUTPUT"

skip() { echo "skipping: $*"; exit 0; }
fail() { echo "FAIL: $*" >&2; exit 1; }

command -v cargo >/dev/null 2>&1 || fail "cargo not found"

# Try installing Debian packages, only as root with apt-get, and quietly.
apt_install() {
    [ "${MCU_NO_APT:-0}" = 1 ] && return 1
    [ "$(id -u)" = 0 ] || return 1
    command -v apt-get >/dev/null 2>&1 || return 1
    echo "installing $* (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq "$@" >/dev/null 2>&1 && return 0
    apt-get update -qq >/dev/null 2>&1 && apt-get install -y -qq "$@" >/dev/null 2>&1
}

# --- Rust target ------------------------------------------------------------------
have_target() {
    if command -v rustup >/dev/null 2>&1; then
        rustup target list --installed 2>/dev/null | grep -qx "$TARGET"
    else
        [ -d "$(rustc --print sysroot)/lib/rustlib/$TARGET" ]
    fi
}
if ! have_target; then
    if command -v rustup >/dev/null 2>&1; then
        echo "installing Rust target $TARGET (rustup target add)"
        rustup target add "$TARGET" || true
    fi
    have_target || skip "Rust target $TARGET is not installed and 'rustup target add $TARGET' failed (or rustup is missing)"
fi

# --- QEMU -------------------------------------------------------------------------
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    apt_install qemu-system-arm || true
    command -v qemu-system-arm >/dev/null 2>&1 \
        || skip "qemu-system-arm is not installed and could not be installed (Debian package qemu-system-arm)"
fi
if ! qemu-system-arm -machine help 2>/dev/null | grep -q "^$MACHINE "; then
    skip "$(qemu-system-arm --version | head -n1) has no '$MACHINE' machine (needs QEMU >= 6.0)"
fi

# binutils are optional: they give the symbol check and the size report.
if ! command -v arm-none-eabi-nm >/dev/null 2>&1; then
    apt_install binutils-arm-none-eabi || true
fi

# --- no-alloc checks on the dependency graph -------------------------------------
# (The link would fail anyway: no #[global_allocator] exists, so any crate pulling in
# `alloc` gives "no global memory allocator found". This names the culprit sooner.)
if cargo tree -e features,normal,no-proc-macro --target "$TARGET" | grep -E 'feature "(alloc|std)"'; then
    fail "an 'alloc' or 'std' feature is enabled in the firmware's dependency graph (above)"
fi

# --- build ------------------------------------------------------------------------
cargo build --release -j "$JOBS"

if command -v arm-none-eabi-nm >/dev/null 2>&1; then
    if arm-none-eabi-nm "$ELF" | grep -E '__rust_alloc|__rg_alloc|__rdl_alloc|__rust_dealloc|__rust_realloc'; then
        fail "allocator symbols found in $ELF (above)"
    fi
    echo "no allocator symbols in $ELF"
else
    echo "note: arm-none-eabi-nm not found, symbol check skipped (the link itself rules out an allocator)"
fi
if command -v arm-none-eabi-size >/dev/null 2>&1; then
    arm-none-eabi-size "$ELF"
fi

# --- run under QEMU ---------------------------------------------------------------
# The runner in .cargo/config.toml is qemu-system-arm with semihosting.
# debug::exit(EXIT_SUCCESS) makes QEMU exit with 0. A panic or fault exits with 1.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
set +e
timeout --kill-after=5 "$TIMEOUT_S" cargo run --release -q -j "$JOBS" | tee "$log"
status=${PIPESTATUS[0]}
set -e

if [ "$status" = 124 ] || [ "$status" = 137 ]; then
    fail "QEMU run timed out after ${TIMEOUT_S}s"
fi
[ "$status" = 0 ] || fail "firmware exited with status $status"
grep -qx "limbkin-mcu: ok" "$log" || fail "firmware exited 0 but did not print 'limbkin-mcu: ok'"
mkdir -p "$(dirname "$OUTPUT")"
cp "$log" "$OUTPUT"
echo "mcu: PASS (qemu $MACHINE, exit 0)"
