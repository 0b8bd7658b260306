#!/bin/bash
# The cold cells with `procedure: SteadyState` on a refinement ladder (contact size h, h/2, h/4,
# the face graded about the patches), and the small-strain spectral estimate of each:
# A, B, A+B × −50, −45, −35 °C, joint40, frictionless; one run at a time.
#   scripts/steady-cold.sh [BIN] [OUT]       (defaults: target/release/hysfric, out/steady-cold)
#   python3 scripts/steady-table.py OUT --ladder   (the Markdown table of docs/steady-state.md)
set -u
. "$(dirname "$0")/steady-run.sh"
bin=${1:-target/release/hysfric}
out=${2:-out/steady-cold}
mkdir -p "$out"
: > "$out/rows.txt"
for T in m50C m45C m35C; do
  for S in A B AB; do
    case "$S" in
      A) hs="0.1 0.05 0.025" ;; B) hs="0.02 0.01 0.005" ;; AB) hs="0.05 0.025 0.0125" ;;
    esac
    n=${S}_${T}_joint40
    "$bin" run "scenes/paper/$n.ron" --set "estimator=Spectral(points: 32768)" --set procedure=None \
      --out "$out/$n-spectral" > "$out/$n-spectral.log" 2>&1
    for h in $hs; do
      steady_run "$bin" "$out" "$n" "$h"
    done
  done
done
