#!/usr/bin/env bash
# No panic path in the generated functions and the control step, proven on the
# optimised code of the firmware example (the approach of
# mechgen/runtime/scripts/check-no-panic.sh, extended to a linked image):
#
#  1. IR: the library (every exported `mg_*` step function, and the generated and
#     runtime code they instantiate) is compiled in release with overflow checks
#     ON, one codegen unit and panic=abort (as on the bare-metal target; on a
#     host this removes the abort-on-unwind pads of `extern "C"`, which are not
#     panic sources); the optimised LLVM IR must contain no call into core's
#     panic machinery (bounds checks, unwrap/expect, overflow, slicing,
#     panic_fmt).
#  2. ELF (bare-metal targets only): the firmware image, linked with
#     --gc-sections from `_start`, which calls every exported function through a
#     pointer, must contain no panic symbol at all, not even the
#     `#[panic_handler]` (it is only kept if something can panic).
#
# Usage: mechanisms/firmware/scripts/check-no-panic.sh [--inject] [--features F] [TARGET]
#   TARGET   default thumbv7em-none-eabihf if installed, else the host
#   --inject build with the `inject-panic` feature (an exported function with a
#            bounds-checked index): the check must then FAIL (negative control).
#   --features F  other features of the example.
#   The options come before TARGET (the first other argument ends them).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
manifest="$here/Cargo.toml"
features=()
while [ $# -gt 0 ]; do
  case "$1" in
    --inject) features+=(--features inject-panic); shift ;;
    --features) features+=(--features "$2"); shift 2 ;;
    *) break ;;
  esac
done
target="${1:-}"
if [ -z "$target" ]; then
  if rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
    target=thumbv7em-none-eabihf
  else
    target=$(rustc -vV | sed -n 's/^host: //p')
  fi
fi
out="${CARGO_TARGET_DIR:-$(cargo metadata -q --format-version 1 --no-deps --manifest-path "$manifest" |
  sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')}"
dir="$out/$target/release"
pattern='panicking|panic_bounds_check|unwrap_failed|expect_failed|slice_index|slice_end_index|slice_start_index|panic_fmt|panic_const|rust_begin_unwind|_ZN4core9panicking'
status=0

# 1. IR of the library.
rm -f "$dir"/deps/mechgen_firmware_example-*.ll
# Removing the .ll does not make cargo rebuild: touch the library so the IR is emitted.
touch "$here/src/lib.rs"
cargo rustc -q --manifest-path "$manifest" --lib --release --target "$target" "${features[@]}" \
  -- --emit=llvm-ir -C overflow-checks=on -C codegen-units=1 -C panic=abort
ll=$(ls "$dir"/deps/mechgen_firmware_example-*.ll 2>/dev/null | head -n1 || true)
[ -n "$ll" ] || { echo "check-no-panic: no IR found under $dir/deps" >&2; exit 2; }
exported=$(grep -cE '^define .*@mg_' "$ll" || true)
defs=$(grep -c '^define' "$ll" || true)
bad=$(grep -cE "^[^;]*call .*($pattern)" "$ll" || true)
echo "check-no-panic (IR, $target, overflow checks on): $defs functions ($exported exported mg_*), $bad panic call(s)"
if [ "$exported" = 0 ]; then echo "check-no-panic: no exported mg_* function in the IR" >&2; exit 2; fi
if [ "$bad" != 0 ]; then
  { grep -nE "^[^;]*call .*($pattern)" "$ll" | cut -c1-240 | head -10; } || true
  status=1
fi

# 2. The linked image (bare metal only: on a host the binary links std).
case "$target" in
  *-none*)
    cargo build -q --manifest-path "$manifest" --bin mechgen-firmware-example --release \
      --target "$target" "${features[@]}"
    elf="$dir/mechgen-firmware-example"
    nm="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin/llvm-nm"
    [ -x "$nm" ] || nm=$(command -v llvm-nm || command -v nm)
    kept=$("$nm" "$elf" | grep -c ' T mg_' || true)
    if [ "$kept" = 0 ]; then echo "check-no-panic: no mg_* symbol in $elf" >&2; exit 2; fi
    syms=$("$nm" -C "$elf" | grep -E "$pattern|core::panicking|panic_handler" || true)
    echo "check-no-panic (ELF $elf): $kept exported mg_* functions linked, $(printf '%s' "$syms" | grep -c . || true) panic symbol(s)"
    if [ -n "$syms" ]; then
      { printf '%s\n' "$syms" | head -10; } || true
      status=1
    fi
    ;;
esac
if [ "$status" != 0 ]; then echo "check-no-panic: FAILED: a panic path is reachable" >&2; fi
exit "$status"
