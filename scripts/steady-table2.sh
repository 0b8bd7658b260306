#!/bin/bash
# Table 2 of the study with `procedure: SteadyState`: A, B, A+B × −45, −35, 25 °C with the
# 10-term E' fit (storage10) and the Coulomb interface µ_i = 0.025 (full slip), at two face
# meshes h and h/2, one run at a time.
#   scripts/steady-table2.sh [BIN] [OUT]     (defaults: target/release/hysfric, out/steady-table2)
#   python3 scripts/steady-table.py OUT      (the Markdown table of docs/steady-state.md)
set -u
. "$(dirname "$0")/steady-run.sh"
bin=${1:-target/release/hysfric}
out=${2:-out/steady-table2}
mkdir -p "$out"
: > "$out/rows.txt"
for T in m45C m35C 25C; do
  for S in A B AB; do
    case "$S-$T" in
      A-25C) hs="0.25 0.125" ;; B-25C) hs="0.125 0.0625" ;; AB-25C) hs="0.1 0.05" ;;
      A-*) hs="0.1 0.05" ;; B-*) hs="0.02 0.01" ;; AB-*) hs="0.05 0.025" ;;
    esac
    for h in $hs; do
      steady_run "$bin" "$out" "${S}_${T}_storage10" "$h"
    done
  done
done
