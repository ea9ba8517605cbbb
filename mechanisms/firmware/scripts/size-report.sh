#!/usr/bin/env bash
# Code size of the generated functions in the firmware image: builds the
# example in release for TARGET (default thumbv7em-none-eabihf) and prints, with
# the toolchain's own llvm-size/llvm-nm (`rustup component add llvm-tools`;
# falls back to llvm-nm/nm on PATH), the image's sections and the size of every
# exported `mg_*` function (the generated code is inlined into these) and of the
# runtime/libm functions they call.
# Usage: mechanisms/firmware/scripts/size-report.sh [TARGET]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
target="${1:-thumbv7em-none-eabihf}"
out="${CARGO_TARGET_DIR:-$(cargo metadata -q --format-version 1 --no-deps --manifest-path "$here/Cargo.toml" |
  sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')}"
cargo build -q --manifest-path "$here/Cargo.toml" --bin mechgen-firmware-example --release --target "$target"
elf="$out/$target/release/mechgen-firmware-example"
bin="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"
nm="$bin/llvm-nm"; size="$bin/llvm-size"
[ -x "$nm" ] || nm=$(command -v llvm-nm || command -v nm)
[ -x "$size" ] || size=$(command -v llvm-size || command -v size)
echo "== $size $elf"
"$size" "$elf"
echo "== exported functions ($nm --size-sort -S --radix=d), bytes"
echo "| function | bytes |"
echo "|---|---:|"
"$nm" --size-sort -S --radix=d "$elf" | awk '$4 ~ /^mg_/ {printf "| %s | %d |\n", $4, $2}' | sort
echo "== every function of more than 256 bytes (demangled, hash removed), bytes"
"$nm" --size-sort -S --radix=d -C "$elf" | awk '$2 > 256 && ($3 == "t" || $3 == "T") {
  $1 = ""; s = $2; $2 = ""; $3 = ""; sub(/^ +/, ""); if (sub(/::h[0-9a-f]+ \(\.llvm\.[0-9]+\)$/, "")) $0 = $0 " (a second copy)"; sub(/::h[0-9a-f]+$/, ""); printf "%7d %s\n", s, $0 }' |
  sed -e 's/_\$LT\$/</g; s/\$LT\$/</g; s/\$GT\$/>/g; s/\$u20\$/ /g; s/\$C\$/, /g; s/\$u7b\$/{/g; s/\$u7d\$/}/g; s/\.\./::/g' |
  sort -rn
echo "== per mechanism: the sum of its own functions (mg_* wrappers and module code; the shared runtime and libm not included), bytes"
for m in four_bar planar_gough_stewart stewart_gough_6ups panda cassie_leg; do
  "$nm" -S --radix=d -C "$elf" | awk -v m="$m" '($3 == "t" || $3 == "T") && (index($0, "mg_" m "_") || index($0, "::" m "::") || index($0, "." m ".")) { s += $2 } END { printf "%7d %s\n", s, m }'
done
echo "== per exported function, with everything it calls (the call graph of the ELF's direct calls and tail calls: generated code, runtime, libm, compiler builtins), bytes"
objdump="$bin/llvm-objdump"
[ -x "$objdump" ] || objdump=$(command -v llvm-objdump || true)
if [ -n "$objdump" ]; then
  { "$nm" -S --radix=d "$elf" | awk 'NF == 4 && ($3 == "t" || $3 == "T") { print "S", $4, $2 }'
    "$objdump" -d --no-show-raw-insn "$elf" | awk '
      /^[0-9a-f]+ <[^>]+>:$/ { f = substr($2, 2, length($2) - 3); next }
      f != "" && match($0, /<[^>+ ]+>/) { c = substr($0, RSTART + 1, RLENGTH - 2); if (c != f) print "E", f, c }'
  } | awk '
    $1 == "S" { size[$2] = $3; next }
    $1 == "E" { if (!(($2, $3) in seen)) { seen[$2, $3] = 1; n[$2]++; callee[$2, n[$2]] = $3 } }
    END {
      for (f in size) if (f ~ /^mg_/) {
        delete vis; top = 0; stack[++top] = f; vis[f] = 1; total = 0
        while (top > 0) {
          g = stack[top--]; total += size[g]
          for (i = 1; i <= n[g]; i++) { h = callee[g, i]; if (!(h in vis)) { vis[h] = 1; stack[++top] = h } }
        }
        printf "| %s | %d | %d |\n", f, size[f], total
      }
    }' | sort | { echo "| function | own bytes | with callees |"; echo "|---|---:|---:|"; cat; }
  echo "== worst-case stack per exported function (estimate from the disassembly: each function's push/vpush and"
  echo "   sub sp, #imm, summed along its deepest direct-call chain; no recursion in the image), bytes"
  "$objdump" -d --no-show-raw-insn "$elf" | awk '
    /^[0-9a-f]+ <[^>]+>:$/ { f = substr($2, 2, length($2) - 3); frame[f] += 0; next }
    f == "" { next }
    $2 ~ /^push/ || $2 ~ /^vpush/ {
      regs = $0; sub(/.*\{/, "", regs); sub(/\}.*/, "", regs); n = split(regs, r, ",")
      frame[f] += ($2 ~ /^vpush/ && regs ~ /d[0-9]/) ? 8 * n : 4 * n
    }
    $2 ~ /^sub/ && $3 ~ /^sp,/ && match($0, /#0x[0-9a-f]+/) {
      frame[f] += hex(substr($0, RSTART + 3, RLENGTH - 3))
    }
    match($0, /<[^>+ ]+>/) { c = substr($0, RSTART + 1, RLENGTH - 2); if (c != f && !((f, c) in seen)) { seen[f, c] = 1; n_c[f]++; callee[f, n_c[f]] = c } }
    function hex(h,   i, v) { v = 0; for (i = 1; i <= length(h); i++) v = 16 * v + index("0123456789abcdef", substr(h, i, 1)) - 1; return v }
    function depth(g,   i, d, best) {
      if (g in memo) return memo[g]
      if (g in busy) return 0
      busy[g] = 1; best = 0
      for (i = 1; i <= n_c[g]; i++) { d = depth(callee[g, i]); if (d > best) best = d }
      delete busy[g]
      return memo[g] = frame[g] + best
    }
    END { for (g in frame) if (g ~ /^mg_/) printf "| %s | %d |\n", g, depth(g) }
  ' | sort | { echo "| function | stack bytes |"; echo "|---|---:|"; cat; }
else
  echo "(no llvm-objdump: skipped)"
fi
