#!/usr/bin/env bash
# Is a kernel's speed a matter of where its code lands? The gerstmayr_irschik gauss_5_3 tangent
# kernel, compiled once as the library compiles it, is linked behind 0..N bytes of padding and
# timed (CPU time, best of 9 x 100 000 calls), each offset in turn, `rounds` times over,
# alternated; then the same with -falign-functions=64. benchmarks/README.md, "Bimodal kernel
# timings", has the result.
#   bash benchmarks/code_placement.sh [rounds]      # ~1 min at rounds = 3
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
flags=(-O3 -DNDEBUG -std=c++17 -fno-math-errno -ffp-contract=off -I/usr/include/eigen3 -Igenerated)
g++ "${flags[@]}" -c benchmarks/code_placement_driver.cc -o "$dir/driver.o"
offsets=(0 16 32 48 64 80 96 112 256 1024 2048)
for align in default 64; do
  extra=()
  [ "$align" = 64 ] && extra=(-falign-functions=64)
  g++ "${flags[@]}" "${extra[@]}" -c generated/gerstmayr_irschik.cc -o "$dir/kernel.o"
  for pad in "${offsets[@]}"; do
    printf '.section .note.GNU-stack,"",@progbits\n.text\n.byte %s\n' "$(seq -s, 1 $((pad + 1)) | sed 's/[0-9]*/0x90/g')" > "$dir/pad.s"
    as "$dir/pad.s" -o "$dir/pad.o"
    g++ "$dir/pad.o" "$dir/kernel.o" "$dir/driver.o" -o "$dir/run_$pad"
  done
  for pad in "${offsets[@]}"; do
    address=$(nm "$dir/run_$pad" | awk '/GerstmayrIrschikGauss53EnergyGradientHessian/ && !/Curved/ {print $1}')
    times=()
    for _ in $(seq "$rounds"); do times+=("$("$dir/run_$pad")"); done
    echo "align=$align pad=$pad kernel_at=0x$address (mod 64: $((16#$address % 64))) ns: ${times[*]}"
  done
done
