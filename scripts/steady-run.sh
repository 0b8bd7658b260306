# Sourced by the steady-table scripts: `steady_run BIN OUT NAME H [LAYERS]` runs
# scenes/paper/NAME.ron with procedure=SteadyState and contact size H (and, given LAYERS,
# `mesh.layers_per_level=LAYERS`) into OUT/NAME-H (OUT/NAME-H-LLAYERS) and appends
# "NAME H rc wall_s [LAYERS]" to OUT/rows.txt.
steady_run() {
  local bin=$1 out=$2 n=$3 h=$4 layers=${5:-} start rc dir extra=()
  dir="$out/$n-$h"
  if [ -n "$layers" ]; then
    dir="$dir-L$layers"
    extra=(--set "mesh.layers_per_level=$layers")
  fi
  start=$(date +%s.%N)
  "$bin" run "scenes/paper/$n.ron" --set procedure=SteadyState --set "mesh.contact_size_um=$h" \
    "${extra[@]}" --out "$dir" > "$dir.log" 2>&1
  rc=$?
  echo "$n $h $rc $(echo "$(date +%s.%N) - $start" | bc) $layers" >> "$out/rows.txt"
}
