#!/usr/bin/env bash
# Proves that the firmware's f32 functions never do double-precision arithmetic:
# in the release image for TARGET (default thumbv7em-none-eabihf, a Cortex-M4F
# whose FPU is single precision), no function reachable from an exported `mg_*`
# symbol (direct calls and tail calls in the disassembly) is a soft-float double
# helper (`__aeabi_d*`, `__aeabi_f2d`, `__aeabi_[ilu]2d`, `__*df*`) or a `libm`
# f64 function. Prints the offending call chains and exits 1 otherwise.
# `--roots REGEX` checks other roots instead (the negative control in .ci/run:
# the demo's `_start`, which converts f64 constants at run time, must fail).
# Usage: mechanisms/firmware/scripts/check-no-double.sh [--roots REGEX] [TARGET]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
roots='^mg_'
if [ "${1:-}" = "--roots" ]; then roots="$2"; shift 2; fi
target="${1:-thumbv7em-none-eabihf}"
out="${CARGO_TARGET_DIR:-$(cargo metadata -q --format-version 1 --no-deps --manifest-path "$here/Cargo.toml" |
  sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')}"
cargo build -q --manifest-path "$here/Cargo.toml" --bin mechgen-firmware-example --release --target "$target"
elf="$out/$target/release/mechgen-firmware-example"
bin="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"
objdump="$bin/llvm-objdump"
[ -x "$objdump" ] || objdump=$(command -v llvm-objdump)
"$objdump" -d --no-show-raw-insn -C "$elf" | awk -v roots="$roots" '
  function is_double(f) {
    return f ~ /^__aeabi_(d[a-z0-9]+|f2d|[ilu]+2d)$/ || f ~ /^__[a-z]+df[0-9a-z]*$/ ||
           f ~ /^libm::math::[a-z0-9_]+::[a-z0-9_]*[^f]$/
  }
  /^[0-9a-f]+ <.*>:$/ { f = substr($0, index($0, "<") + 1); sub(/>:$/, "", f); sub(/::h[0-9a-f]+$/, "", f); names[f] = 1; next }
  /\t(bl|b|b\.w|beq|bne|beq\.w|bne\.w|bhs|blo|bhi|bls|bge|blt|bgt|ble|bmi|bpl|bvs|bvc|bcs|bcc)\t/ && /</ {
    t = substr($0, index($0, "<") + 1); sub(/>.*$/, "", t); sub(/\+0x[0-9a-f]+$/, "", t); sub(/::h[0-9a-f]+$/, "", t)
    if (t != f) { edge[f] = edge[f] SUBSEP t }
  }
  END {
    n = 0
    for (f in names) if (f ~ roots) { queue[n++] = f; from[f] = ""; seen[f] = 1 }
    if (n == 0) { print "check-no-double: no function matches " roots; exit 2 }
    roots_n = n
    for (i = 0; i < n; i++) {
      f = queue[i]; k = split(edge[f], ts, SUBSEP)
      for (j = 2; j <= k; j++) if (!(ts[j] in seen)) { seen[ts[j]] = 1; from[ts[j]] = f; queue[n++] = ts[j] }
    }
    bad = 0
    for (i = 0; i < n; i++) if (is_double(queue[i])) {
      bad++; chain = queue[i]; g = queue[i]
      while (from[g] != "") { g = from[g]; chain = g " -> " chain }
      print "check-no-double: double-precision helper reached: " chain
    }
    if (bad) exit 1
    printf "check-no-double: ok: %d roots (%s), %d reachable functions, no double-precision helper\n", roots_n, roots, n
  }'
