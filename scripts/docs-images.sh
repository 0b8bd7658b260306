#!/usr/bin/env bash
# Remakes docs/images/*.png: one rendered image of each plot kind and of a run report, from
# runs made here with the given binary (headless Chromium, installed when missing).
#
#   scripts/docs-images.sh [BIN]        (BIN default: target/release/hysfric)
#
# Takes about a minute on 2 cores: the default scene (20 s), the 15 joint40 cells of the
# study in the steady state (40 s), master curves, a 10-term fit and spectral µ(v).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-target/release/hysfric}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" -q run --out "$work/default"
"$bin" -q sweep scenes/paper/A_*_joint40.ron scenes/paper/B_*_joint40.ron scenes/paper/AB_*_joint40.ron \
    --set procedure=SteadyState --jobs 2 --out "$work/sweep" >/dev/null
"$bin" -q curves materials/epdm_joint40.ron --temps -50,25,150 --out "$work/curves" >/dev/null
"$bin" -q fit data/epdm_master_m45C.csv --tref -45 --terms 10 --target storage --out "$work/fit/epdm10.ron" >/dev/null
"$bin" -q spectral scenes/paper/A_25C_joint40.ron --speeds 1e-3..1e2 --count 30 --temps -50,25,150 \
    --out "$work/spectral" >/dev/null
scripts/render-report.sh "$work/default" "$work/png" >/dev/null
mkdir -p docs/images
cp "$work/png/"{mu_history,contact_pressure,deformed_face}.png docs/images/
cp "$work/png/report.png" docs/images/report.png
browser=$(command -v chromium || command -v chromium-browser || command -v google-chrome)
render() { # render SVG PNG
    "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
        --screenshot="$2" --window-size=900,"$(grep -o 'height="[0-9]*"' "$1" | head -1 | tr -dc 0-9)" \
        "file://$1" 2>/dev/null
    [ -s "$2" ]
}
# The field picture (meshio + matplotlib, in a venv made once under target/).
venv=target/docs-venv
[ -x "$venv/bin/python" ] || { python3 -m venv "$venv" && "$venv/bin/pip" install -q meshio matplotlib; }
"$venv/bin/python" scripts/field-picture.py "$work/default/vtk/cell_0001.vtu" docs/images/field.png 2>/dev/null
render "$work/sweep/mu_temperature.svg" docs/images/mu_temperature.png
render "$work/curves/curves.svg" docs/images/curves.png
render "$work/fit/epdm10.fit.svg" docs/images/fit.png
render "$work/spectral/mu_curves.svg" docs/images/mu_curves.png
ls -l docs/images
