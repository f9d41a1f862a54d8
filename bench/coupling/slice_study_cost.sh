#!/usr/bin/env bash
# Cost of the 16 slice points of seed 001 (v in {1, 2, 4, 6} m/s x Fpre in {5, 10, 15, 20} kN;
# the goal: the 16-point slice study under 10 min on 2 cores), each slice over the
# stationary belt of a trough_empty run at that speed and pretension. The loaded trough's belt
# (the study's own second stage, `beltlab study seed001`) costs hours per point to make; the
# slice's cost does not depend on which belt it runs over beyond the deflection's effect on the
# bed (measured 108 s against 118 s for a loaded and an empty belt at equal load:
# bench/RESULTS.md "slice, one point"), so the empty belts stand in for it here.
# Usage: bench/coupling/slice_study_cost.sh [BUILD_DIR] [OUT_DIR] [THREADS]
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$here/build}"
out="${2:-$here/bench_out/slice_study}"
threads="${3:-2}"
mkdir -p "$out"
echo "machine: $(nproc) cores, $(uname -m); load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "commit: $(git -C "$here" rev-parse --short HEAD)"
printf '| v (m/s) | Fpre (kN) | particles | steps | slice wall (s) | Fx peak (N) | at t_norm |\n'
printf '|---|---|---|---|---|---|---|\n'
total=0
for v in 1 2 4 6; do
  for F in 5 10 15 20; do
    belt="$out/belt_v${v}_F${F}.h5"
    [ -f "$belt" ] || "$build/beltlab" run "$here/data/scenes/trough_empty.toml" \
      --set belt.speed=$v --set trough.pretension=${F}000 --out "$belt" --quiet \
      --threads "$threads" > /dev/null
    json="$out/slice_v${v}_F${F}.json"
    # A point already measured in OUT_DIR is reported again, not rerun (delete its JSON to redo).
    [ -f "$json" ] || "$build/beltlab" run "$here/data/scenes/slice.toml" \
      --set "slice.belt_file=\"$belt\"" --json "$json" --quiet --threads "$threads" > /dev/null
    row=$(/usr/bin/python3 - "$json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))  # results at the top level (beltlab run --json)
print(r["wall_time_s"], r["particles"], r["steps"], r["fx_peak_N"], r["fx_peak_t_norm"])
PY
)
    read -r wall n steps fx tn <<< "$row"
    total=$(/usr/bin/python3 -c "print($total + $wall)")
    printf '| %s | %s | %s | %s | %.1f | %.2f | %.3f |\n' "$v" "$F" "$n" "$steps" "$wall" "$fx" "$tn"
  done
done
echo "slice wall time, 16 points: $total s (goal 600 s); load after: $(cut -d' ' -f1-3 /proc/loadavg)"
