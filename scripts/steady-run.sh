# Sourced by the steady-table scripts: `steady_run BIN OUT NAME H` runs scenes/paper/NAME.ron
# with procedure=SteadyState and contact size H into OUT/NAME-H and appends
# "NAME H rc wall_s" to OUT/rows.txt.
steady_run() {
  local bin=$1 out=$2 n=$3 h=$4 start rc
  start=$(date +%s.%N)
  "$bin" run "scenes/paper/$n.ron" --set procedure=SteadyState --set "mesh.contact_size_um=$h" \
    --out "$out/$n-$h" > "$out/$n-$h.log" 2>&1
  rc=$?
  echo "$n $h $rc $(echo "$(date +%s.%N) - $start" | bc)" >> "$out/rows.txt"
}
