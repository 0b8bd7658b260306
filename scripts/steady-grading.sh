#!/bin/bash
# The depth grading's share of the steady state's µ: every Table 3 cell at its converged face
# h (docs/steady-state.md, "Table 3 with the steady procedure") and the cold cells at −45 and
# −35 °C at their finest rung, each with 4 layers a level and with 8 (`mesh.layers_per_level`;
# 8 is the steady state's default since session 17), the cold cells also with 16; one run at
# a time.
#   scripts/steady-grading.sh [BIN] [OUT]    (defaults: target/release/hysfric, out/steady-grading)
#   python3 scripts/steady-grading.py OUT    (the Markdown table of docs/steady-state.md)
set -u
. "$(dirname "$0")/steady-run.sh"
bin=${1:-target/release/hysfric}
out=${2:-out/steady-grading}
mkdir -p "$out"
: > "$out/rows.txt"
cell() {
  steady_run "$bin" "$out" "$1" "$2" 4
  steady_run "$bin" "$out" "$1" "$2" 8
}
for mat in joint40 storage40; do
  for T in m50C 25C 150C; do
    for S in A B AB; do
      case "$S-$T" in
        A-m50C) h=0.1 ;; B-m50C) h=0.02 ;; AB-m50C) h=0.05 ;;
        A-*) h=0.25 ;; B-*) h=0.125 ;; AB-*) h=0.1 ;;
      esac
      cell "${S}_${T}_${mat}" "$h"
    done
  done
done
for T in m45C m35C; do
  cell "A_${T}_joint40" 0.025
  cell "B_${T}_joint40" 0.005
  cell "AB_${T}_joint40" 0.0125
done
# 16 layers where 4 -> 8 moved µ most: the cold cells, and B at 25 °C.
for c in "A_m50C_joint40 0.1" "B_m50C_joint40 0.02" "AB_m50C_joint40 0.05" "A_m50C_storage40 0.1" \
  "B_m50C_storage40 0.02" "AB_m50C_storage40 0.05" "A_m45C_joint40 0.025" "B_m45C_joint40 0.005" \
  "AB_m45C_joint40 0.0125" "A_m35C_joint40 0.025" "B_m35C_joint40 0.005" "AB_m35C_joint40 0.0125" \
  "B_25C_joint40 0.125"; do
  steady_run "$bin" "$out" $c 16
done
