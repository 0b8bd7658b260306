#!/usr/bin/env bash
# Time and memory against DOFs for the assembly and each linear solver (#14 item 6):
# the elastic Westergaard indentation (scenes/verification/westergaard.ron, ν = 0.4995) on
# uniform meshes (mesh.min_columns = period/h) from ~10³ to ~10⁶ unknowns, one process per
# (mesh, solver) so that each peak resident memory is its own.
#
#   scripts/scale.sh target/release/hysfric out/scale      # then
#   python3 scripts/scale-plot.py out/scale                 # scale.csv -> scale.md, scale.svg
#
# SOLVERS (default "FaerLdlt FaerLu SprsPcg") and SIZES (default "4 2 1 0.5 0.25 0.125 0.1",
# face element sizes in µm) select rungs; PCG_CAP caps the conjugate-gradient iterations.
set -euo pipefail
bin=${1:?usage: scale.sh HYSFRIC_BINARY OUT_DIR}
out=${2:?usage: scale.sh HYSFRIC_BINARY OUT_DIR}
solvers=${SOLVERS:-FaerLdlt FaerLu SprsPcg}
sizes=${SIZES:-4 2 1 0.5 0.25 0.125 0.1}
cap=${PCG_CAP:-20000}
scene=$(dirname "$0")/../scenes/verification/westergaard.ron
mkdir -p "$out"
csv=$out/scale.csv
echo "solver,h_um,dofs,newton,mesh_s,assembly_s,factorisation_s,solve_s,wall_s,peak_mib,status" > "$csv"
for h in $sizes; do
    columns=$(python3 -c "print(round(100.0/$h))")
    for s in $solvers; do
        case $s in
            SprsPcg) spec="SprsPcg(tolerance: 1e-10, max_iterations: $cap)" ;;
            *) spec=$s ;;
        esac
        log=$out/${s}_$h.log
        status=ok
        /usr/bin/time -f "PEAK_KIB %M" "$bin" -q bench "$scene" --repeat 1 \
            --set mesh.contact_size_um="$h" --set mesh.min_columns="$columns" --set mesh.layers_per_level=16 \
            --set "numerics.solver=$spec" > "$log" 2>&1 || status=failed
        line=$(grep -E "runs: median" "$log" || true)
        peak=$(awk '/PEAK_KIB/ {printf "%.1f", $2 / 1024}' "$log")
        if [ -z "$line" ]; then
            echo "$s,$h,,,,,,,,$peak,$status" >> "$csv"
            echo "$s h=$h: $status (see $log)"
            continue
        fi
        python3 - "$s" "$h" "$peak" "$status" "$line" >> "$csv" <<'PY'
import re, sys
solver, h, peak, status, line = sys.argv[1:]
num = lambda key: re.search(key + r" ([0-9.e+-]+)", line).group(1)
dofs = re.search(r"([0-9]+) DOFs", line).group(1)
newton = re.search(r"([0-9]+) Newton", line).group(1)
wall = re.search(r"median ([0-9.e+-]+) s", line).group(1)
print(",".join([solver, h, dofs, newton, num("mesh"), num("assembly"), num("factorisation"),
                num("solve"), wall, peak, status]))
PY
        tail -1 "$csv"
    done
done
