#!/usr/bin/env bash
# Error against run time: one trough point and one slice point, each at three
# fidelities, every output's change against the finest and the wall time.
#
# trough (Hettler's rig, v = 2 m/s, Fpre = 10 kN, the shipped data/scenes/trough.toml with a
# shortened sequence: 0.4 s loading, 0.3 s transport of which a 0.2 s window):
#   fine   the shipped bulk, 15 / 17.5 / 20 mm (0.3 / 0.4 / 0.3), 50 x 50 mm elements
#   medium 25 / 30 / 35 mm (0.3 / 0.4 / 0.3), 50 x 50 mm elements
#   coarse 40 mm, 50 mm along x 100 mm across (along x the elements stay below the roll radius,
#          which the roll contact requires)
# slice (data/scenes/slice.toml over one trough_empty belt at v = 2 m/s, Fpre = 10 kN):
#   fine   the shipped 5 / 10 / 15 / 20 mm (0.1 / 0.2 / 0.3 / 0.4)
#   medium 10 / 15 / 20 mm (0.3 / 0.3 / 0.4): the 5 mm fines lumped into 10 mm
#   coarse 15 / 17.5 / 20 mm (0.3 / 0.4 / 0.3): the trough's classes
# The belt mesh of the slice is the trough_empty's (its resolution is the trough's "mesh size";
# the slice itself has no mesh of its own).
#
# Usage: bench/coupling/fidelity.sh trough|slice|table [BUILD_DIR] [OUT_DIR] [THREADS]
# A point whose JSON exists in OUT_DIR is not rerun (delete it to redo). `table` prints both
# tables from the JSON files.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
what="${1:?trough, slice or table}"
build="${2:-$here/build}"
out="${3:-$here/bench_out/fidelity}"
threads="${4:-2}"
mkdir -p "$out"
echo "machine: $(nproc) cores, $(uname -m); load before: $(cut -d' ' -f1-3 /proc/loadavg); commit $(git -C "$here" rev-parse --short HEAD)"

run_trough() {  # name, then --set overrides
  local name="$1"
  shift
  local json="$out/trough_$name.json"
  [ -f "$json" ] && return 0
  /usr/bin/time -f "$name: %e s wall, %U s user, %S s sys" "$build/beltlab" run \
    "$here/data/scenes/trough.toml" --set run.settle_time=0.4 --set run.transport_time=0.3 \
    --set run.measure_time=0.2 "$@" --json "$json" --quiet --threads "$threads"
}
run_slice() {
  local name="$1"
  shift
  local belt="$out/belt_v2_F10.h5" json="$out/slice_$name.json"
  [ -f "$belt" ] || "$build/beltlab" run "$here/data/scenes/trough_empty.toml" \
    --set belt.speed=2 --set trough.pretension=10000 --out "$belt" --quiet --threads "$threads"
  [ -f "$json" ] && return 0
  /usr/bin/time -f "$name: %e s wall, %U s user, %S s sys" "$build/beltlab" run \
    "$here/data/scenes/slice.toml" --set "slice.belt_file=\"$belt\"" "$@" --json "$json" \
    --quiet --threads "$threads"
}

case "$what" in
  trough)
    run_trough coarse --set 'bulk.diameters=[0.04]' --set 'bulk.mass_fractions=[1.0]' \
      --set mesh.element_width=0.1
    run_trough medium --set 'bulk.diameters=[0.025, 0.03, 0.035]' \
      --set 'bulk.mass_fractions=[0.3, 0.4, 0.3]'
    run_trough fine
    ;;
  slice)
    run_slice coarse --set 'bulk.diameters=[0.015, 0.0175, 0.02]' \
      --set 'bulk.mass_fractions=[0.3, 0.4, 0.3]'
    run_slice medium --set 'bulk.diameters=[0.01, 0.015, 0.02]' \
      --set 'bulk.mass_fractions=[0.3, 0.3, 0.4]'
    run_slice fine
    ;;
  table) ;;
  *)
    echo "fidelity.sh: unknown mode '$what' (trough, slice or table)" >&2
    exit 2
    ;;
esac
/usr/bin/python3 "$here/bench/coupling/fidelity_table.py" "$out"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
