#!/usr/bin/env bash
# Checks that the optimised code of the runtime has no panic path: builds
# examples/no_panic_probe.rs (every solver at concrete sizes, f32 and f64) in release
# with overflow checks on, emits LLVM IR, and fails if any call into core's panic
# machinery (bounds checks, unwrap, overflow, slice indexing) is left.
# Usage: mechgen/runtime/scripts/check-no-panic.sh [TARGET]   (default: host)
set -euo pipefail
manifest="$(dirname "$0")/../Cargo.toml"
target_args=()
if [ $# -ge 1 ]; then target_args=(--target "$1"); fi
export RUSTFLAGS="${RUSTFLAGS:-} -C overflow-checks=on"
out="${CARGO_TARGET_DIR:-$(cargo metadata -q --format-version 1 --no-deps --manifest-path "$manifest" |
  sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')}"
rm -f "$out"/*/release/examples/no_panic_probe-*.ll "$out"/release/examples/no_panic_probe-*.ll
# Removing the .ll does not make cargo rebuild: touch the probe so the IR is emitted.
touch "$(dirname "$0")/../examples/no_panic_probe.rs"
cargo rustc -q --manifest-path "$manifest" --release --example no_panic_probe "${target_args[@]}" -- --emit=llvm-ir
ll=$(ls "$out"/release/examples/no_panic_probe-*.ll "$out"/*/release/examples/no_panic_probe-*.ll 2>/dev/null | head -n1 || true)
[ -n "$ll" ] || { echo "check-no-panic: no IR found under $out" >&2; exit 2; }
defs=$(grep -c '^define' "$ll")
bad=$(grep -cE 'call .*(panicking|panic_bounds_check|unwrap_failed|expect_failed|slice_index|slice_end_index|slice_start_index|panic_fmt)' "$ll" || true)
echo "check-no-panic: $defs functions in $ll, $bad panic call(s)"
if [ "$bad" != 0 ]; then
  grep -nE 'call .*(panicking|panic_bounds_check|unwrap_failed|expect_failed|slice_index|panic_fmt)' "$ll" | head -20
  exit 1
fi
