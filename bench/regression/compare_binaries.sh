#!/usr/bin/env bash
# Runs short cases of every scene with two beltlab binaries and compares their results to the
# bit (compare_results.py): the check that a refactoring changed no physics.
#   bench/regression/compare_binaries.sh OLD_BELTLAB NEW_BELTLAB OUT_DIR [THREADS]
# The cases are the restart tests' short ones (seconds each) plus a coarse trough point, the filled
# pipe with and without dynamic coupling and a slice over a trough_empty belt. Both binaries run
# the same scene files of this checkout with the same seed and thread count.
set -uo pipefail
old="$1"; new="$2"; out="$3"; threads="${4:-2}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
scenes="$here/data/scenes"
mkdir -p "$out"
status=0
run_case() {  # name scene-file overrides...
  local name="$1" file="$2"; shift 2
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  for which in old new; do
    local bin="$old"; [[ $which == new ]] && bin="$new"
    "$bin" run "$file" "${sets[@]}" --threads "$threads" --seed 11 --quiet --overwrite \
      --json "$out/$name.$which.json" --out "$out/$name.$which.h5" > "$out/$name.$which.log" 2>&1 \
      || { echo "$name: $which failed (see $out/$name.$which.log)"; status=1; }
  done
  echo "== $name"
  python3 "$here/bench/regression/compare_results.py" "$out/$name.old.json" "$out/$name.new.json" \
    || status=1
}
run_case impact "$scenes/impact.toml" impact.duration=1.2e-4
run_case packing "$scenes/packing.toml" packing.particles=300 'packing.box_size=[0.04,0.04,0.1]' \
  packing.fill_top=0.08 packing.settle_time=0.03 packing.measure_time=0.01
run_case repose "$scenes/repose.toml" repose.particles=1500 repose.cylinder_radius=0.02 \
  repose.lift_speed=0.1 repose.heap_settle_time=0.5
run_case wall_friction "$scenes/wall_friction.toml" wall_friction.particles=300 \
  wall_friction.settle_time=0.06 wall_friction.load_time=0.03 wall_friction.shear_time=0.06 \
  wall_friction.batches=2
run_case belt_span "$scenes/belt_span.toml"
run_case trough_empty "$scenes/trough_empty.toml" mesh.element_length=0.05 mesh.element_width=0.05 \
  belt.speed=2
run_case pipe_empty "$scenes/pipe_empty.toml"
run_case trough "$scenes/trough.toml" 'bulk.diameters=[0.03,0.035,0.04]' mesh.element_width=0.1 \
  run.settle_time=0.3 run.transport_time=0.2 run.measure_time=0.1
run_case pipe "$scenes/pipe.toml" pipe.panels=1 mesh.element_width=0.035 'bulk.diameters=[0.03]' \
  'bulk.mass_fractions=[1.0]' run.couple_time=0.05 run.measure_time=0.05
# The filled pipe with static coupling only (run.measure_time = 0: its roll forces are the results).
run_case pipe_static "$scenes/pipe.toml" pipe.panels=1 mesh.element_width=0.035 \
  'bulk.diameters=[0.03]' 'bulk.mass_fractions=[1.0]' run.measure_time=0
# The slice over each binary's own trough_empty belt, copied to the same relative path in a folder
# of its own (the slice records the path it read as belt_file).
for which in old new; do
  bin="$old"; [[ $which == new ]] && bin="$new"
  mkdir -p "$out/slice_$which"
  cp "$out/trough_empty.$which.h5" "$out/slice_$which/belt.h5"
  (cd "$out/slice_$which" && "$bin" run "$scenes/slice.toml" --set 'slice.belt_file="belt.h5"' \
    --set 'bulk.diameters=[0.015,0.02]' --set 'bulk.mass_fractions=[0.5,0.5]' \
    --threads "$threads" --seed 11 --quiet --overwrite --json "$out/slice.$which.json" \
    > "$out/slice.$which.log" 2>&1) || { echo "slice: $which failed"; status=1; }
done
echo "== slice"
python3 "$here/bench/regression/compare_results.py" "$out/slice.old.json" "$out/slice.new.json" \
  || status=1
exit $status
