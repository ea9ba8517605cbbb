#!/usr/bin/env bash
# Proves that the firmware's f32 functions never do double-precision arithmetic:
# in the release image for TARGET (default thumbv7em-none-eabihf, a Cortex-M4F
# whose FPU is single precision), no function reachable from an exported `mg_*`
# symbol (direct calls and tail calls in the disassembly) is a soft-float double
# helper (`__aeabi_d*`, `__aeabi_f2d`, `__aeabi_[ilu]2d`, `__*df*`; libm's f64
# functions call them). Prints the offending call chains and exits 1 otherwise.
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
nm="$bin/llvm-nm"
[ -x "$nm" ] || nm=$(command -v llvm-nm)
# Every call/branch is attributed to the symbol whose [start, start + size)
# holds its address (nm -S), not to the last label objdump printed.
# Mangled names (with their hashes): two instances of one generic are two nodes.
{ "$nm" -S --defined-only "$elf" | awk '($3 == "t" || $3 == "T") { print "S", $1, $2, $4 }'
  "$objdump" -d --no-show-raw-insn "$elf" | awk '/\t(bl|b|b\.w|beq|bne|beq\.w|bne\.w|bhs|blo|bhi|bls|bge|blt|bgt|ble|bmi|bpl|bvs|bvc|bcs|bcc)\t/ && /</ {
    t = substr($0, index($0, "<") + 1); sub(/>.*$/, "", t); sub(/\+0x[0-9a-f]+$/, "", t)
    a = $1; sub(/:$/, "", a); print "B", a, t }'
} | awk -v roots="$roots" '
  function is_double(f) {
    # (the f64 functions of libm are found through the helpers they call.)
    return f ~ /^__aeabi_(d[a-z0-9]+|f2d|[ilu]+2d)$/ || f ~ /^__[a-z]+df[0-9a-z]*$/
  }
  function hex(h,   i, v, c) { v = 0; h = tolower(h); for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c } return v }
  $1 == "S" { name = $4; for (i = 5; i <= NF; i++) name = name " " $i; n_sym++; lo[n_sym] = int(hex($2) / 2) * 2; hi[n_sym] = lo[n_sym] + hex($3); sym[n_sym] = name; names[name] = 1; next }
  $1 == "B" {
    a = hex($2); f = ""
    for (i = 1; i <= n_sym; i++) if (a >= lo[i] && a < hi[i]) { f = sym[i]; break }
    if (f == "") f = "(code without a symbol)"
    t = $3; for (i = 4; i <= NF; i++) t = t " " $i
    if (t != f) edge[f] = edge[f] SUBSEP t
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
    if ("(code without a symbol)" in edge) print "check-no-double: note: branches outside every symbol were found (not followed)"
    if (bad) exit 1
    printf "check-no-double: ok: %d roots (%s), %d reachable functions, no double-precision helper\n", roots_n, roots, n
  }'
