#!/usr/bin/env bash
# Fails when a binary holds a fused multiply-add instruction (CMakeLists.txt: the same bits on
# every instruction set need none, and GCC's vectoriser has emitted them despite
# -ffp-contract=off). The one exception: the reference flight compiled as a straightforward build
# would (quadtune::reference_native, bench/CMakeLists.txt), a yardstick for the benchmark, whose
# functions' listings are skipped, each from its header line ("<address> <name>:", where calls to
# it are indented) to the blank line that ends it.
# usage: tests/no_fma_check.sh OBJDUMP BINARY
set -euo pipefail
objdump=$1 binary=$2
"$objdump" -d -C --no-show-raw-insn "$binary" | awk -v binary="$binary" '
  /^[0-9a-f]+ <.*>:$/ { skip = index($0, "quadtune::reference_native::") > 0 }
  /^$/ { skip = 0 }
  !skip && match($0, /\tvfn?m(add|sub)[a-z0-9]*/) {
    ++count
    names[substr($0, RSTART + 1, RLENGTH - 1)] = 1
  }
  END {
    if (count > 0) {
      list = ""
      for (name in names) list = list (list == "" ? "" : ";") name
      printf "%s: %d FMA instructions (%s)\n", binary, count, list
      exit 1
    }
    printf "%s: no FMA instructions\n", binary
  }'
