#!/bin/bash
# Table 3 of the study with `procedure: SteadyState`: every cell (A, B, A+B × −50, 25, 150 °C ×
# joint40, storage40) at two face meshes h and h/2, one run at a time.
#   scripts/steady-table3.sh [BIN] [OUT]     (defaults: target/release/hysfric, out/steady-table3)
#   python3 scripts/steady-table.py OUT      (the Markdown table of docs/steady-state.md)
set -u
. "$(dirname "$0")/steady-run.sh"
bin=${1:-target/release/hysfric}
out=${2:-out/steady-table3}
mkdir -p "$out"
: > "$out/rows.txt"
for mat in joint40 storage40; do
  for T in m50C 25C 150C; do
    for S in A B AB; do
      case "$S-$T" in
        A-m50C) hs="0.1 0.05" ;; B-m50C) hs="0.02 0.01" ;; AB-m50C) hs="0.05 0.025" ;;
        A-*) hs="0.25 0.125" ;; B-*) hs="0.125 0.0625" ;; AB-*) hs="0.1 0.05" ;;
      esac
      for h in $hs; do
        steady_run "$bin" "$out" "${S}_${T}_${mat}" "$h"
      done
    done
  done
done
