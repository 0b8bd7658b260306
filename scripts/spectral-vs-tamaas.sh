#!/bin/bash
# The spectral estimator against Tamaas (docs/speed.md, "The spectral solver"): the elastic
# Westergaard case (λ = 100 µm, A = 4 µm, E = 10 MPa, ν = 0.4999, p̄ = 1 MPa) and two
# viscoelastic cells (A at 25 °C and at −35 °C, joint40) at N = 4096, 16384, 65536, each the
# median of 3 runs, one thread; BIN_BEFORE (optional) is an earlier hysfric for a before/after.
#   scripts/spectral-vs-tamaas.sh BIN [BIN_BEFORE]     (Tamaas: python3 -m pip install tamaas)
set -u
bin=$(realpath "${1:?usage: spectral-vs-tamaas.sh BIN [BIN_BEFORE]}")
before=${2:+$(realpath "$2")}
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/elastic.ron" <<'RON'
Scene(
    surface: Sine(wavelength_um: 100.0, amplitude_um: 4.0),
    material: Elastic(youngs_mpa: 10.0, poisson: 0.4999),
    loading: (pressure_mpa: 1.0, speed_mm_s: 10.0),
)
RON
median() { sort -g | sed -n 2p; }
one() { # label binary scene N
    local label=$1 b=$2 scene=$3 n=$4 walls=() line
    for _ in 1 2 3; do
        RAYON_NUM_THREADS=1 "$b" -q run "$scene" --set "estimator=Spectral(points: $n)" --set procedure=None \
            --out "$tmp/o" > /dev/null 2>&1 || RAYON_NUM_THREADS=1 "$b" -q run "$scene" \
            --set "estimator=Spectral(points: $n)" --out "$tmp/o" > /dev/null 2>&1
        walls+=("$(python3 -c "import json; print(json.load(open('$tmp/o/summary.json'))['wall_s'])")")
    done
    line=$(python3 -c "import json; s=json.load(open('$tmp/o/summary.json')); print(f\"contact_fraction={s['contact_fraction']:.6f} mu={s['mu_spectral']:.6e} iterations={s['linear_iterations']} active_sets={s['active_set_iterations']}\")")
    echo "$label N=$n wall_s=$(printf '%s\n' "${walls[@]}" | median) $line"
}
for n in 4096 16384 65536; do
    for scene in "$tmp/elastic.ron" scenes/paper/A_25C_joint40.ron scenes/paper/A_m35C_joint40.ron; do
        name=$(basename "$scene" .ron)
        one "hysfric $name" "$bin" "$scene" "$n"
        [ -n "$before" ] && one "before $name" "$before" "$scene" "$n"
    done
    OMP_NUM_THREADS=1 python3 scripts/tamaas-westergaard.py "$n" 2>/dev/null | sed 's/^/elastic /' || echo "tamaas: not installed"
done
