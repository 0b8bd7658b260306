#!/bin/bash
# Transient references for the steady state (docs/steady-state.md, the table of the steady
# state against the transient):
# the shipped paper scenes with the study's 0.2 s ramp at each given contact size H and slide
# increment DS, one run at a time; appends "NAME H DS rc wall_s mu_force mu_energy" to
# OUT/rows.txt.
#   scripts/transient-refs.sh BIN OUT < cells.txt      (lines "NAME H DS")
# THREADS (default: all cores) sets RAYON_NUM_THREADS, e.g. 1 to leave a core free.
# RAMP (default 0.2) is the acceleration time in s; RAMP=scene keeps the scene's own (the
# default one-period ramp), for the memory the shorter ramp leaves.
set -u
bin=${1:?usage: transient-refs.sh BIN OUT < cells}
out=${2:?usage: transient-refs.sh BIN OUT < cells}
bin=$(realpath "$bin")
mkdir -p "$out"
out=$(realpath "$out")
cd "$(dirname "$0")/.."
while read -r name h ds; do
  [ -z "$name" ] && continue
  dir="$out/$name-$h-$ds"
  start=$(date +%s.%N)
  ramp=(--set "loading.acceleration_time_s=${RAMP:-0.2}")
  [ "${RAMP:-0.2}" = scene ] && ramp=()
  RAYON_NUM_THREADS=${THREADS:-$(nproc)} "$bin" -q run "scenes/paper/$name.ron" \
    "${ramp[@]}" --set "mesh.contact_size_um=$h" \
    --set "loading.slide_increment_um=$ds" --set output.vtk=false --out "$dir" > "$dir.log" 2>&1
  rc=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  mu=$(python3 -c "import json,sys; s=json.load(open('$dir/summary.json')); print(s.get('mu_force','-'), s.get('mu_energy','-'), s.get('steady','-'))" 2>/dev/null || echo "- - -")
  echo "$name $h $ds $rc $wall $mu" >> "$out/rows.txt"
done
