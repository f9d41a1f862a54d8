#!/usr/bin/env bash
# Memory per particle and per belt degree of freedom for every scene, and how the cost of the
# coupled trough grows with the belt's length (its number of stations).
#
#   bench/memory/memory_and_stations.sh scenes|stations|table [BUILD_DIR] [OUT_DIR] [THREADS]
#
# scenes: every shipped scene of data/scenes/ in a shortened run (the same particles, mesh and
#   belt as shipped, fewer seconds simulated: peak memory is reached once the bed is loaded),
#   under /usr/bin/time -v for the peak resident set size. The process's own floor (binary,
#   libraries, HDF5, OpenMP) is the peak of the impact scene (three spheres); a scene's memory
#   is its peak minus that floor, per particle for the DEM scenes, per belt dof for the belt
#   scenes, and for the coupled scenes what is left per dof after the particles at the DEM
#   scenes' figure.
# stations: the coupled trough at the coarse fidelity of bench/coupling/fidelity.sh (40 mm
#   grains, 50 x 100 mm elements, 0.4 s loading, 0.3 s transport with a 0.2 s window) and the
#   empty trough, at 2, 4 and 8 stations: peak memory, particles, dofs, wall and CPU time, the
#   time shares of DEM, FEM and transfer; `table` fits each cost's growth with the stations
#   (log-log slope).
# A run whose JSON exists in OUT_DIR is not run again (delete it to redo).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
source "$here/bench/rom/bench_common.sh"
what="${1:?scenes, stations or table}"
build="${2:-$here/build}"
out="${3:-$here/bench_out/memory}"
threads="${4:-2}"
mkdir -p "$out"
print_machine "$here"

run() {  # name, scene file, then --set overrides
  local name="$1" scene="$2"
  shift 2
  local json="$out/$name.json"
  [ -f "$json" ] && return 0
  /usr/bin/time -f "%M %e %U %S" -o "$out/$name.time" "$build/beltlab" run "$scene" "$@" \
    --json "$json" --quiet --threads "$threads" > "$out/$name.log" 2>&1 || {
    echo "$name failed: see $out/$name.log" >&2
    return 1
  }
  echo "$name: $(cat "$out/$name.time") (peak kB, wall s, user s, sys s)"
}

case "$what" in
  scenes)
    s="$here/data/scenes"
    run impact "$s/impact.toml"
    run packing "$s/packing.toml" --set packing.settle_time=0.1 --set packing.measure_time=0.02
    run bulk_density "$s/bulk_density.toml" --set packing.settle_time=0.1
    run repose "$s/repose.toml" --set repose.settle_time=0.05 --set repose.heap_settle_time=0.05
    run wall_friction "$s/wall_friction.toml" --set wall_friction.settle_time=0.05 \
      --set wall_friction.load_time=0.02 --set wall_friction.shear_time=0.05
    run shear_cell "$s/shear_cell.toml" --set shear_cell.compress_time=0.05 \
      --set shear_cell.preshear_strain=0.05 --set shear_cell.repeat_preshear_strain=0.05 \
      --set shear_cell.shear_strain=0.05
    run belt_span "$s/belt_span.toml"
    run trough_empty "$s/trough_empty.toml"
    run pipe_empty "$s/pipe_empty.toml"
    run trough "$s/trough.toml" --set run.settle_time=0.2 --set run.transport_time=0.02 \
      --set run.measure_time=0.01
    run pipe "$s/pipe.toml" --set run.settle_time=0.1 --set run.couple_time=0.01 \
      --set run.measure_time=0.01
    [ -f "$out/slice_belt.h5" ] || "$build/beltlab" run "$s/trough_empty.toml" \
      --set belt.speed=2 --set trough.pretension=10000 --out "$out/slice_belt.h5" --quiet \
      --threads "$threads" > /dev/null
    run slice "$s/slice.toml" --set "slice.belt_file=\"$out/slice_belt.h5\"" \
      --set slice.settle_time=0.05 --set slice.run_in=0.02
    ;;
  stations)
    for n in 2 4 8; do
      run "stations_trough_$n" "$here/data/scenes/trough.toml" --set trough.stations=$n \
        --set run.settle_time=0.4 --set run.transport_time=0.3 --set run.measure_time=0.2 \
        --set 'bulk.diameters=[0.04]' --set 'bulk.mass_fractions=[1.0]' \
        --set mesh.element_width=0.1
      run "stations_trough_empty_$n" "$here/data/scenes/trough_empty.toml" \
        --set trough.stations=$n
    done
    ;;
  table)
    python3 "$here/bench/memory/memory_table.py" "$out"
    ;;
  *)
    echo "unknown mode $what: scenes, stations or table" >&2
    exit 2
    ;;
esac
