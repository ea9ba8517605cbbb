#!/usr/bin/env bash
# Instructions and estimated cycles per call of every exported f32 function of
# the firmware image on an emulated Cortex-M4F (scripts/cycle_count.py, unicorn 2
# and pyelftools from PyPI): a report for docs/embedded.md, not a pass/fail
# timing. Without python3/pip (or offline) it prints a note and exits 0.
# Usage: mechanisms/firmware/scripts/cycle-report.sh [TARGET]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
target="${1:-thumbv7em-none-eabihf}"
if ! command -v python3 >/dev/null; then
  echo "note: python3 not found: no cycle report"; exit 0
fi
if ! python3 -c 'import unicorn, elftools' 2>/dev/null; then
  python3 -m pip install -q --user unicorn pyelftools >/dev/null 2>&1 ||
    python3 -m pip install -q unicorn pyelftools >/dev/null 2>&1 || true
fi
if ! python3 -c 'import unicorn, elftools' 2>/dev/null; then
  echo "note: could not install unicorn and pyelftools with pip: no cycle report"; exit 0
fi
out="${CARGO_TARGET_DIR:-$(cargo metadata -q --format-version 1 --no-deps --manifest-path "$here/Cargo.toml" |
  sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')}"
cargo build -q --manifest-path "$here/Cargo.toml" --bin mechgen-firmware-example --release --target "$target"
elf="$out/$target/release/mechgen-firmware-example"
# The build script's output folder of this build: the one holding the newest generated files.
gen=$(ls -td "$out/$target/release/build"/mechgen-firmware-example-*/out 2>/dev/null | while read -r d; do
  [ -f "$d/four_bar.rs" ] && echo "$d" && break; done)
bin="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"
objdump="$bin/llvm-objdump"
[ -x "$objdump" ] || objdump=$(command -v llvm-objdump)
python3 "$here/scripts/cycle_count.py" "$elf" "$gen" "$objdump"
