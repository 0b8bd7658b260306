#!/bin/bash
# The A cells of Table 2 and Table 3 as shipped, with no resolution setting (#14: the automatic
# resolution alone), one run at a time; appends
# "NAME rc wall_s mu_force mu_energy steady contact_size_um slide_increment_um" to OUT/rows.txt.
#   scripts/automatic-a-cells.sh BIN OUT [NAME ...]
# THREADS (default: all cores) sets RAYON_NUM_THREADS, e.g. 1 to leave a core free.
set -u
bin=${1:?usage: automatic-a-cells.sh BIN OUT [NAME ...]}
out=${2:?usage: automatic-a-cells.sh BIN OUT [NAME ...]}
shift 2
cells=${*:-A_25C_joint40 A_25C_storage40 A_150C_joint40 A_150C_storage40 A_25C_storage10 A_m35C_storage10 A_m45C_storage10 A_m50C_joint40 A_m50C_storage40}
bin=$(realpath "$bin")
mkdir -p "$out"
out=$(realpath "$out")
cd "$(dirname "$0")/.."
for name in $cells; do
  dir="$out/$name"
  start=$(date +%s.%N)
  RAYON_NUM_THREADS=${THREADS:-$(nproc)} "$bin" -q run "scenes/paper/$name.ron" \
    --set output.vtk=false --out "$dir" > "$dir.log" 2>&1
  rc=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  row=$(python3 -c "
import json
s = json.load(open('$dir/summary.json'))
r = s.get('resolution') or {}
print(s.get('mu_force', '-'), s.get('mu_energy', '-'), s.get('steady', '-'), r.get('contact_size_um', '-'), r.get('slide_increment_um', '-'))" 2>/dev/null || echo "- - - - -")
  echo "$name $rc $wall $row" >> "$out/rows.txt"
done
