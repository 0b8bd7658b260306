#!/usr/bin/env bash
# Runs every shipped scene at preview resolution (mesh 1 µm), and A_25C_joint40 and
# B_25C_joint40 at their own resolution, with the given hysfric binary, one summary per scene
# in OUT/. Compare two such directories with scripts/compare-summaries.py.
#
#   scripts/regress-scenes.sh target/release/hysfric out/regress-before [PATTERN]
#
# PATTERN (a shell glob, default *) limits the paper scenes run, e.g. 'A_*' or 'B_*'; the
# default, Westergaard and full-resolution runs come with the default pattern only.
set -euo pipefail
bin=$(realpath "$1")
out=$2
pattern=${3:-*}
cd "$(dirname "$0")/.."
mkdir -p "$out"
run() { # name scene [--set …]
    local name=$1 scene=$2
    shift 2
    if "$bin" run "$scene" --out "$out/$name" "$@" >"$out/$name.log" 2>&1; then
        echo "ok   $name"
    else
        echo "FAIL $name (rc $?)"
    fi
}
if [ "$pattern" = "*" ]; then
    run default scenes/default.ron --set mesh.contact_size_um=1.0
    run westergaard scenes/verification/westergaard.ron
fi
for scene in scenes/paper/$pattern.ron; do
    name=$(basename "$scene" .ron)
    # The preview's slide increment: a transient scene's from before it became automatic
    # (tests/reference/paper_scenes_preview.json, preview_extra).
    extra=()
    if ! grep -q SteadyState "$scene"; then
        case $name in
            AB_*) extra=(--set loading.slide_increment_um=0.2222) ;;
            A_*) extra=(--set loading.slide_increment_um=2.0) ;;
            B_*) extra=(--set loading.slide_increment_um=0.12) ;;
        esac
    fi
    run "preview_$name" "$scene" --set mesh.contact_size_um=1.0 "${extra[@]}"
done
if [ "$pattern" = "*" ]; then
    run full_A_25C_joint40 scenes/paper/A_25C_joint40.ron
    run full_B_25C_joint40 scenes/paper/B_25C_joint40.ron
fi
